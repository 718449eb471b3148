"""Solving the assembled lumped blade (`mykl.eigen.LumpedSystem`): its lowest eigenpairs, certified.

Below `DENSE_LIMIT` moving unknowns the massless unknowns are condensed out exactly and the dense
symmetric problem is solved by LAPACK; above, a banded shift-invert Lanczos iteration is refined to
full accuracy (`mykl.eigen_energy.refine`) and checked by the Sylvester count
(`mykl.eigen.LumpedSystem.count_below`). Every root is then polished and checked by `certify`:
Rayleigh quotients summed segment by segment, exact rigid modes, a rounding bound against
`ACCURACY`, and the accurate residual of every elastic mode against `RESIDUAL_LIMIT` (dense vectors
that miss it are refined and certified again); a root that misses the accuracy raises `Unresolved`,
and the transfer-matrix search answers. `certify` is the one home of these rules, for one speed and
for the stacked speeds of a fan (`mykl.eigen_speeds`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .blade import Blade
from .checks import RPM_TO_RAD_S
from .eigen import _DOF_NAMES, LumpedSystem
from .eigen_energy import energies_and_forces, refine, total_energy
from .errors import InputError
from .options import DEFAULT_OPTIONS, SolverOptions, same_root

#: the eigen path answers only when every root's rounding bound is below this fraction of it; otherwise
#: the transfer-matrix search polishes its roots (a warm start from them). The energies' bound grows only
#: linearly with the stations (they are summed from the segments' deformations, `mykl.eigen_energy`);
#: the eigenvectors of the dense path carry the rounding of the stiffness matrix, which grows like the
#: fourth power of the stations, and those of the banded path are refined until they do not (certified to
#: this accuracy at 5000 stations). Near-rigid modes of very stiff blades or very slow rotation can still
#: miss it: the transfer search then answers.
ACCURACY = 1e-10

#: above this many moving-mass unknowns the banded Lanczos path replaces the dense condensed problem
DENSE_LIMIT = 400

#: the dense path's vectors are refined (`mykl.eigen_energy.refine`) when an elastic mode's accurate residual
#: ``|K x - w^2 M x|`` exceeds this fraction of ``|K x|``: the condensation of a blade whose segment stiffnesses
#: span many decades (a segment a ten-thousandth of its neighbours) can leave vectors whose error the
#: second-order estimate of `_vector_error` does not see (smooth blades stay below 1e-7 up to 100 stations)
RESIDUAL_LIMIT = 1e-6

@dataclass(frozen=True, eq=False)
class Eigenpairs:
    """Lowest eigenpairs of a `LumpedSystem`: ``w2`` (k,) rad^2/s^2 and ``x`` (n, k) scaled unknowns,
    mass-normalised (``x^T M_scaled x = 1``)."""

    w2: np.ndarray
    x: np.ndarray


def _reference_w2(blade: Blade, rpm: float) -> float:
    """A reference w^2 (rad^2/s^2) for the blade: rotation plus a beam-bending estimate."""
    from .solver import frequency_scale

    return frequency_scale(blade, rpm * RPM_TO_RAD_S)


def massless(system: LumpedSystem) -> np.ndarray:
    """Indices of the unknowns that carry no mass (condensed out exactly), ascending."""
    moving = np.zeros(system.n, dtype=bool)
    moving[system.massive] = True
    return np.flatnonzero(~moving)


def _condensed(K: np.ndarray, b: np.ndarray, K_ba: np.ndarray, per_station: int) -> np.ndarray:
    """``K_bb^-1 K_ba``: the massless unknowns ``b``'s static response to the moving ones (``K_ba`` their
    coupling, rows ``b`` of ``K``, Fortran-ordered: LAPACK then reads it without a copy).

    ``K_bb``, the massless unknowns' stiffness, is banded: a segment couples the unknowns of two adjacent
    stations, so with at most ``per_station`` massless unknowns at a station (ordered station by station)
    its bandwidth is at most ``2 per_station - 1`` (tridiagonal for the slopes of a flatwise or edgewise
    blade), and only its diagonals are gathered from ``K``. For a blade that is not statically unstable it
    is positive definite: a banded Cholesky solve (LAPACK ``ptsv`` or ``pbsv``, cost linear in the stations)
    answers; otherwise the general solve does.
    """
    import scipy.linalg.lapack as lapack

    nb = b.size
    if nb == 0:
        return np.zeros(K_ba.shape)
    u = min(2 * per_station - 1, nb - 1)
    if nb > 1:  # LAPACK's ptsv takes no empty off-diagonal
        if u <= 1:
            _, _, R, info = lapack.dptsv(K[b, b], K[b[:-1], b[1:]], K_ba)
        else:
            band = np.zeros((u + 1, nb))
            for k in range(u + 1):
                band[u - k, k:] = K[b[:nb - k], b[k:]]
            _, R, info = lapack.dpbsv(band, K_ba)
        if info == 0:
            return R
    return np.linalg.solve(K[np.ix_(b, b)], K_ba)


def lowest_pairs(K: np.ndarray, a: np.ndarray, b: np.ndarray, select: dict, per_station: int,
                 mass: np.ndarray | None = None, M_aa: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The lowest eigenpairs of ``K x = w^2 M x`` with the unknowns ``b`` massless: ``(w2 (k,), x (n, k))``.

    The massless unknowns are condensed out exactly (`_condensed`; at most ``per_station`` of them at a
    station), and the moving ones ``a`` carry the diagonal ``mass`` or the block ``M_aa`` (reduced by
    `_reduce_mass`). The condensed symmetric problem is solved by LAPACK ``syevr`` on its lower triangle
    (as `scipy.linalg.eigh`), ``select`` ``{"subset_by_index": (lo, hi)}`` or ``{"subset_by_value": (lo, hi)}``
    (``lo < w2 <= hi``). ``x`` is mass-normalised (``x^T M x = 1``).
    """
    import scipy.linalg.lapack as lapack

    K_a = K.take(a, axis=0)
    K_ab = K_a.take(b, axis=1)
    R = _condensed(K, b, K_ab.T, per_station)  # K_ab^T (= K_ba, K symmetric) is Fortran-ordered
    K_c = K_a.take(a, axis=1)
    K_c -= K_ab @ R
    if M_aa is None:
        s = 1.0 / np.sqrt(mass)
        A = K_c * s
        A *= s[:, None]
        S = None
    else:
        A, S = _reduce_mass(K_c, M_aa)
    if "subset_by_index" in select:
        lo, hi = select["subset_by_index"]
        w2, u, found, _, info = lapack.dsyevr(A, compute_v=1, range="I", lower=1, il=lo + 1, iu=hi + 1,
                                              overwrite_a=1)
    else:
        lo, hi = select["subset_by_value"]
        w2, u, found, _, info = lapack.dsyevr(A, compute_v=1, range="V", lower=1, vl=lo, vu=hi, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"LAPACK syevr failed (info = {info}) on the condensed problem")
    w2, u = w2[:found], u[:, :found]
    x = np.empty((K.shape[0], w2.size))
    x_a = u * s[:, None] if S is None else S @ u
    x[a] = x_a
    x[b] = -R @ x_a
    return w2, x


