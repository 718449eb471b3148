"""The batched fan (every speed in one stacked eigen solve, `mykl.eigen_speeds`) against the per-speed path.

References: the same sweep solved speed by speed (`mykl.solve(method="eigen")` at each speed, the
path the batch replaces; `batched` switched off), and the transfer-matrix sweep (the boundary
determinant with its exact Wittrick-Williams count, an independent solution of the same lumped
model). Both are the same model, so the tracked curves agree to rounding: 1e-10 relative (the
certified accuracy of `mykl.eigen_solve.ACCURACY`), mode shapes to 1e-6 of their largest value as in
`test_eigen_property` (a mode near the rigid threshold is determined only to eps ||K|| / w^2).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from test_property import blades

import mykl
from mykl import eigen_solve
from mykl.fans import sweep


def _per_speed(monkeypatch, *args, **kw):
    with monkeypatch.context() as m:
        m.setattr(sweep, "batched", lambda blade, axis: False)
        return mykl.fan(*args, **kw)


def _same_fan(got, ref, rtol=1e-10):
    assert got.omega.shape == ref.omega.shape
    assert got.family == ref.family and got.index == ref.index
    scale = np.abs(ref.omega).max()
    np.testing.assert_allclose(got.omega, ref.omega, rtol=rtol, atol=rtol * 1e-3 * scale)
    np.testing.assert_array_equal(got.perm, ref.perm)
    np.testing.assert_allclose(got.flap_fraction[~ref.degenerate], ref.flap_fraction[~ref.degenerate], atol=1e-6)
    for fam in ref.results:
        np.testing.assert_allclose(got.mac_min[fam], ref.mac_min[fam], atol=1e-6)
        for a, b in zip(got.results[fam], ref.results[fam]):
            assert a.rpm == b.rpm and a.axis == b.axis and a.pitch == b.pitch
            np.testing.assert_allclose(a.omega, b.omega, rtol=rtol, atol=rtol * 1e-3 * scale)
            top = float(b.omega.max())
            simple = (np.r_[True, np.diff(b.omega) > 1e-6 * top] & np.r_[np.diff(b.omega) > 1e-6 * top, True])
            for part in ("deflection", "slope", "moment", "shear"):
                x, y = getattr(a.shapes, part)[simple], getattr(b.shapes, part)[simple]
                np.testing.assert_allclose(x, y, rtol=0, atol=1e-6 * max(np.abs(y).max(), 1e-300))


CASES = {
    "h3 both": (mykl.h3, dict(axis="both", rpm=np.linspace(0.0, 243.6, 25))),
    "h3r both": (mykl.h3r, dict(axis="both", rpm=np.linspace(0.0, 243.6, 25))),
    "hinged on the axis": (lambda: mykl.Blade.uniform(1.0, 1.0, 1.0, segments=24, root="hinged", root_radius=0.0),
                           dict(axis="both", rpm=np.linspace(0.0, 40.0, 21))),
    "h3 root springs": (lambda: mykl.h3().replace(flap_spring=2e5, lag_spring=2e5),
                        dict(axis="both", rpm=np.linspace(0.0, 243.6, 13))),
    "h3 outboard lag hinge": (lambda: mykl.h3().replace(lag_hinge_offset=float(mykl.h3().radius[1])),
                              dict(axis="edgewise", rpm=np.linspace(0.0, 243.6, 13))),
    "coupled twisted": (lambda: mykl.Blade.uniform(1.0, 1.0, 1.0, 30.0, segments=20, twist=-12.0),
                        dict(axis="coupled", pitch=8.0, rpm=np.linspace(0.0, 60.0, 31))),
}


@pytest.mark.parametrize("case", list(CASES))
def test_batched_fan_equals_the_per_speed_fan(case, monkeypatch):
    make, kw = CASES[case]
    kw = dict(modes=5, progress=False, **kw)
    got = mykl.fan(make(), **kw)
    ref = _per_speed(monkeypatch, make(), **kw)
    _same_fan(got, ref)
    assert got.fallbacks == ref.fallbacks == {f: () for f in ref.results}


def test_batched_fan_equals_the_transfer_fan():
    h = mykl.h3()
    rpm = np.linspace(0.0, 243.6, 9)
    got = mykl.fan(h, rpm, axis="both", modes=5, progress=False)
    ref = mykl.fan(h, rpm, axis="both", modes=5, progress=False, method="transfer")
    _same_fan(got, ref)


def test_uncertified_speeds_are_solved_alone_and_reported(monkeypatch):
    """A speed the batch cannot certify goes to `mykl.solve` (here: every speed, with an impossible accuracy,
    so each is polished by the transfer search); the result is unchanged and the speeds are listed."""
    h = mykl.h3()
    rpm = np.array([0.0, 100.0, 203.0])
    ref = mykl.fan(h, rpm, axis="flatwise", modes=3, progress=False)
    monkeypatch.setattr(eigen_solve, "ACCURACY", 0.0)
    got = mykl.fan(h, rpm, axis="flatwise", modes=3, progress=False)
    assert got.fallbacks == {"flatwise": (0.0, 100.0, 203.0)}
    assert all(r.search == "transfer" for r in got.results["flatwise"])
    _same_fan(got, ref, rtol=1e-9)


def test_errors_at_a_speed_are_those_of_the_per_speed_path(monkeypatch):
    blade = mykl.Blade.uniform(1.0, 1.0, 1.0, segments=4)
    rpm = [0.0, 10.0, 1e4]  # the last speed tensions the segments beyond x_max
    with pytest.raises(mykl.InputError) as got:
        mykl.fan(blade, rpm, axis="flatwise", modes=3, progress=False)
    with pytest.raises(mykl.InputError) as ref:
        _per_speed(monkeypatch, blade, rpm, axis="flatwise", modes=3, progress=False)
    assert str(got.value) == str(ref.value) and got.value.field == "rpm"
    with pytest.raises(mykl.InputError, match="modes"):
        mykl.fan(blade, [0.0, 10.0], axis="flatwise", modes=5, progress=False)


@pytest.mark.slow
@settings(max_examples=25, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          phases=(Phase.explicit, Phase.generate))
@given(blades())
def test_random_blades_batched_fan_equals_the_per_speed_fan(case):
    blade, rpm, axis = case
    n_free = int(np.count_nonzero(blade.mass[1:] > 0)) * (2 if axis == "coupled" else 1)
    kw = dict(axis=axis, modes=min(3, n_free), progress=False, pitch=0.0)
    speeds = np.linspace(0.0, max(rpm, 1e-3), 5)  # at rest: a very slow rotation (near-rigid modes)

    def attempt(per_speed):
        mp = pytest.MonkeyPatch()
        try:
            if per_speed:
                mp.setattr(sweep, "batched", lambda blade, axis: False)
            return mykl.fan(blade, speeds, **kw)
        except mykl.InputError as exc:
            return str(exc)
        finally:
            mp.undo()

    got, ref = attempt(False), attempt(True)
    assert isinstance(got, str) == isinstance(ref, str), (got, ref)
    if isinstance(ref, str):
        assert got == ref
        return
    _same_fan(got, ref)


def test_a_fan_from_rest_of_a_hinged_blade_with_one_moving_mass():
    """One point mass m at r on a hinged, massless blade: it only turns about the hinge at e, so at rest its one
    flap and one lag mode are rigid (w = 0, a lone zero root the certification must not divide by), and turning
    the centrifugal force alone restores them: w^2 = Omega^2 r / (r - e) flapping, Omega^2 e / (r - e) lagging."""
    e, r = 0.4, 4.5
    blade = mykl.Blade(radius=np.array([e, r]), mass=np.array([0.0, 2.3]), ei_flat=np.array([500.0, 9000.0]),
                       ei_edge=np.array([7000.0, 1.3e5]), root="hinged", units="si")
    rpm = np.linspace(0.0, 430.0, 5)
    f = mykl.fan(blade, rpm, axis="both", modes=1, progress=False, method="eigen")
    flap, lag = f.per_rev[0], f.per_rev[1]
    assert f.omega[0][0] == 0.0 and f.omega[1][0] == 0.0
    np.testing.assert_allclose(flap[1:], np.sqrt(r / (r - e)), rtol=1e-10)
    np.testing.assert_allclose(lag[1:], np.sqrt(e / (r - e)), rtol=1e-10)


def test_a_fan_result_cannot_be_changed():
    """Its arrays are read-only and its per-family tables are mappings of tuples that cannot be changed."""
    import pytest

    fan = mykl.fan(mykl.h3(), np.linspace(0.0, 203.0, 3), modes=2, progress=False)
    with pytest.raises(TypeError):
        fan.results["flatwise"] = ()
    with pytest.raises(AttributeError):
        fan.results["flatwise"].append(None)
    with pytest.raises(TypeError):
        fan.fallbacks["flatwise"] = (1.0,)
    with pytest.raises(TypeError):
        fan.mac_min["flatwise"] = np.zeros(3)
    with pytest.raises(ValueError):
        fan.mac_min["flatwise"][0] = 0.0
    assert fan.fallbacks == {f: () for f in fan.results} and len(fan.results["flatwise"]) == 3
