"""The student and instructor editions of the workbook, driven only by cell tags.

A workbook notebook marks its exercises with two cell tags:

``exercise``
    a cell the student fills in (a ``None`` or ``...`` to replace, followed by a
    ``check("<key>", answer)`` call). The student edition keeps it with its outputs cleared,
    so a fresh student copy shows no verdict and no number computed from a solution.
``solution``
    a worked solution (code or prose). The student edition removes it, outputs and all.

Every other cell is kept as it is, outputs included (the figures and tables the prose refers
to). The instructor edition is the workbook unchanged, solutions included. Both run top to
bottom: an unanswered exercise's check prints "not attempted yet" and raises nothing.

From the command line: ``mykl student-edition OUTDIR`` (``--instructor`` for the instructor
edition, ``--notebooks DIR`` for another source folder, ``--force`` to overwrite).
"""

from __future__ import annotations

import argparse
import copy
import shutil
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import nbformat

from .errors import InputError

__all__ = ["EXERCISE", "SOLUTION", "add_subcommand", "default_notebooks", "student_notebook", "write_edition"]

EXERCISE = "exercise"
SOLUTION = "solution"


def _tags(cell: nbformat.NotebookNode) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


def student_notebook(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The student version of one notebook: ``solution`` cells removed, ``exercise`` outputs cleared.

    ``nb`` is not modified; the result is a new notebook.
    """
    out = copy.deepcopy(nb)
    cells = []
    for cell in out.cells:
        tags = _tags(cell)
        if SOLUTION in tags:
            continue
        if EXERCISE in tags and cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
        cells.append(cell)
    out.cells = cells
    return out


def default_notebooks() -> Path:
    """The workbook's ``notebooks/`` folder next to the installed package (a source checkout)."""
    return Path(__file__).resolve().parents[1] / "notebooks"


def _sources(notebooks: Path) -> list[Path]:
    if not notebooks.is_dir():
        raise InputError(f"notebooks: {notebooks} is not a folder; give the workbook's notebooks/ folder "
                         "with --notebooks DIR", field="notebooks", value=str(notebooks))
    paths = sorted(notebooks.glob("*.ipynb"))
    if not paths:
        raise InputError(f"notebooks: {notebooks} holds no .ipynb file; give the workbook's notebooks/ folder",
                         field="notebooks", value=str(notebooks))
    return paths


def write_edition(outdir: str | Path, *, instructor: bool = False, notebooks: str | Path | None = None,
                  force: bool = False, names: Iterable[str] | None = None) -> list[Path]:
    """Write the student (or, with ``instructor=True``, the instructor) edition into ``outdir``.

    Parameters
    ----------
    outdir : str or Path
        Destination folder (created if missing). Existing notebooks there are never overwritten
        unless ``force`` is true.
    instructor : bool
        Keep the solutions and every output (the workbook as it is).
    notebooks : str or Path, optional
        Source folder (default: `default_notebooks`).
    force : bool
        Overwrite notebooks of the same names in ``outdir``.
    names : iterable of str, optional
        Only these notebooks (file names or stems), e.g. ``["03_build_it_yourself"]``.

    Returns
    -------
    list of Path
        The notebooks written.
    """
    source = Path(notebooks) if notebooks is not None else default_notebooks()
    paths = _sources(source)
    if names is not None:
        wanted = {Path(n).stem for n in names}
        paths = [p for p in paths if p.stem in wanted]
        missing = wanted - {p.stem for p in paths}
        if missing:
            raise InputError(f"names: no notebook {', '.join(sorted(missing))} in {source}", field="names",
                             value=sorted(missing))
    out = Path(outdir)
    if out.exists() and not out.is_dir():
        raise InputError(f"outdir: {out} exists and is not a folder; give a folder to write into",
                         field="outdir", value=str(out))
    clash = [out / p.name for p in paths if (out / p.name).exists()]
    if clash and not force:
        raise InputError(f"outdir: {len(clash)} notebook(s) already there ({clash[0].name}, ...); "
                         "choose an empty folder or pass --force to overwrite them", field="outdir", value=str(out))
    editions = {} if instructor else {path: student_notebook(_read(path)) for path in paths}  # all read first
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for path in paths:
        target = out / path.name
        if instructor:
            shutil.copyfile(path, target)
        else:
            nbformat.write(editions[path], target)
        written.append(target)
    return written


def _read(path: Path) -> Any:
    """A source notebook (nbformat 4), or an InputError naming it: not UTF-8, not JSON, not a notebook."""
    try:
        return nbformat.read(path, as_version=4)
    except (UnicodeDecodeError, ValueError, KeyError, TypeError, AttributeError, nbformat.ValidationError) as exc:
        raise InputError(f"notebooks: {path.name} is not a readable Jupyter notebook ({type(exc).__name__}: "
                         f"{str(exc)[:120]}); nothing was written", field="notebooks", value=str(path)) from None


def _command(args: argparse.Namespace) -> int:
    written = write_edition(args.outdir, instructor=args.instructor, notebooks=args.notebooks, force=args.force)
    kind = "instructor" if args.instructor else "student"
    print(f"wrote the {kind} edition: {len(written)} notebooks in {args.outdir}")
    return 0


def add_subcommand(sub: argparse._SubParsersAction) -> None:
    """Register ``mykl student-edition`` on the ``mykl`` command's subparsers."""
    p = sub.add_parser("student-edition", help="write the workbook without solutions (or, --instructor, with them)",
                       description="Write the student edition of the workbook to OUTDIR: cells tagged 'solution' "
                       "removed with their outputs, outputs of cells tagged 'exercise' cleared, everything else "
                       "kept. With --instructor: the instructor edition (solutions and outputs kept).")
    p.add_argument("outdir", help="folder to write the notebooks into (created if missing)")
    p.add_argument("--instructor", action="store_true", help="write the instructor edition (with solutions)")
    p.add_argument("--notebooks", default=None,
                   help="source folder of the workbook (default: the notebooks/ folder of this checkout)")
    p.add_argument("--force", action="store_true", help="overwrite notebooks of the same names in OUTDIR")
    p.set_defaults(func=_command)
