"""Argument checks and conversions shared by every module: one home for each rule.

Each check returns the value in the form the numerics want (a float, an int, a known
choice) or raises `mykl.InputError` with ``.field`` set to the argument's name.

Accepted ranges
---------------
`LIMITS` is the one table of what mykl accepts. A value outside its range is refused with a
message that names the field and quotes the range; nothing is clipped silently. Magnitudes are in
the blade's own unit system (``"ips"``: in, lbf s^2/in, lbf in^2; ``"si"``: m, kg, N m^2) and each
range is wide enough for both: from a 0.1 m laboratory strip (EI ~ 0.1 N m^2) to a stiff steel
blade (EI ~ 1e18 lbf in^2), from a model-rotor station of a few grams to a wind-turbine blade's
tonnes. Beyond these magnitudes the products the solver forms (m Omega^2 r, EI / l^3, their ratios)
leave the range where double precision resolves them.

=======================  =============  ===========  ===============  ===============================================
input                    low            high         unit             why this range
=======================  =============  ===========  ===============  ===============================================
``rpm``, nominal_rpm     0              1e6          RPM              no rotor turns faster (turbine wheels ~1e5 RPM)
``radius``               0              1e6          length           1e6 in = 25 km; 1e6 m beyond any structure
``length``               1e-6           1e6          length           blade length (tip radius - root radius)
``segment``              1e-9           1            of tip radius    shorter segments are below rounding of the radii
``mass`` (per station)   0 or 1e-12     1e12         mass             0 is legal (a massless root station)
``ei`` (per segment)     1e-12          1e24         stiffness        the root station's unused value may be 0
``gj`` (per segment)     1e-12          1e24         stiffness        as ``ei``: G J, the torsional stiffness
``inertia`` (station)    0 or 1e-24     1e24         mass x length^2  the mass range at radii of gyration 1e-6 to 1e6
``modulus``              1e-6           1e15         psi or Pa        E of foams (1e5 Pa) to diamond (1.2e12 Pa)
``twist``                -360           360          degrees          a whole turn of the principal axes
``pitch``                -90            90           degrees          collective pitch (coupled and torsion)
``stations``             2              5001         stations         5000 segments: a flatwise solve takes ~10 s
``segments``             1              5000         segments         `Blade.uniform`: the stations limit
``modes``                1              100          modes            per analysis (and per family of a fan)
``speeds``               2              1001         rotor speeds     a fan of 1001 speeds takes minutes
``per_rev``              1              50           n/rev lines      fan diagram excitation lines
``blades``               1              1000         blades           a rotor's blade count (fans: tens)
``elements``             1              1000         per segment      FE elements per transfer-matrix segment
``samples``              3              1e6          azimuths         FFT samples of one revolution (airloads)
``margin``               0              100          percent          placement margin of a fan
``xtol``                 1e-15          0.1          relative         a crossing's speed: rounding to a tenth
``step``                 1e-10          0.01         relative         a difference step: rounding / h, h^2 error
``port``                 1              65535        TCP port         the web app's port on 127.0.0.1
``file_size``            0              8 MiB        bytes            a 5001-station file is about 0.6 MB
``name``                 0              1000         characters       blade name and source texts
=======================  =============  ===========  ===============  ===============================================
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from .errors import InputError, shown

#: rad/s per RPM (and per cpm): 2 pi / 60
RPM_TO_RAD_S = math.pi / 30.0
#: RPM (cpm) per rad/s
RAD_S_TO_RPM = 30.0 / math.pi


@dataclass(frozen=True)
class Limit:
    """The accepted range ``low <= value <= high`` of one input.

    Parameters
    ----------
    low, high : float
        Bounds, inclusive, in ``unit``.
    unit : str
        The unit of the bounds as messages show it.
    why : str
        Where the bound comes from (shown in the module docstring's table).
    """

    low: float
    high: float
    unit: str
    why: str


#: The accepted range of every input (see the module docstring for the reasons).
LIMITS = MappingProxyType({
    "rpm": Limit(0.0, 1.0e6, "RPM", "no rotor turns faster"),
    "radius": Limit(0.0, 1.0e6, "length units", "beyond any rotor"),
    "length": Limit(1.0e-6, 1.0e6, "length units", "blade length, tip radius minus root radius"),
    "segment": Limit(1.0e-9, 1.0, "of the tip radius", "shorter segments are below the rounding of the radii"),
    "mass": Limit(1.0e-12, 1.0e12, "mass units", "a station mass (0 is also legal)"),
    "ei": Limit(1.0e-12, 1.0e24, "stiffness units", "a segment's bending stiffness"),
    "gj": Limit(1.0e-12, 1.0e24, "stiffness units", "a segment's torsional stiffness"),
    "inertia": Limit(1.0e-24, 1.0e24, "mass x length^2 units", "a station's mass moment of inertia (0 is also legal)"),
    "modulus": Limit(1.0e-6, 1.0e15, "psi or Pa", "Young's modulus"),
    "twist": Limit(-360.0, 360.0, "degrees", "a whole turn of the principal axes"),
    "pitch": Limit(-90.0, 90.0, "degrees", "collective pitch"),
    "stations": Limit(2, 5001, "stations", "a flatwise solve of 5001 stations takes ~10 s"),
    "segments": Limit(1, 5000, "segments", "the stations limit"),
    "modes": Limit(1, 100, "modes", "modes per analysis"),
    "speeds": Limit(2, 1001, "rotor speeds", "a fan of 1001 speeds takes minutes"),
    "per_rev": Limit(1, 50, "n/rev lines", "fan diagram excitation lines"),
    "blades": Limit(1, 1000, "blades", "a rotor's blade count"),
    "elements": Limit(1, 1000, "elements per segment", "FE elements per transfer-matrix segment"),
    "samples": Limit(3, 1_000_000, "azimuths", "FFT samples of one revolution"),
    "margin": Limit(0.0, 100.0, "percent", "placement margin"),
    "xtol": Limit(1e-15, 0.1, "relative", "a root's tolerance: from rounding to a tenth of the value"),
    "step": Limit(1e-10, 0.01, "relative", "a finite-difference step: rounding grows as 1/h, truncation as h^2"),
    "port": Limit(1, 65535, "", "TCP ports"),
    "file_size": Limit(0, 8 * 1024 * 1024, "bytes", "a 5001-station file is about 0.6 MB"),
    "name": Limit(0, 1000, "characters", "blade name and source texts"),
})


def rpm_to_rad_s(rpm: Any) -> Any:
    """Rotor speed or frequency in RPM (cpm) to rad/s (scalars or arrays)."""
    return rpm * RPM_TO_RAD_S


def rad_s_to_cpm(omega: Any) -> Any:
    """Frequency in rad/s to cycles per minute (scalars or arrays)."""
    return omega * RAD_S_TO_RPM


def did_you_mean(word: Any, choices: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the choice closest to ``word`` (case-insensitive), or ``""``."""
    choices = list(choices)
    lowered = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(str(word).lower(), list(lowered), n=1, cutoff=0.6)
    return f"; did you mean {lowered[close[0]]!r}?" if close else ""


def check_choice(name: str, value: Any, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``, else an InputError naming ``name`` and the choices."""
    if not isinstance(value, str) or value not in allowed:
        hint = did_you_mean(value, allowed) if isinstance(value, str) else ""
        raise InputError(f"{name}: unknown {name} {shown(value)}; use one of {', '.join(repr(a) for a in allowed)}"
                         + hint, field=name, value=value)
    return value


def check_keys(where: str, given: Iterable[Any], allowed: Iterable[str], kind: str = "key") -> None:
    """Refuse any of ``given`` not in ``allowed``: an InputError naming the first, with a "did you mean"."""
    allowed = tuple(allowed)
    for key in given:
        if key not in allowed:
            raise InputError(f"{where}: unknown {kind} {shown(key)}{did_you_mean(key, allowed)} "
                             f"(known: {', '.join(allowed)})", field=str(key), value=key)


def as_number(name: str, value: Any, what: str = "a number") -> float:
    """``value`` as a float: refuses booleans, text, None and values too large for a float (not finiteness)."""
    if type(value) is float:  # the usual case: nothing to refuse or convert
        return value
    if isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name}: {shown(value)} is a boolean, not {what}", field=name, value=value)
    if value is None or isinstance(value, (str, bytes)) or np.ndim(value) != 0:
        raise InputError(f"{name}: {shown(value)} is not {what}", field=name, value=value)
    if _is_complex(value):  # float() of a NumPy complex keeps the real part, with only a warning
        raise InputError(f"{name}: {shown(value)} is complex, not {what}",
                         field=name, value=value)
    try:
        return float(value)
    except OverflowError:
        raise InputError(f"{name}: {shown(value)} is too large for a floating-point number; give {what}",
                         field=name, value=value) from None
    except (TypeError, ValueError):
        raise InputError(f"{name}: {shown(value)} is not {what}", field=name, value=value) from None


def _is_complex(value: Any) -> bool:
    """True for a Python or NumPy complex number, or a NumPy array of complex dtype."""
    return isinstance(value, (complex, np.complexfloating)) or getattr(getattr(value, "dtype", None), "kind", "") == "c"


def _screened(name: str, values: Any) -> np.ndarray:
    """``values`` as an array of at most one dimension, refusing None, text, mappings, sets, iterators
    (which `np.asarray` does not read as numbers), masked arrays with masked values and nested lists."""
    if values is None or isinstance(values, (str, bytes, dict, set, frozenset)) or _is_iterator(values):
        raise InputError(f"{name}: expected a list of numbers, got {'the text ' if isinstance(values, str) else ''}"
                         f"{shown(values)}", field=name, value=values)
    if np.ma.is_masked(values):
        raise InputError(f"{name}: a masked array with masked values; give every value (or fill them)",
                         field=name, value=values)
    try:
        raw = np.asarray(values)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a flat list of numbers", field=name, value=values) from None
    if raw.ndim > 1 or raw.dtype.kind == "O" and any(np.ndim(x) != 0 for x in raw.ravel()):
        shape = f"an array of shape {raw.shape}" if raw.ndim > 1 else "a nested list"
        raise InputError(f"{name}: expected a flat list of numbers, got {shape}", field=name, value=values)
    return raw


def _is_iterator(values: Any) -> bool:
    return hasattr(values, "__next__")


def _numbers(name: str, values: Any, raw: np.ndarray, real: bool) -> np.ndarray:
    """The screened 1-D ``raw`` (from ``values``) as a float (``real``) or complex copy.

    A numeric array converts at once; otherwise each item is checked by `as_number` (complex items
    pass when not ``real``), so a list mixing booleans and numbers (which NumPy makes an integer
    array) is looked at as given. A complex array is refused where ``real``.
    """
    items = raw if isinstance(values, np.ndarray) else np.asarray(values, dtype=object).reshape(raw.shape)
    mixed = items.dtype == object and any(isinstance(x, (bool, np.bool_)) for x in items)
    if raw.dtype.kind in ("iuf" if real else "iufc") and not mixed:
        return raw.astype(float if real else complex, copy=True)
    if raw.dtype.kind == "c":
        raise InputError(f"{name}: an array of complex numbers ({raw.dtype}); give real numbers (its .real if every "
                         "imaginary part is zero)", field=name, value=values)
    for i, x in enumerate(items):
        if real or not isinstance(x, (complex, np.complexfloating)):
            try:
                as_number(name, x)
            except InputError as exc:
                raise InputError(f"{name}: value at position {i}: {str(exc).partition(': ')[2]}",
                                 field=name, value=values) from None
    return np.array([float(x) if real else complex(x) for x in items])


def as_complex_array(name: str, values: Any) -> np.ndarray:
    """A 1-D complex copy of ``values`` (one number is a list of one), or an InputError naming ``name``.

    Real and complex numbers are accepted; booleans, text, None, nested lists and values too large
    for a float are refused (each real item by `as_number`); finiteness is left to the caller.
    """
    return _numbers(name, values, np.atleast_1d(_screened(name, values)), real=False)


def as_array(name: str, values: Any, n: int | None = None) -> np.ndarray:
    """A 1-D float copy of ``values`` (one number per station), or an InputError naming ``name``.

    A single number is repeated ``n`` times when ``n`` is given. Booleans, text, None, complex
    numbers, masked values, sets, iterators, nested lists and integers too large for a float are
    refused; finiteness and ranges are left to the caller.
    """
    if type(values) is np.ndarray and values.ndim == 1 and values.dtype.kind in "iuf":
        return values.astype(float)  # what the screens below make of it, without them (nothing there to refuse)
    raw = _screened(name, values)
    if raw.ndim == 0:
        if n is None:
            raise InputError(f"{name}: expected one value per station, got the single value {shown(values)}",
                             field=name, value=values)
        return np.full(n, as_number(name, values))
    return _numbers(name, values, raw, real=True)


def as_pair(name: str, value: Any, what: str = "numbers") -> tuple[float, float]:
    """``(low, high)`` as two floats, or an InputError naming ``name``.

    Refuses text, None, a single number, any other length, and booleans or text among the two
    (each by `as_number`). ``what`` names the two values in messages ("frequencies in rad/s");
    order, finiteness and ranges are left to the caller.
    """
    try:
        items = None if isinstance(value, (str, bytes, dict, set, frozenset)) else list(value)
    except TypeError:
        items = None
    if items is None or len(items) != 2:
        raise InputError(f"{name}: {shown(value)} is not a pair (low, high); give two {what}", field=name, value=value)
    try:
        lo, hi = (as_number(name, v, f"a number; give two {what} (low, high)") for v in items)
    except InputError as exc:
        raise InputError(str(exc), field=name, value=value) from None
    return lo, hi


def check_range(name: str, value: Any, limit: str, what: str = "a number") -> float:
    """A finite float within ``LIMITS[limit]``, or an InputError naming ``name`` and the range."""
    v = as_number(name, value, what)
    lim = LIMITS[limit]
    if not math.isfinite(v):
        raise InputError(f"{name}: {shown(value)} is not a finite number; give {what}", field=name, value=value)
    if not lim.low <= v <= lim.high:
        raise InputError(f"{name}: {shown(value)} is outside the accepted range {lim.low:g} to {lim.high:g} "
                         f"{lim.unit} (mykl.checks.LIMITS)", field=name, value=value)
    return v


def check_magnitudes(key: str, values: np.ndarray, radius: np.ndarray, limit: str, zero_ok: bool) -> None:
    """Every value of the station array ``key`` within ``LIMITS[limit]`` (0 also allowed where ``zero_ok``), or an
    InputError naming ``key``, the station's radius and the range."""
    lim = LIMITS[limit]
    bad = ((values < lim.low) | (values > lim.high)) & ~((values == 0) & zero_ok)
    if bad.any():
        j = int(np.flatnonzero(bad)[0])
        raise InputError(f"{key}: the value {values[j]:g} at the station at radius {radius[j]:g} is outside the "
                         f"accepted range {lim.low:g} to {lim.high:g} {lim.unit}" + (" (or 0)" if zero_ok else "")
                         + " (mykl.checks.LIMITS)", field=key, value=values[j])


def check_segment_magnitudes(key: str, values: np.ndarray, radius: np.ndarray, limit: str) -> None:
    """`check_magnitudes` of a per-segment array (thesis layout: index j is the segment inboard of station j):
    every segment's value within ``LIMITS[limit]``, the root station's unused value there too or 0."""
    check_magnitudes(key, values[1:], radius[1:], limit, zero_ok=False)
    check_magnitudes(key, values[:1], radius[:1], limit, zero_ok=True)


def check_count(name: str, value: Any, limit: str | None = None, what: str = "a count", low: int | None = None,
                why: str = "") -> int:
    """An integer (not a boolean, not a float) within ``LIMITS[limit or name]``, or an InputError naming ``name``.

    ``low`` raises the table's lower bound where a model needs more (``why`` says why, in the message):
    the multiblade model's three blades, a resampled blade's two segments.
    """
    lim = LIMITS[limit or name]
    least = lim.low if low is None else max(low, lim.low)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < least:
        raise InputError(f"{name}: {shown(value)} is not {what}; give an integer from {least:g} to {lim.high:g}"
                         + (f" ({why})" if why else ""), field=name, value=value)
    if value > lim.high:
        raise InputError(f"{name}: {shown(value)} is more than the limit of {f'{lim.high:g} {lim.unit}'.strip()} "
                         f"(mykl.checks.LIMITS['{limit or name}']: {lim.why})", field=name, value=value)
    return int(value)


def check_counts(name: str, values: Any, limit: str | None = None, what: str = "a count") -> list[int]:
    """One count or a list of counts, each by `check_count` (within ``LIMITS[limit or name]``), as a list of ints.

    Text is refused (not read character by character); order is left to the caller.
    """
    if isinstance(values, (str, bytes)):
        lim = LIMITS[limit or name]
        raise InputError(f"{name}: {shown(values)} is text, not {what}; give an integer from {lim.low:g} to "
                         f"{lim.high:g} or a list of them", field=name, value=values)
    if not isinstance(values, Iterable) or isinstance(values, np.ndarray) and values.ndim == 0:
        return [check_count(name, values, limit, what)]
    out = []
    for i, v in enumerate(values):
        try:
            out.append(check_count(name, v, limit, what))
        except InputError as exc:
            raise InputError(f"{name}: value at position {i}: {str(exc).partition(': ')[2]}", field=name,
                             value=values) from None
    return out


def check_flag(name: str, value: Any, none: bool = False) -> bool | None:
    """A yes/no switch: ``True`` or ``False`` (``None`` too when ``none``), or an InputError naming ``name``.

    Text such as ``"no"`` and numbers such as ``0`` are refused: they are not read as booleans.
    """
    if isinstance(value, (bool, np.bool_)) or (none and value is None):
        return None if value is None else bool(value)
    raise InputError(f"{name}: {shown(value)} is not a switch; give True or False" + (" (or None)" if none else ""),
                     field=name, value=value)


def _integers(name: str, values: Any, low: int, high: int, what: str, bad: Callable[[Any], str]) -> list[int]:
    """One integer or a list of them, each from ``low`` to ``high``, as a list of ints (the rule of
    `check_indices` and `check_mode_numbers`); ``bad(k)`` words the message for a refused item."""
    if isinstance(values, (str, bytes)):
        raise InputError(f"{name}: {shown(values)} is text, not {what}; give integers from {low} to {high}",
                         field=name, value=values)
    if not isinstance(values, Iterable) or isinstance(values, np.ndarray) and values.ndim == 0:
        values = [values]
    out = []
    for k in values:
        if isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer)) or not low <= k <= high:
            raise InputError(f"{name}: {bad(k)}", field=name, value=values)
        out.append(int(k))
    return out


