"""Station loads for `mykl.respond`: uniform and linear distributions, and a blade-element teaching model.

Distributed loads ``q(r)`` (force per length) become station forces by integrating ``q`` over
each station's share of the span (half of each adjacent segment), the lumping that gives the
station masses of `mykl.Blade.uniform`. The integrals use two-point Gauss rules on every
half-segment: exact for ``q`` up to cubic in ``r``.

Blade-element model (a teaching model, not a rotor aerodynamics code)
---------------------------------------------------------------------
Quasi-steady strip theory on a rigid, untwisted-in-motion blade (the blade's own flapping
velocity is left out, so there is no aerodynamic damping), small angles, no stall, no
compressibility, no tip loss, reverse flow treated as normal flow. At azimuth ``psi = Omega t``
and radius ``r`` the section sees the tangential and perpendicular velocities

    U_T = Omega r + mu Omega R sin(psi),    U_P = lambda(psi) Omega R

(``mu`` advance ratio, ``lambda`` inflow ratio through the disc, positive down, ``R`` the tip
radius). With the pitch ``theta = theta_0 + theta_tw r/R + theta_1c cos(psi) + theta_1s sin(psi)``
the lift and in-plane forces per length are

    L' = 1/2 rho c a (theta U_T^2 - U_P U_T)              (flatwise, +Z up)
    D' = 1/2 rho c (a (theta U_P U_T - U_P^2) + c_d0 U_T^2)  (edgewise, opposing the rotation)

and their azimuthal harmonics (by FFT of ``samples`` azimuths) are the station loads at 0/rev,
1/rev, ...: the constant part of ``U_T^2`` and the cyclic pitch give 1/rev and 2/rev, the
advance ratio squared 2/rev and 3/rev; higher harmonics (4/rev, 5/rev) come from the inflow's
harmonics ``lambda_n`` (give ``inflow`` as the complex coefficients of
``lambda(psi) = Re sum lambda_n exp(i n psi)``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .blade import Blade, resolve
from .checks import (
    BENDING_AXES,
    as_complex_array,
    check_angle,
    check_choice,
    check_count,
    check_finite,
    check_nonnegative,
    check_positive,
    rad_s_to_cpm,
    rpm_to_rad_s,
    speed_of,
)
from .errors import InputError, shown
from .plotting import axes_of
from .response import readonly
from .units import IPS_TO_SI, label

#: sea-level standard air density, in each unit system's mass per length^3
AIR_DENSITY = {"si": 1.225, "ips": 1.225 * IPS_TO_SI["length"] ** 3 / IPS_TO_SI["mass"]}

_GAUSS = (0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0))


def lumped(blade: Blade, per_length: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Station forces (root first) of the distributed load ``per_length(r)`` (force per length).

    ``per_length`` takes an array of radii and returns the load there (its last axis along the
    radii; leading axes, e.g. azimuths, are kept). Each half-segment's integral goes to its station.
    """
    r = blade.radius
    mid = 0.5 * (r[:-1] + r[1:])
    pieces = [(r[:-1], mid, np.arange(r.size - 1)), (mid, r[1:], np.arange(1, r.size))]
    out = None
    for a, b, station in pieces:
        h = b - a
        for x in _GAUSS:
            part = 0.5 * h * np.asarray(per_length(a + x * h))
            if out is None:
                out = np.zeros(part.shape[:-1] + (r.size,), dtype=part.dtype)
            out[..., station] += part  # the stations of one set of half-segments are distinct
    return out


def uniform(blade: Blade | str, per_length: float) -> np.ndarray:
    """Station forces of a uniform load ``per_length`` (force per length), root first."""
    blade = resolve(blade)
    q = check_finite("per_length", per_length)
    return lumped(blade, lambda r: np.full(np.shape(r), q))


def linear(blade: Blade | str, root: float, tip: float) -> np.ndarray:
    """Station forces of a load varying linearly from ``root`` to ``tip`` (force per length), root first."""
    blade = resolve(blade)
    q0, q1 = check_finite("root", root), check_finite("tip", tip)
    r0, length = blade.root_radius, blade.length
    return lumped(blade, lambda r: q0 + (q1 - q0) * (r - r0) / length)


