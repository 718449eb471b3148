"""Frequency sensitivities from the mode shapes against central differences of mykl.solve.

The finite difference with relative step h has truncation error ~ h^2 |omega'''| and rounding
~ 1e-14 |omega| / h; with h = 1e-4 both are below ~1e-8 of the derivative's scale, the tolerance
used (relative to the largest derivative of each mode, so tiny entries are compared absolutely).
"""

from __future__ import annotations

import numpy as np
import pytest

import mykl

H = 1e-4


def _fd(blade, rpm, axis, modes, change):
    plus = mykl.solve(change(blade, +1), rpm, axis, modes=modes, method="transfer").omega
    minus = mykl.solve(change(blade, -1), rpm, axis, modes=modes, method="transfer").omega
    return (plus - minus) / 2


def _close(a, b, noise=0.0):
    """Equal within the step's truncation (2e-7 of the largest) plus the difference's rounding ``noise``."""
    scale = np.max(np.abs(b))
    assert np.all(np.abs(a - b) <= 2e-7 * scale + noise), (a, b)


@pytest.mark.parametrize("name,rpm,axis", [("h3", 203.0, "flatwise"), ("h3", 203.0, "edgewise"),
                                           ("h3r", 203.0, "flatwise"), ("h3r", 0.0, "edgewise"),
                                           ("h3", 150.0, "coupled")])
def test_mass_and_stiffness_sensitivities_match_finite_differences(name, rpm, axis):
    blade = mykl.resolve(name)
    r = mykl.solve(blade, rpm, axis, modes=4)
    dm = r.sensitivity("mass")
    field = {"flatwise": "ei_flat", "edgewise": "ei_edge", "coupled": "ei_flat"}[axis]
    de = r.sensitivity("ei" if axis != "coupled" else field)
    assert dm.shape == de.shape == (4, blade.n_stations) and not dm.flags.writeable
    for i in (3, 9, blade.n_stations - 1):
        def mass(b, sign, i=i):
            m = b.mass.copy()
            m[i] += sign * H * b.mass[i]
            return b.replace(mass=m)

        def stiff(b, sign, i=i):
            v = np.array(getattr(b, field))
            v[i] += sign * H * v[i]
            return b.replace(**{field: v})

        ok = r.omega > 0
        # rounding of the difference: both roots to ~1e-13 relative, divided by the step
        noise = 1e-13 * r.omega[ok]
        _close(dm[ok, i], (_fd(blade, rpm, axis, 4, mass) / (H * blade.mass[i]))[ok], noise / (H * blade.mass[i]))
        p = getattr(blade, field)[i]
        _close(de[ok, i], (_fd(blade, rpm, axis, 4, stiff) / (H * p))[ok], noise / (H * p))


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_rotor_speed_and_hinge_offset_sensitivities_match_finite_differences(axis):
    blade = mykl.h3()
    r = mykl.solve(blade, 203.0, axis, modes=4)
    d_rpm = (mykl.solve(blade, 203.0 * (1 + H), axis, modes=4, method="transfer").omega
             - mykl.solve(blade, 203.0 * (1 - H), axis, modes=4, method="transfer").omega) / (2 * H * 203.0)
    _close(r.sensitivity("rpm"), d_rpm)
    de = 1e-5 * blade.length  # lag ~ sqrt(e): the truncation (de/e)^2/8 must stay below the tolerance
    moved = [blade.replace(radius=blade.radius + s * de) for s in (1, -1)]
    d_e = (mykl.solve(moved[0], 203.0, axis, modes=4).omega - mykl.solve(moved[1], 203.0, axis, modes=4).omega) / (
        2 * de)
    _close(r.sensitivity("hinge_offset"), d_e)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_the_hinge_offset_of_a_blade_clamped_on_the_axis_is_differenced_outboard_only(axis):
    """A root on the axis cannot move inboard (a negative radius): the derivative is one-sided there, against
    the second-order forward difference of mykl.solve, ``(-3 w(0) + 4 w(de) - w(2 de)) / (2 de)``."""
    blade = mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=10)
    assert blade.radius[0] == 0.0
    r = mykl.solve(blade, 300.0, axis, modes=3)
    de = 1e-4 * blade.length
    w = [mykl.solve(blade.replace(radius=blade.radius + k * de), 300.0, axis, modes=3, method="transfer").omega
         for k in (0, 1, 2)]
    _close(r.sensitivity("hinge_offset"), (-3 * w[0] + 4 * w[1] - w[2]) / (2 * de), 1e-13 * r.omega / de)


def test_mass_sensitivity_is_minus_half_omega_times_the_shape_squared_without_rotation():
    """At rest a station mass only adds inertia: d omega/d m_i = -omega Z_i^2 / (2 sum m Z^2)."""
    blade = mykl.h3r()
    r = mykl.solve(blade, 0.0, "flatwise", modes=3)
    z = r.shapes.deflection
    expected = -r.omega[:, None] * z**2 / (2 * np.sum(blade.mass * z**2, axis=1))[:, None]
    assert np.allclose(r.sensitivity("mass"), expected, rtol=1e-6, atol=1e-12 * np.abs(expected).max())


