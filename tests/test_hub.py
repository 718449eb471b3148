"""Hub loads against a time-domain sum over the blades; the N_b-per-rev filter of identical blades; a
dissimilar blade; root loads from forced responses."""

import math

import numpy as np
import pytest

import mykl
from mykl import airloads
from mykl.hub import RootLoads, hub_loads

COMPONENTS = ("vertical", "inplane", "radial", "flap_moment", "lag_moment")


def _random_loads(top, seed):
    rng = np.random.default_rng(seed)
    data = {k: rng.normal(size=top + 1) + 1j * rng.normal(size=top + 1) for k in COMPONENTS}
    for v in data.values():
        v[0] = v[0].real
    return RootLoads(**data)


def _signal(amplitudes, psi):
    n = np.arange(amplitudes.size)
    return np.real(np.exp(1j * np.outer(psi, n)) @ amplitudes)


def _time_domain(blade_loads, samples=128):
    """Sum the blades' loads resolved in the fixed frame at many instants, then Fourier-analyse."""
    nb = len(blade_loads)
    t = 2 * math.pi * np.arange(samples) / samples  # Omega t over one revolution
    total = {k: np.zeros(samples) for k in ("fx", "fy", "fz", "mx", "my", "mz")}
    for m, loads in enumerate(blade_loads):
        psi = t + 2 * math.pi * m / nb
        v, h, r, mf, ml = (_signal(getattr(loads, k), psi) for k in COMPONENTS)
        total["fx"] += r * np.cos(psi) + h * np.sin(psi)
        total["fy"] += r * np.sin(psi) - h * np.cos(psi)
        total["fz"] += v
        total["mx"] += mf * np.sin(psi)
        total["my"] += -mf * np.cos(psi)
        total["mz"] += -ml
    out = {}
    for k, x in total.items():
        c = np.fft.fft(x) / samples
        amp = 2 * c
        amp[0] = c[0].real
        out[k] = amp
    return out


@pytest.mark.parametrize("nb", [2, 3, 4, 5])
def test_hub_loads_equal_the_time_domain_sum_over_the_blades(nb):
    loads = _random_loads(9, seed=nb)
    hub = hub_loads(loads, blades=nb)
    ref = _time_domain([loads] * nb)
    for k in ("fx", "fy", "fz", "mx", "my", "mz"):
        got = getattr(hub, k)
        np.testing.assert_allclose(got, ref[k][:got.size], rtol=0, atol=1e-12 * np.abs(ref[k]).max())


def test_identical_blades_pass_only_multiples_of_the_blade_count_exactly():
    hub = hub_loads(_random_loads(12, seed=1), blades=5)
    p = hub.harmonics
    for k in ("fx", "fy", "fz", "mx", "my", "mz"):
        values = getattr(hub, k)
        assert np.all(values[p % 5 != 0] == 0.0)
        assert np.all(np.abs(values[(p % 5 == 0) & (p > 0)]) > 0)
    loads = RootLoads(vertical=[0, 0, 0, 0, 0, 7.0 + 2j])
    assert hub_loads(loads, blades=5).fz[5] == 5 * (7.0 + 2j)


def test_in_plane_hub_force_comes_from_the_neighbouring_rotating_harmonics():
    """4/rev and 6/rev in-plane root shears of a 5-bladed rotor both appear at 5/rev; 5/rev does not."""
    for n, expect in ((4, True), (6, True), (5, False)):
        inplane = np.zeros(8, dtype=complex)
        inplane[n] = 100.0
        hub = hub_loads(RootLoads(inplane=inplane), blades=5)
        assert bool(np.abs(hub.fx[5]) > 0) is expect
        assert np.all(hub.fx[hub.harmonics % 5 != 0] == 0) and np.all(hub.fz == 0)


