"""Coupled flap-lag forced response (mykl.respond / mykl.response.sweep with axis="coupled") against the
uncoupled analyses, the assembled lumped system (K - w^2 M) x = F, modal superposition with every lumped mode,
the single-DOF formula of a hysteretically damped mode at resonance, and the energy balance."""

import math

import numpy as np
import pytest

import mykl
from mykl import airloads
from mykl.eigen import assemble
from mykl.hub import RootLoads
from mykl.response import respond, sweep

RPM = 203.0
OM = RPM * math.pi / 30


def _twisted_h3(tip_twist=-12.0, **hardware):
    """The H-3 with a linear twist (deg) from root to tip, and the given root hardware."""
    b = mykl.h3()
    r = b.radius
    return b.replace(twist=tip_twist * (r - r[0]) / (r[-1] - r[0]), **hardware)


def _both(blade, phase=True):
    """A load with both columns: a linear flatwise load and a smaller uniform edgewise one, phases varying."""
    z = airloads.linear(blade, 0.5, 3.0)
    x = airloads.uniform(blade, 0.4)
    if phase:
        z = z * np.exp(1j * np.linspace(0.0, 1.5, blade.n_stations))
        x = x * np.exp(-1j * np.linspace(0.0, 2.5, blade.n_stations))
    return np.stack([z, x], axis=1)


def _direct(blade, rpm, load, w, pitch=0.0, damper=0.0, g=0.0):
    """Deflections [Z, X], slopes [theta_F, theta_E] per station (root first) from the assembled lumped system
    ``(K (1 + i g) - w^2 M + i w C) x = F``, C the lag damper on the root's lag rotation (g only at rest, where
    every stiffness is EI)."""
    system = assemble(blade, rpm, "coupled", pitch=pitch)
    column = {"Z": (0, 0), "theta_F": (1, 0), "X": (0, 1), "theta_E": (1, 1)}
    F = np.array([load[s, 1] if n == "X" else load[s, 0] if n == "Z" else 0.0 for s, n in system.dofs])
    A = system.K * (1 + 1j * g) - w**2 * system.M
    for i, (s, n) in enumerate(system.dofs):
        if s == 0 and n == "theta_E":
            A[i, i] += 1j * w * damper
    x = np.linalg.solve(A, F.astype(complex))
    out = np.zeros((2, blade.n_stations, 2), dtype=complex)  # (deflection, slope), station, direction
    for (s, n), v in zip(system.dofs, x):
        q, d = column[n]
        out[q, s, d] = v
    return out[0], out[1]


def _inertia_shear(blade, rpm, load, r):
    """Root shears [S_F, S_E] from the loads and the inertia forces alone: the sum over the stations of
    F_Z + m w^2 Z and of F_X + m (w^2 + Omega^2) X (thesis Eqs. 25, 29)."""
    om2 = (rpm * math.pi / 30) ** 2
    m = blade.mass
    return np.array([np.sum(load[:, 0] + m * r.omega**2 * r.deflection[:, 0]),
                     np.sum(load[:, 1] + m * (r.omega**2 + om2) * r.deflection[:, 1])])


# ------------------------------------------------------------------ 1. untwisted: the two uncoupled analyses
@pytest.mark.parametrize("root", ["hinged", "hingeless"])
def test_untwisted_coupled_response_is_the_flatwise_plus_the_edgewise_response(root):
    """At zero twist and pitch the 8-state chain is two 4-state chains side by side: each column of the
    coupled response is the uncoupled response to that column's load (springs, lag damper and g included)."""
    h3 = mykl.h3()
    blade = h3 if root == "hinged" else h3.replace(root="hingeless", hinge_offset=None)
    hardware = {"flap_spring": 3e5, "lag_spring": 1e5, "lag_damper": 4e3} if root == "hinged" else {}
    blade = blade.replace(**hardware)
    load = _both(blade)
    r = respond(blade, RPM, load, harmonic=1.7, axis="coupled", damping=0.02)
    flat = respond(blade, RPM, load[:, 0], harmonic=1.7, axis="flatwise", damping=0.02)
    edge = respond(blade, RPM, load[:, 1], harmonic=1.7, axis="edgewise", damping=0.02)
    for name in ("deflection", "slope", "moment", "shear"):
        coupled = getattr(r, name)
        for k, single in enumerate((flat, edge)):
            ref = getattr(single, name)
            np.testing.assert_allclose(coupled[:, k], ref, rtol=0, atol=1e-10 * np.abs(ref).max(), err_msg=name)
    assert r.work == pytest.approx(flat.work + edge.work, rel=1e-10)
    assert r.damper_dissipation == pytest.approx(edge.damper_dissipation, rel=1e-10)
    np.testing.assert_allclose(r.dissipation, flat.dissipation + edge.dissipation, rtol=0,
                               atol=1e-9 * r.dissipation.max())


