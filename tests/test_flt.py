"""Coupled flap-lag-torsion (transfer matrices with torsion): the continuum, the uncoupled limits, close roots."""

import math

import numpy as np
import pytest
from flt_reference import flap_torsion

import mykl
from mykl import derivation_torsion as dt
from mykl.blade import Blade
from mykl.flt import build, propagate, solve_flt
from mykl.torsion import solve_torsion

L, M, EI, GJ, I_F, I_L, R0 = 100.0, 0.01, 1.0e6, 1.0e5, 1.0e-4, 0.03, 10.0


def _blade(n, e=0.8, **kw):
    base = dict(ei_edge=1e3 * EI, segments=n, root_radius=R0, gj=GJ, flap_inertia=I_F, lag_inertia=I_L,
                cg_offset=e)
    base.update(kw)
    return Blade.uniform(L, M, EI, **base)


def _flap_torsion(res):
    """The modes of an untwisted blade at zero pitch that are not lag (the lag is then uncoupled)."""
    keep = res.shapes.energy[:, 1] < 0.5
    return res.omega[keep]


def test_station_matrices_hold_the_classical_terms():
    Mp, Kp = dt.station_matrices()
    m, e, b, r, Om = dt.m_s, dt.e_s, dt.beta, dt.r_s, dt.Om
    simplify = dt.sp.simplify
    assert simplify(Mp[0, 4] - m * e * dt.sp.cos(b)) == 0 and simplify(Mp[2, 4] + m * e * dt.sp.sin(b)) == 0
    assert simplify(Mp[4, 4] - (dt.I_flap + dt.I_lag)) == 0
    assert simplify(Kp[2, 2] + m * Om**2) == 0
    assert simplify(Kp[4, 4] - dt.propeller_moment().subs(dt.theta, b)) == 0
    assert simplify(Kp[1, 4] - m * Om**2 * e * r * dt.sp.cos(b)) == 0
    assert Mp == Mp.T and Kp == Kp.T


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [0.0, 300.0])
def test_cg_offset_flap_torsion_converges_to_the_continuum(rpm):
    ref = flap_torsion(L, M, 0.8, I_F, I_L, EI, GJ, rpm * math.pi / 30, r0=R0, N=64, modes=5)
    check = flap_torsion(L, M, 0.8, I_F, I_L, EI, GJ, rpm * math.pi / 30, r0=R0, N=48, modes=5)
    assert np.max(np.abs(check / ref - 1)) < 1e-8  # the collocation has converged
    err = np.array([_flap_torsion(solve_flt(_blade(n), rpm, modes=7))[:5] / ref - 1 for n in (40, 80, 160)])
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 2) < 0.02), order
    extrapolated = (4 * err[-1] - err[-2]) / 3
    assert np.all(np.abs(extrapolated) < 1e-6), extrapolated


def test_without_offset_torsion_is_the_holzer_analysis():
    b = _blade(20, e=0.0, twist=-8.0)
    for rpm, pitch in ((0.0, 0.0), (300.0, 6.0)):
        res = solve_flt(b, rpm, modes=12, pitch=pitch)
        tors = solve_torsion(b, rpm, modes=3, pitch=pitch).omega
        got = res.omega[np.array(res.character) == "torsion"][:3]
        np.testing.assert_allclose(got, tors, rtol=1e-12)


def test_without_offset_or_inertia_bending_is_the_flap_lag_analysis():
    # a vanishing rotary inertia: the flap-lag modes of the torsion-free analysis, twisted and rotating
    b = _blade(20, e=0.0, twist=-10.0, ei_edge=3 * EI, flap_inertia=1e-14, lag_inertia=1e-13, gj=1.0)
    for rpm in (0.0, 300.0):
        res = solve_flt(b, rpm, modes=6, pitch=4.0)
        ref = mykl.solve(b, rpm, axis="coupled", modes=6, pitch=4.0)
        np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-9)


