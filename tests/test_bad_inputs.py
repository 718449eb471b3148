"""Bad and extreme inputs, one table for every surface (API, TOML, CSV, command line, app).

The cases live in ``tests/data/bad_inputs.toml``, one line each (its header says how to add
one). Every case asserts the exception type, that ``exc.field`` is the expected field and that
the message names it; command-line cases assert the exit code, an error naming the field, an
empty standard output (nothing computed or printed before the refusal) and no traceback.
"""

from __future__ import annotations

import math
import shlex
from pathlib import Path

import numpy as np
import pytest
import tomllib

import mykl
import mykl.checks
import mykl.fem
from mykl import Blade, InputError
from mykl.blade import dumps
from mykl.cli import main

CASES = tomllib.loads((Path(__file__).parent / "data" / "bad_inputs.toml").read_text(encoding="utf-8"))["cases"]
SURFACES = ("api", "toml", "csv", "cli", "app")


def _param(case: dict) -> pytest.param:
    marks = [pytest.mark.xfail(reason=case["xfail"], strict=True)] if "xfail" in case else []
    return pytest.param(case, id=f"{case['surface']}: {case['input'][:70]}", marks=marks)


@pytest.fixture(scope="module")
def names() -> dict:
    """The names an ``api``/``app`` expression (and an ``expr`` file) may use."""
    h3 = mykl.h3()
    fr = mykl.fan(h3, rpm=[0.0, 100.0, 200.0], axis="flatwise", modes=2, progress=False)
    ns = {"mykl": mykl, "np": np, "math": math, "Blade": Blade, "h3": h3, "u": Blade.uniform(1.0, 1.0, 1.0, segments=4),
          "fr": fr, "fem": mykl.fem, "checks": mykl.checks, "valid_toml": dumps(h3, ".toml"),
          "valid_csv": dumps(h3, ".csv"), "family": lambda n: Blade.uniform(1.0, 1.0, 1.0, segments=n),
          "tl": Blade.uniform(10.0, segments=4, mass_per_length=1.0, ei_flat=1e3, ei_edge=1e4, gj=1e2,
                              flap_inertia=0.01, lag_inertia=0.1, pitch_link_stiffness=10.0)}
    return ns


def _app_names(ns: dict) -> dict:
    import mykl.app
    import mykl.app.forms

    return dict(ns, app=mykl.app, forms=mykl.app.forms)


def _expect(case: dict, run) -> None:
    if case["error"] == "none":
        run()
        return
    with pytest.raises(InputError) as info:
        run()
    assert type(info.value).__name__ == case["error"]
    assert info.value.field == case["field"], str(info.value)
    assert case["field"] in str(info.value)


def test_the_table_covers_every_surface():
    surfaces = {c["surface"] for c in CASES}
    assert surfaces <= set(SURFACES) and {"api", "toml", "csv", "cli"} <= surfaces
    assert len(CASES) > 250
    assert len({(c["surface"], c["input"]) for c in CASES}) == len(CASES), "a case is listed twice"


@pytest.mark.parametrize("case", [_param(c) for c in CASES if c["surface"] in ("api", "app")])
def test_api(case, names, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ns = _app_names(names) if case["surface"] == "app" else names
    _expect(case, lambda: eval(case["input"], dict(ns)))


@pytest.mark.parametrize("case", [_param(c) for c in CASES if c["surface"] in ("toml", "csv")])
def test_files(case, names, tmp_path):
    content = eval(case["input"], dict(names)) if case.get("expr") else case["input"]
    path = tmp_path / f"blade.{case['surface']}"
    path.write_bytes(content.encode("utf-8") if isinstance(content, str) else content)
    _expect(case, lambda: mykl.load(path))


@pytest.fixture
def cli_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    mykl.h3().save(tmp_path / "in.toml")
    (tmp_path / "bad.toml").write_text("[Blade]\nroot = 'hinged'\n[stations]\nradius = [0, 1]\nmass = [0, 1]\n"
                                       "ei_flat = [1, 1]\n")
    (tmp_path / "exists.json").write_text("{}")
    (tmp_path / "folder").mkdir()
    return tmp_path


@pytest.mark.parametrize("case", [_param(c) for c in CASES if c["surface"] == "cli"])
def test_cli(case, cli_folder, capsys):
    before = {p.name: p.read_bytes() for p in cli_folder.iterdir() if p.is_file()}
    try:
        code = main(shlex.split(case["input"]))
    except SystemExit as exc:  # argparse's own refusals (unknown choice, not an integer)
        code = exc.code
    out, err = capsys.readouterr()
    assert code == case["exit"], err
    assert "Traceback" not in out + err
    assert case["field"] in err, err
    if case["exit"] == 2:
        assert out == "", "bad input must be refused before anything is computed or printed"
    after = {p.name: p.read_bytes() for p in cli_folder.iterdir() if p.is_file()}
    assert after == before, "a refused run must not create or change any file"
