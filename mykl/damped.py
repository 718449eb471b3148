"""Damped free vibration: complex roots, frequency and damping ratio of every mode.

The lumped blade's assembled matrices (`mykl.eigen.assemble`: the stiffness ``K(Omega)`` of the
exactly tensioned massless segments with the root springs, the block-diagonal station mass ``M``:
the station masses on the deflections and, for a blade with ``flap_inertia`` or ``lag_inertia``,
the rotary inertia on the slopes, `mykl.rotary`) get two kinds of damping:

* **structural**, a loss factor ``g`` on the blade's bending stiffness: ``K + i g K_b`` with
  ``K_b`` the bending stiffness at rest (``K(0)`` without the root springs), the complex
  stiffness `mykl.respond` uses (``EI (1 + i g)``), here frequency-independent;
* the **lag damper** ``C`` (the blade's ``lag_damper``) across the root's lag rotation.

Free motion ``x exp(s t)`` satisfies ``(s^2 M + s C + K*) x = 0``. How the roots are found, and
why none is missed: the unknowns with neither inertia nor damping (the slopes without rotary
inertia, other than the damped root rotation) are condensed out exactly (static condensation),
leaving the massive unknowns ``x_a`` (the deflections and the slopes with inertia) and, when it has
no inertia of its own, the damped rotation ``x_c``. In the principal coordinates of the mass
``M_a`` (`mykl.eigen_solve.mass_coordinates`, the treatment of the assembled eigenproblem: its
null directions are massless and condensed too, unless the damper acts on them) the first-order
system

    y_a' = v_a,   diag(mu) v_a' = -(K_aa y_a + K_ac y_c + C_aa v_a + C_ac y_c'),
    C_cc y_c' = -(K_ca y_a + K_cc y_c + C_ca v_a)

is a standard eigenproblem of size ``2 n_a + n_c`` (``n_a`` moving mass coordinates, ``n_c`` = 1
with a damper on a massless root rotation, else 0; a damped rotation with inertia is simply a
massive unknown with damping, ``C_aa``), solved completely by LAPACK (``numpy.linalg.eig``): every
root of the lumped model is returned, with nothing to bracket or track. A damper too weak to resolve beside
the modes (its relaxation rate ``K / C`` above `WEAK_DAMPER` times their highest frequency: its rate would
swamp their roots in LAPACK's rounding) is left out of that eigenproblem; its relaxation root is
``-x^T K x / x^T C x`` and its small effect on the modes is restored by the polishing step on the full
pencil. Oscillatory modes come in conjugate pairs (the one with ``Im s > 0`` is kept); a damper on a
massless rotation adds one real root (its relaxation). The polishing step (`_refine`) takes the stiffness
``x^T K x`` summed segment by segment from the deformations (`_stiffness_form`), as the eigen path of
`mykl.solve` does: a soft root spring beside stiff segments keeps its frequency to rounding, and a mode
that LAPACK's rounding split into a real pair comes back as a mode (`_reclassified`).

With a loss factor the roots are no longer conjugate pairs: each mode's ``s`` with ``Im s > 0``
is kept; its mirror ``-conj``-like partner with ``Im s < 0`` and ``Re s > 0`` is the well-known
non-causal artefact of a constant complex stiffness (exact for harmonic motion only) and is dropped.

``frequency`` is ``|s|`` (the undamped-equivalent natural frequency), ``damped_frequency``
``Im s``, ``damping_ratio`` ``zeta = -Re s / |s|``. Undamped, the roots are ``+-i w_k`` with the
frequencies of `mykl.solve`; a rigid lagging blade with a damper has the single-DOF root of
`mykl.root.rigid_damped_root` (its moment of inertia about the hinge ``sum m (r - e)^2 + sum I_lag``:
the sections turn with the blade; the lag rotation adds no centrifugal stiffness).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .blade import Blade, resolve
from .checks import BENDING_AXES, check_choice, check_loss_factor, rad_s_to_cpm, rpm_to_rad_s, speed_of
from .eigen_solve import mass_coordinates, rigid_modes
from .flt import refuse_flap_lag_only
from .response import readonly
from .root import root_damper
from .tables import Table
from .units import label

AXES = BENDING_AXES


@dataclass(frozen=True, eq=False)
class DampedModes:
    """Complex roots ``s`` (1/s) of the damped lumped blade, one per oscillatory mode (Im s > 0), by frequency.

    ``relaxation``: the real roots (1/s, negative: decaying without oscillation), e.g. the lag
    damper's own. ``deflection`` (modes, stations) complex shapes at the stations, root first,
    scaled to a unit largest component (the coupled analysis: (modes, stations, 2) flatwise, edgewise).
    ``rigid``: the number of rigid-body modes (a hinged blade at rest), whose roots ``s = 0`` are left out of
    both (`mykl.solve` lists them as ``omega = 0``); a damper on a rigid rotation leaves its relaxation root.
    """

    blade: Blade
    rpm: float
    axis: str
    damping: float
    roots: np.ndarray
    relaxation: np.ndarray
    deflection: np.ndarray
    rigid: int = 0

    @property
    def frequency(self) -> np.ndarray:
        """``|s|`` (rad/s): the undamped-equivalent natural frequency."""
        return np.abs(self.roots)

    @property
    def damped_frequency(self) -> np.ndarray:
        """``Im s`` (rad/s)."""
        return self.roots.imag

    @property
    def damping_ratio(self) -> np.ndarray:
        """``zeta = -Re s / |s|`` (dimensionless; negative is unstable)."""
        return -self.roots.real / np.abs(self.roots)

    @property
    def per_rev(self) -> np.ndarray:
        om = rpm_to_rad_s(self.rpm)
        return self.frequency / om if om > 0 else np.full(self.roots.shape, math.nan)

    @property
    def _damper(self) -> str:
        """The blade's lag damper with its unit, as printed."""
        return f"{self.blade.lag_damper:g} {label(self.blade.units, 'damper')}"

    def table(self) -> Table:
        """The damped modes as a `mykl.tables.Table` (``print`` it for text).

        Returns
        -------
        Table
            Columns ``mode``, ``abs_s`` (``|s|``, rad/s), ``cpm`` (``|s|`` in cycles per minute),
            ``per_rev`` (``|s| / Omega``) and ``damping_ratio`` (``-Re s / |s|``, dimensionless); in the
            CSV, ``abs_s_rad_per_s``.
        """
        rows = [{"mode": k + 1, "abs_s": float(abs(s)), "cpm": float(rad_s_to_cpm(abs(s))),
                 "per_rev": float(self.per_rev[k]), "damping_ratio": float(self.damping_ratio[k])}
                for k, s in enumerate(self.roots)]
        return Table(("mode", "abs_s", "cpm", "per_rev", "damping_ratio"), rows,
                     title=f"{self.blade.name or 'blade'}: damped {self.axis} modes at {self.rpm:g} RPM, loss factor "
                           f"{self.damping:g}, lag damper {self._damper}",
                     formats={"abs_s": ".5f", "cpm": ".3f", "per_rev": ".4f", "damping_ratio": ".5f"},
                     headers={"abs_s": "|s|", "per_rev": "per rev", "damping_ratio": "damping ratio"},
                     units={"abs_s": "rad/s"},
                     widths={"mode": 4, "abs_s": 12, "cpm": 10, "per_rev": 8, "damping_ratio": 13}, missing="nan")

    def __repr__(self) -> str:
        n = self.roots.size
        ratios = ", ".join(f"{z:.3g}" for z in self.damping_ratio[:3]) + (", ..." if n > 3 else "")
        rigid = f" (and {self.rigid} rigid)" if self.rigid else ""
        return (f"DampedModes({self.blade.name or 'blade'}, {self.axis}, {self.rpm:g} RPM, {n} modes{rigid}, "
                f"lag damper {self._damper}, g = {self.damping:g}; damping ratio {ratios})")