def check_indices(name: str, values: Any, low: int, high: int, what: str = "an index") -> list[int]:
    """One integer index or a list of them, each from ``low`` to ``high``, as a list of ints.

    Text, booleans, floats (1.5 is not read as 1) and indices outside ``low..high`` are refused with
    an InputError naming ``name`` and the range; NumPy integers are accepted.
    """
    return _integers(name, values, low, high, what,
                     lambda k: f"{shown(k)} is not {what} from {low} to {high}; give integers in that range")


def check_mode_numbers(name: str, values: Any, n_modes: int) -> list[int]:
    """One mode number or a list of them, each an integer from 1 to ``n_modes`` (1-based), as a list of ints.

    ``None`` is every mode. Text, booleans, floats and numbers outside 1..``n_modes`` are refused
    with an InputError naming ``name`` and the modes there are.
    """
    if values is None:
        return list(range(1, n_modes + 1))
    return _integers(name, values, 1, n_modes, "a mode number",
                     lambda k: f"mode {shown(k)} is not one of the {n_modes} computed modes (1..{n_modes})")


def check_finite(name: str, value: Any) -> float:
    """A finite number as a float, or an InputError naming ``name``."""
    v = as_number(name, value)
    if not math.isfinite(v):
        raise InputError(f"{name}: {shown(value)} is not a finite number", field=name, value=value)
    return v


