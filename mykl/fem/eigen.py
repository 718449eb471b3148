"""The FE eigen-solve: static condensation, the shifted inverse problem, rigid modes, polishing.

The generalized problem ``K q = w^2 M q`` (free dofs) is solved in inverse form: with a positive
shift ``s`` (the blade's frequency scale), ``G = [(K + s M)^-1]_mm`` restricted to the dofs with
mass is the shifted flexibility (static condensation of the massless dofs, exact), and the largest
eigenvalues ``mu = 1 / (w^2 + s)`` of ``G M`` give the lowest ``w^2`` (dense, or shift-invert
Lanczos for large consistent-mass meshes). The banded LU keeps the rounding of the low modes near
the assembly floor (a direct dense ``eigh(K, M)`` loses several more digits).

Rigid-body modes (a free hinge at rest; the lag hinge on the rotation axis) are known exactly:
rigid rotation about the hinge, deflection ``r - r_hinge``, slope 1, in the null space of ``K``.
They are returned as ``w^2 = 0`` exactly, and the elastic modes are taken from the subspace
mass-orthogonal to them (Rayleigh-Ritz), so no threshold decides which computed value is zero,
at any mesh. The flap rotation about a hinge on the rotation axis, spinning, is known the same way
with ``w^2 = Omega^2`` (`mykl.fem.FEModel.known`): the solve never has to resolve it against the
stiffest element's scale.

Each elastic mode is then polished by shift-invert about its own value (`polish`).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from ..errors import InputError
from ..inertia import negative_eigenvalues
from ..options import DEFAULT_OPTIONS, SolverOptions


def mass_dofs(M) -> np.ndarray:
    """Indices of the dofs that carry mass (the others are condensed statically)."""
    return np.flatnonzero(np.asarray(abs(M).sum(axis=1)).ravel() > 0)


def _dense_eigs(G: np.ndarray, C: np.ndarray, k: int, rigid_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Largest k eigenpairs (mu, z) of B = C' G C, deflated of the rigid directions ``C' x_r``.

    A rigid vector x_r is an eigenvector of ``G M`` with mu = 1 / shift, the largest of all; left
    in, it would set the scale against which every elastic mode is resolved.
    """
    B = C.T @ G @ C
    B = 0.5 * (B + B.T)
    if rigid_m.shape[1]:
        Z, _ = np.linalg.qr(C.T @ rigid_m)
        P = np.eye(B.shape[0]) - Z @ Z.T
        B = P @ B @ P
        B = 0.5 * (B + B.T)
    n = B.shape[0]
    mu, z = sla.eigh(B, subset_by_index=[n - k, n - 1])
    return mu[::-1], z[:, ::-1]


def _mass_factor(M: np.ndarray) -> tuple[np.ndarray, bool]:
    """A factor ``C`` with ``M = C C'`` of the mass on the mass dofs, and whether it is square.

    The Cholesky factor when ``M`` is positive definite; otherwise (a station's rotary inertia of rank one
    on a twisted blade: its flap and lag slopes both carry mass, one combination of them none) the principal
    coordinates that carry inertia (`mykl.eigen_solve.mass_coordinates`), scaled by ``sqrt(mu)``: ``C`` is
    then (n_m, p), and the massless combinations drop out of the inverse problem as they do from ``G M``.
    """
    try:
        return np.linalg.cholesky(M), True
    except np.linalg.LinAlgError:
        from ..eigen_solve import mass_coordinates

        mu, V, moving = mass_coordinates(M)
        return V[:, moving] * np.sqrt(mu[moving]), False


def _inverse_eigs(K, M, k: int, shift: float, lu, mi: np.ndarray, rigid: np.ndarray, options: SolverOptions):
    """Lowest k elastic pairs (w^2, vectors on all free dofs) of the shifted inverse problem."""
    n_m = mi.size
    if n_m <= options.fem_dense_limit or n_m < M.shape[0]:
        E = np.zeros((K.shape[0], n_m))
        E[mi, np.arange(n_m)] = 1.0
        G = lu.solve(E)[mi]
        G = 0.5 * (G + G.T)
        C, square = _mass_factor(M[mi][:, mi].toarray())
        if k > C.shape[1] - rigid.shape[1]:
            raise InputError(f"modes: the finite-element model has only {C.shape[1]} modes (a station's rotary "
                             "inertia of rank one moves one combination of its slopes); ask for modes <= "
                             f"{C.shape[1]} or add stations", field="modes")
        mu, z = _dense_eigs(G, C, k, rigid[mi])
        w2 = 1.0 / mu - shift
        if square:
            x = sla.solve_triangular(C.T, z, lower=False)  # z = C' x (not G C z: that would bring back the rigid part)
            Mx = np.asarray(M[:, mi] @ x)
        else:  # M x = C z on the mass dofs: all the inverse iteration below needs
            Mx = np.zeros((K.shape[0], z.shape[1]))
            Mx[mi] = C @ z
    else:
        # large consistent-mass meshes: shift-invert Lanczos about -shift (K itself may be singular)
        # a fixed start vector: ARPACK's default is random, which made the results vary run to run
        v0 = np.linspace(1.0, 2.0, K.shape[0])
        n_r = rigid.shape[1]
        w2, x = spla.eigsh(K.tocsc(), k=min(k + 2 * n_r, n_m - 1), M=M.tocsc(), sigma=-shift, which="LM", v0=v0)
        if n_r:
            return _without_rigid(K, M, x, rigid, k)
        order = np.argsort(w2)
        w2, x = w2[order], x[:, order]
        Mx = np.asarray(M[:, mi] @ x)
    # every dof from the mass dofs: (K + s M) q = (w^2 + s) M q; then without the rigid part it amplified
    q = lu.solve(Mx) * (w2 + shift)[None, :]
    return w2, q - rigid @ (rigid.T @ (M @ q))


