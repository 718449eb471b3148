"""Damped free vibration: undamped limit = mykl.solve, the rigid lagging blade's single-DOF damped root,
hysteretic damping at rest, the lag damper damping the lag modes, completeness of the root set."""

import math

import numpy as np
import pytest

import mykl
from mykl import root
from mykl.damped import damped_modes


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_undamped_roots_are_the_solved_frequencies(axis):
    h3 = mykl.h3().replace(lag_spring=3e4, flap_spring=1e5)
    d = damped_modes(h3, 203, axis)
    w = mykl.solve(h3, 203, axis, modes=6, method="transfer").omega
    np.testing.assert_allclose(d.frequency[:6], w, rtol=1e-9)
    assert np.all(np.abs(d.damping_ratio) < 1e-10)
    assert d.roots.size == h3.n_stations - 1 and d.relaxation.size == 0  # every moving mass, no damper


def test_rigid_lagging_blade_with_damper_tends_to_the_single_dof_root():
    """s = -zeta w_n + i w_n sqrt(1 - zeta^2), zeta = C / (2 I w_n), w_n^2 = (K + Omega^2 e S) / I: the lumped
    blade approaches it as EI grows, the elastic correction falling as 1/EI."""
    h3 = mykl.h3()
    errors = []
    for factor in (10.0, 30.0, 100.0):
        blade = h3.replace(ei_flat=h3.ei_flat * factor, ei_edge=h3.ei_edge * factor, lag_spring=1e5, lag_damper=2e4)
        s = damped_modes(blade, 203, "edgewise").roots[0]
        exact = root.rigid_damped_root(blade, 203, "edgewise")
        assert exact.real < 0
        errors.append(abs(s / exact - 1))
    np.testing.assert_allclose(errors[0] / errors[1], 3.0, rtol=0.1)
    np.testing.assert_allclose(errors[1] / errors[2], 100 / 30, rtol=0.1)
    assert errors[2] < 1e-4


def test_structural_damping_at_rest_gives_s_equal_i_w_sqrt_one_plus_ig():
    blade = mykl.Blade.uniform(1.0, 1.0, 1.0, segments=12)
    w = mykl.solve(blade, 0.0, "flatwise", modes=4).omega
    d = damped_modes(blade, 0.0, "flatwise", damping=0.04)
    np.testing.assert_allclose(d.roots[:4], 1j * w * np.sqrt(1 + 0.04j), rtol=1e-9)
    np.testing.assert_allclose(d.damping_ratio[:4], math.sin(0.5 * math.atan(0.04)), rtol=1e-9)


def test_lag_damper_damps_the_lag_modes_and_leaves_the_flap_modes_alone():
    h3 = mykl.h3().replace(lag_spring=1e5, lag_damper=2e4)
    d = damped_modes(h3, 203, "coupled")
    lag = np.abs(d.deflection[:, :, 1]).max(axis=1) > np.abs(d.deflection[:, :, 0]).max(axis=1)
    assert lag[0] and not lag[1]
    assert np.all(d.damping_ratio[lag][:3] > 0.01)
    assert np.all(np.abs(d.damping_ratio[~lag]) < 1e-3 * d.damping_ratio[lag][0])
    edge = damped_modes(h3, 203, "edgewise")
    np.testing.assert_allclose(edge.roots[:3], d.roots[lag][:3], rtol=1e-6)
    assert edge.relaxation.size == 1 and edge.relaxation[0] < 0  # the damper's own relaxation root
    assert edge.roots.size + edge.relaxation.size / 2 == h3.n_stations - 1 + 0.5  # 2 n_a + 1 roots in all


def test_damper_response_peak_is_at_the_damped_lag_frequency():
    """The forced response (transfer matrices) of the damped rigid-ish lag mode peaks where the assembled
    damped root says: |s| sqrt(1 - 2 zeta^2) for a viscous single mode."""
    from scipy.optimize import minimize_scalar

    h3 = mykl.h3().replace(lag_spring=1e5, lag_damper=2e3)
    d = damped_modes(h3, 203, "edgewise")
    wn, z = d.frequency[0], d.damping_ratio[0]
    load = mykl.airloads.uniform(h3, 1.0)
    out = minimize_scalar(lambda w: -abs(mykl.respond(h3, 203, load, omega=w, axis="edgewise").tip),
                          bracket=(0.9 * wn, wn, 1.1 * wn), tol=1e-10)
    assert out.x == pytest.approx(wn * math.sqrt(1 - 2 * z**2), rel=2e-3)


