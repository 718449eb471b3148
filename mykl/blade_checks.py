"""The checks of a `mykl.Blade`'s fields, run once when the blade is made (`Blade.__post_init__`).

A `Blade` is frozen and its arrays read-only, so everything downstream (`mykl.solve`, the transfer
chain, the assembled problem) relies on these checks and does not repeat them. The accepted ranges
are those of `mykl.checks.LIMITS`; every refusal is an `InputError` naming the field and the fix.

The station arrays of a well-formed blade (given root first, every value inside its range, the
usual case: `Blade.uniform`, files, `Blade.replace`) pass one screen of a few whole-array reductions
(`checked_stations`); any doubt runs the checks one by one, in their order, which word the message.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from .checks import LIMITS, check_magnitudes, check_range, check_segment_magnitudes, did_you_mean
from .errors import InputError, shown
from .sections import SECTION_FIELDS

ROOTS = ("hinged", "hingeless")


def check_root(root: str) -> str:
    if not isinstance(root, str) or root not in ROOTS:
        raise InputError(f"root: unknown root type {shown(root)}; use 'hinged' (articulated) or 'hingeless' "
                         f"(cantilever){did_you_mean(root, ROOTS)}", field="root", value=root)
    return root


def check_text(key: str, value: Any) -> str:
    """A name or source: text (no lone surrogates, which no file can hold), at most LIMITS["name"] characters."""
    if not isinstance(value, str):
        raise InputError(f"{key}: {shown(value)[:60]} is not text; give a string", field=key, value=value)
    if len(value) > LIMITS["name"].high:
        raise InputError(f"{key}: {len(value)} characters; at most {LIMITS['name'].high:g} (mykl.checks.LIMITS)",
                         field=key, value=value)
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise InputError(f"{key}: {shown(value)[:60]} holds a lone surrogate character, which cannot be saved as "
                         "UTF-8; remove it", field=key, value=value) from None
    return value


def _first(bad: np.ndarray) -> int:
    return int(np.flatnonzero(bad)[0])


def _check_finite(arrays: dict[str, np.ndarray]) -> None:
    for key, arr in arrays.items():
        bad = ~np.isfinite(arr)
        if bad.any():
            raise InputError(f"{key}: value {arr[bad][0]} at position {_first(bad)} is not a finite number",
                             field=key, value=arr[bad][0])


def check_sizes(arrays: dict[str, np.ndarray]) -> None:
    n = arrays["radius"].size
    if n < 2:
        raise InputError(f"radius: a blade needs at least 2 stations (a root and a tip), got {n}", field="radius",
                         value=n)
    if n > LIMITS["stations"].high:
        raise InputError(f"radius: {n} stations; a blade has at most {LIMITS['stations'].high:g} stations "
                         "(mykl.checks.LIMITS['stations'])", field="radius", value=n)
    for key, arr in arrays.items():
        if arr.size != n:
            raise InputError(
                f"{key}: has {arr.size} values but radius has {n} stations; give one value per station"
                + (" (the thesis layout: the value at a station is the stiffness of the segment inboard of it)"
                   if key.startswith("ei") else ""), field=key, value=arr.size)


def _sorted_root_first(arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The arrays reordered root first (if given tip first); radii strictly increasing and in range."""
    steps = np.diff(arrays["radius"])
    if np.all(steps < 0):
        arrays = {k: v[::-1].copy() for k, v in arrays.items()}
        steps = np.diff(arrays["radius"])
    radius = arrays["radius"]
    if not np.all(steps > 0):
        j = _first(steps <= 0) if np.any(steps > 0) else 0
        kind = "repeated" if np.any(steps == 0) else "not sorted"
        raise InputError(
            f"radius: station radii are {kind} (e.g. {radius[j]:g} then {radius[j + 1]:g}); list them "
            "strictly increasing (root to tip) or strictly decreasing (tip to root), each station once",
            field="radius", value=radius[j + 1])
    if radius[0] < 0:
        raise InputError(f"radius: the innermost station is at {radius[0]:g} < 0; radii are measured from "
                         "the axis of rotation and must be >= 0", field="radius", value=radius[0])
    length = radius[-1] - radius[0]
    if length < LIMITS["length"].low:
        raise InputError(f"radius: the blade is {length:g} long (tip radius minus root radius), shorter than "
                         f"{LIMITS['length'].low:g} length units (mykl.checks.LIMITS)", field="radius", value=length)
    lim = LIMITS["radius"]
    if radius[-1] > lim.high:
        raise InputError(f"radius: the tip radius {radius[-1]:g} is outside the accepted range {lim.low:g} to "
                         f"{lim.high:g} {lim.unit} (mykl.checks.LIMITS)", field="radius", value=radius[-1])
    short = steps < LIMITS["segment"].low * radius[-1]
    if short.any():
        j = _first(short)
        raise InputError(f"radius: the segment from {radius[j]:.17g} to {radius[j + 1]:.17g} is shorter than "
                         f"{LIMITS['segment'].low:g} of the tip radius (mykl.checks.LIMITS['segment']), below the "
                         "rounding of the radii; merge the two stations", field="radius", value=radius[j + 1])
    return arrays


