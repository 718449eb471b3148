"""Uncoupled torsion of a rotating blade: Holzer's method with the propeller moment and a pitch link.

The blade's stations carry torsional inertia ``I = I_flap + I_lag`` about the elastic axis,
its massless segments torsional stiffness ``GJ`` (the `mykl.Blade` fields ``gj``,
``flap_inertia``, ``lag_inertia``, ``pitch_link_stiffness``). The state ``[T, phi]`` (torque,
twist) is carried from the free tip to the root by the point and field relations derived in
`mykl.derivation_torsion` (Holzer's method, the torsion form of Myklestad's):

    phi_n = phi_{n+1} - (l / GJ) T_{n+1}          (field: the massless segment)
    T_n   = T_{n+1} + (I omega^2 - P) phi_n        (point: the station's inertia)

with the propeller moment ``P = Omega^2 (I_lag - I_flap) cos 2 theta`` (``theta`` the
station's twist plus the pitch). A segment's ``GJ`` is its torsional stiffness plus the trapeze effect
``T k_A^2`` of its centrifugal tension ``T`` (thesis Eq. 24) when the blade gives ``tension_radius``
(`segment_gj`; Houbolt and Brooks, NACA Report 1346, 1958: the tension's resultant tilts with the
twist of the fibres at ``k_A`` from the elastic axis). The root condition is ``phi = 0`` (clamped in pitch) or
``T = k_p phi`` (the pitch link).

The count of natural frequencies below a trial ``omega`` is exact (Wittrick-Williams): the
dynamic stiffness of the lumped model is the tridiagonal ``K + P - omega^2 M`` on the station
twists, and its pivots, eliminated from the tip, are ``k_j phi_{j-1} / phi_j`` (``k_j = GJ/l``
of the segment inboard of station j) and, with a pitch link, ``k_p - T_root / phi_root``: the
number of negative pivots (the Sturm sign changes of the Holzer twists) is the number of
frequencies below ``omega``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .blade import Blade, resolve
from .checks import check_angle, check_modes, rpm_to_rad_s, speed_of
from .derivation_torsion import numeric_matrices, numeric_propeller
from .errors import InputError
from .isolation import lowest_roots
from .options import DEFAULT_MODES
from .shape_results import StationShapesResult


def require_torsion(blade: Blade) -> None:
    """An InputError unless ``blade`` has torsion properties: GJ and some torsional inertia, at every station at
    least the offset mass's ``m e^2`` (the inertias are about the elastic axis, `check_inertia`)."""
    if not blade.has_torsion:
        raise InputError("gj: this blade has no torsion properties; give gj (and flap_inertia, lag_inertia) "
                         "per station for a torsion analysis", field="gj")
    inertia = blade.section("flap_inertia") + blade.section("lag_inertia")
    if not np.any(inertia[1:] > 0):
        raise InputError("lag_inertia: no station outboard of the root has torsional inertia "
                         "(flap_inertia + lag_inertia), so the blade has no torsion modes; give the inertias",
                         field="lag_inertia")
    check_inertia(blade)


def check_inertia(blade: Blade) -> None:
    """An InputError naming ``lag_inertia`` unless ``I_flap + I_lag >= m e^2`` at every station: the inertias are
    about the elastic axis, so they hold the offset mass's ``m e^2`` (parallel axes); fewer make the station mass
    matrix of the flap-lag-torsion analysis indefinite, and are inertias about the centre of mass mistaken for
    them in the uncoupled torsion."""
    e = blade.section("cg_offset")
    excess = blade.mass * e**2 - (blade.section("flap_inertia") + blade.section("lag_inertia"))
    bad = excess > 1e-12 * np.maximum(blade.mass * e**2, 1e-300)
    if np.any(bad):
        j = int(np.flatnonzero(bad)[0])
        raise InputError(f"lag_inertia: at the station at radius {blade.radius[j]:g} the torsional inertia "
                         f"flap_inertia + lag_inertia is less than m e^2 = {blade.mass[j] * e[j] ** 2:g}; the "
                         "inertias are about the elastic axis and include the offset mass (parallel axes): add "
                         "m e^2 to lag_inertia if it is about the centre of mass",
                         field="lag_inertia", value=float(blade.section("lag_inertia")[j]))


def trapeze_per_omega2(blade: Blade) -> np.ndarray:
    """``T k_A^2 / Omega^2`` of each segment, root first (force x length^2 per (rad/s)^2, zeros without
    ``tension_radius``): the trapeze effect's torsional stiffness per ``Omega^2`` (the lumped tension,
    ``T = Omega^2 sum m r`` outboard, Eq. 24, is exactly proportional to ``Omega^2``)."""
    from .transfer import tensions

    return tensions(blade, 1.0)[::-1] * blade.section("tension_radius")[1:] ** 2