def test_bad_inputs_and_table():
    with pytest.raises(mykl.InputError) as exc:
        damped_modes("h3", 203, "edgewise", damping=-1.0)
    assert exc.value.field == "damping"
    with pytest.raises(mykl.InputError) as exc:
        damped_modes("h3", 203, "torsion")
    assert exc.value.field == "axis"
    text = repr(damped_modes(mykl.h3().replace(lag_spring=1e5, lag_damper=2e4), 203, "edgewise"))
    assert "damping ratio" in text and "lag damper 20000" in text
    table = damped_modes("h3", 203, "edgewise").table()
    assert isinstance(table, mykl.tables.Table) and table.columns[-1] == "damping_ratio"


@pytest.mark.parametrize("axis, rigid", [("flatwise", 1), ("edgewise", 1), ("coupled", 2)])
def test_a_hinged_blade_at_rest_has_its_rigid_modes_left_out_not_listed_as_slow_modes(axis, rigid):
    """At rest a hinged blade flaps and lags rigidly: s = 0, a double root that LAPACK splits by rounding into a
    pair of about sqrt(eps) |s|_max (1e-5 rad/s on the H-3, real or complex). Those are not modes: the damped
    roots are exactly i w of `mykl.solve`'s elastic modes, the rigid ones counted apart."""
    h3 = mykl.h3()
    w = mykl.solve(h3, 0.0, axis, modes=rigid + 4).omega
    assert np.all(w[:rigid] == 0.0)
    d = damped_modes(h3, 0.0, axis)
    assert d.rigid == rigid and d.relaxation.size == 0
    np.testing.assert_allclose(d.roots[:4], 1j * w[rigid:], rtol=1e-9)
    assert f"(and {rigid} rigid)" in repr(d)


def test_a_damper_on_the_rigid_lag_at_rest_leaves_its_relaxation_root():
    """A (nearly) rigid blade lagging about its hinge at rest with a damper: I s^2 + c s = 0, so s = 0 (the
    rigid mode, left out) and the relaxation s = -c / I, I = sum m (r - e)^2. The elastic coupling is of
    order the relaxation over the first elastic root squared (1e-8 here); the rounding left after the
    relaxation's polishing step a few 1e-7 (it grows with the ratio of the two: 1e-2 at a blade ten
    thousand times stiffer)."""
    r = np.linspace(0.5, 5.0, 8)
    blade = mykl.Blade(radius=r, mass=np.full(8, 2.0), ei_flat=np.full(8, 1e7), ei_edge=np.full(8, 1e8),
                       root="hinged", units="si", lag_damper=50.0)
    d = damped_modes(blade, 0.0, "edgewise")
    inertia = np.sum(blade.mass * (r - r[0]) ** 2)
    assert d.rigid == 1
    slow = d.relaxation[np.argmin(np.abs(d.relaxation))]
    assert slow == pytest.approx(-50.0 / inertia, rel=1e-6)


def test_a_blade_with_only_rigid_motion_has_no_damped_modes():
    """One mass on a hinged blade at rest: it only turns about the hinge. No oscillatory mode, and no error."""
    blade = mykl.Blade(radius=np.array([0.2, 0.9, 1.3, 5.5]), mass=np.array([0.0, 0.0, 2.0, 0.0]),
                       ei_flat=np.full(4, 1e4), ei_edge=np.full(4, 8e4), root="hinged", units="si")
    for axis in ("flatwise", "edgewise", "coupled"):
        d = damped_modes(blade, 0.0, axis)
        assert d.roots.size == 0 and d.deflection.shape[0] == 0 and d.rigid >= 1
        assert "(none)" in str(d.table())