@dataclass(frozen=True, eq=False)
class Airloads:
    """Azimuthal harmonics of a blade's station loads: ``flatwise[n]``, ``edgewise[n]`` (complex, root first).

    The load at azimuth ``psi`` is ``Re sum_n F_n exp(i n psi)`` (``F_0`` the mean), in the blade's
    force unit; pass ``loads.harmonic(n)`` to `mykl.respond` with ``harmonic=n``.
    """

    blade: Blade
    rpm: float
    flatwise: np.ndarray
    edgewise: np.ndarray

    @property
    def harmonics(self) -> np.ndarray:
        return np.arange(self.flatwise.shape[0])

    def harmonic(self, n: int, axis: str = "flatwise") -> np.ndarray:
        """Station loads of harmonic ``n`` (0 = mean) in ``axis``: "flatwise" or "edgewise" (n_stations,), or
        "coupled" (n_stations, 2), the columns [flatwise, edgewise], as `mykl.respond` takes them coupled."""
        top = self.flatwise.shape[0] - 1
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n <= top:
            raise InputError(f"n: {shown(n)} is not a computed harmonic; give an integer 0..{top}", field="n",
                             value=n)
        if check_choice("axis", axis, BENDING_AXES) == "coupled":
            return readonly(np.stack([self.flatwise[n], self.edgewise[n]], axis=1))
        return (self.flatwise if axis == "flatwise" else self.edgewise)[n]

    def __repr__(self) -> str:
        f = label(self.blade.units, "force")
        total = np.abs(self.flatwise.sum(axis=1))
        parts = ", ".join(f"{n}/rev {t:.4g}" for n, t in enumerate(total))
        return f"Airloads({self.blade.name or 'blade'}, {self.rpm:g} RPM; total flatwise force ({f}): {parts})"

    def plot(self, ax=None, axis: str = "flatwise"):
        """Amplitude of each harmonic's load per station against radius; returns the axes."""

        data = self.flatwise if check_choice("axis", axis, ("flatwise", "edgewise")) == "flatwise" else self.edgewise
        ax = axes_of(ax, (7, 4))
        for n in self.harmonics:
            ax.plot(self.blade.radius, np.abs(data[n]), marker=".", label=f"{n}/rev")
        ax.set_xlabel(f"radius r ({label(self.blade.units, 'length')})")
        ax.set_ylabel(f"|station force| ({label(self.blade.units, 'force')})")
        ax.set_title(f"{self.blade.name or 'blade'}: {axis} blade-element loads by harmonic, {self.rpm:g} RPM")
        ax.legend(fontsize="small")
        ax.grid(True, alpha=0.3)
        return ax


def _inflow(inflow: Any) -> np.ndarray:
    coeffs = as_complex_array("inflow", inflow)
    if not np.all(np.isfinite(coeffs)) or coeffs.size == 0:
        raise InputError(f"inflow: {shown(inflow)} is not an inflow ratio (a number, or complex harmonics "
                         "[lambda_0, lambda_1, ...])", field="inflow", value=inflow)
    return coeffs


def _degree(coeffs: np.ndarray) -> int:
    """The highest harmonic of the inflow ``lambda(psi)`` (its last nonzero coefficient; 0 for a constant)."""
    nonzero = np.flatnonzero(coeffs)
    return int(nonzero[-1]) if nonzero.size else 0


def _check_samples(samples: Any, harmonics: int, inflow_degree: int) -> int:
    """``samples`` azimuths that resolve harmonics 0..``harmonics`` of the loads exactly, or an InputError.

    The loads are trigonometric polynomials in ``psi``: with the inflow's highest harmonic ``L``, ``theta U_T^2``
    reaches 3/rev, ``U_P U_T`` ``L + 1``, ``theta U_P U_T`` ``L + 2`` and ``U_P^2`` ``2 L``. An FFT of ``N``
    samples gives harmonic ``n`` exactly when no harmonic up to that degree ``D`` aliases onto it: ``N > n + D``.
    """
    n = check_count("samples", samples, what="a number of azimuths")
    degree = max(3, inflow_degree + 2, 2 * inflow_degree)
    need = max(2 * harmonics, harmonics + degree)
    if n <= need:
        raise InputError(f"samples: {shown(samples)} azimuths alias the loads' harmonics (up to {degree}/rev with this "
                         f"inflow) onto the harmonics 0..{harmonics} asked for; give an integer > {need}",
                         field="samples", value=samples)
    return n