def _matrices(blade: Blade, rpm: float, axis: str, g: float) -> tuple[np.ndarray, np.ndarray, object]:
    """(K*, c) and the system: complex stiffness and damper per unknown, in the system's scaling.

    The scaled unknowns ``D x`` (``D = diag(dof_scale)``) have the stiffness ``K_scaled``, the mass
    ``M_scaled`` and the damping ``force_scale C / dof_scale^2`` (the same roots ``s``)."""
    from .eigen import assemble

    system = assemble(blade, rpm, axis)
    K = np.array(system.K_scaled, dtype=complex)
    scale = np.outer(system.dof_scale, system.dof_scale)
    if g > 0:
        rest = assemble(blade, 0.0, axis)  # the loss factor is the blade's, not the root spring's
        bending = (rest.K_scaled - np.diag(rest.spring)) * (np.outer(rest.dof_scale, rest.dof_scale)
                                                            / rest.force_scale)
        K = K + 1j * g * (system.force_scale * bending / scale)
    c = np.zeros(system.n)
    for direction, idx in _root_slopes(system, axis).items():
        c[idx] = root_damper(blade, direction) * system.force_scale / system.dof_scale[idx] ** 2
    return K, c, system


def _root_slopes(system, axis: str) -> dict[str, int]:
    """Index of each direction's free root rotation among the unknowns (absent where the root clamps it)."""
    names = {"flatwise": {"theta": "flatwise"}, "edgewise": {"theta": "edgewise"},
             "coupled": {"theta_F": "flatwise", "theta_E": "edgewise"}}[axis]
    return {names[name]: i for i, (station, name) in enumerate(system.dofs) if station == 0 and name in names}


