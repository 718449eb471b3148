"""Unit labels of every output, for the same blade in inch-pound-second and in SI.

Each test computes an output for the H-3 in "ips" and for ``mykl.h3().to_units("si")`` and checks
that (1) the label names the blade's own unit system and (2) the numbers under each label convert
by the factor of that label (exact factors: 1 in = 0.0254 m, 1 lbf = 4.4482216152605 N). A label
naming the wrong unit shows up as a wrong factor.
"""

from __future__ import annotations

import csv
import io
import json
import re

import matplotlib
import numpy as np
import pytest

import mykl
from mykl import airloads
from mykl.units import INCH, LABELS, POUND_FORCE, convert

matplotlib.use("Agg")

LBF_IN = POUND_FORCE * INCH  # lbf in -> N m (a moment, a spring per rad, a damper per rad/s)
IPS_WORDS = re.compile(r"\b(in|lbf|psi)\b|in\^|/in\b")
SI_WORDS = re.compile(r"\b(m|N|kg|Pa)\b|m\^|/m\b")


@pytest.fixture(scope="module")
def blades():
    ips = mykl.h3()
    return {"ips": ips, "si": ips.to_units("si")}


def _csv(text: str) -> tuple[list[str], np.ndarray]:
    """The header and the numeric columns (all but the text column ``normalised_to``) of a CSV."""
    rows = list(csv.reader(io.StringIO(text)))
    keep = [i for i, h in enumerate(rows[0]) if h != "normalised_to"]
    return rows[0], np.array([[float(r[i]) for i in keep] for r in rows[1:]])


def _converts(si: np.ndarray, ips: np.ndarray, factors, rtol: float, scale=None) -> None:
    """Every column of ``si`` is its ``ips`` column times its factor, to ``rtol`` of the column's largest value
    (or of ``scale``, the columns' natural sizes in SI, for columns that hold only round-off)."""
    expected = ips * np.asarray(factors, dtype=float)
    scale = np.abs(expected).max(axis=0) if scale is None else np.asarray(scale, dtype=float)
    assert np.all(np.abs(si - expected) <= rtol * np.where(scale > 0, scale, 1.0)), np.abs(si - expected).max(axis=0)


def _torsion_blade(b: mykl.Blade) -> mykl.Blade:
    """The blade with torsion properties (GJ 5e7 lbf in^2, section inertias) in its own units."""
    u, n = b.units, b.radius.size
    inertia = convert(0.05 / n, "mass", "ips", u) * convert(1.0, "length", "ips", u) ** 2
    return b.replace(gj=np.full(n, convert(5e7, "stiffness", "ips", u)), flap_inertia=np.full(n, inertia),
                     lag_inertia=np.full(n, inertia))


# ------------------------------------------------------------------ mode shapes
#: column of ModalResult.to_csv -> the factor from its ips value to its SI value
_SHAPE_FACTORS = {"radius": INCH, "deflection": 1.0, "slope": 1 / INCH, "moment": POUND_FORCE,
                  "shear": POUND_FORCE / INCH}


def test_modal_csv_headers_name_each_unit_and_the_values_convert(blades):
    res = {u: mykl.solve(b, 203, modes=3) for u, b in blades.items()}
    (hi, vi), (hs, vs) = _csv(res["ips"].to_csv()), _csv(res["si"].to_csv())
    assert hi == ["mode", "cpm", "radius_in", "deflection_in_per_in", "slope_rad_per_in", "moment_lbf_in_per_in",
                  "shear_lbf_per_in"]
    assert hs == ["mode", "cpm", "radius_m", "deflection_m_per_m", "slope_rad_per_m", "moment_N_m_per_m",
                  "shear_N_per_m"]
    factors = [1.0, 1.0] + [_SHAPE_FACTORS[h.split("_")[0]] for h in hi[2:]]
    _converts(vs, vi, factors, 1e-9)
    coupled = mykl.solve(blades["si"], 203, axis="coupled", modes=2).to_csv().splitlines()[0]
    assert "slope_flat_rad_per_m" in coupled and "shear_edge_N_per_m" in coupled and not IPS_WORDS.search(
        coupled.replace("_", " "))


