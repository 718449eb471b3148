"""Count, bracket, refine: natural frequencies from an exact root count and a boundary residual.

The search used by the torsion and flap-lag-torsion analyses (`mykl.torsion`, `mykl.flt`),
written for any model that can evaluate, for a batch of trial ``w^2``:

* ``J(w^2)``, the exact number of natural frequencies below ``w`` (Wittrick-Williams: the
  number of negative pivots of the assembled dynamic stiffness, which for massless segments
  and lumped stations is the Sylvester inertia of ``K - w^2 M``); and
* ``g(w^2)``, a continuous residual of the root boundary condition that changes sign at every
  simple natural frequency.

The upper end of the search is grown until ``J`` reaches the number of modes asked for, every
mode ``k`` is isolated by bisection on ``J`` into an interval holding exactly one root, then each
isolated root is refined on ``g`` by a vectorised Anderson-Bjorck (safeguarded regula falsi)
iteration to machine precision. A root of multiplicity ``p`` (coincident frequencies) is an
interval where ``J`` jumps by ``p``: it is shrunk by the count alone to a few ulp, so nothing is
missed or duplicated, however close two roots are.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .errors import InputError
from .options import same_root

_EPS = np.finfo(float).eps

#: evaluate(w2, count) -> (g, J) for a 1-D array of trial w^2 (J may be None when count is False)
Evaluator = Callable[[np.ndarray, bool], tuple[np.ndarray, np.ndarray | None]]


class Memo:
    """Evaluations of (g, J) at trial w^2, remembered and kept sorted by w^2 so that brackets can share them."""

    def __init__(self, evaluate: Evaluator):
        self.evaluate = evaluate
        self.w2 = np.empty(0)
        self.g = np.empty(0)
        self.J = np.empty(0, dtype=int)

    def record(self, w2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Evaluate (g, J) at the trial ``w2`` and remember them."""
        w2 = np.atleast_1d(np.asarray(w2, dtype=float))
        g, J = self.evaluate(w2, True)
        J = np.asarray(J, dtype=int)
        self.w2 = np.concatenate([self.w2, w2])
        self.g = np.concatenate([self.g, g])
        self.J = np.concatenate([self.J, J])
        order = np.argsort(self.w2, kind="stable")
        self.w2, self.g, self.J = self.w2[order], self.g[order], self.J[order]
        return g, J

    def __call__(self, w2: np.ndarray) -> np.ndarray:
        return self.record(w2)[1]

    def at(self, x: float) -> tuple[float, int]:
        i = int(np.searchsorted(self.w2, x))
        return float(self.g[i]), int(self.J[i])


def refine(residual: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray, ga: np.ndarray,
           gb: np.ndarray, max_iter: int = 200) -> np.ndarray:
    """Roots of ``residual`` in brackets [a, b] with g(a) g(b) <= 0, to machine precision.

    Vectorised Anderson-Bjorck (a safeguarded regula falsi): every active bracket takes one step
    per call of ``residual`` (on the array of the active brackets' trial points). A step that would
    land outside the bracket, or a third step in a row on the same side, bisects instead, so the
    bracket always shrinks.
    """
    a, b, ga, gb = (np.array(v, dtype=float) for v in (a, b, ga, gb))
    root = np.where(ga == 0, a, np.where(gb == 0, b, np.nan))
    active = np.isnan(root)
    side = np.zeros(a.size, dtype=int)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        A, B, GA, GB = a[idx], b[idx], ga[idx], gb[idx]
        with np.errstate(all="ignore"):
            c = B - GB * (B - A) / (GB - GA)
        tol = 2 * _EPS * np.maximum(np.abs(B), 1e-300)
        done = (np.isfinite(c) & (np.abs(c - B) <= tol)) | (np.abs(B - A) <= 2 * tol)
        root[idx[done]] = B[done]
        active[idx[done]] = False
        keep = ~done
        idx, A, B, GA, GB, c = idx[keep], A[keep], B[keep], GA[keep], GB[keep], c[keep]
        if idx.size == 0:
            break
        bad = ~np.isfinite(c) | (c <= np.minimum(A, B)) | (c >= np.maximum(A, B)) | (np.abs(side[idx]) >= 3)
        c = np.where(bad, 0.5 * (A + B), c)
        gc = residual(c)
        root[idx[gc == 0]] = c[gc == 0]
        active[idx[gc == 0]] = False
        same = np.sign(gc) == np.sign(GB)
        with np.errstate(all="ignore"):
            shrink = 1.0 - gc / GB
        shrink = np.where(np.isfinite(shrink) & (shrink > 0), shrink, 0.5)
        a[idx] = np.where(same, A, B)
        ga[idx] = np.where(same, np.where(bad, GA, GA * shrink), GB)
        b[idx], gb[idx] = c, gc
        s = side[idx]
        side[idx] = np.where(bad, 0, np.where(same, np.maximum(s, 0) + 1, np.minimum(s, 0) - 1))
    root[active] = b[active]
    return root


