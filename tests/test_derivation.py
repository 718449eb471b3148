"""The SymPy derivation against the thesis's printed matrices and the exact segment ODE."""

import mpmath
import numpy as np
import pytest
import sympy as sp

from mykl import derivation as d


def test_thesis_station_matrix_is_appendix_a_g_inverse_a():
    """Eqs. 25-28 solved by SymPy equal thesis Appendix A's G^-1 A, typed in as printed."""
    w2 = d.w**2
    G = sp.Matrix([[1, 0, 0, -d.m * w2], [0, 1, 0, -d.T], [0, 0, 1, 0], [0, 0, d.l, 1]])
    A = sp.Matrix([[1, 0, 0, 0], [d.l, 1, 0, -d.T],
                   [-d.l**2 / (2 * d.EI), -d.l / d.EI, 1 + d.T * d.l**2 / (2 * d.EI), 0],
                   [-d.l**3 / (3 * d.EI), -d.l**2 / (2 * d.EI), d.T * d.l**3 / (3 * d.EI), 1]])
    assert sp.simplify(G.inv() * A - d.thesis_station_matrix()) == sp.zeros(4, 4)


def test_station_matrix_factors_into_point_times_field():
    P = d.point_matrix(d.m * d.w**2)
    assert sp.simplify(P * d.thesis_field_matrix() - d.thesis_station_matrix()) == sp.zeros(4, 4)


@pytest.mark.slow
def test_exact_field_matrix_solves_the_segment_ode():
    """F(l) = exp(A l): F(0) = I and dF/dl = A F, checked on the cosh/sinh form."""
    F = d.exact_field_matrix_hyperbolic()
    A = d.segment_ode_matrix()
    residual = (sp.diff(F, d.l) - A * F).applyfunc(lambda e: sp.simplify(e.rewrite(sp.exp)))
    assert residual == sp.zeros(4, 4)
    assert sp.limit(F[1, 2], d.l, 0) == 0
    A4 = A**4 - (d.T / d.EI) * A**2
    assert sp.simplify(A4) == sp.zeros(4, 4)  # the identity behind the closed form


def test_exact_segment_is_the_tensioned_beam_equation():
    """The deflection row of the exact matrix satisfies EI w'''' - T w'' = 0 along the segment."""
    F = d.exact_field_matrix_hyperbolic()
    w = (F[3, :] * d.STATE_OUT)[0]  # deflection at distance l inboard of the outboard station
    residual = d.EI * sp.diff(w, d.l, 4) - d.T * sp.diff(w, d.l, 2)
    assert sp.simplify(residual.rewrite(sp.exp)) == 0


def test_series_of_exact_gives_thesis_to_first_order():
    """Zeroth order: identical. First order in T: identical in the moment row and the slope column
    (the tension acting through the outboard slope, the thesis's model); the thesis drops the
    O(T l^2/EI) tension corrections of the flexibility block, listed exactly here."""
    zeroth = d.exact_field_series(order=1)
    assert sp.simplify(zeroth - d.thesis_field_matrix().subs(d.T, 0)) == sp.zeros(4, 4)
    first = d.exact_field_series(order=2)
    diff = sp.simplify(first - d.thesis_field_matrix())
    T, l, EI = d.T, d.l, d.EI
    expected = sp.zeros(4, 4)
    expected[1, 2] = T**2 * l**3 / (6 * EI)  # second order: the thesis keeps part of T^2 here
    expected[2, 0] = -T * l**4 / (24 * EI**2)
    expected[2, 1] = -T * l**3 / (6 * EI**2)
    expected[3, 0] = T * l**5 / (120 * EI**2)
    expected[3, 1] = T * l**4 / (24 * EI**2)
    assert sp.simplify(diff - expected) == sp.zeros(4, 4)
    # relative to the zeroth-order entries, each dropped term is O(eps) with eps = T l^2/EI
    for (i, j) in [(2, 0), (2, 1), (3, 0), (3, 1)]:
        ratio = sp.simplify(expected[i, j] / zeroth[i, j] / (T * l**2 / EI))
        assert ratio.is_number and 0 < abs(ratio) < 1


def _mp_exact(T, l, EI):
    """Reference: the cosh/sinh form evaluated in 50-digit arithmetic."""
    F = d.exact_field_matrix_hyperbolic()
    with mpmath.workdps(50):
        vals = {d.T: sp.Float(T, 60), d.l: sp.Float(l, 60), d.EI: sp.Float(EI, 60)}
        return np.array(F.subs(vals).evalf(50).tolist(), dtype=float)


@pytest.mark.parametrize("eps", [1e-14, 1e-8, 1e-3, 0.5, 0.999, 1.001, 4.0, 30.0])
def test_numeric_exact_field_is_accurate_for_small_and_large_tension(eps):
    l, EI = 2.0, 3.0
    T = eps * EI / l**2
    F = d.numeric_field("exact")(T, l, EI)
    ref = _mp_exact(T, l, EI)
    assert np.allclose(F, ref, rtol=1e-14, atol=1e-14 * np.abs(ref).max())


def test_numeric_exact_field_at_zero_tension_is_the_static_beam():
    F = d.numeric_field("exact")(0.0, 2.0, 3.0)
    assert np.all(np.isfinite(F))
    assert np.allclose(F, d.numeric_field("thesis")(0.0, 2.0, 3.0), rtol=0, atol=1e-15)