def segment_gj(blade: Blade, Omega: float) -> np.ndarray:
    """The torsional stiffness of each segment at ``Omega`` (rad/s), root first (force x length^2):
    ``GJ + T k_A^2``, the blade's ``gj`` stiffened by the trapeze effect of the centrifugal tension."""
    gj = blade.gj[1:]
    if blade.tension_radius is None:
        return gj
    return gj + Omega**2 * trapeze_per_omega2(blade)


def propeller_stiffness(blade: Blade, Omega: float, pitch: float) -> np.ndarray:
    """``P = Omega^2 (I_lag - I_flap) cos 2 theta`` of each station, root first (force x length / rad)."""
    fn = numeric_propeller()
    angle = np.deg2rad(blade.twist + pitch)
    return np.broadcast_to(fn(Omega, blade.section("flap_inertia"), blade.section("lag_inertia"), angle),
                           blade.radius.shape).astype(float)


@dataclass(frozen=True)
class TorsionChain:
    """The frequency-independent part of a Holzer analysis (tip-first arrays, scaled torque).

    The torque is carried as ``tau = T / k_ref`` (``k_ref`` a reference segment stiffness), so
    both state components are of order one.
    """

    flexibility: np.ndarray  # (n_seg,) k_ref l / GJ of each segment, tip segment first
    inertia: np.ndarray  # (n_st,) I = I_flap + I_lag / k_ref, tip first
    propeller: np.ndarray  # (n_st,) P / k_ref, tip first
    link: float  # k_p / k_ref (inf: clamped in pitch)
    k_ref: float

    @property
    def available(self) -> int:
        """Number of natural frequencies of the lumped model (stations that move and have inertia)."""
        moving = self.inertia[:-1] > 0
        return int(np.count_nonzero(moving)) + int(math.isfinite(self.link) and self.inertia[-1] > 0)


def build(blade: Blade, rpm: float, pitch: float = 0.0) -> TorsionChain:
    """The Holzer chain of ``blade`` at ``rpm`` (pitch in degrees, added to the twist)."""
    require_torsion(blade)
    pitch = check_angle("pitch", pitch, "pitch")
    Omega = rpm_to_rad_s(rpm)
    gj = segment_gj(blade, Omega)
    k_ref = float(np.mean(gj / blade.segment_lengths))
    field, _ = numeric_matrices()
    flexibility = -np.asarray(field(blade.segment_lengths, gj)[2], dtype=float) * k_ref
    inertia = (blade.section("flap_inertia") + blade.section("lag_inertia")) / k_ref
    propeller = propeller_stiffness(blade, Omega, pitch) / k_ref
    return TorsionChain(flexibility=flexibility[::-1].copy(), inertia=inertia[::-1].copy(),
                        propeller=propeller[::-1].copy(), link=blade.pitch_link_stiffness / k_ref, k_ref=k_ref)


@dataclass
class Holzer:
    """Holzer states for a batch of trial w^2: residual, count, and (if kept) the station twists."""

    g: np.ndarray  # (N,) root residual: phi (clamped) or phi - T / k_p (pitch link)
    count: np.ndarray  # (N,) natural frequencies below each trial frequency
    phi: np.ndarray | None  # (N, n_st) twist at each station, tip first, tip twist 1
    tau: np.ndarray | None  # (N, n_st) scaled torque inboard of each station, same scaling


def propagate(chain: TorsionChain, w2: np.ndarray, keep: bool = False) -> Holzer:
    """Carry ``[T, phi] = [0, 1]`` from the free tip to the root for every trial ``w2`` (rad^2/s^2)."""
    w2 = np.atleast_1d(np.asarray(w2, dtype=float))
    _, point = numeric_matrices()
    tau = np.zeros(w2.size)
    phi = np.ones(w2.size)
    log_size = np.zeros(w2.size)  # log of the positive factors taken out to keep the state of order one
    J = np.zeros(w2.size, dtype=int)
    kept: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    n_st = chain.inertia.size
    for i in range(n_st):
        if i > 0:
            previous = phi
            phi = phi - chain.flexibility[i - 1] * tau  # field of the segment inboard of station i-1
            # pivot k phi_inboard / phi_outboard < 0; a zero pivot (phi_inboard exactly 0, as round numbers give) is
            # counted as negative and the next one, then infinite, as positive: the count just above this w^2,
            # which is the count at it unless w^2 is a root (LAPACK's Sturm count does the same)
            J += ((previous * phi < 0) | (phi == 0)).astype(int)
        if i < n_st - 1 or math.isfinite(chain.link):
            tau = tau + point(chain.inertia[i] * w2 - chain.propeller[i])[1] * phi
        size = np.maximum(np.abs(phi), np.abs(tau))
        phi, tau = phi / size, tau / size
        log_size += np.log(size)
        if keep:
            kept.append((phi, tau, log_size.copy()))
    if math.isfinite(chain.link):
        g = phi - tau / chain.link
        J += (g * phi < 0).astype(int)  # the root pivot k_p - T / phi
    else:
        g = phi
    if not keep:
        return Holzer(g=g, count=J, phi=None, tau=None)
    ref = np.array([k[2] for k in kept]).T
    phis = np.array([k[0] for k in kept]).T * np.exp(ref)
    taus = np.array([k[1] for k in kept]).T * np.exp(ref)
    return Holzer(g=g, count=J, phi=phis, tau=taus)


