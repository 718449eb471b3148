"""Steady forced response of a rotating blade to harmonic station loads (transfer matrices with a load column).

The loads ``F_i cos(n Omega t)`` (or, complex, ``Re(F_i exp(i n Omega t))``) act at the stations
in the flatwise (``Z``, out of plane) and/or edgewise (``X``, in plane) direction. The response is
harmonic at the same frequency ``w = n Omega``, with complex amplitudes of the state at every
station: ``[S, M, theta, Z]`` for ``axis="flatwise"`` or ``"edgewise"``, and the flap-lag state
``[S_F, M_F, th_F, Z, S_E, M_E, th_E, X]`` of `mykl.transfer` for ``axis="coupled"`` (a twisted or
feathered blade, whose flatwise loads make it lag and whose edgewise loads make it flap). The
Myklestad-Prohl chain carries it from the free tip to the root exactly as for free vibration
(thesis Chapter II; coupled: the rotated field matrices of Eqs. 15-23), with three additions
(`mykl.response_chain`):

* a **load column**: the point relation of a station becomes
  ``S_n = S_n^+ + m (w^2 + shift) Z_n + F_n`` (Eq. 25/29 with the applied force added; coupled:
  on ``S_F`` with the +Z force and on ``S_E``, with the edgewise ``Omega^2``, with the +X force),
  so the tip state is its unknowns (the slopes and deflections) plus a particular part, and the
  root conditions fix the unknowns;
* **structural damping** as a complex stiffness ``EI (1 + i g)`` on every bending stiffness
  (coupled: both principal ones; loss factor ``g`` = ``damping``; a single mode of a non-rotating
  blade then has the damping ratio ``g / 2`` at resonance); the segment's field matrix is the
  exact tensioned one of `mykl.derivation` evaluated at the complex ``EI`` (coupled: both principal
  blocks, turned into rotor axes by the segment's angle, as `mykl.solve` turns the real ones);
* the **root hardware** of `mykl.root`: ``Z = 0`` and ``M = (K + i w C) theta`` at the hinge
  in each direction (flap spring K; lag spring K and lag damper C edgewise); a clamp is ``theta = 0``.

The carried homogeneous columns are re-orthonormalised at every station and the particular
column is kept orthogonal to them (its projection recorded), so fine blades stay well
conditioned; the states are recovered by back-substitution from the root.

Signs: ``M = EI Z''``, ``theta = dZ/dr``, ``S`` the sum of the forces (applied and inertia) in
the +Z direction outboard of a station (edgewise the same in X). The root shear and moment are
those the blade applies to the hub at its innermost station (in the blade's force and
force*length units). For an outboard lag hinge (uncoupled edgewise only) the hub stations
inboard of it carry no lag motion; their loads go straight into the root shear and moment.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .blade import Blade, resolve
from .checks import (
    BENDING_AXES,
    as_array,
    as_complex_array,
    as_number,
    check_choice,
    check_loss_factor,
    rpm_to_rad_s,
    speed_of,
)
from .errors import InputError, shown
from .flt import refuse_flap_lag_only
from .response_chain import Setup, complex_fields, setup, states
from .units import label

__all__ = ["AXES", "Response", "Sweep", "complex_fields", "readonly", "respond", "sweep"]

AXES = BENDING_AXES
#: the state rows of shear, moment, slope and deflection (flatwise, or the one direction; edgewise +4 coupled)
_ROWS = {"shear": 0, "moment": 1, "slope": 2, "deflection": 3}


# ------------------------------------------------------------------ inputs
def _check_load(blade: Blade, load: Any, axis: str) -> np.ndarray:
    """The station loads as a complex copy: (n_stations,) uncoupled, (n_stations, 2) coupled."""
    n = blade.n_stations
    coupled = axis == "coupled"
    wanted = (n, 2) if coupled else (n,)
    what = ("one (flatwise +Z, edgewise +X) force pair per station, shape (n_stations, 2)" if coupled
            else "one force per station")
    if isinstance(load, (str, bytes)):
        raise InputError(f"load: expected {what}, got the text {load!r}", field="load", value=load)
    try:  # the layout first; the numbers then go through the package's one screen, column by column
        grid = load if isinstance(load, np.ndarray) else np.asarray(load, dtype=object)
    except (TypeError, ValueError):
        raise InputError(f"load: {shown(load)} is not an array of station forces", field="load",
                         value=load) from None
    if grid.shape != wanted:
        hint = ("; for a flatwise or edgewise load alone put it in its column and zeros in the other" if coupled
                else "; an (n_stations, 2) load of flatwise and edgewise forces needs axis='coupled'"
                if grid.shape == (n, 2) else "")
        raise InputError(f"load: has shape {grid.shape}, the blade has {n} stations; give {what}, root first (the "
                         f"blade's force unit){hint}", field="load", value=load)
    arr = (np.stack([as_complex_array("load", grid[:, k]) for k in range(2)], axis=1) if coupled
           else as_complex_array("load", grid))
    if not np.all(np.isfinite(arr)):
        raise InputError("load: contains a value that is not a finite number", field="load", value=load)
    return arr


def _frequencies(harmonic: Any, rpm: float, omega: Any, per_rev: str = "harmonic") -> np.ndarray:
    """Excitation frequencies (rad/s): ``harmonic`` x Omega, or ``omega`` directly; ``per_rev`` is the name of the
    argument that gave ``harmonic`` ("harmonic" for `respond`, "harmonics" for `sweep`)."""
    name, value = (per_rev, harmonic) if omega is None else ("omega", omega)
    # one number, or a flat list of them: booleans, text, complex values and nested lists are refused
    w = as_array(name, value) if np.ndim(value) else np.array([as_number(name, value)])
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise InputError(f"{name}: {shown(value)} must be a number >= 0 (or a 1-D array of them)", field=name,
                         value=value)
    if omega is None and rpm == 0 and np.any(w > 0):  # n x 0 would be the static load, not what was asked
        raise InputError(f"{name}: at rest (rpm = 0) n/rev is 0 rad/s; give omega= (rad/s) for a non-rotating "
                         "blade", field=name, value=harmonic)
    return w * rpm_to_rad_s(rpm) if omega is None else w


def _solve(blade: Any, rpm: Any, load: Any, harmonic: Any, axis: str, damping: Any, omega: Any, pitch: Any,
           per_rev: str = "harmonic") -> tuple[Blade, float, np.ndarray, np.ndarray, np.ndarray, Setup]:
    blade = resolve(blade)
    check_choice("axis", axis, AXES)
    refuse_flap_lag_only(blade, axis, "mykl.respond")
    rpm = speed_of(blade, rpm)
    force = _check_load(blade, load, axis)
    g = check_loss_factor(damping)
    w = _frequencies(harmonic, rpm, omega, per_rev)
    chain = setup(blade, rpm, axis, g, pitch)
    part = force[chain.first:][::-1]
    result = states(chain, w, part.reshape(part.shape[0], -1), per_rev if omega is None else "omega")
    result = _with_hub(result, blade, force, chain.first)
    if not np.all(np.isfinite(result)):
        raise InputError(f"load: the response to loads as large as {np.abs(force).max():g} overflows floating point; "
                         "scale the loads down (the response is linear in them)", field="load", value=load)
    return blade, rpm, w, force, result, chain


def _with_hub(states: np.ndarray, blade: Blade, force: np.ndarray, j: int) -> np.ndarray:
    """Prepend the hub stations inboard of an outboard lag hinge: no motion, the hinge loads carried inward."""
    if j == 0:
        return states
    r = blade.radius
    hub = np.zeros((states.shape[0], j, 4), dtype=complex)
    for i in range(j):
        outboard = force[i + 1:j]
        hub[:, i, 0] = states[:, 0, 0] + outboard.sum() + force[i]
        hub[:, i, 1] = states[:, 0, 1] + states[:, 0, 0] * (r[j] - r[i]) + np.sum(outboard * (r[i + 1:j] - r[i]))
    return np.concatenate([hub, states], axis=1)


def _quantity(states: np.ndarray, name: str) -> np.ndarray:
    """One quantity from states (..., D): (...) uncoupled, (..., 2) coupled [flatwise, edgewise]."""
    row = _ROWS[name]
    return states[..., row] if states.shape[-1] == 4 else states[..., [row, row + 4]]


# ------------------------------------------------------------------ results
def readonly(a: np.ndarray) -> np.ndarray:
    """A read-only copy of ``a`` (results arrays are read-only)."""
    a = np.array(a)
    a.setflags(write=False)
    return a


def _value(a: np.ndarray) -> complex | np.ndarray:
    """A station's value: a complex number (uncoupled), or a read-only (2,) array [flatwise, edgewise]."""
    return complex(a) if a.ndim == 0 else readonly(a)