#: the largest structural loss factor accepted (EI becomes EI (1 + i g)): far beyond any material (elastomers ~1);
#: beyond it the complex stiffness of the damped modes leaves double precision
MAX_LOSS_FACTOR = 100.0


def check_loss_factor(value: Any, name: str = "damping") -> float:
    """A structural loss factor ``0 <= g <= MAX_LOSS_FACTOR`` as a float, or an InputError naming ``name``."""
    g = check_finite(name, value)
    if not 0 <= g <= MAX_LOSS_FACTOR:
        raise InputError(f"{name}: {shown(value)} is not a structural loss factor; give 0 <= g <= {MAX_LOSS_FACTOR:g} "
                         "(EI becomes EI (1 + i g); metals ~0.001, elastomers ~1)", field=name, value=value)
    return g


def check_positive(name: str, value: Any) -> float:
    """A finite number > 0 as a float, or an InputError naming ``name``."""
    v = check_finite(name, value)
    if not v > 0:
        raise InputError(f"{name}: {shown(value)} must be a finite number > 0", field=name, value=value)
    return v


def check_nonnegative(name: str, value: Any) -> float:
    """A finite number >= 0 as a float, or an InputError naming ``name``."""
    v = check_finite(name, value)
    if v < 0:
        raise InputError(f"{name}: {shown(value)} must be a finite number >= 0", field=name, value=value)
    return v


