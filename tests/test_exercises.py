"""The workbook's answer checker: right answers pass, wrong ones get the right hint, none is revealed.

The build-it-yourself chapter's expected values come from mykl's own pieces (`mykl.derivation`
matrices, `mykl.solve` roots); the independent check here is a hand-written loop (SciPy's
``expm`` for the tensioned segment, NumPy products) that must reproduce `mykl.solve` to 1e-9.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

import mykl
from mykl.exercises import ch03, check, exercise, grade, registry
from mykl.exercises.diagnose import compare, factor_hint

# --------------------------------------------------------------------------- scalar answers


@pytest.fixture(scope="module")
def toy() -> str:
    key = "99.toy"
    if key not in registry():
        exercise(key, rtol=1e-3, unit="cpm", mistakes={"That is the thesis value.": lambda: 212.94})(
            lambda: 208.4913)
    return key


def test_right_answer_accepted_within_tolerance(toy: str) -> None:
    assert grade(toy, 208.4913).correct
    assert grade(toy, 208.4913 * (1 + 5e-4)).correct
    assert not grade(toy, 208.4913 * (1 + 2e-3)).correct


@pytest.mark.parametrize("factor, words", [
    (2 * math.pi, "2 pi"), (1 / (2 * math.pi), "2 pi"), (60.0, "factor 60"), (math.pi / 30, "30/pi"),
    (100.0, "percentage"), (12.0, "inches against feet"), (0.5, "factor 2")])
def test_factor_hints(toy: str, factor: float, words: str) -> None:
    fb = grade(toy, 208.4913 * factor)
    assert fb.status == "wrong" and words in fb.hint
    assert ("too large" in fb.hint) == (factor > 1)


def test_too_high_too_low_and_sign(toy: str) -> None:
    assert "too high" in grade(toy, 230.0).hint and "cpm" in grade(toy, 230.0).hint
    assert "too low" in grade(toy, 190.0).hint
    assert "sign" in grade(toy, -208.4913).hint


def test_known_mistake_gets_its_hint(toy: str) -> None:
    assert grade(toy, 212.94).hint == "That is the thesis value."


def test_no_hint_reveals_the_answer(toy: str) -> None:
    for answer in (0.0, 1.0, 230.0, 208.4913 * 60, -208.4913, [1.0, 2.0], "abc"):
        fb = grade(toy, answer)
        assert "208.4" not in str(fb) and "208.5" not in str(fb)


def test_not_attempted_does_not_raise(toy: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert check(toy, None) is None
    assert "not attempted yet" in capsys.readouterr().out
    check(toy, ...)
    with pytest.raises(AssertionError, match="too high"):
        check(toy, 300.0)
    check(toy, 208.4913)
    assert "correct" in capsys.readouterr().out


def test_lists_order_count_and_choices() -> None:
    assert compare([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]) is None
    assert "wrong order" in compare([3.0, 1.0, 2.0], [1.0, 2.0, 3.0])
    assert "Expected 3 values, got 2" in compare([1.0, 2.0], [1.0, 2.0, 3.0])
    assert "1 of 3 values" in compare([1.0, 2.5, 3.0], [1.0, 2.0, 3.0])
    assert compare("Flap", "flap") is None and compare("lag", "flap") is not None
    assert "number" in compare("twelve", 12.0) or compare("twelve", 12.0) is not None
    assert "finite" in compare(float("nan"), 1.0)
    assert factor_hint(1.0) is None


def test_a_complex_answer_is_right_only_without_an_imaginary_part() -> None:
    """Converting to float would keep the real part: x + 5j was graded as x."""
    assert compare(2.0 + 5.0j, 2.0) is not None and "imaginary" in compare(2.0 + 5.0j, 2.0)
    assert compare(np.array([1.0, 2.0]) + 1e-3j, [1.0, 2.0]) is not None
    assert compare(np.complex128(2.0), 2.0) is None and compare([1.0 + 0j, 2.0], [1.0, 2.0]) is None
    expected = registry()["01.lag_per_rev"].expected()
    assert grade("01.lag_per_rev", expected).correct
    assert not grade("01.lag_per_rev", expected + 0.5j).correct


def test_unknown_key_names_the_known_ones() -> None:
    with pytest.raises(mykl.InputError, match="03.point_matrix") as info:
        grade("no.such", 1.0)
    assert info.value.field == "key"
    with pytest.raises(mykl.InputError, match="did you mean '03.point_matrix'"):
        grade("03.point_matrx", 1.0)


# --------------------------------------------------------------------------- matrices

LABELS = ("S", "M", "theta", "Z")


def test_matrix_entries_diagnosed() -> None:
    E = np.array([[1.0, 0.0, 0.0, 0.0], [20.0, 1.0, -3.0e4, 0.0], [-4e-7, -4e-8, 1.0, 0.0], [2e-6, 4e-7, -20.0, 1.0]])
    assert compare(E.copy(), E, rtol=1e-10, labels=LABELS) is None
    bad = E.copy()
    bad[1, 2] *= -1
    assert "entry [1, 2] (row M, column theta) has the wrong sign" in compare(bad, E, rtol=1e-10, labels=LABELS)
    bad = E.copy()
    bad[1, 2] = 0.0
    assert "is zero but should not be" in compare(bad, E, rtol=1e-10, labels=LABELS)
    bad = E.copy()
    bad[0, 3] = 5.0
    assert "entry [0, 3] (row S, column Z) should be zero" in compare(bad, E, rtol=1e-10, labels=LABELS)
    assert "transpose" in compare(E.T, E, rtol=1e-10)
    assert "Every entry is too large by a constant factor: off by a factor 12" in compare(12 * E, E, rtol=1e-10)
    assert "4 x 4 matrix" in compare(np.eye(3), E)


# --------------------------------------------------------------------------- chapter 3: the student's own loop

def _point(m, w):
    P = np.eye(4)
    P[0, 3] = m * w**2
    return P


def _exact(T, l, EI):
    A = np.array([[0, 0, 0, 0], [1, 0, -T, 0], [0, -1 / EI, 0, 0], [0, 0, -1, 0]], dtype=float)
    return expm(A * l)


def _thesis(T, l, EI):  # Eqs. 26-28 solved for the inboard state, by hand
    e = T * l**2 / EI
    return np.array([[1, 0, 0, 0], [l + T * l**3 / (6 * EI), 1 + e / 2, -T * l - T**2 * l**3 / (6 * EI), 0],
                     [-l**2 / (2 * EI), -l / EI, 1 + e / 2, 0],
                     [l**3 / (6 * EI), l**2 / (2 * EI), -l - T * l**3 / (6 * EI), 1]])


def _blade_matrix(blade, rpm, w, field=_exact, order="right", ei_shift=1):
    Om = rpm * math.pi / 30
    r, m, ei = blade.radius, blade.mass, blade.ei_flat
    B, T = _point(m[-1], w), 0.0
    for k in range(len(r) - 2, -1, -1):
        T += m[k + 1] * r[k + 1] * Om**2
        step = _point(m[k], w) @ field(T, r[k + 1] - r[k], ei[k + ei_shift])
        B = step @ B if order == "right" else B @ step
    return B


def _det(blade, rpm, w, **kw):
    return np.linalg.det(_blade_matrix(blade, rpm, w, **kw)[np.ix_([1, 3], [2, 3])])


def _first(blade, rpm, **kw):
    Om = rpm * math.pi / 30
    w = np.linspace(0.02 * Om, 4 * Om, 200)
    g = np.array([_det(blade, rpm, x, **kw) for x in w])
    k = np.flatnonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]
    from scipy.optimize import brentq

    return brentq(lambda x: _det(blade, rpm, x, **kw), w[k], w[k + 1], xtol=1e-13, rtol=1e-15) * 30 / math.pi


@pytest.mark.slow
def test_ch03_steps_accept_a_correct_solution() -> None:
    assert grade("03.point_matrix", _point).correct
    assert grade("03.thesis_field", _thesis).correct
    assert grade("03.exact_field", _exact).correct
    assert grade("03.blade_matrix", _blade_matrix).correct
    assert grade("03.boundary_determinant", _det).correct
    assert grade("03.first_frequency", _first).correct


def test_ch03_stubs_are_not_attempted() -> None:
    def stub(*args, **kwargs):
        ...

    def unfinished(*args, **kwargs):
        raise NotImplementedError

    for key in ("03.point_matrix", "03.exact_field", "03.blade_matrix", "03.first_frequency"):
        assert grade(key, stub).status == "not attempted"
        assert grade(key, unfinished).status == "not attempted"
    crash = grade("03.point_matrix", lambda m, w: np.eye(4)[m])
    assert crash.status == "wrong" and "raised IndexError" in crash.hint


def test_ch03_point_matrix_mistakes() -> None:
    assert "wrong sign" in grade("03.point_matrix", lambda m, w: _point(-m, w)).hint
    assert "transpose" in grade("03.point_matrix", lambda m, w: _point(m, w).T).hint
    assert "squared" in grade("03.point_matrix", lambda m, w: _point(m, math.sqrt(w))).hint
    assert "entry [0, 3] (row S, column Z)" in grade("03.point_matrix", lambda m, w: _point(m, 2 * w)).hint


def test_ch03_field_matrix_mistakes() -> None:
    assert "tension terms are missing" in grade("03.thesis_field", lambda T, l, EI: _thesis(0.0, l, EI)).hint

    def sign(T, l, EI):
        F = _thesis(T, l, EI)
        F[1, 2] *= -1
        return F

    assert "entry [1, 2] (row M, column theta) has the wrong sign" in grade("03.thesis_field", sign).hint
    assert "tension is missing" in grade("03.exact_field", lambda T, l, EI: _exact(0.0, l, EI)).hint
    assert "first-order" in grade("03.exact_field", _thesis).hint
    assert "exp(A^T l)" in grade("03.exact_field", lambda T, l, EI: _exact(T, l, EI).T).hint


def test_ch03_loop_mistakes() -> None:
    assert "wrong order" in grade("03.blade_matrix", lambda **a: _blade_matrix(**a, order="left")).hint
    assert "outboard station" in grade("03.blade_matrix", lambda **a: _blade_matrix(**a, ei_shift=0)).hint
    assert "first-order" in grade("03.blade_matrix", lambda **a: _blade_matrix(**a, field=_thesis)).hint
    assert "sign is flipped" in grade("03.boundary_determinant", lambda **a: -_det(**a)).hint
    assert "rad/s" in grade("03.first_frequency", lambda blade, rpm: _first(blade, rpm) * math.pi / 30).hint


@pytest.mark.slow
def test_ch03_h3_loop_reproduces_solve() -> None:
    """An independent 20-line loop gives the H-3's first flap frequency of mykl.solve to 1e-9."""
    h3 = mykl.h3()
    mine = _first(h3, 203.0)
    assert math.isclose(mine, mykl.solve(h3, 203.0, axis="flatwise", modes=1).cpm[0], rel_tol=1e-9)
    assert grade("03.h3_first_flap", mine).correct
    assert "inboard station's stiffness" in grade("03.h3_first_flap", _first(h3, 203.0, ei_shift=0)).hint
    assert "thesis's number" in grade("03.h3_first_flap", ch03.first_frequency(h3, 203.0, tip_mass=False)).hint
    # the thesis's published 212.94 cpm is the tip-mass defect, not the first-order segments
    thesis = mykl.solve(h3, 203.0, axis="flatwise", modes=1, convention="thesis").cpm[0]
    assert math.isclose(ch03.first_frequency(h3, 203.0, tip_mass=False, kind="thesis"), thesis, rel_tol=1e-8)


def test_every_registered_exercise_computes() -> None:
    """Every chapter module's expected values evaluate (no stub registered as an exercise)."""
    for key, ex in registry().items():
        if key.startswith("99.") or ex.inputs:
            continue
        value = np.asarray(ex.expected(), dtype=float) if not isinstance(ex.expected(), str) else None
        assert value is None or np.all(np.isfinite(value)), key
