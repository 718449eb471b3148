"""The lumped blade: stations, masses, stiffnesses, root type, and its files.

The Myklestad-Prohl model (thesis Chapter II.B) cuts the blade into stations. Each station
carries a lumped mass; between two stations runs a massless elastic segment that carries
the centrifugal tension of everything outboard of it.

Layout of the arrays
--------------------
A `Blade` stores its stations **root first** (index 0 is the innermost station: the hinge
of an articulated blade, the clamp of a hingeless one; the last index is the free tip).
Arrays may be given tip-to-root, as the thesis tabulates them, or root-to-tip; they are
reordered together.

Stiffness is given **per station, in the thesis layout**: ``ei_flat[j]`` is the bending
stiffness of the segment that runs *inboard* from station ``j`` to its inboard neighbour
(thesis Appendix A: ``EI = E_n * I_xx(j)`` for the segment from station j to j+1, numbered
from the tip). The root station has no segment inboard of it: its value is kept (so that a
file round-trips and nothing the user gave is lost) but does not enter the analysis.

Torsion and section offsets (optional; a blade without them behaves exactly as one without
these fields): ``gj`` is per station in the thesis layout like EI (the segment inboard of the
station); ``flap_inertia`` and ``lag_inertia`` are station mass moments of inertia about the
section's chordwise axis and about the axis normal to the chord, both through the elastic axis
(BModes' ``flp_iner`` and ``edge_iner`` times the station's length of blade): their sum is the
torsional inertia about the elastic axis (no ``m e^2`` to add), their difference drives the
propeller moment ``Omega^2 (I_lag - I_flap) phi``, and in every bending analysis they are the rotary
inertia of the slopes (`mykl.rotary`: flatwise ``I_flap``, edgewise ``I_lag``); ``cg_offset`` is the
chordwise distance from the elastic axis to the station's centre of mass, positive toward the leading edge;
``tension_radius`` is k_A, the radius of gyration about the elastic axis of the section's tension-carrying
(modulus-weighted) area, per station in the thesis layout like GJ: the centrifugal tension ``T`` of a segment
stiffens its torsion to ``GJ + T k_A^2`` (the trapeze effect, `mykl.torsion`);
``pitch_link_stiffness`` is the root torsional spring (moment per radian; ``inf``: clamped in pitch).

``twist`` is the angle of the flatwise principal axis to the plane of rotation at each
station, in degrees (used by the coupled analysis: a segment uses the mean of its two
end angles, i.e. the angle at its midpoint for a linear twist).

Units are those of `mykl.units` ("ips": in, lbf s^2/in, lbf in^2; "si": m, kg, N m^2).
Accepted ranges of every field are those of `mykl.checks.LIMITS`, checked once when a blade is made
(`mykl.blade_checks`; a blade is immutable, so nothing downstream checks its fields again); files are
read and written by `mykl.files` (its names `load`, `loads`, `dumps`, `parse`, `bundled`, `h3`, `h3r`,
`resolve`, `BUNDLED` are also importable from here).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .blade_checks import ROOTS, check_hinge, check_root, check_sizes, check_text, checked_stations
from .checks import (
    RPM_TO_RAD_S,
    as_array,
    check_angle,
    check_count,
    check_finite,
    check_keys,
    check_positive,
    check_range,
    check_rpm,
)
from .errors import BladeError, InputError, shown
from .files import BUNDLED, blade_data, blade_fields, bundled, dumps, h3, h3r, load, loads, parse, resolve
from .files import HARDWARE_KEYS as _HARDWARE
from .files import save as _save
from .root import check_hardware
from .sections import SECTION_FIELDS, check_sections, given_sections, pitch_link, tip_mass_changes
from .units import GRAVITY, IPS_TO_SI, check_units

__all__ = ["BUNDLED", "MATERIALS_PSI", "ROOTS", "Blade", "BladeError", "bundled", "dumps", "h3", "h3r", "load",
           "loads", "parse", "resolve"]

#: moduli of the thesis GUI's materials (Appendix D), psi
MATERIALS_PSI = {"aluminium": 1.0e7, "composite": 2.0e7, "titanium": 2.5e7, "steel": 3.0e7}


@dataclass(frozen=True, eq=False)
class Blade:
    """A lumped rotor blade for the Myklestad-Prohl analysis.

    Parameters
    ----------
    radius : station radii from the axis of rotation (length), strictly monotonic, >= 0.
    mass : lumped station masses (mass), >= 0 (a zero mass is legal: the H-3R root station).
    ei_flat, ei_edge : flatwise (about the chord, out of plane) and edgewise (in-plane)
        bending stiffness E*I (stiffness), > 0, one value per station in the thesis layout
        (the value at a station is the stiffness of the segment inboard of it; the root
        station's value is kept but unused). ``ei_edge`` defaults to ``ei_flat``.
    root : "hinged" (articulated: hinge at the innermost station) or "hingeless" (clamped there).
    units : "ips" or "si" (see `mykl.units`).
    twist : principal-axis angle to the plane of rotation at each station, degrees (default 0).
    name, source : free text carried into results and files.
    nominal_rpm : the blade's operating speed, RPM, if it has one (used by the CLI defaults).
    hinge_offset : optional check: for a hinged blade, the hinge radius; it must coincide with
        the innermost station.
    gj : torsional stiffness G*J of the segment inboard of each station (stiffness), > 0 on every
        segment (within ``LIMITS["gj"]``); ``None`` (default): no torsion properties (rigid in torsion).
    flap_inertia, lag_inertia : station mass moments of inertia about the chordwise axis and about
        the normal axis through the elastic axis (mass x length^2), 0 or within ``LIMITS["inertia"]``;
        default ``None`` (zero). The torsion analyses need ``flap_inertia + lag_inertia >= m e^2``.
        Also the slopes' rotary inertia in the bending analyses (`mykl.rotary`).
    cg_offset : chordwise elastic-axis-to-centre-of-mass distance of each station (length),
        positive toward the leading edge, at most the blade's length in size; default ``None`` (zero).
    tension_radius : k_A of the segment inboard of each station (length), >= 0 and at most the blade's
        length: the radius of gyration about the elastic axis of the section's modulus-weighted area,
        ``k_A^2 = int E r^2 dA / int E dA`` (Houbolt and Brooks, NACA Report 1346, 1958). The torsion
        analyses use ``GJ + T k_A^2`` (the trapeze effect of the centrifugal tension ``T``); default ``None``
        (zero: no trapeze effect).
    pitch_link_stiffness : root torsional spring of the pitch link (force x length per radian),
        > 0; default ``inf`` (clamped in pitch). A design variable of the torsion analyses when finite:
        ``ModalResult.sensitivity("pitch_link_stiffness")`` and `mykl.PitchLink` in `mykl.place`.
    flap_spring, lag_spring : rotational spring at the root, moment per radian (force*length/rad),
        >= 0 or ``math.inf``; None (default) is no spring: a moment-free hinge, or the clamp of a
        hingeless root. See `mykl.root`.
    lag_damper : viscous lag damper at the root, moment per rad/s (force*length*s/rad), >= 0
        (default 0); used by the damped analyses only.
    lag_hinge_offset : radius of a lag hinge outboard of the flap hinge (a station; hinged
        blades only); None (default): the lag hinge is the innermost station.
    """

    radius: np.ndarray
    mass: np.ndarray
    ei_flat: np.ndarray
    ei_edge: np.ndarray | None = None
    root: str = "hingeless"
    units: str = "ips"
    twist: np.ndarray | float | None = None
    name: str = ""
    source: str = ""
    nominal_rpm: float | None = None
    hinge_offset: float | None = None
    gj: np.ndarray | None = None
    flap_inertia: np.ndarray | None = None
    lag_inertia: np.ndarray | None = None
    cg_offset: np.ndarray | None = None
    tension_radius: np.ndarray | None = None
    pitch_link_stiffness: float = math.inf
    flap_spring: float | None = None
    lag_spring: float | None = None
    lag_damper: float = 0.0
    lag_hinge_offset: float | None = None
    _segments: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        """Check every field (`mykl.blade_checks`), store the station arrays root first and read-only."""
        radius = as_array("radius", self.radius)
        n = radius.size
        arrays = {"radius": radius, "mass": as_array("mass", self.mass), "ei_flat": as_array("ei_flat", self.ei_flat)}
        arrays["ei_edge"] = arrays["ei_flat"].copy() if self.ei_edge is None else as_array("ei_edge", self.ei_edge)
        arrays["twist"] = np.zeros(n) if self.twist is None else as_array("twist", self.twist, n)
        arrays.update({key: as_array(key, getattr(self, key)) for key in given_sections(self)})
        check_sizes(arrays)
        check_root(self.root)
        check_units(self.units)
        check_text("name", self.name)
        check_text("source", self.source)
        arrays, seg = checked_stations(arrays)
        check_sections(arrays, arrays["radius"])
        object.__setattr__(self, "pitch_link_stiffness", pitch_link(self.pitch_link_stiffness))
        if self.nominal_rpm is not None:  # stored as the float checked (not a caller's array or a NumPy scalar)
            object.__setattr__(self, "nominal_rpm", check_rpm(self.nominal_rpm, "nominal_rpm"))
        if self.hinge_offset is not None:
            object.__setattr__(self, "hinge_offset", check_hinge(self.hinge_offset, self.root, arrays["radius"]))
        for key, value in check_hardware(self.root, arrays["radius"], self.flap_spring, self.lag_spring,
                                         self.lag_damper, self.lag_hinge_offset).items():
            object.__setattr__(self, key, value)
        for key, arr in arrays.items():
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        seg.setflags(write=False)
        object.__setattr__(self, "_segments", seg)

    # ----------------------------------------------------------------- geometry
    @property
    def n_stations(self) -> int:
        """Number of stations, root and tip included."""
        return int(self.radius.size)

    @property
    def segment_lengths(self) -> np.ndarray:
        """Length of each segment, root first (length); ``segment_lengths[j-1]`` ends at station ``j``."""
        return self._segments

    @property
    def length(self) -> float:
        """Tip radius minus root radius (length)."""
        return float(self.radius[-1] - self.radius[0])

    @property
    def tip_radius(self) -> float:
        return float(self.radius[-1])

    @property
    def root_radius(self) -> float:
        """The hinge offset of a hinged blade, the clamp radius of a hingeless one (length)."""
        return float(self.radius[0])

    @property
    def has_torsion(self) -> bool:
        """True when the blade has torsion properties (``gj``), so a torsion or flap-lag-torsion analysis applies."""
        return self.gj is not None

    def section(self, key: str) -> np.ndarray:
        """The station values of an optional section field, zeros when it was not given (read-only)."""
        if not isinstance(key, str) or key not in SECTION_FIELDS:
            raise BladeError(f"key: {key!r} is not a section field; use one of {', '.join(SECTION_FIELDS)}",
                             field="key", value=key)
        value = getattr(self, key)
        if value is None:
            value = np.zeros(self.n_stations)
            value.setflags(write=False)
        return value

    def with_tip_mass(self, mass: float, cg_offset: float = 0.0, flap_inertia: float = 0.0,
                      lag_inertia: float = 0.0) -> Blade:
        """A new blade with a concentrated mass added at the tip station (this one is untouched).

        Parameters
        ----------
        mass : float
            The tip mass (mass units), >= 0.
        cg_offset : float
            Chordwise distance of its centre of mass from the elastic axis (length), + toward the LE.
        flap_inertia, lag_inertia : float
            Its own mass moments of inertia about its centre of mass, about the chordwise axis and
            the normal axis (mass x length^2), >= 0.

        The tip station's mass, centre of mass and inertias about the elastic axis are combined:
        ``m = m_s + m_t``, ``e = (m_s e_s + m_t e_t) / m``, ``I_flap += I_t,flap`` and
        ``I_lag += I_t,lag + m_t e_t^2`` (parallel axes: the offset is chordwise, so it adds to the
        inertia about the normal axis only).
        """
        return self.replace(**tip_mass_changes(self, mass, cg_offset, flap_inertia, lag_inertia))

    # ------------------------------------------- derived data, computed once (a Blade is immutable)
    @cached_property
    def total_mass(self) -> float:
        """Sum of the station masses (mass)."""
        return float(np.add.reduce(self.mass))

    @cached_property
    def _segment_ei(self) -> np.ndarray:
        """(2, n_seg) tip first: the flatwise (row 0) and edgewise (row 1) bending stiffness of each segment
        (stiffness; the root station's unused value left out), read-only: the source of the properties below."""
        ei = np.empty((2, self.radius.size - 1))
        ei[0] = self.ei_flat[:0:-1]
        ei[1] = self.ei_edge[:0:-1]
        ei.setflags(write=False)
        return ei

    @cached_property
    def _min_segment_ei(self) -> float:
        """The smallest bending stiffness of any segment, flatwise or edgewise (stiffness; the root
        station's unused value left out): the softest bending scale of `mykl.options.SolverOptions`."""
        return float(np.minimum.reduce(self._segment_ei, axis=None))

    @cached_property
    def _max_segment_ei(self) -> float:
        """The largest bending stiffness of any segment, flatwise or edgewise (stiffness; the root station's
        unused value left out): the stiffest bending scale, which sets the coupled transfer matrices' rounding."""
        return float(np.maximum.reduce(self._segment_ei, axis=None))

    @cached_property
    def _mean_segment_ei(self) -> float:
        """The mean bending stiffness of the segments, flatwise and edgewise together (stiffness;
        the state scaling of `mykl.transfer.state_scale`)."""
        ei = self._segment_ei
        return float(np.add.reduce(ei, axis=None)) / ei.size

    @cached_property
    def _softer_segment_ei(self) -> np.ndarray:
        """(n_seg,) tip first: the smaller of each segment's flatwise and edgewise stiffness (stiffness)."""
        ei = np.minimum(self._segment_ei[0], self._segment_ei[1])
        ei.setflags(write=False)
        return ei

    @cached_property
    def _first_moments(self) -> np.ndarray:
        """(n_seg,) tip first: ``sum(m r)`` over the stations outboard of each segment (mass x length),
        its centrifugal tension per unit ``Omega^2`` (thesis Eq. 24; `mykl.transfer.tensions`)."""
        moments = np.add.accumulate(self.mass[::-1] * self.radius[::-1])[:-1]
        moments.setflags(write=False)
        return moments

    @cached_property
    def _mass_moment(self) -> float:
        """``sum(m r)`` over every station (mass x length): the root tension per unit ``Omega^2``."""
        return float(np.add.reduce(self.mass * self.radius))

    def centrifugal_force(self, rpm: float) -> float:
        """Centrifugal tension at the root station, sum of m_i Omega^2 r_i (thesis Eq. 24), force units."""
        omega = check_rpm(rpm) * RPM_TO_RAD_S
        return self._mass_moment * omega**2

    # ----------------------------------------------------------- constructors
    @classmethod
    def uniform(cls, length: float, mass_per_length: float, ei_flat: float, ei_edge: float | None = None,
                segments: int = 50, root: str = "hingeless", root_radius: float = 0.0, twist: float = 0.0,
                units: str = "ips", name: str = "", gj: float | None = None, flap_inertia: float | None = None,
                lag_inertia: float | None = None, cg_offset: float | None = None,
                tension_radius: float | None = None, **kwargs: Any) -> Blade:
        """A uniform blade from ``root_radius`` to ``root_radius + length`` in ``segments`` equal segments.

        Each segment's mass ``mass_per_length * l`` is split in halves at its two ends (the lumping
        of thesis Chapter II, not the full-segment masses of its test scripts, thesis errata, Defect 4, book/errata.md).
        ``twist`` (degrees) turns the principal axes linearly from 0 at the root to ``twist`` at the tip.
        Optional uniform section properties: ``gj`` (stiffness), ``flap_inertia`` and ``lag_inertia``
        per unit length (mass x length^2 / length, lumped in halves like the mass), ``cg_offset``
        and ``tension_radius`` (length); other keywords (``pitch_link_stiffness``, ``nominal_rpm``, ...) go to
        the Blade.
        """
        length = check_range("length", check_positive("length", length), "length", "a length")
        mass_per_length = check_positive("mass_per_length", mass_per_length)
        for key, value in (("ei_flat", ei_flat), ("ei_edge", ei_edge)):
            if value is not None or key == "ei_flat":
                check_range(key, check_positive(key, value), "ei", "a bending stiffness")
        segments = check_count("segments", segments, what="a number of segments")
        root_radius = check_range("root_radius", root_radius, "radius", "a radius")
        twist = check_angle("twist", twist)
        fraction = np.arange(segments + 1, dtype=float)
        fraction *= 1.0 / segments  # np.linspace(0, 1, segments + 1), bit for bit
        fraction[-1] = 1.0
        radius = root_radius + length * fraction
        dm = mass_per_length * length / segments
        mass = np.full(segments + 1, dm)
        mass[0] = mass[-1] = dm / 2
        for key, value, per in (("gj", gj, False), ("flap_inertia", flap_inertia, True),
                                ("lag_inertia", lag_inertia, True), ("cg_offset", cg_offset, False),
                                ("tension_radius", tension_radius, False)):
            if value is not None:  # per unit length: times the length of blade each station carries
                kwargs[key] = np.full(segments + 1, check_finite(key, value)) * (mass / mass_per_length if per else 1.0)
        try:
            return cls(radius=radius, mass=mass, ei_flat=np.full(segments + 1, float(ei_flat)),
                       ei_edge=None if ei_edge is None else np.full(segments + 1, float(ei_edge)),  # None: ei_flat's
                       root=root, units=units,
                       twist=None if twist == 0.0 and math.copysign(1.0, twist) > 0 else  # None: zeros
                       twist * (radius - root_radius) / length,
                       name=(name or f"uniform {root} blade, {segments} segments") if isinstance(name, str) else name,
                       **kwargs)
        except InputError as exc:
            if exc.field != "mass":
                raise
            raise InputError(f"mass_per_length: {shown(mass_per_length)} over {segments} segments of length "
                             f"{length / segments:g} gives station masses out of range ({str(exc).partition(': ')[2]})",
                             field="mass_per_length", value=mass_per_length) from None

    @classmethod
    def from_weights(cls, radius: Iterable[float], weight: Iterable[float], i_flat: Iterable[float],
                     i_edge: Iterable[float] | None = None, modulus: float = 1.0e7, root: str = "hinged",
                     units: str = "ips", **kwargs: Any) -> Blade:
        """A blade from the thesis's inputs: station weights and area moments with one modulus.

        ``weight`` in lbf (``units="ips"``, mass = W / (32.174*12 in/s^2) as in the thesis) or N
        (``units="si"``, g = 9.80665 m/s^2); ``i_flat``, ``i_edge`` in in^4 or m^4; ``modulus`` E in
        psi or Pa (the thesis GUI's materials: `MATERIALS_PSI`).
        """
        check_units(units)
        modulus = check_range("modulus", modulus, "modulus", "a modulus")
        w = as_array("weight", weight)
        i_f = as_array("i_flat", i_flat)
        i_e = i_f if i_edge is None else as_array("i_edge", i_edge)
        return cls(radius=radius, mass=w / GRAVITY[units], ei_flat=modulus * i_f, ei_edge=modulus * i_e,
                   root=root, units=units, **kwargs)

    @classmethod
    def from_bmodes(cls, path: str | Path, segments: int | None = None, rigid_axial: bool = False) -> Blade:
        """A blade from a BModes deck (.bmi, beam_type 1, and its section file); see `mykl.bmodes.from_bmodes`."""
        from .bmodes import from_bmodes

        return from_bmodes(path, segments, rigid_axial)

    def to_bmodes(self, path: str | Path) -> Path:
        """Write this blade as a BModes deck (.bmi and section file); see `mykl.bmodes_write.to_bmodes`."""
        from .bmodes_write import to_bmodes

        return to_bmodes(self, path)

    # ------------------------------------------------------------ conversions
    def replace(self, **changes: Any) -> Blade:
        """A new blade with some fields changed (validated again); this one is untouched."""
        check_keys("Blade.replace", changes, _FIELDS, "field")  # a misspelt field: did you mean ...
        data = {k: getattr(self, k) for k in _FIELDS}
        data.update(changes)
        return Blade(**data)

    def resample(self, segments: int, tip_mass: float = 0.0) -> Blade:
        """This blade on ``segments`` equal segments, total mass conserved exactly (`mykl.resample.resample`)."""
        from .resample import resample

        return resample(self, segments, tip_mass)

    def to_units(self, units: str) -> Blade:
        """The same blade expressed in another unit system."""
        check_units(units)
        if units == self.units:
            return self
        f = IPS_TO_SI if units == "si" else {k: 1.0 / v for k, v in IPS_TO_SI.items()}
        factor = {"gj": f["stiffness"], "flap_inertia": f["mass"] * f["length"] ** 2,
                  "lag_inertia": f["mass"] * f["length"] ** 2, "cg_offset": f["length"],
                  "tension_radius": f["length"]}
        sections = {k: None if getattr(self, k) is None else getattr(self, k) * factor[k] for k in SECTION_FIELDS}
        try:
            return self._converted(f, units, sections)
        except InputError as exc:  # a value the blade holds lies outside LIMITS once expressed in the other units
            raise InputError(f"units: this blade cannot be expressed in {units!r}: converted, {exc} (the accepted "
                             f"ranges are in each system's own units); keep it in {self.units!r}", field="units",
                             value=units) from None

    def _converted(self, f: dict[str, float], units: str, sections: dict[str, Any]) -> Blade:
        """`to_units`' blade: every field times its conversion factor ``f`` (`mykl.units.IPS_TO_SI` or its inverse)."""
        return self.replace(radius=self.radius * f["length"], mass=self.mass * f["mass"],
                            ei_flat=self.ei_flat * f["stiffness"], ei_edge=self.ei_edge * f["stiffness"],
                            units=units,
                            hinge_offset=None if self.hinge_offset is None else self.hinge_offset * f["length"],
                            pitch_link_stiffness=self.pitch_link_stiffness * f["force"] * f["length"],
                            flap_spring=_scaled(self.flap_spring, f["force"] * f["length"]),
                            lag_spring=_scaled(self.lag_spring, f["force"] * f["length"]),
                            lag_damper=self.lag_damper * f["force"] * f["length"],
                            lag_hinge_offset=_scaled(self.lag_hinge_offset, f["length"]),
                            **sections)


    # -------------------------------------------------------------- file I/O
    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists, floats, strings): the schema of the TOML file, root first (see `mykl.files`)."""
        return blade_data(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "blade data") -> Blade:
        """A blade from the tables of a blade file (see `mykl.files`); ``where`` names the source in messages."""
        try:
            return cls(**blade_fields(data, where))
        except InputError as exc:
            if str(exc).startswith(f"{where}: "):
                raise
            raise InputError(f"{where}: {exc}", field=exc.field, value=exc.value) from None

    def save(self, path: str | Path) -> Path:
        """Write the blade to ``path`` (TOML for ``.toml``, a CSV station table for ``.csv``), atomically.

        An existing file at ``path`` is replaced; what is written loads back identically.
        """
        return _save(self, path)


def _scaled(value: float | None, factor: float) -> float | None:
    return None if value is None else value * factor


_FIELDS = ("radius", "mass", "ei_flat", "ei_edge", "root", "units", "twist", "name", "source", "nominal_rpm",
           "hinge_offset", *SECTION_FIELDS, "pitch_link_stiffness", *_HARDWARE)
