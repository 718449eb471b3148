"""The dense eigen path on a blade whose segments span four decades of length: its vectors are refined.

Hypothesis found this blade (hinge on the axis, at rest, edgewise; one segment 5e-5 of the span beside
segments 0.38 of it, so the segment stiffnesses span 1e12). The static condensation of the slopes left
eigenvectors about 1e-4 off; the second-order estimate from the eigensolver's own eigenvalue did not see
it, and the eigen path certified a root 1.1e-8 off (its accuracy is 1e-10). The accurate residual
(`mykl.eigen_energy.stiffness_product`) now sees it and the vectors are refined. The reference is the
transfer-matrix search, an independent path (determinant roots with the exact count), and the same blade
in other units (lengths x 10), which must give the same frequencies times the unit's factor.
"""

import numpy as np
import pytest

import mykl
from mykl.eigen_solve import RESIDUAL_LIMIT

RADIUS = np.array([0.0, 0.003715206469229673, 0.004672158247969949, 0.18840689976610295, 0.18845589569717444,
                   0.43343555105468506, 0.8162162625507954, 0.9999510040689283, 1.0])
EI = np.array([1.0, 0.04651767427480204, 0.703125, 0.5, 0.875, 0.5, 0.375, 0.5, 0.375])


def _blade(scale: float = 1.0) -> mykl.Blade:
    return mykl.Blade(radius=RADIUS * scale, mass=np.full(9, 1 / 9), ei_flat=EI, ei_edge=3 * EI, root="hinged",
                      units="si", hinge_offset=0.0)


@pytest.mark.parametrize("axis", ["edgewise", "flatwise"])
def test_the_eigen_path_agrees_with_the_transfer_search_on_a_blade_of_very_unequal_segments(axis):
    rpm = 0.0 if axis == "edgewise" else 30.0
    eigen = mykl.solve(_blade(), rpm, axis=axis, modes=4)
    transfer = mykl.solve(_blade(), rpm, axis=axis, modes=4, method="transfer")
    assert eigen.search == "eigen"
    np.testing.assert_allclose(eigen.omega, transfer.omega, rtol=1e-10, atol=1e-12 * transfer.omega.max())


def test_the_same_blade_in_other_units_gives_the_same_frequencies_times_the_unit():
    # lengths x 10 with the same EI and masses, at rest: every segment's flexibility l^3 / EI grows 1000-fold,
    # so omega ~ sqrt(EI / (m l^3)) scales by 10^-1.5
    factor = 10.0 ** -1.5
    a = mykl.solve(_blade(), 0.0, axis="edgewise", modes=4).omega
    b = mykl.solve(_blade(10.0), 0.0, axis="edgewise", modes=4).omega
    np.testing.assert_allclose(b, a * factor, rtol=1e-10, atol=1e-12 * a.max())


def test_the_residual_limit_is_far_above_a_smooth_blades_residual():
    """The refinement is for ill-conditioned condensations only: the H-3's accurate residuals are ~1e-10 and below."""
    from mykl.eigen_energy import stiffness_product
    from mykl.eigen_solve import _dense

    for axis in ("flatwise", "edgewise", "coupled"):
        system = mykl.eigen.assemble("h3", 203.0, axis=axis)
        pairs = _dense(system, {"subset_by_index": (0, 4)})
        Kx = stiffness_product(system, pairs.x)
        r = Kx - system.mass_product(pairs.x) * pairs.w2
        assert np.all(np.linalg.norm(r, axis=0) < 1e-3 * RESIDUAL_LIMIT * np.linalg.norm(Kx, axis=0))


def test_the_batched_fan_checks_the_residual_itself_and_hands_the_rough_speeds_on():
    """`certify` holds the residual rule for one speed and for the stacked speeds of a fan alike: on this blade
    the batch's own vectors are rough at every speed, so every speed is solved alone (a fallback, refined there),
    and the fan's curves are the transfer search's roots."""
    from mykl.eigen_solve import certify, rigid_modes
    from mykl.eigen_speeds import _condensed_eigenpairs, assemble_speeds
    from mykl.options import DEFAULT_OPTIONS

    rpm = np.array([10.0, 20.0, 30.0])
    ss = assemble_speeds(_blade(), rpm, "flatwise", 0.0, DEFAULT_OPTIONS.x_max)
    raw, x = _condensed_eigenpairs(ss, 4)
    t = ss.template
    rigid = [rigid_modes(t)] * rpm.size
    delta = np.zeros(rpm.size)
    c = certify(t, raw, x, ss.elements, ss.omega2, ss.tension_scaled, rigid, delta, DEFAULT_OPTIONS.repeat_tol)
    assert c.rough.all()
    fan = mykl.fan(_blade(), rpm, axis="flatwise", modes=4, progress=False)
    assert fan.fallbacks["flatwise"] == tuple(rpm.tolist())
    for i, r in enumerate(rpm):  # fan.omega: (tracked modes, speeds)
        transfer = mykl.solve(_blade(), r, axis="flatwise", modes=4, method="transfer")
        np.testing.assert_allclose(np.sort(fan.omega[:, i]), transfer.omega, rtol=1e-10,
                                   atol=1e-12 * transfer.omega.max())