def test_a_dissimilar_blade_lets_the_other_harmonics_through():
    base = _random_loads(6, seed=7)
    odd = RootLoads(**{k: getattr(base, k) * (1.1 if k == "vertical" else 1.0) for k in COMPONENTS})
    hub = hub_loads(base, blades=4, dissimilar={2: odd})
    ref = _time_domain([base, base, odd, base])
    for k in ("fx", "fy", "fz", "mx", "my", "mz"):
        np.testing.assert_allclose(getattr(hub, k), ref[k][:hub.fz.size], atol=1e-12 * np.abs(ref[k]).max())
    assert abs(hub.fz[1]) == pytest.approx(0.1 * abs(base.vertical[1]), rel=1e-12)
    assert np.all(hub.fx == hub_loads(base, blades=4).fx)  # only the vertical load changed


def test_root_loads_from_forced_responses():
    blade = mykl.h3()
    loads = airloads.blade_element(blade, 203, chord=18.25, theta1s=-4.0, advance_ratio=0.25,
                                   inflow=[0.05, 0.01, 0.005, 0.003, 0.002, 0.002])
    responses = [mykl.respond(blade, 203, loads.harmonic(n), harmonic=n, damping=0.02) for n in range(6)]
    root = RootLoads.from_responses(responses)
    for n in range(6):
        assert root.vertical[n] == pytest.approx(responses[n].root_shear, rel=1e-14)
        assert root.flap_moment[n] == pytest.approx(
            responses[n].root_moment + blade.root_radius * responses[n].root_shear, rel=1e-12, abs=1e-9)
    assert root.radial[0] == pytest.approx(blade.centrifugal_force(203), rel=1e-14)
    hub = hub_loads(root, blades=5)
    assert hub.fz[5] == pytest.approx(5 * responses[5].root_shear, rel=1e-14)
    assert hub.fz[0] == pytest.approx(5 * responses[0].root_shear.real, rel=1e-14)
    assert isinstance(hub.table(), mykl.tables.Table) and hub.table().column("p/rev")[-1] == hub.fz.size - 1
    assert "5-bladed" in str(hub.table()) and len(repr(hub)) < 80


@pytest.mark.parametrize("blades", [1, 2.5, True, "five"])
def test_bad_blade_count(blades):
    with pytest.raises(mykl.InputError) as exc:
        hub_loads(RootLoads(vertical=[1.0]), blades=blades)
    assert exc.value.field == "blades"


def test_bad_dissimilar_blade():
    with pytest.raises(mykl.InputError) as exc:
        hub_loads(RootLoads(vertical=[1.0]), blades=3, dissimilar={3: RootLoads()})
    assert exc.value.field == "dissimilar"


def test_root_loads_from_responses_at_harmonics_that_do_not_divide_the_speed_exactly():
    """n Omega / Omega need not be n in floating point (3 at 300 RPM gave 2.9999999999999996): a response keeps the
    harmonic it was asked for, and one given by omega is read to rounding; coupled responses of an untwisted blade
    give the flatwise and edgewise ones' root loads."""
    blade = mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=2e7, segments=20, root="hinged", root_radius=5.0,
                               flap_spring=1e3, lag_spring=4e4, lag_damper=50.0)
    flat, edge = np.linspace(0.0, 1.0, blade.n_stations), np.linspace(1.0, 0.0, blade.n_stations)
    coupled = [mykl.respond(blade, 300, np.stack([flat, edge], 1) * n, harmonic=n, axis="coupled", damping=0.01)
               for n in range(4)]
    assert [r.harmonic for r in coupled] == [0.0, 1.0, 2.0, 3.0]
    apart = [mykl.respond(blade, 300, load * n, harmonic=n, axis=axis, damping=0.01) for n in range(4)
             for load, axis in ((flat, "flatwise"), (edge, "edgewise"))]
    a, b = RootLoads.from_responses(coupled), RootLoads.from_responses(apart)
    assert a.top == b.top == 3
    for k in ("vertical", "inplane", "radial", "flap_moment", "lag_moment"):
        np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=0, atol=1e-12 * np.abs(getattr(b, k)).max())
    by_omega = mykl.respond(blade, 300, flat, omega=3 * 300 * math.pi / 30, damping=0.01)
    assert RootLoads.from_responses([by_omega]).top == 3
