"""The screen of `mykl.blade_checks.checked_stations`: whatever it lets through, the checks one by one pass too."""

import numpy as np
import pytest

import mykl
from mykl import blade_checks as bc
from mykl.checks import LIMITS
from mykl.errors import InputError

#: values near every edge the checks draw: zero, the limits and just past them, non-finite numbers
_EDGES = {
    "mass": [0.0, LIMITS["mass"].low, LIMITS["mass"].low * 0.999, LIMITS["mass"].high, LIMITS["mass"].high * 1.001,
             -1e-300, 1.0, np.nan, np.inf],
    "ei": [0.0, LIMITS["ei"].low, LIMITS["ei"].low * 0.999, LIMITS["ei"].high, LIMITS["ei"].high * 1.001, -1.0,
           1e5, np.nan, -np.inf],
    "twist": [0.0, -360.0, 360.0, 360.0000001, -360.0000001, 12.0, np.nan],
    "section": [0.0, -1.0, 1e300, np.inf, np.nan, 3.0],
}


def _arrays(rng, n):
    radius = np.cumsum(rng.choice([1.0, 1e-3, 1e-10, 0.0, -0.5], size=n, p=[0.8, 0.1, 0.04, 0.03, 0.03]))
    radius = radius + rng.choice([0.0, 1.0, -1e-3, 1e6], p=[0.7, 0.2, 0.05, 0.05])
    arrays = {"radius": radius}
    for key, edges in (("mass", "mass"), ("ei_flat", "ei"), ("ei_edge", "ei"), ("twist", "twist")):
        values = rng.uniform(0.5, 2.0, n)
        hit = rng.random(n) < 0.15
        values[hit] = rng.choice(_EDGES[edges], size=hit.sum())
        arrays[key] = values
    if rng.random() < 0.5:
        values = rng.uniform(0.5, 2.0, n)
        values[rng.random(n) < 0.1] = rng.choice(_EDGES["section"])
        arrays["gj"] = values
    return arrays


def _one_by_one(arrays):
    """The checks the screen stands for, in their order; returns the arrays they leave."""
    bc._check_finite(arrays)
    out = bc._sorted_root_first(arrays)
    bc._check_physics(out)
    return out


def test_whatever_the_screen_passes_passes_every_check_unchanged():
    rng = np.random.default_rng(20261215)
    passed = refused = 0
    for _ in range(4000):
        arrays = _arrays(rng, int(rng.integers(2, 9)))
        radius = arrays["radius"]
        if bc._plain(arrays, radius[1:] - radius[:-1]):
            passed += 1
            out = _one_by_one({k: v.copy() for k, v in arrays.items()})
            assert all(np.array_equal(out[k], v) for k, v in arrays.items())
            assert all(np.isfinite(v).all() for v in arrays.values())
        else:
            refused += 1
    assert passed > 200 and refused > 200  # both sides of the screen were exercised


def test_a_screened_blade_and_one_checked_one_by_one_are_the_same():
    """Tip first (reordered by the checks one by one) or root first (screened): the same blade."""
    a = mykl.Blade.uniform(4.0, 10.0, 1e5, segments=7, units="si")
    b = mykl.Blade(radius=a.radius[::-1], mass=a.mass[::-1], ei_flat=a.ei_flat[::-1], units="si")
    for key in ("radius", "mass", "ei_flat", "ei_edge", "twist", "segment_lengths"):
        assert np.array_equal(getattr(a, key), getattr(b, key))


@pytest.mark.parametrize("where", [1, 3])
def test_a_nan_inside_is_refused_by_the_checks_one_by_one(where):
    mass = [0.0, 1.0, 1.0, 1.0, 1.0]
    mass[where] = np.nan
    with pytest.raises(InputError, match=rf"mass: value nan at position {where} is not a finite number"):
        mykl.Blade(radius=[0.0, 1.0, 2.0, 3.0, 4.0], mass=mass, ei_flat=[1.0] * 5)