def test_relaxation_roots_are_where_the_real_pencil_is_singular():
    """For real s the pencil P(s) = s^2 M + s C + K is real symmetric, and its determinant changes sign across
    a simple real root: the H-3 at rest with a lag damper has two (the rigid lag's decay, 0.5 % off the rigid
    blade's -c / I through the blade's bending, and the damped root rotation's own); each lies inside a bracket
    of +-1e-6 of itself where det P changes sign, and a root-finder on det P (independent of the eigensolver)
    agrees to 1e-8."""
    from scipy.optimize import brentq

    from mykl.damped import _matrices

    h3 = mykl.h3().replace(lag_damper=2e4)
    d = damped_modes(h3, 0.0, "edgewise")
    assert d.rigid == 1 and d.relaxation.size == 2
    K, c, system = _matrices(h3, 0.0, "edgewise", 0.0)

    def det_sign(s):
        return np.linalg.slogdet(K.real + s * np.diag(c) + s * s * system.M_scaled)[0]

    e = h3.radius[0]
    rigid_blade = -h3.lag_damper / np.sum(h3.mass * (h3.radius - e) ** 2)
    slow = d.relaxation[np.argmin(np.abs(d.relaxation))]
    assert 0.003 < slow / rigid_blade - 1 < 0.007
    for s in d.relaxation:
        lo, hi = s * (1 + 1e-6), s * (1 - 1e-6)
        assert det_sign(lo) * det_sign(hi) < 0
        assert brentq(det_sign, lo, hi, xtol=1e-15, rtol=1e-15) == pytest.approx(s, rel=1e-8)


@pytest.mark.parametrize("damper", [1e-9, 1e-30, 1e-300])
def test_a_tiny_lag_damper_leaves_the_undamped_modes_and_relaxes_at_k_over_c(damper):
    """A damper far too weak to matter (its relaxation rate K/C some 1e17 times the lag frequency and more) gives
    the undamped roots of `mykl.solve`, no mode unstable beyond rounding, and the relaxation root -K/C, which
    scales as 1/C from that of a small damper (1e-3, solved in one eigenproblem with the modes). It used to give
    damping ratios of +-0.1 (a reported instability) at 1e-9 and a LinAlgError below."""
    h3 = mykl.h3()
    d = damped_modes(h3.replace(lag_damper=damper), 203)
    w = mykl.solve(h3, 203, "edgewise", modes=6, method="transfer").omega
    np.testing.assert_allclose(d.frequency[:6], w, rtol=1e-9)
    assert np.all(np.abs(d.damping_ratio) < 1e-10)
    small = damped_modes(h3.replace(lag_damper=1e-3), 203).relaxation
    with np.errstate(over="ignore"):
        expected = small * (1e-3 / damper)
    np.testing.assert_allclose(d.relaxation, expected, rtol=1e-9)


def test_a_huge_lag_damper_locks_the_lag_hinge():
    """C -> infinity: the lag rotation cannot move, so the modes are those of the blade on an infinitely stiff lag
    spring (`mykl.solve`), undamped; it used to end in a ValueError inside the root polishing."""
    h3 = mykl.h3()
    locked = mykl.solve(h3.replace(lag_spring=1e20), 203, "edgewise", modes=4, method="transfer").omega
    for damper in (1e100, 1e300):
        d = damped_modes(h3.replace(lag_damper=damper), 203)
        np.testing.assert_allclose(d.frequency[:4], locked, rtol=1e-9)
        assert np.all(np.abs(d.damping_ratio[:4]) < 1e-10)


def test_a_soft_root_beside_stiff_segments_keeps_its_frequency():
    """A small stiffness (a soft lag spring) among large matrix entries (fine stiff segments) is lost in the rounding
    of the matrix product x^T K x; the polishing sums it segment by segment (the eigen path's Rayleigh quotients).
    The H-3R on a 100 lbf in/rad lag spring at 200 segments was 2e-4 off mykl.solve; now to 1e-9."""
    blade = mykl.h3r().resample(200).replace(lag_spring=100.0)
    w = mykl.solve(blade, 203, "edgewise", modes=3, method="transfer").omega
    np.testing.assert_allclose(damped_modes(blade, 203).frequency[:3], w, rtol=1e-9)


def test_a_stiff_blade_on_a_soft_damped_lag_spring_has_the_single_dof_root():
    """EI = 1e12 on 10 in with a 500 lbf in/rad lag spring and a damper: the blade lags rigidly, with the root of
    `mykl.root.rigid_damped_root` (elastic correction of order K l / EI, 1e-8). The first-order eigenproblem's
    rounding split that mode into two real roots, listed as relaxations, and the mode was missing; the polished
    roots join the modes again."""
    blade = mykl.Blade.uniform(10.0, 2.0, 1e12, segments=20, root="hinged", root_radius=1.0, lag_spring=500.0,
                               lag_damper=30.0)
    d = damped_modes(blade, 60)
    expected = root.rigid_damped_root(blade, 60)
    assert abs(d.roots[0] - expected) < 1e-6 * abs(expected)
    assert d.relaxation.size == 1 and d.roots.size == blade.n_stations - 1
