"""The lumped blade's eigenproblem at many rotor speeds at once (the batched path of `mykl.fan`).

At each speed Omega the problem is `mykl.eigen`'s ``(K(Omega) - omega^2 M) x = 0``. K does not
have the form ``K0 + Omega^2 K1``: the tension enters each exact segment relation nonlinearly,
through ``l sqrt(T/EI)`` (`mykl.derivation.phi_c2`, `phi_s3`). So the speeds are stacked instead:
the tensions (speeds, segments) of Eq. 24, the field matrices and segment stiffnesses of every
speed in one vectorised evaluation, K assembled as a (speeds, n, n) stack, the massless slopes
condensed and the stack solved by LAPACK's ``syevd`` in one call (NumPy's stacked ``eigh``).
Every speed's roots are polished and checked by the same rules as one `mykl.solve`
(`mykl.eigen_solve.certify`: Rayleigh quotients summed segment by segment, exact rigid modes, the
rounding bound against `mykl.eigen_solve.ACCURACY`, the accurate residual against
`mykl.eigen_solve.RESIDUAL_LIMIT`); a speed that fails the check is solved by `mykl.solve` alone
(which refines its vectors or hands it to the transfer-matrix search), and is reported as such.

All speeds share one state scaling (the highest speed's), so the assembled problems differ only
in their segment stiffnesses and the station stiffness ``Omega^2 C`` (the edgewise ``-Omega^2 m`` of
Eq. 29, the rotary inertia's centrifugal terms: `mykl.eigen.LumpedSystem.centrifugal`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .blade import Blade
from .checks import RPM_TO_RAD_S
from .eigen import LumpedSystem, assemble, dense_sum, segment_matrices
from .eigen_method import states
from .eigen_solve import DENSE_LIMIT, _reduce_mass, certify, massless, rigid_modes
from .options import SolverOptions
from .results import ModalResult
from .transfer import _as_analysed, check_tension, segment_fields, tensions

#: the stacked LAPACK call solves every speed's full condensed problem; above this many moving
#: unknowns the subset solver of `mykl.eigen_solve` runs speed by speed instead
STACK_LIMIT = 64


@dataclass(frozen=True, eq=False)
class SpeedSystems:
    """`mykl.eigen.LumpedSystem` at S rotor speeds (leading axis S of the speed-dependent arrays).

    Attributes
    ----------
    template : LumpedSystem at the highest speed: the unknowns, masses, springs and the scaling
        shared by every speed
    rpm : numpy.ndarray
        shape (S,): the rotor speeds, RPM
    elements : numpy.ndarray
        shape (S, n_seg, 2d, 2d): the scaled segment stiffnesses of each speed
    omega2 : numpy.ndarray
        shape (S,): each speed's Omega^2, rad^2/s^2
    tension_scaled : numpy.ndarray
        shape (S, n_seg): the scaled segment tensions, root first
    """

    template: LumpedSystem
    rpm: np.ndarray
    elements: np.ndarray
    omega2: np.ndarray
    tension_scaled: np.ndarray

    def K_scaled(self) -> np.ndarray:
        """Stack of the scaled stiffness matrices (S, n, n), the station stiffness ``Omega^2 C`` included."""
        t = self.template
        n = t.n
        full = dense_sum(self.elements, t.per_station)  # (S, N, N) on every station displacement
        K = full[:, t.free[:, None], t.free]
        diag = np.arange(n)
        K[:, diag, diag] += t.spring + self.omega2[:, None] * t._station[0]
        r, c, v = t._station[1]
        K[:, r, c] += self.omega2[:, None] * v
        return K


def assemble_speeds(blade: Blade, rpm: np.ndarray, axis: str, pitch: float, x_max: float) -> SpeedSystems:
    """The lumped blade at the increasing speeds ``rpm`` (RPM): one vectorised pass over all of them.

    A speed whose segments are too strongly tensioned raises the `InputError` of `mykl.transfer.build`.
    """
    analysed = _as_analysed(blade, axis)
    rpm = np.asarray(rpm, dtype=float)
    Om2 = (rpm * RPM_TO_RAD_S) ** 2
    T = tensions(analysed, Om2)  # (S, n_seg), tip first
    for r, t in zip(rpm, T):
        check_tension(analysed, t, float(r), x_max)
    template = assemble(blade, float(rpm[-1]), axis, pitch, x_max=x_max)
    scale = template.chain.scale
    fields = scale[:, None] * segment_fields(analysed, T, axis, "default", pitch) / scale[None, :]
    elements = segment_matrices(fields[:, ::-1], template.chain.dim)
    return SpeedSystems(template=template, rpm=rpm, elements=elements, omega2=Om2,
                        tension_scaled=T[:, ::-1] * scale[0])


def _condensed_eigenpairs(ss: SpeedSystems, modes: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``modes`` lowest eigenpairs of every speed: (S, modes) w^2 and (S, n, modes) scaled vectors.

    The massless unknowns are condensed exactly (as in `mykl.eigen`); the condensed problems
    are solved as one stack.
    """
    import scipy.linalg

    t = ss.template
    K = ss.K_scaled()
    a = t.massive
    b = massless(t)
    K_ba = K[:, b[:, None], a]
    R = np.linalg.solve(K[:, b[:, None], b], K_ba)
    K_c = K[:, a[:, None], a] - np.swapaxes(K_ba, -1, -2) @ R
    if t.diagonal_mass:
        s = 1.0 / np.sqrt(t.mass_diagonal[a])
        A, S = K_c * np.outer(s, s), None
    else:
        A, S = _reduce_mass(K_c, t.M_scaled[np.ix_(a, a)])
    if A.shape[-1] <= STACK_LIMIT:
        w2, u = np.linalg.eigh(A)
        w2, u = w2[:, :modes], u[:, :, :modes]
    else:
        pairs = [scipy.linalg.eigh(Ai, driver="evr", check_finite=False, subset_by_index=(0, modes - 1))
                 for Ai in A]
        w2, u = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    x = np.zeros((ss.rpm.size, t.n, modes))
    x[:, a] = u * s[:, None] if S is None else S @ u
    x[:, b] = -R @ x[:, a]
    return w2, x