def frequency_scale(blade: Blade, Omega: float) -> float:
    """A reference w^2 (rad^2/s^2) for the torsion of ``blade``: the propeller moment plus a GJ estimate."""
    inertia = float(np.sum(blade.section("flap_inertia") + blade.section("lag_inertia")))
    gj = float(np.min(blade.gj[1:]))
    return Omega**2 + min(gj / (inertia * max(blade.length, 1e-300)), blade.pitch_link_stiffness / inertia)


@dataclass(frozen=True, eq=False)
class TorsionShapes:
    """Torsion mode shapes at every station (root first), each scaled to unit tip twist.

    ``twist``: dimensionless (rad per rad of tip twist); ``torque``: the internal torque
    ``GJ dphi/dr`` of the segment inboard of each station, force x length per rad of tip twist.
    """

    radius: np.ndarray
    twist: np.ndarray
    torque: np.ndarray
    units: str
    coupled: bool = False


@dataclass(frozen=True, eq=False, repr=False)
class TorsionResult(StationShapesResult):
    """Natural frequencies and shapes of a torsion analysis (``axis="torsion"``); see `ModalResult`."""

    QUANTITIES = ("twist", "torque")
    NORMALISATION = "unit tip twist"
    TITLE = "torsion modes"

    @property
    def flap_fraction(self) -> np.ndarray:
        return np.zeros(self.n_modes)

    @property
    def torsion_fraction(self) -> np.ndarray:
        """1 for every mode: the uncoupled torsion analysis moves the twist alone."""
        return np.ones(self.n_modes)

    @property
    def character(self) -> list[str]:
        return ["torsion"] * self.n_modes


def solve_torsion(blade: Blade | str, rpm: float | None = None, modes: int | None = None,
                  pitch: float = 0.0) -> TorsionResult:
    """Uncoupled torsion frequencies and shapes (Holzer-Myklestad, exact root count).

    Parameters
    ----------
    blade : Blade or str
        A blade with torsion properties (``gj``, ``flap_inertia``, ``lag_inertia``), a bundled
        name or a file path.
    rpm : float, optional
        Rotor speed, RPM (default: the blade's ``nominal_rpm``).
    modes : int, optional
        How many of the lowest torsion modes (default `mykl.options.DEFAULT_MODES`, 5, or all
        the lumped model has if fewer).
    pitch : float
        Collective pitch, degrees, added to the twist in the propeller moment.

    Returns
    -------
    TorsionResult
        ``omega`` (rad/s), ``hz``, ``cpm``, and shapes (twist, torque) root first.
    """
    blade = resolve(blade)
    rpm = speed_of(blade, rpm)
    chain = build(blade, rpm, pitch)
    modes = min(DEFAULT_MODES, chain.available) if modes is None else check_modes(modes)
    Omega = rpm_to_rad_s(rpm)
    scale = frequency_scale(blade, Omega)

    def evaluate(w2: np.ndarray, count: bool) -> tuple[np.ndarray, np.ndarray]:
        h = propagate(chain, w2)
        return h.g, h.count

    w2 = lowest_roots(evaluate, modes, scale, chain.available)
    h = propagate(chain, w2, keep=True)
    twist = h.phi[:, ::-1] / h.phi[:, :1]
    torque = h.tau[:, ::-1] / h.phi[:, :1] * chain.k_ref
    shapes = TorsionShapes(radius=blade.radius, twist=twist, torque=torque, units=blade.units)
    for arr in (twist, torque):
        arr.setflags(write=False)
    return TorsionResult(blade=blade, rpm=rpm, axis="torsion", convention="default", omega=np.sqrt(w2),
                         centrifugal_force=blade.centrifugal_force(rpm), shapes=shapes, pitch=pitch)