def _dense(system: LumpedSystem, select: dict) -> Eigenpairs:
    a, b = system.massive, massless(system)
    per_station = int(np.bincount(system.free[b] // system.per_station).max(initial=0))
    if system.diagonal_mass:
        w2, x = lowest_pairs(system.K_scaled, a, b, select, per_station, mass=system.mass_diagonal[a])
    else:
        w2, x = lowest_pairs(system.K_scaled, a, b, select, per_station, M_aa=system.M_scaled[np.ix_(a, a)])
    return Eigenpairs(w2=w2, x=x)


def mass_coordinates(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The principal coordinates of a symmetric positive semi-definite mass matrix ``M`` (scaled units).

    Returns ``mu`` (p,), ``V`` (p, p) with ``M = V diag(mu) V^T``, and ``moving`` (p,) bool: the
    coordinates ``y = V^T x`` with ``mu > 1e-12 max(mu)`` carry inertia; the others are massless
    (a point mass at a distance, whose own inertia is not given) and are condensed out exactly.
    """
    mu, V = np.linalg.eigh(M)
    return mu, V, mu > 1e-12 * mu.max()


def _reduce_mass(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pencil ``(K, M)`` (M symmetric positive semi-definite, no zero row) as a standard problem.

    With ``M = V diag(mu) V^T``, the coordinates ``y = V^T x`` whose ``mu`` vanishes (relative to
    the largest, 1e-12: a point mass at a distance, whose own inertia is not given) are massless
    and condensed out exactly; the others are scaled by ``mu^-1/2``. ``K`` may be a stack
    (..., n, n) sharing ``M``. Returns ``A`` (the standard symmetric problem on the moving
    coordinates, (..., p, p)) and ``S`` (..., n, p) with ``x = S u`` for its eigenvectors ``u``
    (then ``x^T M x = u^T u``).
    """
    mu, V, moving = mass_coordinates(M)
    Kt = V.T @ K @ V
    p, q = np.flatnonzero(moving), np.flatnonzero(~moving)
    K_qp = Kt[..., q[:, None], p]
    R = np.linalg.solve(Kt[..., q[:, None], q], K_qp)
    s = 1.0 / np.sqrt(mu[p])
    A = (Kt[..., p[:, None], p] - np.swapaxes(K_qp, -1, -2) @ R) * np.outer(s, s)
    T = np.zeros(K.shape[:-2] + (mu.size, p.size))
    T[..., p, :] = np.diag(s)
    T[..., q, :] = -R * s
    return 0.5 * (A + np.swapaxes(A, -1, -2)), V @ T


def _banded(system: LumpedSystem, k: int, sigma: float) -> tuple[Eigenpairs, np.ndarray]:
    """Lowest k eigenpairs by shift-invert Lanczos on the banded K, refined to full accuracy
    (`mykl.eigen_energy.refine`); cost linear in the stations. Returns the pairs and the bound on
    the error left in their w^2 (the refinement's last change)."""
    import scipy.sparse.linalg as spla

    n = system.n
    K = system.sparse_scaled()
    M = system.sparse_mass_scaled()
    lu = spla.splu((K - sigma * M).tocsc(), permc_spec="NATURAL")
    op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    v0 = np.sqrt(system.mass_diagonal) + 1e-3  # deterministic start vector
    _, x = spla.eigsh(K, k=k + 1, M=M, sigma=sigma, OPinv=op, v0=v0, tol=0.0, which="LM")
    w2, x, change = refine(system, x, lu.solve, 0.1 * ACCURACY)
    # the k pairs are the k lowest: exactly k roots below the middle of the gap to the next (Sylvester)
    try:
        below = system.count_below(math.sqrt(max(0.5 * (w2[k - 1] + w2[k]), 0.0)))
    except ArithmeticError:
        below = -1
    if below != k:
        raise Unresolved(np.maximum(w2[:k], 0.0))
    return Eigenpairs(w2=w2[:k], x=x[:, :k]), change[:k]


def _refined(system: LumpedSystem, pairs: Eigenpairs, estimate: np.ndarray) -> tuple[Eigenpairs, np.ndarray]:
    """Dense pairs whose vectors `certify` found rough, refined by residual corrections on a dense
    factorisation of ``K - sigma M`` (`mykl.eigen_energy.refine`); returns them and the refinement's last
    change, the bound on the error left in w^2. A shifted matrix singular to rounding (stiffnesses and masses
    spanning the whole floating-point range) cannot refine: `Unresolved` (with ``estimate``) hands the roots on."""
    import warnings

    import scipy.linalg

    sigma = -0.01 * _reference_w2(system.analysed, system.rpm)  # the banded path's shift, below every root
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("error", scipy.linalg.LinAlgWarning)
            lu = scipy.linalg.lu_factor(system.K_scaled - sigma * system.M_scaled, check_finite=False)
            w2, x, change = refine(system, np.array(pairs.x), lambda R: scipy.linalg.lu_solve(lu, R), 0.1 * ACCURACY)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError, scipy.linalg.LinAlgWarning):
        raise Unresolved(estimate) from None
    return Eigenpairs(w2=w2, x=x), change


def eigenpairs(system: LumpedSystem, modes: int | None = None, w2_range: tuple[float, float] | None = None,
               options: SolverOptions = DEFAULT_OPTIONS) -> Eigenpairs:
    """The ``modes`` lowest eigenpairs (or those with ``lo < w2 <= hi``) of the lumped system.

    Dense condensed problem below `DENSE_LIMIT` moving-mass unknowns, banded Lanczos above.
    Eigenvalues are polished by the Rayleigh quotient summed segment by segment (`certify`),
    which keeps the low roots accurate relative to themselves. Dense vectors whose accurate residual
    exceeds `RESIDUAL_LIMIT` are refined (`_refined`) and certified again. Rigid modes (`rigid_modes`)
    are exactly zero; a root below the rounding level of the energies raises `Unresolved`.
    """
    n_free = system.massive.size
    delta = options.rigid_threshold(system.analysed, system.rpm * RPM_TO_RAD_S)  # relative to the rotation
    vector_error = None
    if w2_range is not None:
        lo, hi = w2_range
        pairs = _dense(system, {"subset_by_value": (lo if lo > 0 else -delta, hi)})
    elif n_free > DENSE_LIMIT and modes + 1 < n_free // 2:
        pairs, vector_error = _banded(system, modes, -0.01 * _reference_w2(system.analysed, system.rpm))
    else:
        pairs = _dense(system, {"subset_by_index": (0, modes - 1)})
    rigid = [rigid_modes(system) if (w2_range is None or w2_range[0] <= 0) else np.zeros((system.n, 0))]
    speed = (system.elements[None], np.array([system.omega2]), system.tension_scaled[None])
    c = certify(system, pairs.w2[None], pairs.x[None], *speed, rigid, np.array([delta]), options.repeat_tol,
                None if vector_error is None else vector_error[None])
    if c.rough[0]:
        pairs, vector_error = _refined(system, pairs, c.estimate[0])
        c = certify(system, pairs.w2[None], pairs.x[None], *speed, rigid, np.array([delta]), options.repeat_tol,
                    vector_error[None])
    if c.unstable[0]:
        raise InputError("blade: the blade is statically unstable at this speed (negative w^2 modes); "
                         "check the stiffnesses and the hinge offset", field="blade", value=system.blade.name)
    if c.unresolved[0]:
        raise Unresolved(c.estimate[0])
    w2, x = c.w2[0], c.x[0]
    w2.setflags(write=False)
    x.setflags(write=False)
    return Eigenpairs(w2=w2, x=x)


@dataclass(frozen=True, eq=False)
class Certified:
    """What `certify` makes of the eigenpairs of S speeds (leading axis S).

    Attributes
    ----------
    w2 : numpy.ndarray
        shape (S, k): the Rayleigh quotients, ascending, rad^2/s^2 (scaled problem), rigid modes exactly 0
    x : numpy.ndarray
        shape (S, n, k): their vectors
    unstable : numpy.ndarray
        shape (S,), bool: a negative elastic root (the blade is statically unstable at that speed)
    unresolved : numpy.ndarray
        shape (S,), bool: a root whose rounding bound exceeds `ACCURACY` of it
    rough : numpy.ndarray
        shape (S,), bool: an elastic mode whose accurate residual exceeds `RESIDUAL_LIMIT` (its vectors need
        refining before the roots can be trusted; checked only when no ``vector_error`` is given)
    estimate : numpy.ndarray
        shape (S, k): the w^2 estimates an unresolved speed hands on
    """

    w2: np.ndarray
    x: np.ndarray
    unstable: np.ndarray
    unresolved: np.ndarray
    rough: np.ndarray
    estimate: np.ndarray


def certify(system: LumpedSystem, raw: np.ndarray, x: np.ndarray, elements: np.ndarray, omega2: np.ndarray,
            tension: np.ndarray, rigid: list[np.ndarray], delta: np.ndarray, repeat_tol: float,
            vector_error: np.ndarray | None = None) -> Certified:
    """Polish and check eigenpairs at one or many speeds (leading axis S): the rules of `eigenpairs`.

    ``raw`` (S, k) the eigensolver's w^2 and ``x`` (S, n, k) its vectors; ``elements``, ``omega2`` (S,),
    ``tension`` each speed's (see `total_energy`); ``rigid[s]`` (n, r) the exact rigid modes
    (`rigid_modes`) that replace the lowest r roots; ``delta`` (S,) the rigid threshold, rad^2/s^2;
    ``vector_error`` (S, k) a bound on the w^2 error from the vectors' (default: `_vector_error`, and the
    accurate residual ``|K x - w^2 M x| / |K x|`` of every elastic mode is checked against `RESIDUAL_LIMIT`).
    """
    x = np.array(x)
    Mx = system.mass_product(x)
    mass = np.einsum("snk,snk->sk", x, Mx)
    if vector_error is None:
        energy, rounding, Kx = energies_and_forces(system, elements, omega2, tension, x)
        w2 = energy / mass
        residual2 = relative_residual2(Kx, Mx, w2).tolist()
        vector_error = [None] * len(rigid)
    else:
        energy, rounding = total_energy(elements, system, omega2, tension, x)
        w2 = energy / mass
        residual2, vector_error = [None] * len(rigid), vector_error.tolist()
    ranks = [min(modes.shape[1], w2.shape[1]) for modes in rigid]
    rows = zip(raw.tolist(), w2.tolist(), (rounding / mass).tolist(), residual2, vector_error, ranks, delta.tolist())
    judged = [_judged(*row, repeat_tol) for row in rows]
    for s, (modes, r, j) in enumerate(zip(rigid, ranks, judged)):
        x[s, :, :r] = modes[:, :r]
        if j.order != sorted(j.order):
            x[s] = x[s][:, j.order]
    w2 = np.array([j.w2 for j in judged]).reshape(w2.shape)
    return Certified(w2=w2, x=x, unstable=np.array([j.unstable for j in judged], dtype=bool),
                     unresolved=np.array([j.unresolved for j in judged], dtype=bool),
                     rough=np.array([j.rough for j in judged], dtype=bool),
                     estimate=np.array([j.estimate for j in judged]).reshape(w2.shape))


def relative_residual2(Kx: np.ndarray, Mx: np.ndarray, w2: np.ndarray) -> np.ndarray:
    """``|K x - w^2 M x|^2 / |K x|^2`` of each mode, the accurate residual relative to the forces, squared, that
    `_judged` holds against `RESIDUAL_LIMIT`: ``Kx`` and ``Mx`` (..., n, k) with the modes last, ``w2`` (..., k)."""
    r = Kx - Mx * w2[..., None, :]
    return np.einsum("...nk,...nk->...k", r, r) / np.maximum(np.einsum("...nk,...nk->...k", Kx, Kx), 1e-300)


class Judgement(NamedTuple):
    """`_judged`'s verdict on one speed: ``w2`` its values in ascending order, ``order`` the stable order of
    its columns, the flags of `Certified` and ``estimate`` the w^2 an unresolved speed hands on."""

    w2: list
    order: list
    unstable: bool
    unresolved: bool
    rough: bool
    estimate: list


def _judged(raw: list, w2: list, rounding: list, residual2: list | None, vector_error: list | None,
            r: int, delta: float, repeat_tol: float) -> Judgement:
    """The rules of `certify` at one speed, on its k values (plain floats: k is a handful).

    ``w2`` the Rayleigh quotients, ``rounding`` their rounding bounds (relative to the modal masses),
    ``residual2`` the squared relative residuals (None: not checked), ``vector_error`` the bound from the
    vectors (None: `_vector_error`). The lowest ``r`` (the rigid modes' count) are exact zeros.
    """
    k = len(w2)
    vec = _vector_error(raw, w2, repeat_tol) if vector_error is None else vector_error
    err = [a + b for a, b in zip(rounding, vec)]
    w2 = [0.0] * r + w2[r:]
    elastic = range(r, k)
    unstable = any(w2[i] < -max(err[i], delta) for i in elastic)
    unresolved = any(err[i] > ACCURACY * abs(w2[i]) for i in elastic)
    rough = residual2 is not None and any(w2[i] > delta and residual2[i] > RESIDUAL_LIMIT**2 for i in elastic)
    estimate = [0.0] * r + [max(v, 0.0) for v in w2[r:]]
    w2 = [0.0 if abs(v) <= delta else v for v in w2]  # the rigid-mode rule of `SolverOptions.rigid_threshold`
    order = sorted(range(k), key=w2.__getitem__)  # stable: equal values keep their order
    return Judgement([w2[i] for i in order], order, unstable, unresolved, rough, estimate)


def _vector_error(raw: list, w2: list, repeat_tol: float) -> list:
    """Bound on the Rayleigh quotients' error from the eigenvectors' (second order: ``e^2 / gap``), one speed.

    ``raw`` are the eigensolver's eigenvalues, ``w2`` the Rayleigh quotients (k floats): their difference
    measures the solver's error ``e``, and the eigenvector's error is ``e / gap`` to the nearest other
    root. Two roots equal to ``repeat_tol`` *of themselves* are one eigenspace, whose basis does not
    matter; roots that are merely small beside the largest are not (the near-rigid flap and lag of a
    hinged blade turning very slowly: their vectors mix, and the mixing is what the gap between them
    measures). A root with no other distinct root beside it takes itself (or the rounding floor) as the gap.
    """
    size = [abs(v) for v in w2]
    floor = max(1e-300 * max(size, default=0.0), 1e-300)  # a gap never 0 (a lone rigid root: w2 = 0 exactly)
    out = []
    for i, (e, v) in enumerate(zip(raw, w2)):
        gaps = [abs(u - v) for u in w2 if not same_root(u, v, repeat_tol)]
        gap = min(gaps) if gaps else max(size[i], floor)
        out.append((e - v) ** 2 / gap)
    return out


class Unresolved(ArithmeticError):
    """Roots the assembled problem does not resolve to `ACCURACY` (``args[0]``: its estimates of
    omega^2, rad^2/s^2); the transfer path polishes them."""


def rigid_modes(system: LumpedSystem) -> np.ndarray:
    """Exact zero-frequency modes (n, r), scaled unknowns, mass-normalised.

    A blade whose root slope is free with no spring (an ideal hinge), at rest (or turning so
    slowly that Omega^2 vanishes to rounding), flaps and lags rigidly about its hinge; with the
    hinge on the axis it lags rigidly at any speed (the in-plane rotation of the whole rotor).
    Rigid rotation bends no segment, and the centrifugal stiffening of the lag about a hinge on
    the axis is exactly balanced by the Omega^2 of Eq. 29.
    """
    blade = system.analysed
    names = _DOF_NAMES[system.axis]
    at_rest = (system.rpm * RPM_TO_RAD_S) ** 2 == 0.0
    arm = blade.radius - blade.radius[0]
    cols = []
    for q in range(system.per_station // 2):
        defl, slope = names[2 * q], names[2 * q + 1]
        root_slope = int(system.station_dofs[0, 2 * q + 1])  # the root station's slope unknown, -1 if fixed
        if root_slope < 0 or system.spring[root_slope] != 0.0:
            continue
        if not (at_rest or (defl == "X" and blade.radius[0] == 0.0)):
            continue
        v = np.array([arm[st] if name == defl else (1.0 if name == slope else 0.0) for st, name in system.dofs])
        v = v * system.dof_scale
        mass = float(np.sum(system.mass_diagonal * v * v))
        if not system.diagonal_mass:
            mass = float(system.mass_form(v[:, None])[0])
        cols.append(v / math.sqrt(mass))
    return np.array(cols).T if cols else np.zeros((system.n, 0))