@dataclass(frozen=True, eq=False)
class Response:
    """The steady harmonic response of a blade: complex amplitudes at every station, root first.

    Every quantity ``q`` is the amplitude of ``Re(q exp(i w t))``: ``abs(q)`` its amplitude, ``np.angle(q)``
    its phase (rad) relative to the load's cosine. Units are the blade's: ``deflection`` length,
    ``slope`` rad, ``moment`` force*length, ``shear`` force.

    Flatwise or edgewise, ``load``, ``deflection``, ``slope``, ``moment`` and ``shear`` are (n_stations,)
    and ``tip``, ``root_shear``, ``root_moment`` complex numbers. Coupled (``axis="coupled"``) each
    array is (n_stations, 2) with the columns [flatwise, edgewise] in rotor axes: ``deflection``
    ``[Z, X]``, ``slope`` ``[theta_F, theta_E]``, ``moment`` ``[M_F, M_E]``, ``shear`` ``[S_F, S_E]``,
    ``load`` ``[F_Z, F_X]``; ``tip``, ``root_shear`` and ``root_moment`` are then (2,) arrays in the same
    order. ``spring`` is the root spring of the analysed direction (coupled: ``(flap, lag)``),
    ``damper`` the lag damper (0 flatwise), ``pitch`` the collective pitch (degrees, coupled only).
    """

    blade: Blade
    rpm: float
    axis: str
    harmonic: float
    omega: float
    damping: float
    load: np.ndarray
    deflection: np.ndarray
    slope: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    spring: float | tuple[float, float]
    damper: float
    first: int
    pitch: float = 0.0

    @property
    def radius(self) -> np.ndarray:
        return self.blade.radius

    @property
    def root_shear(self) -> complex | np.ndarray:
        """Shear force the blade applies at its innermost station (force; coupled: [S_F, S_E])."""
        return _value(self.shear[0])

    @property
    def root_moment(self) -> complex | np.ndarray:
        """Bending moment at the innermost station (force*length; through the spring/damper of a hinge;
        coupled: [M_F, M_E])."""
        return _value(self.moment[0])

    @property
    def tip(self) -> complex | np.ndarray:
        """Tip deflection (length; coupled: [Z, X])."""
        return _value(self.deflection[-1])

    @property
    def work(self) -> float:
        """Work done by the loads per cycle, ``pi sum Im(F conj(Z))`` (force*length; coupled: both directions')."""
        return float(math.pi * np.sum((self.load * np.conj(self.deflection)).imag))

    @property
    def dissipation(self) -> np.ndarray:
        """Energy dissipated per cycle in each segment (root first), from the end states (force*length).

        The power flowing outboard through a section is ``-(w/2) Im(S conj(Z) + M conj(theta))`` (coupled:
        summed over both directions, since a twisted segment passes energy between them); a segment
        dissipates what enters at its inboard end less what leaves at its outboard end.
        """
        def flux(S, Z, M, th):
            return np.imag(S * np.conj(Z) + M * np.conj(th)).reshape(S.shape[0], -1).sum(axis=1)

        Z, th, M = self.deflection, self.slope, self.moment
        outboard_of_station = self.shear - self.load  # the inertia force m lambda |Z|^2 does no work
        at_inner_end = flux(outboard_of_station[:-1], Z[:-1], M[:-1], th[:-1])
        at_outer_end = flux(self.shear[1:], Z[1:], M[1:], th[1:])
        out = math.pi * (at_outer_end - at_inner_end)
        out[:self.first] = 0.0  # hub segments inboard of an outboard lag hinge do not move
        return readonly(out)

    @property
    def damper_dissipation(self) -> float:
        """Energy the root damper dissipates per cycle, ``pi w C |theta_root|^2`` (force*length; the lag
        slope ``theta_E`` coupled)."""
        theta = np.ravel(self.slope[self.first])[-1]
        return float(math.pi * self.omega * self.damper * abs(theta) ** 2)

    def __repr__(self) -> str:
        u = self.blade.units
        force, length = label(u, "force"), label(u, "length")
        at = f"{self.harmonic:g}/rev = " if math.isfinite(self.harmonic) else ""  # at rest: rad/s only
        head = (f"Response({self.blade.name or 'blade'}, {self.axis}, {self.rpm:g} RPM, "
                f"{at}{self.omega:.4g} rad/s, g = {self.damping:g}: ")
        if self.axis == "coupled":
            tip, shear = self.tip, self.root_shear
            return (head + f"tip Z {abs(tip[0]):.4g}, X {abs(tip[1]):.4g} {length}; root shear Z "
                    f"{abs(shear[0]):.4g}, X {abs(shear[1]):.4g} {force})")
        return (head + f"tip {abs(self.tip):.4g} {length} at {math.degrees(np.angle(self.tip)):.1f} deg, root shear "
                f"{abs(self.root_shear):.4g} {force}, root moment {abs(self.root_moment):.4g} {label(u, 'moment')})")

    def plot(self, quantity: str = "deflection", axes=None):
        """Amplitude and phase of ``quantity`` along the span (two matplotlib axes, returned; coupled: one
        line per direction)."""
        from .response_plot import plot_response

        return plot_response(self, quantity=quantity, axes=axes)