def batched(blade: Blade, axis: str) -> bool:
    """Whether `solve_speeds` applies: the default convention's lumped blade without torsion, dense-sized."""
    from .flt import needs_torsion

    if needs_torsion(blade, axis):
        return False
    d = 2 if axis == "coupled" else 1
    return int(np.count_nonzero(blade.mass[1:] > 0)) * d <= DENSE_LIMIT


def solve_speeds(blade: Blade, rpm: np.ndarray, axis: str, modes: int, pitch: float,
                 options: SolverOptions) -> tuple[list[ModalResult], list[float]]:
    """`mykl.solve(blade, r, axis, modes, pitch=pitch, method="eigen")` for every speed ``r`` of ``rpm``.

    Returns the results (the same roots and shapes as the per-speed calls) and the speeds (RPM)
    the batch could not certify, which were solved one by one (see the module text).
    """
    from .shapes import shapes_from_states
    from .solver import _check_available, solve

    ss = assemble_speeds(blade, rpm, axis, pitch, options.x_max)
    t = ss.template
    _check_available(t.chain, modes)
    Om = ss.rpm * RPM_TO_RAD_S
    delta = np.array([options.rigid_threshold(t.analysed, o) for o in Om])
    raw, x = _condensed_eigenpairs(ss, modes)
    moving, rest = rigid_modes(t), rigid_modes(dataclasses.replace(t, rpm=0.0))
    rigid = [rest if o**2 == 0.0 else moving for o in Om]
    c = certify(t, raw, x, ss.elements, ss.omega2, ss.tension_scaled, rigid, delta, options.repeat_tol)
    w2 = c.w2
    st = states(t, c.x, w2, elements=ss.elements, omega2=ss.omega2)  # (S, k, stations, D)
    results, alone = [], []
    for i, r in enumerate(ss.rpm):
        r = float(r)
        if c.unstable[i] or c.unresolved[i] or c.rough[i]:  # the per-speed solve raises, refines or hands over
            results.append(solve(blade, r, axis, modes=modes, pitch=pitch, options=options, method="eigen"))
            alone.append(r)
            continue
        shapes = shapes_from_states(st[i], blade, w2[i], options)
        results.append(ModalResult(blade=blade, rpm=r, axis=axis, convention="default", omega=np.sqrt(w2[i]),
                                   centrifugal_force=blade.centrifugal_force(r), shapes=shapes, pitch=pitch,
                                   search="eigen"))
    return results, alone
