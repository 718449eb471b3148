"""The trapeze effect: a segment's torsional stiffness ``GJ + T k_A^2`` (`mykl.Blade.tension_radius`).

Checked against a single-degree-of-freedom closed form (exact for the lumped model), the continuum rod's
frequencies (an independent shooting solution of ``((GJ + T(r) k_A^2) phi')' + (i_p omega^2 - p) phi = 0``,
tests/trapeze_reference.py, which the lumped model approaches at second order), the flap-lag-torsion analysis
(the same torsion through its own chain), and central differences of `mykl.solve` for the sensitivities.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sensitivity_torsion import H, _fd  # central differences of mykl.solve, relative step H
from trapeze_reference import torsion_frequencies

import mykl
from mykl.bmodes import to_bmodes
from mykl.checks import RPM_TO_RAD_S

# a uniform rotating rod: the trapeze term T k_A^2 is a third of GJ at the root at this speed
R0, L, M, GJ, K_A, I_F, I_L, RPM = 0.3, 6.0, 9.0, 2.0e4, 0.15, 0.02, 0.10, 400.0


def _rod(n, **kw):
    kw = {"gj": GJ, "flap_inertia": I_F, "lag_inertia": I_L, "tension_radius": K_A, **kw}
    return mykl.Blade.uniform(L, M, 1e9, ei_edge=3e9, segments=n, root_radius=R0, units="si", **kw)


def _continuum(k_a: float, near: np.ndarray) -> np.ndarray:
    return torsion_frequencies(R0, L, M, GJ, k_a, I_F, I_L, RPM * RPM_TO_RAD_S, near)


def test_single_station_on_a_tensioned_segment_is_the_closed_form():
    """One station of mass m and torsional inertia I at r on a segment of length l, clamped in pitch:
    omega^2 = (GJ + m Omega^2 r k_A^2) / (l I), exactly (equal inertias: no propeller moment)."""
    l, m, inertia, r0, rpm = 2.0, 3.0, 0.04, 0.5, 300.0
    blade = mykl.Blade(radius=[r0, r0 + l], mass=[0.0, m], ei_flat=[1e6, 1e6], units="si", gj=[0.0, 500.0],
                       flap_inertia=[0.0, inertia / 2], lag_inertia=[0.0, inertia / 2], tension_radius=[0.0, 0.3])
    Om = rpm * RPM_TO_RAD_S
    exact = math.sqrt((500.0 + m * Om**2 * (r0 + l) * 0.3**2) / (l * inertia))
    without = math.sqrt(500.0 / (l * inertia))
    assert exact / without - 1 > 0.3  # the trapeze effect is large here
    for method in ("transfer", "eigen"):
        w = mykl.solve(blade, rpm, "torsion", modes=1, method=method).omega[0]
        assert w == pytest.approx(exact, rel=1e-13)
    # flap-lag-torsion: no twist and no offset, so the torsion mode is uncoupled from the bending
    flt = mykl.solve(blade, rpm, "coupled", modes=3).omega
    assert np.min(np.abs(flt / exact - 1)) < 1e-12


def test_rotating_rod_converges_at_second_order_to_the_continuum():
    """Lumped at n = 20, 40, 80 segments: errors fall by 4 per halving (the lumped model's h^2), and the
    Richardson value of (40, 80) meets the continuum to its h^4 remainder (1e-6 here); without the
    trapeze term the continuum is several percent away."""
    w = {n: mykl.solve(_rod(n), RPM, "torsion", modes=3).omega for n in (20, 40, 80)}
    exact = _continuum(K_A, w[20])
    plain = _continuum(0.0, mykl.solve(_rod(20, tension_radius=None), RPM, "torsion", modes=3).omega)
    assert np.all(exact / plain - 1 > 0.02)
    err = {n: np.abs(w[n] / exact - 1) for n in w}
    order = np.log2(err[40] / err[80])
    assert np.all(np.abs(order - 2.0) < 0.05), order
    richardson = w[80] + (w[80] - w[40]) / 3.0
    np.testing.assert_allclose(richardson, exact, rtol=1e-6)
    # the eigen method and the flap-lag-torsion analysis carry the same torsion (uncoupled here)
    np.testing.assert_allclose(mykl.solve(_rod(40), RPM, "torsion", modes=3, method="eigen").omega, w[40],
                               rtol=1e-11)
    flt = mykl.solve(_rod(40), RPM, "coupled", modes=12).omega
    for v in w[40]:
        assert np.min(np.abs(flt / v - 1)) < 1e-10


def test_without_tension_radius_or_at_rest_nothing_changes():
    zero = _rod(12, tension_radius=0.0)
    none = _rod(12, tension_radius=None)
    for axis in ("torsion", "coupled"):
        a = mykl.solve(zero, RPM, axis, modes=4).omega
        b = mykl.solve(none, RPM, axis, modes=4).omega
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(mykl.solve(_rod(12), 0.0, "torsion", modes=3).omega,
                                  mykl.solve(none, 0.0, "torsion", modes=3).omega)
    np.testing.assert_array_equal(mykl.solve(_rod(12), RPM, "flatwise", modes=3).omega,
                                  mykl.solve(none, RPM, "flatwise", modes=3).omega)  # bending: no torsion


def _tapered(n=16):
    r = np.linspace(R0, R0 + L, n + 1)
    t = 1.4 - (r - R0) / L * 0.8
    base = _rod(n)
    return base.replace(mass=base.mass * t, tension_radius=K_A * t, gj=GJ * t**3, cg_offset=0.02 * t,
                        twist=-6.0 * (r - R0) / L)


@pytest.mark.parametrize("axis,modes", [("torsion", 3), ("coupled", 5)])
def test_mass_and_speed_sensitivities_include_the_trapeze_effect(axis, modes):
    """Central differences (relative step 1e-4: truncation ~1e-8 of the derivative, rounding ~1e-13 omega / h)."""
    blade = _tapered()
    r = mykl.solve(blade, RPM, axis, modes=modes)
    d = r.sensitivity("mass")
    scale = np.max(np.abs(d), axis=1)
    assert np.all(scale > 0)
    for i in (1, 6, blade.n_stations - 1):
        fd = _fd(blade, RPM, axis, modes, "mass", i)
        assert np.all(np.abs(d[:, i] - fd) <= 1e-6 * scale + 1e-13 * r.omega / (H * blade.mass[i])), (d[:, i], fd)
    plus, minus = (mykl.solve(blade, RPM * (1 + s * H), axis, modes=modes).omega for s in (1, -1))
    fd = (plus - minus) / (2 * H * RPM)
    np.testing.assert_allclose(r.sensitivity("rpm"), fd, rtol=1e-6, atol=1e-13 * np.max(r.omega) / H)
    if axis == "torsion":  # the trapeze term is the only way the masses enter the uncoupled torsion
        plain = mykl.solve(blade.replace(tension_radius=None), RPM, axis, modes=modes)
        assert np.all(plain.sensitivity("mass") == 0)
        assert np.all(np.abs(r.sensitivity("rpm")) > np.abs(plain.sensitivity("rpm")))


def test_files_units_resampling_keep_the_field(tmp_path):
    blade = _tapered(8)
    for suffix in (".toml", ".csv"):
        back = mykl.load(blade.save(tmp_path / f"b{suffix}"))
        np.testing.assert_array_equal(back.tension_radius, blade.tension_radius)
    ips = blade.to_units("ips")
    np.testing.assert_allclose(ips.tension_radius, blade.tension_radius / 0.0254, rtol=1e-15)
    np.testing.assert_allclose(mykl.solve(ips, RPM, "torsion", modes=3).omega,
                               mykl.solve(blade, RPM, "torsion", modes=3).omega, rtol=1e-12)
    fine = _rod(8).resample(16)
    np.testing.assert_array_equal(fine.tension_radius, np.full(17, K_A))


def test_bmodes_export_refuses_a_blade_it_cannot_represent(tmp_path):
    with pytest.raises(mykl.InputError) as exc:
        to_bmodes(_rod(8), tmp_path / "deck.bmi")
    assert exc.value.field == "tension_radius"
    assert not list(tmp_path.iterdir())  # nothing written
    to_bmodes(_rod(8, tension_radius=None), tmp_path / "deck.bmi")  # the rest exports
