"""Torsion and flap-lag-torsion sensitivities against central differences of mykl.solve, Euler's theorem
for homogeneous functions and the continuum's d omega / d GJ(r) of a uniform clamped-free rod.

The central difference with relative step h = 1e-4 has truncation ~ h^2 p^2 |omega'''| / 6, about 1e-8
of the derivative's scale for these smooth functions, and rounding ~ 1e-13 omega / (h p) (both roots
found to ~1e-13 relative); the tolerance is 1e-6 of the mode's largest derivative plus that rounding.
The blades and speeds are chosen with their modes apart (>= 2 % in frequency): near a veering pair the
second derivatives grow like 1/gap and the differences' truncation with them, not the sensitivities' error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mykl
from mykl.blade import Blade
from mykl.sensitivity_torsion import residual_check

H = 1e-4
L, M, EI, GJ, I_F, I_L, R0 = 100.0, 0.01, 1.0e6, 1.0e5, 1.0e-4, 0.03, 10.0


def _uniform(n=16, e=0.8, **kw):
    return Blade.uniform(L, M, EI, ei_edge=30 * EI, segments=n, root_radius=R0, gj=GJ, flap_inertia=I_F,
                         lag_inertia=I_L, cg_offset=e, **kw)


def _tapered(n=16):
    r = np.linspace(R0, R0 + L, n + 1)
    t = 1.4 - (r - R0) / L * 0.8  # 1.4 at the root to 0.6 at the tip
    lumped = np.full(n + 1, L / n)  # the length each station carries: half segments at the ends
    lumped[[0, -1]] /= 2
    k = np.concatenate([[t[0]], 0.5 * (t[1:] + t[:-1])]) ** 3  # stiffness at the segment midpoints (thesis layout)
    return Blade(radius=r, mass=M * t * lumped, ei_flat=EI * k, ei_edge=30 * EI * k, gj=GJ * k,
                 flap_inertia=I_F * t * lumped, lag_inertia=I_L * t**2 * lumped, cg_offset=0.8 * t,
                 twist=-6.0 * (r - R0) / L)


def _h3_with_torsion(n=None):
    """The articulated H-3 (flap and lag hinges at e) given made-up torsion properties and a twist."""
    b = mykl.h3()
    k = b.n_stations
    return b.replace(gj=np.full(k, 1e7), flap_inertia=1.0 * b.mass, lag_inertia=20.0 * b.mass,
                     cg_offset=np.full(k, 0.5), twist=np.linspace(0.0, -8.0, k))


def _fd(blade, rpm, axis, modes, field, i, pitch=0.0):
    v = np.array(getattr(blade, field), dtype=float)
    out = []
    for sign in (1, -1):
        w = v.copy()
        w[i] *= 1 + sign * H
        out.append(mykl.solve(blade.replace(**{field: w}), rpm, axis, modes=modes, pitch=pitch).omega)
    return (out[0] - out[1]) / (2 * H * v[i])


def _close(analytic, fd, scale, noise):
    assert np.all(np.abs(analytic - fd) <= 1e-6 * scale + noise), (analytic, fd)


@pytest.mark.parametrize("make,rpm,n", [(_tapered, 200.0, 8), (_tapered, 0.0, 16), (_uniform, 300.0, 16),
                                        (_uniform, 0.0, 16), (_h3_with_torsion, 203.0, None)])
def test_flap_lag_torsion_sensitivities_match_finite_differences(make, rpm, n):
    blade = make(n)
    r = mykl.solve(blade, rpm, "coupled", modes=5)
    assert "torsion" in r.character and "flap" in r.character
    assert np.all(np.abs(residual_check(r)) < 1e-11)  # the energies are those of the analysed model
    for field in ("gj", "ei_flat", "ei_edge", "mass", "flap_inertia", "lag_inertia"):
        d = r.sensitivity(field)
        assert d.shape == (5, blade.n_stations) and not d.flags.writeable
        scale = np.max(np.abs(d), axis=1)
        for i in (2, blade.n_stations - 1):
            p = getattr(blade, field)[i]
            _close(d[:, i], _fd(blade, rpm, "coupled", 5, field, i), scale, 1e-13 * r.omega / (H * p))
    for name, moved in (("hinge_offset", lambda b, s: b.replace(radius=b.radius + s * H * L)),
                        ("rpm", None)):
        if moved is None:
            if rpm == 0:
                assert np.all(r.sensitivity("rpm") == 0)  # omega depends on Omega^2
                continue
            h = H * rpm
            plus, minus = (mykl.solve(blade, rpm + s * h, "coupled", modes=5).omega for s in (1, -1))
        else:
            h = H * L
            plus, minus = (mykl.solve(moved(blade, s), rpm, "coupled", modes=5).omega for s in (1, -1))
        _close(r.sensitivity(name), (plus - minus) / (2 * h), np.max(np.abs(r.sensitivity(name))),
               1e-13 * r.omega / h)


def test_the_hinge_offset_of_a_flap_lag_torsion_blade_on_the_axis_is_differenced_outboard_only():
    """A root on the axis cannot move inboard: one-sided, against the second-order forward difference of
    mykl.solve, as for the bending analyses."""
    blade = _uniform().replace(radius=_uniform().radius - R0)
    assert blade.radius[0] == 0.0
    r = mykl.solve(blade, 300.0, "coupled", modes=5)
    h = H * L
    w = [mykl.solve(blade.replace(radius=blade.radius + k * h), 300.0, "coupled", modes=5).omega for k in (0, 1, 2)]
    d = r.sensitivity("hinge_offset")
    _close(d, (-3 * w[0] + 4 * w[1] - w[2]) / (2 * h), np.max(np.abs(d)), 1e-13 * r.omega / h)


@pytest.mark.parametrize("make,rpm,link,pitch", [(_tapered, 0.0, math.inf, 0.0), (_uniform, 300.0, math.inf, 0.0),
                                                 (_tapered, 400.0, 3e4, 8.0)],
                         ids=["tapered-at-rest", "uniform-rotating", "tapered-rotating-pitch-link"])
def test_torsion_sensitivities_match_finite_differences(make, rpm, link, pitch):
    blade = make(20).replace(pitch_link_stiffness=link)
    r = mykl.solve(blade, rpm, "torsion", modes=4, pitch=pitch)
    for field in ("gj", "flap_inertia", "lag_inertia"):
        d = r.sensitivity(field)
        for i in (1, 7, 20):
            p = getattr(blade, field)[i]
            fd = _fd(blade, rpm, "torsion", 4, field, i, pitch=pitch)
            _close(d[:, i], fd, np.max(np.abs(d), axis=1), 1e-13 * r.omega / (H * p))
    if rpm == 0:
        assert np.all(r.sensitivity("rpm") == 0)
        return
    plus, minus = (mykl.solve(blade, rpm * (1 + s * H), "torsion", modes=4, pitch=pitch).omega for s in (1, -1))
    _close(r.sensitivity("rpm"), (plus - minus) / (2 * H * rpm), np.abs(r.sensitivity("rpm")), 1e-13 * r.omega / H)


def test_euler_theorem_stiffness_and_mass_sums_at_rest():
    """At rest omega^2 is homogeneous of degree 1 in the stiffnesses and -1 in the inertias, so
    sum_j p_j d omega / d p_j = +omega/2 (all stiffnesses) and -omega/2 (all masses and section inertias)."""
    rod = _uniform(30, e=0.0)
    t = mykl.solve(rod, 0.0, "torsion", modes=4)
    np.testing.assert_allclose(np.sum(rod.gj * t.sensitivity("gj"), axis=1), t.omega / 2, rtol=1e-12)
    inertias = sum(np.sum(getattr(rod, f) * t.sensitivity(f), axis=1) for f in ("flap_inertia", "lag_inertia"))
    np.testing.assert_allclose(inertias, -t.omega / 2, rtol=1e-12)
    for blade in (_uniform(), _tapered()):
        c = mykl.solve(blade, 0.0, "coupled", modes=5)
        total = sum(np.sum(getattr(blade, f) * c.sensitivity(f), axis=1) for f in ("ei_flat", "ei_edge", "gj"))
        np.testing.assert_allclose(total, c.omega / 2, rtol=1e-9)  # the EI differences: O(1e-10)
        # the station matrices are linear in the mass and the inertias: exact, no difference taken
        total = sum(np.sum(getattr(blade, f) * c.sensitivity(f), axis=1) for f in ("mass", "flap_inertia",
                                                                                     "lag_inertia"))
        np.testing.assert_allclose(total, -c.omega / 2, rtol=1e-12)
    h3r = mykl.h3r()
    f = mykl.solve(h3r, 0.0, "flatwise", modes=4)
    np.testing.assert_allclose(np.sum(h3r.mass * f.sensitivity("mass"), axis=1), -f.omega / 2, rtol=1e-9)
    np.testing.assert_allclose(np.sum(h3r.ei_flat * f.sensitivity("ei"), axis=1), f.omega / 2, rtol=1e-9)
    assert np.all(f.sensitivity("rpm") == 0)  # omega depends on Omega^2: an even function of the speed


def test_uniform_clamped_free_rod_converges_to_the_continuum_gj_sensitivity():
    """Continuum: phi_k = sin(kappa x), d omega_k / d GJ(x) = kappa^2 cos^2(kappa x) / (rho I L / 2) / (2 omega_k)
    per unit length; the lumped segment values over their lengths converge at second order."""
    errors = []
    for n in (10, 20, 40, 80):
        rod = _uniform(n, e=0.0)
        r = mykl.solve(rod, 0.0, "torsion", modes=2)
        x = 0.5 * (rod.radius[1:] + rod.radius[:-1]) - R0  # segment midpoints from the root
        k = np.arange(1, 3)[:, None]
        kappa = (2 * k - 1) * math.pi / (2 * L)
        omega = kappa[:, 0] * math.sqrt(GJ / (I_F + I_L))
        density = kappa**2 * np.cos(kappa * x) ** 2 / ((I_F + I_L) * L / 2) / (2 * omega[:, None])
        got = r.sensitivity("gj")[:, 1:] / rod.segment_lengths
        errors.append(np.max(np.abs(got / density - 1)[:, : n // 2], axis=1))  # inboard half: cos^2 away from 0
    errors = np.array(errors)
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all(errors[-1] < 2e-3) and np.all(order > 1.8), (errors, order)


def test_names_each_analysis_does_not_offer_are_refused():
    rod = _uniform(8)
    for blade, axis, name in ((rod, "torsion", "hinge_offset"), (rod, "torsion", "ei"), (rod, "coupled", "ei"),
                              (mykl.h3(), "flatwise", "gj")):
        with pytest.raises(mykl.InputError) as exc:
            mykl.solve(blade, 100.0, axis, modes=2).sensitivity(name)
        assert exc.value.field == "name"


# ------------------------------------------------------------------ the pitch link
SOFT, STIFF = 1e3, 1e6  # against the blade's own torsional stiffness GJ / L = 1e3 (force x length / rad)


@pytest.mark.parametrize("axis,method", [("torsion", "transfer"), ("torsion", "eigen"), ("coupled", None)])
@pytest.mark.parametrize("link", [SOFT, STIFF], ids=["soft-link", "stiff-link"])
def test_pitch_link_sensitivity_matches_finite_differences(axis, method, link):
    """d omega / d k_p = phi_root^2 / (2 omega q^T M q) against central differences of mykl.solve in k_p, with
    the module's step and tolerance (a soft link, which the first torsion mode leans on, and a stiff one, which
    it barely feels: the derivatives are 1e5 times smaller, the rounding term of the tolerance shrinks with 1/k_p)."""
    blade = _tapered(16).replace(pitch_link_stiffness=link)
    rpm, pitch = 400.0, 8.0
    r = mykl.solve(blade, rpm, axis, modes=5, pitch=pitch, method=method)
    d = r.sensitivity("pitch_link_stiffness")
    assert d.shape == (5,) and not d.flags.writeable and np.all(d >= 0)  # a stiffer link never lowers a mode
    plus, minus = (mykl.solve(blade.replace(pitch_link_stiffness=link * (1 + s * H)), rpm, axis, modes=5,
                              pitch=pitch, method=method).omega for s in (1, -1))
    _close(d, (plus - minus) / (2 * H * link), np.abs(d), 1e-13 * r.omega / (H * link))
    k = r.character.index("torsion")  # the first torsion mode moves the root most
    assert d[k] == np.max(d[: k + 1])


@pytest.mark.parametrize("axis,method", [("torsion", "transfer"), ("torsion", "eigen"), ("coupled", None)])
def test_pitch_link_sensitivity_of_a_rigid_blade_on_its_link_is_the_single_dof_closed_form(axis, method):
    """A blade rigid in torsion of polar inertia I on a spring k_p at rest: omega = sqrt(k_p / I) and
    d omega / d k_p = 1 / (2 sqrt(k_p I)). The lumped blade's finite GJ lowers both at first order in the
    flexibility ratio k_p L / GJ (the error falls 100-fold for a 100-fold stiffer GJ), so the relative error is
    bounded by that ratio."""
    k_p = 50.0
    errors = []
    for ratio in (1e6, 1e8):  # GJ / (k_p L)
        b = Blade.uniform(L, M, EI, ei_edge=30 * EI, segments=8, gj=ratio * k_p * L, flap_inertia=I_F,
                          lag_inertia=I_L, pitch_link_stiffness=k_p)
        inertia = float(np.sum(b.flap_inertia + b.lag_inertia))  # every station, the root's too, turns with it
        r = mykl.solve(b, 0.0, axis, modes=3, method=method)
        k = r.character.index("torsion") if axis == "coupled" else 0
        assert abs(r.omega[k] / math.sqrt(k_p / inertia) - 1) < 1 / ratio
        errors.append(abs(r.sensitivity("pitch_link_stiffness")[k] * 2 * math.sqrt(k_p * inertia) - 1))
        assert errors[-1] < 1 / ratio
    assert 50 < errors[0] / errors[1] < 200  # first order in the flexibility


def test_pitch_link_sensitivity_units_euler_theorem_and_si():
    """At rest omega^2 is homogeneous of degree 1 in all the stiffnesses, the pitch link's included, so
    sum_j GJ_j d omega / d GJ_j + k_p d omega / d k_p = omega / 2 (the link's term carries the units of a
    stiffness); and the same blade in SI has the derivative per N m/rad: the inch-pound one over the factor
    of (lbf in) to (N m)."""
    from mykl.units import IPS_TO_SI

    for axis in ("torsion", "coupled"):
        blade = _uniform(20, e=0.0).replace(pitch_link_stiffness=2e3)
        r = mykl.solve(blade, 0.0, axis, modes=4)
        link = blade.pitch_link_stiffness * r.sensitivity("pitch_link_stiffness")
        stiff = np.sum(blade.gj * r.sensitivity("gj"), axis=1)
        if axis == "coupled":
            stiff = stiff + sum(np.sum(getattr(blade, f) * r.sensitivity(f), axis=1) for f in ("ei_flat", "ei_edge"))
        twisting = np.array([c == "torsion" for c in r.character]) if axis == "coupled" else np.ones(4, bool)
        assert twisting.any() and np.all(link[twisting] > 1e-3 * r.omega[twisting])  # the link's share counts
        np.testing.assert_allclose(stiff + link, r.omega / 2, rtol=1e-12 if axis == "torsion" else 1e-9)
        si = mykl.solve(blade.to_units("si"), 0.0, axis, modes=4)
        np.testing.assert_allclose(si.omega, r.omega, rtol=1e-12)
        expected = r.sensitivity("pitch_link_stiffness") / (IPS_TO_SI["force"] * IPS_TO_SI["length"])
        np.testing.assert_allclose(si.sensitivity("pitch_link_stiffness"), expected, rtol=1e-10,
                                   atol=1e-12 * np.max(expected))  # the bending modes' rounding zeros


def test_pitch_link_sensitivity_refused_when_clamped_or_in_a_bending_analysis():
    clamped = mykl.solve(_uniform(8), 100.0, "torsion", modes=2)
    with pytest.raises(mykl.InputError, match="finite pitch_link_stiffness") as exc:
        clamped.sensitivity("pitch_link_stiffness")
    assert exc.value.field == "pitch_link_stiffness"
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(_uniform(8), 100.0, "coupled", modes=3).sensitivity("pitch_link_stiffness")
    assert exc.value.field == "pitch_link_stiffness"
    bare = Blade.uniform(L, M, EI, ei_edge=30 * EI, segments=8, pitch_link_stiffness=1e3)  # no torsion properties
    for blade, axis in ((mykl.h3(), "flatwise"), (mykl.h3(), "edgewise"), (mykl.h3(), "coupled"), (bare, "coupled")):
        with pytest.raises(mykl.InputError, match="axis='torsion'") as exc:
            mykl.solve(blade, 100.0, axis, modes=2).sensitivity("pitch_link_stiffness")
        assert exc.value.field == "name"
