"""Mode shapes of a transfer-matrix chain at its roots (states at every station, unit tip deflection)."""

from __future__ import annotations

import numpy as np

from .blade import Blade
from .isolation import back_substitute, null_vectors, repeat_ranks
from .options import DEFAULT_OPTIONS, SolverOptions
from .results import ModeShapes
from .transfer import Chain, propagate


def mode_shapes(chain: Chain, blade: Blade, w2: np.ndarray,
                options: SolverOptions = DEFAULT_OPTIONS) -> ModeShapes:
    """Mode shapes at the roots w2: states at every station, tip deflection normalised to 1.

    A root repeated k times (equal w2 entries, as the count-based search returns them) takes the
    last k right singular vectors of the root-condition block, so its k shapes span the
    eigenspace; they are then made mass-orthogonal and, for the coupled analysis, split into
    the basis that diagonalises the flatwise kinetic energy (pure flap and pure lag where the
    blade allows it).
    """
    w2 = np.array(w2, dtype=float)
    rank_in_group = repeat_ranks(w2, options.repeat_tol)
    for a, b in _runs(rank_in_group):  # a double root the search split by a few ulp: one value
        w2[a:b] = np.mean(w2[a:b])
    p = propagate(chain, w2, count=False, keep=True)
    c = null_vectors(chain.root_matrix @ p.states[-1], rank_in_group)
    states = back_substitute(p.states, p.factors, c)[:, ::-1, :] / chain.scale  # root first, back to physical units
    return shapes_from_states(states, blade, w2, options)


def shapes_from_states(states: np.ndarray, blade: Blade, w2: np.ndarray,
                       options: SolverOptions = DEFAULT_OPTIONS) -> ModeShapes:
    """`ModeShapes` from the states (k, analysed stations, D) at the roots ``w2``, root first, physical units.

    Shared by every method (`mode_shapes` here, `mykl.eigen`). Stations inboard of an outboard lag
    hinge are prepended (`_with_hub_stations`); a repeated root (``w2`` entries equal to
    ``repeat_tol`` of themselves, `mykl.options.same_root`) is given the mass-orthogonal basis of
    `_split_group` (pure flap and pure lag where the blade allows it); every mode is scaled to unit tip deflection
    (coupled: its larger tip component).
    """
    D = states.shape[-1]
    states = _with_hub_stations(states, blade)
    for a, b in repeat_groups(np.asarray(w2, dtype=float), options.repeat_tol):
        if b - a > 1:
            states[a:b] = _split_group(states[a:b], blade.mass, [3] if D == 4 else [3, 7])
    if D == 4:
        tip = states[:, -1, 3]
    else:
        z, xx = states[:, -1, 3], states[:, -1, 7]
        tip = np.where(np.abs(z) >= np.abs(xx), z, xx)
    if 0.0 in tip.tolist():  # a mode without tip deflection keeps its scale
        tip = np.where(tip == 0, 1.0, tip)
    # per unit tip deflection, each station's [S, M, theta, Z] of each direction (flatwise, edgewise)
    q = (states / tip[:, None, None]).reshape(*states.shape[:2], D // 4, 4)
    if D == 4:
        q = q[..., 0, :]
    return ModeShapes(radius=blade.radius, deflection=q[..., 3], slope=q[..., 2], moment=q[..., 1], shear=q[..., 0],
                      units=blade.units, coupled=D == 8)


def repeat_groups(w2: np.ndarray, repeat_tol: float) -> list[tuple[int, int]]:
    """The runs ``[a, b)`` of repeated roots in ascending ``w2`` (`mykl.isolation.repeat_ranks`: neighbours
    that are one root, `mykl.options.same_root`, belong to one run)."""
    return _runs(repeat_ranks(w2, repeat_tol))


def _runs(rank_in_group: np.ndarray) -> list[tuple[int, int]]:
    """The runs ``[a, b)`` that `mykl.isolation.repeat_ranks`' positions mark (a run starts at each 0)."""
    cuts = np.flatnonzero(rank_in_group == 0)[1:].tolist()
    return list(zip([0, *cuts], [*cuts, len(rank_in_group)]))


def _with_hub_stations(states: np.ndarray, blade: Blade) -> np.ndarray:
    """Prepend the stations inboard of an outboard lag hinge (they move with the hub: no lag motion).

    The hub link between them carries the hinge's shear and moment (``M = M_h + S_h (r_h - r)``).
    """
    j = blade.n_stations - states.shape[1]
    if j == 0:
        return states
    hub = np.zeros((states.shape[0], j, states.shape[2]))
    hub[:, :, 0] = states[:, :1, 0]
    hub[:, :, 1] = states[:, :1, 1] + states[:, :1, 0] * (blade.radius[j] - blade.radius[:j])
    return np.concatenate([hub, states], axis=1)


def _split_group(states: np.ndarray, mass: np.ndarray, defl: list[int]) -> np.ndarray:
    """Mass-orthogonal basis of a repeated root's shapes, diagonal in the flatwise kinetic energy."""
    import scipy.linalg

    k = states.shape[0]
    states = np.ascontiguousarray(states)  # the sums below then run in the same order whatever the layout
    flat = states.reshape(k, -1)
    gram = sum(np.einsum("ai,bi->ab", mass * states[:, :, q], states[:, :, q]) for q in defl)
    flap = np.einsum("ai,bi->ab", mass * states[:, :, defl[0]], states[:, :, defl[0]])
    _, vecs = scipy.linalg.eigh(flap, gram)
    return (vecs.T @ flat).reshape(states.shape)


#: Solution methods: ``name -> function(Problem) -> ModalResult``. Add a method with one entry.
