"""Uncoupled torsion (Holzer-Myklestad): closed forms, the propeller moment, an assembled model, the count."""

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

import mykl
from mykl import derivation_torsion as dt
from mykl.blade import Blade
from mykl.torsion import build, propagate, solve_torsion

L, GJ, I_FLAP, I_LAG = 100.0, 1.0e6, 0.05, 0.45  # in, lbf in^2, lbf s^2 (per inch of blade)
I_P = I_FLAP + I_LAG


def _uniform(n, **kw):
    return Blade.uniform(L, 0.01, 1e6, segments=n, gj=GJ, flap_inertia=I_FLAP, lag_inertia=I_LAG, **kw)


def _order(errors):
    return np.log2(np.abs(errors[:-1] / errors[1:]))


def test_derived_relations_are_holzers():
    assert dt.field_matrix() == dt.sp.Matrix([[1, 0], [-dt.l / dt.GJ, 1]])
    assert dt.point_matrix() == dt.sp.Matrix([[1, dt.I_tor * dt.w**2 - dt.P_prop], [0, 1]])
    P = dt.propeller_moment()
    assert dt.sp.simplify(P - dt.Om**2 * (dt.I_lag - dt.I_flap) * dt.sp.cos(2 * dt.theta)) == 0


def test_uniform_clamped_free_converges_at_second_order_to_the_closed_form():
    k = np.arange(1, 5)
    exact = (2 * k - 1) * math.pi / (2 * L) * math.sqrt(GJ / I_P)
    ns = [20, 40, 80, 160]
    err = np.array([solve_torsion(_uniform(n), 0, modes=4).omega / exact - 1 for n in ns])
    order = _order(err)
    assert np.all(np.abs(order - 2) < 0.02), order
    # one Richardson step on the second-order error leaves the fourth-order remainder
    extrapolated = (4 * err[-1] - err[-2]) / 3
    assert np.all(np.abs(extrapolated) < 1e-6), extrapolated


@pytest.mark.parametrize("pitch", [0.0, 12.0])
def test_propeller_moment_adds_omega_squared_to_every_mode(pitch):
    b = _uniform(30)
    rest = solve_torsion(b, 0, modes=8, pitch=pitch).omega
    for rpm in (200.0, 1000.0):
        Om = rpm * math.pi / 30
        spun = solve_torsion(b, rpm, modes=8, pitch=pitch).omega
        expected = rest**2 + Om**2 * (I_LAG - I_FLAP) / I_P * math.cos(2 * math.radians(pitch))
        np.testing.assert_allclose(spun**2, expected, rtol=1e-13)


def _assembled(blade, rpm, pitch=0.0):
    """The lumped model as matrices: K (segment springs + pitch link) + P - w^2 M on the station twists."""
    n = blade.n_stations
    k = blade.gj[1:] / blade.segment_lengths
    K = np.zeros((n, n))
    for j, kj in enumerate(k):
        K[np.ix_([j, j + 1], [j, j + 1])] += kj * np.array([[1, -1], [-1, 1]])
    Om = rpm * math.pi / 30
    ang = np.radians(blade.twist + pitch)
    K += np.diag(Om**2 * (blade.section("lag_inertia") - blade.section("flap_inertia")) * np.cos(2 * ang))
    M = np.diag(blade.section("flap_inertia") + blade.section("lag_inertia"))
    if math.isfinite(blade.pitch_link_stiffness):
        K[0, 0] += blade.pitch_link_stiffness
        keep = np.arange(n)
    else:
        keep = np.arange(1, n)
    return K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]


@pytest.mark.parametrize("link", [math.inf, 3.0e5])
def test_tapered_twisted_blade_matches_the_assembled_eigenproblem(link):
    n = 24
    r = np.linspace(20.0, 260.0, n + 1)
    taper = 1.5 - r / 400
    b = Blade(radius=r, mass=0.02 * taper, ei_flat=np.full(n + 1, 1e7), gj=2e6 * taper**3,
              flap_inertia=0.01 * taper, lag_inertia=0.6 * taper**2, twist=-8.0 * (r - 20) / 240,
              pitch_link_stiffness=link)
    for rpm, pitch in ((0.0, 0.0), (300.0, 8.0)):
        K, M = _assembled(b, rpm, pitch)
        ref = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True))[:10]
        got = solve_torsion(b, rpm, modes=10, pitch=pitch).omega
        np.testing.assert_allclose(got, ref, rtol=1e-12)
        # the count at points between and around the roots is the number of roots below
        chain = build(b, rpm, pitch)
        trial = np.concatenate([0.5 * (ref[:-1] + ref[1:]), [0.5 * ref[0]]]) ** 2
        h = propagate(chain, trial)
        np.testing.assert_array_equal(h.count, [np.count_nonzero(ref**2 < t) for t in trial])