def damped_modes(blade: Blade | str, rpm: float | None = None, axis: str = "edgewise",
                 damping: float = 0.0) -> DampedModes:
    """All damped modes of ``blade`` at ``rpm`` (see the module docstring for the model and the method).

    Parameters
    ----------
    blade : Blade or str
    rpm : float, optional
        Rotor speed, RPM (default the blade's nominal speed).
    axis : {"edgewise", "flatwise", "coupled"}
        The lag damper acts on the edgewise (in-plane) root rotation.
    damping : float
        Structural loss factor ``g >= 0`` of the bending stiffness.
    """
    blade = resolve(blade)
    check_choice("axis", axis, AXES)
    refuse_flap_lag_only(blade, axis, "mykl.damped_modes")
    rpm = speed_of(blade, rpm)
    g = check_loss_factor(damping)
    K, c, system = _matrices(blade, rpm, axis, g)
    kept = np.union1d(system.massive, np.flatnonzero(c > 0))
    pencil = (_condensed(K, kept), system.M_scaled[np.ix_(kept, kept)], c[kept])
    s, x = _roots(*pencil)
    rigid = rigid_modes(system)
    zero = _zero_roots(s, rigid, c)
    oscillatory = (s.imag > 1e-9 * np.abs(s)) & ~zero
    real = (np.abs(s.imag) <= 1e-9 * np.abs(s)) & ~zero
    largest = float(np.abs(s).max(initial=0.0))
    form = _stiffness_form(system, K, kept)
    roots, x_osc = _refine(*pencil, s[oscillatory], x[:, oscillatory], largest, form)
    slow, x_slow = _refine(*pencil, s[real].real.astype(complex), x[:, real], largest, form)  # slow ones too
    roots, x_osc, relaxation = _reclassified(roots, x_osc, slow, x_slow)
    shapes = x_osc / system.dof_scale[kept][:, None]
    deflection = _station_shapes(system, kept, shapes)
    return DampedModes(blade=blade, rpm=rpm, axis=axis, damping=g, roots=readonly(roots),
                       relaxation=readonly(np.sort(relaxation)), deflection=readonly(deflection),
                       rigid=int(rigid.shape[1]))


def _reclassified(roots: np.ndarray, x: np.ndarray, slow: np.ndarray, x_slow: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The polished oscillatory roots (and vectors) by ``|s|``, and the real ones: a real root the polishing
    turns complex is an oscillatory mode that the first-order eigenproblem's rounding split into a real pair (a
    soft root beside stiff segments): it joins the modes (as its ``Im s > 0`` root, once)."""
    turned = np.abs(slow.imag) > 1e-9 * np.abs(slow)
    for s, v in zip(slow[turned], x_slow[:, turned].T):
        s, v = (s, v) if s.imag > 0 else (np.conj(s), np.conj(v))
        if not np.any(np.abs(roots - s) <= 1e-9 * abs(s)):
            roots, x = np.append(roots, s), np.column_stack([x, v])
    order = np.argsort(np.abs(roots), kind="stable")
    return roots[order], x[:, order], slow[~turned].real


def _zero_roots(s: np.ndarray, rigid: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Which roots ``s`` are the rigid-body modes' ``s = 0`` (bool mask).

    Each exact rigid mode (`mykl.eigen_solve.rigid_modes`: a free hinge at rest, a lag hinge on the axis)
    is a double root ``s = 0``, or a single one when a damper acts on it (its other root is the damper's
    relaxation). LAPACK returns a double zero split by rounding into a pair of size ``sqrt(eps) |s|_max``,
    real or complex, that no threshold tells from a slow mode; their number is known exactly, so the
    smallest that many roots are the rigid ones.
    """
    n_zero = sum(1 if float(v @ (c * v)) > 0 else 2 for v in rigid.T)
    zero = np.zeros(s.shape, dtype=bool)
    zero[np.argsort(np.abs(s), kind="stable")[:n_zero]] = True
    return zero


