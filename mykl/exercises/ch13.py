"""Exercises of notebook 13 (torsion): Holzer's method, the propeller moment, the pitch link, a measured strip.

Expected values are computed at run time by `mykl.solve(..., axis="torsion")` on the small
blades defined here (the notebook builds the same ones with `exercise_bar`), inch-pound-second,
frequencies in rad/s; the strip of the last exercises is Epps & Chandra's
(`mykl.beams.epps_chandra_1996`), its frequency in Hz as measured (with and without the trapeze effect).
"""

from __future__ import annotations

import math

from ..beams import epps_chandra_1996
from ..blade import Blade
from ..solver import solve
from . import exercise

#: the 4-segment bar of the Holzer exercise: length (in), GJ (lbf in^2), I_flap and I_lag per inch (lbf s^2)
BAR = dict(length=40.0, gj=2.0e5, flap_inertia=0.01, lag_inertia=0.09, segments=4)
#: rotor speed (RPM) of the propeller-moment exercise, and the pitch-link stiffness (lbf in / rad) of the last one
RPM = 400.0
PITCH_LINK = 5.0e3
#: rotor speed (RPM) at which Epps & Chandra measured their strip's first torsion mode
STRIP_RPM = 750.0


def exercise_bar(pitch_link_stiffness: float = math.inf) -> Blade:
    """The uniform clamped bar of the exercises (its bending properties play no part in torsion)."""
    b = BAR
    return Blade.uniform(b["length"], 0.01, 1e6, segments=b["segments"], gj=b["gj"],
                         flap_inertia=b["flap_inertia"], lag_inertia=b["lag_inertia"],
                         pitch_link_stiffness=pitch_link_stiffness)


@exercise("13.holzer_first", rtol=1e-9, unit="rad/s")
def _holzer_first() -> float:
    return float(solve(exercise_bar(), 0.0, axis="torsion", modes=1).omega[0])


@exercise("13.propeller_first", rtol=1e-9, unit="rad/s")
def _propeller_first() -> float:
    return float(solve(exercise_bar(), RPM, axis="torsion", modes=1).omega[0])


@exercise("13.pitch_link_first", rtol=1e-9, unit="rad/s")
def _pitch_link_first() -> float:
    return float(solve(exercise_bar(PITCH_LINK), 0.0, axis="torsion", modes=1).omega[0])


def _strip_first_torsion(rpm: float) -> float:
    """First torsion frequency (Hz) of Epps & Chandra's straight strip, 400 segments (converged to 1e-6)."""
    return float(solve(epps_chandra_1996().blade(400), rpm, axis="torsion", modes=1).hz[0])


@exercise("13.strip_torsion_750", rtol=1e-4, unit="Hz",
          mistakes={"That is the frequency at rest: the propeller moment adds Omega^2 (I_lag - I_flap) / I_p to "
                    "omega^2.": lambda: _strip_first_torsion(0.0)})
def _strip_torsion_750() -> float:
    return _strip_first_torsion(STRIP_RPM)


def _strip_trapeze(rpm: float) -> float:
    """First torsion frequency (Hz) of the strip with the trapeze effect (``tension_radius`` of its thin
    rectangle, ``k_A^2 = (b^2 + h^2) / 12``), 400 segments."""
    strip = epps_chandra_1996()
    blade = strip.blade(400)
    k_a = math.sqrt((strip.beam["width"] ** 2 + strip.beam["thickness"] ** 2) / 12)
    return float(solve(blade.replace(tension_radius=[k_a] * blade.n_stations), rpm, axis="torsion",
                       modes=1).hz[0])


@exercise("13.strip_trapeze_750", rtol=1e-4, unit="Hz",
          mistakes={"That is the strip without the trapeze effect: give the blade tension_radius = "
                    "sqrt((b^2 + h^2) / 12) at every station.": lambda: _strip_first_torsion(STRIP_RPM)})
def _strip_trapeze_750() -> float:
    return _strip_trapeze(STRIP_RPM)


@exercise("13.link_five_percent", rtol=1e-6, unit="lbf in/rad")
def _link_five_percent() -> float:
    """First-order pitch-link stiffness for a 5 % rise of the first torsion frequency of the bar at rest."""
    r = solve(exercise_bar(PITCH_LINK), 0.0, axis="torsion", modes=1)
    return float(PITCH_LINK + 0.05 * r.omega[0] / r.sensitivity("pitch_link_stiffness")[0])