def test_coincident_and_close_torsion_and_flap_roots():
    base = _blade(16, e=0.0)
    flap2 = solve_flt(base, 0.0, modes=10)
    f_flap = flap2.omega[[c == "flap" for c in flap2.character]][1]
    f_tors = solve_torsion(base, 0.0, modes=1).omega[0]
    tuned = base.replace(gj=base.gj * (f_flap / f_tors) ** 2)  # torsion frequencies scale with sqrt(GJ)
    res = solve_flt(tuned, 0.0, modes=10)
    k = int(np.argmin(np.abs(res.omega - f_flap)))
    pair = res.omega[k:k + 2] if res.omega[k + 1] - res.omega[k] < res.omega[k] - res.omega[k - 1] else \
        res.omega[k - 1:k + 1]
    np.testing.assert_allclose(pair, [f_flap, f_flap], rtol=1e-10)
    assert sorted(res.character[k - 1:k + 2]).count("torsion") >= 1
    # a tiny offset splits the double root: both members are found, in order, and distinct
    split = solve_flt(tuned.replace(cg_offset=np.full(17, 1e-4)), 0.0, modes=10).omega
    assert np.all(np.diff(split) > 0)
    near = split[np.abs(split / f_flap - 1) < 1e-3]
    assert near.size == 2 and 0 < near[1] - near[0] < 1e-3 * f_flap


def test_count_is_the_number_of_roots_below():
    b = _blade(12, twist=-6.0, ei_edge=2.5 * EI)
    res = solve_flt(b, 250.0, modes=12, pitch=5.0)
    chain = build(b, 250.0, 5.0)
    mids = np.concatenate([[0.5 * res.omega[0]], 0.5 * (res.omega[:-1] + res.omega[1:])]) ** 2
    np.testing.assert_array_equal(propagate(chain, mids).count, np.arange(12))


def test_hinged_blade_rigid_modes_and_shapes():
    b = _blade(12, root="hinged")
    res = solve_flt(b, 0.0, modes=4)
    assert np.all(res.omega[:2] == 0.0) and np.all(res.omega[2:] > 0)
    spun = solve_flt(b, 300.0, modes=4)
    assert np.all(spun.omega > 0)
    assert not spun.shapes.flap.flags.writeable and spun.shapes.energy.shape == (4, 3)
    assert np.allclose(spun.shapes.energy.sum(axis=1), 1.0)
    assert "torsion" in spun.character or "flap" in spun.character
    assert spun.to_csv().startswith("mode,cpm,radius_in,flap_in,lag_in,twist_rad,normalised_to")


def test_bad_coupled_inputs():
    with pytest.raises(mykl.InputError) as err:
        solve_flt(_blade(6, lag_inertia=1e-4), 0.0)  # I_flap + I_lag < m e^2
    assert err.value.field == "lag_inertia"
    with pytest.raises(mykl.InputError) as err:
        solve_flt(_blade(6), 0.0, pitch=float("inf"))
    assert err.value.field == "pitch"
    with pytest.raises(mykl.InputError) as err:
        solve_flt(Blade.uniform(L, M, EI, segments=4), 0.0)
    assert err.value.field == "gj"


def test_solve_dispatches_to_the_torsion_analyses():
    b = _blade(10)
    np.testing.assert_array_equal(mykl.solve(b, 300.0, axis="torsion", modes=3).omega,
                                  solve_torsion(b, 300.0, modes=3).omega)
    coupled = mykl.solve(b, 300.0, axis="coupled", modes=4)
    np.testing.assert_array_equal(coupled.omega, solve_flt(b, 300.0, modes=4).omega)
    assert "torsion" in coupled.character and coupled.hz.shape == (4,)
    # a blade without torsion properties: the flap-lag analysis exactly as before
    plain = Blade.uniform(L, M, EI, segments=10)
    assert type(mykl.solve(plain, 300.0, axis="coupled", modes=3)) is mykl.ModalResult
    for kw in (dict(convention="thesis"), dict(omega_range=(0.0, 100.0), modes=None), dict(near=[1.0, 2.0])):
        with pytest.raises(mykl.InputError) as err:
            mykl.solve(b, 300.0, axis="coupled", **{"modes": 2, **kw})
        assert err.value.field == next(iter(kw))
    with pytest.raises(mykl.InputError) as err:
        mykl.solve(plain, 0.0, axis="torsion")
    assert err.value.field == "gj"
    res = mykl.solve(b, 0.0, axis="coupled", modes=3)
    assert res.plot(quantity="twist") is not None and res.to_dict()["shapes"]["twist"]
