"""benchmarks/RESULTS.md: the section titles written by benchmarks/run_all.py (nothing is timed here)."""

import importlib.util
import re
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _run_all():
    spec = importlib.util.spec_from_file_location("run_all", BENCHMARKS / "run_all.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_title_ending_in_a_parenthesis_takes_the_command_inside_it():
    title = _run_all().section_title
    assert (title("Speeds of X (ratios, not timed tests)", "python benchmarks/b.py", 23.4)
            == "Speeds of X (ratios, not timed tests; `python benchmarks/b.py`, 23 s)")
    assert title("Do they stay interactive?", "python benchmarks/c.py --repeat 2", 4.6) == (
        "Do they stay interactive? (`python benchmarks/c.py --repeat 2`, 5 s)")
    assert title("Cost of f(x)", "python b.py", 1.0) == "Cost of f(x) (`python b.py`, 1 s)"  # not a closing aside


def test_results_titles_have_one_parenthesis_with_the_command_and_time():
    titles = [ln for ln in (BENCHMARKS / "RESULTS.md").read_text(encoding="utf-8").splitlines() if ln.startswith("## ")]
    assert len(titles) >= 5
    for t in titles:
        assert re.search(r"(\(|; )`python benchmarks/[\w.]+\.py[^`]*`, \d+ s\)$", t), t
        assert ") (" not in t, t