def test_modal_json_states_normalisation_and_units(blades):
    for u, b in blades.items():
        shapes = json.loads(mykl.solve(b, 203, modes=2).to_json())["shapes"]
        length, force = LABELS[u]["length"], LABELS[u]["force"]
        assert shapes["normalisation"] == "unit tip deflection" and shapes["radius_unit"] == length
        assert shapes["units"] == {"deflection": f"{length}/{length}", "slope": f"rad/{length}",
                                   "moment": f"{LABELS[u]['moment']}/{length}", "shear": f"{force}/{length}"}
    coupled = json.loads(mykl.solve(blades["si"], 203, axis="coupled", modes=2).to_json())["shapes"]
    assert coupled["normalisation"] == "unit tip deflection (the larger of its flatwise and edgewise components)"


@pytest.mark.parametrize("quantity, ips, si", [("deflection", "(in/in)", "(m/m)"), ("slope", "(rad/in)", "(rad/m)"),
                                               ("moment", "(lbf in/in)", "(N m/m)"), ("shear", "(lbf/in)", "(N/m)")])
def test_mode_shape_plot_labels(blades, quantity, ips, si):
    import matplotlib.pyplot as plt

    for u, unit in (("ips", ips), ("si", si)):
        ax = mykl.solve(blades[u], 203, modes=2).plot(quantity=quantity)
        assert ax.get_ylabel().endswith(f"per unit tip deflection {unit}")
        assert ax.get_xlabel() == f"radius r ({LABELS[u]['length']})"
        plt.close(ax.figure)


def test_torsion_and_flap_lag_torsion_shapes_name_their_units(blades):
    import matplotlib.pyplot as plt

    tb = {u: _torsion_blade(b) for u, b in blades.items()}
    t = {u: mykl.solve(b, 203, axis="torsion", modes=2) for u, b in tb.items()}
    (hi, vi), (hs, vs) = _csv(t["ips"].to_csv()), _csv(t["si"].to_csv())
    assert hi == ["mode", "cpm", "radius_in", "twist_rad_per_rad", "torque_lbf_in_per_rad"]
    assert hs == ["mode", "cpm", "radius_m", "twist_rad_per_rad", "torque_N_m_per_rad"]
    _converts(vs, vi, [1, 1, INCH, 1, LBF_IN], 1e-8)
    ax = t["si"].plot(quantity="torque")
    assert ax.get_ylabel() == "torque per unit tip twist (N m/rad)" and ax.get_xlabel() == "radius (m)"
    plt.close(ax.figure)
    assert json.loads(t["ips"].to_json())["shapes"]["units"] == {"twist": "rad/rad", "torque": "lbf in/rad"}

    c = {u: mykl.solve(b, 203, axis="coupled", modes=2) for u, b in tb.items()}
    head = {u: r.to_csv().splitlines()[0] for u, r in c.items()}
    assert head == {"ips": "mode,cpm,radius_in,flap_in,lag_in,twist_rad,normalised_to",
                    "si": "mode,cpm,radius_m,flap_m,lag_m,twist_rad,normalised_to"}
    (_, vi), (_, vs) = _csv(c["ips"].to_csv()), _csv(c["si"].to_csv())
    # bending modes (unit tip deflection): deflections are ratios, the twist is rad per length
    R = float(tb["si"].radius[-1])
    _converts(vs, vi, [1, 1, INCH, 1, 1, 1 / INCH], 1e-8, scale=[1, 1e3, R, 1, 1, 1 / R])
    assert set(c["si"].to_dict()["shapes"]["normalised_to"]) == {"unit tip deflection"}
    ax = c["si"].plot(quantity="twist")
    assert ax.get_ylabel() == "twist (rad/m per unit tip deflection, rad/rad per unit tip twist)"
    plt.close(ax.figure)


# ------------------------------------------------------------------ forced response, hub loads
def test_response_repr_and_hub_loads_convert(blades):
    import matplotlib.pyplot as plt

    hubs, reps = {}, {}
    for u, b in blades.items():
        load = airloads.uniform(b, convert(1.0, "force_per_length", "ips", u))
        resp = [mykl.respond(b, 203, load, harmonic=n, damping=0.02) for n in range(5)]
        reps[u] = repr(resp[3])
        hubs[u] = mykl.hub_loads(mykl.RootLoads.from_responses(resp), 4)
        ax = resp[3].plot(quantity="moment")[0]
        assert ax.get_ylabel() == f"|moment| ({LABELS[u]['moment']})"
        plt.close(ax.figure)
    assert " in at " in reps["ips"] and "lbf in)" in reps["ips"]
    assert " m at " in reps["si"] and " N m)" in reps["si"] and not IPS_WORDS.search(reps["si"])
    assert "forces lbf, moments lbf in" in hubs["ips"].table().title
    assert "forces N, moments N m" in hubs["si"].table().title
    for k, f in (("fz", POUND_FORCE), ("mx", LBF_IN), ("my", LBF_IN)):
        np.testing.assert_allclose(np.abs(getattr(hubs["si"], k)), np.abs(getattr(hubs["ips"], k)) * f, rtol=1e-8,
                                   atol=1e-9 * np.abs(getattr(hubs["si"], k)).max())