def respond(blade: Blade | str, rpm: float | None, load: Sequence[complex] | np.ndarray, harmonic: float = 1.0,
            axis: str = "flatwise", damping: float = 0.0, omega: float | None = None,
            pitch: float = 0.0) -> Response:
    """Steady response of ``blade`` at ``rpm`` to station loads ``load cos(harmonic Omega t)``.

    Parameters
    ----------
    blade : Blade or str
        The blade (a bundled name or a file path works too); its root hardware is included.
    rpm : float or None
        Rotor speed, RPM (None: the blade's nominal speed).
    load : array of complex, shape (n_stations,), or (n_stations, 2) for axis="coupled"
        Station forces, root first, in the blade's force unit (lbf or N): the complex amplitude of
        ``Re(F exp(i n Omega t))``; a real array is the amplitude of ``cos(n Omega t)``. Flatwise
        forces act in +Z (out of plane), edgewise in +X (in plane); coupled, column 0 is the +Z
        and column 1 the +X force of each station (rotor axes). See `mykl.airloads`.
    harmonic : float
        ``n``: the excitation is at ``n Omega`` (per rev); 0 is the static load. Non-integer values
        are allowed (frequency sweeps).
    axis : {"flatwise", "edgewise", "coupled"}
        "coupled": flap and lag together through the twist plus ``pitch`` (the 8-state chain of
        `mykl.solve` ``axis="coupled"``; the flap and lag hinges at the innermost station). Flap-lag
        only: refused for a blade with torsion properties, whose coupled analysis is flap-lag-torsion.
    damping : float
        Structural loss factor ``g >= 0``: every segment's ``EI`` becomes ``EI (1 + i g)`` (coupled:
        both principal stiffnesses).
    omega : float, optional
        The excitation frequency in rad/s, instead of ``harmonic`` (a non-rotating blade).
    pitch : float
        Collective pitch, degrees, added to the twist (coupled only).

    Returns
    -------
    Response
        Complex ``deflection``, ``slope``, ``moment``, ``shear`` per station (root first; coupled:
        (n_stations, 2), [flatwise, edgewise]), ``root_shear``, ``root_moment``, ``work``/``dissipation``
        per cycle, and ``plot()``.
    """
    blade, rpm, w, force, result, chain = _solve(blade, rpm, load, harmonic if omega is None else 0.0, axis,
                                                 damping, omega, pitch)
    if w.size != 1:
        raise InputError("harmonic: respond takes one frequency; use mykl.response.sweep for many",
                         field="harmonic", value=harmonic)
    om = rpm_to_rad_s(rpm)
    st = result[0]
    springs = chain.springs
    # the harmonic as given (w / Omega could round 3 to 2.9999999999999996); from omega, the ratio
    n = (float(np.ravel(harmonic)[0]) if omega is None else float(w[0] / om)) if om > 0 else math.nan
    return Response(blade=blade, rpm=rpm, axis=axis, harmonic=n,
                    omega=float(w[0]), damping=check_loss_factor(damping), load=readonly(force),
                    **{name: readonly(_quantity(st, name)) for name in _ROWS},
                    spring=springs if len(springs) > 1 else springs[0], damper=chain.damper,
                    first=chain.first, pitch=float(chain.pitch))


