"""The coupled damped modes (`mykl.damped_modes`, a quadratic eigenproblem) against the coupled forced response
(`mykl.respond`, the transfer chain with a load column), two independent computations of the same damped blade.

A mode of undamped-equivalent frequency ``w_n`` and damping ratio ``zeta`` makes the receptance peak, and its
half-power frequencies ``w_1, w_2`` satisfy, for a single degree of freedom exactly,
``w_{1,2}^2 = w_n^2 (1 - 2 zeta^2 -+ 2 zeta sqrt(1 - zeta^2))``; inverting them gives ``w_n`` and ``zeta`` from the
response alone. On the blade the other modes add a background whose effect on that inversion falls like
``zeta^2``: the test checks the agreement and that order (halving the damper quarters the difference).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq, minimize_scalar

import mykl

RPM = 203.0


def _blade(damper: float) -> mykl.Blade:
    """The H-3, twisted 8 deg nose down at the tip, with rotary (section) inertia and a lag damper (lbf in s/rad)."""
    h3 = mykl.h3()
    i_lag = h3.mass * 4.6**2  # a radius of gyration of a quarter chord, lbf s^2 in per station
    return h3.replace(twist=np.linspace(0.0, -8.0, h3.n_stations), lag_damper=damper, lag_inertia=i_lag,
                      flap_inertia=i_lag / 50)


def _from_half_power(blade: mykl.Blade, guess: float) -> tuple[float, float]:
    """``(w_n, zeta)`` of the lag mode near ``guess`` (rad/s) from the tip lag receptance's peak and half-power
    points (an in-plane unit force at the tip), by the single-degree-of-freedom relations."""
    load = np.zeros((blade.n_stations, 2))
    load[-1, 1] = 1.0

    def amplitude(w):
        return abs(mykl.respond(blade, RPM, load, omega=w, axis="coupled").tip[1])

    peak_at = minimize_scalar(lambda w: -amplitude(w), bracket=(0.9 * guess, guess, 1.1 * guess), tol=1e-11).x
    half = amplitude(peak_at) / math.sqrt(2)
    w1 = brentq(lambda w: amplitude(w) - half, 0.5 * peak_at, peak_at, xtol=1e-13)
    w2 = brentq(lambda w: amplitude(w) - half, peak_at, 1.5 * peak_at, xtol=1e-13)
    a = (w2**2 - w1**2) / (w2**2 + w1**2)  # = 2 zeta sqrt(1 - zeta^2) / (1 - 2 zeta^2)
    zeta = brentq(lambda z: 2 * z * math.sqrt(1 - z * z) / (1 - 2 * z * z) - a, 1e-12, 0.5, xtol=1e-15)
    return math.sqrt((w1**2 + w2**2) / (2 * (1 - 2 * zeta**2))), zeta


def test_coupled_damped_lag_mode_is_where_the_coupled_forced_response_resonates():
    errors = []
    for damper in (1e3, 2e3):
        blade = _blade(damper)
        modes = mykl.damped_modes(blade, RPM, axis="coupled")
        w_n, zeta = modes.frequency[0], modes.damping_ratio[0]  # the first lag mode, the damper's
        assert 0.002 < zeta < 0.02
        w_r, zeta_r = _from_half_power(blade, modes.damped_frequency[0])
        errors.append((abs(w_r / w_n - 1), abs(zeta_r / zeta - 1)))
        # the other modes' background: a small multiple of zeta^2 (observed 0.035 and 0.07 zeta^2)
        assert errors[-1][0] < 0.2 * zeta**2 and errors[-1][1] < 0.3 * zeta**2, (errors[-1], zeta)
    order = np.log2(np.array(errors[1]) / np.array(errors[0]))  # doubling the damper doubles zeta
    assert np.all(np.abs(order - 2.0) < 0.2), order
