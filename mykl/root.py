"""Root hardware: hinge springs, the lag damper, and a lag hinge outboard of the flap hinge.

The thesis's blades are either ideally hinged (articulated, moment-free root) or clamped
(hingeless). Real roots sit between the two:

* ``flap_spring``, ``lag_spring`` (moment per radian, force*length/rad): a rotational spring
  at the root hinge, flatwise and edgewise. The root condition becomes ``Z = 0`` and
  ``M = K theta`` (``M = EI Z''`` is the bending moment at the root station, ``theta`` the
  slope there; the sign is that of a clamp: K -> infinity gives ``theta = 0``). A spring of 0
  is the ideal hinge, an infinite spring (``math.inf`` is accepted) the clamp on the same
  stations. A hinged root with a spring is the elastic root of a bearingless or
  soft-inplane hingeless design; it is allowed at radius 0 (no offset) too.
* ``lag_damper`` (moment per rad/s, force*length*s/rad): a viscous damper across the lag
  hinge, ``M = (K + i w C) theta`` for the harmonic motion ``exp(i w t)``. It only acts in
  the damped analyses (`mykl.damped`, `mykl.respond`, `mykl.ground_resonance`); the
  undamped natural frequencies of `mykl.solve` ignore it.
* ``lag_hinge_offset`` (length): the radius of the lag hinge when it lies outboard of the
  flap hinge (as on most articulated rotors). It must be a station. In-plane, the stations
  inboard of it belong to the hub (they do not lag); flatwise the blade flaps about the
  innermost station, as before.

Defaults are today's behaviour: no spring (``None``: a hinged root is moment-free, a
hingeless one clamped), no damper (0), the lag hinge at the innermost station (``None``).
For a hingeless blade a spring makes the root elastic (``M = K theta`` instead of the clamp).

Rigid blade with a spring (single degree of freedom about the hinge at ``e``, first and
second mass moments ``S``, ``I`` about it):

* flap: ``I beta'' + (K + Omega^2 (I + e S)) beta = 0``, so ``nu^2 = 1 + e S / I + K / (I Omega^2)``
* lag: ``I zeta'' + C zeta' + (K + Omega^2 e S) zeta = 0``, so ``nu^2 = e S / I + K / (I Omega^2)``
  (thesis Eqs. 1-8 with the spring added; the flap has the centrifugal ``1``, the lag has not).

With the sections' rotary inertia (`mykl.rotary`) every section turns with the blade, so the
moment of inertia is ``I + I_rot`` with ``I_rot = sum I_flap`` flap, ``sum I_lag`` lag
(`rigid_inertia`), and the flap stiffness loses ``Omega^2 I_rot`` (the turned sections' centrifugal
softening, ``K_FF`` of `mykl.rotary`; the lag rotation has none):
``(I + I_rot) beta'' + (K + Omega^2 (I + e S - I_rot)) beta = 0`` and
``(I + I_rot) zeta'' + C zeta' + (K + Omega^2 e S) zeta = 0``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .checks import BENDING_AXES, check_choice, check_finite, check_nonnegative, check_rpm, rpm_to_rad_s
from .errors import InputError, shown

#: the spring field of each uncoupled axis
SPRING_FIELD = {"flatwise": "flap_spring", "edgewise": "lag_spring"}


def _nonnegative(name: str, value: Any, allow_inf: bool) -> float:
    """A number >= 0 (``math.inf`` too when ``allow_inf``), or an InputError naming ``name``."""
    if allow_inf and isinstance(value, (int, float, np.floating)) and not isinstance(value, bool) \
            and value == math.inf:
        return math.inf
    if not allow_inf:
        return check_nonnegative(name, value)
    v = check_finite(name, value)
    if v < 0:
        raise InputError(f"{name}: {shown(value)} must be a number >= 0 (math.inf for a rigid clamp)", field=name,
                         value=value)
    return v


def check_hardware(root: str, radius: np.ndarray, flap_spring: Any, lag_spring: Any, lag_damper: Any,
                   lag_hinge_offset: Any) -> dict[str, Any]:
    """Validated root hardware of a blade (called by `Blade`'s validation); InputError names the field.

    Returns the values to store: springs as float or None, the damper as float, the lag hinge
    radius as float or None.
    """
    out: dict[str, Any] = {}
    for name, value in (("flap_spring", flap_spring), ("lag_spring", lag_spring)):
        out[name] = None if value is None else _nonnegative(name, value, allow_inf=True)
    out["lag_damper"] = _nonnegative("lag_damper", 0.0 if lag_damper is None else lag_damper, allow_inf=False)
    clamped_lag = root == "hingeless" and (out["lag_spring"] is None or math.isinf(out["lag_spring"]))
    if out["lag_damper"] > 0 and (clamped_lag or out["lag_spring"] == math.inf):
        raise InputError("lag_damper: the root is clamped in-plane, so a damper across it does nothing; give a "
                         "finite lag_spring (an elastic root) or a hinged root", field="lag_damper",
                         value=lag_damper)
    out["lag_hinge_offset"] = None
    if lag_hinge_offset is not None:
        e = _nonnegative("lag_hinge_offset", lag_hinge_offset, allow_inf=False)
        if root != "hinged":
            raise InputError("lag_hinge_offset: given for a hingeless blade, which has no lag hinge; use "
                             "root='hinged' or leave it out", field="lag_hinge_offset", value=lag_hinge_offset)
        tol = 1e-9 * max(1.0, abs(float(radius[-1])))
        hits = np.flatnonzero(np.abs(radius - e) <= tol)
        if hits.size == 0:
            raise InputError(f"lag_hinge_offset: no station at the lag hinge radius {e:g}; the lag hinge must be a "
                             "station (add one at that radius or correct lag_hinge_offset)",
                             field="lag_hinge_offset", value=lag_hinge_offset)
        if hits[0] >= radius.size - 1:
            raise InputError(f"lag_hinge_offset: {e:g} is the tip station; the lag hinge must lie inboard of the "
                             "tip", field="lag_hinge_offset", value=lag_hinge_offset)
        out["lag_hinge_offset"] = float(radius[hits[0]])
    return out


def root_spring(blade: Any, axis: str) -> float:
    """The root's rotational stiffness for ``axis`` ("flatwise" or "edgewise"): 0 (ideal hinge) .. inf (clamp).

    A hinged root without a spring is 0, a hingeless root without a spring infinite.
    """
    check_choice("axis", axis, tuple(SPRING_FIELD))
    k = getattr(blade, SPRING_FIELD[axis], None)
    if k is None:
        return 0.0 if blade.root == "hinged" else math.inf
    return float(k)


def root_damper(blade: Any, axis: str) -> float:
    """Viscous damping across the root hinge for ``axis`` (moment per rad/s): the lag damper edgewise."""
    check_choice("axis", axis, tuple(SPRING_FIELD))
    return float(getattr(blade, "lag_damper", 0.0) or 0.0) if axis == "edgewise" else 0.0


def root_station(blade: Any, axis: str) -> int:
    """Index (root first) of the station where ``axis`` is hinged: the lag hinge edgewise, else 0."""
    check_choice("axis", axis, BENDING_AXES)
    e = getattr(blade, "lag_hinge_offset", None)
    if axis == "flatwise" or e is None:
        return 0
    return int(np.flatnonzero(np.abs(blade.radius - e) <= 1e-9 * max(1.0, abs(blade.tip_radius)))[0])


def outboard_part(blade: Any, axis: str) -> Any:
    """The blade as the ``axis`` analysis sees it: the stations from its hinge outboard.

    In-plane, stations inboard of an outboard lag hinge move with the hub; they carry no lag
    motion and do not load the outboard segments (the tension of a segment is that of the
    masses outboard of it), so the edgewise problem is that of the blade cut at the lag hinge.
    """
    j = root_station(blade, axis)
    if j == 0:
        return blade
    from .sections import given_sections

    per_station = ("radius", "mass", "ei_flat", "ei_edge", "twist", *given_sections(blade))
    return blade.replace(**{k: getattr(blade, k)[j:] for k in per_station}, hinge_offset=None,
                         lag_hinge_offset=None)


def require_plain_root(blade: Any, analysis: str) -> None:
    """InputError unless the root is an ideal hinge or a clamp (for analyses without root hardware)."""
    for name in ("flap_spring", "lag_spring"):
        k = getattr(blade, name, None)
        if k is not None and k != 0.0 and not (math.isinf(k) and blade.root == "hingeless"):
            raise InputError(f"{name}: {analysis} models only an ideal hinge or a clamp; use mykl.solve for a "
                             "root spring (or drop the spring)", field=name, value=k)
    e = getattr(blade, "lag_hinge_offset", None)
    if e is not None and e != blade.radius[0]:
        raise InputError(f"lag_hinge_offset: {analysis} models the lag hinge at the innermost station only; use "
                         "mykl.solve for an outboard lag hinge", field="lag_hinge_offset", value=e)


def root_condition(spring: complex | np.ndarray) -> np.ndarray:
    """Rows ``B`` of the root condition on the state ``[S, M, theta, Z]``: ``B @ X = 0``.

    Two rows: ``Z = 0`` and ``M - K theta = 0``, written as ``(M - K theta) / (1 + |K|)`` so that
    ``K = inf`` is the clamp ``theta = 0`` exactly and ``K = 0`` the hinge ``M = 0``. ``K`` may be
    complex (the spring and damper ``K + i w C`` of a harmonic analysis), and an array (one ``K`` per
    frequency): the rows are then (..., 2, 4).
    """
    k = np.asarray(spring)
    B = np.zeros(k.shape + (2, 4), dtype=complex if np.iscomplexobj(k) else float)
    B[..., 0, 3] = 1.0
    size = 1.0 + np.abs(k)
    np.divide(1.0, size, out=B[..., 1, 1])  # 0 where clamped (1 / inf)
    B[..., 1, 2] = 1.0  # the clamp's row; elsewhere -K / (1 + |K|), not computed where clamped (no inf / inf)
    np.divide(-k, size, out=B[..., 1, 2], where=~np.isinf(k))
    return B


# --------------------------------------------------------------- rigid blade
def hinge_moments(blade: Any, axis: str = "flatwise") -> tuple[float, float, float]:
    """(e, S, I): hinge radius, first and second mass moments about the ``axis`` hinge."""
    j = root_station(blade, axis)
    e = float(blade.radius[j])
    arm = blade.radius[j:] - e
    return e, float(np.sum(blade.mass[j:] * arm)), float(np.sum(blade.mass[j:] * arm**2))


def rigid_inertia(blade: Any, axis: str = "flatwise") -> tuple[float, float]:
    """(I, I_rot): the rigid blade's moment of inertia about the ``axis`` hinge and its sections' part.

    A rigid blade turning by ``q`` about the hinge turns every section by ``q`` too, so its inertia is
    the station masses' ``sum m (r - e)^2`` (`hinge_moments`) plus the sections' rotary inertia
    ``I_rot = sum I_flap`` flatwise, ``sum I_lag`` edgewise (`mykl.rotary`; 0 without the fields).
    """
    j = root_station(blade, axis)
    _, _, i = hinge_moments(blade, axis)
    own = blade.section("flap_inertia" if axis == "flatwise" else "lag_inertia")[j:]
    return i + float(np.sum(own)), float(np.sum(own))


def rigid_per_rev_squared(blade: Any, rpm: float, axis: str = "flatwise") -> float:
    """``nu^2`` of the rigid blade on its root spring: ``1 + e S/I + K/(I Omega^2)`` flap, without the 1 lag.

    ``rpm`` must be > 0 (per rev is undefined at rest; use `rigid_frequency`).
    """
    om = rpm_to_rad_s(check_rpm(rpm))
    if om == 0:
        raise InputError("rpm: per-rev frequencies need a rotating blade (rpm > 0); use rigid_frequency",
                         field="rpm", value=rpm)
    return rigid_frequency(blade, rpm, axis) ** 2 / om**2


def rigid_frequency(blade: Any, rpm: float, axis: str = "flatwise") -> float:
    """Undamped natural frequency (rad/s) of the rigid blade on its root spring (see the module docstring)."""
    om = rpm_to_rad_s(check_rpm(rpm))
    e, s, i_mass = hinge_moments(blade, axis)
    i, i_rot = rigid_inertia(blade, axis)
    k = root_spring(blade, axis)
    if math.isinf(k):
        return math.inf
    stiffness = k + om**2 * ((i_mass - i_rot if axis == "flatwise" else 0.0) + e * s)
    return math.sqrt(stiffness / i)


def rigid_damped_root(blade: Any, rpm: float, axis: str = "edgewise") -> complex:
    """The root ``s = -zeta w_n + i w_n sqrt(1 - zeta^2)`` of the rigid blade with the root damper.

    Single degree of freedom ``I q'' + C q' + k q = 0`` with ``I`` from `rigid_inertia` (the sections'
    rotary inertia included), ``k = I w_n^2`` from `rigid_frequency` and ``C`` the root damper (the lag
    damper edgewise); ``zeta = C / (2 I w_n)``.
    """
    wn = rigid_frequency(blade, rpm, axis)
    if math.isinf(wn):
        raise InputError(f"axis: the root is clamped {axis} (a hingeless root without a {SPRING_FIELD[axis]}, or an "
                         "infinite one), so the rigid blade has no rotation to damp; give a hinged root or a finite "
                         "spring", field="axis", value=axis)
    i, _ = rigid_inertia(blade, axis)
    roots = np.roots([i, root_damper(blade, axis), i * wn**2]).astype(complex)
    return complex(roots[np.argmax(roots.imag)])
