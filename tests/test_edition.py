"""The student and instructor editions (`mykl student-edition`), and the workbook's exercise format.

Fast: the tag rules on a small notebook, the command line, overwrite protection, and the format of
every workbook chapter (objectives, at least three exercises, no answer in a student-facing cell,
every checked key registered). Slow: the student edition of the build-it-yourself chapter and two
others executes top to bottom with every exercise "not attempted yet"; with the solutions put back
(the instructor edition) every exercise of those chapters passes.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from mykl import InputError
from mykl.cli import main
from mykl.edition import student_notebook, write_edition
from mykl.exercises import registry

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
CHAPTERS = sorted(p for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
CHECK = re.compile(r"""\bcheck\(\s*["']([\w.]+)["']""")
EXECUTED = ["03_build_it_yourself", "01_single_dof", "02_derivation"]


def _tagged(source: str, tag: str | None, output: str | None = None) -> nbformat.NotebookNode:
    cell = new_code_cell(source, metadata={"tags": [tag]} if tag else {})
    if output is not None:
        cell.outputs = [new_output("stream", name="stdout", text=output)]
        cell.execution_count = 1
    return cell


def test_student_notebook_follows_the_tags() -> None:
    nb = new_notebook(cells=[new_markdown_cell("intro"), _tagged("x = 1", None, "kept"),
                             _tagged("answer = None", "exercise", "not attempted"),
                             _tagged("answer = 42", "solution", "secret"),
                             new_markdown_cell("because 42", metadata={"tags": ["solution"]}),
                             _tagged("plot()", "nbval-ignore-output", "figure")])
    before = json.dumps(nb, sort_keys=True)
    student = student_notebook(nb)
    assert json.dumps(nb, sort_keys=True) == before, "the source notebook was modified"
    sources = [c.source for c in student.cells]
    assert sources == ["intro", "x = 1", "answer = None", "plot()"]
    assert student.cells[1].outputs and student.cells[3].outputs
    assert student.cells[2].outputs == [] and student.cells[2].execution_count is None
    assert "secret" not in json.dumps(student) and "because 42" not in json.dumps(student)


def test_command_writes_both_editions(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["student-edition", str(tmp_path / "student")]) == 0
    assert main(["student-edition", "--instructor", str(tmp_path / "instructor")]) == 0
    assert "student edition" in capsys.readouterr().out
    for src in NOTEBOOKS.glob("*.ipynb"):
        student = nbformat.read(tmp_path / "student" / src.name, as_version=4)
        assert not any("solution" in c.metadata.get("tags", []) for c in student.cells), src.name
        assert (tmp_path / "instructor" / src.name).read_bytes() == src.read_bytes()


def test_existing_notebooks_are_not_overwritten(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write_edition(tmp_path, names=["01_single_dof"])
    mine = tmp_path / "01_single_dof.ipynb"
    mine.write_text("my own work", encoding="utf-8")
    with pytest.raises(InputError, match="--force") as info:
        write_edition(tmp_path, names=["01_single_dof"])
    assert info.value.field == "outdir"
    assert mine.read_text(encoding="utf-8") == "my own work"
    assert main(["student-edition", str(tmp_path)]) == 2
    assert "--force" in capsys.readouterr().err
    write_edition(tmp_path, names=["01_single_dof"], force=True)
    assert mine.read_text(encoding="utf-8") != "my own work"


def test_bad_source_folder_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError) as info:
        write_edition(tmp_path / "out", notebooks=tmp_path / "missing")
    assert info.value.field == "notebooks"
    with pytest.raises(InputError, match="no notebook 99_nothing"):
        write_edition(tmp_path / "out", names=["99_nothing"])


@pytest.mark.parametrize("content", [b"{not json", b"{}", b"\xff\xfe", b"[1, 2]"],
                         ids=["not JSON", "not a notebook", "not UTF-8", "a list"])
def test_a_broken_source_notebook_is_refused_before_anything_is_written(tmp_path: Path, content: bytes,
                                                                        capsys: pytest.CaptureFixture[str]) -> None:
    source = tmp_path / "nb"
    source.mkdir()
    nbformat.write(new_notebook(cells=[_tagged("x = 1", "solution")]), source / "01_good.ipynb")
    (source / "02_broken.ipynb").write_bytes(content)
    with pytest.raises(InputError, match="02_broken.ipynb") as info:
        write_edition(tmp_path / "out", notebooks=source)
    assert info.value.field == "notebooks" and not (tmp_path / "out").exists()
    assert main(["student-edition", str(tmp_path / "out"), "--notebooks", str(source)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "02_broken.ipynb" in err and "Traceback" not in err


# --------------------------------------------------------------------------- the chapters' format

def _cells(path: Path) -> list[nbformat.NotebookNode]:
    return nbformat.read(path, as_version=4).cells


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_no_answer_in_a_student_facing_cell(path: Path) -> None:
    """Student-facing cells check answers only through registered keys, never against a value."""
    keys = set(registry())
    for cell in _cells(path):
        if "solution" in cell.metadata.get("tags", []) or cell.cell_type != "code":
            continue
        assert "check_answer" not in cell.source, f"{path.name}: check_answer(answer, expected) shows the answer"
        for key in CHECK.findall(cell.source):
            assert key in keys, f"{path.name}: check key {key!r} is not registered in mykl/exercises"
        assert "NBVAL_" not in cell.source, f"{path.name}: nbval comment marker (use the cell tags)"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_chapter_has_objectives_and_three_kinds_of_exercise(path: Path) -> None:
    cells = _cells(path)
    number = int(path.stem[:2])
    head = cells[0].source
    assert head.startswith(f"# {number}. "), f"{path.name}: the title is not chapter {number}"
    assert f"notebook {number}." in head, f"{path.name}: the header does not say 'notebook {number}.'"
    assert "**Learning objectives.**" in head, f"{path.name}: no learning objectives at the top"
    kinds = " ".join(re.findall(r"\*\*Exercise \d+ \(([^)]*)\)", "\n".join(c.source for c in cells
                                                                           if c.cell_type == "markdown"))).lower()
    for kind in ("predict", "change", "code"):  # predict-then-compute, change-and-explain, code
        assert kind in kinds, f"{path.name}: no exercise of the kind '{kind}' (headings **Exercise N (kind).**)"
    assert len(_exercise_keys(path.stem)) >= 3, f"{path.name}: fewer than three checked exercises"


def _executed(edition: Path, name: str) -> list[nbformat.NotebookNode]:
    from nbclient import NotebookClient

    nb = nbformat.read(edition / f"{name}.ipynb", as_version=4)
    nb.cells.append(new_code_cell("import json\nfrom mykl.exercises import attempts\nprint(json.dumps(attempts()))"))
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(edition)}}).execute()
    return nb.cells


def _attempts(cells: list[nbformat.NotebookNode]) -> dict[str, str]:
    return json.loads(cells[-1].outputs[0]["text"])


def _exercise_keys(name: str) -> set[str]:
    return {key for c in _cells(NOTEBOOKS / f"{name}.ipynb") if "exercise" in c.metadata.get("tags", [])
            for key in CHECK.findall(c.source)}


@pytest.mark.slow
@pytest.mark.parametrize("name", EXECUTED)
def test_student_edition_runs_with_every_exercise_not_attempted(tmp_path: Path, name: str) -> None:
    write_edition(tmp_path, names=[name])
    cells = _executed(tmp_path, name)
    keys = _exercise_keys(name)
    assert len(keys) >= 3
    assert _attempts(cells) == dict.fromkeys(keys, "not attempted")


@pytest.mark.slow
@pytest.mark.parametrize("name", EXECUTED)
def test_with_the_solutions_back_every_exercise_passes(tmp_path: Path, name: str) -> None:
    write_edition(tmp_path, names=[name], instructor=True)
    status = _attempts(_executed(tmp_path, name))
    keys = _exercise_keys(name)
    assert keys <= set(status)
    assert {k: v for k, v in status.items() if v != "correct"} == {}, "exercises that the solutions do not pass"
