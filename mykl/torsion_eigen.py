"""Uncoupled torsion as a symmetric matrix eigenproblem: the eigen method of ``axis="torsion"``.

Holzer's chain (`mykl.torsion`) is the lumped model: station twists ``phi_j`` with torsional inertia
``I_j = I_flap + I_lag``, massless segments of stiffness ``k_j = GJ / l``, the propeller moment ``P_j``
on each station and, with a pitch link, its spring ``k_p`` on the root twist. Equilibrium of the
stations is the tridiagonal ``(K - omega^2 M) phi = 0``: K holds the segment stiffnesses (``k_j`` on
the diagonal of both end stations, ``-k_j`` between them), ``P_j`` and ``k_p`` on the diagonal, and
M = diag(I). It is the dynamic stiffness whose pivots, eliminated from the tip, are Holzer's count,
so its roots are exactly the transfer search's.

The stations without inertia are condensed out exactly and the rest solved by LAPACK (`syevr`), by
the dense solver of the bending path (`mykl.eigen_solve.lowest_pairs`). Each root is then polished
and checked by the same rules: its Rayleigh quotient from the segments' twist *differences* (so a
smooth mode loses no digits to the cancellation of the stiffnesses), its rounding bound against
`mykl.eigen_solve.ACCURACY`, the accurate residual against `mykl.eigen_solve.RESIDUAL_LIMIT`
(`mykl.eigen_solve._judged`). Roots it cannot certify are found by the transfer search instead
(``search="transfer"``).

Units: those of the blade (torque force x length, twist rad); frequencies in rad/s.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .blade import Blade
from .eigen_energy import ROUNDING
from .eigen_solve import _judged, lowest_pairs, relative_residual2
from .options import DEFAULT_MODES, DEFAULT_OPTIONS, SolverOptions
from .torsion import TorsionChain, TorsionResult, TorsionShapes, build, solve_torsion


def _parts(chain: TorsionChain) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Root-first segment stiffnesses ``k`` (n_seg,), station stiffness ``P (+ k_p)`` and inertia (n_st,), all
    scaled by ``k_ref``, and the first free station (0 with a pitch link, 1 clamped in pitch)."""
    k = 1.0 / chain.flexibility[::-1]
    station = chain.propeller[::-1].copy()
    first = 1
    if math.isfinite(chain.link):
        station[0] += chain.link
        first = 0
    return k, station, chain.inertia[::-1].copy(), first


def _stiffness_matrix(k: np.ndarray, station: np.ndarray, first: int) -> np.ndarray:
    """The dense tridiagonal K on the free stations."""
    n = station.size
    K = np.diag(station)
    K[np.arange(n - 1), np.arange(n - 1)] += k
    K[np.arange(1, n), np.arange(1, n)] += k
    K[np.arange(n - 1), np.arange(1, n)] = -k
    K[np.arange(1, n), np.arange(n - 1)] = -k
    return K[first:, first:]


def _forces(k: np.ndarray, station: np.ndarray, phi: np.ndarray, first: int):
    """``K phi`` (n_free, m) from the segments' twist differences, its energy ``phi^T K phi`` and the energy's
    rounding bound (m,) each; ``phi`` (n_free, m) on the free stations."""
    full = np.zeros((station.size, phi.shape[1]))
    full[first:] = phi
    twist = np.diff(full, axis=0)  # of each segment, outer twist less inner
    torque = k[:, None] * twist
    Kphi = station[:, None] * full
    Kphi[:-1] -= torque
    Kphi[1:] += torque
    energy = np.sum(torque * twist, axis=0) + np.sum(station[:, None] * full**2, axis=0)
    size = np.sum(np.abs(torque * twist), axis=0) + np.sum(np.abs(station)[:, None] * full**2, axis=0)
    # the twist differences carry the rounding of the twists themselves
    size += 2 * np.sum(np.abs(torque) * (np.abs(full[1:]) + np.abs(full[:-1])), axis=0)
    return Kphi[first:], energy, ROUNDING * size


def solve_torsion_eigen(blade: Blade, rpm: float, modes: int | None = None, pitch: float = 0.0,
                        options: SolverOptions = DEFAULT_OPTIONS) -> TorsionResult:
    """`mykl.torsion.solve_torsion` by the assembled eigenproblem (``mykl.solve(axis="torsion", method="eigen")``).

    Same model, same roots and shapes (``search="eigen"``); roots it cannot certify are found by the
    transfer search (``search="transfer"``). ``rpm`` is the checked speed, ``pitch`` degrees.
    """
    chain = build(blade, rpm, pitch)
    modes = min(DEFAULT_MODES, chain.available) if modes is None else modes
    if modes > chain.available:  # the transfer search words the refusal
        return solve_torsion(blade, rpm, modes, pitch)
    k, station, inertia, first = _parts(chain)
    moving = inertia[first:] > 0  # the stations without inertia are condensed out (one unknown each)
    a, b = np.flatnonzero(moving), np.flatnonzero(~moving)
    raw, phi = lowest_pairs(_stiffness_matrix(k, station, first), a, b, {"subset_by_index": (0, modes - 1)}, 1,
                            mass=inertia[first:][a])
    Kphi, energy, rounding = _forces(k, station, phi, first)
    mass = np.sum(inertia[first:, None] * phi**2, axis=0)
    w2 = energy / mass
    residual2 = relative_residual2(Kphi, inertia[first:, None] * phi, w2)
    # no rigid modes (the root is clamped in pitch or held by the link); a root at or below zero is the
    # transfer search's to answer (a statically unstable blade, worded there)
    j = _judged(raw.tolist(), w2.tolist(), (rounding / mass).tolist(), residual2.tolist(), None, 0, 0.0,
                options.repeat_tol)
    if j.unstable or j.unresolved or j.rough or min(j.w2, default=1.0) <= 0:
        return dataclasses.replace(solve_torsion(blade, rpm, modes, pitch), search="transfer")
    phi = phi[:, j.order]
    full = np.zeros((blade.n_stations, phi.shape[1]))
    full[first:] = phi
    tip = full[-1]
    twist = (full / tip).T
    torque = np.empty_like(full)
    torque[1:] = k[:, None] * np.diff(full, axis=0)
    torque[0] = chain.link * full[0] if first == 0 else torque[1]  # the root: the link's torque, or the root segment's
    torque = (torque / tip).T * chain.k_ref
    for arr in (twist, torque):
        arr.setflags(write=False)
    shapes = TorsionShapes(radius=blade.radius, twist=twist, torque=torque, units=blade.units)
    return TorsionResult(blade=blade, rpm=rpm, axis="torsion", convention="default",
                         omega=np.sqrt(np.array(j.w2)), centrifugal_force=blade.centrifugal_force(rpm),
                         shapes=shapes, pitch=pitch, search="eigen")