# ------------------------------------------------------------------ static: the continuously twisted cantilever
@pytest.mark.parametrize("direction", [0, 1])
def test_static_tip_load_on_a_twisted_cantilever_converges_at_second_order_to_the_continuous_beam(direction):
    """A cantilever of length L, linear twist beta(r) = 60 deg r / L, tip force P in +Z (or +X). The continuous
    beam's curvatures are the rotor-axis flexibilities (thesis Eqs. 15-23: v_zz = V s^2 + v c^2,
    v_xx = V c^2 + v s^2, v_zx = (V - v) s c, v = 1/EI_F, V = 1/EI_E) times the moment P (L - r), so
    Z_tip = P int (L - r)^2 v_zz dr and X_tip = P int (L - r)^2 v_zx dr (tip force in Z), by quadrature. The
    lumped segments hold their midpoint angle: the error falls as h^2."""
    from scipy.integrate import quad

    L, ei_f, ei_e, P = 10.0, 1e3, 8e3, 1.0

    def flexibility(r):
        b = math.radians(60.0 * r / L)
        s, c = math.sin(b), math.cos(b)
        zz, xx, zx = s**2 / ei_e + c**2 / ei_f, c**2 / ei_e + s**2 / ei_f, (1 / ei_e - 1 / ei_f) * s * c
        return np.array([[zz, zx], [zx, xx]])

    exact = np.array([quad(lambda r, k=k: P * (L - r) ** 2 * flexibility(r)[k, direction], 0, L, epsabs=0,
                           epsrel=1e-13)[0] for k in (0, 1)])
    tips = []
    for n in (10, 20, 40, 80):
        blade = mykl.Blade.uniform(L, segments=n, mass_per_length=1.0, ei_flat=ei_f, ei_edge=ei_e, twist=60.0)
        load = np.zeros((n + 1, 2))
        load[-1, direction] = P
        tip = respond(blade, 0.0, load, harmonic=0, axis="coupled").tip
        assert np.abs(tip.imag).max() < 1e-15
        tips.append(tip.real)
    errors = np.abs(np.array(tips) - exact)
    order = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(order, 2.0, atol=0.02)
    richardson = (4 * tips[-1] - tips[-2]) / 3  # the h^2 term removed: what is left is O(h^4), (1/80)^4 = 2.4e-8
    np.testing.assert_allclose(richardson, exact, rtol=0, atol=1e-7 * np.abs(exact).max())


# ------------------------------------------------------------------ 2. twisted, undamped: independent models
def test_fine_twisted_blade_response_is_backward_stable_in_the_assembled_system():
    """300 stations: the assembled system's condition number is ~1e13 here, so two solutions can differ by
    cond x eps in their digits; what the chain must do is solve it to rounding: the relative residual
    |A x - F| / (|A| |x|) of its states in the scaled assembled system is a few eps (as LAPACK's own is)."""
    blade = mykl.h3().resample(300)
    r_ = blade.radius
    blade = blade.replace(twist=-12.0 * (r_ - r_[0]) / (r_[-1] - r_[0]), lag_spring=2e5)
    load = _both(blade)
    r = respond(blade, RPM, load, harmonic=3.4, axis="coupled", pitch=8.0)
    system = assemble(blade, RPM, "coupled", pitch=8.0)
    values = {"Z": (r.deflection, 0), "X": (r.deflection, 1), "theta_F": (r.slope, 0), "theta_E": (r.slope, 1)}
    x = np.array([values[n][0][s, values[n][1]] for s, n in system.dofs]) * system.dof_scale
    F = np.array([load[s, 1] if n == "X" else load[s, 0] if n == "Z" else 0.0 for s, n in system.dofs])
    A = system.K_scaled - r.omega**2 * system.M_scaled
    residual = np.linalg.norm(A @ x - system.force_scale * F / system.dof_scale)
    assert residual / (np.linalg.norm(A, 2) * np.linalg.norm(x)) < 100 * np.finfo(float).eps


