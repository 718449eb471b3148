"""`FEModel`: the assembled finite-element model of one blade at one speed, built in small steps.

mesh (`mykl.fem.mesh`) -> element blocks (`mykl.fem.elements`, `mykl.fem.assembly`) -> global
matrices and point masses -> boundary conditions -> rigid-body vectors -> eigen-solve
(`mykl.fem.eigen`) -> energy-form frequencies (`mykl.fem.energy`).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from ..blade import Blade
from ..checks import rpm_to_rad_s
from ..options import DEFAULT_OPTIONS, SolverOptions
from ..root import require_plain_root
from .assembly import assemble, dofs_per_node, element_blocks, element_dofs, free_dofs, point_mass_diagonals
from .eigen import lowest_modes
from .energy import EnergyForm
from .mesh import Mesh
from .rotary import rotary_matrices


class FEModel:
    """Assembled finite-element model of one blade at one speed (global matrices, dof maps).

    Parameters
    ----------
    blade : Blade
        The blade (ideal hinge or clamp at the root).
    rpm : float
        Rotor speed, RPM.
    axis : str
        "flatwise", "edgewise" or "coupled".
    elements_per_segment : int
        Equal elements between two stations.
    mass : str
        "lumped" or "distributed" (see `mykl.fem`).
    pitch : float
        Collective pitch, degrees (coupled only).
    point_masses : numpy.ndarray
        Extra point masses at the stations (mass units, root first).
    options : SolverOptions
        Dense limit, polishing steps, conditioning limit.

    Attributes
    ----------
    mass_model : str
        The ``mass`` argument, "lumped" or "distributed".
    K : scipy.sparse.csr_matrix
        Global stiffness (elastic + centrifugal - in-plane softening, the rotary inertia's centrifugal
        terms), all dofs.
    M : scipy.sparse.csr_matrix
        Global mass (the sections' rotary inertia on the slopes included), all dofs.
    rotary : tuple of two scipy.sparse matrices, or None
        The rotary mass and centrifugal stiffness per Omega^2 (`mykl.fem.rotary`), None without them.
    free : numpy.ndarray
        Dofs left free by the root.
    rounding : float
        Rounding floor of w^2 from the assembled matrices (absolute, rad^2/s^2), before the
        energy-form Rayleigh quotients remove most of it: ~ n eps max(K_ii) / median(M_ii).
    rigid : numpy.ndarray
        (n, n_rigid) exact rigid-body vectors (rotation about a free hinge), possibly none.
    known : numpy.ndarray
        (n, n_known) the exact modes known before the solve: the rigid vectors (w^2 = 0), then the
        flap rotation about a hinge on the rotation axis while spinning (w^2 = Omega^2).
    known_w2 : numpy.ndarray
        (n_known,) their w^2, rad^2/s^2.
    uncertainty : numpy.ndarray
        After `eig`: per mode, an upper estimate of the relative error of its w^2 (see `eig`).
    unresolved : tuple of int
        After `eig`: the modes (1-based) whose ``uncertainty`` exceeds 1: not resolved.
    conditioning : float
        Estimated relative loss of stiffness information, ``eps`` times the ratio of the stiffest
        element's stiffness scale to the softest one's (see `_conditioning`).
    """

    def __init__(self, blade: Blade, rpm: float, axis: str, elements_per_segment: int, mass: str,
                 pitch: float, point_masses: np.ndarray, options: SolverOptions = DEFAULT_OPTIONS):
        require_plain_root(blade, "the finite-element model")
        self.blade, self.axis, self.rpm, self.pitch, self.options = blade, axis, rpm, pitch, options
        self.mass_model, self.extra = mass, point_masses
        self.Om = rpm_to_rad_s(rpm)
        self.mesh = Mesh(blade, elements_per_segment, mass, point_masses, self.Om)
        self.nd = dofs_per_node(axis)
        self.n = self.nd * self.mesh.nodes.size
        self._assemble()
        self.free = free_dofs(blade.root, axis, self.n)
        self.rounding = self._rounding()
        self.conditioning = self._conditioning()
        self.rigid = self._rigid_vectors()
        self.known, self.known_w2 = self._known_modes()
        self.unresolved: tuple[int, ...] = ()
        self.uncertainty = np.zeros(0)
        self.energy = EnergyForm(blade, self.mesh, axis, pitch, self.Om, self.dofs, self._pm, self._px, self.rotary)

    def _assemble(self) -> None:
        """Element blocks, then the global K and M with the station point masses."""
        self.dofs = element_dofs(self.mesh.nodes.size, self.nd)
        k, m, m_x = element_blocks(self.blade, self.mesh, self.axis, self.pitch)
        self.k_el, self.m_el = k - self.Om**2 * m_x, m
        self._pm, self._px = point_mass_diagonals(self.mesh, self.axis, self.n)
        self.K = (assemble(self.k_el, self.dofs, self.n) - self.Om**2 * sps.diags(self._px)).tocsr()
        self.M = (assemble(m, self.dofs, self.n) + sps.diags(self._pm)).tocsr()
        self.rotary = rotary_matrices(self.blade, self.mesh, self.axis, self.pitch, self.dofs, self.n)
        if self.rotary is not None:  # the sections' rotary inertia (`mykl.fem.rotary`)
            self.K = (self.K + self.Om**2 * self.rotary[1]).tocsr()
            self.M = (self.M + self.rotary[0]).tocsr()

    def _rounding(self) -> float:
        f = self.free
        kd = float(np.abs(self.K.diagonal()[f]).max())
        md = np.asarray(abs(self.M[f][:, f]).sum(axis=1)).ravel()
        md = float(np.median(md[md > 0])) if np.any(md > 0) else 1.0
        return 10 * f.size * np.finfo(float).eps * kd / md

    def _conditioning(self) -> float:
        """Relative stiffness information lost to the spread of element stiffnesses (eps x their ratio).

        Assembly sums a stiff element's and a soft one's stiffness at a shared node, and the
        eigen-solve resolves every mode against the stiffest one: in double precision a soft
        element keeps only ``eps * k_stiff / k_soft`` of its value (a very short segment in a long
        blade). No solver recovers what the sum lost, so `mykl.fem.build` warns or refuses above
        the limits of `mykl.options.SolverOptions`.
        """
        k = 0.5 * (self.k_el + np.swapaxes(self.k_el, 1, 2))
        scale = np.abs(np.linalg.eigvalsh(k)).max(axis=1)
        if scale.min() <= 0.0:
            return math.inf
        return float(np.finfo(float).eps * scale.max() / scale.min())

    def _rigid_vectors(self) -> np.ndarray:
        """Rigid rotations about a free hinge that cost no energy: flap and lag at rest, lag on the axis.

        A hinged blade's rotation about its hinge is free of elastic strain; at rest it is free of
        energy altogether, and spinning it stays so in plane only when the hinge is on the rotation
        axis (r = 0: the centrifugal force has no arm). Deflection ``r - r_hinge``, slope 1.
        """
        if self.blade.root != "hinged":
            return np.zeros((self.n, 0))
        r0 = self.blade.radius[0]
        dirs = {"flatwise": [0], "edgewise": [0], "coupled": [0, 2]}[self.axis]
        inplane = {"flatwise": [], "edgewise": [0], "coupled": [2]}[self.axis]
        nodes = np.arange(self.mesh.nodes.size) * self.nd
        cols = []
        for q in dirs:
            if self.Om == 0.0 or (q in inplane and r0 == 0.0):
                v = np.zeros(self.n)
                v[nodes + q] = self.mesh.nodes - r0
                v[nodes + q + 1] = 1.0
                cols.append(v)
        return np.stack(cols, axis=1) if cols else np.zeros((self.n, 0))

    def _known_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """The rigid vectors (w^2 = 0) and, spinning about a flap hinge on the axis, its rotation (w^2 = Omega^2).

        A rigid flap rotation about a hinge at r = 0 strains nothing, and the centrifugal force's
        restoring moment is Omega^2 times its moment of inertia about the axis, whatever the mass
        distribution: ``K v = Omega^2 M v`` exactly, in both mass models (the tension is the
        integral of the same masses). It is the rigid flap mode at exactly 1/rev (of blades without
        section rotary inertia: a flap inertia's propeller moment lowers it). Left to the
        eigen-solve, its w^2 is resolved only against the stiffest element's scale: when the
        rotation is slow against the bending (or the segments very unequal) that is no digit at
        all, so it is taken as known, like the rigid modes.
        """
        vectors, w2 = [self.rigid], [np.zeros(self.rigid.shape[1])]
        on_axis = self.blade.root == "hinged" and self.blade.radius[0] == 0.0
        # without section rotary inertia only: the flap inertia's propeller moment lowers it below 1/rev
        if on_axis and self.Om > 0.0 and self.axis != "edgewise" and self.rotary is None:
            nodes = np.arange(self.mesh.nodes.size) * self.nd
            v = np.zeros((self.n, 1))
            v[nodes, 0] = self.mesh.nodes
            v[nodes + 1, 0] = 1.0
            vectors.append(v)
            w2.append(np.array([self.Om**2]))
        return np.concatenate(vectors, axis=1), np.concatenate(w2)

    def shift(self) -> float:
        """A positive w^2 of the order of the lowest elastic one (rad^2/s^2): rotation plus bending scale."""
        b = self.blade
        m_sum = float(abs(self.M[self.free][:, self.free]).sum())
        return self.Om**2 + float(min(b.ei_flat[1:].min(), b.ei_edge[1:].min())) / (max(m_sum, 1e-300) * b.length**3)

    def rayleigh(self, q: np.ndarray) -> np.ndarray:
        """Energy-form Rayleigh quotients w^2 of full dof vectors q (n, modes); see `mykl.fem.energy`."""
        return self.energy.rayleigh(q)

    def eig(self, modes: int) -> tuple[np.ndarray, np.ndarray]:
        """Lowest ``modes`` eigenvalues w^2 (rad^2/s^2) and full dof vectors (n, modes).

        Rigid modes are exact zeros; the elastic values are the energy-form Rayleigh quotients of
        the polished vectors (see `mykl.fem.eigen`).

        Each mode's w^2 is thus found twice: by the eigen-solve (an error of first order in the
        vector's) and by the energy form (second order). ``uncertainty`` is set to their relative
        difference, an upper estimate of the returned w^2's relative error (0 for the modes known
        exactly); ``unresolved`` to the (1-based) modes where it exceeds 1, i.e. no digit of w^2 is
        confirmed. That happens below the assembly's rounding floor, where the solve cannot polish
        (a rotation-dominated mode, slow against the stiffest element).
        """
        f = self.free
        K, M = self.K[f][:, f], self.M[f][:, f]
        w2, q_free = lowest_modes(K, M, modes, self.shift(), self.known[f], self.rounding, self.options,
                                  self.known_w2)
        full = np.zeros((self.n, modes))
        full[f] = q_free
        solved, known = w2.copy(), np.isin(w2, self.known_w2)
        n_r = min(self.rigid.shape[1], modes)
        w2[n_r:] = self.rayleigh(full[:, n_r:])
        spread = np.abs(solved - w2) / np.maximum(np.abs(w2), np.finfo(float).tiny)
        self.uncertainty = np.where(known, 0.0, spread)
        self.unresolved = tuple(int(k) + 1 for k in np.flatnonzero(self.uncertainty > 1.0))
        return w2, full