def _stiffness_form(system, K: np.ndarray, kept: np.ndarray):
    """``y -> x^T K x`` for (complex) vectors ``y`` (columns) of the unknowns ``kept``, the others in static equilibrium
    (``x^T K x = y^T K_condensed y``), its real stiffness summed segment by segment from the segments' deformations
    (`mykl.eigen_energy.total_energy`, the eigen path's Rayleigh quotients) instead of the matrix product.

    A soft root spring or rotation beside stiff segments is a small stiffness among large matrix entries; the
    product loses it in their rounding (the lag mode of the H-3R on a 100 lbf in/rad spring, resampled to 200
    segments, came out 2e-4 off), the deformations keep it. A complex ``y = a + i b`` needs the real energies of
    ``a``, ``b`` and ``a + b``; the loss factor's imaginary stiffness ``i g K_b`` is added by its product.
    """
    import scipy.linalg

    from .eigen_energy import total_energy

    free = np.setdiff1d(np.arange(K.shape[0]), kept)
    K_imag = K.imag
    static = scipy.linalg.lu_factor(K[np.ix_(free, free)]) if free.size else None  # once for every root
    K_fk = K[np.ix_(free, kept)]

    def energy(v: np.ndarray) -> np.ndarray:
        return total_energy(system.elements, system, system.omega2, system.tension_scaled, v)[0]

    def form(y: np.ndarray) -> np.ndarray:  # y (kept, k): one form per column
        x = np.zeros((K.shape[0], y.shape[1]), dtype=complex)
        x[kept] = y
        if static is not None:
            x[free] = -scipy.linalg.lu_solve(static, K_fk @ y)
        a, b = x.real, x.imag
        e_a, e_b = energy(a), energy(b)
        out = (e_a - e_b) + 1j * (energy(a + b) - e_a - e_b)
        return out + 1j * np.einsum("ik,ij,jk->k", x, K_imag, x) if K_imag.any() else out

    return form


def _condensed(K: np.ndarray, kept: np.ndarray) -> np.ndarray:
    """``K`` on the unknowns ``kept`` with all the others (neither inertia nor damping) condensed out exactly."""
    b = np.setdiff1d(np.arange(K.shape[0]), kept)
    return K[np.ix_(kept, kept)] - K[np.ix_(kept, b)] @ np.linalg.solve(K[np.ix_(b, b)], K[np.ix_(b, kept)])