def _brackets(memo: Memo, k_first: int, k_last: int) -> list[tuple[float, float]]:
    """Intervals (lo, hi) with J(lo) <= k - 1 < k <= J(hi), each holding one root or one multiple root."""
    for _ in range(400):
        out, pending = [], []
        for k in range(k_first, k_last + 1):
            lo = memo.w2[np.flatnonzero(memo.J <= k - 1)].max()
            hi = memo.w2[np.flatnonzero(memo.J >= k)].min()
            jump = memo.at(hi)[1] - memo.at(lo)[1]
            if jump == 1 or hi - lo <= 8 * _EPS * abs(hi):
                out.append((lo, hi))
            else:
                pending.append(0.5 * (lo + hi))
        if not pending:
            return out
        memo(np.unique(pending))
    raise RuntimeError("root isolation did not converge")  # pragma: no cover - bounded by float resolution


def lowest_roots(evaluate: Evaluator, modes: int, scale: float, available: int) -> np.ndarray:
    """The ``modes`` lowest natural frequencies w^2 (rad^2/s^2), ascending; rigid modes exactly 0.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(w2, count) -> (g, J)`` for a 1-D array of trial w^2 (see the module docstring;
        ``J`` is needed only when ``count`` is True).
    modes : int
        How many of the lowest modes.
    scale : float
        A reference w^2 of the model (rad^2/s^2): the search starts there, and roots within
        ``1e-10 scale`` of zero are rigid-body modes (w = 0 exactly).
    available : int
        How many natural frequencies the lumped model has.
    """
    if modes > available:
        raise InputError(f"modes: the lumped model has only {available} natural frequenc"
                         f"{'y' if available == 1 else 'ies'}; ask for modes <= {available} or add stations",
                         field="modes", value=modes)
    memo = Memo(evaluate)
    delta = 1e-10 * scale
    j_neg, j_pos = memo(np.array([-delta, delta]))
    if j_neg > 0:
        raise InputError("blade: the blade is statically unstable at this speed (modes with w^2 < 0); check the "
                         "stiffnesses, the inertias (I_lag < I_flap makes the propeller moment destabilising) and "
                         "the pitch", field="blade")
    hi = scale
    while memo(np.array([hi]))[0] < modes:
        hi *= 4.0
        if hi > 1e300:  # pragma: no cover - `available` bounds the count
            raise RuntimeError("no upper bound for the frequency search")
    out = np.zeros(modes)
    first = int(j_pos) + 1
    if first > modes:
        return out
    memo(delta + (hi - delta) * np.linspace(0.0, 1.0, 4 * (modes - first + 1) + 2)[1:-1] ** 2)
    brackets = _brackets(memo, first, modes)
    lo = np.array([b[0] for b in brackets])
    up = np.array([b[1] for b in brackets])
    roots = 0.5 * (lo + up)
    simple = np.array([memo.at(u)[1] - memo.at(v)[1] == 1 for v, u in brackets])
    if simple.any():
        g_lo = np.array([memo.at(x)[0] for x in lo[simple]])
        g_up = np.array([memo.at(x)[0] for x in up[simple]])
        roots[simple] = refine(lambda x: evaluate(x, False)[0], lo[simple], up[simple], g_lo, g_up)
    out[first - 1:] = roots
    return out


def repeat_ranks(w2: np.ndarray, repeat_tol: float) -> np.ndarray:
    """Position of each root within its run of repeated roots in ascending ``w2``: 0, 1, ... (consecutive
    roots that are one root, `mykl.options.same_root`: equal to ``repeat_tol`` of themselves)."""
    values = np.asarray(w2, dtype=float).tolist()
    rank = np.zeros(len(values), dtype=int)
    for i in range(1, len(values)):
        if same_root(values[i - 1], values[i], repeat_tol):
            rank[i] = rank[i - 1] + 1
    return rank


def null_vectors(blocks: np.ndarray, rank: np.ndarray) -> np.ndarray:
    """Right null vectors of square root-condition blocks (N, d, d); the i-th member of a repeated root
    (``rank`` from `repeat_ranks`) takes the i-th smallest singular vector, so a group spans its eigenspace."""
    _, _, vh = np.linalg.svd(blocks)
    d = vh.shape[-1]
    return vh[np.arange(blocks.shape[0]), d - 1 - np.minimum(rank, d - 1), :]


def back_substitute(states: list[np.ndarray], factors: list[np.ndarray], c: np.ndarray) -> np.ndarray:
    """States at every station (N, n_st, D), tip first, from the root combination ``c`` of the carried columns.

    ``states[i]`` are the orthonormalised columns at station i (tip first) and ``factors[i - 1]`` the
    R factor taken at station i, so the combination one station outboard is ``R^-1 c``.
    """
    out = np.empty((c.shape[0], len(states), states[0].shape[1]))
    for i in range(len(states) - 1, -1, -1):
        out[:, i, :] = np.einsum("nij,nj->ni", states[i], c)
        if i > 0:
            c = np.linalg.solve(factors[i - 1], c[..., None])[..., 0]
    return out