def _check_physics(arrays: dict[str, np.ndarray]) -> None:
    """Masses >= 0 and some outboard, stiffnesses > 0 inboard of every station, twist angles in range."""
    radius, mass = arrays["radius"], arrays["mass"]
    if np.any(mass < 0):
        raise InputError(f"mass: station at radius {radius[np.argmin(mass)]:g} has a negative mass {mass.min():g}; "
                         "masses must be >= 0", field="mass", value=mass.min())
    if not np.any(mass[1:] > 0):
        raise InputError("mass: every station outboard of the root has zero mass, so the blade has no modes; "
                         "give the stations their masses", field="mass")
    check_magnitudes("mass", mass, radius, "mass", zero_ok=True)
    for key in ("ei_flat", "ei_edge"):
        seg = arrays[key][1:]
        if np.any(seg <= 0):
            j = int(np.argmin(seg)) + 1
            raise InputError(f"{key}: the segment inboard of the station at radius {radius[j]:g} has stiffness "
                             f"{seg.min():g}; bending stiffness must be > 0", field=key, value=seg.min())
        if arrays[key][0] < 0:
            raise InputError(f"{key}: the root station's value {arrays[key][0]:g} is negative "
                             "(it is unused, but must be >= 0)", field=key, value=arrays[key][0])
        check_segment_magnitudes(key, arrays[key], radius, "ei")
    check_magnitudes("twist", arrays["twist"], radius, "twist", zero_ok=True)


def check_hinge(hinge_offset: Any, root: str, radius: np.ndarray) -> float | None:
    """The hinge offset as a float (None if not given), or an InputError: a hinged blade's innermost station."""
    if hinge_offset is None:
        return None
    if root != "hinged":
        raise InputError("hinge_offset: given for a hingeless blade; a hingeless blade is clamped at its "
                         "innermost station and has no hinge", field="hinge_offset", value=hinge_offset)
    e = check_range("hinge_offset", hinge_offset, "radius", "a radius")
    if abs(e - radius[0]) > 1e-9 * max(1.0, abs(radius[-1])):
        raise InputError(
            f"hinge_offset: no station at the hinge radius {e:g} (the innermost station is at {radius[0]:g}); "
            "the hinge is the innermost station, so add a station at the hinge radius or correct hinge_offset",
            field="hinge_offset", value=hinge_offset)
    return e



def checked_stations(arrays: dict[str, np.ndarray]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The station arrays (same sizes, `check_sizes`) checked and root first, and the segment lengths.

    Finite values (`_check_finite`), radii strictly monotonic and in range, reordered root first
    if given tip first (`_sorted_root_first`), masses and bending stiffnesses in range
    (`_check_physics`); the optional section arrays are left to `mykl.sections.check_sections`
    (but for their finiteness). Returns the arrays and ``radius[1:] - radius[:-1]`` (root first).
    """
    radius = arrays["radius"]
    steps = radius[1:] - radius[:-1]
    if _plain(arrays, steps):
        return arrays, steps
    _check_finite(arrays)
    arrays = _sorted_root_first(arrays)
    _check_physics(arrays)
    radius = arrays["radius"]
    return arrays, radius[1:] - radius[:-1]


#: the screened station arrays and their `LIMITS` (the root station's value may also be 0); the
#: section arrays given are screened for finiteness only (their rules are `mykl.sections.check_sections`')
_SCREENED = (("mass", "mass"), ("ei_flat", "ei"), ("ei_edge", "ei"), ("twist", "twist"))
_FLOATS = (-sys.float_info.max, sys.float_info.max)
_SCREENED_KEYS = [key for key, _ in _SCREENED]
_RANGES = [(LIMITS[limit].low, LIMITS[limit].high) for _, limit in _SCREENED]
_SEGMENT_LOW, _LENGTH_LOW, _RADIUS_HIGH = LIMITS["segment"].low, LIMITS["length"].low, LIMITS["radius"].high


def _plain(arrays: dict[str, np.ndarray], steps: np.ndarray) -> bool:
    """True only when `_check_finite`, `_sorted_root_first` and `_check_physics` certainly pass and
    leave the arrays as they are: radii increasing with no segment below ``LIMITS["segment"]``, the
    blade's length and tip radius in range; every value outboard of the root inside its `LIMITS`
    range (so masses > 0 and stiffnesses > 0 there), the root station's inside it or 0; every section
    value finite. A NaN fails every comparison (``min`` and ``max`` propagate it), an infinity every
    range: both go to the checks one by one.
    """
    radius = arrays["radius"]
    r0, r1 = float(radius[0]), float(radius[-1])
    if not (float(np.minimum.reduce(steps)) >= _SEGMENT_LOW * r1 and r0 >= 0.0 and r1 - r0 >= _LENGTH_LOW
            and r1 <= _RADIUS_HIGH):
        return False
    sections = [key for key in SECTION_FIELDS if key in arrays]
    table = np.array([arrays[key] for key in _SCREENED_KEYS] + [arrays[key] for key in sections])  # (fields, stations)
    body = table[:, 1:]
    for (low, high), lo, hi, root in zip(_RANGES + [_FLOATS] * len(sections), np.minimum.reduce(body, axis=1).tolist(),
                                         np.maximum.reduce(body, axis=1).tolist(), table[:, 0].tolist()):
        if not (low <= lo and hi <= high and (root == 0.0 or low <= root <= high)):
            return False
    return True
