"""The lumped blade as a symmetric matrix eigenproblem ``(K(Omega) - omega^2 M) x = 0``.

The Myklestad-Prohl model (point masses on massless, exactly tensioned segments) is a finite
system: its unknowns are the deflection and slope at every station. Each segment's exact
static relation (the same field matrix `mykl.transfer` chains, Eqs. 26-28 with the exact
tensioned-segment solution) is turned into its 2x2-block *segment stiffness*
(`mykl.segment_stiffness.segment_matrices`): with the field
matrix ``F`` carrying the inboard state ``[f_in, d_in] = F [f_out, d_out]`` (forces
``f = (S, M)``, displacements ``d = (Z, theta)``)::

    f_out = K_oo d_out + K_oi d_in,      K_oo = -F_df^-1 F_dd  (the clamped-segment stiffness
    f_in  = K_io d_out + K_ii d_in,      of `mykl.transfer`),  K_oi = F_df^-1,
                                         K_io = F_fd - F_ff F_df^-1 F_dd,  K_ii = F_ff F_df^-1.

Equilibrium of station ``n`` (thesis Eqs. 25 and 29: the shear jumps by the inertia force)
``f_out(inboard segment) - f_in(outboard segment) = (omega^2 M_n - K_n) d_n`` assembles into
``K x = omega^2 M x``: K is the sum of the segment matrices ``[[K_oo, K_oi], [-K_io, -K_ii]]``
(symmetric, because a conservative segment's field matrix is symplectic) and of the station
stiffness blocks ``K_n``; M is block diagonal, one block ``M_n`` per station on its unknowns.
``M_n`` holds the station mass on the deflections and, for a blade with ``flap_inertia`` or
``lag_inertia``, the rotary inertia on the slopes (`mykl.rotary`); ``K_n`` holds the edgewise
``-Omega^2 m`` (Eq. 29) and the rotary inertia's centrifugal terms. Without rotary inertia M is
diagonal and the slopes are massless. The root removes the root deflection(s) (hinged) or the
root deflection(s) and slope(s) (hingeless).

The natural frequencies of this problem are exactly the roots of the transfer-matrix
determinant, and the Wittrick-Williams count of `mykl.transfer` is the number of negative
eigenvalues of ``K - omega^2 M`` (Sylvester's law of inertia): the two paths are one model.
The massless unknowns (no row of M) are condensed out exactly (static condensation is exact for
unknowns that carry no inertia), leaving a dense symmetric problem on the moving unknowns
(LAPACK ``syevr``; with rotary inertia a generalised one, reduced by the eigenvectors of the
moving unknowns' mass matrix, whose null directions are condensed too); long blades use a
banded shift-invert Lanczos iteration (ARPACK on a sparse LU of the banded K) refined by accurate
residuals (`mykl.eigen_energy.refine`) and checked by the Sylvester count, whose cost grows linearly
with the number of stations.

This module assembles the problem; `mykl.eigen_solve` solves it (`mykl.eigen_solve.eigenpairs`) and
`mykl.eigen_method` turns the solution into a `mykl.results.ModalResult`.

Only the default convention is symmetric: the thesis's Eqs. 26-28 are not the relations of a
conservative segment, so ``convention="thesis"`` stays with the transfer-matrix search.

Units: `LumpedSystem.K` and `LumpedSystem.M` are in the blade's units (force/length on the
deflections, force*length/rad on the slopes; mass on the deflections, mass*length^2/rad^2 on the
slopes); frequencies in rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from .blade import Blade, resolve
from .checks import check_choice, check_pitch, rpm_to_rad_s, speed_of
from .eigen_energy import strain_energies, total_energy
from .errors import InputError
from .options import DEFAULT_OPTIONS
from .root import outboard_part
from .segment_stiffness import segment_matrices
from .transfer import _LAYOUT, AXES, Chain, build

_DOF_NAMES = {"flatwise": ("Z", "theta"), "edgewise": ("X", "theta"), "coupled": ("Z", "theta_F", "X", "theta_E"),
              "flap-lag-torsion": ("Z", "theta_F", "X", "theta_E", "phi")}


#: no off-diagonal station entries: (rows, cols, values), empty and read-only
_NO_ENTRIES = (np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros(0))
for _arr in _NO_ENTRIES:
    _arr.setflags(write=False)


@dataclass(frozen=True, eq=False)
class LumpedSystem:
    """The assembled lumped blade ``(K - omega^2 M) x = 0`` at one rotor speed.

    Unknowns (`dofs`) are, root first, per station ``("Z", "theta")`` flatwise, ``("X", "theta")``
    edgewise, ``("Z", "theta_F", "X", "theta_E")`` coupled, without the ones the root fixes.
    `K` (n, n) and `M` (n, n) are in the blade's units (see the module text); the station
    stiffness (the edgewise ``-Omega^2 m``, rotary inertia's centrifugal terms) is included in K.
    Internally the problem is kept in the transfer chain's nondimensional scaling (`K_scaled`,
    `M_scaled`), which has the same eigenvalues.

    Attributes
    ----------
    blade : Blade, as given
    analysed : Blade, the stations the analysis sees (edgewise: outboard of an outboard lag hinge; the
        station indices of `dofs` are into it)
    rpm : float, rotor speed in RPM
    axis : str
    pitch : float, collective pitch (deg, coupled only)
    dofs : tuple of (station index, name) pairs, one per unknown
    elements : (n_seg, 2d, 2d) segment stiffness matrices (scaled), root-first segments
    element_dofs : (n_seg, 2d) index of each element row in the unknowns, -1 where the root fixes it
    mass_blocks : (n_st, d, d) scaled station mass matrices on all d station displacements, root first
        (mass on the deflections, rotary inertia on the slopes)
    centrifugal : (n_st, d, d) scaled station stiffness per unit ``Omega^2``, root first: the station
        stiffness is ``omega2 * centrifugal`` (edgewise ``-Omega^2 m``, the rotary inertia's terms)
    omega2 : float, the rotor speed squared, rad^2/s^2
    station_dofs : (n_st, d) index of each station displacement in the unknowns, -1 where the root fixes it
    spring : (n,) scaled root spring on each unknown (a hinge spring on the root slope, 0 elsewhere)
    tension_scaled, length_scaled : (n_seg,) scaled tension and length of each segment, root first
    dof_scale : (n,) nondimensional unknown = dof_scale * physical unknown
    force_scale : float, the congruence factor: K_scaled = force_scale * D K D, D = diag(1/dof_scale)
    chain : the `mykl.transfer.Chain` the segments come from
    free : (n,) index of each unknown among all stations' ``per_station`` slots (root first)
    """

    blade: Blade
    analysed: Blade
    rpm: float
    axis: str
    pitch: float
    dofs: tuple[tuple[int, str], ...]
    elements: np.ndarray
    element_dofs: np.ndarray
    mass_blocks: np.ndarray
    centrifugal: np.ndarray
    omega2: float
    station_dofs: np.ndarray
    spring: np.ndarray
    tension_scaled: np.ndarray
    length_scaled: np.ndarray
    dof_scale: np.ndarray
    force_scale: float
    chain: Chain
    free: np.ndarray

    @property
    def n(self) -> int:
        """Number of unknowns."""
        return len(self.dofs)

    @property
    def per_station(self) -> int:
        """Unknowns per station (2 uncoupled, 4 coupled)."""
        return self.station_dofs.shape[1]

    def _on_unknowns(self, blocks: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Station blocks (n_st, d, d) on the unknowns: their diagonal (n,) and the nonzero off-diagonal
        entries as (rows, cols, values), both triangles (fixed unknowns dropped)."""
        d = self.per_station
        idx = self.station_dofs
        diagonal = blocks.reshape(-1, d * d)[:, ::d + 1]  # (n_st, d)
        diag = diagonal.reshape(-1)[self.free]  # unknown i is the station displacement free[i]
        diag.setflags(write=False)
        if np.count_nonzero(blocks) == np.count_nonzero(diagonal):  # no off-diagonal entry (no rotary inertia)
            return diag, _NO_ENTRIES
        on = idx >= 0
        keep = blocks != 0
        keep[:, np.arange(d), np.arange(d)] = False  # a station's unknowns are distinct: off-diagonal entries
        keep &= on[:, :, None] & on[:, None, :]
        st, i, j = np.nonzero(keep)  # row-major, the order of a boolean mask
        return diag, (idx[st, i], idx[st, j], blocks[st, i, j])

    @cached_property
    def _mass(self) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        return self._on_unknowns(self.mass_blocks)

    @cached_property
    def _station(self) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """`centrifugal` on the unknowns (per unit Omega^2)."""
        return self._on_unknowns(self.centrifugal)

    @cached_property
    def point_stiffness(self) -> bool:
        """Whether the blade has a root spring or a station stiffness (edgewise ``-Omega^2 m``, rotary inertia)."""
        diag, (_, _, v) = self._station
        return bool(self.spring.any() or diag.any() or v.size)

    @property
    def station_stiffness(self) -> np.ndarray:
        """(n_st, d, d) scaled station stiffness blocks at this speed, ``omega2 * centrifugal``."""
        return self.omega2 * self.centrifugal

    @property
    def mass_diagonal(self) -> np.ndarray:
        """The scaled mass matrix's diagonal (n,)."""
        return self._mass[0]

    @property
    def diagonal_mass(self) -> bool:
        """True when M is diagonal (no rotary inertia coupling two unknowns of a station)."""
        return self._mass[1][0].size == 0

    @cached_property
    def station_diagonal(self) -> np.ndarray:
        """The scaled station stiffness's diagonal (n,) at this speed."""
        diag = self.omega2 * self._station[0]
        diag.setflags(write=False)
        return diag

    def _dense_blocks(self, offdiag: tuple, diag: np.ndarray, factor: float = 1.0) -> np.ndarray:
        A = np.diag(diag)
        r, c, v = offdiag
        A[r, c] += factor * v
        return A

    @cached_property
    def K_scaled(self) -> np.ndarray:
        """Dense scaled stiffness (n, n), station stiffness and root springs included."""
        N = self.station_dofs.size  # every station displacement, the fixed ones too
        full = dense_sum(self.elements, self.per_station)
        f0 = int(self.free[0])
        if self.free.size == N - f0:  # the unknowns are every displacement from f0 on (the root's fixed before)
            K = full[f0:, f0:]
            diagonal = full.reshape(-1)[f0 * (N + 1)::N + 1]
        else:
            K = full[np.ix_(self.free, self.free)]
            diagonal = K.reshape(-1)[::self.n + 1]
        diagonal += self.spring + self.station_diagonal
        r, c, v = self._station[1]  # off-diagonal station entries, each (r, c) once
        if v.size:
            K[r, c] += self.omega2 * v
        K.setflags(write=False)
        return K

    @cached_property
    def M_scaled(self) -> np.ndarray:
        """Dense scaled mass matrix (n, n), block diagonal (one block per station)."""
        M = self._dense_blocks(self._mass[1], self.mass_diagonal)
        M.setflags(write=False)
        return M

    @cached_property
    def K(self) -> np.ndarray:
        """Stiffness matrix (n, n) in the blade's units (station stiffness and root springs included)."""
        K = self.K_scaled * np.outer(self.dof_scale, self.dof_scale) / self.force_scale
        K = 0.5 * (K + K.T)
        K.setflags(write=False)
        return K

    @cached_property
    def M(self) -> np.ndarray:
        """Mass matrix (n, n) in the blade's units: station masses on the deflections, rotary inertia
        on the slopes (0 on the slopes of a blade without it), block diagonal."""
        M = self.M_scaled * np.outer(self.dof_scale, self.dof_scale) / self.force_scale
        M.setflags(write=False)
        return M

    @cached_property
    def massive(self) -> np.ndarray:
        """Indices of the unknowns that carry mass (a nonzero row of M)."""
        if self.diagonal_mass:
            return np.flatnonzero(self.mass_diagonal > 0)
        return np.flatnonzero(np.any(self.M_scaled != 0, axis=1))

    def mass_form(self, x: np.ndarray) -> np.ndarray:
        """``x^T M_scaled x`` per column of ``x`` (..., n, k); any leading axes."""
        mass = np.einsum("i,...im,...im->...m", self.mass_diagonal, x, x)
        if not self.diagonal_mass:
            r, c, v = self._mass[1]
            mass = mass + np.einsum("e,...em,...em->...m", v, x[..., r, :], x[..., c, :])
        return mass

    def mass_product(self, x: np.ndarray) -> np.ndarray:
        """``M_scaled x`` for ``x`` (..., n, k), block by block (cost linear in the stations)."""
        return _block_product(self._mass, 1.0, x)

    def station_product(self, x: np.ndarray, omega2: float | np.ndarray | None = None) -> np.ndarray:
        """The station stiffness ``Omega^2 C`` times ``x`` (..., n, k), block by block; ``omega2`` (...,)
        the speeds' Omega^2 (default this system's)."""
        return _block_product(self._station, self.omega2 if omega2 is None else omega2, x)

    def station_form(self, x: np.ndarray, omega2: float | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``x^T K_n x`` of the station stiffness ``Omega^2 * centrifugal`` per column of ``x`` (..., n, k),
        and the sum of its terms' magnitudes; ``omega2`` (...,) the speeds' Omega^2 (default this system's)."""
        w = np.asarray(self.omega2 if omega2 is None else omega2, dtype=float)[..., None]
        diag = w * self._station[0]
        energy = np.einsum("...i,...im,...im->...m", diag, x, x)
        size = np.einsum("...i,...im,...im->...m", np.abs(diag), x, x)
        r, c, v = self._station[1]
        if v.size:
            wv = w * v
            energy = energy + np.einsum("...e,...em,...em->...m", wv, x[..., r, :], x[..., c, :])
            size = size + np.einsum("...e,...em->...m", np.abs(wv), np.abs(x[..., r, :] * x[..., c, :]))
        return energy, size

    def _sparse_blocks(self, offdiag: tuple, diag: np.ndarray, factor: float = 1.0):
        import scipy.sparse as sps

        r, c, v = offdiag
        return (sps.diags(diag) + sps.coo_matrix((factor * v, (r, c)), shape=(self.n, self.n))).tocsc()

    def sparse_scaled(self):
        """Scaled K as a SciPy sparse (CSC) matrix, banded: the cost of building it is linear in the stations."""
        import scipy.sparse as sps

        idx = self.element_dofs
        rows, cols = np.broadcast_arrays(idx[:, :, None], idx[:, None, :])
        keep = (rows >= 0) & (cols >= 0)
        K = sps.coo_matrix((self.elements[keep], (rows[keep], cols[keep])), shape=(self.n, self.n)).tocsc()
        return (K + self._sparse_blocks(self._station[1], self.spring + self.station_diagonal, self.omega2)).tocsc()

    def sparse_mass_scaled(self):
        """Scaled M as a SciPy sparse (CSC) matrix (block diagonal)."""
        return self._sparse_blocks(self._mass[1], self.mass_diagonal)

    def count_below(self, omega: float) -> int:
        """Wittrick-Williams count: natural frequencies below ``omega`` (rad/s).

        Sylvester's law of inertia: the number of negative pivots of a symmetric factorisation
        ``K - omega^2 M = L D L^T`` is the number of eigenvalues of the pencil below ``omega^2``
        (the massless unknowns' stiffness is positive definite and adds none). The banded matrix
        is factorised in its natural (root-to-tip) order without pivoting (SuperLU, cost linear in
        the stations), whose pivots are those of ``L D L^T``; it is backward stable when its growth
        ``max(|L| |D| |L^T|) / max |A|`` is small (1 for a blade in practice). Above 1e3, the dense
        LAPACK ``sytrf`` (Bunch-Kaufman) counts instead (an `ArithmeticError` above `DENSE_LIMIT`
        moving unknowns); see `mykl.inertia`. Like every count on the assembled matrix, it resolves
        a root to the rounding of the stiffnesses, which grows like a power of the stations (see
        `ACCURACY`).
        """
        from .eigen_solve import DENSE_LIMIT
        from .inertia import negative_eigenvalues

        A = self.sparse_scaled() - omega**2 * self.sparse_mass_scaled()
        count = negative_eigenvalues(A, self.n if self.massive.size <= DENSE_LIMIT else 0)
        if count is None:
            raise ArithmeticError(f"count_below: the factorisation of K - w^2 M at w = {omega:g} rad/s is unstable")
        return count


def _block_product(blocks: tuple, factor: float | np.ndarray, x: np.ndarray) -> np.ndarray:
    """``factor * B x`` for station blocks ``B`` given on the unknowns as `LumpedSystem._on_unknowns` returns
    them (diagonal, off-diagonal entries), ``x`` (..., n, k), ``factor`` a number or (...,) per leading index."""
    diag, (r, c, v) = blocks
    w = np.asarray(factor, dtype=float)[..., None, None]
    out = (w * diag[:, None]) * x
    if v.size:
        lead = (slice(None),) * (x.ndim - 2)
        np.add.at(out, lead + (r,), (w * v[:, None]) * x[..., c, :])
    return out


def assemble(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", pitch: float = 0.0,
             convention: str = "default", x_max: float = DEFAULT_OPTIONS.x_max) -> LumpedSystem:
    """Assemble the lumped blade's stiffness and mass matrices at a rotor speed.

    Parameters
    ----------
    blade : Blade, bundled name or file path.
    rpm : float, rotor speed in RPM; default the blade's ``nominal_rpm``.
    axis : "flatwise", "edgewise" or "coupled".
    pitch : float, collective pitch (degrees, coupled only).
    convention : only "default": the thesis's relations (Eqs. 26-28) are not symmetric.
    x_max : largest accepted ``l sqrt(T/EI)`` of a segment (`mykl.options.SolverOptions.x_max`).

    Returns
    -------
    LumpedSystem with ``K`` (n, n), ``M`` (n,) and the ``dofs`` labels.
    """
    blade = resolve(blade)
    check_choice("axis", axis, AXES)
    if convention != "default":
        check_choice("convention", convention, ("default", "thesis"))
        raise InputError("convention: the thesis's relations (Eqs. 26-28) are not symmetric, so they have no "
                         "stiffness matrix; use method='transfer' for convention='thesis'",
                         field="convention", value=convention)
    rpm = speed_of(blade, rpm)
    pitch = check_pitch(pitch, axis)
    chain = build(blade, rpm, axis, "default", pitch, x_max=x_max)
    return _assemble_chain(blade, rpm, axis, pitch, chain)


def _assemble_chain(blade: Blade, rpm: float, axis: str, pitch: float, chain: Chain) -> LumpedSystem:
    analysed = blade if axis == "flatwise" else outboard_part(blade, axis)
    mass_blocks, centrifugal = _station_blocks(analysed, chain, axis)
    return lumped_system(blade, analysed, rpm, axis, pitch, chain, mass_blocks, centrifugal, _DOF_NAMES[axis])


def lumped_system(blade: Blade, analysed: Blade, rpm: float, axis: str, pitch: float, chain,
                  mass_blocks: np.ndarray, centrifugal: np.ndarray, names: tuple[str, ...]) -> LumpedSystem:
    """The `LumpedSystem` of a transfer chain (a `mykl.transfer.Chain` or `mykl.flt.FLTChain`): its
    segments' field matrices turned into segment stiffnesses, its root's free unknowns and springs,
    and the station blocks (scaled, root first) ``mass_blocks`` and ``centrifugal`` (per Omega^2)."""
    dim = chain.dim
    elements = segment_matrices(chain.fields[::-1], dim)  # root-first segments: [station j, station j+1]
    root_free = sorted(chain.root_free)
    free, element_dofs, station_dofs, disp_rows, dofs = _numbering(analysed.n_stations, dim, tuple(root_free), names)
    spring = np.zeros(free.size)
    for k, q in zip(chain.root_stiffness, chain.root_free):
        spring[root_free.index(q)] = k
    dof_scale = chain.scale[disp_rows]
    force_scale = float(chain.scale[0] * chain.scale[3])
    tension_scaled = chain.tension[::-1] * chain.scale[0]
    length_scaled = analysed.segment_lengths * chain.scale[3]
    for arr in (elements, mass_blocks, centrifugal, spring, dof_scale, tension_scaled, length_scaled):
        arr.setflags(write=False)
    return LumpedSystem(blade=blade, analysed=analysed, rpm=float(rpm), axis=axis, pitch=float(pitch), dofs=dofs,
                        elements=elements, element_dofs=element_dofs, mass_blocks=mass_blocks,
                        centrifugal=centrifugal, omega2=float(rpm_to_rad_s(rpm) ** 2), station_dofs=station_dofs,
                        spring=spring,
                        tension_scaled=tension_scaled, length_scaled=length_scaled,
                        dof_scale=dof_scale, force_scale=force_scale, chain=chain, free=free)


@lru_cache(maxsize=64)
def _numbering(n_st: int, dim: int, root_free: tuple[int, ...], names: tuple[str, ...]) -> tuple:
    """The unknowns of a lumped system of ``n_st`` stations with state size ``dim`` whose root leaves the
    station displacements ``root_free`` free (every other station's are all unknowns), read-only:

    ``free`` (n,) each unknown's index among all stations' ``d = dim / 2`` displacements, root first;
    ``element_dofs`` (n_st - 1, 2d) the unknown of each segment row, -1 where the root fixes it;
    ``station_dofs`` (n_st, d) the unknown of each station displacement, or -1; ``disp_rows`` (n,)
    each unknown's row in the transfer state (to scale it); ``dofs`` the (station, name) labels.
    """
    d = dim // 2
    glob = np.full(n_st * d, -1)
    free = np.concatenate([np.array(root_free, dtype=int), np.arange(d, n_st * d)])
    glob[free] = np.arange(free.size)
    seg = np.arange(n_st - 1)
    element_dofs = glob[(seg[:, None] * d + np.arange(2 * d)[None, :])]
    station, local = np.divmod(free, d)
    disp_rows = np.array(_LAYOUT[dim]["disp"])[local]
    dofs = tuple(zip(station.tolist(), [names[q] for q in local.tolist()]))
    station_dofs = glob.reshape(n_st, d)
    for arr in (free, element_dofs, station_dofs, disp_rows):
        arr.setflags(write=False)
    return free, element_dofs, station_dofs, disp_rows, dofs


def dense_sum(elements: np.ndarray, d: int) -> np.ndarray:
    """The sum (..., N, N) of the segment matrices ``elements`` (..., n_seg, 2d, 2d) on every station displacement
    (``N = d (n_seg + 1)``, root first, the ones the root fixes included): segment ``j`` couples stations ``j``
    and ``j + 1``, rows and columns ``d j`` to ``d j + 2d``.

    One `numpy.bincount` of the entries at their places (`_entry_places`); an entry where two segments meet (at
    their shared station) is the sum of their two terms, ``a + b``, whichever comes first.
    """
    lead, n_seg = elements.shape[:-3], elements.shape[-3]
    N = d * (n_seg + 1)
    places = _entry_places(n_seg, d)
    count = math.prod(lead)
    if count != 1:  # one (N, N) matrix after another
        places = (np.arange(count)[:, None] * (N * N) + places).reshape(-1)
    return np.bincount(places, weights=elements.reshape(-1), minlength=count * N * N).reshape(lead + (N, N))


@lru_cache(maxsize=64)
def _entry_places(n_seg: int, d: int) -> np.ndarray:
    """The flat index in the (N, N) matrix of `dense_sum` of each entry of the (n_seg, 2d, 2d) segment matrices,
    (n_seg * 4 d^2,) in their order, read-only."""
    N = d * (n_seg + 1)
    first = d * np.arange(n_seg)[:, None, None]  # the first station displacement of each segment
    local = np.arange(2 * d)
    places = ((first + local[:, None]) * N + first + local[None, :]).reshape(-1)
    places.setflags(write=False)
    return places


def _station_blocks(analysed: Blade, chain: Chain, axis: str) -> tuple[np.ndarray, np.ndarray]:
    """Scaled station mass and stiffness-per-Omega^2 blocks (n_st, d, d), root first, from the chain's
    point relations.

    Deflections: the station mass (Eq. 25) and, edgewise, ``-m`` (the ``-Omega^2 m`` of Eq. 29);
    slopes: the rotary inertia and its centrifugal terms (`mykl.rotary`, `Chain.rotary`)."""
    d = chain.dim // 2
    n_st = analysed.n_stations
    mass = analysed.mass * chain.inertia_scale
    M = np.zeros((n_st, d, d))
    K = np.zeros((n_st, d, d))
    for q in range(d // 2):  # the deflection of each direction: Z (0), X (2)
        M[:, 2 * q, 2 * q] = mass
    inplane = {"flatwise": None, "edgewise": 0, "coupled": 2}[axis]  # the in-plane deflection
    if inplane is not None:
        K[:, inplane, inplane] = -mass
    if chain.rotary is not None:
        slopes = np.arange(1, d, 2)
        M[:, slopes[:, None], slopes[None, :]] = chain.rotary[::-1]
        K[:, slopes[:, None], slopes[None, :]] = chain.rotary_centrifugal[::-1]
    return M, K


def segment_energies(system: LumpedSystem, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each segment's strain energy ``x_e^T E x_e`` (n_seg, k), scaled, and a bound on its rounding.

    Computed from the segment's *deformation*: the end motion less the rigid translation and
    rotation of its inner end, ``y = (Z_o - Z_i - l theta_i, theta_o - theta_i)`` per direction.
    Translation costs no energy; the rigid rotation only the tension's ``T l theta^2`` (and
    ``2 T theta delta`` with the deformation), both exact. So a smooth mode, whose station motions
    are nearly rigid from segment to segment, loses no digits to the cancellation of large
    stiffness terms (which would cost a factor of the segment count to the fourth power).
    """
    return strain_energies(system.elements, system.element_dofs, system.tension_scaled, system.length_scaled, x)


def _energy(system: LumpedSystem, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``x^T K x`` per column (scaled), and a bound on its rounding error: the `segment_energies`,
    the root springs and the station stiffness (edgewise ``-Omega^2 m``, rotary inertia's terms)."""
    return total_energy(system.elements, system, system.omega2, system.tension_scaled, x)
