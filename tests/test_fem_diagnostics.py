"""The finite-element cross-check is accurate where it answers and says so where it cannot.

- The flap rotation about a hinge on the rotation axis is an exact mode at 1/rev for any mass
  distribution (it strains nothing; the centrifugal restoring moment is Omega^2 times its moment of
  inertia about the axis), so `mykl.fem` takes it as known: the blade hypothesis found (hinge on the
  axis, a slow rotation, segments from 0.0038 to 0.49 of the span) came out 4 times too high.
- The same rigid mode with the distributed mass model and point masses checks the tension of the
  distributed model (the point masses pull on the whole segment inboard of them).
- A mode the assembly cannot resolve (below its rounding floor, not known exactly) is named in an
  `IllConditionedWarning` with ``.modes``.
- A repeated root (equal flatwise and edgewise stiffness, no twist: a coupled analysis has each
  frequency twice) is answered, not refused as a missed mode.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import mykl
import mykl.fem as fem

#: the blade hypothesis's shrinker found for the extreme-magnitude property test (SI, unit scale)
STEPS = [0.0, 0.00380952, 0.00761905, 0.01142857, 0.0152381, 0.01904762, 0.02285714, 0.51047619, 0.51238095, 1.0]
SLOW_RPM = 0.0006752372371178296  # Omega = 7.07e-5 rad/s against a bending scale of ~1 rad/s


def _unequal(offset: float = 0.0) -> mykl.Blade:
    ei = np.r_[np.ones(9), 0.5]
    return mykl.Blade(radius=np.array(STEPS) + offset, mass=np.full(10, 0.1), ei_flat=ei, ei_edge=3 * ei,
                      root="hinged", units="si", hinge_offset=offset)


def _solve(*args, **kwargs):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", fem.IllConditionedWarning)
        result = fem.solve(*args, **kwargs)
    return result, [w.message for w in caught if issubclass(w.category, fem.IllConditionedWarning)]


@pytest.mark.parametrize("eps", [1, 2, 8])
@pytest.mark.parametrize("mass", ["lumped", "distributed"])
def test_the_rotation_about_a_hinge_on_the_axis_is_exactly_one_per_rev(eps, mass):
    blade = _unequal()
    omega = SLOW_RPM * math.pi / 30
    tm = mykl.solve(blade, SLOW_RPM, modes=3).omega
    assert tm[0] == pytest.approx(omega, rel=1e-12)  # the transfer matrix agrees with the closed form
    fe, warned = _solve(blade, SLOW_RPM, modes=3, elements_per_segment=eps, mass=mass)
    assert fe.omega[0] == pytest.approx(omega, rel=1e-12)
    assert not any(w.modes for w in warned)  # nothing left unresolved
    if mass == "lumped":  # the elastic modes: the lumped FE converges to the transfer matrix (O(h^4))
        np.testing.assert_allclose(fe.omega[1:], tm[1:], rtol=1e-6)


@pytest.mark.parametrize("axis", ["flatwise", "coupled"])
def test_the_distributed_tension_includes_the_point_masses(axis):
    blade = mykl.Blade(radius=np.linspace(0, 1, 6), mass=[0, .2, .3, .1, .2, .15], ei_flat=[1, 2, 1, 3, 1, 1],
                       ei_edge=[5] * 6, root="hinged", units="si", hinge_offset=0.0, twist=np.linspace(0, -20, 6))
    extra = [0, 0, .5, 0, 0, .3]
    model = fem.build(blade, 60.0, axis, elements_per_segment=3, mass="distributed", point_masses=extra)
    v = np.zeros((model.n, 1))
    nodes = np.arange(model.mesh.nodes.size) * model.nd
    v[nodes, 0], v[nodes + 1, 0] = model.mesh.nodes, 1.0
    # the rigid flap rotation's energy-form Rayleigh quotient is Omega^2 exactly (it was 0.932 Omega^2)
    assert model.rayleigh(v)[0] == pytest.approx(model.Om**2, rel=1e-12)
    fe = fem.solve(blade, 60.0, axis, modes=3, elements_per_segment=3, mass="distributed", point_masses=extra)
    assert np.count_nonzero(np.isclose(fe.omega, model.Om, rtol=1e-12)) == 1


def test_a_mode_below_the_assemblys_resolution_is_named():
    # a hinge just off the axis: the rigid flap mode is no longer known exactly, and at this speed
    # its w^2 (~5e-9) is far below the rounding floor of 8 elements per segment (~6 rad^2/s^2)
    blade = _unequal(1e-6)
    tm = mykl.solve(blade, SLOW_RPM, modes=3).omega
    fe, warned = _solve(blade, SLOW_RPM, modes=3, elements_per_segment=8)
    declared = {k for w in warned for k in w.modes}
    assert declared == {1}
    with pytest.warns(fem.IllConditionedWarning, match="stiffness ratio"):  # and its segments are very unequal
        model = fem.build(blade, SLOW_RPM, elements_per_segment=8)
    assert tm[0] ** 2 < 1e-6 * model.rounding
    # the modes it does vouch for agree with the transfer matrix (FE discretisation error ~1e-9)
    np.testing.assert_allclose(fe.omega[1:], tm[1:], rtol=1e-6)


@pytest.mark.parametrize("modes", [4, 5, 6])
@pytest.mark.parametrize("mass", ["lumped", "distributed"])
def test_repeated_roots_are_answered_not_refused(modes, mass):
    blade = mykl.Blade.uniform(1.0, 1.0, 1.0, segments=20)  # ei_edge = ei_flat, no twist
    flat = fem.solve(blade, 0.0, "flatwise", modes=3, elements_per_segment=4, mass=mass).omega
    coupled = fem.solve(blade, 0.0, "coupled", modes=modes, elements_per_segment=4, mass=mass).omega
    np.testing.assert_allclose(coupled, np.repeat(flat, 2)[:modes], rtol=1e-10)
    tm = mykl.solve(blade, 0.0, "flatwise", modes=3).omega
    if mass == "lumped":
        np.testing.assert_allclose(flat, tm, rtol=1e-9)


@pytest.mark.parametrize("stations", [2, 3])
def test_a_model_with_as_many_modes_as_mass_dofs_keeps_its_known_mode(stations):
    blade = mykl.Blade(radius=np.linspace(0, 1, stations), mass=[0] + [1] * (stations - 1), ei_flat=[1] * stations,
                       root="hinged", units="si", hinge_offset=0.0)
    fe = fem.solve(blade, 30.0, modes=stations - 1)
    assert fe.omega[0] == pytest.approx(math.pi, rel=1e-12)  # 30 RPM: Omega = pi rad/s
    np.testing.assert_allclose(fe.omega, mykl.solve(blade, 30.0, modes=stations - 1).omega, rtol=1e-4)


# ---------------------------------------------------------------- the completeness count at any size
def _matrices(blade, rpm, axis, eps, mass="lumped"):
    model = fem.build(blade, rpm, axis, elements_per_segment=eps, mass=mass)
    f = model.free
    return model, model.K[f][:, f], model.M[f][:, f]


@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
@pytest.mark.parametrize("mass", ["lumped", "distributed"])
def test_the_banded_count_is_sylvesters_inertia(axis, mass):
    from mykl.inertia import negative_eigenvalues

    rng = np.random.default_rng(7)
    _, K, M = _matrices(mykl.h3(), 203.0, axis, 1, mass)
    w2, _ = fem.build(mykl.h3(), 203.0, axis, elements_per_segment=1, mass=mass).eig(6)
    for sigma in np.r_[w2 * (1 - 1e-6), w2 * (1 + 1e-6), rng.uniform(-w2[5], 2 * w2[5], 8)]:
        A = K - sigma * M
        # the definition: the number of negative eigenvalues of the symmetric matrix (dense reference)
        assert negative_eigenvalues(A, 0) == np.count_nonzero(np.linalg.eigvalsh(A.toarray()) < 0), sigma


def test_large_models_are_checked_too():
    from mykl.fem.eigen import DENSE_COUNT_LIMIT, _check_complete
    from mykl.inertia import negative_eigenvalues

    blade = mykl.h3()
    model, K, M = _matrices(blade, 203.0, "flatwise", 48)
    assert K.shape[0] > DENSE_COUNT_LIMIT  # 1920 free dofs: not counted before
    tm = mykl.solve(blade, 203.0, modes=5).omega ** 2  # the transfer matrix's own (Wittrick-Williams) count
    assert negative_eigenvalues(K - 0.5 * (tm[3] + tm[4]) * M, 0) == 4
    w2, _ = model.eig(5)
    _check_complete(K, M, w2, 5)  # the right set passes
    with pytest.raises(mykl.InputError, match="finds 5 below mode 4"):  # a set that skipped mode 4 does not
        _check_complete(K, M, np.delete(w2, 3), 4)


def test_too_many_elements_per_segment_are_named_as_the_cause():
    """Subdividing every H-3 segment 1000 times (19000 elements) leaves the assembly too few digits to count its
    modes: the refusal names elements_per_segment, whose fix (fewer) is the user's, not the blade's stations; at
    200 per segment the FE still agrees with the lumped model it converges to (mykl.solve, 4th order in h)."""
    with pytest.raises(mykl.InputError) as info:
        fem.solve("h3", elements_per_segment=1000, modes=3)
    assert info.value.field == "elements_per_segment" and "fewer elements per segment" in str(info.value)
    fine = fem.solve("h3", elements_per_segment=200, modes=3).omega
    np.testing.assert_allclose(fine, mykl.solve("h3", modes=3).omega, rtol=1e-8)


def test_modes_confirmed_only_to_a_percent_are_named_with_their_uncertainty():
    """A twisted blade whose segment stiffnesses span four decades, with a 6 mm segment, cut into 8 elements per
    segment: the assembly's rounding floor (4e4 rad^2/s^2) lies far above the two lowest w^2 (3 and 17), the
    polish cannot run there, and the answer is off by 0.4 % in frequency against the exact lumped model
    (`mykl.solve`; the lumped FE is exact at rest, and one element per segment agrees to 1e-9). The warning
    about the assembly alone estimated 4e-7; the modes themselves are named with their measured uncertainty,
    which bounds their actual error (or, should the rounding tip the count, the model is refused)."""
    r = np.array([0.0, 0.2657706305382508, 0.8377019047556409, 2.8493640673215017, 3.0913175904095187,
                  3.249826083613274, 3.4278660331344706, 3.7324555739427496, 4.249114798421098, 4.605867318786798,
                  4.611513258159793, 5.549150266830683, 5.663775144896702])
    m = np.array([0.0, 0.0, 0.9636504739911668, 0.8639185805600174, 0.0, 0.0, 0.288441923546376, 1.308826359306074,
                  2.020031657261915, 0.830765400173371, 0.0, 1.8083949125066945, 0.22682971022081122])
    ei = np.array([290342.8054169857, 131.96510812474855, 6773.30059976801, 2976.229332704349, 231874.78270186848,
                   58690.617882887615, 12125.412721352503, 441.56384114332593, 53749.51917503971, 383614.7356886694,
                   127787.39664148763, 738697.4806506158, 23188.466746350106])
    blade = mykl.Blade(radius=r, mass=m, ei_flat=ei, ei_edge=5.59708315507872 * ei, units="si",
                       twist=np.linspace(0.0, -22.319754977130657, 13))
    exact = mykl.solve(blade, 0.0, "coupled", modes=2).omega
    one, warned_one = _solve(blade, 0.0, "coupled", modes=2, mass="lumped", elements_per_segment=1)
    np.testing.assert_allclose(one.omega, exact, rtol=1e-9)
    assert not any(w.modes for w in warned_one)
    try:  # so near the edge that another BLAS's rounding may tip the completeness count: then it refuses
        fe, warned = _solve(blade, 0.0, "coupled", modes=2, mass="lumped", elements_per_segment=8)
    except mykl.InputError as exc:
        assert exc.field in ("elements_per_segment", "radius")
        return
    error = np.abs(fe.omega**2 / exact**2 - 1)
    assert error.max() > 1e-3  # the answer is indeed poor
    named = [w for w in warned if w.modes]
    assert len(named) == 1 and named[0].modes == (1, 2) and "confirmed only" in str(named[0])
    model = fem.build(blade, 0.0, "coupled", mass="lumped", elements_per_segment=8)
    model.eig(2)
    assert np.all(model.uncertainty >= error)  # the named uncertainty bounds the actual error
