"""Checking the workbook's exercises without showing their answers.

A check cell in a notebook reads ``check("01.lag_per_rev", answer)``: the expected value is
computed at run time by a function registered under that key in one of the chapter modules
of this package (``mykl/exercises/ch01.py``, ...), never written in the notebook. A wrong
answer gets a hint (too high or too low, off by a factor 2 pi, per rev against cpm, a wrong
sign in a named matrix entry, a known mistake ...) and the right one is never printed.

Register an exercise with the `exercise` decorator::

    @exercise("01.lag_per_rev", rtol=1e-3, unit="per rev")
    def _():
        return sdof.lag_per_rev(sdof.uniform_offset_ratio(0.05))

Two extensions:

* ``inputs=[{...}, ...]``: the answer is the student's *function*; it is called with each set
  of keyword arguments and compared with the registered function called with the same ones
  (the build-it-yourself chapter checks the student's point matrix, field matrix, ... so).
* ``mistakes={"hint": fn, ...}``: functions (same arguments) computing what a typical mistake
  gives; a wrong answer that matches one gets that hint.

Matrices are diagnosed entry by entry (`mykl.exercises.diagnose`): which entries are off, and
how (sign, missing, should be zero, a units factor), with the rows and columns named by
``labels``. A function that returns ``None`` or raises ``NotImplementedError`` (an untouched
stub) counts as not attempted, so a student edition runs top to bottom.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..checks import did_you_mean
from ..errors import InputError, shown
from .diagnose import compare

__all__ = ["Exercise", "Feedback", "attempts", "check", "exercise", "grade", "registry"]


@dataclass(frozen=True)
class Exercise:
    """One checked exercise: a key, the function that computes its answer, and how it is compared.

    Attributes
    ----------
    key : str
        ``"<chapter>.<name>"``, e.g. ``"03.point_matrix"``.
    expected : callable
        Computes the expected value (called with each of ``inputs`` if there are any).
    rtol, atol : float
        Tolerances of the comparison (relative; absolute, in the answer's unit).
    unit : str
        The answer's unit, named in the "too high / too low" hints.
    inputs : tuple of dict
        Keyword arguments for a function answer (empty: the answer is a value).
    mistakes : tuple of (str, callable)
        Hints for known wrong answers, and the functions computing those wrong answers.
    labels : tuple of str
        Names of a matrix answer's rows and columns (e.g. the state ``S, M, theta, Z``).
    """

    key: str
    expected: Callable[..., Any]
    rtol: float = 1e-3
    atol: float = 0.0
    unit: str = ""
    inputs: tuple[dict[str, Any], ...] = ()
    mistakes: tuple[tuple[str, Callable[..., Any]], ...] = ()
    labels: tuple[str, ...] = ()


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer: ``status`` is 'correct', 'wrong' or 'not attempted'."""

    key: str
    status: str
    hint: str = ""

    @property
    def correct(self) -> bool:
        return self.status == "correct"

    def __str__(self) -> str:
        if self.status == "correct":
            return f"{self.key}: correct"
        if self.status == "not attempted":
            return f"{self.key}: not attempted yet (replace None or ... with your answer and run the cell again)"
        return f"{self.key}: not quite. {self.hint}".rstrip()


_REGISTRY: dict[str, Exercise] = {}
_ATTEMPTS: dict[str, str] = {}
_LOADED = False


def exercise(key: str, *, rtol: float = 1e-3, atol: float = 0.0, unit: str = "",
             inputs: Sequence[Mapping[str, Any]] | None = None, mistakes: Mapping[str, Callable] | None = None,
             labels: Sequence[str] | None = None) -> Callable:
    """Decorator registering the function that computes the answer of exercise ``key``.

    Parameters
    ----------
    key : str
        ``"<chapter>.<name>"``; registering a key twice is an error.
    rtol, atol : float
        Relative and absolute tolerance of the comparison.
    unit : str
        The answer's unit (named in hints).
    inputs : list of dict, optional
        If given, the answer is a function, called with each dict as keyword arguments.
    mistakes : dict, optional
        ``{hint: fn}``: an answer matching ``fn`` (called like the expected function) gets ``hint``.
    labels : list of str, optional
        Row/column names of a square matrix answer.
    """

    def register(fn: Callable[..., Any]) -> Callable[..., Any]:
        if key in _REGISTRY:
            raise ValueError(f"exercise {key!r} is registered twice")
        _REGISTRY[key] = Exercise(key, fn, rtol, atol, unit, tuple(dict(i) for i in inputs or ()),
                                  tuple((mistakes or {}).items()), tuple(labels or ()))
        return fn

    return register


def registry() -> dict[str, Exercise]:
    """Every registered exercise, by key (loads the chapter modules ``ch*.py`` of this package once)."""
    global _LOADED
    if not _LOADED:
        for info in pkgutil.iter_modules(__path__):
            if info.name.startswith("ch"):
                importlib.import_module(f"{__name__}.{info.name}")
        _LOADED = True
    return dict(_REGISTRY)


def attempts() -> dict[str, str]:
    """The latest status ('correct', 'wrong', 'not attempted') of every exercise checked in this session."""
    return dict(_ATTEMPTS)


def _shown_inputs(inputs: Mapping[str, Any]) -> str:
    parts = []
    for name, value in inputs.items():
        text = getattr(value, "name", "") or (f"{value:g}" if isinstance(value, (int, float)) else type(value).__name__)
        parts.append(f"{name}={text}")
    return ", ".join(parts)


def _mistake(ex: Exercise, value: Any, args: Mapping[str, Any]) -> str | None:
    """The hint of the first known mistake that ``value`` matches, else None."""
    for text, wrong in ex.mistakes:
        try:
            if compare(value, wrong(**args), rtol=max(ex.rtol, 1e-6), atol=ex.atol) is None:
                return text
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            continue
    return None


def _grade_value(ex: Exercise, value: Any, expected: Any, args: Mapping[str, Any],
                 factors: dict[float, str] | None = None) -> str | None:
    """None if ``value`` is right, else the hint (a known mistake's first, then the diagnosis)."""
    hint = compare(value, expected, rtol=ex.rtol, atol=ex.atol, unit=ex.unit, labels=ex.labels, factors=factors)
    if hint is None:
        return None
    return _mistake(ex, value, args) or hint


def _grade_function(ex: Exercise, fn: Any) -> Feedback:
    if not callable(fn):
        return Feedback(ex.key, "wrong", "Give your function itself (its name, without calling it).")
    for args in ex.inputs:
        try:
            value = fn(**args)
        except NotImplementedError:
            return Feedback(ex.key, "not attempted")
        except Exception as exc:  # the student's code failed: say how, do not crash the notebook
            return Feedback(ex.key, "wrong", f"Your function raised {type(exc).__name__}: {exc} "
                                             f"(called with {_shown_inputs(args)}).")
        if value is None or value is Ellipsis:
            return Feedback(ex.key, "not attempted")
        hint = _grade_value(ex, value, ex.expected(**args), args)
        if hint is not None:
            return Feedback(ex.key, "wrong", f"With {_shown_inputs(args)}: {hint}")
    return Feedback(ex.key, "correct")


def grade(key: str, answer: Any, *, hints: dict[float, str] | None = None) -> Feedback:
    """Compare ``answer`` with the registered exercise ``key``; return the `Feedback` (never the answer).

    ``hints`` maps extra constant factors to hint texts (a wrong answer off by that factor gets it).
    """
    ex = registry().get(key) if isinstance(key, str) else None
    if hints is not None and (not isinstance(hints, dict) or not all(isinstance(k, (int, float)) and
                                                                     isinstance(v, str) for k, v in hints.items())):
        raise InputError(f"hints: {shown(hints)[:60]} is not a dict of {{factor: hint text}}", field="hints",
                         value=hints)
    if ex is None:
        known = sorted(registry())
        raise InputError(f"key: no exercise {shown(key)}{did_you_mean(key, known)} (known: {', '.join(known)})",
                         field="key", value=key)
    if answer is None or answer is Ellipsis:
        fb = Feedback(key, "not attempted")
    elif ex.inputs:
        fb = _grade_function(ex, answer)
    else:
        hint = _grade_value(ex, answer, ex.expected(), {}, hints)
        fb = Feedback(key, "correct" if hint is None else "wrong", hint or "")
    _ATTEMPTS[key] = fb.status
    return fb


def check(key: str, answer: Any, *, hints: dict[float, str] | None = None) -> None:
    """Check an exercise answer in a notebook: print the verdict, raise AssertionError if wrong.

    ``None`` (or ``...``, or a function stub returning ``None``) means not attempted yet: a
    reminder is printed and nothing is raised, so a student edition runs top to bottom.
    Returns nothing (a notebook cell ending in ``check(...)`` shows only the verdict); use
    `grade` for the `Feedback` object.
    """
    fb = grade(key, answer, hints=hints)
    print(fb)
    if fb.status == "wrong":
        raise AssertionError(str(fb))