# ------------------------------------------------------------------ damped modes, ground resonance
def test_damped_modes_print_the_lag_damper_with_its_unit(blades):
    texts = {}
    for u, b in blades.items():
        d = mykl.damped_modes(b.replace(lag_damper=convert(4000.0, "damper", "ips", u)), 203, "edgewise")
        texts[u] = (repr(d), d.table().title)
    for text in texts["ips"]:
        assert "lag damper 4000 lbf in s/rad" in text
    si = f"lag damper {4000 * LBF_IN:g} N m s/rad"
    for text in texts["si"]:
        assert si in text and not IPS_WORDS.search(text)


def test_ground_resonance_plot_title_names_the_damper_unit(blades):
    import matplotlib.pyplot as plt

    for u, b in blades.items():
        gr = mykl.ground_resonance(b, np.linspace(150, 250, 3), 5, convert(60.0, "mass", "ips", u),
                                   convert(2e4, "force_per_length", "ips", u), lag_samples=None)
        axes = gr.plot()
        assert f"lag damper 0 {LABELS[u]['damper']} " in axes[0].get_title()
        plt.close(axes[0].figure)


# ------------------------------------------------------------------ placement, fan tables
def test_placement_repr_gives_radius_and_mass_units(blades):
    text = {u: repr(mykl.place(b, 203, mykl.Target(3, omega=105.0), stations=[19])) for u, b in blades.items()}
    mi, ri = map(float, re.search(r"\(([0-9.e+-]+) at r = ([0-9.]+) in\)", text["ips"]).groups())
    ms, rs = map(float, re.search(r"\(([0-9.e+-]+) at r = ([0-9.]+) m\)", text["si"]).groups())
    assert "lbf s^2/in" in text["ips"] and "kg" in text["si"] and not IPS_WORDS.search(text["si"])
    assert ms == pytest.approx(mi * POUND_FORCE / INCH, rel=1e-3) and rs == pytest.approx(ri * INCH, rel=1e-5)


def test_southwell_table_labels_omega0_in_rad_s_and_cpm(blades):
    fan = mykl.fan(blades["si"], np.linspace(0.0, 250.0, 4), axis="flatwise", modes=2, progress=False)
    header = str(fan.southwell()).splitlines()[1]
    assert "omega0 (rad/s)" in header and "omega0 (cpm)" in header


def test_no_ips_label_in_si_titles_and_reprs(blades):
    si = blades["si"]
    r = mykl.solve(si, 203, modes=2)
    for text in (r.table().title, repr(r.shapes), str(mykl.fan(si, [0.0, 203.0], modes=1, progress=False).margins())):
        assert not IPS_WORDS.search(text), text
    assert not SI_WORDS.search(mykl.solve(blades["ips"], 203, modes=2).table().title)


@pytest.mark.slow  # each explorer draws its figure as a PNG
def test_explorers_label_axes_and_take_defaults_in_the_blades_units(blades):
    from mykl.widgets.rotor_explorers import HubLoadsExplorer, ResponseExplorer

    hub, tip = {}, {}
    for u, b in blades.items():
        w = ResponseExplorer(b, 203)
        tip[u] = np.abs(w.result.tip)
        assert [a.get_ylabel() for a in w.axes] == [f"tip amplitude ({LABELS[u]['length']})",
                                                    f"|deflection| ({LABELS[u]['length']})"]
        h = HubLoadsExplorer(b, 203, top=2)
        assert h.axes[1].get_ylabel() == f"|hub vertical force| ({LABELS[u]['force']})"
        hub[u] = np.abs(h.result.fz)
    # the default chord (the H-3's 18.25 in) is the same chord in both systems: the same loads, converted
    np.testing.assert_allclose(hub["si"], hub["ips"] * POUND_FORCE, rtol=1e-6, atol=1e-9 * hub["si"].max())
    # and the response explorer's default load (100 lbf in all) is the same load: the same tip response, converted
    np.testing.assert_allclose(tip["si"], tip["ips"] * INCH, rtol=1e-8)


