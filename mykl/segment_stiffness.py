"""The stiffness matrices of the lumped blade's segments, from their transfer (field) matrices.

A massless segment's exact static relation is its field matrix ``F`` (`mykl.transfer`), carrying the
inboard state ``[f_in, d_in] = F [f_out, d_out]`` (forces ``f``, displacements ``d``); solved for the
end forces it is the segment's stiffness matrix, the element that `mykl.eigen` assembles (the
relations are written out in the module text of `mykl.eigen`).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .transfer import _LAYOUT

__all__ = ["segment_matrices"]


def segment_matrices(fields: np.ndarray, dim: int) -> np.ndarray:
    """Segment stiffness matrices from (scaled) field matrices, root-first dof order.

    ``fields`` (..., D, D) carry the state from a segment's outer (tip-side) end to its inner
    end. Returns (..., 2d, 2d) with d = D/2 displacement unknowns per end, ordered
    ``[d_in, d_out]``; rows are the station equilibrium contributions (see the module text).
    """
    fr, dr = _force_disp(dim)
    F_df, F_dd, F_ff, F_fd = (_block(fields, rows, cols) for rows, cols in ((dr, fr), (dr, dr), (fr, fr), (fr, dr)))
    A_inv = _inverse(F_df)
    K_oo = -A_inv @ F_dd
    K_oi = A_inv
    K_io = F_fd + F_ff @ K_oo
    K_ii = F_ff @ A_inv
    d = dim // 2
    E = np.empty(fields.shape[:-2] + (2 * d, 2 * d))
    np.negative(K_ii, out=E[..., :d, :d])
    np.negative(K_io, out=E[..., :d, d:])
    E[..., d:, :d] = K_oi
    E[..., d:, d:] = K_oo
    E = E + np.swapaxes(E, -1, -2)  # (E + E^T) / 2: symmetric exactly
    E *= 0.5
    return E


#: the signs of the adjugate of a 2x2 matrix, ``[[d, -b], [-c, a]]`` for ``[[a, b], [c, d]]``
_ADJUGATE_SIGNS = np.array([[1.0, -1.0], [-1.0, 1.0]])
_ADJUGATE_SIGNS.setflags(write=False)


def _inverse(A: np.ndarray) -> np.ndarray:
    """The inverses of the stacked square matrices ``A`` (..., d, d): for d = 2 (a flatwise or edgewise segment's
    flexibility) the adjugate over the determinant, a few elementwise operations instead of a batched LAPACK call;
    the coupled and flap-lag-torsion blocks by `numpy.linalg.inv`."""
    if A.shape[-1] != 2:
        return np.linalg.inv(A)
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    adjugate = np.swapaxes(A[..., ::-1, ::-1], -1, -2) * _ADJUGATE_SIGNS
    adjugate /= det[..., None, None]
    return adjugate


@cache
def _force_disp(dim: int) -> tuple[slice | list[int], slice | list[int]]:
    """The force and displacement rows of the state of size ``dim``, as slices where they can be."""
    return _as_slice(_LAYOUT[dim]["force"]), _as_slice(_LAYOUT[dim]["disp"])


def _as_slice(rows: tuple[int, ...]) -> slice | list[int]:
    """``rows`` as a slice when they are evenly spaced (``(3, 2)``: ``3:1:-1``), else as a list."""
    step = rows[1] - rows[0] if len(rows) > 1 else 1
    if step and all(b - a == step for a, b in zip(rows, rows[1:])):
        stop = rows[-1] + step
        return slice(rows[0], None if stop < 0 else stop, step)
    return list(rows)


def _block(fields: np.ndarray, rows: slice | list[int], cols: slice | list[int]) -> np.ndarray:
    """``fields[..., rows, cols]`` as a C-contiguous copy (the layout fancy indexing gives: LAPACK and the
    matrix products see the same operands, so the results are the same to the last bit)."""
    if isinstance(rows, slice) and isinstance(cols, slice):
        return np.ascontiguousarray(fields[..., rows, cols])
    return fields[..., np.array(rows)[:, None] if isinstance(rows, list) else rows, cols]
