"""The continuum rotating rod in torsion with the trapeze effect, by shooting (independent of mykl's chains).

``((GJ + T(r) k_A^2) phi')' + (i_p omega^2 - p) phi = 0`` on ``R0 <= r <= R0 + L``, with the centrifugal
tension of a uniform rod ``T(r) = m Omega^2 ((R0 + L)^2 - r^2) / 2``, the propeller moment per unit length
``p = Omega^2 (i_lag - i_flap)`` (zero twist), clamped in pitch at the root (``phi = 0``) and free at the tip
(no torque). The twist is integrated from the tip inward (DOP853, rtol 1e-12) and each frequency is the zero
of the root twist (Brent, 1e-13) in a bracket around a guess.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def torsion_frequencies(r0: float, length: float, m: float, gj: float, k_a: float, i_flap: float, i_lag: float,
                        Omega: float, near: np.ndarray, spread: float = 0.05) -> np.ndarray:
    """The rod's torsion frequencies (rad/s) within ``spread`` of each guess in ``near``: per unit length ``m``
    (mass), ``i_flap``, ``i_lag`` (section inertias), ``gj``, ``k_a`` (length), ``Omega`` rad/s."""
    tip = r0 + length
    i_p, p = i_flap + i_lag, Omega**2 * (i_lag - i_flap)

    def root_twist(w: float) -> float:
        def rhs(x, y):  # y = (phi, tau), tau = (GJ + T k_A^2) phi' the torque
            return [y[1] / (gj + m * Omega**2 * (tip**2 - x**2) / 2 * k_a**2), -(i_p * w * w - p) * y[0]]
        return solve_ivp(rhs, (tip, r0), [1.0, 0.0], rtol=1e-12, atol=1e-14, method="DOP853").y[0, -1]

    return np.array([brentq(root_twist, (1 - spread) * w, (1 + spread) * w, xtol=1e-13) for w in near])