def test_printed_and_markdown_headers_carry_the_units(blades):
    si = blades["si"]
    load = airloads.uniform(si, 1.0)
    hub = mykl.hub_loads(mykl.RootLoads.from_responses([mykl.respond(si, 203, load, harmonic=0)]), 4).table()
    head = str(hub).splitlines()[1]
    assert all(f"|{k}| (N)" in head for k in ("Fx", "Fy", "Fz"))
    assert all(f"|{k}| (N m)" in head for k in ("Mx", "My", "Mz"))
    assert "| \\|Mz\\| (N m) |" in hub.to_markdown()  # a literal bar is escaped, not a new cell
    damped = mykl.damped_modes(si, 203, "edgewise").table().to_markdown().splitlines()
    header = damped[2]
    assert header.startswith("| mode | \\|s\\| (rad/s) | cpm | per rev |") and header.count(" | ") == 4


def test_table_csv_names_the_unit_of_columns_whose_key_does_not(blades):
    heads, values = {}, {}
    for u, b in blades.items():
        load = airloads.uniform(b, convert(1.0, "force_per_length", "ips", u))
        hub = mykl.hub_loads(mykl.RootLoads.from_responses([mykl.respond(b, 203, load, harmonic=0)]), 4).table()
        heads[u], values[u] = _csv(hub.to_csv())
        np.testing.assert_array_equal(hub.column("fz"), values[u][:, 3])  # the keys still name the columns
    assert heads["ips"] == ["p/rev", "fx_lbf", "fy_lbf", "fz_lbf", "mx_lbf_in", "my_lbf_in", "mz_lbf_in"]
    assert heads["si"] == ["p/rev", "fx_N", "fy_N", "fz_N", "mx_N_m", "my_N_m", "mz_N_m"]
    _converts(values["si"], values["ips"], [1] + [POUND_FORCE] * 3 + [LBF_IN] * 3, 1e-8)
    damped = mykl.damped_modes(blades["si"], 203, "edgewise").table().to_csv().splitlines()[0]
    assert damped == "mode,abs_s_rad_per_s,cpm,per_rev,damping_ratio"
    fan = mykl.fan(blades["si"], np.linspace(0.0, 250.0, 4), axis="flatwise", modes=1, progress=False)
    assert fan.southwell().to_csv().startswith("mode,K,omega0_rad_per_s,omega0_cpm,")


def test_blade_designer_labels_and_numbers_in_both_systems():
    import html

    from mykl.app import BladeDesigner

    app = BladeDesigner(background=False, fan=False)
    shown, units = {}, {}
    for u in ("ips", "si"):
        app.units.value = u
        text = html.unescape(re.sub(r"<[^>]+>", " ", app.response_values.value))
        units[u] = ([lab.value for lab, _ in app._unit_labels], text)
        shown[u] = (app.shown_response(), app.result.centrifugal_force, app.cf.value)
    assert units["ips"][0] == ["psi", "in", "lbf in/rad", "lbf in/rad", "lbf in s/rad", "in", "in^4", "in^4"]
    assert units["si"][0] == ["Pa", "m", "N m/rad", "N m/rad", "N m s/rad", "m", "m^4", "m^4"]
    assert " lbf in " in units["ips"][1] and " N m " in units["si"][1] and not IPS_WORDS.search(units["si"][1])
    assert shown["ips"][2].rstrip().endswith("lbf") and shown["si"][2].rstrip().endswith("N")
    # the same blade in both: the numbers under the labels convert (fields rewritten to 10 digits)
    (ri, cfi, _), (rs, cfs, _) = shown["ips"], shown["si"]
    assert cfs == pytest.approx(cfi * POUND_FORCE, rel=1e-8)
    for key, f in (("tip", INCH), ("shear", POUND_FORCE), ("moment", LBF_IN)):
        assert rs[key] == pytest.approx(ri[key] * f, rel=1e-6, abs=1e-9 * max(rs["shear"], 1.0) * (key == "moment"))


def test_convergence_plot_has_a_title_and_dimensionless_axes():
    import matplotlib.pyplot as plt

    study = mykl.convergence(lambda n: mykl.Blade.uniform(100.0, 0.01, 1e6, segments=n), [4, 8, 16], modes=2)
    ax = study.plot()
    assert ax.get_title() == "frequency convergence: transfer matrix (circles), FE (squares)"
    assert ax.get_xlabel() == "stations" and ax.get_ylabel().startswith("relative frequency error")
    plt.close(ax.figure)