def test_phi_functions_match_mpmath():
    for e in [0.0, 1e-20, 1e-6, 0.3, 0.99999, 1.0, 1.00001, 7.0, 100.0]:
        x = mpmath.sqrt(mpmath.mpf(e))
        with mpmath.workdps(40):
            c2 = mpmath.mpf(1) / 2 if e == 0 else (mpmath.cosh(x) - 1) / mpmath.mpf(e)
            s3 = mpmath.mpf(1) / 6 if e == 0 else (mpmath.sinh(x) - x) / (mpmath.mpf(e) * x)
        assert d.phi_c2(np.array([e]))[0] == pytest.approx(float(c2), rel=2e-16)
        assert d.phi_s3(np.array([e]))[0] == pytest.approx(float(s3), rel=4e-16)


def test_phi_functions_of_a_complex_argument_match_mpmath():
    """A loss factor makes ``EI (1 + i g)`` and so ``e = T l^2 / EI`` complex (`mykl.response_chain`): the same
    series (below ``|e| = 1``) and closed forms, against 40-digit complex arithmetic."""
    for e in [1e-20j, 1e-6 * (1 - 0.05j), 0.3 * (1 - 0.02j), 0.99 * (1 - 0.5j), 1.5 - 0.3j, 40.0 * (1 - 0.1j)]:
        with mpmath.workdps(40):
            z = mpmath.mpc(e.real, e.imag)
            x = mpmath.sqrt(z)
            c2, s3 = (mpmath.cosh(x) - 1) / z, (mpmath.sinh(x) - x) / (z * x)
        c2_, s3_ = d.phi_pair(np.array([e]))
        for got, want in ((c2_[0], c2), (s3_[0], s3)):
            want = complex(want)
            assert abs(got - want) <= 1e-15 * abs(want), (e, got, want)  # a few ulps of complex arithmetic
        assert d.phi_c2(np.array([e]))[0] == c2_[0] and d.phi_s3(np.array([e]))[0] == s3_[0]


def test_phi_functions_of_an_array_are_those_of_its_entries():
    # a segment set mixing both sides of the series switch (e = 1) is evaluated by masks, one wholly
    # below it without: either way each entry gets its own scalar evaluation's value, bit for bit
    mixed = np.array([[0.0, 0.4, 1.0], [3.0, 0.999, 25.0]])
    below = np.array([0.0, 1e-9, 0.2, 0.9999])
    for phi in (d.phi_c2, d.phi_s3):
        for e in (mixed, below):
            one_by_one = np.array([phi(np.array([v]))[0] for v in e.ravel()]).reshape(e.shape)
            assert np.array_equal(phi(e), one_by_one)
        assert phi(np.array(0.3)).shape == ()


def test_numeric_field_rejects_unknown_kind():
    with pytest.raises(ValueError, match="kind"):
        d.numeric_field("nope")


def _full_series(e, k):
    """`phi_c2` (k = 1) or `phi_s3` (k = 2) below e = 1 as the plain 12-term sum."""
    term = np.full_like(e, 0.5 if k == 1 else 1.0 / 6.0)
    acc = term.copy()
    for j in range(1, 12):
        term *= e
        term /= (2 * j + k) * (2 * j + k + 1)
        acc += term
    return acc


def test_series_leave_out_only_terms_that_cannot_change_the_sum():
    """The series stop where the remaining terms fall below half a unit in the last place: bit for bit
    the full 12 terms, at every magnitude of e below 1."""
    rng = np.random.default_rng(3)
    for exponent in range(-17, 1):
        e = np.concatenate([[0.0], rng.uniform(0.0, 1.0, 50) * min(10.0**exponent, 0.999)])
        c2, s3 = d.phi_pair(e)
        assert np.array_equal(c2, _full_series(e, 1)) and np.array_equal(s3, _full_series(e, 2))
        assert np.array_equal(d.phi_c2(e), c2) and np.array_equal(d.phi_s3(e), s3)


@pytest.mark.parametrize("kind", ["exact", "thesis", "rotation"])
def test_shared_subexpressions_change_no_bit(kind):
    """The matrices evaluated with their repeated subexpressions once equal each entry lambdified alone."""
    rng = np.random.default_rng(5)
    if kind == "rotation":
        matrix, args, values = d.rotation(), (d.beta,), [rng.uniform(-1.0, 1.0, 40)]
    else:
        matrix = d.exact_field_matrix() if kind == "exact" else d.thesis_field_matrix()
        args = (d.T, d.l, d.EI, d.c2, d.s3) if kind == "exact" else (d.T, d.l, d.EI)
        values = [rng.uniform(0.0, 1e5, 40), rng.uniform(0.01, 10.0, 40), 10.0 ** rng.uniform(2, 9, 40),
                  rng.uniform(0.5, 0.6, 40), rng.uniform(0.16, 0.17, 40)][:len(args)]
    alone = [np.broadcast_to(sp.lambdify(args, e, modules="numpy")(*values), (40,)) for e in matrix]
    expected = np.stack(alone, axis=-1).reshape((40,) + matrix.shape)
    assert np.array_equal(d._lambdify_matrix(matrix, args)(*values), expected)