@dataclass(frozen=True, eq=False)
class Sweep:
    """Response at many frequencies: tip deflection, root shear and root moment (complex) per frequency.

    Each is (n_frequencies,), or (n_frequencies, 2) [flatwise, edgewise] for ``axis="coupled"``.
    """

    blade: Blade
    rpm: float
    axis: str
    omega: np.ndarray
    tip: np.ndarray
    root_shear: np.ndarray
    root_moment: np.ndarray

    @property
    def per_rev(self) -> np.ndarray:
        om = rpm_to_rad_s(self.rpm)
        return self.omega / om if om > 0 else np.full(self.omega.shape, math.nan)

    def __repr__(self) -> str:
        return (f"Sweep({self.blade.name or 'blade'}, {self.axis}, {self.rpm:g} RPM, {self.omega.size} frequencies "
                f"{self.omega.min():.4g}..{self.omega.max():.4g} rad/s)")

    def plot(self, ax=None):
        """Tip amplitude against frequency (per rev when rotating), log scale; returns the axes."""
        from .response_plot import plot_sweep

        return plot_sweep(self, ax=ax)


def sweep(blade: Blade | str, rpm: float | None, load: Sequence[complex] | np.ndarray,
          harmonics: Sequence[float] | np.ndarray | None = None, axis: str = "flatwise", damping: float = 0.0,
          omega: Sequence[float] | np.ndarray | None = None, pitch: float = 0.0) -> Sweep:
    """`respond` at many frequencies at once (``harmonics`` per rev, or ``omega`` in rad/s), batched.

    The arguments are `respond`'s; the result holds the tip deflection, root shear and root moment
    at each frequency ((n_frequencies, 2) [flatwise, edgewise] for ``axis="coupled"``).
    """
    if harmonics is None and omega is None:
        raise InputError("harmonics: give the frequencies to sweep (harmonics per rev, or omega in rad/s)",
                         field="harmonics")
    if harmonics is not None and omega is not None:
        raise InputError("omega: give the frequencies once, as harmonics (per rev) or as omega (rad/s), not both",
                         field="omega", value=omega)
    blade, rpm, w, _, result, _ = _solve(blade, rpm, load, harmonics, axis, damping, omega, pitch, "harmonics")
    return Sweep(blade=blade, rpm=rpm, axis=axis, omega=readonly(w),
                 tip=readonly(_quantity(result[:, -1], "deflection")),
                 root_shear=readonly(_quantity(result[:, 0], "shear")),
                 root_moment=readonly(_quantity(result[:, 0], "moment")))