@pytest.mark.parametrize("n, pitch", [(0.0, 0.0), (1.0, 8.0), (3.4, 8.0)])
def test_twisted_response_equals_the_direct_solve_of_the_assembled_lumped_system(n, pitch):
    """Twisted hinged H-3 with a lag spring, undamped: the chain against (K - w^2 M) x = F of `mykl.eigen`
    (segment stiffness matrices, no chain); the root shears against the loads plus the inertia forces.
    Rounding: K's condition number (~1e6 here) times eps, so 1e-9 of the largest value."""
    blade = _twisted_h3(lag_spring=2e5)
    load = _both(blade)
    r = respond(blade, RPM, load, harmonic=n, axis="coupled", pitch=pitch)
    z, theta = _direct(blade, RPM, load, r.omega, pitch=pitch)
    np.testing.assert_allclose(r.deflection, z, rtol=0, atol=1e-9 * np.abs(z).max())
    np.testing.assert_allclose(r.slope, theta, rtol=0, atol=1e-9 * np.abs(theta).max())
    np.testing.assert_allclose(r.root_shear, _inertia_shear(blade, RPM, load, r), rtol=1e-9)
    np.testing.assert_allclose(r.root_moment, [0.0, 2e5 * r.slope[0, 1]], rtol=0, atol=1e-10 * abs(r.root_moment[1]))
    assert np.all(np.abs(r.deflection[:, 1]) > 0)  # the lag motion is there


def test_twisted_response_equals_the_modal_superposition_over_every_coupled_mode():
    """The lumped model is finite: the sum over all its coupled modes of `mykl.solve` (shapes mass-normalised
    with the station masses, sum m (Z^2 + X^2) = 1) is the exact response. A purely flatwise load makes the
    lag motion; its size is the coupling's. Tolerance: the modes' own accuracy (~1e-12 of w) amplified by the
    nearness of w to the modes, 1e-8."""
    blade = _twisted_h3(-16.0)
    load = _both(blade, phase=False)
    load[:, 1] = 0.0
    r = respond(blade, RPM, load, harmonic=2.6, axis="coupled", pitch=6.0)
    res = mykl.solve(blade, RPM, axis="coupled", modes=2 * (blade.n_stations - 1), pitch=6.0)
    phi = res.shapes.deflection  # (modes, stations, 2)
    mk = np.einsum("s,ksd,ksd->k", blade.mass, phi, phi)
    fk = np.einsum("sd,ksd->k", load, phi)
    q = fk / (mk * (res.omega**2 - r.omega**2))
    modal = np.einsum("k,ksd->sd", q, phi)
    np.testing.assert_allclose(r.deflection, modal, rtol=0, atol=1e-8 * np.abs(modal).max())
    shear = np.einsum("k,ksd->sd", q, res.shapes.shear)  # the modes' inertia shears; the root station's own
    np.testing.assert_allclose(r.shear[0], shear[0] + load[0], rtol=1e-8)  # load goes straight to the hub
    assert np.abs(r.tip[1]) > 1e-3 * np.abs(r.tip[0])


def test_rotary_inertia_of_a_twisted_rotating_blade_against_the_assembled_system():
    """Sections with flap and lag rotary inertia (`mykl.rotary`: the slopes' 2x2 mass and centrifugal blocks,
    turned by the twist): the chain's point relation on the moments against the assembled M and K."""
    blade = mykl.Blade.uniform(10.0, segments=12, mass_per_length=1.0, ei_flat=1e3, ei_edge=1e4, twist=-30.0,
                               flap_inertia=0.02, lag_inertia=0.2, root="hinged", root_radius=1.0, lag_spring=50.0)
    load = _both(blade)
    r = respond(blade, 30.0, load, harmonic=2.3, axis="coupled", pitch=10.0)
    z, theta = _direct(blade, 30.0, load, r.omega, pitch=10.0)
    np.testing.assert_allclose(r.deflection, z, rtol=0, atol=1e-9 * np.abs(z).max())
    np.testing.assert_allclose(r.slope, theta, rtol=0, atol=1e-9 * np.abs(theta).max())
    plain = respond(blade.replace(flap_inertia=None, lag_inertia=None), 30.0, load, harmonic=2.3, axis="coupled",
                    pitch=10.0)
    assert np.abs(plain.deflection - r.deflection).max() > 1e-4 * np.abs(z).max()  # the inertia matters here


