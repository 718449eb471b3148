"""Fine blades: the banded eigen path (beyond `mykl.eigen_solve.DENSE_LIMIT` moving unknowns) to full accuracy.

The stiffness matrix of an n-station beam has a condition number growing like n^4, so a plain
factorisation resolves the low roots of a 5000-station blade only to about 1e-2. The banded path
refines them with residuals computed from the segments' deformations (`mykl.eigen_energy`); the
references are the transfer-matrix search (the boundary determinant and its exact
Wittrick-Williams count, computed from the tip by well-conditioned local steps) and, for the
residual itself, the exact zero force of a rigid rotation.
"""

from __future__ import annotations

import numpy as np
import pytest

import mykl
from mykl import eigen, eigen_solve
from mykl.eigen_energy import stiffness_product
from mykl.transfer import build, propagate


def _cantilever(segments, **kw):
    return mykl.Blade.uniform(1.0, 1.0, 1.0, segments=segments, **kw)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
def test_stiffness_product_is_k_times_x(axis):
    rng = np.random.default_rng(3)
    for blade in (mykl.h3(), _cantilever(12, ei_edge=20.0, twist=-30.0, root="hinged", root_radius=0.1)):
        s = eigen.assemble(blade, 150.0, axis, pitch=6.0 if axis == "coupled" else 0.0)
        x = rng.standard_normal((s.n, 3))
        ref = s.K_scaled @ x
        assert np.max(np.abs(stiffness_product(s, x) - ref)) <= 1e-14 * np.max(np.abs(ref))


def test_stiffness_product_of_a_rigid_rotation_is_exactly_zero():
    """A hinged blade at rest rotating rigidly about its hinge bends nothing: K x = 0. On a grid of powers
    of two the rotation is exact in floating point, and so is the accurate product (exactly 0); the plain
    product leaves the rounding of the large segment stiffnesses (growing like the stations cubed)."""
    s = eigen.assemble(_cantilever(2048, root="hinged", root_radius=0.0), 0.0, "flatwise")
    assert s.dof_scale.min() == s.dof_scale.max() == 1.0  # unit length: scaled = physical displacements
    x = np.array([[s.analysed.radius[st] if name == "Z" else 1.0] for st, name in s.dofs])
    assert np.max(np.abs(stiffness_product(s, x))) == 0.0
    assert np.max(np.abs(s.sparse_scaled() @ x)) > 1e-9  # what the accurate form avoids


CASES = {
    "cantilever 600": (lambda: _cantilever(600), 30.0, "flatwise"),
    "hinged on the axis 500": (lambda: _cantilever(500, ei_edge=3.0, root="hinged", root_radius=0.0), 30.0,
                               "edgewise"),
    "coupled twisted 220": (lambda: _cantilever(220, ei_edge=30.0, twist=-12.0), 20.0, "coupled"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_fine_blades_are_certified_and_agree_with_the_transfer_path(case):
    make, rpm, axis = CASES[case]
    blade = make()
    assert eigen.assemble(blade, rpm, axis).massive.size > eigen_solve.DENSE_LIMIT  # the banded path
    ei = mykl.solve(blade, rpm, axis, modes=4, method="eigen")
    tm = mykl.solve(blade, rpm, axis, modes=4, method="transfer")
    assert ei.search == "eigen"  # certified by the eigen path itself, no transfer fallback
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10, atol=1e-12 * tm.omega.max())
    np.testing.assert_allclose(ei.shapes.deflection, tm.shapes.deflection, rtol=0,
                               atol=1e-6 * np.abs(tm.shapes.deflection).max())


@pytest.mark.slow
def test_five_thousand_stations_are_certified_and_agree_with_the_transfer_path():
    blade = _cantilever(5000)
    ei = mykl.solve(blade, 30.0, modes=4, method="eigen")
    tm = mykl.solve(blade, 30.0, modes=4, method="transfer")
    assert ei.search == "eigen"
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10)


def test_banded_count_is_the_wittrick_williams_count_on_a_fine_blade():
    blade = _cantilever(3000, root="hinged", root_radius=0.05)
    s = eigen.assemble(blade, 30.0)
    w = mykl.solve(blade, 30.0, modes=6, method="eigen").omega
    trial = np.concatenate([0.5 * (w[:-1] + w[1:]), [0.5 * w[0], 1.1 * w[-1]]])
    J = propagate(build(blade, 30.0), trial**2).count
    assert [s.count_below(t) for t in trial] == J.tolist()


