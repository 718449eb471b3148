"""The Blade Designer app (mykl.app), driven directly: inputs in, shown numbers out.

The reference for every shown number is `mykl.solve` on the blade the fields describe (the
app must show what the core computes, formatted); the input checks are those of the thesis's
GUI (Appendix E) plus every `BladeError` of the core, each shown next to its field.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import mykl
from mykl import Blade
from mykl.app import BladeDesigner, InputProblem, format_station_table, parse_station_table
from mykl.app.files import MAX_DOWNLOAD_CHARS, MAX_UPLOAD_BYTES
from mykl.blade import MATERIALS_PSI
from mykl.units import GRAVITY, INCH, POUND_FORCE


@pytest.fixture
def app() -> BladeDesigner:
    """The app as it opens (the H-3 preset at 203 RPM), everything computed at once, no fan."""
    return BladeDesigner(background=False, fan=False)


def shown_cf(app: BladeDesigner) -> float:
    import re

    return float(re.search(r"data-value='([^']+)'", app.cf.value).group(1))


def check_shown(app: BladeDesigner, ref: mykl.ModalResult, rtol: float = 1e-12) -> None:
    """The table shows ref's frequencies (3 decimals in cpm) and the stored result equals ref.

    rtol 1e-12: the app builds the same blade from the same numbers (round-off only); a blade
    that went through the station table's 10-significant-digit text needs rtol ~1e-9.
    """
    assert app.shown_frequencies() == [round(float(f), 3) for f in ref.cpm]
    np.testing.assert_allclose(app.result.omega, ref.omega, rtol=rtol, atol=0)
    assert math.isclose(shown_cf(app), ref.centrifugal_force, rel_tol=rtol)
    assert f"{ref.centrifugal_force:.2f}" in app.cf.value


def no_traceback(app: BladeDesigner) -> None:
    for w in list(app.messages.values()) + [app.status]:
        assert "Traceback" not in w.value


# ------------------------------------------------------------------ results
def test_opens_with_h3_at_203_rpm(app):
    ref = mykl.solve(mykl.h3(), rpm=203, axis="flatwise", modes=5)
    check_shown(app, ref)
    # Hz and per rev columns, as in the thesis GUI's "ratio" boxes
    assert f"{ref.hz[0]:.4f}" in app.freq.value and f"{ref.per_rev[0]:.4f}" in app.freq.value
    # the thesis's centrifugal force at the root, 45158.09 lb (thesis Chapter III.B.3)
    assert "45158.09" in app.cf.value
    assert app.mode_plot.value[:4] == b"\x89PNG"
    assert app.problems == {}


def test_rpm_change_updates_results(app):
    app.set(rpm="250")
    check_shown(app, mykl.solve(mykl.h3(), rpm=250))
    app.rpm_slider.value = 180.0  # the slider writes the text field, which recomputes
    assert app.rpm.value == "180"
    check_shown(app, mykl.solve(mykl.h3(), rpm=180))


def test_compute_button_when_not_updating_live(app):
    app.auto.value = False
    app.rpm.value = "300"
    assert app.result.rpm == 203  # nothing recomputed yet
    app.compute_button.click()
    check_shown(app, mykl.solve(mykl.h3(), rpm=300))


@pytest.mark.parametrize("axis, pitch", [("edgewise", "0"), ("coupled", "8")])
def test_axes(app, axis, pitch):
    app.set(axis=axis, pitch=pitch, modes=4)
    ref = mykl.solve(mykl.h3(), rpm=203, axis=axis, modes=4, pitch=float(pitch) if axis == "coupled" else 0.0)
    check_shown(app, ref)
    if axis == "coupled":
        assert "(lag)" in app.freq.value and "(flap)" in app.freq.value


def test_thesis_convention(app):
    app.set(convention="thesis")
    check_shown(app, mykl.solve(mykl.h3(), rpm=203, convention="thesis"))
    # the thesis's hinged flatwise table (thesis Chapter III.B.3), to the 3 decimals shown
    assert app.shown_frequencies()[:2] == [212.942, 554.013]


def test_material_sets_modulus(app):
    app.set(material="steel")
    assert app.modulus.value == "30000000" and app.modulus.disabled
    ref = mykl.solve(mykl.h3().replace(ei_flat=mykl.h3().ei_flat * 3, ei_edge=mykl.h3().ei_edge * 3), rpm=203)
    check_shown(app, ref)
    app.set(material="custom", modulus="1.5e7")
    assert not app.modulus.disabled
    check_shown(app, mykl.solve(mykl.h3().replace(ei_flat=mykl.h3().ei_flat * 1.5,
                                                  ei_edge=mykl.h3().ei_edge * 1.5), rpm=203))
    assert "E = 2.5e+07 psi" in dict((v, k) for k, v in app.material.options)["titanium"]


def test_h3r_preset(app):
    app.preset.value = "h3r"
    app.load_button.click()
    assert app.root.value == "hingeless" and app.hinge_offset.value == "0"
    check_shown(app, mykl.solve(mykl.h3r(), rpm=203))


def test_uniform_blade_total_weight_and_mass_per_length(app):
    app.load_preset("uniform")  # thesis program F: L = 372 in, 316.6 lb, steel, I = 58.23 in^4, clamped
    ref = mykl.solve(Blade.uniform(372, 316.6 / GRAVITY["ips"] / 372, 3e7 * 58.23, segments=50), rpm=0)
    check_shown(app, ref)
    assert "undefined at 0 RPM" in app.freq.value
    # the same blade given as mass per length
    app.set(weight_kind="per_length", weight=repr(316.6 / GRAVITY["ips"] / 372))
    np.testing.assert_allclose(app.result.omega, ref.omega, rtol=1e-12)
    app.set(segments="20", i_edge="100", rpm="203", root="hinged", hinge_offset="10", axis="edgewise")
    ref = mykl.solve(Blade.uniform(372, 316.6 / GRAVITY["ips"] / 372, 3e7 * 58.23, 3e7 * 100, segments=20,
                                   root="hinged", root_radius=10), rpm=203, axis="edgewise")
    check_shown(app, ref)


def test_si_units_convert_the_fields(app):
    app.units.value = "si"
    assert app.hinge_offset.value == f"{12.63 * INCH:.10g}"
    assert "m^4" in app.table.value
    ref = mykl.solve(mykl.h3().to_units("si"), rpm=203)
    # fields are rewritten with 10 significant digits, so the blade agrees to ~1e-10
    np.testing.assert_allclose(app.result.omega, ref.omega, rtol=1e-8)
    assert math.isclose(shown_cf(app), ref.centrifugal_force, rel_tol=1e-8)
    assert math.isclose(ref.centrifugal_force, 45158.09216 * POUND_FORCE, rel_tol=1e-8)
    assert app.result.force_unit == "N"
    app.units.value = "ips"
    np.testing.assert_allclose(app.result.omega, mykl.solve(mykl.h3(), rpm=203).omega, rtol=1e-8)


def test_units_switch_keeps_unparsable_text(app):
    app.set(hinge_offset="abc")
    app.units.value = "si"
    assert app.hinge_offset.value == "abc"
    assert "kept as typed" in app.message("units")


def test_mode_selection_redraws(app):
    assert app.shown_modes == [1, 2, 3, 4, 5]
    before = app.mode_plot.value
    app.mode_toggles.children[1].value = False
    assert app.shown_modes == [1, 3, 4, 5]
    assert app.mode_plot.value != before
    app.quantity.value = "moment"
    assert app.mode_plot.value[:4] == b"\x89PNG"
    app.set(modes=3)
    assert len(app.mode_toggles.children) == 3


# ------------------------------------------------------------- input checks
def assert_problem(app, field, *words, previous=None):
    """The message at ``field`` holds ``words``; the shown results are the previous ones, marked stale."""
    text = app.message(field)
    assert text, f"no message at {field}; messages: {app.problems}"
    for w in words:
        assert w.lower() in text.lower(), text
    assert "Please fix" in app.status.value
    assert "mykl-stale" in app.results_box._dom_classes
    if previous is not None:
        assert app.result is previous
    no_traceback(app)


def test_station_counts_differ(app):
    before = app.result
    rows = app.table.value.splitlines()
    rows[4] = ", ".join(rows[4].split(", ")[:3])  # one station loses its I_edge
    typed = "\n".join(rows)
    app.set(table=typed)
    assert_problem(app, "table", "station counts differ", "station row 3", previous=before)
    assert app.table.value == typed  # never loses what the user typed


def test_negative_values(app):
    before = app.result
    app.set(table=app.table.value.replace("12.57", "-12.57"))
    assert_problem(app, "table", "weight = -12.57 is negative", previous=before)
    app.load_preset("h3")
    app.set(rpm="-5")
    assert_problem(app, "rpm", "-5 is negative")
    assert app.rpm.value == "-5"
    app.set(rpm="203", hinge_offset="-1")
    assert_problem(app, "hinge_offset", "negative")
    app.load_preset("uniform")
    app.set(length="-372")
    assert_problem(app, "length", "negative")
    app.set(length="372", i_flat="-1")
    assert_problem(app, "i_flat", "negative")
    app.set(i_flat="58.23", material="custom", modulus="-3e7")
    assert_problem(app, "modulus", "negative")


def test_not_numbers(app):
    app.set(rpm="fast")
    assert_problem(app, "rpm", "“fast” is not a number")
    app.set(rpm="")
    assert_problem(app, "rpm", "empty")
    app.set(rpm="203", table=app.table.value.replace("12.57", "12,5,7x"))
    assert_problem(app, "table")
    app.load_preset("uniform")
    app.set(segments="2.5")
    assert_problem(app, "segments", "whole number")
    app.set(segments="5000")
    assert_problem(app, "segments", "more than")


def test_several_problems_shown_at_once(app):
    app.set(rpm="-1", hinge_offset="x")
    assert app.message("rpm") and app.message("hinge_offset")
    assert "2 marked inputs" in app.status.value


def test_hinged_blade_without_offset_is_computed_with_the_thesis_rule_explained(app):
    app.load_preset("uniform")
    app.set(root="hinged", hinge_offset="0", rpm="203", axis="edgewise")
    text = app.message("hinge_offset")
    assert "thesis" in text and "lag" in text and "0" in text
    assert "mykl-msg-warning" in app.messages["hinge_offset"].value  # a notice, not an error
    # the core allows it: the first edgewise (lag) frequency is zero (rigid lag mode)
    ref = mykl.solve(Blade.uniform(372, 316.6 / GRAVITY["ips"] / 372, 3e7 * 58.23, root="hinged"),
                     rpm=203, axis="edgewise")
    assert ref.omega[0] == 0.0
    check_shown(app, ref)
    assert "rigid-body" in app.freq.value
    # a nonuniform table starting at r = 0 gets the same notice
    app.load_preset("h3")
    b = mykl.h3()
    radius = b.radius.copy()
    radius[0] = 0.0  # the hinge moved to the axis
    table = format_station_table(radius, b.mass * GRAVITY["ips"], b.ei_flat / 1e7, b.ei_edge / 1e7)
    app.set(table=table, hinge_offset="0")
    assert "thesis" in app.message("hinge_offset") and app.problems == {}


def test_hingeless_blade_with_offset_is_refused(app):
    before = app.result
    app.set(root="hingeless")  # H-3 table, e = 12.63 still typed
    assert_problem(app, "hinge_offset", "hingeless", "no hinge", previous=before)
    app.set(hinge_offset="0")
    check_shown(app, mykl.solve(mykl.h3().replace(root="hingeless"), rpm=203))


def test_hinge_not_at_innermost_station(app):
    app.set(hinge_offset="12.625")
    assert_problem(app, "hinge_offset", "innermost station", "12.63")


@pytest.mark.parametrize("edit, field, words", [
    # core BladeError messages, mapped to the field they name
    (lambda a: a.set(table=a.table.value.replace("353.4,", "372,")), "table", ["radius", "repeated"]),
    (lambda a: a.set(table=a.table.value.replace("1.93, 20.3", "0, 20.3")), "table", ["stiffness", "> 0"]),
    (lambda a: a.set(table="radius, weight, I_flat, I_edge\n0, 1, 1, 1\n10, 0, 1, 1", hinge_offset="0"),
     "table", ["zero mass"]),
    (lambda a: a.set(table="radius, weight, I_flat, I_edge\n0, 1, 1, 1\n10, 1, 1, 1", hinge_offset="0",
                     root="hingeless", modes=5), "modes", ["only 1 natural frequency"]),
    (lambda a: a.set(table="# just one\n372, 2.56, 0.97, 10.1"), "table", ["at least 2"]),
    (lambda a: a.set(table=""), "table", ["empty"]),
    (lambda a: a.set(table="radius, weight, stiffness\n1, 2, 3\n4, 5, 6"), "table", ["unknown column"]),
])
def test_core_and_table_errors_shown_at_the_field(app, edit, field, words):
    before = app.result
    edit(app)
    assert_problem(app, field, *words, previous=before)


def test_unexpected_error_is_a_message_not_a_traceback(app, monkeypatch):
    import mykl.app.designer as appmod

    def broken(*args, **kwargs):
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(appmod, "solve", broken)
    app.set(rpm="210")  # must not raise
    assert "simulated failure" in app.message("general")
    assert app.rpm.value == "210"
    no_traceback(app)


# ------------------------------------------------------------------- files
@pytest.mark.parametrize("suffix", [".toml", ".csv"])
def test_save_and_reopen(app, tmp_path, suffix):
    app.workdir = tmp_path
    app.set(rpm="220", axis="edgewise")
    path = app.save(f"blade{suffix}")
    assert path == (tmp_path / f"blade{suffix}").resolve()
    assert path.is_file() and "Saved" in app.message("save")
    np.testing.assert_allclose(mykl.load(path).mass, mykl.h3().mass, rtol=1e-15)
    fresh = BladeDesigner(background=False, fan=False, preset="uniform")
    fresh._on_upload({"new": ({"name": path.name, "content": memoryview(path.read_bytes())},)})
    assert "Opened" in fresh.message("file")
    assert fresh.upload.value == ()  # the uploaded bytes are not kept in the page state
    fresh.set(rpm="220", axis="edgewise")
    # the file holds masses and EI; the table shows W = m g and I = EI/E to 10 digits
    check_shown(fresh, mykl.solve(mykl.h3(), rpm=220, axis="edgewise"), rtol=1e-9)
    assert "data:text/plain;base64," in app.downloads.value


def test_save_refuses_bad_names_and_bad_inputs(app, tmp_path):
    app.workdir = tmp_path
    assert app.save("blade.txt") is None
    assert ".toml or .csv" in app.message("save")
    app.set(rpm="-1")
    assert app.save("b.toml") is None and "fix the marked inputs" in app.message("save")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["../escape.toml", "/tmp/mykl-app-escape.toml", "sub/../../escape.csv",
                                  "./../escape.toml"])
def test_save_stays_in_the_working_folder(app, tmp_path, name):
    work = tmp_path / "work"
    work.mkdir()
    app.workdir = work
    assert app.save(name) is None
    assert "outside the app's working folder" in app.message("save") or "toml or .csv" in app.message("save")
    assert list(tmp_path.iterdir()) == [work] and list(work.iterdir()) == []
    assert not Path("/tmp/mykl-app-escape.toml").exists()


def test_save_into_a_subfolder_and_through_a_symlink(app, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    (work / "out").symlink_to(tmp_path)  # a link inside the folder that points out of it
    app.workdir = work
    assert app.save("out/x.toml") is None and "outside" in app.message("save")
    assert not (tmp_path / "x.toml").exists()
    path = app.save("designs/h3.toml")
    assert path == (work / "designs" / "h3.toml").resolve() and path.is_file()


def test_save_never_overwrites_without_confirmation(app, tmp_path):
    app.workdir = tmp_path
    keep = tmp_path / "mine.toml"
    keep.write_text("# my own file\n", encoding="utf-8")
    assert app.save("mine.toml") is None
    assert "already exists" in app.message("save") and "press Save again" in app.message("save")
    assert keep.read_text(encoding="utf-8") == "# my own file\n"
    app.save_button.click()  # the box still holds my_blade.toml: another name, saved at once
    assert (tmp_path / "my_blade.toml").is_file()
    assert app.save("mine.toml") is None  # asked again: the confirmation was for the previous press
    assert app.save("mine.toml") == keep.resolve()  # the second press of the same name confirms
    assert mykl.load(keep).n_stations == mykl.h3().n_stations
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]  # no temporary file left


def _page_state() -> tuple[int, int]:
    """(number of live widgets, total size of their state in bytes): what a page that asks the kernel
    for the state of all widgets at once receives."""
    from ipywidgets.widgets.widget import _instances

    size = 0
    for w in list(_instances.values()):
        for value in w.get_state().values():
            size += len(value) if isinstance(value, (bytes, str, memoryview)) else len(repr(value))
    return len(_instances), size


@pytest.mark.slow  # a 2500-segment blade is solved and drawn
def test_page_state_stays_bounded(app, tmp_path):
    """The widget state a page loads is bounded: no widget per change, no uploaded bytes kept, no huge links.

    Before, every change of the number of modes created new toggle widgets (never closed, so kept
    by the kernel for ever), the upload widget kept the file's bytes, and the download links held
    the whole blade twice as base64: a page asking for the state of all widgets got all of it.
    """
    for m in (1, 8, 3, 10, 2, 5):
        app.set(modes=m)
    count, size = _page_state()
    for m in (1, 8, 3, 10, 2, 5) * 2:
        app.set(modes=m)
    assert _page_state()[0] == count  # widgets are reused, not created per change
    big = mykl.Blade.uniform(372.0, 0.002, 1e8, segments=2500)
    text = mykl.blade.dumps(big, ".toml").encode()
    assert len(text) > MAX_DOWNLOAD_CHARS
    app._on_upload({"new": ({"name": "big.toml", "content": memoryview(text)},)})
    assert "Opened big.toml" in app.message("file") and app.upload.value == ()
    app.set(modes=3)
    count2, size2 = _page_state()
    assert count2 == count
    # the state grows by the station table text only (about 45 bytes a station), not by the file or links
    assert size2 - size < 60 * 2501 + 100_000, (size, size2)
    assert "too large for a link" in app.downloads.value
    too_big = b"#" * (MAX_UPLOAD_BYTES + 1)
    app._on_upload({"new": ({"name": "huge.toml", "content": memoryview(too_big)},)})
    assert "more than" in app.message("file") and app.upload.value == ()


def test_open_bad_file(app):
    before = app.result
    assert app.load_text("[stations]\nradius = [1, 2]\n", "bad.toml") is None
    assert "Could not open bad.toml" in app.message("file")
    assert app.result is before
    app._on_upload({"new": ({"name": "x.csv", "content": memoryview(b"\xff\xfe")},)})
    assert "UTF-8" in app.message("file")


def test_file_modulus_selects_material(app, tmp_path):
    p = tmp_path / "steel.toml"
    p.write_text("[blade]\nname = 'steel'\nroot = 'hingeless'\nmodulus = 3e7\n[stations]\n"
                 "radius = [0, 10, 20]\nweight = [0, 1, 1]\ni_flat = [1, 1, 1]\n", encoding="utf-8")
    assert app.load_text(p.read_text(), p.name) is None  # weights, and no units to convert them with
    assert "units" in app.message("file") and "Traceback" not in app.message("file")
    p.write_text(p.read_text().replace("root = 'hingeless'", "root = 'hingeless'\nunits = 'ips'"))
    app.load_text(p.read_text(), p.name)
    assert app.material.value == "steel" and app.root.value == "hingeless"
    p.write_text(p.read_text().replace("3e7", "1.1e7"))
    app.load_text(p.read_text(), p.name)
    assert app.material.value == "custom" and app.modulus.value == "11000000"
    assert "only 2 natural frequencies" in app.message("modes")  # 5 modes asked, 2 moving masses
    app.set(rpm="100", modes=2)
    check_shown(app, mykl.solve(mykl.load(p), rpm=100, modes=2), rtol=1e-9)


# ------------------------------------------------------------ the table
def test_station_table_formats():
    t = parse_station_table("radius (in)\tweight (lbf)\tI_flat\tI_edge\n"
                            "372\t2.56\t0.97\t10.1\n353.4\t12.57\t1.93\t20.3")
    np.testing.assert_array_equal(t["radius"], [372, 353.4])
    t = parse_station_table("# thesis GUI style: radius, weight, I\n10, 1, 2\n20, 1, 2\n")
    np.testing.assert_array_equal(t["i_edge"], t["i_flat"])
    t = parse_station_table("weight, radius, I_flat, twist\n1, 0, 1, 0\n1, 10, 1, -8")
    np.testing.assert_array_equal(t["twist"], [0, -8])
    with pytest.raises(InputProblem, match="Station counts differ"):
        parse_station_table("1, 2, 3, 4\n1, 2, 3")
    b = mykl.h3()
    text = format_station_table(b.radius, b.mass * GRAVITY["ips"], b.ei_flat / 1e7, b.ei_edge / 1e7)
    back = parse_station_table(text)
    np.testing.assert_allclose(np.sort(back["radius"]), b.radius, rtol=1e-12)


# -------------------------------------------------------- fan and threads
@pytest.mark.slow  # background or fan sweeps: several seconds
def test_fan_panel(tmp_path):
    from mykl.fans import fan

    app = BladeDesigner(background=False, fan=True)
    fr = app.fan_result
    assert fr is not None and app.fan_plot.value[:4] == b"\x89PNG"
    ref = fan(mykl.h3(), rpm=np.linspace(101.5, 304.5, 21), axis="flatwise", modes=5, progress=False)
    np.testing.assert_allclose(fr.omega, ref.omega, rtol=1e-12)
    # the middle speed is the chosen one: the fan curve passes through the shown frequencies
    np.testing.assert_allclose(fr.cpm[:, 10], app.result.cpm, rtol=1e-9)


@pytest.mark.slow  # background or fan sweeps: several seconds
def test_heavy_work_runs_in_the_background():
    app = BladeDesigner(background=True, fan=False, preset="uniform")
    app.wait()
    app.set(segments="250", axis="coupled", twist="-10", rpm="203", modes=3)
    assert app.ran_in_background  # 251 stations x 2 directions x 2 (coupled 8x8) > the light limit
    app.wait(120)
    ref = mykl.solve(Blade.uniform(372, 316.6 / GRAVITY["ips"] / 372, 3e7 * 58.23, segments=250, twist=-10),
                     rpm=203, axis="coupled", modes=3)
    check_shown(app, ref)
    assert app.progress.layout.visibility == "hidden"


@pytest.mark.slow  # background or fan sweeps: several seconds
def test_stale_background_result_is_discarded():
    app = BladeDesigner(background=True, fan=False, preset="uniform")
    app.set(segments="250", axis="coupled", modes=3)  # heavy: background
    assert app.ran_in_background
    app.set(segments="10", axis="flatwise", modes=3)  # light: at once, supersedes it
    assert not app.ran_in_background
    app.wait(120)
    assert app.result.blade.n_stations == 11 and app.result.axis == "flatwise"


def test_cli_has_app_subcommand(monkeypatch):
    """The parts of `mykl app` checked before Voila starts; none needs Voila installed."""
    import importlib.util
    import socket

    from mykl.app import launcher, notebook_json, serve
    from mykl.cli import build_parser

    args = build_parser().parse_args(["app", "--port", "9999"])
    assert args.port == 9999 and args.func.__name__ == "_app"
    nb = notebook_json("/tmp/x")
    assert "BladeDesigner(workdir='/tmp/x')" in nb["cells"][0]["source"]
    real_find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "voila" else
                        real_find_spec(name, *a))  # as if Voila were not installed
    with pytest.raises(mykl.InputError, match="no notebook") as exc:
        serve(notebook="/nonexistent/nb.ipynb")
    assert exc.value.field == "notebook"
    for bad in (99999, 0, -1, True, "8866"):
        with pytest.raises(mykl.InputError) as exc:
            serve(port=bad)
        assert exc.value.field == "port"
    with pytest.raises(mykl.InputError, match="needs Voila") as exc:
        serve(port=8866)
    monkeypatch.setattr(importlib.util, "find_spec", real_find_spec)
    with socket.socket() as s:  # a port in use is refused, never replaced by another one
        s.bind(("127.0.0.1", 0))
        s.listen()
        busy = s.getsockname()[1]
        monkeypatch.setattr(launcher, "_check_voila", lambda: None)
        with pytest.raises(mykl.InputError, match="not free") as exc:
            serve(port=busy)
        assert exc.value.field == "port"


def test_launcher_serves_one_port_with_a_token_and_a_host_check():
    from mykl.app.launcher import app_url, voila_command

    cmd = voila_command("/tmp/nb.ipynb", 8870, "secret")
    assert cmd[1:3] == ["-m", "mykl.app.guarded"]
    assert "--port=8870" in cmd and "--Voila.ip=127.0.0.1" in cmd and "--Voila.port_retries=0" in cmd
    assert "--Voila.token=secret" in cmd
    assert app_url(8870, "secret") == "http://127.0.0.1:8870/?token=secret"


def test_materials_are_the_thesis_four():
    assert MATERIALS_PSI == {"aluminium": 1e7, "composite": 2e7, "titanium": 2.5e7, "steel": 3e7}


@pytest.mark.slow  # background or fan sweeps: several seconds
def test_fan_follows_the_latest_speed_in_the_background():
    app = BladeDesigner(background=True, fan=True)
    for rpm in ("210", "220", "230", "240"):  # quick changes: superseded fan sweeps are dropped
        app.set(rpm=rpm)
    app.wait(120)
    assert app.fan_result.rpm[10] == 240 and "chosen speed 240 RPM" in app.fan_caption.value
    np.testing.assert_allclose(app.fan_result.cpm[:, 10], mykl.solve(mykl.h3(), rpm=240).cpm, rtol=1e-9)
    assert app.progress.layout.visibility == "hidden"
