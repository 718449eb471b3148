"""The Blade Designer's form: field texts to a `Blade` and the solve arguments, or field -> problem.

No widgets here: the view hands `read` a mapping of field name to the text (or choice) the
user gave and shows what comes back, so these rules are tested in milliseconds.

Fields
    ``units`` ("ips"/"si"), ``material`` (a key of `mykl.blade.MATERIALS_PSI` or "custom"),
    ``modulus`` (E, used for "custom"), ``root``, ``hinge_offset`` (e), ``form``
    ("uniform"/"nonuniform"), for a uniform blade ``length``, ``weight_kind`` ("total" or
    "per_length"), ``weight``, ``i_flat``, ``i_edge`` (empty: I_flat), ``segments``, ``twist``
    (tip, degrees), for a nonuniform blade ``table`` (see `parse_station_table`), and the
    analysis: ``axis``, ``pitch`` (coupled), ``rpm``, ``modes``, ``convention``.

The blade is built by the core (`Blade.uniform`, `Blade.from_weights`, whose checks include the
hinge-offset rule: a hinged blade's hinge is its innermost station, a hingeless blade has none);
a core `mykl.InputError` is shown at the field its ``.field`` names (`core_problem`). Units go
through `mykl.units`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..blade import MATERIALS_PSI, Blade, parse
from ..checks import PITCH_AXES, check_rpm
from ..errors import InputError
from ..options import DEFAULT_MODES
from ..sections import SECTION_FIELDS
from ..units import GRAVITY, LABELS, convert, mass_of_weight
from .table import InputProblem, fmt, format_station_table, parse_station_table

__all__ = ["PRESETS", "MAX_SEGMENTS", "Reading", "read", "core_problem", "convert_fields", "preset_fields",
           "default_fields", "blade_fields", "material_options", "modulus_of", "file_modulus"]

#: presets: key -> label shown in the dropdown
PRESETS = {
    "h3": "H-3 (S-61) articulated blade — thesis Table B-1",
    "h3r": "H-3R hingeless blade — thesis App. A, programs C/D",
    "uniform": "uniform steel beam — thesis validation (App. A, program F)",
}

#: uniform blades: more segments than this are slow and add nothing visible
MAX_SEGMENTS = 2000

#: the uniform preset: the thesis's validation beam (App. A, program F), clamped, steel, 0 RPM
_UNIFORM_PRESET = {"units": "ips", "material": "steel", "modulus": fmt(MATERIALS_PSI["steel"]), "form": "uniform",
                   "root": "hingeless", "hinge_offset": "0", "length": "372", "weight_kind": "total",
                   "weight": "316.6", "i_flat": "58.23", "i_edge": "", "segments": "50", "twist": "0", "rpm": "0",
                   "axis": "flatwise", "pitch": "0"}

#: the fields as the app opens them, apart from the blade (see `default_fields`)
_ANALYSIS_DEFAULTS = {"units": "ips", "material": "aluminium", "modulus": "", "axis": "flatwise", "pitch": "0",
                      "modes": DEFAULT_MODES, "convention": "default", "length": "372", "weight_kind": "total",
                      "weight": "316.6", "i_flat": "58.23", "i_edge": "", "segments": "50", "twist": "0"}

#: the quantity (a key of `mykl.units.IPS_TO_SI`) each numeric field holds
_QUANTITY = {"modulus": "modulus", "hinge_offset": "length", "length": "length", "i_flat": "inertia",
             "i_edge": "inertia", "flap_spring": "spring", "lag_spring": "spring", "lag_damper": "damper",
             "load_amplitude": "force_per_length"}

#: root hardware fields (`mykl.root`): empty means none (a free hinge, or the clamp of a hingeless root)
HARDWARE = {"flap_spring": "Flap spring", "lag_spring": "Lag spring", "lag_damper": "Lag damper"}

#: a core input's name -> the app field that holds it, per blade form
_CORE_FIELDS = {
    "uniform": {"length": "length", "mass_per_length": "weight", "ei_flat": "i_flat", "ei_edge": "i_edge",
                "segments": "segments", "root_radius": "hinge_offset", "twist": "twist", "radius": "length",
                "mass": "weight"},
    "nonuniform": dict.fromkeys(("radius", "mass", "weight", "ei_flat", "ei_edge", "i_flat", "i_edge", "twist"),
                                "table"),
}
_SHARED_FIELDS = ("hinge_offset", "rpm", "modes", "pitch", "modulus", "root", "axis", "units", "flap_spring",
                  "lag_spring", "lag_damper")

#: words for a core input's name at the head of its message
_CORE_WORDS = {"mass": "Weight (mass = W/g)", "ei_flat": "Flatwise stiffness E·I_flat",
               "ei_edge": "Edgewise stiffness E·I_edge", "radius": "Radius", "hinge_offset": "Hinge offset",
               "rpm": "Rotor speed", "modes": "Number of modes", "mass_per_length": "Mass per length",
               "blade": "Blade", "twist": "Twist", "segments": "Segments", "pitch": "Pitch",
               "root_radius": "Hinge offset", "length": "Blade length", "modulus": "Young's modulus E", **HARDWARE}

#: a core refusal naming a property the fields do not hold: (the app field to mark, what to do instead)
_NOT_IN_FIELDS = {"gj": ("axis", "Torsion: this blade has no torsion properties (gj, flap_inertia and lag_inertia "
                                 "per station), which these fields do not hold; open a blade file (.toml or .csv) "
                                 "that gives them, or choose another axis")}

_HINGE_ON_AXIS = (
    "The thesis's GUI refuses a hinged blade with e = 0; mykl computes it, but note why: with the hinge on the "
    "rotor axis the centrifugal force has no lever arm to restore an in-plane (lag) swing, so the lag frequency "
    "ω = Ω·√(e·S/I) is 0 (the first edgewise mode is 0 cpm) and the rigid flap mode is exactly 1 per rev. Real "
    "hinges sit a few percent of the radius out.")


@dataclass(frozen=True)
class Reading:
    """What the fields say: the blade and the solve arguments, or the problems.

    Attributes
    ----------
    blade : Blade or None
        The blade the fields describe (None when there are problems).
    solve_args : dict
        ``rpm``, ``axis``, ``modes``, ``convention``, ``pitch`` for `mykl.solve`.
    problems : dict of str to str
        Field -> what is wrong and the fix (empty when the blade was built).
    notices : dict of str to str
        Field -> a remark that does not stop the analysis.
    form : str
        "uniform" or "nonuniform".
    """

    blade: Blade | None
    solve_args: dict[str, Any] = field(default_factory=dict)
    problems: dict[str, str] = field(default_factory=dict)
    notices: dict[str, str] = field(default_factory=dict)
    form: str = "nonuniform"

    @property
    def ok(self) -> bool:
        """True when the fields describe a blade that can be solved."""
        return self.blade is not None and not self.problems

    def check(self) -> Blade:
        """The blade, or a `mykl.InputError` for the first problem, ``.field`` = the app field to highlight."""
        if self.problems or self.blade is None:
            key, text = next(iter(self.problems.items()), ("general", "no blade"))
            raise InputError(f"{key}: {text}", field=key)
        return self.blade


# ------------------------------------------------------------------- numbers
def number(text: Any, what: str, key: str, *, positive: bool = False, nonnegative: bool = True,
           integer: bool = False, why: str = "") -> float:
    """Parse a field's text as a number, or raise an `InputProblem` for field ``key`` in plain words."""
    s = str(text).strip()
    if not s:
        raise InputProblem(key, f"{what}: this box is empty; please type a number.")
    try:
        v = float(s.replace("_", ""))
    except ValueError:
        raise InputProblem(key, f"{what}: “{s}” is not a number. Type digits with an optional decimal point "
                                "and exponent, e.g. 203, 12.63 or 1e7.") from None
    if not math.isfinite(v):
        raise InputProblem(key, f"{what}: “{s}” is not a finite number.")
    if integer and v != int(v):
        raise InputProblem(key, f"{what}: {s} is not a whole number.")
    if (positive or nonnegative) and v < 0:
        raise InputProblem(key, f"{what}: {s} is negative; {why or 'it cannot be negative'}.")
    if positive and v == 0:
        raise InputProblem(key, f"{what}: must be greater than 0{'; ' + why if why else ''}.")
    return int(v) if integer else v


