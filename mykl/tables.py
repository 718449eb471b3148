"""A small report table: named columns, one dict per row; prints as text, writes CSV and Markdown.

Every ``table()`` of a result object (`mykl.ModalResult`, `mykl.FanResult`,
`mykl.ConvergenceStudy`, `mykl.hub.HubLoads`, `mykl.damped.DampedModes`) returns a `Table`;
``print(result.table())`` shows it as text.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .checks import did_you_mean
from .errors import InputError, shown
from .files import save_text
from .units import column_slug


@dataclass(frozen=True, eq=False)
class Table:
    """A small report table: named columns, one dict per row; prints as text, writes CSV/Markdown.

    Parameters
    ----------
    columns : tuple of str
        Column keys, in order.
    rows : list of dict
        One dict per row, keyed by column.
    title : str
        Lines printed above the table.
    formats : dict
        Column key -> format spec for numbers (e.g. ".6f").
    notes : tuple of str
        Lines printed below the table.
    headers : dict
        Column key -> the header printed for it (default: the key).
    widths : dict
        Column key -> smallest printed width.
    missing : str
        What a None or NaN cell prints as (default "-").
    units : dict
        Column key -> the unit of its numbers (e.g. "lbf"), for a column whose key does not say it:
        printed after the header in parentheses, and added to the CSV column name
        (``fx`` -> ``fx_lbf``).
    """

    columns: tuple[str, ...]
    rows: list[dict[str, Any]]
    title: str = ""
    formats: dict[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    headers: dict[str, str] = field(default_factory=dict)
    widths: dict[str, int] = field(default_factory=dict)
    missing: str = "-"
    units: dict[str, str] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, i: int) -> dict[str, Any]:
        return self.rows[i]

    def column(self, name: str) -> np.ndarray:
        """One column as an array (numbers) or an object array (text)."""
        if not isinstance(name, str) or name not in self.columns:
            raise InputError(f"name: no column {shown(name)}{did_you_mean(name, self.columns)} (columns: "
                             f"{', '.join(self.columns)})", field="name", value=name)
        vals = [r[name] for r in self.rows]
        try:
            return np.array(vals, dtype=float)
        except (TypeError, ValueError):
            return np.array(vals, dtype=object)

    def _cells(self) -> list[list[str]]:
        out = []
        for r in self.rows:
            cells = []
            for c in self.columns:
                v = r[c]
                fmt = self.formats.get(c)
                if v is None or (isinstance(v, float) and math.isnan(v)):
                    cells.append(self.missing)
                elif fmt and isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
                    cells.append(format(v, fmt))
                else:
                    cells.append(str(v))
            out.append(cells)
        return out

    def _head(self, c: str) -> str:
        """The printed header of column ``c``: its header (or key), then its unit in parentheses."""
        head = self.headers.get(c, c)
        return f"{head} ({self.units[c]})" if c in self.units else head

    def __str__(self) -> str:
        cells = self._cells()
        heads = [self._head(c) for c in self.columns]
        widths = [max([len(h), self.widths.get(c, 0)] + [len(row[i]) for row in cells])
                  for i, (c, h) in enumerate(zip(self.columns, heads, strict=True))]
        lines = [self.title] if self.title else []
        lines.append("  ".join(h.rjust(w) for h, w in zip(heads, widths, strict=True)))
        lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths, strict=True)) for row in cells]
        if not self.rows:
            lines.append("(none)")
        lines += list(self.notes)
        return "\n".join(lines)

    __repr__ = __str__

    def to_markdown(self) -> str:
        """GitHub-flavoured Markdown table (for a report), headed as the text is (`headers`, with their units)."""
        def cell(text: str) -> str:
            return text.replace("|", "\\|")  # a literal bar (|s|, |Fx|) must not end the cell

        heads = [cell(self._head(c)) for c in self.columns]
        lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(self.columns)]
        lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in self._cells()]
        return "\n".join(([f"**{self.title}**", ""] if self.title else []) + lines + list(self.notes))

    def to_csv(self, path: str | Path | None = None) -> str:
        """Full-precision CSV (one header line: the column keys, each with its unit when `units` gives one)."""
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow([f"{c}_{column_slug(self.units[c])}" if c in self.units else c for c in self.columns])
        for r in self.rows:
            w.writerow([repr(float(r[c])) if isinstance(r[c], (float, np.floating)) else r[c] for c in self.columns])
        text = out.getvalue()
        if path is not None:
            save_text(path, text)
        return text
