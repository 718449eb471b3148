"""Optional section properties of a blade station: torsion, inertias, offsets, pitch link.

The rules for the fields ``gj``, ``flap_inertia``, ``lag_inertia``, ``cg_offset``, ``tension_radius``
and ``pitch_link_stiffness`` of `mykl.Blade` (see `mykl.blade` for their layout and units), and
the combination of a concentrated tip mass with the tip station.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .checks import as_number, check_finite, check_magnitudes, check_segment_magnitudes
from .errors import BladeError, InputError, shown

#: optional per-station section fields (torsion and offsets), None when not given
SECTION_FIELDS = ("gj", "flap_inertia", "lag_inertia", "cg_offset", "tension_radius")


def given_sections(blade: Any) -> tuple[str, ...]:
    """The section fields that ``blade`` (a Blade, or anything with those attributes) was given."""
    return tuple(key for key in SECTION_FIELDS if getattr(blade, key) is not None)


def check_sections(arrays: dict[str, np.ndarray], radius: np.ndarray) -> None:
    """Validate the optional torsion/offset station arrays (already reordered root first)."""
    if "gj" in arrays:
        seg = arrays["gj"][1:]
        if np.any(seg <= 0):
            j = int(np.argmin(seg)) + 1
            raise BladeError(f"gj: the segment inboard of the station at radius {radius[j]:g} has torsional "
                             f"stiffness {shown(seg.min())}; GJ must be > 0 (leave gj out for a blade rigid in "
                             "torsion)",
                             field="gj", value=float(seg.min()))
        if arrays["gj"][0] < 0:
            raise BladeError(f"gj: the root station's value {shown(arrays['gj'][0])} is negative "
                             "(it is unused, but must be >= 0)", field="gj", value=float(arrays["gj"][0]))
        check_segment_magnitudes("gj", arrays["gj"], radius, "gj")
    if "tension_radius" in arrays and np.any(arrays["tension_radius"] < 0):
        j = int(np.argmin(arrays["tension_radius"]))
        raise BladeError(f"tension_radius: station at radius {radius[j]:g} has a negative radius of gyration "
                         f"{shown(arrays['tension_radius'][j])}; k_A is a length >= 0 (0: no trapeze effect)",
                         field="tension_radius", value=float(arrays["tension_radius"][j]))
    for key in ("flap_inertia", "lag_inertia"):
        if key in arrays and np.any(arrays[key] < 0):
            j = int(np.argmin(arrays[key]))
            raise BladeError(f"{key}: station at radius {radius[j]:g} has a negative mass moment of inertia "
                             f"{shown(arrays[key][j])}; inertias must be >= 0", field=key, value=float(arrays[key][j]))
        if key in arrays:
            check_magnitudes(key, arrays[key], radius, "inertia", zero_ok=True)
    for key in ("cg_offset", "tension_radius"):
        if key in arrays:
            check_offset(key, arrays[key], radius)


def check_offset(key: str, values: Any, radius: np.ndarray, tip_mass: bool = False) -> None:
    """Chordwise offsets and radii of gyration of the sections (``cg_offset``, ``tension_radius``; a tip mass's
    offset with ``tip_mass``) at most the blade's length in size, or an InputError naming ``key``: a section is a
    fraction of the blade's length across, so a larger value is a slip of units or of a digit (and ``m e^2`` of a
    huge one overflows)."""
    values = np.atleast_1d(values)
    length = float(radius[-1] - radius[0])
    bad = np.abs(values) > length
    if bad.any():
        j = int(np.flatnonzero(bad)[0])
        where = "the tip mass" if tip_mass else f"the station at radius {radius[j]:g}"
        raise BladeError(f"{key}: {shown(float(values[j]))} at {where} is larger than the blade's length {length:g} "
                         "(tip radius minus root radius); a section offset or radius of gyration is a fraction of "
                         "the chord: check its units", field=key, value=float(values[j]))


def pitch_link(value: Any) -> float:
    """The pitch-link stiffness as a float > 0 (``inf``: clamped in pitch)."""
    try:
        v = as_number("pitch_link_stiffness", value, "a stiffness")
    except InputError:
        v = math.nan
    if not v > 0:
        raise BladeError(f"pitch_link_stiffness: {shown(value)} is not a stiffness; give a moment per radian > 0 "
                         "(inf: clamped in pitch; a pitch link of zero stiffness leaves the blade free to feather)",
                         field="pitch_link_stiffness", value=value)
    return v


def finite_pitch_link(blade: Any, why: str) -> float:
    """The blade's pitch-link stiffness, refused when the root is clamped in pitch (``inf``); ``why`` says what
    an infinite stiffness does not allow."""
    k_p = float(blade.pitch_link_stiffness)
    if not np.isfinite(k_p):
        raise BladeError(f"pitch_link_stiffness: the blade is clamped in pitch (inf): {why}; give the blade a finite "
                         "pitch_link_stiffness (moment per radian), e.g. blade.replace(pitch_link_stiffness=...)",
                         field="pitch_link_stiffness", value=k_p)
    return k_p


def tip_mass_changes(blade: Any, mass: float, cg_offset: float, flap_inertia: float,
                     lag_inertia: float) -> dict[str, np.ndarray]:
    """The changed station arrays of ``blade`` with a tip mass added (see `mykl.Blade.with_tip_mass`)."""
    values = {}
    for key, value in (("mass", mass), ("flap_inertia", flap_inertia), ("lag_inertia", lag_inertia)):
        v = check_finite(key, value)
        if v < 0:
            raise BladeError(f"{key}: the tip mass's {key} {shown(value)} is negative; give a value >= 0",
                             field=key, value=value)
        values[key] = v
    e_t = check_finite("cg_offset", cg_offset)
    check_offset("cg_offset", e_t, blade.radius, tip_mass=True)
    m_t = values["mass"]
    m = blade.mass.copy()
    e = blade.section("cg_offset").copy()
    i_f = blade.section("flap_inertia").copy()
    i_l = blade.section("lag_inertia").copy()
    total = m[-1] + m_t
    e[-1] = (m[-1] * e[-1] + m_t * e_t) / total if total > 0 else 0.0
    m[-1] = total
    i_f[-1] += values["flap_inertia"]
    i_l[-1] += values["lag_inertia"] + m_t * e_t**2
    changes: dict[str, Any] = {"mass": m}
    if m_t * e_t != 0 or blade.cg_offset is not None:
        changes["cg_offset"] = e
    if values["flap_inertia"] != 0 or blade.flap_inertia is not None:
        changes["flap_inertia"] = i_f
    if values["lag_inertia"] + m_t * e_t**2 != 0 or blade.lag_inertia is not None:
        changes["lag_inertia"] = i_l
    return changes
