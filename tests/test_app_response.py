"""The Blade Designer's forced-response panel: the numbers shown are `mykl.respond`'s on the same blade.

The reference is `mykl.respond` called directly with the load `mykl.airloads` builds on the
blade the app solved (the app must show what the core computes); the input checks are the
panel's (`mykl.app.response_form`), each shown next to its field.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mykl
from mykl import airloads
from mykl.app import BladeDesigner
from mykl.app.response_form import read_response
from mykl.blade import bundled


@pytest.fixture
def app() -> BladeDesigner:
    """The app as it opens (the H-3 preset at 203 RPM), everything computed at once, no fan."""
    return BladeDesigner(background=False, fan=False)


def _check_against_core(app: BladeDesigner, ref: mykl.response.Response) -> None:
    res = app.response_result
    assert res is not None
    np.testing.assert_array_equal(res.deflection, ref.deflection)
    shown = app.shown_response()
    assert shown["tip"] == abs(ref.tip)
    assert shown["phase"] == math.degrees(float(np.angle(ref.tip)))
    assert shown["shear"] == abs(ref.root_shear)
    assert shown["moment"] == abs(ref.root_moment)


def test_panel_shows_respond_of_the_solved_blade(app):
    app.load_shape.value = "linear"
    app.load_amplitude.value = "2.5"
    app.loss_factor.value = "0.03"
    app.harmonic.value = "3"
    ref = mykl.respond(app.blade, app.result.rpm, airloads.linear(app.blade, 0.0, 2.5), harmonic=3,
                       axis="flatwise", damping=0.03)
    _check_against_core(app, ref)
    assert ref.tip != 0 and abs(np.angle(ref.tip)) > 0  # damped: a phase that is not 0 or 180 deg
    assert "lbf/in" in app._amplitude_unit.value
    assert "mykl-response-tip" in app.response_values.value and app.response_plot.value[:4] == b"\x89PNG"


def test_panel_follows_axis_and_root_hardware(app):
    app.set(lag_spring="2e5", lag_damper="3e4", rpm="210")
    app.response_axis.value = "edgewise"
    app.harmonic.value = "2"
    ref = mykl.respond(app.blade, 210.0, airloads.uniform(app.blade, 1.0), harmonic=2, axis="edgewise")
    assert app.blade.lag_damper == 3e4
    _check_against_core(app, ref)


def test_bad_amplitude_is_shown_next_to_its_field(app):
    app.load_amplitude.value = "1,5"
    assert "not a number" in app.message("load_amplitude")
    assert app.response_result is None
    assert app.message("harmonic") == ""
    app.load_amplitude.value = "1.5"
    assert app.message("load_amplitude") == "" and app.response_result is not None


def test_harmonic_range_and_undamped_resonance_inline():
    app = BladeDesigner(preset="uniform", background=False, fan=False)
    app.set(root="hinged", hinge_offset="0", rpm="203")  # rigid flap exactly at 1/rev
    assert app.result.per_rev[0] == pytest.approx(1.0, abs=1e-9)
    app.harmonic.value = "1"
    assert app.response_result is None
    assert "natural frequency" in app.message("harmonic")
    assert app.message("response_general") == ""
    app.harmonic.value = "11"
    assert "above 10" in app.message("harmonic")
    app.harmonic.value = "2"
    assert app.message("harmonic") == "" and app.response_result is not None


def test_units_switch_converts_the_amplitude(app):
    app.load_amplitude.value = "1"
    app.units.value = "si"
    assert float(app.load_amplitude.value) == pytest.approx(4.4482216152605 / 0.0254, rel=1e-9)
    assert app._amplitude_unit.value == "N/m"
    ref = mykl.respond(app.blade, app.result.rpm, airloads.uniform(app.blade, float(app.load_amplitude.value)),
                       harmonic=1)
    _check_against_core(app, ref)


def test_read_response_reports_every_field_at_once():
    blade = bundled("h3")
    r = read_response({"load_amplitude": "x", "harmonic": "1.5", "loss_factor": "-1"}, blade)
    assert set(r.problems) == {"load_amplitude", "harmonic", "loss_factor"}
    ok = read_response({"load_shape": "uniform", "load_amplitude": "-2", "harmonic": "0"}, blade)
    assert ok.ok and ok.args["harmonic"] == 0
    np.testing.assert_array_equal(ok.args["load"], airloads.uniform(blade, -2.0))


def test_panel_coupled_axis_shows_the_flap_and_the_lag_of_a_flatwise_load():
    app = BladeDesigner(background=False, fan=False)
    app.set(axis="coupled", pitch="8")  # the solved analysis: coupled, at 8 deg collective
    app.response_axis.value = "coupled"
    app.harmonic.value = "3"
    app.loss_factor.value = "0.02"
    load = airloads.uniform(app.blade, 1.0)
    ref = mykl.respond(app.blade, app.result.rpm, np.stack([load, np.zeros_like(load)], axis=1), harmonic=3,
                       axis="coupled", pitch=8.0, damping=0.02)
    res = app.response_result
    assert res is not None and res.axis == "coupled" and res.pitch == 8.0
    np.testing.assert_array_equal(res.deflection, ref.deflection)
    shown = app.shown_response()
    for k, suffix in enumerate(("", "_lag")):
        assert shown["tip" + suffix] == abs(ref.tip[k])
        assert shown["phase" + suffix] == math.degrees(float(np.angle(ref.tip[k])))
        assert shown["shear" + suffix] == abs(ref.root_shear[k])
        assert shown["moment" + suffix] == abs(ref.root_moment[k])
    assert shown["tip_lag"] > 0 and "pitch 8 deg" in app.response_values.value  # the pitch makes it lag
    app.response_axis.value = "flatwise"  # back: one direction again
    assert set(app.shown_response()) == {"tip", "phase", "shear", "moment"}
