"""What is wrong with an answer, said without revealing the right one.

`compare` returns ``None`` for a right answer and otherwise a hint: for a number, too high or
too low, or off by a recognisable constant factor (2 pi, 60, 30/pi, 100, 12, g); for a list,
how many values are off or whether they are in the wrong order; for a matrix, which entries
are off and how (wrong sign, missing, should be zero, off by a units factor), or whether the
whole matrix is transposed. Entries are named by their NumPy indices ``[i, j]`` and, with
``labels``, by their row and column quantities.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..checks import RAD_S_TO_RPM

__all__ = ["FACTORS", "compare", "diagnose_matrix", "factor_hint"]

#: constant factors a wrong answer is often off by, and what each one suggests
FACTORS: tuple[tuple[float, str], ...] = (
    (2 * math.pi, "off by a factor 2 pi: rad/s against Hz (cycles per second)?"),
    (60.0, "off by a factor 60: per minute against per second (cpm against Hz)?"),
    (RAD_S_TO_RPM, "off by 30/pi: cpm (RPM) against rad/s?"),
    (100.0, "off by a factor 100: a percentage against a fraction?"),
    (12.0, "off by a factor 12: inches against feet?"),
    (386.088, "off by g: a weight against a mass (divide by g = 386.088 in/s^2)?"),
    (2.0, "off by a factor 2?"),
)

_MAX_LISTED = 4  # matrix entries named in one hint


def factor_hint(ratio: float, factors: dict[float, str] | None = None) -> str | None:
    """The hint for an answer that is ``ratio`` times the right one, if ``ratio`` is a known factor."""
    r = abs(ratio)
    for factor, text in (*(factors or {}).items(), *FACTORS):
        for f, direction in ((factor, "too large"), (1.0 / factor, "too small")):
            if abs(r / f - 1.0) < 2e-2:
                return f"{direction} by a constant factor: {text}"
    return None


def _close(value: np.ndarray, expected: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    """Entrywise closeness; an expected zero accepts rounding relative to the answer's scale."""
    scale = float(np.max(np.abs(expected), initial=0.0))
    return np.isclose(value, expected, rtol=rtol, atol=max(atol, 1e-13 * scale))


def _name(i: int, j: int, labels: Sequence[str]) -> str:
    where = f"[{i}, {j}]"
    if len(labels) > max(i, j):
        where += f" (row {labels[i]}, column {labels[j]})"
    return where


def _entry_problem(v: float, e: float, rtol: float, factors: dict[float, str] | None) -> str:
    if not math.isfinite(v):
        return "is not a finite number"
    if e == 0.0:
        return "should be zero"
    if v == 0.0:
        return "is zero but should not be (a missing term?)"
    if math.isclose(v, -e, rel_tol=max(rtol, 1e-6)):
        return "has the wrong sign"
    hint = factor_hint(v / e, factors)
    if hint is not None:
        return "is " + hint
    return "is too high" if v > e else "is too low"


def diagnose_matrix(value: np.ndarray, expected: np.ndarray, rtol: float, atol: float,
                    labels: Sequence[str] = (), factors: dict[float, str] | None = None) -> str | None:
    """None if ``value`` matches ``expected`` entrywise, else which entries are off and how."""
    ok = _close(value, expected, rtol, atol)
    if ok.all():
        return None
    if value.shape[0] == value.shape[1] and _close(value, expected.T, rtol, atol).all():
        return ("Your matrix is the transpose of the right one: row i holds the relation for the i-th "
                "quantity of the inboard state, column j the contribution of the j-th outboard one.")
    with np.errstate(all="ignore"):
        ratio = value / expected
    finite = ratio[np.isfinite(ratio) & (expected != 0)]
    if finite.size > 1 and np.allclose(finite, finite[0], rtol=1e-6) and not ok[expected != 0].any():
        hint = factor_hint(float(finite[0]), factors)
        if hint is not None:
            return f"Every entry is {hint}"
    bad = np.argwhere(~ok)
    listed = []
    for i, j in bad[:_MAX_LISTED]:
        problem = _entry_problem(float(value[i, j]), float(expected[i, j]), rtol, factors)
        listed.append(f"entry {_name(int(i), int(j), labels)} {problem}")
    more = f" (and {len(bad) - _MAX_LISTED} more)" if len(bad) > _MAX_LISTED else ""
    return f"{len(bad)} of {value.size} entries are off: " + "; ".join(listed) + more + "."


def _diagnose_values(a: np.ndarray, e: np.ndarray, unit: str, factors: dict[float, str] | None) -> str:
    """Hint for a wrong number or list of numbers."""
    with np.errstate(all="ignore"):
        ratio = a / e
    finite = ratio[np.isfinite(ratio) & (ratio != 0)]
    if finite.size and np.allclose(finite, finite[0], rtol=2e-2):
        hint = factor_hint(float(finite[0]), factors)
        if hint is not None:
            return f"Your answer is {hint}"
        if float(finite[0]) < 0:
            return "The sign is wrong."
    if a.size > 1 and np.allclose(np.sort(a), np.sort(e), rtol=1e-3):
        return "The right values, in the wrong order."
    if a.size == 1:
        word = "too high" if float(a[0]) > float(e[0]) else "too low"
        return f"Your answer is {word}" + (f" (it should be in {unit})." if unit else ".")
    bad = int(np.count_nonzero(~np.isclose(a, e, rtol=1e-3)))
    return f"{bad} of {a.size} values are off."


def compare(value: Any, expected: Any, *, rtol: float = 1e-3, atol: float = 0.0, unit: str = "",
            labels: Sequence[str] = (), factors: dict[float, str] | None = None) -> str | None:
    """None if ``value`` is the ``expected`` answer within the tolerances, else a hint.

    Strings and booleans compare as case-insensitive text; everything else as numbers (scalars,
    lists, matrices). The hint never contains the expected value.
    """
    if isinstance(expected, (str, bool)) or isinstance(value, (str, bool)):
        ok = str(value).strip().lower() == str(expected).strip().lower()
        return None if ok else "That is not the expected choice."
    try:
        a = np.asarray(value)
        if a.dtype.kind == "c":  # a float conversion would keep the real part only
            if np.any(a.imag != 0):
                return "Your answer has an imaginary part; give a real number (or a list or array of them)."
            a = a.real
        a = np.asarray(a, dtype=float)
        e = np.asarray(expected, dtype=float)
    except (TypeError, ValueError):
        return "Give a number (or a list or array of numbers)."
    if e.ndim == 2 and a.shape != e.shape:
        return f"Expected a {e.shape[0]} x {e.shape[1]} matrix, got an array of shape {a.shape}."
    if a.size != e.size:
        return f"Expected {e.size} value{'s' if e.size != 1 else ''}, got {a.size}."
    a = a.reshape(e.shape)
    if e.ndim == 2:
        return diagnose_matrix(a, e, rtol, atol, labels, factors)
    if not np.all(np.isfinite(a)):
        return "Your answer is not a finite number (nan or inf)."
    if bool(np.all(np.isclose(a, e, rtol=rtol, atol=atol))):
        return None
    return _diagnose_values(a.ravel(), e.ravel(), unit, factors)