# ------------------------------------------------------------------ 3. damped: a mode at resonance
@pytest.mark.parametrize("n", [0, 1, 2])
def test_peak_of_a_coupled_mode_at_resonance_is_the_single_dof_hysteretic_response(n):
    """Twisted uniform cantilever at rest (every stiffness is EI, so EI (1 + i g) is K (1 + i g)): at w = w_n of
    a coupled mode, q_n = f_n / (i g w_n^2) for unit modal mass: amplitude f_n / (g w_n^2), phase -90 deg. The
    other modes add sum_k phi_k f_k / (w_k^2 (1 + i g) - w_n^2), bounded from the modes: the tolerance. Mode 1
    is lag-dominated (compared on X), modes 0 and 2 flap-dominated (on Z)."""
    blade = mykl.Blade.uniform(10.0, segments=16, mass_per_length=1.0, ei_flat=1e3, ei_edge=8e3, twist=40.0)
    g = 0.01
    res = mykl.solve(blade, 0.0, axis="coupled", modes=2 * (blade.n_stations - 1))
    phi = res.shapes.deflection
    phi = phi / np.sqrt(np.einsum("s,ksd,ksd->k", blade.mass, phi, phi))[:, None, None]
    load = np.zeros((blade.n_stations, 2))
    load[-1] = [1.0, 0.3]  # a tip force out of plane and in plane
    d = int(np.argmax(np.abs(phi[n, -1])))  # the mode's dominant direction at the tip
    assert d == (1 if n == 1 else 0)
    wn = res.omega[n]
    fk = np.einsum("sd,ksd->k", load, phi)
    others = np.arange(res.omega.size) != n
    background = np.abs(phi[others, -1, d] * fk[others] / np.abs(res.omega[others] ** 2 - wn**2)).sum()
    q = fk[n] / (1j * g * wn**2)  # the mode's coordinate alone
    single = phi[n, -1, d] * q
    bound = background / abs(single)
    assert bound < 0.02  # a mode-dominated case
    r = respond(blade, 0.0, load, omega=wn, axis="coupled", damping=g)
    assert abs(r.tip[d]) == pytest.approx(abs(single), rel=1.2 * bound)
    assert abs(np.angle(r.tip[d] / single)) < 1.2 * bound  # phase -90 deg against the modal force's sign
    assert r.work == pytest.approx(r.dissipation.sum(), rel=1e-10)
    assert r.work == pytest.approx(math.pi * g * wn**2 * abs(q) ** 2, rel=2.5 * bound)
    z, _ = _direct(blade, 0.0, load, wn, g=g)  # at resonance each path's rounding is amplified by 1/g
    np.testing.assert_allclose(r.deflection, z, rtol=0, atol=1e-8 * np.abs(z).max())


def test_energy_balance_of_a_damped_rotating_twisted_blade_with_a_lag_damper():
    blade = _twisted_h3(lag_spring=1e5, lag_damper=4e3, flap_spring=2e5)
    load = _both(blade)
    r = respond(blade, RPM, load, harmonic=1.3, axis="coupled", damping=0.03, pitch=5.0)
    assert r.work > 0 and np.all(r.dissipation > 0) and r.damper_dissipation > 0
    assert r.work == pytest.approx(r.dissipation.sum() + r.damper_dissipation, rel=1e-10)


# ------------------------------------------------------------------ 4. the lag damper
def test_lag_damper_on_a_twisted_hinged_blade_against_the_assembled_damped_system():
    """Undamped structure, lag damper C at the hinge: the chain against (K - w^2 M + i w C) x = F; the damper
    takes all the work, pi w C |theta_E(root)|^2 with theta_E from the direct solve, and the root lag moment is
    (K + i w C) theta_E."""
    C, K = 3e4, 1e5
    blade = _twisted_h3(lag_spring=K, lag_damper=C)
    load = _both(blade)
    load[:, 1] = 0.0  # flatwise loads only: the damper works through the coupling
    r = respond(blade, RPM, load, harmonic=1.0, axis="coupled", pitch=8.0)
    z, theta = _direct(blade, RPM, load, r.omega, pitch=8.0, damper=C)
    np.testing.assert_allclose(r.deflection, z, rtol=0, atol=1e-9 * np.abs(z).max())
    assert r.damper_dissipation == pytest.approx(math.pi * r.omega * C * abs(theta[0, 1]) ** 2, rel=1e-8)
    assert r.work == pytest.approx(r.damper_dissipation, rel=1e-9)
    flux = np.abs(r.shear * r.deflection) + np.abs(r.moment * r.slope)  # the energy fluxes' size, per station
    assert np.abs(r.dissipation).max() < 1e-13 * math.pi * flux.max()  # no structural damping: rounding only
    assert r.root_moment[1] == pytest.approx((K + 1j * r.omega * C) * r.slope[0, 1], rel=1e-12)


