"""The eigen method of `mykl.solve`: the assembled problem of `mykl.eigen` solved into a `ModalResult`.

The eigenvectors give the deflections and slopes at the stations; the shears and moments follow
from the segment relations (`states`), so the result carries the same states as the
transfer-matrix method's, and the two report their shapes through one function
(`mykl.shapes.shapes_from_states`).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .blade import Blade
from .checks import RAD_S_TO_RPM
from .eigen import LumpedSystem, _assemble_chain
from .eigen_solve import Unresolved, eigenpairs
from .errors import InputError
from .options import SolverOptions
from .results import ModalResult
from .shapes import shapes_from_states
from .solver import _check_available
from .transfer import _LAYOUT, build


def states(system: LumpedSystem, x: np.ndarray, w2: np.ndarray, elements: np.ndarray | None = None,
           omega2: np.ndarray | None = None) -> np.ndarray:
    """Transfer-matrix states ``[S, M, theta, Z]`` (coupled: 8) at every analysed station, root first,
    physical units: (k, stations, D), or (S, k, stations, D) for S speeds.

    ``x`` (n, k) scaled unknowns, or (S, n, k) with ``elements`` (S, n_seg, 2d, 2d) the segment
    stiffnesses and ``omega2`` (S,) the Omega^2 of S speeds sharing the scaling of ``system``
    (`mykl.eigen_speeds`). The state at a station is the one just inboard of its lumped mass
    (the outer end of the segment inboard of it, as `mykl.solve` reports it); at the root, the
    root reaction: the inner end of the root segment less the root station's inertia (its mass
    does not move, Z = 0, but a free root slope turns its rotary inertia).

    The segment end forces are the segment stiffness times the end displacements,
    ``[-f_in, f_out] = E [d_in, d_out]`` (`mykl.eigen.segment_matrices`), for every segment and
    mode in one `numpy.einsum` over arrays with the stations last, so that each NumPy call runs
    along them (the returned array is a transposed view: each component of a mode is contiguous
    along the stations). The sums run over a segment's end displacements in their order, as the
    former einsum over (segment, row, column) formed them for two modes or more (bit for bit);
    for a single mode that one summed in a vectorised order of its own, so the shears and moments
    of a one-mode solve moved at their rounding level (3e-12 of the largest shear at 66 segments).
    """
    D = system.chain.dim
    d = D // 2
    n_st = system.analysed.n_stations
    E = system.elements if elements is None else elements  # (..., n_seg, 2d, 2d): rows [-f_in, f_out]
    lead, k = x.shape[:-2], x.shape[-1]
    a = len(lead)
    full = np.zeros(lead + (n_st * d, k))
    free = system.free
    first = n_st * d - free.size
    if free.size and free[0] == first:  # the free unknowns are every slot from `first` on (ascending, unique)
        full[..., first:, :] = x
    else:
        full[..., free, :] = x
    # the arrays below put the stations (segments) last, so that each NumPy call runs along them
    disp = np.ascontiguousarray(full.reshape(lead + (n_st, d, k)).transpose(*range(a), a + 1, a + 2, a))
    both = np.concatenate([disp[..., :-1], disp[..., 1:]], axis=-3)  # (..., col, k, n_seg): [d_in, d_out]
    Et = np.ascontiguousarray(E.transpose(*range(a), a + 2, a + 1, a))  # (..., col, row, n_seg)
    st = np.empty(lead + (k, D, n_st))  # rows [f, d] of each mode at each station
    # f_out of the segment inboard of each station (rows d: of E), and the root's f_in (rows :d of its segment)
    np.einsum("...jie,...jke->...kie", Et[..., d:, :], both, out=st[..., :d, 1:])
    st[..., :d, 0] = -np.einsum("...ji,...jk->...ki", Et[..., :d, 0], both[..., 0])
    st[..., d:, :] = disp.transpose(*range(a), a + 1, a, a + 2)
    if free.size and free[0] < d and (system.mass_blocks[0].any() or system.centrifugal[0].any()):
        # a root station that moves: f_0 = f_in + (omega^2 M_0 - K_0) d_0 (Z = 0: a free slope turns its inertia)
        Om2 = np.asarray(system.omega2 if omega2 is None else omega2, dtype=float)[..., None, None, None]
        load = w2[..., :, None, None] * system.mass_blocks[0] - Om2 * system.centrifugal[0]  # (..., k, d, d)
        st[..., :d, 0] += np.einsum("...kij,...jk->...ki", load, full[..., :d, :])
    out = st[..., _slots(D), :] / system.chain.scale[:, None]
    return out.transpose(*range(a), a, a + 2, a + 1)


@functools.cache
def _slots(D: int) -> np.ndarray:
    """For each state component (`mykl.transfer._LAYOUT`), its row among ``[f, d]`` (forces, then the
    displacements, as `states` computes them)."""
    lay = _LAYOUT[D]
    rows = np.empty(D, dtype=np.intp)
    rows[list(lay["force"])] = np.arange(D // 2)
    rows[list(lay["disp"])] = np.arange(D // 2, D)
    rows.setflags(write=False)
    return rows


def solve_problem(pb) -> ModalResult:
    """`mykl.solve` with ``method="eigen"``: the assembled eigenproblem (default convention only).

    Same model, same roots and shapes as the transfer-matrix method; ``pb`` is the checked
    `mykl.solver.Problem` (its warm-start guesses are not needed). Roots the assembled problem
    does not resolve to `ACCURACY` (`Unresolved`) are polished by the transfer-matrix search,
    warm-started from them, and the result says so (``search="transfer"``).
    """
    if pb.convention != "default":
        raise InputError("method: the eigen method solves the default convention's symmetric problem; the "
                         "thesis's relations (Eqs. 26-28) are not symmetric: use method='transfer'",
                         field="method", value="eigen")
    # the problem is checked (resolved blade, speed, axis, pitch): assemble its chain without checking again
    chain = build(pb.blade, pb.rpm, pb.axis, "default", pb.pitch, x_max=pb.options.x_max)
    system = _assemble_chain(pb.blade, pb.rpm, pb.axis, pb.pitch, chain)
    pb.options.rigid_threshold(system.analysed, pb.Om)  # a rotation too slow to resolve: refused as by transfer
    try:
        return _solve_system(system, pb.modes, pb.omega_range, pb.options)
    except Unresolved as exc:
        from .solver import METHODS

        w2 = exc.args[0]
        near = np.sqrt(w2) if pb.modes is not None and w2.size == pb.modes and np.all(w2 > 0) else None
        result = METHODS["transfer"](dataclasses.replace(pb, near=near))
        return dataclasses.replace(result, search="transfer")


def _solve_system(system: LumpedSystem, modes: int | None, omega_range: tuple[float, float] | None,
                  options: SolverOptions) -> ModalResult:
    if omega_range is None:
        _check_available(system.chain, modes)
        pairs = eigenpairs(system, modes=modes, options=options)
    else:
        lo, hi = omega_range
        pairs = eigenpairs(system, w2_range=(lo**2, hi**2), options=options)
        if pairs.w2.size == 0:
            raise InputError(
                f"omega_range: no natural frequency between {lo:g} and {hi:g} rad/s "
                f"({lo * RAD_S_TO_RPM:g} to {hi * RAD_S_TO_RPM:g} cpm) for this blade; widen omega_range",
                field="omega_range", value=omega_range)
    w2 = np.array(pairs.w2)
    shapes = shapes_from_states(states(system, pairs.x, w2), system.blade, w2, options)
    return ModalResult(blade=system.blade, rpm=system.rpm, axis=system.axis, convention="default",
                       omega=np.sqrt(w2), centrifugal_force=system.blade.centrifugal_force(system.rpm),
                       shapes=shapes, pitch=system.pitch, search="eigen")


def solve_eigen(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", modes: int | None = None,
                omega_range: tuple[float, float] | None = None, pitch: float = 0.0) -> ModalResult:
    """Shorthand for ``mykl.solve(..., method="eigen")``."""
    from .solver import solve

    return solve(blade, rpm, axis, modes=modes, omega_range=omega_range, pitch=pitch, method="eigen")