def test_a_wrong_lanczos_root_set_is_refused(monkeypatch):
    """If the banded solver returned a set that is not the lowest (here: the count says otherwise), the eigen
    path hands over to the transfer search instead of answering."""
    blade = _cantilever(420)
    monkeypatch.setattr(eigen.LumpedSystem, "count_below", lambda self, omega: 99)
    res = mykl.solve(blade, 30.0, modes=3, method="eigen")
    assert res.search == "transfer"
    ref = mykl.solve(blade, 30.0, modes=3, method="transfer")
    np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-12)


# ------------------------------------------------------------------ certification of near-rigid modes
def _slow_hinged_twisted_blade():
    r = np.array([0.20067476, 0.32274037, 0.48535405, 0.55436998, 0.72955825, 0.90729197, 0.99362905, 1.20067476])
    return mykl.Blade(radius=r, mass=np.array([0.0613674, 0.09155393, 0.06868858, 0.04166667, 0.06864202,
                                               0.04166667, 0.04515379, 0.01671605]),
                      ei_flat=np.array([0.56742278, 0.48938264, 0.59206717, 0.8334712, 0.99999, 0.29107258,
                                        0.91183761, 0.31364921]),
                      ei_edge=np.array([10.36089201, 8.93591317, 10.81088779, 15.21881999, 18.25938053,
                                        5.31485821, 16.64975638, 5.72709762]),
                      root="hinged", hinge_offset=float(r[0]), units="si", twist=np.linspace(0.0, 11.43983971, 8))


@pytest.mark.parametrize("rpm", [2.5e-4, 1e-3, 0.1])
def test_near_rigid_modes_of_a_very_slow_rotor_are_not_certified_wrong(rpm):
    """A hinged blade turning very slowly flaps and lags almost rigidly, at the rigid-blade frequencies
    ``w^2 = Omega^2 sum(m r x) / sum(m x^2)`` (flap) and ``Omega^2 r_h sum(m x) / sum(m x^2)`` (lag), x = r - r_h,
    exact up to the elastic correction (of order Omega^2: 7e-10 at 0.1 RPM). The two roots are tiny beside
    the elastic ones, so the dense eigenvectors mix them; the eigen path must then refine them on their accurate
    residual or hand over (search = "transfer"), never certify the mixture (it did, 6 % off at 2.5e-4 RPM). The
    transfer search takes them only where its coupled matrices resolve them (`mykl.options.coupled_rounding`;
    it returned the flap 7e-6 off at 2.5e-4 RPM): below that the speed is refused, naming rpm."""
    blade = _slow_hinged_twisted_blade()
    Om = rpm * np.pi / 30.0
    m, r = blade.mass, blade.radius
    x = r - r[0]
    lag = np.sqrt(Om**2 * r[0] * np.sum(m * x) / np.sum(m * x**2))
    flap = np.sqrt(Om**2 * np.sum(m * r * x) / np.sum(m * x**2))
    try:
        res = mykl.solve(blade, rpm, "coupled", modes=3, method="eigen")
    except mykl.InputError as exc:  # handed over, and the transfer matrices cannot resolve the pair either
        assert exc.field == "rpm" and "cannot resolve" in str(exc)
        assert lag**2 < mykl.options.coupled_rounding(blade) / 1e-10
        return
    assert res.search in ("eigen", "transfer")  # refined on the accurate residual, or handed over
    np.testing.assert_allclose(res.omega[:2], [lag, flap], rtol=1e-8)  # elastic correction 7e-10


def test_roots_small_beside_the_largest_are_not_one_repeated_root():
    """The rule of `mykl.options.same_root`, shared by the eigen path's certification and the shapes: the
    near-rigid lag and flap of a slow hinged rotor (w^2 4e-9 and 1.5e-8 beside 400) are two roots; exact
    zeros (rigid modes) and roots equal to 1e-12 of themselves are one."""
    from mykl.options import DEFAULT_OPTIONS, same_root
    from mykl.shapes import repeat_groups

    tol = DEFAULT_OPTIONS.repeat_tol
    assert repeat_groups(np.array([3.7e-9, 1.5e-8, 400.0]), tol) == [(0, 1), (1, 2), (2, 3)]
    assert repeat_groups(np.array([0.0, 0.0, 2.0, 2.0 * (1 + 1e-12), 5.0]), tol) == [(0, 2), (2, 4), (4, 5)]
    assert same_root(0.0, 0.0, tol) and not same_root(0.0, 1e-300, tol)
