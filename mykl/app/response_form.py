"""The response panel's fields to the arguments of `mykl.respond` (no widgets: tested in plain Python).

Fields (texts or choices, as the widgets hold them)
    ``load_shape``
        "uniform" (`mykl.airloads.uniform`: the same load per length everywhere) or "linear"
        (`mykl.airloads.linear`: 0 at the root rising to the amplitude at the tip);
    ``load_amplitude``
        the load per length (the blade's force unit per its length unit: lbf/in or N/m), the
        amplitude of ``cos(n Omega t)``; negative reverses the load;
    ``harmonic``
        ``n``, a whole number 0..10 (per rev; 0 is the static load);
    ``response_axis``
        "flatwise", "edgewise" or "coupled" (flap and lag together through the twist and the pitch
        of the solved analysis; the load then acts flatwise, +Z, and the lag it makes is the coupling);
    ``loss_factor``
        structural loss factor ``g >= 0`` (``EI (1 + i g)``; empty or 0: undamped but for the
        blade's lag damper).

`read_response` returns the `mykl.respond` keyword arguments, or the problems by field; a core
`mykl.InputError` raised by `mykl.respond` is placed with `response_problem` (by its ``.field``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import airloads
from ..blade import Blade
from ..checks import BENDING_AXES
from ..errors import InputError
from ..units import label
from .forms import number
from .table import InputProblem

__all__ = ["RESPONSE_DEFAULTS", "MAX_HARMONIC", "ResponseReading", "read_response", "response_problem",
           "amplitude_unit"]

MAX_HARMONIC = 10
LOAD_SHAPES = ("uniform", "linear")
RESPONSE_AXES = BENDING_AXES
RESPONSE_DEFAULTS = {"load_shape": "uniform", "load_amplitude": "1", "harmonic": "1",
                     "response_axis": "flatwise", "loss_factor": "0"}

#: a `mykl.respond` / `mykl.airloads` argument -> the panel field that holds it
_TARGET = {"harmonic": "harmonic", "load": "load_amplitude", "per_length": "load_amplitude",
           "root": "load_amplitude", "tip": "load_amplitude", "axis": "response_axis", "damping": "loss_factor"}


def amplitude_unit(units: str) -> str:
    """The unit of the load amplitude (force per length) in ``units``."""
    return label(units, "force_per_length")


@dataclass(frozen=True)
class ResponseReading:
    """What the panel's fields say: the `mykl.respond` arguments, or the problems.

    Attributes
    ----------
    args : dict
        ``load`` (station forces, root first, the blade's force unit; coupled: (stations, 2) columns
        [+Z, +X], the load in the first), ``harmonic``, ``axis``, ``damping`` (empty when there are problems).
    problems : dict of str to str
        Panel field -> what is wrong and the fix.
    """

    args: dict[str, Any] = field(default_factory=dict)
    problems: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the fields give a load case."""
        return not self.problems


def _harmonic(text: Any) -> int:
    n = number(text, "Harmonic n", "harmonic", integer=True, why="give n = 0 (static) to 10 per rev")
    if n > MAX_HARMONIC:
        raise InputProblem("harmonic", f"Harmonic n: {n} is above {MAX_HARMONIC}; give a whole number 0 to "
                                       f"{MAX_HARMONIC} (per rev).")
    return n


def _load(blade: Blade, shape: str, amplitude: float) -> np.ndarray:
    if shape == "linear":
        return airloads.linear(blade, 0.0, amplitude)
    return airloads.uniform(blade, amplitude)


def read_response(values: Mapping[str, Any], blade: Blade) -> ResponseReading:
    """Check the panel's fields and build the load on ``blade``; every field's problem at once.

    Parameters
    ----------
    values : mapping of str to object
        Field name -> text or choice (see the module docstring; missing fields take
        `RESPONSE_DEFAULTS`).
    blade : Blade
        The blade the loads act on (its stations and units).

    Returns
    -------
    ResponseReading
    """
    v = {**RESPONSE_DEFAULTS, **{k: values[k] for k in RESPONSE_DEFAULTS if k in values}}
    problems: dict[str, str] = {}
    parsed: dict[str, Any] = {}
    checks = {
        "load_amplitude": lambda: number(v["load_amplitude"], "Load amplitude", "load_amplitude",
                                         nonnegative=False),
        "harmonic": lambda: _harmonic(v["harmonic"]),
        "loss_factor": lambda: (number(v["loss_factor"], "Loss factor g", "loss_factor",
                                       why="a loss factor dissipates energy, g >= 0")
                                if str(v["loss_factor"]).strip() else 0.0),
    }
    for key, check in checks.items():
        try:
            parsed[key] = check()
        except InputProblem as p:
            problems[p.field or key] = str(p)
    shape = v["load_shape"]
    if shape not in LOAD_SHAPES:
        problems["load_shape"] = f"Load shape: {shape!r}; choose uniform or linear."
    if v["response_axis"] not in RESPONSE_AXES:
        problems["response_axis"] = f"Response axis: {v['response_axis']!r}; choose flatwise, edgewise or coupled."
    if problems:
        return ResponseReading(problems=problems)
    try:
        load = _load(blade, shape, float(parsed["load_amplitude"]))
    except InputError as exc:
        return ResponseReading(problems=dict([response_problem(exc)]))
    if v["response_axis"] == "coupled":  # the load out of the plane of rotation: [F_Z, F_X] per station
        load = np.stack([load, np.zeros_like(load)], axis=1)
    return ResponseReading({"load": load, "harmonic": parsed["harmonic"], "axis": v["response_axis"],
                            "damping": float(parsed["loss_factor"])})


def response_problem(exc: InputError) -> tuple[str, str]:
    """(panel field, message) of a `mykl.InputError` from `mykl.respond` or `mykl.airloads`, by its ``.field``."""
    key, text = exc.field or "", str(exc)
    if key == "harmonic" and text.startswith("harmonic:"):
        text = "Harmonic n:" + text[len("harmonic:"):]
    return _TARGET.get(key, "response_general"), text