def check_modes(modes: Any) -> int:
    """A number of modes as an int from 1 to ``LIMITS["modes"].high``, or an InputError naming ``modes``."""
    return check_count("modes", modes, what="a number of modes")


def check_rpm(rpm: Any, name: str = "rpm") -> float:
    """Rotor speed in RPM as a float from 0 to ``LIMITS["rpm"].high``, or an InputError naming ``name``."""
    what = "a rotor speed; give revolutions per minute"
    v = as_number(name, rpm, what)
    if not math.isfinite(v) or v < 0:
        raise InputError(f"{name}: {shown(rpm)} is not a rotor speed; give revolutions per minute as a finite "
                         "number >= 0", field=name, value=rpm)
    return check_range(name, v, "rpm", what)


def check_angle(name: str, value: Any, limit: str = "twist") -> float:
    """An angle in degrees within ``LIMITS[limit]`` ("twist" or "pitch"), or an InputError naming ``name``."""
    return check_range(name, value, limit, "an angle in degrees")


def check_port(port: Any) -> int:
    """A TCP port number from 1 to 65535, or an InputError naming ``port``."""
    return check_count("port", port, what="a port number")


def speed_of(blade: Any, rpm: Any = None) -> float:
    """The rotor speed to analyse, RPM: ``rpm`` checked, or else the blade's ``nominal_rpm``."""
    if rpm is None:
        if getattr(blade, "nominal_rpm", None) is None:
            raise InputError("rpm: this blade has no nominal_rpm; give the rotor speed in RPM", field="rpm")
        rpm = blade.nominal_rpm
    return check_rpm(rpm)


