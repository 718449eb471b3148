"""The mykl command line, called in-process and as the installed console script."""

import argparse
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import mykl
from mykl.cli import build_parser, main

CLI_PAGE = Path(__file__).resolve().parents[1] / "book" / "cli.md"


def test_analyze_h3_thesis_prints_table_and_writes_files(tmp_path, capsys):
    png, js, cs = tmp_path / "modes.png", tmp_path / "out.json", tmp_path / "shapes.csv"
    code = main(["analyze", "h3", "--axis", "flatwise", "--modes", "5", "--rpm", "203", "--convention", "thesis",
                 "--plot", str(png), "--json", str(js), "--csv", str(cs)])
    assert code == 0
    out = capsys.readouterr().out
    assert "centrifugal force at the root: 45158.09 lbf" in out
    assert "212.942215" in out and "2341.911620" in out  # thesis Chapter III table, cpm
    assert png.stat().st_size > 10_000
    data = json.loads(js.read_text())
    assert data["cpm"][0] == pytest.approx(212.94221, rel=1e-6)
    assert data["centrifugal_force_unit"] == "lbf" and len(data["shapes"]["deflection"]) == 5
    assert cs.read_text().splitlines()[0].startswith("mode,cpm,radius_in,deflection_in_per_in,slope_rad_per_in")


def test_analyze_a_blade_file(tmp_path, capsys):
    path = mykl.h3r().save(tmp_path / "h3r.toml")
    assert main(["analyze", str(path), "--axis", "edgewise", "--modes", "3"]) == 0
    out = capsys.readouterr().out
    expected = mykl.solve(mykl.h3r(), 203, "edgewise", 3).cpm
    assert f"{expected[0]:.6f}" in out and "hingeless root" in out


def test_errors_exit_2_with_the_message(capsys):
    assert main(["analyze", "h3", "--modes", "0"]) == 2
    assert "mykl: error: modes: 0 is not a number of modes" in capsys.readouterr().err
    assert main(["analyze", "no_such_blade.toml"]) == 2
    assert "path: no blade file" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["analyze", "h3", "--axis", "radial"])
    assert main(["analyze", "h3", "--axis", "torsion"]) == 2  # the thesis's blade has no torsion properties
    assert "gj: this blade has no torsion properties" in capsys.readouterr().err


def test_console_script_help():
    exe = shutil.which("mykl")
    if exe is None:
        pytest.skip("the mykl console script is not installed (pip install -e .)")
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    assert "Myklestad" in out and "analyze" in out


def test_analyze_coupled_with_twist_and_pitch(capsys):
    assert main(["analyze", "h3", "--axis", "coupled", "--pitch", "8", "--twist", "-8", "--modes", "6"]) == 0
    out = capsys.readouterr().out
    b = mykl.h3()
    twisted = b.replace(twist=-8 * (b.radius - b.radius[0]) / b.length)
    expected = mykl.solve(twisted, 203, "coupled", 6, pitch=8)
    assert "character" in out and "pitch 8 deg" in out
    for cpm in expected.cpm:
        assert f"{cpm:.6f}" in out
    assert expected.character[:2] == ["lag", "flap"]


# ------------------------------------------------------------------ outputs and failures
def test_existing_output_needs_force_and_an_input_is_never_replaced(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    blade = mykl.h3().save(tmp_path / "in.toml")
    before = blade.read_bytes()
    assert main(["analyze", "in.toml", "--json", "in.toml", "--force"]) == 2
    assert "is an input of this run" in capsys.readouterr().err and blade.read_bytes() == before
    (tmp_path / "out.json").write_text("old")
    assert main(["analyze", "h3", "--json", "out.json"]) == 2
    err = capsys.readouterr().err
    assert "already exists; give --force" in err and (tmp_path / "out.json").read_text() == "old"
    assert "Traceback" not in err
    assert main(["analyze", "h3", "--json", "out.json", "--force"]) == 0
    assert json.loads((tmp_path / "out.json").read_text())["cpm"][0] > 0


def test_a_failed_write_leaves_the_old_file_intact(tmp_path, capsys, monkeypatch):
    import errno

    import mykl.files

    old = tmp_path / "out.csv"
    old.write_text("old")

    def full_disk(fd):  # the disk fills up while the new file is written out
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(mykl.files.os, "fsync", full_disk)
    assert main(["analyze", "h3", "--csv", str(old), "--force"]) == 1
    err = capsys.readouterr().err
    assert "csv: cannot write" in err and "No space left on device" in err and "Traceback" not in err
    assert old.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_ctrl_c_exits_130_with_one_line(capsys, monkeypatch):
    import mykl.cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(mykl.cli, "solve", interrupted)
    assert main(["analyze", "h3"]) == 130
    assert capsys.readouterr().err == "mykl: interrupted\n"


def test_stdout_to_a_full_device_is_a_clear_error():
    import os
    import sys

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system")
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "mykl.cli", "analyze", "h3"], stdout=full, stderr=subprocess.PIPE,
                              text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.strip() == "mykl: error: cannot write to standard output (No space left on device)"


