"""Forced response (mykl.respond) against closed forms, single-DOF formulas, modal superposition with the
solved modes and the energy balance; the airload helpers against exact integrals."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import mykl
from mykl import airloads
from mykl.derivation import numeric_field
from mykl.response import complex_fields, respond, sweep

EPS = np.finfo(float).eps


def _cantilever(segments, root="hingeless"):
    return mykl.Blade.uniform(1.0, 1.0, 1.0, segments=segments, root=root)


def _rigid(blade, factor=1e8):
    return blade.replace(ei_flat=blade.ei_flat * factor, ei_edge=blade.ei_edge * factor)


# ------------------------------------------------------------------ fields
def test_complex_field_is_the_exact_field_for_real_stiffness():
    T = np.array([0.0, 1e-3, 0.7, 40.0, 5e3])
    length, ei = np.full(5, 2.0), np.full(5, 9.0)
    ref = numeric_field("exact")(T, length, ei)
    np.testing.assert_allclose(complex_fields(T, length, ei + 0j).real, ref, rtol=1e-13, atol=1e-13 * np.abs(ref).max())


# ------------------------------------------------------------------ static limit
def test_static_cantilever_is_exact_for_its_point_loads_and_converges_to_ql4_over_8ei():
    """A massless segment's field matrix is exact, so the lumped static tip deflection is the exact sum of the
    point loads' influence coefficients a^2 (3L - a) / (6 EI); against the distributed load's q L^4/(8 EI)
    the lumping error falls as h^2."""
    errors = []
    for n in (10, 20, 40, 80):
        blade = _cantilever(n)
        q = airloads.uniform(blade, 1.0)
        tip = respond(blade, 0.0, q, harmonic=0).tip
        a = blade.radius
        assert tip.real == pytest.approx(np.sum(q * a**2 * (3 - a) / 6), rel=1e-13)
        assert abs(tip.imag) < 1e-15
        errors.append(abs(tip.real * 8 - 1))
    order = np.log2(np.array(errors[:-1]) / errors[1:])
    np.testing.assert_allclose(order, 2.0, atol=0.01)


@pytest.mark.parametrize("n", [0, 1, 2.5])
def test_rigid_flapping_blade_on_a_spring_follows_the_single_dof_response(n):
    """Rigid hinged blade, root spring K, rotating: beta = sum F a / (K + Omega^2 (I + e S) - w^2 I)."""
    blade = _rigid(mykl.h3()).replace(flap_spring=4e5)
    om = 203 * math.pi / 30
    w = n * om
    a = blade.radius - blade.radius[0]
    s, i = np.sum(blade.mass * a), np.sum(blade.mass * a**2)
    load = airloads.linear(blade, 0.0, 2.0)
    beta = np.sum(load * a) / (4e5 + om**2 * (i + blade.radius[0] * s) - w**2 * i)
    r = respond(blade, 203, load, harmonic=n)
    np.testing.assert_allclose(r.deflection, beta * a, rtol=1e-6, atol=1e-9 * abs(beta) * a[-1])
    assert r.root_moment == pytest.approx(4e5 * beta, rel=1e-6)


def test_rigid_lagging_blade_with_damper_and_outboard_hinge_follows_the_single_dof_response():
    """zeta = sum F a / (K + Omega^2 e S - w^2 I + i w C) about the lag hinge; hub stations do not move."""
    h3 = mykl.h3()
    j = 2
    blade = _rigid(h3).replace(lag_hinge_offset=h3.radius[j], lag_spring=2e5, lag_damper=3e4)
    om = 203 * math.pi / 30
    w = 1.0 * om
    e = blade.radius[j]
    a = blade.radius[j:] - e
    s, i = np.sum(blade.mass[j:] * a), np.sum(blade.mass[j:] * a**2)
    load = airloads.uniform(blade, 1.5)
    zeta = np.sum(load[j:] * a) / (2e5 + om**2 * e * s - w**2 * i + 1j * w * 3e4)
    r = respond(blade, 203, load, harmonic=1, axis="edgewise")
    np.testing.assert_allclose(r.deflection[j:], zeta * a, rtol=1e-6, atol=1e-9 * abs(zeta) * a[-1])
    assert np.all(r.deflection[:j] == 0)
    # the hub takes every load: the root shear is the sum of the loads and the inertia forces
    inertia = np.sum(blade.mass * (w**2 + om**2) * r.deflection)
    assert r.root_shear == pytest.approx(np.sum(load) + inertia, rel=1e-9)


# ------------------------------------------------------------------ modal superposition
def _superposed(blade, rpm, axis, load, w, damping=0.0):
    res = mykl.solve(blade, rpm, axis, modes=blade.n_stations - 1)
    phi = res.shapes.deflection
    mk = np.sum(blade.mass * phi**2, axis=1)
    q = (phi @ load) / (mk * (res.omega**2 * (1 + 1j * damping) - w**2))
    return q @ phi, q @ res.shapes.slope, q @ res.shapes.moment


@pytest.mark.parametrize("axis, n", [("flatwise", 3.0), ("flatwise", 0.6), ("edgewise", 2.0)])
def test_modal_superposition_with_all_solved_modes_reproduces_the_direct_response(axis, n):
    """Undamped rotating blade: the n lumped modes are a complete basis for the station deflections (and,
    the segments being massless, for the slopes and moments too)."""
    blade = mykl.h3()
    load = airloads.linear(blade, 0.5, 3.0)
    r = respond(blade, 203, load, harmonic=n, axis=axis)
    z, th, m = _superposed(blade, 203, axis, load, r.omega)
    for direct, modal in ((r.deflection, z), (r.slope, th), (r.moment, m)):
        np.testing.assert_allclose(modal, direct, rtol=0, atol=1e-10 * np.abs(direct).max())


def test_modal_superposition_with_structural_damping_at_rest():
    """Non-rotating: all stiffness is EI, so EI (1 + i g) is proportional damping and the undamped modes
    still uncouple it: K_k (1 + i g) - w^2 M_k per mode, exactly."""
    blade = _cantilever(12)
    load = airloads.linear(blade, 1.0, -0.5)
    w = 20.0
    r = respond(blade, 0.0, load, omega=w, damping=0.05)
    z, _, _ = _superposed(blade, 0.0, "flatwise", load, w, damping=0.05)
    np.testing.assert_allclose(z, r.deflection, rtol=0, atol=1e-11 * np.abs(r.deflection).max())


def test_few_modes_converge_to_the_direct_response():
    blade = mykl.h3()
    load = airloads.uniform(blade, 1.0)
    r = respond(blade, 203, load, harmonic=2)
    res = mykl.solve(blade, 203, "flatwise", modes=8)
    phi = res.shapes.deflection
    mk = np.sum(blade.mass * phi**2, axis=1)
    q = (phi @ load) / (mk * (res.omega**2 - r.omega**2))
    errs = [abs(q[:k] @ phi[:k, -1] - r.tip) / abs(r.tip) for k in (2, 4, 8)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 2e-3


# ------------------------------------------------------------------ resonance peaks
def _peak(blade, rpm, load, w0, damping, axis="flatwise"):
    f = lambda w: -abs(respond(blade, rpm, load, omega=w, damping=damping, axis=axis).tip)  # noqa: E731
    out = minimize_scalar(f, bracket=(0.99 * w0, w0, 1.01 * w0), tol=1e-10)
    return out.x, -out.fun


@pytest.mark.parametrize("g", [0.02, 0.002])
def test_peak_at_the_natural_frequency_with_height_set_by_the_damping(g):
    """Uniform cantilever at rest with loss factor g: mode 1's peak sits at w_1 (a hysteretic single mode
    peaks exactly at w_n), and its height is |phi_tip (phi . F)| / (M_1 w_1^2 g) up to the other modes'
    background, of relative size O(g)."""
    blade = _cantilever(20)
    load = airloads.uniform(blade, 1.0)
    res = mykl.solve(blade, 0.0, "flatwise", modes=2)
    w1 = res.omega[0]
    phi = res.shapes.deflection[0]
    height = abs(phi[-1] * (phi @ load)) / (np.sum(blade.mass * phi**2) * w1**2 * g)
    w_peak, peak = _peak(blade, 0.0, load, w1, g)
    assert w_peak == pytest.approx(w1, rel=5 * g**2)
    assert peak == pytest.approx(height, rel=2 * g)


def test_rotating_h3_peaks_at_the_solved_frequencies():
    blade = mykl.h3()
    load = airloads.uniform(blade, 1.0)
    res = mykl.solve(blade, 203, "flatwise", modes=3)
    for w in res.omega[1:]:
        w_peak, _ = _peak(blade, 203, load, w, 0.01)
        assert w_peak == pytest.approx(w, rel=1e-4)


def test_sweep_matches_respond_and_amplifies_near_the_crossing():
    blade = mykl.h3()
    load = airloads.uniform(blade, 1.0)
    s = sweep(blade, 203, load, harmonics=np.linspace(1, 10, 37), damping=0.02)
    assert s.tip[8] == pytest.approx(respond(blade, 203, load, harmonic=s.per_rev[8], damping=0.02).tip, rel=1e-13)
    near = np.argmin(abs(s.per_rev - 4.75))
    assert abs(s.tip[near]) > 5 * abs(s.tip[near - 4])


# ------------------------------------------------------------------ energy
@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_work_of_the_loads_equals_the_energy_dissipated(axis):
    blade = mykl.h3().replace(lag_spring=1e5, lag_damper=4e3)
    load = airloads.linear(blade, 0.2, 2.0) * np.exp(1j * np.linspace(0, 2, blade.n_stations))
    r = respond(blade, 203, load, harmonic=1.3, axis=axis, damping=0.03)
    assert r.work > 0
    assert np.all(r.dissipation > 0)
    assert r.work == pytest.approx(r.dissipation.sum() + r.damper_dissipation, rel=1e-11)
    if axis == "edgewise":
        assert r.damper_dissipation > 0.1 * r.work


def test_segment_dissipation_is_the_beam_element_energy_at_rest():
    """At rest the segment is the Euler-Bernoulli element: pi g u^T K u per cycle with the closed-form
    element stiffness (EI/l^3)[12, 6l, -12, 6l; ...], from the end displacements alone."""
    blade = _cantilever(8)
    load = airloads.uniform(blade, 1.0)
    r = respond(blade, 0.0, load, omega=7.0, damping=0.04)
    length = blade.segment_lengths[0]
    c = 1.0 / length**3
    k = c * np.array([[12, 6 * length, -12, 6 * length], [6 * length, 4 * length**2, -6 * length, 2 * length**2],
                      [-12, -6 * length, 12, -6 * length], [6 * length, 2 * length**2, -6 * length, 4 * length**2]])
    for j in range(blade.n_stations - 1):
        u = np.array([r.deflection[j], r.slope[j], r.deflection[j + 1], r.slope[j + 1]])
        assert r.dissipation[j] == pytest.approx(math.pi * 0.04 * np.real(u.conj() @ k @ u), rel=1e-9)


# ------------------------------------------------------------------ root hardware limits
def test_spring_limits_of_the_response():
    h3 = mykl.h3()
    load = airloads.uniform(h3, 1.0)
    hinged = respond(h3, 203, load, harmonic=2, damping=0.01)
    zero = respond(h3.replace(flap_spring=0.0), 203, load, harmonic=2, damping=0.01)
    np.testing.assert_allclose(zero.deflection, hinged.deflection, rtol=1e-14, atol=0)
    clamped = respond(h3.replace(root="hingeless", hinge_offset=None), 203, load, harmonic=2, damping=0.01)
    inf = respond(h3.replace(flap_spring=math.inf), 203, load, harmonic=2, damping=0.01)
    np.testing.assert_allclose(inf.deflection, clamped.deflection, rtol=1e-14, atol=1e-300)


# ------------------------------------------------------------------ inputs and results
@pytest.mark.parametrize("kwargs, field", [
    ({"load": [1.0, 2.0]}, "load"), ({"load": "wind"}, "load"), ({"load": np.full(21, np.nan)}, "load"),
    ({"damping": -0.1}, "damping"), ({"damping": "some"}, "damping"), ({"harmonic": -1}, "harmonic"),
    ({"harmonic": "1/rev"}, "harmonic"), ({"axis": "torsion"}, "axis"), ({"axis": "coupled"}, "load"),
    ({"rpm": -3}, "rpm"), ({"harmonic": 0.0, "rpm": 0.0}, "harmonic"),
])
def test_bad_inputs_name_the_field(kwargs, field):
    args = {"blade": mykl.h3(), "rpm": 203, "load": np.ones(21), "harmonic": 1.0}
    args.update(kwargs)
    with pytest.raises(mykl.InputError) as exc:
        respond(**args)
    assert exc.value.field == field


def test_undamped_resonance_is_refused_not_returned_as_a_huge_number():
    blade = _cantilever(10)
    w1 = mykl.solve(blade, 0.0, "flatwise", modes=1).omega[0]
    with pytest.raises(mykl.InputError) as exc:
        respond(blade, 0.0, airloads.uniform(blade, 1.0), omega=w1)
    assert exc.value.field == "omega" and str(exc.value).startswith("omega: ")  # the argument the user gave
    # rotating, at an n/rev that is a natural frequency: the refusal names the harmonic
    rpm = 300.0
    n = mykl.solve(blade, rpm, "flatwise", modes=1).omega[0] / (rpm * math.pi / 30)
    with pytest.raises(mykl.InputError) as exc:
        respond(blade, rpm, airloads.uniform(blade, 1.0), harmonic=n)
    assert exc.value.field == "harmonic"
    # at rest the result's repr gives the frequency in rad/s only (no n/rev at 0 RPM)
    text = repr(respond(blade, 0.0, airloads.uniform(blade, 1.0), omega=0.5 * w1))
    assert "nan" not in text and f"{0.5 * w1:.4g} rad/s" in text


def test_result_is_read_only_labelled_and_plots():
    import matplotlib

    matplotlib.use("Agg")
    load = np.zeros(21)
    load[-1] = 10.0
    given = load.copy()
    r = respond("h3", 203, load, harmonic=3, damping=0.02)
    np.testing.assert_array_equal(load, given)
    for name in ("deflection", "slope", "moment", "shear", "load"):
        with pytest.raises(ValueError):
            getattr(r, name)[0] = 1.0
    assert "lbf" in repr(r) and "3/rev" in repr(r) and len(repr(r)) < 300
    top, bottom = r.plot()
    assert top.get_title() and "phase" in bottom.get_ylabel()
    assert sweep("h3", 203, load, harmonics=[1, 2, 3]).plot().get_xlabel().startswith("excitation")


# ------------------------------------------------------------------ airloads
def test_uniform_and_linear_loads_integrate_exactly():
    """Each station takes the integral of q over its share (half of each adjacent segment), exactly for
    q up to cubic in r."""
    blade = mykl.h3()
    assert airloads.uniform(blade, 2.0).sum() == pytest.approx(2.0 * blade.length, rel=1e-14)
    r, r0, length = blade.radius, blade.root_radius, blade.length
    edges = np.concatenate([[r[0]], 0.5 * (r[:-1] + r[1:]), [r[-1]]])
    q = lambda x: 1.0 + 2.0 * (x - r0) / length  # noqa: E731
    share = (edges[1:] - edges[:-1]) * 0.5 * (q(edges[1:]) + q(edges[:-1]))
    np.testing.assert_allclose(airloads.linear(blade, 1.0, 3.0), share, rtol=1e-13)
    cubic = airloads.lumped(blade, lambda x: x**3)
    np.testing.assert_allclose(cubic, (edges[1:] ** 4 - edges[:-1] ** 4) / 4, rtol=1e-13)


def test_blade_element_hover_loads_against_closed_form():
    """Hover, uniform inflow, collective theta0, no cyclic: steady only; its total is
    1/2 rho c a Omega^2 (theta0 (R^3 - r0^3)/3 - lambda R (R^2 - r0^2)/2) exactly (quadratic in r)."""
    blade = mykl.h3()
    rho, c, a, lam = 1.2e-7, 18.25, 5.7, 0.06
    loads = airloads.blade_element(blade, 203, chord=c, density=rho, lift_slope=a, theta0=9.0, inflow=lam)
    om, R, r0 = 203 * math.pi / 30, blade.tip_radius, blade.root_radius
    th = math.radians(9.0)
    total = 0.5 * rho * c * a * om**2 * (th * (R**3 - r0**3) / 3 - lam * R * (R**2 - r0**2) / 2)
    assert loads.flatwise[0].sum().real == pytest.approx(total, rel=1e-13)
    assert np.abs(loads.flatwise[1:]).max() < 1e-12 * total


def test_blade_element_cyclic_pitch_gives_the_one_per_rev_load():
    """theta_1s sin(psi) in hover: L'_1 = 1/2 rho c a theta_1s Omega^2 r^2 sin(psi) = Re(-i ... exp(i psi))."""
    blade = mykl.h3()
    loads = airloads.blade_element(blade, 203, chord=18.0, density=1.2e-7, theta0=0.0, theta1s=-4.0, inflow=0.0,
                                   drag=0.0)
    om = 203 * math.pi / 30
    expected = airloads.lumped(blade, lambda r: 0.5 * 1.2e-7 * 18.0 * 5.73 * math.radians(-4.0) * om**2 * r**2)
    np.testing.assert_allclose(loads.harmonic(1), -1j * expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    assert np.abs(loads.flatwise[2:]).max() < 1e-12 * np.abs(expected).max()


def test_blade_element_inflow_harmonics_reach_five_per_rev():
    blade = mykl.h3()
    loads = airloads.blade_element(blade, 203, chord=18.0, inflow=[0.05, 0, 0, 0, 0.004, 0.003j],
                                   advance_ratio=0.25, theta1s=-3.0)
    assert abs(loads.flatwise[5].sum()) > 0 and abs(loads.flatwise[4].sum()) > 0
    r = respond(blade, 203, loads.harmonic(5), harmonic=5, damping=0.02)
    assert np.isfinite(r.tip)
    with pytest.raises(mykl.InputError) as exc:
        loads.harmonic(6)
    assert exc.value.field == "n"
    with pytest.raises(mykl.InputError) as exc:
        airloads.blade_element(blade, 203, chord=-1.0)
    assert exc.value.field == "chord"


def test_blade_element_samples_resolve_every_harmonic_asked_for_without_aliasing():
    """The loads are trigonometric polynomials in psi of degree D = max(3, L + 2, 2 L) (L the inflow's highest
    harmonic), so N > H + D samples give harmonics 0..H exactly: the fewest accepted equal a dense FFT to
    rounding; fewer are refused (they used to be accepted whenever N > 2 H, and aliased)."""
    blade = mykl.h3()
    for inflow, harmonics in ((0.05, 1), ([0.05, 0.0, 0.01j], 5), ([0.05, 0.0, 0.0, 0.0, 0.004], 5)):
        degree = max(3, len(np.atleast_1d(inflow)) + 1, 2 * (len(np.atleast_1d(inflow)) - 1))
        fewest = max(2 * harmonics, harmonics + degree) + 1
        kw = dict(chord=18.0, inflow=inflow, advance_ratio=0.3, theta1s=-3.0, harmonics=harmonics)
        dense = airloads.blade_element(blade, 203, samples=512, **kw)
        sparse = airloads.blade_element(blade, 203, samples=fewest, **kw)
        scale = np.abs(dense.flatwise).max()
        np.testing.assert_allclose(sparse.flatwise, dense.flatwise, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(sparse.edgewise, dense.edgewise, rtol=0, atol=1e-12 * np.abs(dense.edgewise).max())
        with pytest.raises(mykl.InputError) as exc:
            airloads.blade_element(blade, 203, samples=fewest - 1, **kw)
        assert exc.value.field == "samples" and str(fewest - 1) in str(exc.value)


def test_a_frequency_beyond_floating_point_is_refused_as_such_not_as_a_resonance():
    with pytest.raises(mykl.InputError) as exc:
        respond(mykl.h3(), 203, np.ones(21), harmonic=1e300)
    assert exc.value.field == "harmonic" and "floating point" in str(exc.value)
    assert "natural frequency" not in str(exc.value)
