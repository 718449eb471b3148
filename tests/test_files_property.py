"""Property tests of blade files: what is saved loads back identically; malformed files only raise InputError.

Random valid blades (2-30 stations, magnitudes over the whole accepted range of
`mykl.checks.LIMITS`, hinged or hingeless, ips or SI, optional torsion and section arrays) with
random names and sources (any Unicode text but lone surrogates, which `Blade` refuses: control
characters, quotes, backslashes, line separators, ...) are saved as TOML and as CSV and loaded
again: every array must come back bit for bit and every text exactly.

Random malformed files (random bytes, random text, and valid files with random edits: spans cut,
characters inserted, lines repeated or swapped) must either load or raise `mykl.InputError`;
any other exception (a KeyError, a numpy error, a RecursionError) fails the test.

Coverage: 25 blades and 3 x 100 malformed files in the fast subset (derandomized: the same cases on every run;
~6 s); 300 new random blades on every run of the slow test (~20-50 s); 300 malformed files of each kind were also
run once during development without a failure.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mykl
from mykl import Blade, InputError
from mykl.blade import dumps, loads

SETTINGS = settings(max_examples=100, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=60)
ARRAYS = ("radius", "mass", "ei_flat", "ei_edge", "twist", "gj", "flap_inertia", "lag_inertia", "cg_offset")


def _floats(lo: float, hi: float) -> st.SearchStrategy:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def _stiffness(draw, n: int) -> list[float]:
    """EI per station: the root station's unused value 0 or in range, every segment's in range."""
    root = draw(st.one_of(st.just(0.0), _floats(1e-12, 1e24)))
    return [root] + draw(st.lists(_floats(1e-12, 1e24), min_size=n - 1, max_size=n - 1))


@st.composite
def blades(draw) -> Blade:
    n = draw(st.integers(2, 30))
    scale = draw(st.sampled_from([1e-2, 1.0, 10.0]))
    steps = np.array(draw(st.lists(_floats(1e-3, 1e3), min_size=n - 1, max_size=n - 1)))
    root_radius = draw(st.one_of(st.just(0.0), _floats(0.0, 1e3)))
    radius = scale * (root_radius + np.concatenate([[0.0], np.cumsum(steps)]))
    mass = draw(st.lists(st.one_of(st.just(0.0), _floats(1e-12, 1e12)), min_size=n, max_size=n))
    mass[-1] = draw(_floats(1e-12, 1e12))
    ei = _stiffness(draw, n)
    root = draw(st.sampled_from(["hinged", "hingeless"]))
    kwargs = {}
    if draw(st.booleans()):
        kwargs["ei_edge"] = _stiffness(draw, n)
    if draw(st.booleans()):
        kwargs["twist"] = draw(st.lists(_floats(-360.0, 360.0), min_size=n, max_size=n))
    if draw(st.booleans()):
        kwargs["nominal_rpm"] = draw(_floats(0.0, 1e6))
    if root == "hinged" and draw(st.booleans()):
        kwargs["hinge_offset"] = float(radius[0])
    if draw(st.booleans()):
        kwargs["gj"] = [0.0] + draw(st.lists(_floats(1e-6, 1e12), min_size=n - 1, max_size=n - 1))
        length = float(radius[-1] - radius[0])  # an offset is at most the blade's length (sections.check_offset)
        kwargs["cg_offset"] = [f * length for f in draw(st.lists(_floats(-1.0, 1.0), min_size=n, max_size=n))]
    return Blade(radius=radius, mass=mass, ei_flat=ei, root=root, units=draw(st.sampled_from(["ips", "si"])),
                 name=draw(TEXT), source=draw(TEXT), **kwargs)


def _same(a: Blade, b: Blade) -> None:
    for key in ARRAYS:
        x, y = getattr(a, key), getattr(b, key)
        assert (x is None) == (y is None), key
        if x is not None:
            assert x.tobytes() == y.tobytes(), key  # bit for bit (signed zeros included)
    for key in ("name", "source", "root", "units", "nominal_rpm", "hinge_offset", "pitch_link_stiffness"):
        assert getattr(a, key) == getattr(b, key), key


def _round_trip(blade: Blade) -> None:
    for fmt in (".toml", ".csv"):
        _same(blade, loads(dumps(blade, fmt), fmt))
    with tempfile.TemporaryDirectory() as folder:
        for fmt in (".toml", ".csv"):
            _same(blade, mykl.load(blade.save(Path(folder) / f"blade{fmt}")))


@settings(SETTINGS, max_examples=25)
@given(blades())
def test_saved_blades_load_back_identically(blade):
    _round_trip(blade)


@pytest.mark.slow
@settings(SETTINGS, max_examples=300, derandomize=False)
@given(blades())
def test_many_random_blades_load_back_identically(blade):
    _round_trip(blade)


def test_names_with_control_characters_round_trip():
    name = 'a\x00b\x07c\td\ne\r"f\\g\x1bh\x7fi\x85j\u2028k\u2029l\x0bm\x0c'
    blade = Blade([0.0, 1.0], [0.0, 1.0], [1.0, 1.0], name=name, source=name[::-1])
    for fmt in (".toml", ".csv"):
        back = loads(dumps(blade, fmt), fmt)
        assert (back.name, back.source) == (name, name[::-1])


def _load_or_input_error(content: bytes, fmt: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"blade{fmt}"
        path.write_bytes(content)
        try:
            mykl.load(path)
        except InputError:
            pass


@st.composite
def edited(draw, fmt: str) -> bytes:
    """A valid blade file with random edits."""
    text = dumps(Blade.uniform(10.0, 1.0, 1e3, segments=3, root="hinged", name="x"), fmt)
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["cut", "insert", "repeat", "swap"]))
        i = draw(st.integers(0, len(text)))
        j = draw(st.integers(i, min(len(text), i + 40)))
        if kind == "cut":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.text(max_size=12) | st.sampled_from(
                ["[", "]", "=", ",", "\n", '"', "'", "#", "[blade]", "[[stations]]", "true", "1e999", "nan", "-",
                 "{", "}", "radius", "mass", "\ufeff", "\x00"])) + text[i:]
        else:
            lines = text.split("\n")
            a, b = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
            if kind == "repeat":
                lines.insert(b, lines[a])
            else:
                lines[a], lines[b] = lines[b], lines[a]
            text = "\n".join(lines)
    return text.encode("utf-8", "surrogatepass")


@SETTINGS
@given(st.sampled_from([".toml", ".csv"]).flatmap(lambda fmt: st.tuples(st.just(fmt), edited(fmt))))
def test_edited_files_load_or_raise_input_error(case):
    fmt, content = case
    _load_or_input_error(content, fmt)


@SETTINGS
@given(st.sampled_from([".toml", ".csv"]), st.binary(max_size=200))
def test_random_bytes_load_or_raise_input_error(fmt, content):
    _load_or_input_error(content, fmt)


@SETTINGS
@given(st.sampled_from([".toml", ".csv"]), st.text(max_size=200))
def test_random_text_load_or_raise_input_error(fmt, text):
    _load_or_input_error(text.encode("utf-8", "surrogatepass"), fmt)
