"""Energies and forces of the lumped blade, accurate to rounding of themselves (by segment deformation).

The stiffness matrix of a fine blade has entries of order ``EI / l^3`` while a smooth mode's
energy is of order ``EI / L^3``: summed naively, ``x^T K x`` and ``K x`` lose a factor of the
segment count to the fourth power to cancellation. Here every segment works on its
*deformation* (its end motion less the rigid translation and rotation of its inner end), for
which the tensioned segment's rigid-body terms are exact (`strain_energies`, `stiffness_product`);
the results are then accurate relative to themselves, and `refine` uses them to take the eigenpairs
of a fine blade to full accuracy (a residual correction through the factorised ``K - sigma M``,
then Rayleigh-Ritz), at a cost linear in the stations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .eigen import LumpedSystem

#: rounding of a sum of products, relative to the sum of their magnitudes (one ulp per term: a bound that
#: is in practice 10-1000 times pessimistic, the errors being random)
ROUNDING = float(np.finfo(float).eps)


#: per number of displacement unknowns of a station (2 flatwise/edgewise, 4 coupled, 5 flap-lag-torsion):
#: the slices of the deflection rows (Z, X) and of the slope rows (theta, theta_F, theta_E); a row after
#: them (the twist phi) has no rigid-rotation term
_DIRECTIONS = {2: (slice(0, 1), slice(1, 2)), 4: (slice(0, 3, 2), slice(1, 4, 2)), 5: (slice(0, 3, 2), slice(1, 4, 2))}


def _gathered(element_dofs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Each segment's end unknowns ``x_e`` (..., n_seg, 2d, k) from ``x`` (..., n, k); an unknown the root
    fixes (-1 in ``element_dofs``) reads as zero.

    The unknowns are numbered as `mykl.eigen._numbering` numbers them: the root station's free
    displacements, then every displacement of every other station in order. The segments' outer ends
    are therefore ``x`` itself from the root's unknowns on, each segment's inner end is the outer end
    of the one inboard of it, and only the root station is gathered.
    """
    n_seg, two_d = element_dofs.shape
    d = two_d // 2
    lead, k = x.shape[:-2], x.shape[-1]
    xe = np.empty(lead + (n_seg, two_d, k))
    xe[..., d:, :] = x[..., x.shape[-2] - n_seg * d:, :].reshape(lead + (n_seg, d, k))
    xe[..., 1:, :d, :] = xe[..., :-1, d:, :]
    root = element_dofs[0, :d]
    xe[..., 0, :d, :] = 0.0
    if root.max() >= 0:
        held = np.flatnonzero(root >= 0)
        xe[..., 0, held, :] = x[..., root[held], :]
    return xe


def _deformations(elements: np.ndarray, element_dofs: np.ndarray, length: np.ndarray, x: np.ndarray):
    """The segments' inner-end unknowns ``x_i``, deformations ``y`` (the end motion less the rigid motion
    of the inner end: ``Z_o - Z_i - l theta_i``, ``theta_o - theta_i`` per direction, the twist difference),
    the magnitude ``y_err`` whose `ROUNDING` fraction bounds the rounding of ``y``, ``g = K_oo y`` and ``l theta_i``;
    shapes (..., n_seg, d, k) (``l theta_i``: its directions only). The deflection rows of a direction are
    0, 2, its slope rows 1, 3 (`_DIRECTIONS`)."""
    d = elements.shape[-1] // 2
    z, th = _DIRECTIONS[d]
    xe = _gathered(element_dofs, x)
    xi, xo = xe[..., :d, :], xe[..., d:, :]
    y = xo - xi
    y_err = np.abs(xo)
    y_err += np.abs(xi)
    l_th = length[:, None, None] * xi[..., th, :]
    y[..., z, :] -= l_th
    y_err[..., z, :] += np.abs(l_th)
    return xi, y, y_err, elements[..., d:, d:] @ y, l_th


