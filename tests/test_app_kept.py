"""The Blade Designer keeps what an opened blade holds beyond its fields (torsion and section properties,
the pitch link, an outboard lag hinge, the source) while the table keeps the blade's stations, and says
so; otherwise it leaves them out and says that. The reference is `mykl.solve` on the opened blade."""

from __future__ import annotations

import re

import numpy as np
import pytest

import mykl
from mykl.app import BladeDesigner
from mykl.blade import dumps

pytestmark = pytest.mark.slow  # each test builds and drives a Blade Designer (about 3 s)


def _extras(n: int) -> dict[str, dict]:
    return {
        "rotary inertia": dict(flap_inertia=np.full(n, 5.0), lag_inertia=np.linspace(20.0, 60.0, n)),
        "outboard lag hinge": dict(lag_hinge_offset=None),  # set to the third station below
        "torsion": dict(gj=np.full(n, 2e8), flap_inertia=np.full(n, 0.05), lag_inertia=np.full(n, 1.0),
                        cg_offset=np.full(n, 0.3), pitch_link_stiffness=3e5),
    }


def _blade(kind: str) -> mykl.Blade:
    h = mykl.h3()
    extras = _extras(h.n_stations)[kind]
    if "lag_hinge_offset" in extras:
        extras = dict(lag_hinge_offset=float(h.radius[2]))
    return h.replace(**extras)


def _opened(blade: mykl.Blade, tmp_path) -> BladeDesigner:
    app = BladeDesigner(background=False, fan=False, workdir=tmp_path)
    assert app.load_text(dumps(blade, ".toml"), "opened.toml") is not None
    return app


def _text(app: BladeDesigner, key: str) -> str:
    return re.sub("<[^>]+>", "", app.messages[key].value).replace("&#x27;", "'")


@pytest.mark.parametrize("kind", ["rotary inertia", "outboard lag hinge", "torsion"])
def test_an_opened_blade_is_analysed_with_everything_it_holds(kind, tmp_path):
    blade = _blade(kind)
    app = _opened(blade, tmp_path)
    axes = ("flatwise", "edgewise") if kind == "outboard lag hinge" else ("flatwise", "edgewise", "coupled")
    for axis in axes:
        app.set(axis=axis)
        ref = mykl.solve(blade, 203.0, axis, modes=5)
        assert type(app.result) is type(ref)  # the torsion blade's coupled axis is flap-lag-torsion
        np.testing.assert_allclose(app.result.cpm, ref.cpm, rtol=1e-9)  # through the 10-digit station table
        assert app.last_exception is None
    assert "Kept from the opened blade" in _text(app, "table")
    for name in mykl.app.forms.unshown(blade):
        if name != "source":
            assert name in _text(app, "table")


def test_a_flap_lag_torsion_result_offers_its_own_shape_quantities(tmp_path):
    app = _opened(_blade("torsion"), tmp_path)
    app.set(axis="coupled")
    assert list(app.quantity.options) == ["flap", "lag", "twist"]
    app.quantity.value = "twist"
    assert app.last_exception is None and app.mode_plot.value
    app.set(axis="flatwise")
    assert list(app.quantity.options) == ["deflection", "slope", "moment", "shear"]


def test_save_writes_back_what_the_fields_do_not_show(tmp_path):
    blade = _blade("torsion")
    app = _opened(blade, tmp_path)
    saved = mykl.load(app.save("again.toml"))
    for key in ("gj", "flap_inertia", "lag_inertia", "cg_offset"):
        np.testing.assert_allclose(getattr(saved, key), getattr(blade, key), rtol=1e-12)
    assert saved.pitch_link_stiffness == blade.pitch_link_stiffness and saved.source == blade.source


def test_switching_units_converts_what_is_kept(tmp_path):
    blade = _blade("rotary inertia")
    app = _opened(blade, tmp_path)
    app.units.value = "si"
    ref = mykl.solve(blade.to_units("si"), 203.0, "flatwise", modes=5)
    np.testing.assert_allclose(app.result.cpm, ref.cpm, rtol=1e-9)


def test_other_stations_leave_them_out_and_say_so(tmp_path):
    blade = _blade("torsion")
    app = _opened(blade, tmp_path)
    rows = app.table.value.splitlines()
    app.set(table="\n".join(rows[:3] + rows[4:]), axis="coupled")  # one station fewer
    assert app.blade.gj is None and app.blade.n_stations == blade.n_stations - 1
    assert type(app.result).__name__ == "ModalResult"  # flap-lag, as the blade now is
    note = _text(app, "table")
    assert "left out" in note and "gj" in note and "21 stations" in note
    app.set(table="\n".join(rows))  # the same stations again: kept again
    assert app.blade.gj is not None and "Kept" in _text(app, "table")
    app.set(form="uniform")
    assert app.blade.gj is None and "left out" in _text(app, "form")


def test_a_preset_forgets_the_opened_blade(tmp_path):
    app = _opened(_blade("torsion"), tmp_path)
    app.load_preset("uniform")
    app.load_preset("h3")
    assert app.blade.gj is None and _text(app, "table") == ""


def test_the_torsion_axis_solves_an_opened_torsion_blade_with_the_pitch(tmp_path):
    blade = _blade("torsion").replace(twist=np.linspace(0.0, -8.0, mykl.h3().n_stations))
    app = _opened(blade, tmp_path)
    app.set(axis="torsion", pitch="10")
    assert not app.pitch.disabled  # torsion's propeller moment takes the pitch
    ref = mykl.solve(blade, 203.0, "torsion", modes=5, pitch=10.0)
    np.testing.assert_allclose(app.result.cpm, ref.cpm, rtol=1e-9)
    assert not np.allclose(ref.cpm, mykl.solve(blade, 203.0, "torsion", modes=5).cpm, rtol=1e-6)  # it matters
    assert list(app.quantity.options) == ["twist", "torque"] and app.last_exception is None


def test_the_torsion_axis_of_a_blade_without_torsion_says_how_to_get_one(tmp_path):
    app = BladeDesigner(background=False, fan=False, workdir=tmp_path)
    app.set(axis="torsion")
    text = _text(app, "axis")
    assert "no torsion properties" in text and "open a blade file" in text
    assert app.result.axis == "flatwise"  # the previous result stays, marked stale


def test_switching_units_is_not_an_edit(tmp_path):
    app = BladeDesigner(background=False, fan=False, workdir=tmp_path)
    app.units.value = "si"
    assert app.blade.name == mykl.h3().name and app.blade.source == mykl.h3().source
    rows = app.table.value.splitlines()
    cells = rows[2].split(", ")
    rows[2] = ", ".join([cells[0], str(2 * float(cells[1])), *cells[2:]])  # a real edit: the tip weight doubled
    app.set(table="\n".join(rows))
    assert app.blade.name.endswith("(edited)") and not app.blade.source