#: the one message for a pitch given to an uncoupled analysis
PITCH_ONLY_COUPLED = ("pitch: collective pitch only affects the coupled and torsion analyses (the principal axes, "
                      "the propeller moment); use axis='coupled' or 'torsion', or pitch=0")

#: the bending analyses: out of plane, in plane, and the two coupled by the twist and the pitch
BENDING_AXES = ("flatwise", "edgewise", "coupled")

#: the analyses a collective pitch changes: the coupled (principal axes at twist + pitch) and the torsion
#: (the propeller moment depends on the section angle)
PITCH_AXES = ("coupled", "torsion")


def check_pitch(pitch: Any, axis: str) -> float:
    """Collective pitch in degrees within ``LIMITS["pitch"]``; nonzero only for the axes of `PITCH_AXES`."""
    v = check_angle("pitch", pitch, "pitch")
    if v != 0.0 and axis not in PITCH_AXES:
        raise InputError(PITCH_ONLY_COUPLED, field="pitch", value=pitch)
    return v


def renamed(value: Any, old_value: Any, name: str, old_name: str, default: Any) -> Any:
    """The value of an argument that was renamed from ``old_name`` to ``name``.

    The old keyword still works, with a `DeprecationWarning`; giving both is an `InputError`.
    """
    if old_value is None:
        return default if value is None else value
    import warnings

    warnings.warn(f"{old_name} is now called {name}; {old_name} will be removed", DeprecationWarning, stacklevel=3)
    if value is not None:
        raise InputError(f"{name}: give {name} or its former name {old_name}, not both", field=name, value=value)
    return old_value