# ------------------------------------------------------------------ 5. sweep
def test_sweep_equals_respond_at_each_frequency():
    blade = _twisted_h3(lag_spring=1e5, lag_damper=4e3)
    load = _both(blade)
    harmonics = np.linspace(0.5, 6.0, 12)
    s = sweep(blade, RPM, load, harmonics=harmonics, axis="coupled", damping=0.02, pitch=4.0)
    assert s.tip.shape == s.root_shear.shape == s.root_moment.shape == (12, 2)
    for k in (0, 5, 11):
        r = respond(blade, RPM, load, harmonic=harmonics[k], axis="coupled", damping=0.02, pitch=4.0)
        np.testing.assert_allclose(s.tip[k], r.tip, rtol=1e-13)
        np.testing.assert_allclose(s.root_shear[k], r.root_shear, rtol=1e-13)
        np.testing.assert_allclose(s.root_moment[k], r.root_moment, rtol=1e-13)


def test_undamped_coupled_resonance_is_refused_not_returned_as_a_huge_number():
    """At each of the pitched, twisted H-3's lowest coupled natural frequencies (`mykl.solve`) the undamped
    response is unbounded: refused, naming the frequency."""
    blade = _twisted_h3()
    modes = mykl.solve(blade, RPM, axis="coupled", modes=4, pitch=8.0)
    for w in modes.omega:
        with pytest.raises(mykl.InputError) as exc:
            respond(blade, RPM, _both(blade), omega=w, axis="coupled", pitch=8.0)
        assert exc.value.field == "omega" and "natural frequency" in str(exc.value)
    respond(blade, RPM, _both(blade), omega=modes.omega[1], axis="coupled", pitch=8.0, damping=0.01)  # damped: fine


def test_blade_element_loads_drive_the_coupled_response_in_both_columns():
    """`Airloads.harmonic(n, "coupled")` is the pair [flatwise, edgewise] of the same harmonic; on the untwisted
    H-3 at zero pitch its coupled response is the two uncoupled responses."""
    h3 = mykl.h3()
    loads = airloads.blade_element(h3, RPM, chord=18.25, advance_ratio=0.25, theta1s=-4.0, inflow=[0.05, 0.01])
    pair = loads.harmonic(1, "coupled")
    np.testing.assert_array_equal(pair, np.stack([loads.harmonic(1), loads.harmonic(1, "edgewise")], axis=1))
    r = respond(h3, RPM, pair, harmonic=1, axis="coupled", damping=0.02)
    for k, axis in enumerate(("flatwise", "edgewise")):
        single = respond(h3, RPM, pair[:, k], harmonic=1, axis=axis, damping=0.02)
        np.testing.assert_allclose(r.deflection[:, k], single.deflection, rtol=0,
                                   atol=1e-10 * np.abs(single.deflection).max())


# ------------------------------------------------------------------ results and hub loads
def test_coupled_result_is_read_only_labelled_and_plots():
    import matplotlib

    matplotlib.use("Agg")
    blade = _twisted_h3()
    load = _both(blade)
    given = load.copy()
    r = respond(blade, RPM, load, harmonic=2, axis="coupled", damping=0.02, pitch=8.0)
    np.testing.assert_array_equal(load, given)
    assert r.deflection.shape == r.load.shape == (blade.n_stations, 2) and r.pitch == 8.0
    for name in ("deflection", "slope", "moment", "shear", "load", "tip", "root_shear"):
        with pytest.raises(ValueError):
            getattr(r, name)[0] = 1.0
    assert "coupled" in repr(r) and "lbf" in repr(r) and len(repr(r)) < 300
    top, bottom = r.plot("moment")
    assert len(top.get_lines()) == 2 and "phase" in bottom.get_ylabel()
    assert len(sweep(blade, RPM, load, harmonics=[1, 2, 3], axis="coupled").plot().get_lines()) == 2


def test_hub_root_loads_from_a_coupled_response_are_its_two_directions():
    """A coupled response of an untwisted blade gives the same rotating root loads as its flatwise and
    edgewise parts."""
    blade = mykl.h3()
    load = _both(blade)
    r = respond(blade, RPM, load, harmonic=2, axis="coupled", damping=0.02)
    parts = [respond(blade, RPM, load[:, k], harmonic=2, axis=a, damping=0.02)
             for k, a in enumerate(("flatwise", "edgewise"))]
    coupled, separate = RootLoads.from_responses([r]), RootLoads.from_responses(parts)
    for name in ("vertical", "inplane", "flap_moment", "lag_moment", "radial"):
        np.testing.assert_allclose(getattr(coupled, name), getattr(separate, name), rtol=1e-10,
                                   atol=1e-10 * np.abs(getattr(separate, name)).max())
