"""A blade's mass and stiffness redistributed onto a finer or coarser set of stations.

The lumped blade (thesis Chapter II.B: point masses at stations, massless segments between them)
is read as a continuous blade:

* **mass**: each station's mass divided by its tributary length (half the segment on each side;
  the root and tip stations the half segment outboard or inboard of them) is the density *at the
  station*, and the density is linear between stations; an optional concentrated ``tip_mass``
  stays a point mass at the tip;
* **bending stiffness**: ``ei_flat[j]`` (the segment inboard of station ``j``, the thesis layout of
  `mykl.blade`) is the stiffness at that segment's midpoint, linear between midpoints (likewise every
  per-segment field: ``ei_edge``, ``gj``, ``tension_radius``);
* **twist**: linear between stations.

`resample` puts ``segments + 1`` equally spaced stations from the root (hinge or clamp) station to
the tip and lumps that blade onto them: each new station gets the integral of the density over its
tributary interval (exactly, the density being piecewise linear), scaled so that the total mass is
conserved to rounding (likewise each section inertia); a new segment's stiffness is the stiffness at
its midpoint. The root centrifugal force ``Omega^2 sum m r`` (thesis Eq. 24) and the natural
frequencies then converge, as the segments shrink, at the lumped model's second order (a uniform
blade is reproduced exactly).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .checks import check_count, check_finite
from .errors import InputError, shown

if TYPE_CHECKING:
    from .blade import Blade

__all__ = ["resample", "tributary_edges"]


def tributary_edges(radius: np.ndarray) -> np.ndarray:
    """Edges of the stations' tributary intervals: root, segment midpoints, tip (length n + 1)."""
    r = np.asarray(radius, dtype=float)
    return np.concatenate([r[:1], 0.5 * (r[:-1] + r[1:]), r[-1:]])


def _densities(values: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Station totals (masses, inertias) divided by their tributary lengths: densities at the stations."""
    length = np.diff(tributary_edges(radius))
    return np.divide(values, length, out=np.zeros_like(values, dtype=float), where=length > 0)


def _integral(density: np.ndarray, radius: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``int_{r_0}^{x} mu dr`` of the density linear between the stations, for each ``x``."""
    l = np.diff(radius)
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (density[:-1] + density[1:]) * l)])
    j = np.clip(np.searchsorted(radius, x, side="right") - 1, 0, l.size - 1)
    t = x - radius[j]
    return cumulative[j] + density[j] * t + (density[j + 1] - density[j]) * t**2 / (2.0 * l[j])


def _redistribute(values: np.ndarray, old_r: np.ndarray, new_r: np.ndarray) -> np.ndarray:
    """Station totals read as a density linear between stations, lumped onto the new stations' tributaries.

    The density is scaled so that the new totals add up to the old ones exactly.
    """
    total = float(np.sum(values))
    if total == 0.0:
        return np.zeros(new_r.size)
    at = _integral(_densities(values, old_r), old_r, tributary_edges(new_r))
    return np.diff(at) * (total / at[-1])


def _segment_values(values: np.ndarray, old_r: np.ndarray, new_r: np.ndarray) -> np.ndarray:
    """Per-segment values (thesis layout: index j = segment inboard of station j) at the new segments' midpoints.

    The old values are taken at their segments' midpoints and interpolated linearly (constant beyond the
    first and last midpoints); the root station's own value is kept.
    """
    out = np.empty(new_r.size)
    out[1:] = np.interp(0.5 * (new_r[:-1] + new_r[1:]), 0.5 * (old_r[:-1] + old_r[1:]), values[1:])
    out[0] = values[0]
    return out


def resample(blade: Blade, segments: int, tip_mass: float = 0.0) -> Blade:
    """``blade`` on ``segments`` equal segments from its root station to its tip (a new `Blade`).

    Parameters
    ----------
    blade : Blade
        The blade to resample (unchanged).
    segments : int
        Number of segments of the new blade (``segments + 1`` stations, at least 2 segments).
    tip_mass : float
        Part of the tip station's mass (blade mass units) that is a concentrated tip mass: it stays
        at the tip instead of being spread over the last half segment. 0 (default) to the tip
        station's whole mass.

    Returns
    -------
    Blade
        Same root kind, root and tip radii, units, hardware and name (with the segment count
        appended); total mass exact, root centrifugal force and frequencies to O(h^2).
    """
    segments = check_count("segments", segments, what="a number of equal segments of the new blade", low=2)
    tip_mass = check_finite("tip_mass", tip_mass)
    if not (0.0 <= tip_mass <= float(blade.mass[-1])):
        raise InputError(f"tip_mass: {shown(tip_mass)} is not between 0 and the tip station's mass "
                         f"{shown(float(blade.mass[-1]))}", field="tip_mass", value=tip_mass)
    old_r = blade.radius
    new_r = np.linspace(old_r[0], old_r[-1], int(segments) + 1)
    spread = blade.mass.astype(float).copy()
    spread[-1] -= tip_mass
    mass = _redistribute(spread, old_r, new_r)
    mass[-1] += tip_mass
    changes = {"radius": new_r, "mass": mass, "ei_flat": _segment_values(blade.ei_flat, old_r, new_r),
               "ei_edge": _segment_values(blade.ei_edge, old_r, new_r),
               "twist": np.interp(new_r, old_r, np.broadcast_to(blade.twist, old_r.shape)),
               "name": f"{blade.name} ({segments} segments)" if blade.name else f"{segments} segments"}
    for key, kind in (("gj", "segment"), ("flap_inertia", "mass"), ("lag_inertia", "mass"), ("cg_offset", "linear"),
                      ("tension_radius", "segment")):
        values = getattr(blade, key, None)
        if values is None:
            continue
        values = np.asarray(values, dtype=float)
        changes[key] = (_segment_values(values, old_r, new_r) if kind == "segment"
                        else _redistribute(values, old_r, new_r) if kind == "mass" else np.interp(new_r, old_r, values))
    return blade.replace(**changes)
