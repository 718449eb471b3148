"""The explorers of notebooks 14-16 compute nothing themselves: each control's callback, driven by setting
``.value`` as a user's slider would, gives exactly what the package's functions give for the same inputs."""

from __future__ import annotations

import numpy as np
import pytest

import mykl
from mykl import airloads
from mykl.coleman import coleman_of, lag_frequencies, sweep
from mykl.hub import RootLoads, hub_loads
from mykl.widgets.rotor_explorers import GroundResonanceExplorer, HubLoadsExplorer, ResponseExplorer


@pytest.mark.slow  # each callback redraws the explorer's figure as a PNG (about a second)
def test_response_explorer_callbacks_flatwise_edgewise_and_coupled():
    h3 = mykl.h3()
    w = ResponseExplorer(h3, 203, harmonic=3.0, damping=0.02)
    load = airloads.uniform(h3, 1.0)
    load = 100.0 * load / load.sum()  # the explorer's 100 lbf in all
    ref = mykl.respond(h3, 203, load, harmonic=3.0, damping=0.02)
    np.testing.assert_array_equal(w.result.deflection, ref.deflection)
    assert w.pitch.disabled and w.image.value[:4] == b"\x89PNG" and w.text == repr(ref)
    w.axis.value = "edgewise"
    np.testing.assert_array_equal(w.result.deflection,
                                  mykl.respond(h3, 203, load, harmonic=3.0, axis="edgewise", damping=0.02).deflection)
    w.axis.value = "coupled"
    flap_only = np.stack([load, np.zeros_like(load)], axis=1)
    ref = mykl.respond(h3, 203, flap_only, harmonic=3.0, axis="coupled", pitch=8.0, damping=0.02)
    np.testing.assert_array_equal(w.result.deflection, ref.deflection)
    assert not w.pitch.disabled and abs(w.result.tip[1]) > 0  # the pitch makes the flatwise load lag the blade
    w.pitch.value = 0.0
    assert w.result.tip[1] == 0  # no pitch, no twist: no coupling
    w.harmonic.value = 4.5
    ref = mykl.response.sweep(h3, 203, flap_only, harmonics=np.linspace(0.05, 10.0, 200), axis="coupled",
                              pitch=0.0, damping=0.02)
    np.testing.assert_array_equal(w.curve.tip, ref.tip)
    assert len(w.axes[0].lines) >= 2  # a flap and a lag curve


def test_response_explorer_offers_no_coupled_axis_for_a_blade_with_torsion():
    blade = mykl.Blade.uniform(10.0, 1.0, 1e3, ei_edge=1e4, segments=6, gj=1e2, flap_inertia=0.01, lag_inertia=0.1)
    assert "coupled" not in ResponseExplorer(blade, 30.0).axis.options  # mykl.respond's coupled axis is flap-lag


@pytest.mark.slow  # each callback redraws the explorer's figure as a PNG (about a second)
def test_hub_loads_explorer_callbacks():
    h3 = mykl.h3()
    w = HubLoadsExplorer(h3, 203, top=5)
    w.blades.value = 4
    loads = airloads.blade_element(h3, 203, chord=18.25, advance_ratio=0.25, theta1s=-4.0,
                                   inflow=[0.05] + [0.01 / k for k in range(1, 6)], harmonics=5, samples=64)
    responses = [mykl.respond(h3, 203, loads.harmonic(n), harmonic=n, damping=0.02) for n in range(6)]
    ref = hub_loads(RootLoads.from_responses(responses), blades=4)
    np.testing.assert_array_equal(w.result.fz, ref.fz)
    assert w.text == str(ref.table())


@pytest.mark.slow  # each callback redraws the explorer's figure as a PNG (about a second)
def test_ground_resonance_explorer_callbacks():
    h3r = mykl.h3r()
    speeds = np.linspace(120.0, 280.0, 9)
    w = GroundResonanceExplorer(h3r, speeds, max_damper=4e4)
    w.lag_damper.value = 2e4
    total = 60.0 + 5 * h3r.total_mass
    model = coleman_of(h3r, 5, 60.0, total * 7.0**2, 2 * 0.04 * 7.0 * total, lag_damper=2e4)
    ref = sweep(model, speeds, lag_frequencies(h3r, speeds))
    np.testing.assert_array_equal(w.result.eigenvalues, ref.eigenvalues)
    assert w.text == repr(ref)