def _segment_energy(elements: np.ndarray, tension: np.ndarray, parts, total: bool) -> tuple[np.ndarray, np.ndarray]:
    """Strain energies and their rounding bounds from `_deformations`' ``parts``: per segment
    (..., n_seg, k), or (``total``) summed over the segments (..., k)."""
    d = elements.shape[-1] // 2
    z, th = _DIRECTIONS[d]
    xi, y, y_err, g, l_th = parts
    T = tension[..., None, None]
    th_i = xi[..., th, :]
    rotation = T * (l_th * th_i)  # the tension's work on the rigid rotation, T l theta^2
    cross = (2 * T) * (th_i * y[..., z, :])  # and with the deformation, 2 T theta delta
    abs_y = np.abs(y)
    terms = y * g
    terms[..., z, :] += cross + rotation
    sizes = abs_y * (np.abs(elements[..., d:, d:]) @ abs_y) + 2 * y_err * np.abs(g)
    sizes[..., z, :] += np.abs(cross) + rotation
    axes = (-3, -2) if total else -2
    return terms.sum(axis=axes), ROUNDING * sizes.sum(axis=axes)


def strain_energies(elements: np.ndarray, element_dofs: np.ndarray, tension: np.ndarray, length: np.ndarray,
                    x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`segment_energies` on arrays, with any leading (speed) axes.

    ``elements`` (..., n_seg, 2d, 2d), ``tension`` (..., n_seg), ``x`` (..., n, k) scaled, for the
    unknowns ``element_dofs`` (n_seg, 2d) of segments of scaled ``length`` (n_seg,). Returns the
    strain energies and their rounding bounds, (..., n_seg, k) each.
    """
    return _segment_energy(elements, tension, _deformations(elements, element_dofs, length, x), total=False)


def _point_terms(system: LumpedSystem, omega2: float | np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The root springs' and the station stiffness's energy (..., k) and its rounding bound (zeros for a
    blade with neither: no root spring, no station stiffness)."""
    if not system.point_stiffness:
        zero = np.zeros(x.shape[:-2] + x.shape[-1:])
        return zero, zero
    springs = np.einsum("i,...im,...im->...m", system.spring, x, x)
    station, station_size = system.station_form(x, omega2)
    return springs + station, ROUNDING * (springs + station_size)


def total_energy(elements: np.ndarray, system: LumpedSystem, omega2: float | np.ndarray, tension: np.ndarray,
                 x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`_energy` with the speed-dependent parts given, any leading (speed) axes: ``elements``
    (..., n_seg, 2d, 2d), ``omega2`` (...,) the speeds' Omega^2 (the station stiffness is
    ``Omega^2`` times `LumpedSystem.centrifugal`), ``tension`` (..., n_seg) and ``x`` (..., n, k);
    the rest (dofs, lengths, springs, masses) from ``system``. Returns (..., k) twice."""
    parts = _deformations(elements, system.element_dofs, system.length_scaled, x)
    strain, size = _segment_energy(elements, tension, parts, total=True)
    point, point_size = _point_terms(system, omega2, x)
    return strain + point, size + point_size


def _segment_forces(elements: np.ndarray, tension: np.ndarray, length: np.ndarray, parts) -> np.ndarray:
    """Each segment's end forces ``E x_e`` (..., n_seg, 2d, k) from `_deformations`' ``parts``: with
    ``g' = g + T theta_i`` on the deflection rows, the inner end carries ``-g'`` on the deflections,
    ``-l g'_Z - g_theta + T (y_Z + l theta_i)`` on the slopes (and ``-g`` on a twist), the outer end ``g'``."""
    d = elements.shape[-1] // 2
    z, th = _DIRECTIONS[d]
    xi, y, _, g, l_th = parts
    T = tension[..., None, None]
    f = np.concatenate([-g, g], axis=-2)
    g_z = g[..., z, :] + T * xi[..., th, :]
    f[..., d:, :][..., z, :] = g_z
    f[..., z, :] = -g_z
    f[..., th, :] += T * (y[..., z, :] + l_th) - length[:, None, None] * g_z
    return f


def _assembled(system: LumpedSystem, f: np.ndarray, x: np.ndarray, omega2: float | np.ndarray) -> np.ndarray:
    """``K x`` (..., n, k) from the segments' end forces ``f`` (..., n_seg, 2d, k), the root springs and the
    station stiffness. Every unknown is the inner end of at most one segment and the outer end of at most
    one; with the numbering of `mykl.eigen._numbering` (see `_gathered`) the outer ends are every unknown
    from the root's on, the inner ends of all but the root segment the same unknowns one station in, and
    the root segment's inner end the root station's free unknowns."""
    dofs = system.element_dofs
    n_seg, two_d = dofs.shape
    d = two_d // 2
    lead, k = x.shape[:-2], x.shape[-1]
    Kx = np.empty(x.shape)
    r = x.shape[-2] - n_seg * d
    ends = Kx[..., r:, :].reshape(lead + (n_seg, d, k))  # a view of Kx
    ends[...] = f[..., d:, :]
    ends[..., :-1, :, :] += f[..., 1:, :d, :]
    if r:
        root = dofs[0, :d]
        held = np.flatnonzero(root >= 0)
        Kx[..., root[held], :] = f[..., 0, held, :]
    if system.point_stiffness:
        Kx = Kx + system.spring[:, None] * x + system.station_product(x, omega2)
    return Kx


def stiffness_product(system: LumpedSystem, x: np.ndarray) -> np.ndarray:
    """``K x`` (n, k), scaled, accurate relative to the forces themselves (not to ``|K| |x|``).

    Each segment's end forces are the gradient of its `strain_energies` form: with the deformation
    ``y = B x_e`` and ``g = K_oo y + T theta_i e_Z`` per direction,
    ``E x_e = B^T g + T (y_Z + l theta_i) e_theta_i`` (the tension's rigid-rotation terms exact), so a
    smooth motion's forces lose no digits to the cancellation of the large segment stiffnesses.
    Root springs and the station stiffness (edgewise ``-Omega^2 m``, rotary inertia) are added on the unknowns.
    """
    parts = _deformations(system.elements, system.element_dofs, system.length_scaled, x)
    return _assembled(system, _segment_forces(system.elements, system.tension_scaled, system.length_scaled, parts),
                      x, system.omega2)


def energies_and_forces(system: LumpedSystem, elements: np.ndarray, omega2: float | np.ndarray, tension: np.ndarray,
                        x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`total_energy` and ``K x`` (`stiffness_product`) in one pass over the segments, any leading
    (speed) axes: returns the energies (..., k), their rounding bounds (..., k) and ``K x`` (..., n, k)."""
    parts = _deformations(elements, system.element_dofs, system.length_scaled, x)
    strain, size = _segment_energy(elements, tension, parts, total=True)
    point, point_size = _point_terms(system, omega2, x)
    Kx = _assembled(system, _segment_forces(elements, tension, system.length_scaled, parts), x, omega2)
    return strain + point, size + point_size, Kx


def refine(system: LumpedSystem, x: np.ndarray, solve, tol: float, max_steps: int = 8):
    """Eigenpairs of a fine blade to full accuracy: residual corrections and Rayleigh-Ritz.

    ``x`` (n, k) approximate eigenvectors (scaled), ``solve(R)`` applies ``(K - sigma M)^-1`` (a
    factorisation accurate only to ``eps cond(K)``, which grows like the fourth power of the
    stations). Each step corrects ``x <- x - (K - sigma M)^-1 (K x - w^2 M x)`` with the accurate
    residual of `stiffness_product` (one step of inverse iteration, whose factorisation error now
    multiplies only the small residual), then takes the Rayleigh-Ritz pairs of the corrected
    vectors. Stops when the Rayleigh quotients change by less than ``tol`` of themselves.

    Returns ``(w2, x, change)``: the Rayleigh quotients (k,), the M-orthonormal vectors and the last
    step's change of w2 (the iteration contracts, so it bounds the error left in w2).
    """
    import scipy.linalg

    def ritz(X):
        KX = stiffness_product(system, X)
        G, H = X.T @ KX, system.mass_product(X).T @ X
        theta, C = scipy.linalg.eigh(0.5 * (G + G.T), 0.5 * (H + H.T))
        return theta, X @ C

    w2, x = ritz(x)
    change = np.full(w2.size, np.inf)
    for _ in range(max_steps):
        residual = stiffness_product(system, x) - system.mass_product(x) * w2
        new, x = ritz(x - solve(residual))
        change, w2 = np.abs(new - w2), new
        if np.all(change <= tol * np.abs(w2)):
            break
    return w2, x, change