def material_options(units: str) -> list[tuple[str, str]]:
    """(label, key) of each material for a dropdown, E in ``units``, then "custom E"."""
    unit = LABELS[units]["modulus"]
    opts = [(f"{name} (E = {convert(e, 'modulus', 'ips', units):.4g} {unit})", name)
            for name, e in MATERIALS_PSI.items()]
    return opts + [("custom E", "custom")]


def modulus_of(material: str, units: str) -> float:
    """Young's modulus of a named material in ``units`` (psi or Pa)."""
    return convert(MATERIALS_PSI[material], "modulus", "ips", units)


def file_modulus(text: str, suffix: str) -> float | None:
    """The ``modulus`` a blade file's [blade] table gives (E of its i_flat/i_edge), if any."""
    try:
        meta = parse(text, suffix, "file").get("blade", {})
    except InputError:
        return None
    m = meta.get("modulus") if isinstance(meta, dict) else None
    return float(m) if isinstance(m, (int, float)) and not isinstance(m, bool) else None


# ------------------------------------------------------------------- reading
class _Collector:
    """Runs field parsers, keeping the first problem of each field."""

    def __init__(self) -> None:
        self.problems: dict[str, str] = {}

    def __call__(self, fn: Callable[[], Any]) -> Any:
        try:
            return fn()
        except InputProblem as p:
            self.problems.setdefault(p.field or "general", str(p))
            return None