def _roots(K: np.ndarray, M: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every root ``s`` of ``(s^2 M + s diag(c) + K) x = 0`` and its vector ``x`` (n, roots).

    ``M`` is the stations' block-diagonal mass on these unknowns, ``c >= 0`` the dampers. In the
    principal coordinates of ``M`` (`mykl.eigen_solve.mass_coordinates`) the moving ones ``y_p``
    (masses ``mu``) are of second order; the massless ones are split by the damping they carry
    (the eigenvectors of its block): damped ``y_r`` (dampers ``nu``, of first order) and free ``y_u``
    (neither mass nor damping: condensed out exactly; ``M`` and ``C`` being semi-definite, a
    massless or undamped direction couples to nothing through them). The first-order system

        y_p' = v_p,   mu v_p' = -(K_pp y_p + K_pr y_r + C_pp v_p + C_pr y_r'),
        nu y_r' = -(K_rp y_p + K_rr y_r + C_rp v_p)

    of size ``2 n_p + n_r`` is solved completely by LAPACK (``numpy.linalg.eig``).
    """
    mu, V, moving = mass_coordinates(M)
    p, q = np.flatnonzero(moving), np.flatnonzero(~moving)
    C_q = (V[:, q].T * c) @ V[:, q]
    nu, W = np.linalg.eigh(C_q)
    damped = nu > 1e-12 * max(float(np.max(c, initial=0.0)), 0.0) if q.size else np.zeros(0, dtype=bool)

    def split(damped):  # columns of T: p, r (damped massless), u (free massless); K on p and r
        T = np.hstack([V[:, p], V[:, q] @ W[:, damped], V[:, q] @ W[:, ~damped]])
        n_r = int(np.count_nonzero(damped))
        return T, n_r, _condensed(T.T @ K @ T, np.arange(p.size + n_r))

    n_p = p.size
    T, n_r, Kz = split(damped)
    weak = _weak(Kz, mu[p], nu[damped], n_p)
    relax = np.zeros(0, dtype=complex), np.zeros((K.shape[0], 0))
    if weak.any():  # left out of the eigenproblem: their relaxation apart, their effect restored by `_refine`
        relax = _fast_relaxation(K, c, V[:, q] @ W[:, np.flatnonzero(damped)[weak]], V[:, q] @ W[:, ~damped])
        damped[np.flatnonzero(damped)[weak]] = False
        T, n_r, Kz = split(damped)
    Cz = (T[:, :n_p + n_r].T * c) @ T[:, :n_p + n_r]
    pp, rr = slice(0, n_p), slice(n_p, n_p + n_r)
    G_r = -np.hstack([Kz[rr, pp], Cz[rr, pp], Kz[rr, rr]]) / nu[damped][:, None]
    G_p = -(np.hstack([Kz[pp, pp], Cz[pp, pp], Kz[pp, rr]]) + Cz[pp, rr] @ G_r) / mu[p][:, None]
    A = np.vstack([np.hstack([np.zeros((n_p, n_p)), np.eye(n_p), np.zeros((n_p, n_r))]), G_p, G_r])
    s, vec = np.linalg.eig(A)
    y = np.vstack([vec[:n_p], vec[2 * n_p:]])
    full = T.T @ K @ T
    u = slice(n_p + n_r, None)
    y_u = -np.linalg.solve(full[u, u], full[u, :n_p + n_r] @ y)
    return np.concatenate([s, relax[0]]), np.hstack([T @ np.vstack([y, y_u]), relax[1]])


#: a damper on a massless rotation whose relaxation rate ``K / C`` exceeds this many times the highest frequency
#: of the moving unknowns is too weak to resolve in one eigenproblem with them (`_weak`)
WEAK_DAMPER = 1e6


def _weak(Kz: np.ndarray, mu: np.ndarray, nu: np.ndarray, n_p: int) -> np.ndarray:
    """Which damped massless directions (dampers ``nu``) relax faster than `WEAK_DAMPER` times the highest
    frequency of the moving ones (bool mask).

    Such a damper puts the rate ``K_rr / nu`` into the first-order matrix beside frequencies of order
    ``sqrt(K / mu)``: LAPACK's absolute error, the rounding times the largest root, then swamps the low roots (it
    reports a tiny damper's slow modes as unstable, or meets an overflow). Left out of the eigenproblem (its
    direction condensed as undamped), its effect on every mode, of relative order ``w / rate`` or smaller, is
    restored by `_refine` on the full pencil, and its own relaxation root by `_fast_relaxation`. The highest
    frequency is bounded above by Gershgorin's circles of the mass-scaled stiffness.
    """
    if nu.size == 0:
        return np.zeros(0, dtype=bool)
    scale = 1.0 / np.sqrt(mu)
    top = math.sqrt(float(np.max(np.abs(Kz[:n_p, :n_p]) * np.outer(scale, scale) @ np.ones(n_p), initial=0.0)))
    with np.errstate(over="ignore"):  # a rate beyond floating point is infinitely fast: weak
        rate = np.abs(np.diag(Kz)[n_p:]) / nu
    return rate > WEAK_DAMPER * top


def _fast_relaxation(K: np.ndarray, c: np.ndarray, fast: np.ndarray, free: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The relaxation roots ``s = -x^T K x / x^T C x`` (and vectors ``x``) of the weak dampers' directions ``fast``
    (columns), the moving unknowns held (their inertia is infinite at such a rate) and the free massless
    directions ``free`` in static equilibrium."""
    roots, vectors = [], []
    for k in range(fast.shape[1]):
        v = fast[:, k]
        x = v - free @ np.linalg.solve(free.T @ K @ free, free.T @ K @ v) if free.shape[1] else v
        with np.errstate(over="ignore"):  # beyond floating point: -inf, the limit of a vanishing damper
            roots.append(-(x @ K @ x) / (x @ (c * x)))
        vectors.append(x)
    return np.array(roots, dtype=complex), np.array(vectors).T.reshape(K.shape[0], -1)


def _refine(K: np.ndarray, M: np.ndarray, c: np.ndarray, roots: np.ndarray, x: np.ndarray,
            largest: float, form=None) -> tuple[np.ndarray, np.ndarray]:
    """Each root ``s`` and vector ``x`` of ``P(s) = s^2 M + s diag(c) + K`` polished by one step of
    inverse iteration, ``x <- P(s)^-1 P'(s) x``, and the two-sided Rayleigh functional: the root of
    ``x^T P(s) x = 0`` nearest ``s`` (``P`` is complex symmetric, so ``x^T`` is its left vector and the
    root's error is of second order in the vector's). The eigenvalues of the first-order matrix carry
    an absolute error of the order of the rounding times the largest root (the slopes' rotary inertia
    makes it far larger than the lowest); the step brings the low roots to the rounding of ``K``. Only
    the roots below 1 % of the ``largest`` are polished: above, that error is already below 1e-13."""
    C = np.diag(c)
    roots, x = roots.copy(), x.astype(complex)
    stepped, vectors = [], []
    for k in np.flatnonzero(np.abs(roots) < 1e-2 * largest):
        s = roots[k]
        try:
            y = np.linalg.solve(s * s * M + s * C + K, (2 * s * M + C) @ x[:, k])
        except np.linalg.LinAlgError:  # s exactly a root: nothing to polish
            continue
        with np.errstate(over="ignore"):
            norm = np.linalg.norm(y)
        if not 0 < norm < math.inf:  # the step leaves floating point (a damper beyond it): keep the root
            continue
        stepped.append(k)
        vectors.append(y / norm)
    if not stepped:
        return roots, x
    Y = np.column_stack(vectors)
    mass, damping = (np.einsum("ik,ij,jk->k", Y, A, Y) for A in (M, C))
    stiffness = np.einsum("ik,ij,jk->k", Y, K, Y) if form is None else form(Y)
    for j, k in enumerate(stepped):
        candidates = np.roots([mass[j], damping[j], stiffness[j]])
        if candidates.size == 0:  # a vector without mass or damping (a locked rotation): nothing to polish
            continue
        roots[k] = candidates[np.argmin(np.abs(candidates - roots[k]))]
        x[:, k] = Y[:, j]
    return roots, x


def _station_shapes(system, kept: np.ndarray, shapes: np.ndarray) -> np.ndarray:
    """Deflection shapes per station (root first) from the kept unknowns' rows (physical units), scaled to a
    unit largest component."""
    n_st = system.blade.n_stations
    offset = n_st - (max(st for st, _ in system.dofs) + 1)  # stations inboard of an outboard lag hinge
    coupled = system.axis == "coupled"
    out = np.zeros((shapes.shape[1], n_st, 2) if coupled else (shapes.shape[1], n_st), dtype=complex)
    for row, i in enumerate(kept):
        station, name = system.dofs[i]
        if name not in ("Z", "X"):
            continue
        if coupled:
            out[:, offset + station, 0 if name == "Z" else 1] = shapes[row]
        else:
            out[:, offset + station] = shapes[row]
    if out.shape[0] == 0:  # no oscillatory mode (a hinged blade at rest with one mass: rigid motion only)
        return out
    flat = out.reshape(out.shape[0], -1)
    peak = flat[np.arange(flat.shape[0]), np.argmax(np.abs(flat), axis=1)]
    return out / peak.reshape((-1,) + (1,) * (out.ndim - 1))