def test_pitch_link_against_the_spring_root_closed_form():
    # phi = cos(beta (L - r)): the spring root GJ phi'(0) = k_p phi(0) gives beta L tan(beta L) = k_p L / GJ
    kp = 2.0 * GJ / L
    roots = [scipy.optimize.brentq(lambda x: x * math.tan(x) - kp * L / GJ, (j - 1) * math.pi + 1e-9,
                                   (j - 0.5) * math.pi - 1e-9) for j in (1, 2, 3)]
    exact = np.array(roots) / L * math.sqrt(GJ / I_P)
    err = np.array([solve_torsion(_uniform(n, pitch_link_stiffness=kp), 0, modes=3).omega / exact - 1
                    for n in (40, 80, 160)])
    assert np.all(np.abs(_order(err) - 2) < 0.03)
    assert np.all(np.abs((4 * err[-1] - err[-2]) / 3) < 1e-7)
    # a softer pitch link lowers the first torsion frequency; an infinitely stiff one is the clamp
    first = [solve_torsion(_uniform(40, pitch_link_stiffness=k), 0, modes=1).omega[0] for k in (1e3, 1e5, 1e7, 1e12)]
    assert np.all(np.diff(first) > 0)
    assert first[-1] == pytest.approx(solve_torsion(_uniform(40), 0, modes=1).omega[0], rel=1e-6)


def test_rigid_blade_on_a_pitch_link_is_a_single_degree_of_freedom():
    kp = 5.0e3
    b = _uniform(10, pitch_link_stiffness=kp).replace(gj=np.full(11, 1e15))
    rpm = 250.0
    Om = rpm * math.pi / 30
    expected = math.sqrt((kp + Om**2 * (I_LAG - I_FLAP) * L) / (I_P * L))
    assert solve_torsion(b, rpm, modes=1).omega[0] == pytest.approx(expected, rel=1e-8)


@pytest.mark.parametrize("method", ["transfer", "eigen"])
def test_a_chain_of_round_numbers_is_the_lumped_closed_form(method):
    """Round inputs make a station's twist exactly zero at trial frequencies (here k / I = 8000): the count must
    still see that pivot. The clamped-free chain of n equal inertias I and springs k has
    omega_j = 2 sqrt(k / I) sin((2j - 1) pi / (2 (2n + 1))) (every mode, to rounding)."""
    n, k, inertia = 8, 80.0, 0.01
    b = Blade(radius=np.linspace(0.0, 10.0, n + 1), mass=np.r_[0.0, np.ones(n)], ei_flat=np.full(n + 1, 1e3),
              gj=np.full(n + 1, k * 1.25), lag_inertia=np.r_[0.0, np.full(n, inertia)])
    j = np.arange(1, n + 1)
    expected = 2 * math.sqrt(k / inertia) * np.sin((2 * j - 1) * math.pi / (2 * (2 * n + 1)))
    np.testing.assert_allclose(mykl.solve(b, 0, "torsion", modes=n, method=method).omega, expected, rtol=1e-12)
    # stations without inertia between those with it: against the condensed eigenproblem solved here
    alternate = b.replace(lag_inertia=np.array([0, 0.1, 0, 0.1, 0, 0.1, 0, 0.1, 0.0]))
    K = (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)) * k
    K[-1, -1] = k
    a, c = np.arange(0, n, 2), np.arange(1, n, 2)  # stations 1, 3, 5, 7 have inertia (free dofs 0 .. n-1)
    condensed = K[np.ix_(a, a)] - K[np.ix_(a, c)] @ np.linalg.solve(K[np.ix_(c, c)], K[np.ix_(c, a)])
    reference = np.sqrt(scipy.linalg.eigh(condensed, 0.1 * np.eye(a.size), eigvals_only=True))
    np.testing.assert_allclose(mykl.solve(alternate, 0, "torsion", modes=4, method=method).omega, reference,
                               rtol=1e-12)


def test_shapes_unit_tip_twist_and_read_only():
    res = solve_torsion(_uniform(40), 0, modes=3)
    assert np.allclose(res.shapes.twist[:, -1], 1.0) and np.allclose(res.shapes.twist[:, 0], 0.0, atol=1e-12)
    # first mode: sin(pi r / 2L), at second order
    r = res.shapes.radius
    assert np.max(np.abs(res.shapes.twist[0] - np.sin(math.pi * r / (2 * L)))) < 1e-3
    assert not res.shapes.twist.flags.writeable and not res.omega.flags.writeable
    assert res.character == ["torsion"] * 3 and "torsion" in repr(res) and repr(res).startswith("TorsionResult(")
    assert res.to_csv().startswith("mode,cpm,radius_in,twist_rad_per_rad,torque_lbf_in_per_rad")


def test_bad_torsion_inputs():
    with pytest.raises(mykl.InputError) as err:
        solve_torsion(Blade.uniform(L, 0.01, 1e6, segments=5), 0)
    assert err.value.field == "gj"
    with pytest.raises(mykl.InputError) as err:
        solve_torsion(Blade.uniform(L, 0.01, 1e6, segments=5, gj=GJ), 0)
    assert err.value.field == "lag_inertia"
    with pytest.raises(mykl.InputError) as err:
        solve_torsion(_uniform(5), 0, modes=6)
    assert err.value.field == "modes"
    # more flap than lag inertia: the propeller moment destabilises a soft blade
    soft = Blade.uniform(L, 0.01, 1e6, segments=5, gj=1.0, flap_inertia=0.45, lag_inertia=0.05)
    with pytest.raises(mykl.InputError) as err:
        solve_torsion(soft, 300.0)
    assert err.value.field == "blade"
    with pytest.raises(mykl.InputError) as err:
        solve_torsion(_uniform(5), 0, pitch=float("nan"))
    assert err.value.field == "pitch"