def blade_element(blade: Blade | str, rpm: float | None = None, *, chord: float, density: float | None = None,
                  lift_slope: float = 5.73, drag: float = 0.01, theta0: float = 8.0, twist: float = 0.0,
                  theta1c: float = 0.0, theta1s: float = 0.0, inflow: float | Sequence[complex] = 0.05,
                  advance_ratio: float = 0.0, harmonics: int = 5, samples: int = 64) -> Airloads:
    """Blade-element station loads by harmonic (teaching model; see the module docstring).

    Parameters
    ----------
    chord : float
        Blade chord (length), constant along the span.
    density : float, optional
        Air density (mass per length^3 of the blade's units); default sea level (`AIR_DENSITY`).
    lift_slope : float
        Section lift-curve slope ``a`` (per radian).
    drag : float
        Profile drag coefficient ``c_d0``.
    theta0, twist, theta1c, theta1s : float
        Collective at the axis, the linear twist ``theta_tw`` (pitch ``theta_tw r / R`` added), and the cyclic
        pitch amplitudes, all in degrees.
    inflow : float or sequence of complex
        Inflow ratio ``lambda`` (uniform over the disc), or its azimuthal harmonics.
    advance_ratio : float
        ``mu`` (0 in hover), 0 <= mu <= 0.5.
    harmonics : int
        Highest harmonic returned (0..harmonics).
    samples : int
        Azimuths sampled for the FFT: more than twice ``harmonics``, and more than ``harmonics`` plus the loads'
        highest harmonic (3/rev, or more with inflow harmonics: ``_check_samples``), so that none aliases.
    """
    blade = resolve(blade)
    om = rpm_to_rad_s(speed_of(blade, rpm))
    c = check_positive("chord", chord)
    rho = AIR_DENSITY[blade.units] if density is None else check_positive("density", density)
    a = check_nonnegative("lift_slope", lift_slope)
    cd = check_nonnegative("drag", drag)
    th = {k: math.radians(check_angle(k, v, "twist" if k == "twist" else "pitch")) for k, v in
          (("theta0", theta0), ("twist", twist), ("theta1c", theta1c), ("theta1s", theta1s))}
    mu = check_finite("advance_ratio", advance_ratio)
    if not 0 <= mu <= 0.5:
        raise InputError(f"advance_ratio: {shown(advance_ratio)} is outside 0..0.5 (the teaching model's range)",
                         field="advance_ratio", value=advance_ratio)
    lam = _inflow(inflow)
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)) or harmonics < 0:
        raise InputError(f"harmonics: {shown(harmonics)} is not a harmonic number >= 0", field="harmonics",
                         value=harmonics)
    _check_samples(samples, harmonics, _degree(lam))
    R = blade.tip_radius
    psi = 2 * math.pi * np.arange(samples) / samples
    lam_psi = np.real(np.exp(1j * np.outer(psi, np.arange(lam.size))) @ lam)  # (samples,)
    cyclic = th["theta1c"] * np.cos(psi) + th["theta1s"] * np.sin(psi)

    def velocities(r):
        ut = om * r[None, :] + mu * om * R * np.sin(psi)[:, None]
        up = lam_psi[:, None] * om * R * np.ones_like(r)[None, :]
        theta = th["theta0"] + th["twist"] * r[None, :] / R + cyclic[:, None]
        return ut, up, theta

    def lift(r):
        ut, up, theta = velocities(r)
        return 0.5 * rho * c * a * (theta * ut**2 - up * ut)

    def inplane(r):
        ut, up, theta = velocities(r)
        return 0.5 * rho * c * (a * (theta * up * ut - up**2) + cd * ut**2)

    def spectrum(f):  # (samples, n_st) -> (harmonics + 1, n_st): F(psi) = Re sum F_n exp(i n psi)
        coef = np.fft.fft(f, axis=0) / samples
        out = coef[: harmonics + 1] * 2
        out[0] = coef[0].real
        return out

    with np.errstate(over="ignore", invalid="ignore"):  # loads beyond floating point are refused below
        flatwise, edgewise = spectrum(lumped(blade, lift)), spectrum(lumped(blade, inplane))
    if not (np.all(np.isfinite(flatwise)) and np.all(np.isfinite(edgewise))):
        name, value = ("chord", chord) if density is None else ("density", density)
        raise InputError(f"{name}: the loads of chord {c:g} and density {rho:g} overflow floating point; check their "
                         "units (the blade's length and mass per length^3)", field=name, value=value)
    return Airloads(blade=blade, rpm=rad_s_to_cpm(om), flatwise=readonly(flatwise), edgewise=readonly(edgewise))
