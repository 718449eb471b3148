"""Numeric point and field matrices of a blade at a rotor speed, chained tip to root.

`build` turns a `Blade`, a rotor speed and an analysis choice into a `Chain`: everything
that does not depend on the trial frequency (segment tensions, field matrices, the
clamped-segment stiffnesses used to count roots). `propagate` then carries the free-tip
states from tip to root for many trial frequencies at once (NumPy, batched over the
frequencies), returning

* the well-scaled boundary determinant ``g(w^2)``: the root-condition rows of the blade
  matrix, after a QR re-orthonormalisation at every station (positive R diagonals), so
  ``g`` has the sign and the zeros of the raw determinant of thesis Appendix A but stays of
  order one (the raw one over- or underflows for fine blades); and
* the Wittrick-Williams count ``J(w^2)``: the number of natural frequencies below ``w``.
  The segments are massless, so J is the number of negative eigenvalues of the blade's
  dynamic stiffness matrix at the station degrees of freedom, counted as the negative
  pivots of its block elimination from the tip: at each station the pivot is the
  outboard part's dynamic stiffness (a Riccati transform of the carried states,
  ``-[S, M] [Z, theta]^-1``) plus the inboard segment's stiffness with its far end clamped.

Station order inside this module is tip first (the thesis's numbering).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .blade import Blade
from .checks import BENDING_AXES, check_choice, check_pitch, check_rpm, rpm_to_rad_s
from .derivation import numeric_field, numeric_rotation
from .errors import InputError
from .options import DEFAULT_OPTIONS
from .root import outboard_part, root_condition, root_spring
from .rotary import has_rotary_inertia, rotary_blocks

AXES = BENDING_AXES
CONVENTIONS = ("default", "thesis")

# state layouts: uncoupled [S, M, theta, Z]; coupled [S_F, M_F, th_F, Z, S_E, M_E, th_E, X]
_LAYOUT = {
    # tip unknowns, force rows, conjugate displacement rows, root rows (hinged, hingeless), free root dofs (hinged)
    4: dict(tip=(2, 3), force=(0, 1), disp=(3, 2), hinged=(1, 3), hingeless=(2, 3), hinge_free=(1,)),
    8: dict(tip=(2, 3, 6, 7), force=(0, 1, 4, 5), disp=(3, 2, 7, 6), hinged=(1, 3, 5, 7),
            hingeless=(2, 3, 6, 7), hinge_free=(1, 3)),
    # flap-lag-torsion (`mykl.flt`): [S_F, M_F, th_F, Z, S_E, M_E, th_E, X, T, phi]
    10: dict(tip=(2, 3, 6, 7, 9), force=(0, 1, 4, 5, 8), disp=(3, 2, 7, 6, 9)),
}


@dataclass(frozen=True)
class Chain:
    """The frequency-independent part of a transfer-matrix analysis (tip-first arrays)."""

    fields: np.ndarray  # (n_seg, D, D) field matrices, tip segment first
    mass: np.ndarray  # (n_st,) inertia masses, tip first (thesis convention: tip mass 0)
    shift: np.ndarray  # (D,) Omega^2 on the edgewise shear rows: inertia m (w^2 + shift) * deflection
    root_springs: tuple[float, ...]  # scaled root spring of each direction (flatwise, edgewise; inf: clamped)
    root_free: tuple[int, ...]  # free degrees of freedom at the root (indices into force/disp)
    root_stiffness: np.ndarray  # (len(root_free),) scaled root spring on each free root dof
    dim: int
    tension: np.ndarray  # (n_seg,) centrifugal tension of each segment, tip first
    scale: np.ndarray  # (D,) state scaling: the chain works with scale * [S, M, theta, Z]
    # rotary inertia (`mykl.rotary`), tip first, scaled, on the slopes (theta, or theta_F and theta_E):
    # (n_st, r, r) mass and centrifugal stiffness per Omega^2; None for a blade without rotary inertia
    rotary: np.ndarray | None = None
    rotary_centrifugal: np.ndarray | None = None
    omega2: float = 0.0  # Omega^2, rad^2/s^2

    @cached_property
    def root_matrix(self) -> np.ndarray:
        """(d, D) root condition on the scaled state, ``root_matrix @ X_root = 0``: per direction ``Z = 0`` and
        ``M = K theta`` (`mykl.root.root_condition` of its spring in `root_springs`; computed when first asked for)."""
        q = len(self.root_springs)
        matrix = np.zeros((2 * q, 4 * q))
        for i, k in enumerate(self.root_springs):
            matrix[2 * i:2 * i + 2, 4 * i:4 * i + 4] = root_condition(k)
        return matrix

    @cached_property
    def k_clamped(self) -> np.ndarray:
        """(n_seg, d, d) scaled stiffness at a segment's outer end, inner end clamped, tip segment first
        (``-F_df^-1 F_dd``; the root count's, computed when first asked for)."""
        lay = _LAYOUT[self.dim]
        fr, dr = list(lay["force"]), list(lay["disp"])
        k = -np.linalg.solve(self.fields[:, dr][:, :, fr], self.fields[:, dr][:, :, dr])
        k = 0.5 * (k + np.swapaxes(k, -1, -2))
        k.setflags(write=False)
        return k

    @property
    def inertia_scale(self) -> float:
        """Factor on m (w^2 + shift) in the scaled point matrix (scale_S / scale_Z)."""
        return float(self.scale[0] / self.scale[3])

    @property
    def n_free(self) -> int:
        """The number of natural frequencies of the lumped model.

        It is the moving masses times the directions, plus the slopes that carry rotary inertia (the
        root's only where the root leaves its slope free).
        """
        n = int(np.count_nonzero(self.mass[:-1] > 0)) * (self.dim // 4)
        if self.rotary is None:
            return n
        free = [(q - 1) // 2 for q in self.root_free]  # free root slopes, as rotary indices
        root = self.rotary[-1][np.ix_(free, free)]
        return n + _rank(self.rotary[:-1]) + _rank(root)

    def rotary_load(self, k: int, w2: np.ndarray) -> np.ndarray | None:
        """``omega^2 M_rot - K_rot`` of station ``k`` (tip first) for each trial ``w2``: (N, r, r), or None."""
        if self.rotary is None or not np.any(self.rotary[k]):
            return None
        return w2[:, None, None] * self.rotary[k] - self.omega2 * self.rotary_centrifugal[k]


def _rank(M: np.ndarray) -> int:
    """Summed numerical ranks of symmetric positive semi-definite matrices, one (n, n) or a stack
    (..., n, n) (relative threshold 1e-12 of each matrix's largest eigenvalue)."""
    if M.size == 0:
        return 0
    ev = np.linalg.eigvalsh(0.5 * (M + np.swapaxes(M, -1, -2)))
    top = np.maximum(np.max(np.abs(ev), axis=-1, keepdims=True), 1e-300)
    return int(np.count_nonzero(ev > 1e-12 * top))


def build(blade: Blade, rpm: float, axis: str = "flatwise", convention: str = "default",
          pitch: float = 0.0, x_max: float = DEFAULT_OPTIONS.x_max) -> Chain:
    """Field matrices, tensions and masses of ``blade`` at ``rpm`` for one analysis.

    Parameters
    ----------
    blade : Blade
        The blade (any units).
    rpm : float
        Rotor speed, RPM.
    axis : str
        "flatwise", "edgewise" or "coupled".
    convention : str
        "default" (exact tensioned segments, every station's mass) or "thesis" (Eqs. 26-28, the
        tip mass kept out of the inertia as in the thesis's Appendix A; thesis errata, Defect 3, book/errata.md).
    pitch : float
        Collective pitch, degrees, added to the twist (coupled only).
    x_max : float
        Largest accepted ``l sqrt(T/EI)`` of a segment (`mykl.options.SolverOptions.x_max`).
    """
    check_choice("axis", axis, AXES)
    check_choice("convention", convention, CONVENTIONS)
    blade = _as_analysed(blade, axis)
    Om = rpm_to_rad_s(check_rpm(rpm))
    pitch = check_pitch(pitch, axis)
    mass = blade.mass[::-1].copy()
    tension = tensions(blade, Om**2)
    check_tension(blade, tension, rpm, x_max)
    if convention == "thesis":
        mass[0] = 0.0
    fields = segment_fields(blade, tension, axis, convention, pitch)
    dim = fields.shape[-1]
    shift = np.zeros(dim)
    if axis != "flatwise":
        shift[dim - 4] = Om**2  # the edgewise shear row: S (edgewise) or S_E (coupled)
    scale = state_scale(blade, float(tension.max(initial=0.0)), dim)
    fields *= scale[:, None]
    fields /= scale[None, :]
    springs, free, k_free = _root(blade, axis, scale)
    rotary = rotary_k = None
    if has_rotary_inertia(blade):
        M_rot, C_rot = rotary_blocks(blade, axis, pitch)
        s_rot = scale[1] / scale[2]  # the moments are scaled, the slopes not
        rotary, rotary_k = (M_rot * s_rot)[::-1].copy(), (C_rot * s_rot)[::-1].copy()
        if convention == "thesis":
            rotary[0] = rotary_k[0] = 0.0  # the tip station's inertia kept out, as its mass
    return Chain(fields=fields, mass=mass, shift=shift, root_springs=springs,
                 root_free=free, root_stiffness=k_free, dim=dim, tension=tension, scale=scale,
                 rotary=rotary, rotary_centrifugal=rotary_k, omega2=Om**2)


def tensions(blade: Blade, Om2: float | np.ndarray) -> np.ndarray:
    """Centrifugal tension of each segment (Eq. 24), tip first: (n_seg,) or (speeds, n_seg) for an array of Omega^2.

    ``T`` of the segment inboard of a station is ``Omega^2 sum(m r)`` over the stations outboard of
    it; ``Om2`` in rad^2/s^2, T in the blade's force unit. ``blade`` is the analysed blade.
    """
    first_moment = blade._first_moments  # computed once per blade
    if isinstance(Om2, float):
        return Om2 * first_moment
    return np.multiply.outer(np.asarray(Om2, dtype=float), first_moment)


def check_tension(blade: Blade, tension: np.ndarray, rpm: float, x_max: float) -> None:
    """Refuse a speed whose tension makes a segment's bending a boundary layer (``l sqrt(T/EI) > x_max``)."""
    x_seg = float(np.maximum.reduce(blade.segment_lengths[::-1] * np.sqrt(tension / blade._softer_segment_ei)))
    if x_seg > x_max:
        raise InputError(
            f"rpm: at {rpm:g} RPM a segment is so strongly tensioned (l sqrt(T/EI) = {x_seg:.3g} > {x_max:g}) "
            "that its bending is a boundary layer thinner than the segment; add stations (shorter segments) "
            "or check the units", field="rpm", value=rpm)


def segment_fields(blade: Blade, tension: np.ndarray, axis: str, convention: str = "default",
                   pitch: float = 0.0, field: Callable[..., np.ndarray] | None = None) -> np.ndarray:
    """Field matrices (..., n_seg, D, D) of the analysed blade's segments, tip first, physical units.

    ``tension`` (..., n_seg) is `tensions`' (any leading axes: one set of fields per speed);
    D = 4 (flatwise, edgewise) or 8 (coupled: the principal-axis blocks rotated by the segment's
    midpoint twist plus ``pitch``, degrees). ``field(T, l, EI)`` is the 4x4 principal-axis relation of
    one direction (default: `mykl.derivation.numeric_field` of ``convention``; the forced response passes
    the complex-stiffness one of `mykl.response_chain.complex_fields`, so both are rotated by one rule).
    """
    lengths = blade.segment_lengths[::-1].copy()  # tip first, contiguous (NumPy's power may differ by layout)
    if field is None:
        field = numeric_field("exact" if convention == "default" else "thesis")
    ei_f, ei_e = blade.ei_flat[::-1][:-1], blade.ei_edge[::-1][:-1]
    if axis != "coupled":
        return field(tension, lengths, ei_f if axis == "flatwise" else ei_e)
    twist = blade.twist[::-1]
    b = np.deg2rad(0.5 * (twist[:-1] + twist[1:]) + pitch)  # segment angle at its midpoint
    flat, edge = field(tension, lengths, ei_f), field(tension, lengths, ei_e)
    blocks = np.zeros(tension.shape + (8, 8), dtype=np.result_type(flat, edge))
    blocks[..., :4, :4] = flat
    blocks[..., 4:, 4:] = edge
    R = numeric_rotation()(b)
    return np.swapaxes(R, -1, -2) @ blocks @ R


def state_scale(blade: Blade, tension_max: float, dim: int) -> np.ndarray:
    """The chain's state scaling (D,): lengths by the blade length, forces by a stiffness x length.

    The carried states' components are then commensurate (their QR is unit-independent);
    ``tension_max`` is the largest segment tension (force).
    """
    L = max(blade.length, 1e-300)
    stiff = blade._mean_segment_ei / L**3 + tension_max / L  # the mean of the segments' EI, both directions
    return np.array([1.0 / (stiff * L), 1.0 / (stiff * L**2), 1.0, 1.0 / L] * (dim // 4))


def _as_analysed(blade: Blade, axis: str) -> Blade:
    """The blade outboard of the hinge of ``axis`` (an outboard lag hinge cuts the edgewise blade)."""
    if blade.lag_hinge_offset is None or blade.lag_hinge_offset == blade.radius[0] or axis == "flatwise":
        return blade
    if axis == "coupled":
        raise InputError("lag_hinge_offset: the coupled analysis needs the flap and lag hinges at the same "
                         "station; analyse flatwise and edgewise separately or leave lag_hinge_offset out",
                         field="lag_hinge_offset", value=blade.lag_hinge_offset)
    return outboard_part(blade, axis)


def _root(blade: Blade, axis: str, scale: np.ndarray) -> tuple[tuple[float, ...], tuple[int, ...], np.ndarray]:
    """The scaled root spring of each direction, the free root dofs and their (scaled) springs.

    Per direction: ``Z = 0`` and ``M = K theta`` (`Chain.root_matrix`); an infinite spring clamps the slope
    (no free dof), a finite one leaves it free with stiffness ``K``.
    """
    dirs = ("flatwise", "edgewise") if axis == "coupled" else (axis,)
    springs, free, k_free = [], [], []
    for q, direction in enumerate(dirs):
        k = root_spring(blade, direction)
        k_scaled = k * scale[4 * q + 1] / scale[4 * q + 2]  # M_s = scale_M M, theta_s = theta
        springs.append(k_scaled)
        if not math.isinf(k):
            free.append(2 * q + 1)
            k_free.append(k_scaled)
    return tuple(springs), tuple(free), np.array(k_free)


def _apply_point(W: np.ndarray, m: float, w2: np.ndarray, shift: np.ndarray, dim: int,
                 rotary: np.ndarray | None = None) -> np.ndarray:
    """Add the lumped-mass inertia forces (Eqs. 25, 29) to the shear rows of the states W, and the
    rotary inertia moments ``(omega^2 M_rot - K_rot) theta`` (`Chain.rotary_load`) to the moment rows.

    ``m`` is the station mass times `Chain.inertia_scale` (scaled state)."""
    if m == 0.0 and rotary is None:
        return W
    W = W.copy()
    if m != 0.0:
        W[:, 0, :] += (m * (w2 + shift[0]))[:, None] * W[:, 3, :]
        if dim == 8:
            W[:, 4, :] += (m * (w2 + shift[4]))[:, None] * W[:, 7, :]
    if rotary is not None:
        moments, slopes = ([1], [2]) if dim == 4 else ([1, 5], [2, 6])
        W[:, moments, :] += rotary @ W[:, slopes, :]
    return W


def _orthonormalise(W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """QR of each state block with a positive R diagonal: returns (Q, R)."""
    Q, R = np.linalg.qr(W)
    s = np.sign(np.diagonal(R, axis1=-2, axis2=-1))
    s[s == 0] = 1.0
    return Q * s[:, None, :], R * s[:, :, None]


def _negative_count(K: np.ndarray) -> np.ndarray:
    """Number of negative eigenvalues of each symmetric matrix in the stack K (..., d, d)."""
    K = 0.5 * (K + np.swapaxes(K, -1, -2))
    return np.count_nonzero(np.linalg.eigvalsh(K) < 0, axis=-1)


def _riccati(W: np.ndarray, dim: int) -> np.ndarray:
    """Dynamic stiffness ``-[forces] [displacements]^-1`` of the outboard part, from states W."""
    lay = _LAYOUT[dim]
    Bf = W[:, list(lay["force"]), :]
    Bd = W[:, list(lay["disp"]), :]
    with np.errstate(all="ignore"):
        return -np.swapaxes(np.linalg.solve(np.swapaxes(Bd, -1, -2), np.swapaxes(Bf, -1, -2)), -1, -2)


@dataclass
class Propagation:
    """Result of carrying the free-tip states to the root for a batch of trial w^2."""

    g: np.ndarray  # (N,) scaled boundary determinant
    count: np.ndarray | None  # (N,) natural frequencies below each trial frequency
    states: list[np.ndarray] | None  # per station (tip first): orthonormal states (N, D, d)
    factors: list[np.ndarray] | None  # per segment: R factors (N, d, d)


def propagate(chain: Chain, w2: np.ndarray, count: bool = True, keep: bool = False) -> Propagation:
    """Carry the free-tip states from tip to root for every trial ``w2`` (rad^2/s^2) at once."""
    w2 = np.atleast_1d(np.asarray(w2, dtype=float))
    if chain.dim == 4:
        return _propagate_uncoupled(chain, w2, count, keep)
    N, D = w2.size, chain.dim
    lay = _LAYOUT[D]
    d = len(lay["tip"])
    W = np.zeros((N, D, d))
    for j, row in enumerate(lay["tip"]):
        W[:, row, j] = 1.0  # tip: S = M = 0, slope and deflection unknown
    ms = chain.mass * chain.inertia_scale
    W = _apply_point(W, ms[0], w2, chain.shift, D, chain.rotary_load(0, w2))
    W, _ = _orthonormalise(W)
    J = np.zeros(N, dtype=int) if count else None
    states = [W] if keep else None
    factors = [] if keep else None
    with np.errstate(all="ignore"):
        for k in range(chain.fields.shape[0]):
            if count:
                J += _negative_count(_riccati(W, D) + chain.k_clamped[k])
            W = chain.fields[k] @ W
            W = _apply_point(W, ms[k + 1], w2, chain.shift, D, chain.rotary_load(k + 1, w2))
            W, R = _orthonormalise(W)
            if keep:
                states.append(W)
                factors.append(R)
        if count and chain.root_free:
            Q = _riccati(W, D)
            idx = list(chain.root_free)
            J += _negative_count(Q[:, idx][:, :, idx] + np.diag(chain.root_stiffness))
    g = np.linalg.det(chain.root_matrix @ W)
    return Propagation(g=g, count=J, states=states, factors=factors)


def _propagate_uncoupled(chain: Chain, w2: np.ndarray, count: bool, keep: bool) -> Propagation:
    """`propagate` for the 4-element state, written out for two state columns (a, b).

    Same algorithm as the general path (batched 4x4 products, Gram-Schmidt with positive R
    diagonal, 2x2 Riccati pivots counted by their determinant and trace), with the small
    linear algebra in closed form: the per-station cost is a few NumPy operations on
    arrays of length N instead of batched LAPACK calls.
    """
    N = w2.size
    lam = w2 + chain.shift[0]
    ms = chain.mass * chain.inertia_scale
    a = np.zeros((N, 4))
    b = np.zeros((N, 4))
    a[:, 2] = 1.0  # tip slope column
    b[:, 3] = 1.0  # tip deflection column
    b[:, 0] += ms[0] * lam
    rot = chain.rotary_load(0, w2)
    if rot is not None:
        a[:, 1] += rot[:, 0, 0] * a[:, 2]
    J = np.zeros(N, dtype=int) if count else None
    states: list[np.ndarray] | None = [] if keep else None
    factors: list[np.ndarray] | None = [] if keep else None

    def gram_schmidt(a, b):
        na = np.sqrt(np.einsum("ij,ij->i", a, a))
        a = a / na[:, None]
        p = np.einsum("ij,ij->i", a, b)
        b = b - p[:, None] * a
        nb = np.sqrt(np.einsum("ij,ij->i", b, b))
        return a, b / nb[:, None], na, p, nb

    def store(a, b, na, p, nb):
        if keep:
            states.append(np.stack([a, b], axis=-1))
            if na is not None:
                R = np.zeros((N, 2, 2))
                R[:, 0, 0], R[:, 0, 1], R[:, 1, 1] = na, p, nb
                factors.append(R)

    a, b, *_ = gram_schmidt(a, b)
    store(a, b, None, None, None)
    K = chain.k_clamped
    with np.errstate(all="ignore"):
        for k in range(chain.fields.shape[0]):
            if count:
                J += _pivot_negatives(a, b, K[k, 0, 0], K[k, 0, 1], K[k, 1, 1])
            FT = chain.fields[k].T
            a = a @ FT
            b = b @ FT
            m = ms[k + 1]
            if m:
                a[:, 0] += m * lam * a[:, 3]
                b[:, 0] += m * lam * b[:, 3]
            rot = chain.rotary_load(k + 1, w2)
            if rot is not None:
                a[:, 1] += rot[:, 0, 0] * a[:, 2]
                b[:, 1] += rot[:, 0, 0] * b[:, 2]
            # re-orthonormalise at every station, so the two carried states never lose independence
            a, b, na, p, nb = gram_schmidt(a, b)
            store(a, b, na, p, nb)
        if count and chain.root_free:
            # hinged root: Z = 0, the slope is free; its stiffness is Q[theta, theta] = -[M] [theta]^-1 part
            det = a[:, 3] * b[:, 2] - b[:, 3] * a[:, 2]
            q_tt = -(-a[:, 1] * b[:, 3] + b[:, 1] * a[:, 3]) / det
            J += (q_tt + chain.root_stiffness[0] < 0).astype(int)
    ra, rb = a @ chain.root_matrix.T, b @ chain.root_matrix.T
    g = ra[:, 0] * rb[:, 1] - rb[:, 0] * ra[:, 1]
    return Propagation(g=g, count=J, states=states, factors=factors)


def _pivot_negatives(a: np.ndarray, b: np.ndarray, k00: float, k01: float, k11: float) -> np.ndarray:
    """Negative eigenvalues of the 2x2 pivot ``-[S, M] [Z, theta]^-1 + K_clamped`` for each column pair."""
    det = a[:, 3] * b[:, 2] - b[:, 3] * a[:, 2]
    q00 = -(a[:, 0] * b[:, 2] - b[:, 0] * a[:, 2]) / det
    q01 = -(-a[:, 0] * b[:, 3] + b[:, 0] * a[:, 3]) / det
    q10 = -(a[:, 1] * b[:, 2] - b[:, 1] * a[:, 2]) / det
    q11 = -(-a[:, 1] * b[:, 3] + b[:, 1] * a[:, 3]) / det
    d00 = q00 + k00
    d11 = q11 + k11
    d01 = 0.5 * (q01 + q10) + k01
    pdet = d00 * d11 - d01 * d01
    tr = d00 + d11
    return np.where(pdet < 0, 1, np.where(tr < 0, 2, 0))
