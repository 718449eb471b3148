"""Stiffness regions of a blade for frequency placement: segments whose EI and/or GJ one factor scales.

A `Region` is a contiguous range of segments, named by the stations they end at (the segment inboard of
station j, as the ``"ei"`` and ``"gj"`` sensitivities and the thesis layout), or by a radius interval (the
segments whose midpoints lie in it). Scaling the region's stiffness ``p_j`` by ``s`` moves a natural
frequency by (chain rule on `mykl.sensitivity`)

    d omega / d s = sum_{j in region} p_j^0 d omega / d p_j,

``p_j^0`` the blade's own stiffness (the tuned blade has ``s p_j^0``).

A `PitchLink` is the pitch link (the root torsional spring ``k_p``, `mykl.Blade.pitch_link_stiffness`) as
one more such design variable: its factor scales ``k_p``, and ``d omega / d s = k_p^0 d omega / d k_p``
(``"pitch_link_stiffness"`` of `mykl.sensitivity_torsion`). It acts in the torsion analyses only
(``axis="torsion"`` and flap-lag-torsion), and only on a blade with a finite link.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .blade import Blade
from .checks import as_pair, check_indices
from .errors import InputError

#: the stiffness fields each analysis sees
FIELDS = {"flatwise": ("ei_flat",), "edgewise": ("ei_edge",), "coupled": ("ei_flat", "ei_edge"),
          "flt": ("ei_flat", "ei_edge", "gj"), "torsion": ("gj",)}
#: the field a `PitchLink` scales, and the analyses in which it acts
LINK = "pitch_link_stiffness"
LINK_KINDS = ("flt", "torsion")


@dataclass(frozen=True)
class Region:
    """Segments whose stiffness ``fields`` one factor within ``bounds`` scales (see the module text).

    Parameters
    ----------
    stations : (int, int), optional
        First and last station (inclusive, root first, >= 1) whose inboard segments form the region.
    radius : (float, float), optional
        A radius interval (length units): the segments whose midpoints lie in it. Exactly one of
        ``stations`` and ``radius``.
    fields : tuple of str
        "ei_flat", "ei_edge" and/or "gj" (the stiffnesses the analysis sees; "gj" for ``axis="torsion"`` and
        a flap-lag-torsion ``axis="coupled"`` blade).
    bounds : (float, float)
        Lowest and highest factor, ``0 < low <= 1 <= high`` (1 is the blade as given).
    """

    stations: tuple[int, int] | None = None
    radius: tuple[float, float] | None = None
    fields: tuple[str, ...] = ("ei_flat",)
    bounds: tuple[float, float] = (0.5, 2.0)


@dataclass(frozen=True)
class PitchLink:
    """The pitch-link stiffness (`mykl.Blade.pitch_link_stiffness`, the root torsional spring) scaled by one
    factor within ``bounds``, as a `Region` scales its segments' stiffness (see the module text).

    Parameters
    ----------
    bounds : (float, float)
        Lowest and highest factor, ``0 < low <= 1 <= high`` (1 is the blade's own link); the tuned blade's
        link is ``factor * pitch_link_stiffness`` (force x length / rad). For ``axis="torsion"`` and the
        flap-lag-torsion ``axis="coupled"``, on a blade with a finite link.
    """

    bounds: tuple[float, float] = (0.5, 2.0)
    #: the stiffness field the factor scales (as `Region.fields`)
    fields: ClassVar[tuple[str, ...]] = (LINK,)


@dataclass(frozen=True)
class ResolvedRegion:
    """A checked region: its segments (station indices, root first), fields and factor bounds."""

    region: Region | PitchLink
    segments: np.ndarray  # empty for the pitch link
    fields: tuple[str, ...]
    low: float
    high: float


def _pair(where: str, value, last_station: int | None = None) -> tuple:
    """Two numbers (first, last) by `mykl.checks.as_pair` (text and booleans refused, not parsed), or, with
    ``last_station``, two integers (a float such as 1.5 is refused by `mykl.checks.check_indices`, not read as 1;
    the caller checks their order and range); an InputError naming ``stiffness`` and ``where``."""
    try:
        pair = as_pair(where, value, "numbers")
        if last_station is not None:
            if not all(isinstance(v, (int, np.integer)) for v in value):
                check_indices(where, list(value), 1, last_station, "a station index")
            pair = tuple(int(v) for v in value)
    except InputError as exc:
        raise InputError(str(exc), field="stiffness", value=value) from None
    return pair


def _segments(blade: Blade, region: Region, where: str) -> np.ndarray:
    n = blade.n_stations
    if (region.stations is None) == (region.radius is None):
        raise InputError(f"{where}: give exactly one of stations=(first, last) and radius=(r0, r1)",
                         field="stiffness", value=region)
    if region.stations is not None:
        j0, j1 = _pair(f"{where}.stations", region.stations, n - 1)
        if not 1 <= j0 <= j1 <= n - 1:
            raise InputError(f"{where}.stations: {region.stations} is outside the blade; give 1 <= first <= last <= "
                             f"{n - 1} (the segment inboard of each station)", field="stiffness", value=region.stations)
        return np.arange(j0, j1 + 1)
    r0, r1 = _pair(f"{where}.radius", region.radius)
    if not (math.isfinite(r0) and math.isfinite(r1) and r0 < r1):
        raise InputError(f"{where}.radius: give an interval r0 < r1 (length)", field="stiffness", value=region.radius)
    mid = 0.5 * (blade.radius[1:] + blade.radius[:-1])
    inside = np.flatnonzero((mid >= r0) & (mid <= r1)) + 1
    if inside.size == 0:
        raise InputError(f"{where}.radius: no segment midpoint lies in [{r0:g}, {r1:g}] (the blade runs from "
                         f"{blade.radius[0]:g} to {blade.radius[-1]:g}); widen or move the interval",
                         field="stiffness", value=region.radius)
    return inside


def _bounds(where: str, bounds) -> tuple[float, float]:
    low, high = _pair(f"{where}.bounds", bounds)
    if not (0 < low <= 1 <= high < math.inf):
        raise InputError(f"{where}.bounds: {bounds}; give finite factors 0 < low <= 1 <= high",
                         field="stiffness", value=bounds)
    return low, high


def _link(blade: Blade, link: PitchLink, kind: str, where: str) -> ResolvedRegion:
    """A checked `PitchLink`: an analysis in which the link acts, a finite link, bounds."""
    from .sections import finite_pitch_link

    if kind not in LINK_KINDS:
        raise InputError(f"{where}: the pitch link (pitch_link_stiffness) acts only in the torsion analyses; give "
                         "PitchLink with axis='torsion', or axis='coupled' on a blade with torsion properties",
                         field="stiffness", value=link)
    finite_pitch_link(blade, "a factor on an infinite stiffness changes nothing")
    low, high = _bounds(where, link.bounds)
    return ResolvedRegion(region=link, segments=np.zeros(0, dtype=int), fields=(LINK,), low=low, high=high)


def _region(blade: Blade, region, kind: str, where: str) -> ResolvedRegion:
    if isinstance(region, PitchLink):
        return _link(blade, region, kind, where)
    if not isinstance(region, Region):
        raise InputError(f"{where}: give mykl.Region(stations=(first, last) or radius=(r0, r1), fields=..., "
                         "bounds=(low, high)) or mykl.PitchLink(bounds=(low, high))", field="stiffness", value=region)
    segments = _segments(blade, region, where)
    if isinstance(region.fields, str):  # tuple("gj") would be its letters
        raise InputError(f"{where}.fields: {region.fields!r} is one name, not a tuple of them; give "
                         f"fields=({region.fields!r},)", field="stiffness", value=region.fields)
    if not isinstance(region.fields, (tuple, list)):
        raise InputError(f"{where}.fields: {region.fields!r} is not a tuple of field names; give e.g. "
                         f"fields=({FIELDS[kind][0]!r},)", field="stiffness", value=region.fields)
    fields = tuple(region.fields)
    if len(set(fields)) != len(fields):
        raise InputError(f"{where}.fields: {fields!r} names a field twice; give each once", field="stiffness",
                         value=fields)
    if not fields or any(f not in FIELDS[kind] for f in fields):
        raise InputError(f"{where}.fields: {fields!r}; this analysis sees {', '.join(map(repr, FIELDS[kind]))}",
                         field="stiffness", value=fields)
    low, high = _bounds(where, region.bounds)
    return ResolvedRegion(region=region, segments=segments, fields=fields, low=low, high=high)


def resolve_regions(blade: Blade, regions, kind: str) -> tuple[ResolvedRegion, ...]:
    """Check ``regions`` (a Region or PitchLink, or a sequence of them) for ``blade`` under an analysis ``kind``
    (`FIELDS`)."""
    out: list[ResolvedRegion] = []
    items = list(regions) if isinstance(regions, (list, tuple)) else [regions]
    taken: dict[str, set[int]] = {}
    for k, region in enumerate(items):
        where = f"stiffness[{k}]"
        reg = _region(blade, region, kind, where)
        if isinstance(region, PitchLink) and any(isinstance(r.region, PitchLink) for r in out):
            raise InputError(f"{where}: a second PitchLink; the blade has one pitch link, give it one factor",
                             field="stiffness", value=region)
        for f in reg.fields:
            if taken.setdefault(f, set()) & set(reg.segments.tolist()):
                raise InputError(f"{where}: overlaps another region in {f}; give each segment one factor",
                                 field="stiffness", value=region)
            taken[f] |= set(reg.segments.tolist())
        out.append(reg)
    return tuple(out)


def scaled(blade: Blade, regions: tuple[ResolvedRegion, ...], factors: np.ndarray
           ) -> dict[str, np.ndarray | float]:
    """The stiffness arrays of ``blade`` with each region's fields scaled by its factor, and the pitch link's
    stiffness scaled by its own (changes for replace)."""
    changes: dict[str, np.ndarray | float] = {}
    for reg, s in zip(regions, factors):
        if isinstance(reg.region, PitchLink):
            changes[LINK] = float(blade.pitch_link_stiffness * s)
            continue
        for f in reg.fields:
            values = changes.setdefault(f, np.array(getattr(blade, f), dtype=float))
            values[reg.segments] *= s
    return changes


def factor_gradient(blade: Blade, regions: tuple[ResolvedRegion, ...], sensitivities: dict[str, np.ndarray]
                    ) -> np.ndarray:
    """d omega / d s of every mode and region, (modes, regions), from ``sensitivities[field]`` (modes, stations)
    of the tuned blade: ``sum_j p_j^0 d omega / d p_j`` over the region's segments and fields (the pitch link:
    ``k_p^0 d omega / d k_p``, its sensitivity (modes,))."""
    cols = []
    for reg in regions:
        if isinstance(reg.region, PitchLink):
            cols.append(sensitivities[LINK] * blade.pitch_link_stiffness)
            continue
        cols.append(sum(sensitivities[f][:, reg.segments] @ np.asarray(getattr(blade, f), dtype=float)[reg.segments]
                        for f in reg.fields))
    return np.stack(cols, axis=1)
