"""The transfer chain of a forced response: complex fields, a load column, and any number of homogeneous columns.

One algorithm serves the uncoupled state ``[S, M, theta, Z]`` (two tip unknowns: slope and
deflection) and the coupled flap-lag state ``[S_F, M_F, th_F, Z, S_E, M_E, th_E, X]`` of
`mykl.transfer` (four tip unknowns: both slopes and deflections):

* the carried block ``W = [H | p]`` holds the ``d`` homogeneous columns ``H`` (one per tip
  unknown) and the particular column ``p`` (the loads' part, zero at the free tip);
* across a segment ``W <- F W``, ``F`` the exact field matrix of a tensioned massless segment with
  the complex stiffness ``EI (1 + i g)`` (`complex_fields`; coupled: both principal blocks, turned
  into rotor axes by the segment's angle by the same rule as the real fields,
  `mykl.transfer.segment_fields`);
* at a station the point relation of free vibration (`mykl.transfer._apply_point`: thesis Eqs. 25
  and 29, the edgewise ``Omega^2`` term, the sections' rotary inertia of `mykl.rotary`) acts on every
  column, and the applied forces are added to ``p``'s shear rows (``S_F`` for +Z, ``S_E`` for +X);
* then ``H = Q R`` (modified Gram-Schmidt, positive real diagonal of ``R``) and ``p`` is made
  orthogonal to ``Q``, its projection ``c = Q^H p`` kept, so the columns stay independent on fine
  blades;
* at the root the rows ``B`` of `mykl.root.root_condition` per direction (``Z = 0`` and
  ``M = (K + i w C) theta``; a clamp ``theta = 0``) fix the unknowns: ``B Q x = -B p``;
* back from the root, the unknowns of the station outboard are ``R^-1 (x - c)`` and the state is
  ``p + Q x`` at every station.

Station order inside this module is tip first (the thesis's numbering); states are returned root
first in physical units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .blade import Blade, resolve
from .checks import check_loss_factor, check_pitch
from .derivation import phi_pair
from .errors import InputError
from .root import root_condition, root_damper, root_spring, root_station
from .transfer import _LAYOUT, Chain, _apply_point, _as_analysed, build, segment_fields

#: the directions of each analysis, in the order of the state's 4-blocks
DIRECTIONS = {"flatwise": ("flatwise",), "edgewise": ("edgewise",), "coupled": ("flatwise", "edgewise")}


# ------------------------------------------------------------------ complex fields
def complex_fields(tension: np.ndarray, length: np.ndarray, ei: np.ndarray) -> np.ndarray:
    """Exact field matrices ``exp(A l)`` of tensioned massless segments with a complex ``EI``, (n, 4, 4).

    ``A`` is the segment matrix of `mykl.derivation.segment_ode_matrix`
    (``dS = 0, dM = S - T theta, dtheta = -M/EI, dZ = -theta``, x inboard); since
    ``A^4 = (T/EI) A^2`` the exponential is ``I + Al + (Al)^2 C2 + (Al)^3 S3`` with ``eps = T l^2 / EI``.
    """
    n = length.size
    A = np.zeros((n, 4, 4), dtype=complex)
    A[:, 1, 0] = 1.0
    A[:, 1, 2] = -tension
    A[:, 2, 1] = -1.0 / ei
    A[:, 3, 2] = -1.0
    Al = A * length[:, None, None]
    Al2 = Al @ Al
    eps = tension * length**2 / ei
    c2, s3 = phi_pair(eps)
    return np.eye(4) + Al + Al2 * c2[:, None, None] + (Al2 @ Al) * s3[:, None, None]


# ------------------------------------------------------------------ setup
@dataclass(frozen=True)
class Setup:
    """The frequency-independent part of a forced response (tip-first arrays, the chain's scaling)."""

    chain: Chain  # masses, Omega^2 shift, state scaling, rotary inertia (`mykl.transfer.build`)
    fields: np.ndarray  # (n_seg, D, D) complex, scaled, tip segment first
    springs: tuple[float, ...]  # root spring of each direction (physical; inf: clamped)
    dampers: tuple[float, ...]  # root damper of each direction (physical; the lag damper edgewise)
    first: int  # index (root first) of the analysed root station (an outboard lag hinge edgewise)
    pitch: float = 0.0  # collective pitch, degrees (coupled only)

    @property
    def dim(self) -> int:
        """State size D (4 uncoupled, 8 coupled)."""
        return self.chain.dim

    @property
    def damper(self) -> float:
        """The lag damper (moment per rad/s) if this analysis has the edgewise direction, else 0."""
        return float(self.dampers[-1])


def setup(blade: Blade, rpm: float, axis: str, damping: float, pitch: float = 0.0) -> Setup:
    """The frequency-independent part of a forced response.

    Parameters
    ----------
    blade : Blade
        The blade (any units), with its root hardware.
    rpm : float
        Rotor speed, RPM.
    axis : {"flatwise", "edgewise", "coupled"}
    damping : float
        Structural loss factor ``g >= 0``: every principal bending stiffness becomes ``EI (1 + i g)``.
    pitch : float
        Collective pitch, degrees, added to the twist (coupled only; another axis with a nonzero pitch is an
        `InputError`).

    Returns
    -------
    Setup
        The chain (`mykl.transfer.build`: masses, ``Omega^2`` shift, scaling, rotary inertia), the complex
        scaled field matrices, and the root springs and dampers of each direction.
    """
    blade, damping = resolve(blade), check_loss_factor(damping)
    pitch = check_pitch(pitch, "coupled")
    if pitch != 0.0 and axis != "coupled":
        raise InputError(f"pitch: {pitch:g} deg given for the {axis} response, which has no principal-axis angle; "
                         "use axis='coupled' (the pitch turns the sections' principal axes) or pitch=0",
                         field="pitch", value=pitch)
    chain = build(blade, rpm, axis, pitch=pitch)
    analysed = _as_analysed(blade, axis)

    def damped(tension, length, ei):
        return complex_fields(tension, length, ei * (1.0 + 1j * damping))

    fields = segment_fields(analysed, chain.tension, axis, pitch=pitch, field=damped)
    s = chain.scale
    dirs = DIRECTIONS[axis]
    return Setup(chain=chain, fields=s[:, None] * fields / s[None, :],
                 springs=tuple(root_spring(blade, d) for d in dirs), dampers=tuple(root_damper(blade, d) for d in dirs),
                 first=root_station(blade, axis), pitch=pitch)


# ------------------------------------------------------------------ the chain
def orthonormalise(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``H = Q R`` per frequency by modified Gram-Schmidt, (N, D, d) -> Q (N, D, d), R (N, d, d) upper,
    with a positive real diagonal."""
    Q = H.copy()
    d = H.shape[-1]
    R = np.zeros(H.shape[:1] + (d, d), dtype=H.dtype)
    for j in range(d):
        for i in range(j):
            r = np.einsum("ij,ij->i", Q[:, :, i].conj(), Q[:, :, j])
            R[:, i, j] = r
            Q[:, :, j] -= r[:, None] * Q[:, :, i]
        norm = np.sqrt(np.einsum("ij,ij->i", Q[:, :, j].conj(), Q[:, :, j]).real)
        R[:, j, j] = norm
        Q[:, :, j] /= norm[:, None]
    return Q, R


def _station(W: np.ndarray, setup: Setup, k: int, w2: np.ndarray, force: np.ndarray) -> np.ndarray:
    """The point relation of station ``k`` (tip first) on every column of ``W``, the loads on the last one."""
    chain = setup.chain
    W = _apply_point(W, chain.mass[k] * chain.inertia_scale, w2, chain.shift, chain.dim, chain.rotary_load(k, w2))
    for q in range(force.shape[1]):
        W[:, 4 * q, -1] += force[k, q]
    return W


def root_rows(setup: Setup, w: np.ndarray) -> np.ndarray:
    """Root condition rows on the scaled state for each frequency, (N, 2 n_dir, D): per direction
    ``Z = 0`` and ``M = (K + i w C) theta`` (`mykl.root.root_condition`; an infinite spring clamps)."""
    s = setup.chain.scale
    B = np.zeros((w.size, 2 * len(setup.springs), setup.dim), dtype=complex)
    for q, (k, c) in enumerate(zip(setup.springs, setup.dampers)):
        block = (slice(None), slice(2 * q, 2 * q + 2), slice(4 * q, 4 * q + 4))
        if math.isinf(k):
            B[block] = root_condition(math.inf)
        else:  # M_s = scale_M M, theta_s = theta
            k_scaled = (k + 1j * w * c) * s[4 * q + 1] / s[4 * q + 2]
            B[block] = root_condition(k_scaled)
    return B


def _root_unknowns(B: np.ndarray, Q: np.ndarray, p: np.ndarray, w: np.ndarray, field: str) -> np.ndarray:
    """The root unknowns ``x`` (N, d) of ``B (p + Q x) = 0``; an unbounded (resonant) response is refused,
    naming ``field`` (the argument that gave the frequencies)."""
    G = B @ Q
    rhs = -np.einsum("nij,nj->ni", B, p)
    with np.errstate(all="ignore"):
        finite = np.all(np.isfinite(G), axis=(1, 2))
        sv = np.linalg.svd(np.where(finite[:, None, None], G, 0.0), compute_uv=False)
    if not np.all(finite):
        at = float(w[np.flatnonzero(~finite)[0]])
        raise InputError(f"{field}: the excitation at {at:g} rad/s is beyond floating point (the inertia forces "
                         "m w^2 Z of the transfer chain overflow); give a lower frequency", field=field, value=at)
    bad = sv[:, -1] <= 1e3 * np.finfo(float).eps * sv[:, 0]
    if np.any(bad):
        at = float(w[np.flatnonzero(bad)[0]])
        raise InputError(f"{field}: the excitation at {at:g} rad/s is a natural frequency of the undamped blade "
                         "(or the blade is a mechanism at rest), so the response is unbounded; add damping or "
                         "move the frequency", field=field, value=at)
    return np.linalg.solve(G, rhs[..., None])[..., 0]


def states(setup: Setup, w: np.ndarray, force: np.ndarray, field: str = "harmonic") -> np.ndarray:
    """The steady harmonic states of the analysed blade at every station (see the module docstring).

    Parameters
    ----------
    setup : Setup
        From `setup`.
    w : numpy.ndarray, (N,)
        Excitation frequencies, rad/s (all solved at once).
    force : numpy.ndarray, (n_st, n_dir) complex
        Station loads of the analysed part, tip first, in the blade's force unit: flatwise (+Z) in
        column 0 and edgewise (+X) in column 1 (coupled), or the one direction's (uncoupled).
    field : str
        The argument that gave the frequencies ("harmonic" or "omega"), named by a refusal.

    Returns
    -------
    numpy.ndarray, (N, n_st, D) complex
        The states ``[S, M, theta, Z]`` (coupled ``[S_F, M_F, th_F, Z, S_E, M_E, th_E, X]``) per frequency
        and station, root first, in the blade's units (force, force*length, rad, length).

    Raises
    ------
    InputError
        (``field``) where a frequency is a natural frequency of the undamped blade.
    """
    D, N = setup.dim, w.size
    with np.errstate(over="ignore"):  # a frequency beyond floating point is refused by `_root_unknowns`
        w2 = w**2
    f = force * setup.chain.scale[0]
    tip = _LAYOUT[D]["tip"]
    d = len(tip)
    W = np.zeros((N, D, d + 1), dtype=complex)
    W[:, list(tip), np.arange(d)] = 1.0  # tip: forces and moments 0, slopes and deflections unknown
    kept, steps = [], []
    with np.errstate(all="ignore"):
        for k in range(setup.fields.shape[0] + 1):
            if k:
                W = setup.fields[k - 1] @ W
            W = _station(W, setup, k, w2, f)
            Q, R = orthonormalise(W[:, :, :d])
            c = np.einsum("nik,ni->nk", Q.conj(), W[:, :, d])
            p = W[:, :, d] - np.einsum("nik,nk->ni", Q, c)
            W = np.concatenate([Q, p[:, :, None]], axis=2)
            kept.append(W)
            steps.append((R, c))
    x = _root_unknowns(root_rows(setup, w), W[:, :, :d], W[:, :, d], w, field)
    n_st = len(kept)
    out = np.empty((N, n_st, D), dtype=complex)
    for i in range(n_st - 1, -1, -1):
        out[:, n_st - 1 - i, :] = kept[i][:, :, d] + np.einsum("nik,nk->ni", kept[i][:, :, :d], x)
        if i > 0:
            x = _back(*steps[i], x)
    return out / setup.chain.scale


def _back(R: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The unknowns of the station outboard, ``R^-1 (x - c)`` (back substitution, R upper triangular)."""
    y = x - c
    for j in range(y.shape[1] - 1, -1, -1):
        y[:, j] = (y[:, j] - np.einsum("nk,nk->n", R[:, j, j + 1:], y[:, j + 1:])) / R[:, j, j]
    return y