def _uniform(values: Mapping[str, Any], get: _Collector) -> dict[str, Any]:
    length = get(lambda: number(values["length"], "Blade length", "length", positive=True,
                                why="the blade must have a length"))
    kind = values.get("weight_kind", "total")
    weight = get(lambda: number(values["weight"], "Total weight" if kind == "total" else "Mass per length",
                                "weight", positive=True, why="a blade without mass has no vibration modes"))
    i_flat = get(lambda: number(values["i_flat"], "I_flat", "i_flat", positive=True,
                                why="the blade needs bending stiffness"))
    i_edge = i_flat
    if str(values.get("i_edge", "")).strip():
        i_edge = get(lambda: number(values["i_edge"], "I_edge", "i_edge", positive=True,
                                    why="the blade needs bending stiffness"))
    segments = get(lambda: number(values["segments"], "Segments", "segments", positive=True, integer=True,
                                  why="the blade needs at least one segment"))
    if segments is not None and segments > MAX_SEGMENTS:
        get.problems.setdefault("segments", f"Segments: {segments} is more than {MAX_SEGMENTS}; that is slow and "
                                            "changes the low modes by far less than the drawing shows. Use 50 to 200.")
    twist = get(lambda: number(values.get("twist", "0"), "Tip twist", "twist", nonnegative=False))
    return dict(length=length, weight=weight, i_flat=i_flat, i_edge=i_edge, segments=segments, twist=twist or 0.0,
                kind=kind)


def _make_blade(form: str, p: dict[str, Any], units: str, modulus: float, root: str, e: float, name: str) -> Blade:
    """The `Blade` the checked fields describe; the core's checks (the hinge rule among them) raise InputError."""
    hinge = e if (root == "hinged" or e != 0) else None
    if form == "uniform":
        mass_per_length = (mass_of_weight(p["weight"], units) / p["length"] if p["kind"] == "total"
                           else p["weight"])
        blade = Blade.uniform(p["length"], mass_per_length, modulus * p["i_flat"], modulus * p["i_edge"],
                              segments=int(p["segments"]), root=root, root_radius=e, twist=p["twist"], units=units,
                              name=f"uniform {root} blade, {int(p['segments'])} segments")
        return blade if hinge is None else blade.replace(hinge_offset=hinge)
    return Blade.from_weights(p["radius"], p["weight"], p["i_flat"], p["i_edge"], modulus=modulus, root=root,
                              units=units, twist=p.get("twist"), name=name, hinge_offset=hinge)


def core_problem(exc: InputError, form: str) -> tuple[str, str]:
    """(app field, message in words) of a core `mykl.InputError`, by its ``.field``.

    The message's leading ``"<field>: "`` (the core's convention) becomes the field's name in words.
    """
    key = exc.field or ""
    if key in _NOT_IN_FIELDS:  # a property the fields do not hold: the fix is a blade file that gives it
        return _NOT_IN_FIELDS[key]
    target = _CORE_FIELDS.get(form, {}).get(key) or (key if key in _SHARED_FIELDS else "general")
    text = str(exc)
    head = f"{key}:"
    if key and text.startswith(head) and key in _CORE_WORDS:
        text = _CORE_WORDS[key] + ":" + text[len(head):]
    return target, text