def test_rigid_modes_stay_rigid_under_everything_but_the_speed_and_bad_names_are_refused():
    r = mykl.solve(mykl.h3(), 0.0, "flatwise", modes=2)
    assert np.all(r.sensitivity("mass")[0] == 0.0) and np.isfinite(r.sensitivity("mass")[1, 1:]).all()
    assert np.isnan(r.sensitivity("rpm")[0]) and r.sensitivity("hinge_offset")[0] == 0.0
    with pytest.raises(mykl.InputError) as exc:
        r.sensitivity("colour")
    assert exc.value.field == "name"
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(mykl.h3(), 203.0, "coupled", modes=2).sensitivity("ei")
    assert exc.value.field == "name"


@pytest.mark.parametrize("axis,rpm,rigid", [("flatwise", 0.0, 1), ("coupled", 0.0, 2), ("edgewise", 300.0, 1)])
def test_rigid_mode_derivatives_are_the_finite_differences_of_solve(axis, rpm, rigid):
    """A hinged blade at rest flaps and lags rigidly, and lags rigidly about a hinge on the axis at any speed:
    moving a station mass, a stiffness or a section inertia leaves those modes at exactly 0 (central differences
    of mykl.solve), which is the derivative returned; the rotor speed (and, turning, the hinge offset) makes
    them elastic at a frequency growing like the speed (like the square root of the offset): NaN."""
    blade = mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=10, root="hinged", flap_inertia=2e-2,
                               lag_inertia=0.3).replace(twist=np.linspace(0.0, -10.0, 11))
    r = mykl.solve(blade, rpm, axis, modes=rigid + 1)
    assert np.all(r.omega[:rigid] == 0.0) and r.omega[rigid] > 0.0
    names = ("mass", "ei_flat", "flap_inertia") if axis == "coupled" else ("mass", "ei", "flap_inertia")
    for name in names:
        field = {"ei": "ei_flat" if axis == "flatwise" else "ei_edge"}.get(name, name)
        values = getattr(blade, field)
        station = 5
        moved = [mykl.solve(blade.replace(**{field: values + sign * 1e-3 * values[station] * (
            np.arange(values.size) == station)}), rpm, axis, modes=rigid + 1).omega[:rigid] for sign in (1, -1)]
        assert np.all(moved[0] == 0.0) and np.all(moved[1] == 0.0)
        assert np.all(r.sensitivity(name)[:rigid] == 0.0), name
        assert np.isfinite(r.sensitivity(name)[rigid, 1:]).all(), name
    assert np.all(np.isnan(r.sensitivity("rpm")[:rigid]))
    offset = r.sensitivity("hinge_offset")[:rigid]
    assert np.all(offset == 0.0) if rpm == 0.0 else np.all(np.isnan(offset))
    if rpm > 0:  # moving the hinge off the axis makes the lag mode elastic: omega grows like sqrt(e)
        w = [mykl.solve(blade.replace(radius=blade.radius + e), rpm, axis, modes=1).omega[0] for e in (0.01, 0.04)]
        assert w[1] / w[0] == pytest.approx(2.0, rel=0.01)


@pytest.mark.parametrize("axis,pitch", [("flatwise", 0.0), ("edgewise", 0.0), ("coupled", 6.0)])
def test_rotary_inertia_sensitivities_match_finite_differences_and_euler_at_rest(axis, pitch):
    """The section inertias' rotary blocks are linear in them: exact derivatives; against central differences of
    mykl.solve (same truncation and rounding budget as above), and at rest sum m dw/dm + I dw/dI = -w/2."""
    blade = mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=12, root_radius=10.0, flap_inertia=2e-2,
                               lag_inertia=0.3).replace(twist=np.linspace(0.0, -10.0, 13))
    r = mykl.solve(blade, 300.0, axis, modes=3, pitch=pitch)
    seen = {"flatwise": ("flap_inertia",), "edgewise": ("lag_inertia",), "coupled": ("flap_inertia", "lag_inertia")}
    for field in ("flap_inertia", "lag_inertia"):
        d = r.sensitivity(field)
        if field not in seen[axis]:
            assert np.all(d == 0)  # this analysis has no such term
            continue
        for i in (5, 12):
            def change(b, sign, i=i, field=field):
                v = np.array(getattr(b, field))
                v[i] += sign * H * v[i]
                return b.replace(**{field: v})

            p = getattr(blade, field)[i]
            fd = (mykl.solve(change(blade, 1), 300.0, axis, modes=3, pitch=pitch).omega
                  - mykl.solve(change(blade, -1), 300.0, axis, modes=3, pitch=pitch).omega) / (2 * H * p)
            assert np.all(np.abs(d[:, i] - fd) <= 1e-6 * np.max(np.abs(d), axis=1) + 1e-13 * r.omega / (H * p))
    rest = mykl.solve(blade, 0.0, axis, modes=3, pitch=pitch)
    total = np.sum(blade.mass * rest.sensitivity("mass"), axis=1) + sum(
        np.sum(getattr(blade, f) * rest.sensitivity(f), axis=1) for f in seen[axis])
    np.testing.assert_allclose(total, -rest.omega / 2, rtol=1e-9)
