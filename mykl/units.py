"""Unit systems: inch-pound-second (the thesis's) and SI.

Every `Blade` carries one of two unit systems; frequencies are unit-free (rad/s, Hz,
cpm, per rev) but lengths, masses, stiffnesses and forces are not.

=========  ==========  ==============  ===========  =========
system     length      mass            stiffness    force
=========  ==========  ==============  ===========  =========
``"ips"``  in          lbf s^2 / in    lbf in^2     lbf
``"si"``   m           kg              N m^2        N
=========  ==========  ==============  ===========  =========

The thesis converts weights to masses with g = 32.174 * 12 in/s^2 (its Appendix A), kept for
"ips" so that its numbers are reproduced; SI weights use standard gravity 9.80665 m/s^2. The two
differ by 1.5e-6 relative (386.088 in/s^2 = 9.806635 m/s^2), so the same weight given in lbf and in
N gives masses 1.5e-6 apart; converting a `Blade` between unit systems converts masses exactly.
"""

from __future__ import annotations

from .checks import did_you_mean
from .errors import InputError, shown

UNIT_SYSTEMS = ("ips", "si")

#: gravitational acceleration used to turn a weight into a mass, per unit system
GRAVITY = {"ips": 32.174 * 12.0, "si": 9.80665}

#: unit labels for printing, per unit system
LABELS = {
    "ips": {"length": "in", "mass": "lbf s^2/in", "stiffness": "lbf in^2", "force": "lbf",
            "weight": "lbf", "modulus": "psi", "inertia": "in^4", "mass_per_length": "lbf s^2/in^2",
            "spring": "lbf in/rad", "damper": "lbf in s/rad", "force_per_length": "lbf/in", "moment": "lbf in"},
    "si": {"length": "m", "mass": "kg", "stiffness": "N m^2", "force": "N",
           "weight": "N", "modulus": "Pa", "inertia": "m^4", "mass_per_length": "kg/m",
           "spring": "N m/rad", "damper": "N m s/rad", "force_per_length": "N/m", "moment": "N m"},
}

#: the unit of each station quantity of a mode shape or a forced response: a key of `LABELS`, or
#: "rad" for an angle
STATION_QUANTITIES = {"deflection": "length", "flap": "length", "lag": "length", "slope": "rad", "twist": "rad",
                      "moment": "moment", "torque": "moment", "shear": "force"}

INCH = 0.0254  # m, exact
POUND_FORCE = 4.4482216152605  # N, exact (lbm * standard gravity)

#: multiply an ips quantity by this to get SI
IPS_TO_SI = {
    "length": INCH,
    "mass": POUND_FORCE / INCH,  # 1 lbf s^2/in = 175.1268 kg
    "stiffness": POUND_FORCE * INCH**2,
    "force": POUND_FORCE,
    "spring": POUND_FORCE * INCH,  # root spring, lbf in/rad -> N m/rad
    "damper": POUND_FORCE * INCH,  # root damper, lbf in s/rad -> N m s/rad
    "inertia": INCH**4,  # area moment, in^4 -> m^4
    "modulus": POUND_FORCE / INCH**2,  # psi -> Pa
    "mass_per_length": POUND_FORCE / INCH / INCH,  # (lbf s^2/in) per in -> kg/m
    "force_per_length": POUND_FORCE / INCH,  # a distributed load, lbf/in -> N/m
    "moment": POUND_FORCE * INCH,  # lbf in -> N m
    # a weight converts so that its mass W/g is kept: g differs by 1.5e-6 between the systems (see above)
    "weight": POUND_FORCE / INCH * GRAVITY["si"] / GRAVITY["ips"],
}


def check_units(units: str) -> str:
    """Return ``units`` if it names a unit system, else raise an InputError (field ``units``) saying which exist."""
    if not isinstance(units, str) or units not in UNIT_SYSTEMS:
        raise InputError(f"units: unknown unit system {shown(units)}; use 'ips' (inch, lbf, s) or 'si' (m, kg, s)"
                         + did_you_mean(units, UNIT_SYSTEMS), field="units", value=units)
    return units


def label(units: str, quantity: str) -> str:
    """The unit label of ``quantity`` ('length', 'mass', 'force', ...) in ``units``."""
    return LABELS[check_units(units)][quantity]


def quantity_label(units: str, quantity: str, per: str | None = None) -> str:
    """The unit of a station quantity (a key of `STATION_QUANTITIES`) in ``units``.

    Parameters
    ----------
    units : str
        "ips" or "si".
    quantity : str
        "deflection", "flap", "lag", "slope", "twist", "moment", "torque" or "shear".
    per : {None, "length", "rad"}
        A mode shape's normalisation: per unit tip deflection ("length": ``"rad/in"`` for a slope)
        or per unit tip twist ("rad": ``"lbf in/rad"`` for a torque); None: the quantity's own unit
        (a forced response's).

    Returns
    -------
    str
        The unit label, e.g. ``"lbf in/in"`` (a bending moment per unit tip deflection, ips).
    """
    kind = STATION_QUANTITIES[quantity]
    unit = "rad" if kind == "rad" else label(units, kind)
    if per is None:
        return unit
    return f"{unit}/{'rad' if per == 'rad' else label(units, per)}"


def column_slug(unit: str) -> str:
    """A unit label as a CSV column suffix: ``"lbf in/rad"`` -> ``"lbf_in_per_rad"``."""
    return unit.replace("/", " per ").replace("^", "").replace(" ", "_")


def mass_of_weight(weight: float, units: str) -> float:
    """The mass W/g of a weight (lbf -> lbf s^2/in with the thesis's g, or N -> kg), scalars or arrays."""
    return weight / GRAVITY[check_units(units)]


def convert(value: float, quantity: str, source: str, target: str) -> float:
    """``value`` of ``quantity`` (a key of `IPS_TO_SI`) from unit system ``source`` to ``target``."""
    check_units(source)
    check_units(target)
    if source == target:
        return value
    f = IPS_TO_SI[quantity]
    return value * f if target == "si" else value / f
