"""SymPy derivation of the torsion (Holzer-Myklestad) point and field relations.

The torsion analogue of `mykl.derivation` (thesis Eqs. 24-32 for bending): the blade is
cut into stations carrying lumped rotary inertia, joined by massless segments that carry
torque only. Everything numeric in `mykl.torsion` comes from the matrices derived here.

State vector and sign conventions
---------------------------------
At a station the torsion state is ``[T, phi]``:

``phi``
    the elastic twist of the section about the elastic axis (rad), positive nose up
    (leading edge up, the sense that increases the pitch angle);
``T``
    the internal torque of the segment just *inboard* of the station, ``T = GJ dphi/dr``
    (force x length): the torque that the outboard part of the blade exerts on the inboard
    part, positive about the outward radial axis.

As in the bending derivation, station ``n`` is inboard of station ``n+1`` (numbered from the
tip) and the relations carry the state from ``n+1`` to ``n``: ``X_n = P_n F_n X_{n+1}``.

Field (massless segment of length ``l`` and stiffness ``GJ``)
    No inertia, so the torque is the same at both ends, ``T_n^- = T_{n+1}``; the twist
    grows linearly along it, ``GJ (phi_{n+1} - phi_n) / l = T_{n+1}``, so
    ``phi_n = phi_{n+1} - (l / GJ) T_{n+1}``. On a rotating blade with ``tension_radius`` the
    segment's ``GJ`` is ``GJ + T_c k_A^2``, stiffened by its centrifugal tension ``T_c`` (the trapeze
    effect, `mykl.torsion.segment_gj`): the same relation with a larger stiffness.

Point (lumped station, torsional inertia ``I = I_flap + I_lag`` about the elastic axis)
    Torques on the station about the outward axis, in simple harmonic motion at ``omega``:
    ``+T_{n+1}`` from the outboard segment, ``-T_n`` from the inboard one, the restoring
    propeller moment ``-P phi_n`` and the inertia torque ``+I omega^2 phi_n`` (d'Alembert):

        T_{n+1} - T_n - P phi_n + I omega^2 phi_n = 0,

    so ``T_n = T_{n+1} + (I omega^2 - P) phi_n`` and the twist is continuous.

Propeller moment
    A section at pitch ``theta`` (chord to the plane of rotation) twisted by ``phi`` feels,
    from the centrifugal field, the restoring torque
    ``P phi = Omega^2 (I_lag - I_flap) cos(2 theta) phi``: the potential of the centrifugal
    field over the section is ``-1/2 Omega^2 (sum dm y^2)`` with ``y`` the in-plane chordwise
    coordinate, and rotating the section by ``phi`` about the elastic axis changes it by
    ``1/2 Omega^2 (I_lag - I_flap) cos(2 theta) phi^2`` to second order (``I_lag`` = sum
    ``dm eta^2``, ``I_flap`` = sum ``dm zeta^2`` about the elastic axis, eta chordwise, zeta
    normal to the chord).

Root
    Clamped in pitch: ``phi_root = 0``. With a pitch-link spring ``k_p`` the root station
    (with its own inertia and propeller moment applied by the point relation) is held by
    the spring: ``T_root = k_p phi_root``.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np
import sympy as sp

T1, phi1 = sp.symbols("T_{n+1} phi_{n+1}")
Tn, phin = sp.symbols("T_n phi_n")
I_tor, P_prop, w, l, GJ = sp.symbols("I_n P_n omega l GJ", real=True)
Om, theta, I_flap, I_lag = sp.symbols("Omega theta I_flap I_lag", real=True)

STATE_OUT = sp.Matrix([T1, phi1])
STATE_IN = sp.Matrix([Tn, phin])


@cache
def propeller_moment() -> sp.Expr:
    """The propeller-moment stiffness ``P`` of a station: d^2/dphi^2 of its centrifugal potential.

    The potential of the centrifugal field over the section is ``-1/2 Omega^2 sum dm y^2``;
    a mass element at chordwise ``eta`` and normal ``zeta`` (about the elastic axis, the
    section pitched by ``theta`` and twisted by ``phi``) is at in-plane ``y = eta cos(theta +
    phi) - zeta sin(theta + phi)``. Summing with ``sum dm eta^2 = I_lag``, ``sum dm zeta^2 =
    I_flap`` and no product of inertia (principal section axes) gives the potential; its
    second derivative at ``phi = 0`` is the stiffness.
    """
    phi, eta, zeta = sp.symbols("phi eta zeta", real=True)
    y = eta * sp.cos(theta + phi) - zeta * sp.sin(theta + phi)
    potential = sp.expand(-sp.Rational(1, 2) * Om**2 * y**2)
    # sum over the section: eta^2 -> I_lag, zeta^2 -> I_flap, eta zeta -> 0
    potential = potential.subs(eta * zeta, 0)
    potential = sp.expand(potential).subs({eta**2: I_lag, zeta**2: I_flap})
    return sp.simplify(sp.trigsimp(sp.diff(potential, phi, 2).subs(phi, 0)))


def field_relations() -> list[sp.Eq]:
    """Massless segment: torque unchanged, twist by ``l T / GJ`` (see the module docstring)."""
    return [sp.Eq(Tn, T1), sp.Eq(GJ * (phi1 - phin) / l, T1)]


def point_relations(inertia: sp.Expr = I_tor, propeller: sp.Expr = P_prop) -> list[sp.Eq]:
    """Lumped station: torque balance with the inertia and propeller torques; twist continuous."""
    return [sp.Eq(T1 - Tn - propeller * phi1 + inertia * w**2 * phi1, 0), sp.Eq(phin, phi1)]


def _matrix(relations: list[sp.Eq]) -> sp.Matrix:
    sol = sp.solve(relations, list(STATE_IN), dict=True)[0]
    return sp.Matrix([[sp.expand(sol[s]).coeff(o) for o in STATE_OUT] for s in STATE_IN])


@cache
def field_matrix() -> sp.Matrix:
    """``[[1, 0], [-l/GJ, 1]]``: the state just outboard of station n from the state at n+1."""
    return _matrix(field_relations())


@cache
def point_matrix() -> sp.Matrix:
    """``[[1, I omega^2 - P], [0, 1]]``: the state at station n from the state just outboard of it."""
    return _matrix(point_relations())


@cache
def numeric_propeller() -> Callable[..., np.ndarray]:
    """NumPy function ``P(Omega, I_flap, I_lag, theta)`` of `propeller_moment` (theta in rad)."""
    return sp.lambdify((Om, I_flap, I_lag, theta), propeller_moment(), "numpy")


@cache
def numeric_matrices() -> tuple[Callable[..., np.ndarray], Callable[..., np.ndarray]]:
    """NumPy functions ``field(l, GJ)`` and ``point(I omega^2 - P)`` returning the 2x2 entries.

    Each returns the four entries ``(a, b, c, d)`` of ``[[a, b], [c, d]]`` as arrays broadcast
    over the arguments (so batches of trial frequencies cost no Python loop).
    """
    lam = sp.Symbol("lambda")
    F = field_matrix()
    P = point_matrix().subs(I_tor * w**2 - P_prop, lam)
    P = P.subs(P_prop, I_tor * w**2 - lam)
    f = sp.lambdify((l, GJ), list(F), "numpy")
    p = sp.lambdify((lam,), list(sp.simplify(P)), "numpy")
    return f, p


# --------------------------------------------------- flap-lag-torsion station
#: the station's generalised displacements in rotor axes, in the order of the point relation
Zs, thFs, Xs, thEs, phis = sp.symbols("Z theta_F X theta_E phi", real=True)
STATION_DOFS = (Zs, thFs, Xs, thEs, phis)
m_s, e_s, r_s, beta = sp.symbols("m e r beta", real=True)


def _section_point(eta: sp.Expr, zeta: sp.Expr, q: tuple) -> sp.Matrix:
    """Position (radial, in-plane X, out-of-plane Z) of the section point at chordwise ``eta``, normal ``zeta``.

    The section, its chord at ``beta`` to the plane of rotation (the leading edge, +eta, toward
    +X and raised for beta > 0), is twisted by ``phi`` about the radial axis, then tilted with
    the deflected elastic axis (slopes ``theta_E = dX/dr``, ``theta_F = dZ/dr``) by the rotation
    vector ``psi = (0, -theta_F, theta_E)`` to second order (twist measured about the deflected axis).
    """
    Z, thF, X, thE, phi = q
    a = beta + phi
    d0 = sp.Matrix([0, eta * sp.cos(a) - zeta * sp.sin(a), eta * sp.sin(a) + zeta * sp.cos(a)])
    psi = sp.Matrix([0, -thF, thE])
    d = d0 + psi.cross(d0) + psi.cross(psi.cross(d0)) / 2
    return sp.Matrix([r_s, X, Z]) + d


def _section_sum(expr: sp.Expr, eta: sp.Symbol, zeta: sp.Symbol) -> sp.Expr:
    """Sum of ``expr`` over the section's mass: moments 1 -> m, eta -> m e, zeta -> 0, eta^2 -> I_lag,
    zeta^2 -> I_flap, eta zeta -> 0 (about the elastic axis; principal section axes)."""
    poly = sp.Poly(sp.expand(expr), eta, zeta)
    moments = {(0, 0): m_s, (1, 0): m_s * e_s, (0, 1): 0, (2, 0): I_lag, (0, 2): I_flap, (1, 1): 0}
    total = sp.S.Zero
    for (i, j), coeff in poly.terms():
        if (i, j) not in moments:
            raise ValueError(f"section moment eta^{i} zeta^{j} is not a station property")  # pragma: no cover
        total += coeff * moments[(i, j)]
    return sp.expand(total)


@cache
def station_matrices() -> tuple[sp.Matrix, sp.Matrix]:
    """Mass and stiffness matrices ``(M_p, K_p)`` of a lumped station on ``(Z, theta_F, X, theta_E, phi)``.

    From the energies of the station's mass in the rotating frame (rotor speed ``Omega`` about
    the out-of-plane axis), each section point placed by `_section_point`:

    * kinetic energy ``1/2 sum dm |dp/dt|^2`` (Coriolis terms dropped, as in the flap-lag
      analysis): ``M_p`` is its Hessian in the velocities. It holds the translational masses,
      the inertial flap-torsion and lag-torsion coupling ``m e cos(beta)``, ``-m e sin(beta)``
      of the offset centre of mass, the torsional inertia ``I_flap + I_lag`` and the rotary
      inertias ``I_flap`` (about the chord) and ``I_lag`` (about the normal) of the slopes;
    * centrifugal potential ``-1/2 Omega^2 sum dm (p_r^2 + p_X^2)`` to second order: ``K_p`` is
      its Hessian. It holds the in-plane ``-m Omega^2`` (the edgewise ``m (w^2 + Omega^2)``),
      the propeller moment ``Omega^2 (I_lag - I_flap) cos(2 beta)``, the in-plane offset
      coupling ``m Omega^2 e sin(beta)``, the centrifugal force ``m Omega^2 r`` acting at the
      offset ``e`` (coupling the twist with the slopes: ``m Omega^2 r e cos(beta)`` flap,
      ``-m Omega^2 r e sin(beta)`` lag) and the centrifugal softening of the rotary inertias.

    The point relation is ``f_n = f_{n+1} - (K_p - omega^2 M_p) q_n`` with the station forces
    ``f = (S_F, M_F, S_E, M_E, T)`` conjugate to ``q`` (the sign rule of Eqs. 25 and 29:
    ``S_n = S_{n+1} + m omega^2 Z_n``). The radial second-order shortening of the elastic axis
    is the centrifugal tension of the segments (Eq. 24), not a station term.
    """
    eta, zeta = sp.symbols("eta zeta", real=True)
    q = STATION_DOFS
    p = _section_point(eta, zeta, q)
    at_rest = {v: 0 for v in q}
    # kinetic energy 1/2 qdot^T (J^T J) qdot with J = dp/dq at rest; potential: its Hessian at rest
    J = p.jacobian(sp.Matrix(q)).subs(at_rest)
    M = (J.T * J).applyfunc(lambda x: sp.factor_terms(_section_sum(x, eta, zeta)))
    # potential -1/2 Omega^2 (p_r^2 + p_X^2): its Hessian at rest is -Omega^2 sum (grad p grad p^T + p Hess p)
    H = sp.zeros(5, 5)
    for c in (p[0], p[1]):
        grad = sp.Matrix([[sp.diff(c, v) for v in q]]).subs(at_rest)
        H += -Om**2 * (grad.T * grad + c.subs(at_rest) * sp.hessian(c, q).subs(at_rest))
    K = H.applyfunc(lambda x: sp.factor_terms(_section_sum(sp.expand_trig(x), eta, zeta)))
    return M, K


@cache
def numeric_station() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """NumPy ``f(m, e, I_flap, I_lag, r, beta, Omega) -> (M_p, K_p)``, each (..., 5, 5), broadcast over stations."""
    M, K = station_matrices()
    args = (m_s, e_s, I_flap, I_lag, r_s, beta, Om)
    fm = sp.lambdify(args, M.tolist(), "numpy")
    fk = sp.lambdify(args, K.tolist(), "numpy")

    def station(*values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        values = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values])
        shape = values[0].shape
        out = []
        for fn in (fm, fk):
            entries = [[np.broadcast_to(np.asarray(x, dtype=float), shape) for x in row] for row in fn(*values)]
            out.append(np.moveaxis(np.array(entries), (0, 1), (-2, -1)))
        return out[0], out[1]

    return station
