"""Frequency placement by stiffness regions: the targets are met on the tuned blade solved again, a single
region's factor is the root of omega(s) = band edge (brentq on mykl.solve), the gradients match central
differences of mykl.solve, and bad regions are refused naming the field.

Gradient tolerance: central differences with relative step h = 1e-5 on factors and masses of order one
have truncation ~ h^2 |omega'''| ~ 1e-10 of the derivative and rounding ~ 1e-13 omega / h;
the analytic gradients carry the sensitivities' own O(1e-10) differences. 1e-6 of the largest is far above both.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

import mykl
from mykl.blade import Blade
from mykl.placement import _Model
from mykl.stiffness_regions import resolve_regions

MARGIN = 0.10


def _stiffened(blade, stations, s):
    e = np.array(blade.ei_flat)
    e[stations[0]:stations[1] + 1] *= s
    return blade.replace(ei_flat=e)


def test_h3_mode_near_5_per_rev_moved_to_the_margin_by_stiffening_one_region():
    blade = mykl.h3()
    region = (12, 19)
    p = mykl.place(blade, 203.0, [mykl.Target(mode=3, per_rev=5, margin=MARGIN)],
                   stiffness=[mykl.Region(stations=region, bounds=(1.0, 6.0))])
    s = float(p.stiffness_factors[0])
    assert p.total_added_mass == 0 and np.array_equal(p.tuned.mass, blade.mass)
    # independent: the hand-built stiffened blade, solved again
    again = mykl.solve(_stiffened(blade, region, s), 203.0, "flatwise", modes=4).per_rev[2]
    assert again >= 5 * (1 + MARGIN) - 1e-8
    # the least factor that reaches the upper band edge: omega increases with s, so the root is the optimum
    exact = brentq(lambda f: mykl.solve(_stiffened(blade, region, f), 203.0, "flatwise", modes=4).per_rev[2]
                   - 5 * (1 + MARGIN), 1.0, 6.0, xtol=1e-12)
    assert s == pytest.approx(exact, rel=1e-6)
    assert "ei_flat x" in repr(p) and "stations 12-19" in repr(p)


def _torsion_blade(n=12):
    return Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=n, root_radius=10.0, gj=1e5, flap_inertia=1e-4,
                         lag_inertia=0.03, cg_offset=0.8)


@pytest.mark.parametrize("blade,axis,regions", [
    (mykl.h3(), "flatwise", [mykl.Region(stations=(3, 8), bounds=(0.5, 2.0)),
                             mykl.Region(radius=(250.0, 340.0), bounds=(0.5, 2.0))]),
    (_torsion_blade(), "coupled", [mykl.Region(stations=(2, 6), fields=("ei_flat", "gj")),
                                   mykl.Region(radius=(60.0, 110.0), fields=("ei_edge", "gj"))]),
], ids=["h3-flatwise", "flap-lag-torsion"])
def test_gradients_match_finite_differences(blade, axis, regions):
    kind = "flt" if axis == "coupled" else axis
    rpm = 203.0 if axis == "flatwise" else 300.0
    model = _Model(blade, rpm, axis, np.array([4, blade.n_stations - 1]), 4, resolve_regions(blade, regions, kind))
    x = np.array([0.01 * blade.total_mass, 0.02 * blade.total_mass, 0.3, 0.0, 0.0, 0.2])  # s = 1.3 and 0.8
    w, jac = model(x)
    assert jac.shape == (4, x.size)
    h = 1e-5
    for k in range(x.size):
        step = h * max(abs(x[k]), 0.1 if k >= 2 else 0.01 * blade.total_mass)
        plus, minus = x.copy(), x.copy()
        plus[k] += step
        minus[k] -= step
        if k < 2:  # the model clips masses at 0: stay positive
            assert minus[k] > 0
        fd = (mykl.solve(model.tuned(plus), rpm, axis, modes=4).omega
              - mykl.solve(model.tuned(minus), rpm, axis, modes=4).omega) / (2 * step)
        tol = 1e-6 * np.max(np.abs(jac), axis=1) + 1e-13 * w / step
        assert np.all(np.abs(jac[:, k] - fd) <= tol), (k, jac[:, k], fd)


def test_mass_and_stiffness_together_meet_the_target_on_the_tuned_blade():
    blade = _torsion_blade()
    r = mykl.solve(blade, 300.0, "coupled", modes=4)
    k = r.character.index("torsion")
    goal = 1.05 * r.omega[k]
    p = mykl.place(blade, 300.0, [mykl.Target(mode=k + 1, omega=goal)], axis="coupled", stations=[6],
                   stiffness=mykl.Region(stations=(1, 6), fields=("gj",), bounds=(0.8, 1.5)), stiffness_cost=0.1)
    gj = np.array(blade.gj)
    gj[1:7] *= p.stiffness_factors[0]
    m = np.array(blade.mass)
    m[6] += p.added_mass[6]
    again = mykl.solve(blade.replace(gj=gj, mass=m), 300.0, "coupled", modes=4).omega[k]
    assert again == pytest.approx(goal, rel=1e-7)
    assert p.stiffness_factors[0] > 1 and not p.stiffness_factors.flags.writeable


@pytest.mark.parametrize("region,match", [
    (mykl.Region(stations=(0, 4)), "outside the blade"), (mykl.Region(stations=(5, 3)), "outside the blade"),
    (mykl.Region(stations=(3, 21)), "outside the blade"), (mykl.Region(radius=(400.0, 500.0)), "no segment"),
    (mykl.Region(radius=(100.0, 100.2)), "no segment"), (mykl.Region(radius=(200.0, 100.0)), "r0 < r1"),
    (mykl.Region(), "exactly one"), (mykl.Region(stations=(2, 3), radius=(10.0, 20.0)), "exactly one"),
    (mykl.Region(stations=(2, 3), bounds=(1.2, 2.0)), "bounds"), (mykl.Region(stations=(2, 3), bounds=(0.0, 2.0)),
                                                                  "bounds"),
    (mykl.Region(stations=(2, 3), bounds=(0.5, float("inf"))), "bounds"),
    (mykl.Region(stations=(2, 3), fields=("gj",)), "fields"), (mykl.Region(stations=(2, 3), fields=()), "fields"),
    ([mykl.Region(stations=(2, 5)), mykl.Region(stations=(5, 8))], "overlaps"), ("ei_flat", "mykl.Region"),
])
def test_bad_regions_name_the_field(region, match):
    with pytest.raises(mykl.InputError, match=match) as exc:
        mykl.place(mykl.h3(), 203.0, [mykl.Target(mode=3, per_rev=5)], stiffness=region)
    assert exc.value.field == "stiffness"


def test_bad_stiffness_cost_names_the_field():
    with pytest.raises(mykl.InputError) as exc:
        mykl.place(mykl.h3(), 203.0, [mykl.Target(mode=3, per_rev=5)], stiffness=mykl.Region(stations=(12, 19)),
                   stiffness_cost=-1.0)
    assert exc.value.field == "stiffness_cost"


def test_torsion_frequency_placed_by_the_whole_blade_gj_is_the_square_of_the_frequency_ratio():
    """At rest with a clamped pitch root omega is proportional to sqrt(GJ) (scaling every GJ): a 10 % higher first
    torsion frequency needs the factor 1.1^2 = 1.21 exactly."""
    rod = Blade.uniform(100.0, 0.01, 1e6, segments=20, gj=1e5, flap_inertia=1e-4, lag_inertia=0.03)
    w = mykl.solve(rod, 0.0, "torsion", modes=2).omega
    p = mykl.place(rod, 0.0, [mykl.Target(mode=1, omega=1.1 * w[0])], axis="torsion",
                   stiffness=mykl.Region(stations=(1, 20), fields=("gj",), bounds=(0.5, 2.0)))
    assert p.stiffness_factors[0] == pytest.approx(1.21, rel=1e-9)
    np.testing.assert_allclose(mykl.solve(rod.replace(gj=1.21 * rod.gj), 0.0, "torsion", modes=2).omega,
                               1.1 * w, rtol=1e-12)
    assert "rad/s" in repr(p) and np.isnan(p.per_rev_after).all()
    with pytest.raises(mykl.InputError) as exc:  # no tuning masses in the uncoupled torsion
        mykl.place(rod, 0.0, [mykl.Target(mode=1, omega=1.1 * w[0])], axis="torsion", stations=[5])
    assert exc.value.field == "stations"
    with pytest.raises(mykl.InputError) as exc:
        mykl.place(rod, 0.0, [mykl.Target(mode=1, omega=1.1 * w[0])], axis="torsion",
                   stiffness=mykl.Region(stations=(1, 20), fields=("ei_flat",)))
    assert exc.value.field == "stiffness"


def test_chapter_12_stiffening_estimate_is_first_order_in_the_factor():
    """The exercise's estimate: mode 3's per rev plus 0.1 times d(per rev)/ds of the region's factor, the derivative
    here by central differences of mykl.solve on the stiffened blade; the exact 10 % answer differs at second order."""
    from mykl.exercises.ch12 import REGION, STIFFENING, _stiffening_estimate

    blade = mykl.h3()
    h = 1e-5
    plus, minus = (mykl.solve(_stiffened(blade, REGION, 1 + s * h), 203.0, "flatwise", modes=3).per_rev[2]
                   for s in (1, -1))
    base = mykl.solve(blade, 203.0, "flatwise", modes=3).per_rev[2]
    assert _stiffening_estimate() == pytest.approx(base + STIFFENING * (plus - minus) / (2 * h), rel=1e-9)
    exact = mykl.solve(_stiffened(blade, REGION, 1 + STIFFENING), 203.0, "flatwise", modes=3).per_rev[2]
    assert 0 < _stiffening_estimate() - exact < STIFFENING**2 * abs(base)  # concave in s: the estimate is high


# ------------------------------------------------------------------ the pitch link as a design variable
LINK = 1e3  # against the blade's own torsional stiffness GJ / L = 1e3 lbf in/rad: the first torsion mode leans on it


def _with_link(blade, s):
    return blade.replace(pitch_link_stiffness=s * blade.pitch_link_stiffness)


@pytest.mark.parametrize("axis,per_rev,margin", [("torsion", 1.1, 0.03), ("coupled", 0.6, 0.05)],
                         ids=["torsion", "flap-lag-torsion"])
def test_first_torsion_mode_moved_out_of_a_band_by_the_pitch_link_alone(axis, per_rev, margin):
    """The link's factor is the least one that moves the first torsion mode out of the band: omega increases with
    the link, so on each side the factor that puts the mode on the band edge is a root of omega(s) - edge (brentq on
    mykl.solve), and the optimum is the nearer of them to 1. Tolerance: the optimiser's constraint holds to 1e-8 of
    the edge, and d ln omega / d ln s is 0.07 (torsion) to 0.13 (flap-lag-torsion) here, so the factor is good to
    ~1.5e-7; 1e-6."""
    blade = _torsion_blade().replace(pitch_link_stiffness=LINK)
    rpm = 300.0
    r = mykl.solve(blade, rpm, axis, modes=4)
    k = r.character.index("torsion") if axis == "coupled" else 0
    assert abs(r.per_rev[k] / per_rev - 1) < margin  # it starts inside the band
    p = mykl.place(blade, rpm, [mykl.Target(mode=k + 1, per_rev=per_rev, margin=margin)], axis=axis,
                   stiffness=[mykl.PitchLink(bounds=(0.25, 4.0))])
    s = p.pitch_link_factor
    assert s == p.stiffness_factors[0] and p.total_added_mass == 0 and not p.stiffness_factors.flags.writeable
    assert p.tuned.pitch_link_stiffness == pytest.approx(s * LINK, rel=1e-15)
    again = mykl.solve(_with_link(blade, s), rpm, axis, modes=4).per_rev[k]  # independent: the hand-built blade
    assert abs(again / per_rev - 1) >= margin - 1e-8

    def off_edge(f, side):
        return mykl.solve(_with_link(blade, f), rpm, axis, modes=4).per_rev[k] - per_rev * (1 + side * margin)

    up, down = brentq(off_edge, 1.0, 4.0, args=(1,), xtol=1e-12), brentq(off_edge, 0.25, 1.0, args=(-1,), xtol=1e-12)
    least = min((up, down), key=lambda f: abs(f - 1))
    assert s == pytest.approx(least, rel=1e-6), (s, up, down)
    assert "pitch_link_stiffness x" in repr(p) and "(root)" in repr(p)
    assert f"pitch_link_stiffness x {s:.3g}" in p.plot(rpm=[0.0, 300.0]).get_title()


def test_pitch_link_and_region_gradients_match_finite_differences():
    """d omega / d s of the link's factor, k_p d omega / d k_p, and a GJ region's beside it, against central
    differences of mykl.solve on the tuned blade (the module's tolerance, see its text)."""
    blade = _torsion_blade().replace(pitch_link_stiffness=LINK)
    for axis, kind in (("torsion", "torsion"), ("coupled", "flt")):
        regions = resolve_regions(blade, [mykl.Region(stations=(2, 6), fields=("gj",)), mykl.PitchLink()], kind)
        model = _Model(blade, 300.0, axis, np.zeros(0, dtype=int), 4, regions)
        x = np.array([0.3, 0.0, 0.0, 0.4])  # s = 1.3 on the region and 0.6 on the link
        w, jac = model(x)
        assert jac.shape == (4, 4)
        h = 1e-5
        for k in range(x.size):
            plus, minus = x.copy(), x.copy()
            plus[k] += h * 0.5
            minus[k] -= h * 0.5
            fd = (mykl.solve(model.tuned(plus), 300.0, axis, modes=4).omega
                  - mykl.solve(model.tuned(minus), 300.0, axis, modes=4).omega) / h
            tol = 1e-6 * np.max(np.abs(jac), axis=1) + 1e-13 * w / h
            assert np.all(np.abs(jac[:, k] - fd) <= tol), (axis, k, jac[:, k], fd)
    assert model.tuned(x).pitch_link_stiffness == pytest.approx(0.6 * LINK, rel=1e-15)
    assert blade.pitch_link_stiffness == LINK  # the user's blade is not changed


def test_a_pitch_link_factor_is_refused_where_the_link_does_not_act():
    for blade, axis in ((mykl.h3(), "flatwise"), (mykl.h3(), "coupled"),
                        (_torsion_blade().replace(pitch_link_stiffness=LINK), "edgewise")):
        with pytest.raises(mykl.InputError, match="pitch_link_stiffness") as exc:
            mykl.place(blade, 203.0, [mykl.Target(mode=1, per_rev=5)], axis=axis, stiffness=[mykl.PitchLink()])
        assert exc.value.field == "stiffness"
    with pytest.raises(mykl.InputError, match="finite pitch_link_stiffness") as exc:  # clamped in pitch
        mykl.place(_torsion_blade(), 300.0, [mykl.Target(mode=1, per_rev=1.3)], axis="torsion",
                   stiffness=mykl.PitchLink())
    assert exc.value.field == "pitch_link_stiffness"
    p = mykl.place(mykl.h3(), 203.0, [mykl.Target(mode=3, per_rev=5, margin=MARGIN)],
                   stiffness=[mykl.Region(stations=(12, 19), bounds=(1.0, 6.0))])
    assert p.pitch_link_factor == 1.0  # not a design variable: the blade's own


@pytest.mark.parametrize("kwargs,field", [({}, "stiffness"), ({"stations": [2]}, "stations")])
def test_torsion_placement_without_stiffness_or_with_stations_names_the_field_it_starts_with(kwargs, field):
    """The message starts with the field it names (it said "stations:" while naming stiffness)."""
    blade = Blade.uniform(10.0, segments=4, mass_per_length=1.0, ei_flat=1e3, ei_edge=1e4, gj=1e2,
                          flap_inertia=0.01, lag_inertia=0.1, pitch_link_stiffness=10.0)
    extra = {} if kwargs == {} else {"stiffness": mykl.PitchLink()}
    with pytest.raises(mykl.InputError) as exc:
        mykl.place(blade, 30, [mykl.Target(1, omega=5.0)], axis="torsion", **kwargs, **extra)
    assert exc.value.field == field and str(exc.value).startswith(f"{field}: ")
