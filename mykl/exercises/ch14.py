"""Exercises of notebook 14 (forced response): peak heights, a root spring, modal superposition, pitch coupling.

Every expected value is computed at run time by `mykl.respond`, `mykl.response.sweep` and
`mykl.solve` on the H-3 blade at 203 RPM (inch-pound-second); loads from `mykl.airloads`.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.optimize import minimize_scalar

from .. import airloads
from ..blade import Blade, h3
from ..response import respond
from ..solver import solve
from . import exercise

RPM = 203.0


@cache
def _mode3_peak(g: float) -> float:
    """Largest |tip| (in) near flatwise mode 3 of the H-3 under 1 lbf/in uniform, loss factor g."""
    blade = h3()
    load = airloads.uniform(blade, 1.0)
    w3 = solve(blade, RPM, "flatwise", modes=3).omega[2]
    out = minimize_scalar(lambda w: -abs(respond(blade, RPM, load, omega=w, damping=g).tip),
                          bracket=(0.995 * w3, w3, 1.005 * w3), tol=1e-8)
    return float(-out.fun)


@exercise("14.peak_ratio", rtol=1e-3, unit="(ratio)")
def _():
    return _mode3_peak(0.02) / _mode3_peak(0.04)


@exercise("14.spring_tip_1rev", rtol=1e-4, unit="in")
def _():
    blade = h3().replace(flap_spring=2e5)
    return abs(respond(blade, RPM, airloads.uniform(blade, 1.0), harmonic=1, damping=0.02).tip)


def modal_tip(blade: Blade, rpm: float, load: np.ndarray, harmonic: float, modes: int) -> float:
    """Undamped tip deflection from the first ``modes`` solved flatwise modes (mode displacement method)."""
    res = solve(blade, rpm, "flatwise", modes=modes)
    phi = res.shapes.deflection
    w = harmonic * rpm * np.pi / 30.0
    q = (phi @ load) / (np.sum(blade.mass * phi**2, axis=1) * (res.omega**2 - w**2))
    return float(q @ phi[:, -1])


@exercise("14.modal_tip", rtol=1e-8, unit="in",
          inputs=[{"blade": h3(), "rpm": RPM, "load": airloads.uniform(h3(), 1.0), "harmonic": 2.0, "modes": 3},
                  {"blade": h3(), "rpm": RPM, "load": airloads.linear(h3(), 0.0, 2.0), "harmonic": 4.0, "modes": 5}])
def _(blade, rpm, load, harmonic, modes):
    return modal_tip(blade, rpm, load, harmonic, modes)


def _coupled_tip_lag(pitch: float) -> float:
    """|X| at the tip (in) of the H-3 at ``pitch`` degrees under the uniform 1 lbf/in flatwise load, 3/rev, g = 0.02."""
    blade = h3()
    load = airloads.uniform(blade, 1.0)
    flap_only = np.stack([load, np.zeros_like(load)], axis=1)
    return abs(respond(blade, RPM, flap_only, harmonic=3, axis="coupled", pitch=pitch, damping=0.02).tip[1])


@exercise("14.lag_at_4deg", rtol=1e-6, unit="in",
          mistakes={"That is the lag at 8 deg: solve again with pitch=4.": lambda: _coupled_tip_lag(8.0)})
def _():
    return _coupled_tip_lag(4.0)