def _without_rigid(K, M, q: np.ndarray, rigid: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The k lowest Ritz pairs of span(q) made mass-orthogonal to the rigid vectors (M-orthonormal)."""
    q = q / np.sqrt(np.einsum("ij,ij->j", q, M @ q))  # unit M-norm: the inverse form scales them by 1/w^2
    q = q - rigid @ (rigid.T @ (M @ q))
    gram = q.T @ (M @ q)
    lam, u = np.linalg.eigh(0.5 * (gram + gram.T))
    keep = lam > 1e-8  # what is left of the computed rigid vectors is rounding
    V = q @ (u[:, keep] / np.sqrt(lam[keep]))
    A = V.T @ (K @ V)
    w2, y = np.linalg.eigh(0.5 * (A + A.T))
    return w2[:k], V @ y[:, :k]


def polish(K, M, w2: np.ndarray, q: np.ndarray, floor: float = 0.0, options: SolverOptions = DEFAULT_OPTIONS) -> None:
    """Refine each pair in place by shift-invert about its own value: y = (K - w^2 M)^-1 M q.

    ``w^2 += q'My / y'My``. The inverse form resolves the higher modes only relative to the first
    one; this brings every mode to the assembly floor. Stops once the step is below rounding.
    Modes at or below ``floor`` (the assembly's rounding, rad^2/s^2) are left as they are: their
    shifted matrix is singular to rounding.
    """
    for k in range(w2.size):
        if w2[k] <= floor:
            continue
        for _ in range(options.fem_polish_iter):
            try:
                lu_k = spla.splu((K - w2[k] * M).tocsc())
            except RuntimeError:  # exactly singular: w2[k] is an eigenvalue to rounding
                break
            y = lu_k.solve(M @ q[:, k])
            yMy = float(y @ (M @ y))
            if not (np.isfinite(yMy) and yMy > 0):
                break
            step = float(q[:, k] @ (M @ y)) / yMy
            w2[k] += step
            q[:, k] = y / math.sqrt(yMy)
            if abs(step) <= 4 * np.finfo(float).eps * abs(w2[k]):
                break


def _check_polished(estimate: np.ndarray, polished: np.ndarray) -> None:
    """Refuse a polish that left its mode: each value must stay nearer its own estimate than its neighbours'.

    Shift-invert polishing converges to the eigenvalue nearest its start. When the inverse form
    resolved a higher mode too poorly (an ill-conditioned assembly), the polish lands on a
    neighbouring mode: a mode is then duplicated and another one missed. That is detected here
    (halfway to the neighbouring estimates) and reported as ill-conditioning, never returned.
    """
    p = np.sort(polished)
    n = estimate.size
    # a repeated root (equal flatwise and edgewise stiffness, no twist) is one estimate: its copies
    # may land anywhere in the cluster, so the bounds are halfway to the nearest *other* estimate
    same = _REPEATED * max(float(np.max(np.abs(estimate))), 1e-300)
    for k in range(n):
        below = estimate[estimate < estimate[k] - same]
        above = estimate[estimate > estimate[k] + same]
        lo = 0.5 * (below[-1] + estimate[k]) if below.size else -np.inf
        if above.size:
            hi = 0.5 * (estimate[k] + above[0])
        else:
            hi = estimate[k] + (0.5 * (estimate[k] - below[-1]) if below.size else abs(estimate[k]))
        if not lo <= p[k] <= hi:
            raise InputError(
                f"radius: the finite-element model is too ill-conditioned to resolve elastic mode {k + 1} "
                f"(segment lengths too unequal: its polishing jumped to another mode); merge stations "
                f"or use mykl.solve", field="radius")


#: largest model whose count may fall back on the dense pivoted factorization (about a second)
DENSE_COUNT_LIMIT = 1500
#: estimates closer than this (relative to the largest) are one repeated root: the inverse form
#: separates the copies of a double root only by its rounding (~1e-12 of the shift's scale)
_REPEATED = 1e-8


def _check_complete(K, M, w2: np.ndarray, modes: int) -> None:
    """Refuse a mode set that misses or repeats a mode: exactly ``modes`` eigenvalues lie below the top one.

    The count of eigenvalues of ``K q = w^2 M q`` below a trial ``sigma`` is the number of negative
    eigenvalues of ``K - sigma M`` (Sylvester's law of inertia, `mykl.inertia`: a banded
    ``L D L^T``, linear in the model's size), so a skipped or duplicated mode, which an
    ill-conditioned assembly can produce, is caught before it is returned, at any size. A count
    the banded factorization leaves undecided (an unstable growth in a model above
    ``DENSE_COUNT_LIMIT`` free dofs, too large for the dense one) checks nothing.
    """
    if not w2.size or w2[-1] <= 0:
        return
    below = negative_eigenvalues(K - w2[-1] * (1.0 + 1e-6) * M, DENSE_COUNT_LIMIT)
    if below is not None and below > modes:
        # the top mode is repeated beyond the modes asked for (a double root split by the cut):
        # then exactly the modes below the top cluster lie below it
        in_top = int(np.count_nonzero(w2 >= w2[-1] * (1.0 - _REPEATED)))
        if negative_eigenvalues(K - w2[-1] * (1.0 - 1e-6) * M, DENSE_COUNT_LIMIT) == modes - in_top:
            return
    if below is not None and below != modes:
        raise InputError(
            f"radius: the finite-element model is too ill-conditioned to resolve its modes (the count of "
            f"eigenvalues finds {below} below mode {modes}, not {modes}); merge stations or use mykl.solve",
            field="radius")


def lowest_modes(K, M, modes: int, shift: float, rigid: np.ndarray, floor: float = 0.0,
                 options: SolverOptions = DEFAULT_OPTIONS,
                 known_w2: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``modes`` eigenpairs of ``K q = w^2 M q`` on the free dofs: (w^2 ascending, q (n_free, modes)).

    Parameters
    ----------
    K : scipy.sparse matrix
        Stiffness on the free dofs.
    M : scipy.sparse matrix
        Mass on the free dofs.
    modes : int
        Number of modes.
    shift : float
        A positive w^2 of the order of the lowest elastic one, rad^2/s^2.
    rigid : numpy.ndarray
        (n_free, n_known) exact eigenvectors known before the solve, possibly none: the rigid-body
        vectors (null vectors of K) first, then any with a known nonzero w^2.
    floor : float
        The assembly's rounding of w^2 (rad^2/s^2): modes below it are not polished.
    options : SolverOptions
        Dense limit and polishing steps.
    known_w2 : numpy.ndarray, optional
        (n_known,) the w^2 of the known vectors, rad^2/s^2 (default all 0: rigid-body modes). The
        other modes are solved in the subspace mass-orthogonal to all of them and merged by value.
    """
    mi = mass_dofs(M)
    if modes > mi.size:
        raise InputError(f"modes: the finite-element model has only {mi.size} mass degrees of freedom; "
                         f"ask for modes <= {mi.size} or add stations", field="modes", value=modes)
    n_r = rigid.shape[1]
    known_w2 = np.zeros(n_r) if known_w2 is None else np.asarray(known_w2, dtype=float)
    if n_r:
        gram = rigid.T @ (M @ rigid)
        rigid = rigid @ np.linalg.inv(np.linalg.cholesky(gram)).T  # M-orthonormal
    # a known w^2 > 0 may lie above the modes asked for: solve for as many others as there are
    n_el = min(modes - min(int(np.count_nonzero(known_w2 == 0.0)), modes), mi.size - n_r)
    w2_el, q_el = np.zeros(0), np.zeros((K.shape[0], 0))
    if n_el > 0:
        lu = spla.splu((K + shift * M).tocsc())
        w2_el, q_el = _inverse_eigs(K, M, n_el, shift, lu, mi, rigid, options)
        if w2_el.size < n_el:  # pragma: no cover - the Ritz subspace always holds them
            raise RuntimeError("fem: the eigen-solve lost elastic modes")
        w2_el, q_el = w2_el[:n_el].copy(), q_el[:, :n_el].copy()
        estimate = np.sort(w2_el)
        polish(K, M, w2_el, q_el, floor, options)
        _check_polished(estimate, w2_el)
    w2 = np.concatenate([known_w2, w2_el])
    order = np.argsort(w2, kind="stable")[:modes]  # the rigid modes first, then by value
    _check_complete(K, M, w2[order], modes)
    return w2[order], np.concatenate([rigid, q_el], axis=1)[:, order]
