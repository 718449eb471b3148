"""Coupled flap-lag-torsion of a rotating blade by transfer matrices (Myklestad with torsion).

The coupled flatwise-edgewise analysis (`mykl.transfer`, thesis Chapter II.B.3) extended by the
torsion of the section about its elastic axis, for blades with torsion properties (`mykl.Blade`
fields ``gj``, ``flap_inertia``, ``lag_inertia``, ``cg_offset``, ``pitch_link_stiffness``, and
``tension_radius`` for the trapeze effect).

State vector (rotor axes, Z out of the plane of rotation, X in it, positive toward the leading
edge; station n inboard of n+1, numbered from the tip)::

    [S_F, M_F, theta_F, Z,  S_E, M_E, theta_E, X,  T, phi]

the flatwise and edgewise bending states of the flap-lag analysis followed by the torsion state
``[T, phi]`` of `mykl.derivation_torsion` (torque ``GJ dphi/dr``, twist positive nose up).

Field (massless segment)
    block diagonal: the exact tensioned bending segment of the flap-lag analysis (principal
    axes at the segment's midpoint angle, rotated to rotor axes) and the torsion segment
    ``phi_n = phi_{n+1} - (l/GJ) T_{n+1}``, ``GJ`` stiffened by the trapeze effect ``T k_A^2``
    (`mykl.torsion.segment_gj`). Bending and torsion are uncoupled in the segment
    (the elastic axis is the shear centre and the tension centre: no structural coupling).
Point (lumped station)
    ``f_n = f_{n+1} - (K_p - omega^2 M_p) q_n`` on the station displacements
    ``q = (Z, theta_F, X, theta_E, phi)`` with forces ``f = (S_F, M_F, S_E, M_E, T)``; ``M_p`` and
    ``K_p`` are derived in `mykl.derivation_torsion.station_matrices` from the station's kinetic
    energy and centrifugal potential: translational mass, the cg offset's inertial coupling
    ``m e cos(beta)`` (flap-torsion) and ``-m e sin(beta)`` (lag-torsion), torsional and rotary
    inertias, the in-plane centrifugal softening, the propeller moment, and the centrifugal force
    ``m Omega^2 r`` acting at the offset. ``beta`` is the station's twist plus the pitch.
Root
    the bending root of the flap-lag analysis (clamp, hinge or root springs) and, in torsion,
    ``phi = 0`` (clamped in pitch) or ``T = k_p phi`` (the pitch link).

Coriolis (gyroscopic) terms are left out, as in the flap-lag analysis, and the blade is linearised
about its undeformed shape (no steady deflection under the centrifugal force at the offsets).
The root count stays exact (Wittrick-Williams: negative eigenvalues of the 5x5 pivots of the
assembled dynamic stiffness), so coincident and close roots are resolved as in the flap-lag case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .blade import Blade, resolve
from .checks import check_angle, check_choice, check_modes, rpm_to_rad_s, speed_of
from .derivation_torsion import numeric_matrices, numeric_station
from .errors import InputError
from .isolation import back_substitute, lowest_roots, null_vectors, repeat_ranks
from .options import DEFAULT_MODES, DEFAULT_OPTIONS, bending_scale
from .shape_results import StationShapesResult
from .torsion import require_torsion, segment_gj
from .transfer import _LAYOUT, Propagation, _negative_count, _orthonormalise, _rank
from .transfer import build as build_bending

DIM = 10
FORCE = _LAYOUT[DIM]["force"]  # S_F, M_F, S_E, M_E, T
DISP = _LAYOUT[DIM]["disp"]  # Z, theta_F, X, theta_E, phi (conjugate to FORCE, the station dof order)
TIP = _LAYOUT[DIM]["tip"]  # free tip: forces zero, displacements unknown


@dataclass(frozen=True)
class FLTChain:
    """The frequency-independent part of a flap-lag-torsion analysis (tip-first, scaled states)."""

    fields: np.ndarray  # (n_seg, 10, 10)
    k_point: np.ndarray  # (n_st, 5, 5) scaled station stiffness K_p (centrifugal terms)
    m_point: np.ndarray  # (n_st, 5, 5) scaled station mass matrix M_p
    k_clamped: np.ndarray  # (n_seg, 5, 5) segment stiffness at its outer end, inner end clamped
    root_matrix: np.ndarray  # (5, 10) root condition rows
    root_free: tuple[int, ...]  # free root dofs (indices into FORCE/DISP)
    root_stiffness: np.ndarray  # their scaled springs
    scale: np.ndarray  # (10,) the chain carries scale * state
    available: int  # natural frequencies of the lumped model
    tension: np.ndarray  # (n_seg,) centrifugal tension of each segment (Eq. 24)
    centrifugal: np.ndarray  # (n_st, 5, 5) scaled K_p per Omega^2 (K_p = Omega^2 centrifugal)
    dim: int = DIM

    @property
    def n_free(self) -> int:
        """Number of natural frequencies of the lumped model (the rank of the free stations' mass)."""
        return self.available


def _sections(blade: Blade, pitch: float) -> tuple[np.ndarray, ...]:
    """The station arguments of `mykl.derivation_torsion.numeric_station` (all but Omega), root first."""
    beta = np.deg2rad(blade.twist + pitch)
    return (blade.mass, blade.section("cg_offset"), blade.section("flap_inertia"),
            blade.section("lag_inertia"), blade.radius, beta)


def station_mass(blade: Blade, pitch: float = 0.0) -> np.ndarray:
    """The station mass matrices ``M_p`` (stations, 5, 5), root first, on ``(Z, theta_F, X, theta_E, phi)``.

    `mykl.derivation_torsion.station_matrices`: masses, the cg offset's inertial coupling,
    torsional and rotary inertias (blade units: mass, mass x length, mass x length^2);
    ``pitch`` in degrees, added to the twist. Independent of the rotor speed.
    """
    return numeric_station()(*_sections(blade, pitch), 0.0)[0]


def build(blade: Blade, rpm: float, pitch: float = 0.0) -> FLTChain:
    """The flap-lag-torsion chain of ``blade`` at ``rpm`` (``pitch`` in degrees, added to the twist)."""
    require_torsion(blade)
    pitch = check_angle("pitch", pitch, "pitch")
    bend = build_bending(blade, rpm, "coupled", "default", pitch)
    s_T = float(bend.scale[1])  # the torque is scaled as the bending moment, the twist not at all
    scale = np.concatenate([bend.scale, [s_T, 1.0]])
    n_seg = bend.fields.shape[0]
    fields = np.zeros((n_seg, DIM, DIM))
    fields[:, :8, :8] = bend.fields
    field, _ = numeric_matrices()
    lengths, gj = blade.segment_lengths[::-1], segment_gj(blade, rpm_to_rad_s(rpm))[::-1]
    fields[:, 8, 8] = fields[:, 9, 9] = 1.0
    fields[:, 9, 8] = np.asarray(field(lengths, gj)[2], dtype=float) / s_T
    Om = rpm_to_rad_s(rpm)
    sections = _sections(blade, pitch)
    M, K = numeric_station()(*sections, Om)
    K1 = numeric_station()(*sections, 1.0)[1]  # every centrifugal term is proportional to Omega^2
    sf, sq = scale[list(FORCE)], scale[list(DISP)]
    m_point = (sf[:, None] * M / sq[None, :])[::-1].copy()
    k_point = (sf[:, None] * K / sq[None, :])[::-1].copy()
    centrifugal = (sf[:, None] * K1 / sq[None, :])[::-1].copy()
    f_df = fields[:, list(DISP)][:, :, list(FORCE)]
    f_dd = fields[:, list(DISP)][:, :, list(DISP)]
    k_clamped = -np.linalg.solve(f_df, f_dd)
    k_clamped = 0.5 * (k_clamped + np.swapaxes(k_clamped, -1, -2))
    root = np.zeros((bend.root_matrix.shape[0] + 1, DIM))
    root[:-1, :8] = bend.root_matrix
    free, k_free = list(bend.root_free), list(bend.root_stiffness)
    k_p = blade.pitch_link_stiffness * s_T  # T_s = s_T T, phi_s = phi
    if math.isinf(k_p):
        root[-1, 9] = 1.0
    else:
        root[-1, 8], root[-1, 9] = 1.0 / (1.0 + k_p), -k_p / (1.0 + k_p)
        free.append(4)
        k_free.append(k_p)
    available = _rank(m_point[:-1]) + _rank(m_point[-1][np.ix_(free, free)])
    return FLTChain(fields=fields, k_point=k_point, m_point=m_point, k_clamped=k_clamped, root_matrix=root,
                    root_free=tuple(free), root_stiffness=np.array(k_free), scale=scale, available=available,
                    tension=bend.tension, centrifugal=centrifugal)


def _stiffness(W: np.ndarray) -> np.ndarray:
    """Dynamic stiffness ``-F D^-1`` of the outboard part seen at a station (F, D: force, displacement rows)."""
    F, D = W[:, list(FORCE), :], W[:, list(DISP), :]
    with np.errstate(all="ignore"):
        return -np.swapaxes(np.linalg.solve(np.swapaxes(D, -1, -2), np.swapaxes(F, -1, -2)), -1, -2)


def propagate(chain: FLTChain, w2: np.ndarray, count: bool = True, keep: bool = False) -> Propagation:
    """Carry the free-tip states to the root for every trial ``w2`` (rad^2/s^2): residual, count, states."""
    w2 = np.atleast_1d(np.asarray(w2, dtype=float))
    N = w2.size
    W = np.zeros((N, DIM, len(TIP)))
    W[:, list(TIP), np.arange(len(TIP))] = 1.0
    J = np.zeros(N, dtype=int)
    states: list[np.ndarray] = []
    factors: list[np.ndarray] = []
    force, disp = list(FORCE), list(DISP)
    with np.errstate(all="ignore"):
        for i in range(chain.k_point.shape[0]):
            if i > 0:
                if count:
                    J += _negative_count(_stiffness(W) + chain.k_clamped[i - 1])
                W = chain.fields[i - 1] @ W
            D = chain.k_point[i] - w2[:, None, None] * chain.m_point[i]
            W[:, force, :] -= D @ W[:, disp, :]
            W, R = _orthonormalise(W)
            if keep:
                states.append(W)
                factors.append(R)
        if count and chain.root_free:
            idx = list(chain.root_free)
            J += _negative_count(_stiffness(W)[:, idx][:, :, idx] + np.diag(chain.root_stiffness))
    g = np.linalg.det(chain.root_matrix @ W)
    return Propagation(g=g, count=J if count else None, states=states if keep else None,
                       factors=factors[1:] if keep else None)


def frequency_scale(blade: Blade, Omega: float) -> float:
    """A reference w^2 (rad^2/s^2): rotation plus bending and torsion estimates."""
    inertia = float(np.sum(blade.section("flap_inertia") + blade.section("lag_inertia")))
    bending = bending_scale(blade)
    torsion = float(np.min(blade.gj[1:])) / (inertia * max(blade.length, 1e-300)) if inertia > 0 else bending
    return Omega**2 + min(bending, torsion)


@dataclass(frozen=True, eq=False)
class FLTShapes:
    """Flap-lag-torsion mode shapes at every station, root first.

    ``flap`` (Z), ``lag`` (X) deflections and ``twist`` (phi); a mode whose kinetic energy is
    mostly torsional is scaled to unit tip twist (deflections then in length per rad), any other
    to unit tip deflection (its larger tip component; twist then in rad per unit length).
    ``states`` holds the whole state ``[S_F, M_F, theta_F, Z, S_E, M_E, theta_E, X, T, phi]``.
    """

    radius: np.ndarray
    flap: np.ndarray
    lag: np.ndarray
    twist: np.ndarray
    states: np.ndarray
    energy: np.ndarray  # (modes, 3) kinetic-energy shares of flap, lag, torsion
    units: str
    coupled: bool = True


def mode_shapes(chain: FLTChain, blade: Blade, w2: np.ndarray) -> FLTShapes:
    """States at every station at the roots ``w2``, back-substituted from the root condition."""
    p = propagate(chain, w2, count=False, keep=True)
    rank = repeat_ranks(w2, DEFAULT_OPTIONS.repeat_tol)
    c = null_vectors(chain.root_matrix @ p.states[-1], rank)
    return shapes_from_states(back_substitute(p.states, p.factors, c)[:, ::-1, :] / chain.scale, blade)


def shapes_from_states(states: np.ndarray, blade: Blade) -> FLTShapes:
    """`FLTShapes` from the states (modes, stations, 10) at every station, root first, physical units
    (either method's): kinetic-energy shares, and each mode scaled to its tip reference."""
    inertia = blade.section("flap_inertia") + blade.section("lag_inertia")
    weights = (blade.mass, blade.mass, inertia)
    energy = np.stack([np.sum(wt * states[..., q] ** 2, axis=1) for wt, q in zip(weights, (3, 7, 9))], axis=1)
    energy = energy / np.where(energy.sum(axis=1, keepdims=True) > 0, energy.sum(axis=1, keepdims=True), 1.0)
    tip = states[:, -1, :]
    deflection = np.where(np.abs(tip[:, 3]) >= np.abs(tip[:, 7]), tip[:, 3], tip[:, 7])
    ref = np.where(np.argmax(energy, axis=1) == 2, tip[:, 9], deflection)
    ref = np.where(ref == 0, 1.0, ref)
    states = states / ref[:, None, None]
    arrays = dict(flap=states[..., 3], lag=states[..., 7], twist=states[..., 9], states=states, energy=energy)
    for a in arrays.values():
        a.setflags(write=False)
    return FLTShapes(radius=blade.radius, units=blade.units, **arrays)


@dataclass(frozen=True, eq=False, repr=False)
class FLTResult(StationShapesResult):
    """Natural frequencies and shapes of a flap-lag-torsion analysis; see `ModalResult`.

    ``flap_fraction`` and `character` come from the kinetic-energy shares of flap, lag and
    torsion (``shapes.energy``).
    """

    QUANTITIES = ("flap", "lag", "twist")
    NORMALISATION = "unit tip deflection, or unit tip twist for torsion modes"
    TITLE = "flap-lag-torsion modes"
    PER = ("length", "rad")

    @property
    def flap_fraction(self) -> np.ndarray:
        return self.shapes.energy[:, 0]

    @property
    def torsion_fraction(self) -> np.ndarray:
        return self.shapes.energy[:, 2]

    @property
    def character(self) -> list[str]:
        return [("flap", "lag", "torsion")[k] for k in np.argmax(self.shapes.energy, axis=1)]


def solve_flt(blade: Blade | str, rpm: float | None = None, modes: int | None = None,
              pitch: float = 0.0, method: str = "eigen") -> FLTResult:
    """Coupled flap-lag-torsion frequencies and shapes (exact root count).

    Parameters
    ----------
    blade : Blade or str
        A blade with torsion properties, a bundled name or a file path.
    rpm : float, optional
        Rotor speed, RPM (default: the blade's ``nominal_rpm``).
    modes : int, optional
        How many of the lowest modes (default `mykl.options.DEFAULT_MODES`, 5).
    pitch : float
        Collective pitch, degrees, added to the twist.
    method : str
        "eigen" (default: the assembled symmetric eigenproblem, `mykl.flt_eigen`, with the
        transfer-matrix search for roots it cannot certify) or "transfer" (the transfer-matrix
        search on the 10-state chain). One lumped model: the same roots and shapes.
    """
    blade = resolve(blade)
    rpm = speed_of(blade, rpm)
    modes = DEFAULT_MODES if modes is None else check_modes(modes)
    check_choice("method", method, ("eigen", "transfer"))
    if method == "eigen":
        from .flt_eigen import solve_flt_eigen

        return solve_flt_eigen(blade, rpm, modes, check_angle("pitch", pitch, "pitch"))
    chain = build(blade, rpm, pitch)

    def evaluate(w2: np.ndarray, count: bool) -> tuple[np.ndarray, np.ndarray | None]:
        p = propagate(chain, w2, count=count)
        return p.g, p.count

    Om = rpm_to_rad_s(rpm)
    scale = frequency_scale(blade, Om)
    w2 = lowest_roots(evaluate, modes, scale, chain.available)
    omega = np.sqrt(np.maximum(w2, 0.0))
    shapes = mode_shapes(chain, blade, w2)
    return FLTResult(blade=blade, rpm=rpm, axis="coupled", convention="default", omega=omega,
                     centrifugal_force=blade.centrifugal_force(rpm), shapes=shapes, pitch=pitch)


def refuse_flap_lag_only(blade: Blade, axis: str, who: str) -> None:
    """An InputError when ``who``, an analysis with bending unknowns only, is asked for the "coupled" axis of a
    blade with torsion properties: `mykl.solve`'s "coupled" analysis of that blade is flap-lag-torsion, so the
    same request would silently answer for a different model."""
    if isinstance(axis, str) and axis == "coupled" and blade.has_torsion:
        raise InputError(f"axis: {who} models flap-lag bending only, but this blade has torsion properties (gj), so "
                         "mykl.solve(axis='coupled') is a flap-lag-torsion analysis whose torsion and flap-torsion "
                         f"coupling {who} does not have; use the flatwise and edgewise axes, or a copy of the blade "
                         "without gj (blade.replace(gj=None))", field="axis", value=axis)


def needs_torsion(blade: Blade, axis: str) -> bool:
    """Whether `mykl.solve` hands ``axis`` to the torsion analyses: "torsion", or "coupled" with torsion properties."""
    return axis == "torsion" or (axis == "coupled" and blade.has_torsion)


def solve_with_torsion(blade: Blade, rpm: float | None, axis: str, modes: int | None, convention: str,
                       omega_range: Any, pitch: float, near: Any, method: str | None) -> StationShapesResult:
    """`mykl.solve` for ``axis="torsion"`` (`mykl.torsion.solve_torsion`) and the flap-lag-torsion ``"coupled"``.

    These analyses are the default convention's with the exact count (torsion: ``method`` "transfer",
    the default, Holzer's search, or "eigen", `mykl.torsion_eigen`; flap-lag-torsion: "eigen", the
    default, or "transfer", `solve_flt`); the thesis convention, ``omega_range``, ``near`` and other
    methods are refused with a clear error.
    """
    from .torsion import solve_torsion
    from .torsion_eigen import solve_torsion_eigen

    methods = ("transfer", "eigen") if axis == "torsion" else ("eigen", "transfer")
    method = method or methods[0]
    for name, value, ok in (("convention", convention, convention == "default"),
                            ("omega_range", omega_range, omega_range is None), ("near", near, near is None),
                            ("method", method, method in methods)):
        if not ok:
            raise InputError(f"{name}: not available for the {'torsion' if axis == 'torsion' else 'flap-lag-torsion'} "
                             f"analysis (default convention, transfer matrices, modes=N); leave {name} out",
                             field=name, value=value)
    if axis == "torsion":
        if method == "eigen":
            return solve_torsion_eigen(blade, speed_of(blade, rpm), None if modes is None else check_modes(modes),
                                       check_angle("pitch", pitch, "pitch"))
        return solve_torsion(blade, rpm, modes, pitch)
    return solve_flt(blade, rpm, modes, pitch, method)