def test_twist_and_pitch_are_refused_alike_for_an_uncoupled_axis(capsys):
    assert main(["analyze", "h3", "--twist", "5"]) == 2
    assert "twist: --twist only affects the coupled and torsion analyses" in capsys.readouterr().err
    assert main(["analyze", "h3", "--pitch", "5"]) == 2
    assert "pitch: collective pitch only affects the coupled and torsion analyses" in capsys.readouterr().err


def _documented_arguments(page: str, command: str) -> dict[str, str]:
    """The rows of the book's option table of ``mykl COMMAND``: argument name -> the row's text."""
    section = page.split(f"### `mykl {command}`\n", 1)
    assert len(section) == 2, f"book/cli.md has no option table for `mykl {command}`"
    rows = {}
    for line in re.split(r"\n#{2,3} ", section[1], maxsplit=1)[0].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) == 2 and cells[0].startswith("`"):
            rows[cells[0].strip("`")] = cells[1]
    return rows


def test_the_book_lists_every_argument_of_every_subcommand_with_its_choices():
    """book/cli.md's option reference and the parser agree: every subcommand has a table whose rows are
    exactly its arguments (options and positionals, less --help), and a row of an argument with fixed
    choices names each of them (so a choice added to the parser, like the fan's torsion axes, is documented)."""
    page = CLI_PAGE.read_text(encoding="utf-8")
    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices
    assert set(commands) == {"analyze", "fan", "student-edition", "app"}
    for name, sub in commands.items():
        actions = {(a.option_strings[-1] if a.option_strings else a.dest): a for a in sub._actions
                   if not isinstance(a, argparse._HelpAction)}
        rows = _documented_arguments(page, name)
        assert set(rows) == set(actions), f"mykl {name}: book/cli.md lists {sorted(rows)}, the parser {sorted(actions)}"
        for arg, action in actions.items():
            missing = [c for c in action.choices or () if f"`{c}`" not in rows[arg]]
            assert not missing, f"mykl {name} {arg}: choices {missing} not in book/cli.md"
    assert "## Fan diagrams" in page and all(f"- `{axis}`" in page for axis in mykl.fans.FAN_AXES)


def test_twist_and_pitch_reach_the_torsion_analysis(tmp_path, capsys):
    """The propeller moment of the torsion analysis reads the twist plus the pitch (`mykl.torsion`), so
    ``--twist`` and ``--pitch`` act on it, as `mykl.solve` does with the same blade."""
    n = mykl.h3().n_stations
    blade = mykl.h3().replace(gj=np.full(n, 2e8), flap_inertia=np.full(n, 0.05), lag_inertia=np.full(n, 1.0))
    path = tmp_path / "t.toml"
    blade.save(path)
    assert main(["analyze", str(path), "--axis", "torsion", "--twist", "-8", "--pitch", "10", "--json",
                 str(tmp_path / "t.json")]) == 0
    capsys.readouterr()
    twisted = blade.replace(twist=blade.twist - 8.0 * (blade.radius - blade.root_radius) / blade.length)
    ref = mykl.solve(twisted, axis="torsion", pitch=10.0).omega
    got = json.loads((tmp_path / "t.json").read_text())
    assert got["pitch_deg"] == 10.0
    np.testing.assert_allclose(got["omega_rad_s"], ref, rtol=1e-12)
    assert not np.allclose(ref, mykl.solve(blade, axis="torsion").omega, rtol=1e-6)  # they matter
