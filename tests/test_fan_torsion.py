"""Fan diagrams of blades with torsion: the torsion family and the flap-lag-torsion "coupled" fan.

Independent references: the per-speed flap-lag-torsion transfer-matrix search with its exact
Wittrick-Williams count (`mykl.solve(..., method="transfer")`), the closed form of a uniform
lumped torsion chain with the propeller moment, the continuum bar's torsion frequencies, and the
uncoupled torsion (Holzer) analysis against the torsion modes of the flap-lag-torsion model
without a cg offset (where they decouple exactly).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mykl
from mykl.checks import rpm_to_rad_s
from mykl.fans import fan_axes, mac_matrix, tracked_shapes
from mykl.flt import FLTResult

GJ, I_FLAP, I_LAG, LENGTH = 1e4, 0.01, 0.1, 10.0  # SI: N m^2, kg m^2/m, kg m^2/m, m


def bar(cg_offset: float = 0.0, segments: int = 10) -> mykl.Blade:
    """A uniform hingeless blade with torsion properties (SI), its first torsion mode between flap 2 and 3."""
    return mykl.Blade.uniform(LENGTH, segments=segments, mass_per_length=10.0, ei_flat=1e5, ei_edge=1e6, gj=GJ,
                              flap_inertia=I_FLAP, lag_inertia=I_LAG, cg_offset=cg_offset, units="si",
                              nominal_rpm=100)


def chain_torsion(j: int, segments: int, rpm: float) -> float:
    """Closed form of the uniform lumped torsion chain (clamped root, free tip with half a station's inertia).

    Fixed-free chain of N springs k = GJ/l and N inertias I l (the tip one halved):
    omega0_j = 2 sqrt(k / (I l)) sin((2j - 1) pi / (4N)); every station's propeller moment is the same
    fraction c = (I_lag - I_flap)/(I_lag + I_flap) of its inertia times Omega^2, so
    omega_j^2 = omega0_j^2 + c Omega^2.
    """
    h = LENGTH / segments
    w0 = 2.0 * math.sqrt((GJ / h) / ((I_FLAP + I_LAG) * h)) * math.sin((2 * j - 1) * math.pi / (4 * segments))
    c = (I_LAG - I_FLAP) / (I_LAG + I_FLAP)
    return math.sqrt(w0**2 + c * rpm_to_rad_s(rpm) ** 2)


def test_coupled_fan_of_a_torsion_blade_is_flap_lag_torsion_at_every_speed():
    """Each curve is a root of the per-speed transfer-matrix search (exact count) to 1e-10."""
    b = bar(cg_offset=0.02)
    rpm = np.linspace(0.0, 200.0, 5)
    fr = mykl.fan(b, rpm, axis="coupled", modes=5)
    assert fr.omega.shape == (5, 5)
    for i, r in enumerate(rpm):
        assert isinstance(fr.results["coupled"][i], FLTResult)
        ref = mykl.solve(b, rpm=float(r), axis="coupled", modes=fr.results["coupled"][i].n_modes, method="transfer")
        np.testing.assert_allclose(fr.omega[:, i], ref.omega[fr.perm[:, i]], rtol=1e-10)
        assert len(set(fr.perm[:, i])) == 5  # five distinct modes at every speed
    assert any("torsion" in s for s in fr.labels)


def test_flap_lag_torsion_tracking_weight_is_the_station_mass_matrix():
    """The modes of the symmetric lumped problem are orthogonal in the full station mass matrix (MAC 0),
    not in the station masses and torsional inertias alone (the cg offset couples them)."""
    res = mykl.solve(bar(cg_offset=0.05), rpm=150, axis="coupled", modes=6)
    shapes, mass = tracked_shapes(res)
    assert shapes.shape == (6, 11, 5) and mass.shape == (11, 5, 5)
    mac = mac_matrix(shapes, shapes, mass)
    np.testing.assert_allclose(mac, np.eye(6), atol=1e-9)
    diagonal = np.einsum("ikk->ik", mass)
    lumped = np.zeros_like(mass)
    lumped[:, range(5), range(5)] = diagonal
    assert np.max(mac_matrix(shapes, shapes, lumped) - np.eye(6)) > 1e-4  # the offset coupling matters


def test_crossing_of_torsion_and_flap_is_tracked_without_offset():
    """No cg offset, no twist: torsion and flap decouple, so flap 2 crosses torsion 1 exactly; the curve
    that starts as torsion stays torsion (it changes rank among the sorted roots) and equals the
    uncoupled torsion fan (Holzer) at every speed."""
    b = bar()
    rpm = np.linspace(0.0, 300.0, 16)
    fr = mykl.fan(b, rpm, axis="coupled", modes=5)
    tor = mykl.fan(b, rpm, axis="torsion", modes=2)
    c = [k for k, s in enumerate(fr.labels) if s.endswith("(torsion)")]
    assert len(c) == 1
    c = c[0]
    assert np.all(fr.character[c] == "torsion")
    np.testing.assert_allclose(fr.omega[c], tor.omega[0], rtol=1e-9)
    rank = np.argsort(np.argsort(fr.omega, axis=0), axis=0)[c]
    assert rank[0] == 3 and rank[-1] == 2  # passed by the rising flap mode
    assert fr.mac_min["coupled"].min() > 0.99


def test_veering_of_torsion_and_flap_with_cg_offset_keeps_mac_continuity():
    """A cg offset couples flap and torsion: the branches veer (never cross) and exchange character
    over the speed band; with fine steps every step matches with a high MAC."""
    fr = mykl.fan(bar(cg_offset=0.02), np.linspace(0.0, 300.0, 31), axis="coupled", modes=5)
    assert fr.mac_min["coupled"].min() > 0.9
    lo, hi = fr.curve("coupled", 3), fr.curve("coupled", 4)
    assert np.all(fr.omega[lo] < fr.omega[hi])
    assert fr.labels[lo] == "coupled 3 (flap to torsion)" and fr.labels[hi] == "coupled 4 (torsion to flap)"
    gap = fr.omega[hi] - fr.omega[lo]
    assert gap.min() < 0.25 * gap[0]  # the close approach of the veering


def test_torsion_fan_of_a_uniform_bar_is_the_closed_form_with_the_propeller_moment():
    rpm = np.linspace(0.0, 400.0, 9)
    fr = mykl.fan(bar(), rpm, axis="torsion", modes=4)
    assert fr.family == ("torsion",) * 4 and np.all(fr.character == "torsion")
    expected = np.array([[chain_torsion(j, 10, r) for r in rpm] for j in range(1, 5)])
    np.testing.assert_allclose(fr.omega, expected, rtol=1e-10)
    np.testing.assert_array_equal(fr.flap_fraction, 0.0)


def test_lumped_torsion_converges_to_the_continuum_bar_at_second_order():
    """omega_1 -> (pi / 2L) sqrt(GJ / I) for the continuous bar; the lumped error falls as h^2."""
    exact = math.pi / (2 * LENGTH) * math.sqrt(GJ / (I_FLAP + I_LAG))
    err = [abs(mykl.solve(bar(segments=n), rpm=0.0, axis="torsion", modes=1).omega[0] / exact - 1)
           for n in (10, 20, 40)]
    order = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    np.testing.assert_allclose(order, 2.0, atol=0.05)


def test_all_axis_adds_the_torsion_family_and_its_crossings_are_the_closed_form():
    """axis="all": flatwise, edgewise and torsion; a torsion curve meets n/rev where
    omega0^2 + c Omega^2 = n^2 Omega^2, i.e. Omega = omega0 / sqrt(n^2 - c)."""
    b = bar()
    rpm = np.linspace(0.0, 500.0, 6)
    fr = mykl.fan(b, rpm, axis="all", modes=2)
    assert fr.family == ("flatwise",) * 2 + ("edgewise",) * 2 + ("torsion",) * 2
    assert fr.labels[-2:] == ["torsion 1", "torsion 2"]
    t1 = fr.curve("torsion", 1)
    np.testing.assert_allclose(fr.omega[t1], [chain_torsion(1, 10, r) for r in rpm], rtol=1e-10)
    cross = [row for row in fr.crossings(range(1, 9)).rows if row["label"] == "torsion 1"]
    c = (I_LAG - I_FLAP) / (I_LAG + I_FLAP)
    w0 = chain_torsion(1, 10, 0.0)
    # 1/rev: never (c < 1); 2/rev .. 8/rev below 500 RPM, the highest harmonic first
    assert [row["n"] for row in cross] == [8, 7, 6, 5, 4, 3, 2]
    for row in cross:
        assert row["rpm"] == pytest.approx(w0 / math.sqrt(row["n"] ** 2 - c) * 30 / math.pi, rel=1e-8)
        assert row["direction"] == "falling"
    margins = fr.margins(100.0)
    assert len(margins) == 6


def test_fan_plot_draws_torsion_curves_and_per_rev_lines():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fr = mykl.fan(bar(cg_offset=0.02), np.linspace(0.0, 300.0, 4), axis="coupled", modes=5)
    ax = fr.plot(per_rev=3)
    assert "dash-dot: torsion-dominated" in ax.get_title()
    assert any(line.get_linestyle() == "-." for line in ax.get_lines())
    assert sum(t.get_text().endswith("/rev") for t in ax.texts) == 3
    plt.close(ax.figure)
    ax = mykl.fan(bar(), np.linspace(0.0, 300.0, 3), axis="torsion", modes=2).plot(per_rev=2)
    assert "dash-dot: torsion" in ax.get_title()
    styles = {line.get_label(): line.get_linestyle() for line in ax.get_lines()}
    assert styles["torsion 1"] == styles["torsion 2"] == "-."
    plt.close(ax.figure)


@pytest.mark.parametrize("axis", ["torsion", "all"])
def test_torsion_axes_need_torsion_properties(axis):
    with pytest.raises(mykl.InputError) as exc:
        mykl.fan(mykl.h3(), [0.0, 100.0], axis=axis, modes=2)
    assert exc.value.field == "axis" and "torsion properties" in str(exc.value)
    with pytest.raises(mykl.InputError) as exc:
        mykl.fan(bar(), [0.0, 100.0], axis="twist", modes=2)
    assert exc.value.field == "axis"


def test_fan_axes_and_the_explorer_offer_torsion_only_for_torsion_blades():
    assert "torsion" not in fan_axes(mykl.h3()) and "all" not in fan_axes(mykl.h3())
    assert {"torsion", "all"} <= set(fan_axes(bar()))
    pytest.importorskip("ipywidgets")
    from mykl.widgets.fan_explorer import FanExplorer

    with pytest.raises(mykl.InputError) as exc:
        FanExplorer(mykl.h3(), axis="torsion", speeds=3)
    assert exc.value.field == "axis"
    explorer = FanExplorer(bar(), axis="torsion", modes=2, speeds=3)
    assert explorer.result.family == ("torsion", "torsion")


def test_cli_fan_sweeps_the_torsion_axes(tmp_path, capsys):
    """``mykl fan --axis torsion`` (with a collective pitch: the propeller moment) and ``--axis all``."""
    from mykl.cli import main

    path = bar().save(tmp_path / "bar.toml")
    assert main(["fan", str(path), "--axis", "torsion", "--speeds", "3", "--modes", "2", "--pitch", "5",
                 "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "torsion 1" in out and "torsion 2" in out
    assert main(["fan", str(path), "--axis", "all", "--speeds", "3", "--modes", "1", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert all(f"{f} 1" in out for f in ("flatwise", "edgewise", "torsion"))
    assert main(["fan", str(path), "--axis", "flatwise", "--speeds", "3", "--pitch", "5"]) == 2
    assert "pitch" in capsys.readouterr().err


def test_torsion_fan_with_pitch_is_the_per_speed_torsion_solve():
    """The propeller moment P = Omega^2 (I_lag - I_flap) cos(2 theta): with 30 degrees of pitch the
    fan's torsion curve is the lumped chain's closed form with c cos(60 deg)."""
    rpm = np.linspace(0.0, 300.0, 4)
    fr = mykl.fan(bar(), rpm, axis="torsion", modes=1, pitch=30.0)
    c = (I_LAG - I_FLAP) / (I_LAG + I_FLAP) * 0.5
    w0 = chain_torsion(1, 10, 0.0)
    np.testing.assert_allclose(fr.omega[0], np.sqrt(w0**2 + c * rpm_to_rad_s(rpm) ** 2), rtol=1e-10)


def test_all_axis_with_the_eigen_method_sweeps_torsion_by_holzer():
    b = bar()
    rpm = [0.0, 150.0, 300.0]
    fr = mykl.fan(b, rpm, axis="all", modes=2, method="eigen")
    tor = mykl.fan(b, rpm, axis="torsion", modes=2)
    np.testing.assert_array_equal(fr.omega[-2:], tor.omega)
    bend = mykl.fan(b, rpm, axis="both", modes=2, method="eigen")
    np.testing.assert_array_equal(fr.omega[:4], bend.omega)
    # the torsion family's own eigen method (mykl.torsion_eigen): the same curves to rounding
    eig = mykl.fan(b, rpm, axis="torsion", modes=2, method="eigen")
    np.testing.assert_allclose(eig.omega, tor.omega, rtol=1e-10)
    assert all(r.search == "eigen" for r in eig.results["torsion"])


def test_margins_rank_torsion_by_the_pitch_link_harmonics():
    """Pitch-link loads reach the swashplate at k N_b (collective) and k N_b +- 1 (its tilt): the
    in-plane rule of `mykl.hub.reaching_harmonics`."""
    from mykl.hub import nearest_reaching

    fr = mykl.fan(bar(), [0.0, 100.0, 200.0], axis="torsion", modes=2, blades=4)
    table = fr.margins(100.0)
    for row in table.rows:
        assert row["hub_n"] == nearest_reaching(row["per_rev"], 4, "edgewise")
    assert "torsion (pitch-link)" in " ".join(table.notes)


OLD_COLUMNS = ("rpm", "family", "mode", "omega_rad_s", "cpm", "hz", "per_rev", "flap_fraction")


def test_table_of_a_decoupled_flap_lag_torsion_fan_has_pure_torsion_rows_at_the_closed_form():
    """No cg offset, no twist: torsion decouples exactly, so the table's torsion share is 1 on the torsion
    rows (whose frequencies are the closed form of the lumped torsion chain) and 0 on the bending rows;
    its character column is `FanResult.character`."""
    rpm = np.linspace(0.0, 300.0, 4)
    fr = mykl.fan(bar(), rpm, axis="coupled", modes=5)
    table = fr.table()
    assert fr.has_torsion and table.columns == (*OLD_COLUMNS, "torsion_fraction", "character")
    rows = table.rows
    assert [r["character"] for r in rows] == list(fr.character.ravel())
    np.testing.assert_array_equal([r["torsion_fraction"] for r in rows], fr.torsion_fraction.ravel())
    torsion = [r for r in rows if r["character"] == "torsion"]
    assert len(torsion) == rpm.size  # one torsion curve among the five lowest modes
    for r in torsion:
        assert r["torsion_fraction"] == pytest.approx(1.0, abs=1e-12)
        assert r["omega_rad_s"] == pytest.approx(chain_torsion(1, 10, r["rpm"]), rel=1e-9)
    assert max(r["torsion_fraction"] for r in rows if r["character"] != "torsion") < 1e-12


def test_table_of_a_coupled_flap_lag_torsion_fan_gives_each_modes_energy_share():
    """With a cg offset the modes mix: each row's torsion share is its mode's share of the kinetic energy
    (`FLTResult.shapes.energy`), the three shares sum to 1, and the character is the largest share."""
    fr = mykl.fan(bar(cg_offset=0.02), np.linspace(0.0, 300.0, 7), axis="coupled", modes=5)
    torsion = fr.torsion_fraction
    assert 0.05 < torsion.max() < 1.0 and np.any((torsion > 0.05) & (torsion < 0.95))  # mixed modes
    for c in range(fr.n_curves):
        for i in range(fr.rpm.size):
            res = fr.results["coupled"][i]
            energy = res.shapes.energy[fr.perm[c, i]]
            assert torsion[c, i] == energy[2] and fr.flap_fraction[c, i] == energy[0]
            assert energy.sum() == pytest.approx(1.0, rel=1e-12)
            assert fr.character[c, i] == ("flap", "lag", "torsion")[int(np.argmax(energy))]
    rows = fr.table().rows
    assert [r["torsion_fraction"] for r in rows] == torsion.ravel().tolist()


def test_table_of_the_all_axis_marks_the_torsion_family_and_bending_fans_keep_their_columns():
    fr = mykl.fan(bar(), np.linspace(0.0, 200.0, 3), axis="all", modes=2)
    rows = fr.table().rows
    for r in rows:
        assert r["torsion_fraction"] == (1.0 if r["family"] == "torsion" else 0.0)
        assert (r["character"] == "torsion") == (r["family"] == "torsion")
    for axis in ("flatwise", "edgewise", "both"):
        bending = mykl.fan(bar(), np.linspace(0.0, 200.0, 3), axis=axis, modes=2)
        assert not bending.has_torsion and bending.table().columns == OLD_COLUMNS
        np.testing.assert_array_equal(bending.torsion_fraction, 0.0)
    flap_lag = mykl.fan("h3", np.linspace(0.0, 200.0, 3), axis="coupled", modes=3)
    assert not flap_lag.has_torsion and flap_lag.table().columns == OLD_COLUMNS