def unshown(blade: Blade, edited: bool = False) -> dict[str, Any]:
    """What ``blade`` holds that the fields do not show: its section properties (torsion, rotary inertia,
    offsets: `mykl.sections.SECTION_FIELDS`), a finite pitch link, an outboard lag hinge, and (unless the
    table was ``edited``) its source. Name -> value, only those it has."""
    out = {key: getattr(blade, key) for key in SECTION_FIELDS if getattr(blade, key) is not None}
    if math.isfinite(blade.pitch_link_stiffness):
        out["pitch_link_stiffness"] = blade.pitch_link_stiffness
    if blade.lag_hinge_offset is not None:
        out["lag_hinge_offset"] = blade.lag_hinge_offset
    if blade.source and not edited:
        out["source"] = blade.source
    return out


def with_unshown(blade: Blade, loaded: Blade | None, form: str, edited: bool = False) -> tuple[Blade, str]:
    """``blade`` (from the fields) with what the opened blade ``loaded`` holds beyond them (`unshown`), and a notice.

    They belong to the loaded blade's stations: they are kept while the nonuniform table has the same
    stations (count and radii, to the 10 digits a field holds), converted if the units were switched;
    otherwise they are left out and the notice says so (nothing is dropped without a word).
    """
    kept = {} if loaded is None else unshown(loaded, edited)
    names = ", ".join(k for k in kept if k != "source")
    if not kept:
        return blade, ""
    ref = None
    if form == "nonuniform" and loaded.n_stations == blade.n_stations:
        try:
            ref = loaded.to_units(blade.units)
        except InputError:
            ref = None
    if ref is None or not np.allclose(ref.radius, blade.radius, rtol=1e-9, atol=0.0):
        where = "the uniform form is chosen" if form == "uniform" else "the table now has other stations"
        return blade, names and (f"The opened blade's {names} (which these fields do not show) belong to its "
                                 f"{loaded.n_stations} stations; {where}, so they are left out of this analysis "
                                 "and of Save and the downloads. Open the file again to use them.")
    return blade.replace(**{k: getattr(ref, k) for k in kept}), names and (
        f"Kept from the opened blade, though these fields do not show them: {names}.")


def _in_range(value: float, check: Callable[[float], float]) -> float:
    """``value`` through a core check (its accepted range, `mykl.checks.LIMITS`), refusals as an InputProblem."""
    try:
        return check(value)
    except InputError as exc:
        key, text = core_problem(exc, "")
        raise InputProblem(key, text) from None


def _analysis(values: Mapping[str, Any], get: _Collector, units: str) -> dict[str, Any]:
    if values.get("material", "custom") == "custom":
        modulus = get(lambda: number(values["modulus"], "Young's modulus E", "modulus", positive=True,
                                     why="a material has a positive stiffness"))
    else:
        modulus = modulus_of(values["material"], units)
    rpm = get(lambda: _in_range(number(values["rpm"], "Rotor speed", "rpm",
                                       why="give the speed in revolutions per minute, 0 or more"), check_rpm))
    e = get(lambda: number(values["hinge_offset"], "Hinge offset e", "hinge_offset",
                           why="it is the radius of the hinge, measured from the rotor axis"))
    axis = values.get("axis", "flatwise")
    pitch = 0.0
    if axis in PITCH_AXES:
        pitch = get(lambda: number(values.get("pitch", "0"), "Collective pitch", "pitch", nonnegative=False)) or 0.0
    hardware = {}
    for key, what in HARDWARE.items():
        if str(values.get(key, "")).strip():
            hardware[key] = get(lambda key=key, what=what: number(values[key], what, key,
                                                                  why="a spring or damper cannot be negative"))
    return {"modulus": modulus, "rpm": rpm, "e": e, "axis": axis, "pitch": pitch, "hardware": hardware}


def read(values: Mapping[str, Any], name: str = "my blade", loaded: Blade | None = None,
         edited: bool = False) -> Reading:
    """Check every field and build the blade; every field's first problem is reported at once.

    Parameters
    ----------
    values : mapping of str to object
        Field name -> the text typed or the choice made (see the module docstring).
    name : str
        The blade's name (nonuniform form).
    loaded : Blade, optional
        The blade last opened: what it holds beyond the fields is kept while the table keeps its
        stations (`with_unshown`, with a notice either way).
    edited : bool
        Whether the table differs from the one ``loaded`` filled in (its source is then not kept).

    Returns
    -------
    Reading
        The blade and solve arguments, or the problems (field -> message).
    """
    get = _Collector()
    units = values.get("units", "ips")
    a = _analysis(values, get, units)
    form = values.get("form", "nonuniform")
    root = values.get("root", "hinged")
    notices = {}
    if form == "uniform":
        p = _uniform(values, get)
    else:
        p = get(lambda: parse_station_table(values["table"]))
    if root == "hinged" and a["e"] == 0 and "hinge_offset" not in get.problems:
        notices["hinge_offset"] = _HINGE_ON_AXIS
    if get.problems:
        return Reading(None, problems=get.problems, notices=notices, form=form)
    try:
        blade = _make_blade(form, p, units, a["modulus"], root, a["e"], name)
        if a["hardware"]:
            blade = blade.replace(**a["hardware"])
        blade, kept = with_unshown(blade, loaded, form, edited)
    except InputError as exc:
        target, text = core_problem(exc, form)
        return Reading(None, problems={target: text}, notices=notices, form=form)
    if kept:
        notices["table" if form == "nonuniform" else "form"] = kept
    solve_args = {"rpm": a["rpm"], "axis": a["axis"], "modes": int(values.get("modes", DEFAULT_MODES)),
                  "convention": values.get("convention", "default"), "pitch": a["pitch"]}
    return Reading(blade, solve_args, {}, notices, form)


# ---------------------------------------------------------------- rewriting
def convert_fields(values: Mapping[str, Any], old: str, new: str) -> tuple[dict[str, str], list[str]]:
    """The numeric fields rewritten from unit system ``old`` to ``new``, and the fields kept as typed.

    A field whose text is not a number is kept (and named), so that nothing typed is lost.
    """
    out: dict[str, str] = {}
    kept: list[str] = []
    quantities = dict(_QUANTITY, weight="weight" if values.get("weight_kind", "total") == "total"
                      else "mass_per_length")
    for key, q in quantities.items():
        if key == "modulus" and values.get("material", "custom") != "custom":
            out[key] = fmt(modulus_of(values["material"], new))
            continue
        text = str(values.get(key, "")).strip()
        if not text:
            continue
        try:
            out[key] = fmt(convert(float(text), q, old, new))
        except ValueError:
            kept.append(key)
    try:
        t = parse_station_table(values.get("table", ""))
    except InputProblem:
        kept.append("table")
    else:
        out["table"] = format_station_table(*(convert(t[k], q, old, new) for k, q in (
            ("radius", "length"), ("weight", "weight"), ("i_flat", "inertia"), ("i_edge", "inertia"))),
            t.get("twist"), new)
    return out, kept


def default_fields(preset: str = "h3") -> dict[str, Any]:
    """Every field as the app opens with ``preset`` ("h3", "h3r" or "uniform"): a complete input of `read`."""
    from ..blade import bundled

    values: dict[str, Any] = dict(_ANALYSIS_DEFAULTS)
    if preset == "uniform":
        values.update(preset_fields(preset))
    else:
        values.update(blade_fields(bundled(preset), "aluminium", "", modulus=MATERIALS_PSI["aluminium"]))
    return values


def preset_fields(name: str) -> dict[str, str]:
    """The field values of the "uniform" preset (the bundled blades go through `blade_fields`)."""
    if name != "uniform":
        raise KeyError(f"no field preset {name!r}")
    return dict(_UNIFORM_PRESET)


def blade_fields(blade: Blade, material: str, typed_modulus: str, modulus: float | None = None) -> dict[str, str]:
    """The field values that show ``blade`` in the nonuniform form.

    The table lists station weights W = m*g and area moments I = EI/E with E = ``modulus`` (in the
    blade's units; default: the modulus of ``material``, or the ``typed_modulus`` for "custom").
    """
    units = blade.units
    if modulus is not None:
        match = [k for k in MATERIALS_PSI if math.isclose(modulus_of(k, units), modulus, rel_tol=1e-9)]
        material = match[0] if match else "custom"
    if material != "custom":
        e = modulus_of(material, units)
    elif modulus is not None:
        e = float(modulus)
    else:
        try:
            e = float(typed_modulus)
            if not (math.isfinite(e) and e > 0):
                raise ValueError
        except ValueError:
            e = modulus_of("aluminium", units)
    g = GRAVITY[units]
    out = {"units": units, "material": material, "modulus": fmt(e), "form": "nonuniform",
           "table": format_station_table(blade.radius, blade.mass * g, blade.ei_flat / e, blade.ei_edge / e,
                                         np.asarray(blade.twist), units),
           "root": blade.root, "hinge_offset": fmt(blade.radius[0]) if blade.root == "hinged" else "0",
           **{k: "" if getattr(blade, k) in (None, 0.0) else fmt(getattr(blade, k)) for k in HARDWARE}}
    if blade.nominal_rpm is not None:
        out["rpm"] = fmt(blade.nominal_rpm)
    return out
