"""BModes blade decks: read a ``.bmi`` main file and its section file onto stations (write one: `mykl.bmodes_write`).

The BModes format (NREL's BModes and its Python port pybmodes): a main input file of
line-ordered ``value label  comment`` lines, and a section-property table of 13 columns
``sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff axial_stff
cg_offst sc_offst tc_offst`` in SI units, ``sec_loc`` running from 0 (hub) to 1 (tip) of the
flexible length ``radius - hub_rad``. Between sections the properties vary linearly, as BModes
interpolates them: the mass, stiffnesses, offsets and twist linearly, and the flap and edge inertias
as ``mass_den`` times their linearly interpolated squared radii of gyration ``flp_iner / mass_den``
(BModes' ``sq_km1``, ``sq_km2``; pybmodes does the same), not linearly themselves: with a strong
taper the two readings differ (0.1 to 0.3 % in the torsion frequencies of BModes' CertTest blade).

Lumping onto stations
---------------------
Stations at the normalised positions ``x_0 = 0 < ... < x_n = 1`` (by default the deck's own
finite-element nodes ``el_loc``; ``segments=N`` gives N equal segments). Each station carries the
integral of the distributed mass, flap and edge inertias over its tributary interval (half of
each adjacent segment), its centre of mass is the mass-weighted mean offset there, and each
segment's EI and GJ is the harmonic mean over the segment (the flexibility ``int dx / EI``).
Twist is the value at the station plus the deck's pitch setting ``bl_thp`` (mykl's twist is the
principal-axis angle to the plane of rotation). The tip mass (``tip_mass``, ``cm_loc``,
``ixx_tip``, ``iyy_tip``) joins the tip station (`mykl.Blade.with_tip_mass`). The multipliers
(``sec_mass_mult`` ...) are applied.

Refused unless zero (the model has no such term; the message names the field): precone,
shear-centre and tension-centre offsets, an inertial twist different from the structural twist,
a tip mass's axial offset and products of inertia, a root other than the cantilever
(``hub_conn`` 1), and a tower (``beam_type`` 2). Axial stiffness: mykl's blade is inextensional,
so a deck with axial stiffness is refused unless ``rigid_axial=True`` says to analyse it as
axially rigid (BModes' axial modes are then absent).

Sign conventions are taken as mykl's: ``cg_offst`` (and the tip mass's ``cm_loc``) positive toward
the leading edge, ``str_tw`` and ``bl_thp`` as mykl's twist and pitch (degrees), added. BModes reads a
wind-turbine blade by negating all four (BModes v3.00 source, BModes.f90; its section angle is
``-bl_thp - str_tw``, Struct.f90): the mirror image of the blade mykl reads, which has the same
frequencies and whose printed shapes are mykl's with the lag and the twist negated
(``(flap, lag, twist)_BModes = (Z, -X, -phi)``). Checked mode by mode against pybmodes
(tests/test_bmodes_twisted.py). Two readings differ from the programs, not from the documented
fields: pybmodes 1.19.1 ignores ``bl_thp`` (fold a pitch into ``str_tw`` for it), and BModes v3.00
reads the value on the ``cm_axial`` line into ``cm_loc`` (pybmodes likewise takes a blade's chordwise
tip offset from ``cm_axial``); mykl reads ``cm_loc`` and refuses a nonzero ``cm_axial``.

Both main-file layouts are read: the current one, and BModes v1.03's (its CertTest decks), which labels
the rotor speed ``romg`` and ``romg_mult`` (`LEGACY_LABELS`) and has no ``cm_axial`` line (an axial
tip-mass offset of zero).
The main file's first two lines (banner and title) are text, as BModes reads them (`TITLE_LINES`).
A section file named with backslashes (a Windows path) is found, as pybmodes finds it. A UTF-8 byte-order mark
and a note after a section row's 13 values (``... 0.0  ! tip``) are ignored, as BModes' list-directed read and
pybmodes ignore them; a row of more than 13 numbers is refused (a shifted column).
"""

from __future__ import annotations

import math
import os
import shlex
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .checks import check_count, check_flag
from .errors import InputError, shown

COLUMNS = ("sec_loc", "str_tw", "tw_iner", "mass_den", "flp_iner", "edge_iner", "flp_stff", "edge_stff",
           "tor_stff", "axial_stff", "cg_offst", "sc_offst", "tc_offst")
MAIN_FIELDS = ("beam_type", "rot_rpm", "rpm_mult", "radius", "hub_rad", "precone", "bl_thp", "hub_conn",
               "tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip",
               "sec_props_file", "sec_mass_mult", "flp_iner_mult", "lag_iner_mult", "flp_stff_mult",
               "edge_stff_mult", "tor_stff_mult", "axial_stff_mult", "cg_offst_mult", "sc_offst_mult",
               "tc_offst_mult", "nselt")
#: labels of the BModes v1.03 main-file layout (NREL's CertTest decks) and the fields they hold
LEGACY_LABELS = {"romg": "rot_rpm", "romg_mult": "rpm_mult"}
#: fields the v1.03 layout does not have, and the value it implies
OPTIONAL_FIELDS = {"cm_axial": "0"}
#: the banner and title lines that open a main file, which BModes reads as text: a field's label there (a title
#: such as "Rotor radius 10 m") is used only when no later line has it
TITLE_LINES = 2
#: the deck's tip-mass fields of `mykl.Blade.with_tip_mass`'s arguments
TIP_FIELDS = {"mass": "tip_mass", "cg_offset": "cm_loc", "flap_inertia": "iyy_tip", "lag_inertia": "ixx_tip"}
#: section columns scaled by each multiplier
MULTIPLIERS = {"sec_mass_mult": "mass_den", "flp_iner_mult": "flp_iner", "lag_iner_mult": "edge_iner",
               "flp_stff_mult": "flp_stff", "edge_stff_mult": "edge_stff", "tor_stff_mult": "tor_stff",
               "axial_stff_mult": "axial_stff", "cg_offst_mult": "cg_offst", "sc_offst_mult": "sc_offst",
               "tc_offst_mult": "tc_offst"}
#: axial stiffness written by `to_bmodes`, times max EI / L^2 (mykl's blade is inextensional)
AXIAL_FACTOR = 1.0e6
_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(3)


@dataclass(frozen=True)
class Deck:
    """A parsed BModes blade deck: main-file values (with their line numbers) and the section table."""

    path: Path
    values: dict[str, Any]
    lines: dict[str, int]
    sections: dict[str, np.ndarray]
    section_path: Path
    section_lines: np.ndarray  # line number of each section row
    el_loc: np.ndarray


def _fail(path: Path, line: int | None, field: str, text: str, value: Any = None) -> InputError:
    where = f"{path.name}" + (f" line {line}" if line else "")
    return InputError(f"{field}: {where}: {text}", field=field, value=value)


def _float(token: str) -> float:
    """A Fortran number as BModes reads it: ``1.0e3``, ``1.0E3``, or the double-precision ``1.0D3``/``1.0d+03``
    (a ValueError for anything else, including Python-only spellings such as ``1_000``)."""
    if "_" in token:
        raise ValueError(token)
    return float(token.replace("d", "e").replace("D", "e"))


def _number(path: Path, line: int, field: str, token: str) -> float:
    try:
        v = _float(token)
    except ValueError:
        raise _fail(path, line, field, f"{token!r} is not a number", token) from None
    if not math.isfinite(v):
        raise _fail(path, line, field, f"{token!r} is not a finite number", token)
    return v


def _count(path: Path, line: int, field: str, token: str) -> int:
    """A count (``nselt``, ``n_secs``): a whole number >= 1, else an InputError naming the line."""
    v = _number(path, line, field, token)
    if v != int(v) or v < 1:
        raise _fail(path, line, field, f"{token!r} is not a count; give a whole number >= 1", token)
    return int(v)


def _read_main(path: Path) -> tuple[dict[str, Any], dict[str, int], np.ndarray]:
    if not path.is_file():
        raise InputError(f"path: no BModes main file at {str(path)!r}", field="path", value=str(path))
    rows = path.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    values, lines = _labelled(rows[TITLE_LINES:], TITLE_LINES)
    head_values, head_lines = _labelled(rows[:TITLE_LINES], 0)
    for field in sorted(head_values.keys() - values.keys()):  # a deck without the banner and title lines
        values[field], lines[field] = head_values[field], head_lines[field]
    for field, implied in OPTIONAL_FIELDS.items():
        if field not in values:
            values[field], lines[field] = implied, 0
    for field in MAIN_FIELDS:
        if field not in values:
            raise _fail(path, None, field, f"the deck has no '{field}' line (a value followed by the label "
                        f"'{field}'); is it a BModes .bmi main input file?")
    nselt = _count(path, lines["nselt"], "nselt", values["nselt"])
    for field in MAIN_FIELDS:
        if field != "sec_props_file":
            values[field] = _number(path, lines[field], field, values[field])
    el_loc, lines["el_loc"] = _el_loc(rows, lines["nselt"], nselt, path)
    return values, lines, el_loc


def _tokens(text: str) -> list[str]:
    """The whitespace-separated tokens of a main-file line, a quoted one (a file name with spaces) as one token; a
    backslash is a character (of a Windows path), not an escape."""
    lexer = shlex.shlex(text, posix=True)
    lexer.whitespace_split, lexer.escape, lexer.commenters = True, "", ""
    return list(lexer)


def _labelled(rows: list[str], before: int) -> tuple[dict[str, Any], dict[str, int]]:
    """The value (first token) and line number (``before`` + position, from 1) of the first row labelled with each
    main-file field (its second token, `LEGACY_LABELS` renamed)."""
    values: dict[str, Any] = {}
    lines: dict[str, int] = {}
    for n, text in enumerate(rows, start=before + 1):
        try:
            tokens = _tokens(text)
        except ValueError:
            tokens = text.split()
        if len(tokens) >= 2:
            label = tokens[1].rstrip(":").lower()
            label = LEGACY_LABELS.get(label, label)
            if label in MAIN_FIELDS and label not in values:
                values[label], lines[label] = tokens[0], n
    return values, lines


def _el_loc(rows: list[str], after: int, nselt: int, path: Path) -> tuple[np.ndarray, int]:
    """The first line after ``nselt`` holding nselt + 1 numbers (the element nodes), and its line number."""
    for n in range(after, len(rows)):
        try:
            numbers = [_float(t) for t in rows[n].split()[: nselt + 1]]
        except ValueError:
            continue
        if len(numbers) == nselt + 1:
            return np.array(numbers), n + 1
    raise _fail(path, after, "el_loc", f"no line of {nselt + 1} element-node positions after nselt")


def _read_sections(path: Path, owner: Path, line: int) -> tuple[dict[str, np.ndarray], np.ndarray]:
    if not path.is_file():
        raise _fail(owner, line, "sec_props_file", f"no section-property file {str(path)!r}", str(path))
    rows = path.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    n_secs = None
    data, where = [], []
    for n, text in enumerate(rows, start=1):
        tokens = text.split()
        if n_secs is None:
            if len(tokens) >= 2 and tokens[1].rstrip(":").lower() == "n_secs":
                n_secs = _count(path, n, "n_secs", tokens[0])
            continue
        tokens = _without_trailing_note(tokens)
        try:
            numbers = [_float(t) for t in tokens]
        except ValueError:
            _refuse_data_row(path, n, tokens)
            continue
        if not numbers:
            continue
        if len(numbers) != len(COLUMNS):
            raise _fail(path, n, "sec_props", f"a section row has {len(numbers)} values; BModes blade sections "
                        f"have {len(COLUMNS)} columns ({' '.join(COLUMNS)})")
        data.append(numbers)
        where.append(n)
    if n_secs is None:
        raise _fail(path, None, "n_secs", "no 'n_secs' line; is it a BModes section-property file?")
    if len(data) != n_secs:
        raise _fail(path, where[-1] if where else None, "n_secs", f"n_secs says {n_secs} sections, the table has "
                    f"{len(data)} rows")
    arr = np.array(data, dtype=float)
    if not np.all(np.isfinite(arr)):
        i, j = np.argwhere(~np.isfinite(arr))[0]
        raise _fail(path, where[i], COLUMNS[j], "is not a finite number")
    return {c: arr[:, k].copy() for k, c in enumerate(COLUMNS)}, np.array(where)


def _without_trailing_note(tokens: list[str]) -> list[str]:
    """A section row's tokens without a note after its 13 values (``... 0.0  ! tip``), which BModes' list-directed
    read and pybmodes ignore; a row of more than 13 numbers is left whole (and refused: a shifted column)."""
    if len(tokens) <= len(COLUMNS):
        return tokens
    try:
        _float(tokens[len(COLUMNS)])
    except ValueError:
        return tokens[: len(COLUMNS)]
    return tokens


def _refuse_data_row(path: Path, line: int, tokens: list[str]) -> None:
    """A row shaped like a section row (13 values, the first a number) with a token that is not a number is
    refused, naming its column (headers and unit rows, whose first token is text, are skipped)."""
    if len(tokens) != len(COLUMNS):
        return
    try:
        _float(tokens[0])
    except ValueError:
        return
    for column, token in zip(COLUMNS, tokens):
        _number(path, line, column, token)


def read_deck(path: str | Path) -> Deck:
    """Parse a BModes main file and its section-property file (no lumping, no physics checks)."""
    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path: {shown(path)} is not a file path; give the .bmi main input file", field="path",
                         value=path)
    path = Path(path)
    values, lines, el_loc = _read_main(path)
    sec_path = path.parent / values["sec_props_file"].replace("\\", "/")  # a Windows path's separators, as pybmodes
    sections, sec_lines = _read_sections(sec_path, path, lines["sec_props_file"])
    for mult, column in MULTIPLIERS.items():
        sections[column] = sections[column] * values[mult]
    return Deck(path=path, values=values, lines=lines, sections=sections, section_path=sec_path,
                section_lines=sec_lines, el_loc=el_loc)


def _check_main(deck: Deck) -> None:
    v, p = deck.values, deck.path

    def refuse(field: str, text: str) -> None:
        raise _fail(p, deck.lines[field], field, text, v[field])

    if v["beam_type"] != 1:
        refuse("beam_type", f"beam_type {v['beam_type']:g} is not a blade (1); mykl analyses blades only")
    if v["hub_conn"] != 1:
        refuse("hub_conn", f"hub_conn {v['hub_conn']:g}: only the cantilevered root (1) is read")
    if v["radius"] <= v["hub_rad"] or v["hub_rad"] < 0:
        refuse("radius", f"the tip radius {v['radius']:g} must exceed the hub radius {v['hub_rad']:g} >= 0")
    if v["rot_rpm"] * v["rpm_mult"] < 0:
        refuse("rot_rpm", "the rotor speed must be >= 0")
    for field in ("precone", "cm_axial", "ixy_tip", "izx_tip", "iyz_tip"):
        if v[field] != 0:
            refuse(field, f"{field} = {v[field]:g} is not modelled by mykl; only 0 is accepted")
    for field in ("tip_mass", "ixx_tip", "iyy_tip"):
        if v[field] < 0:
            refuse(field, f"{field} = {v[field]:g} is negative")
    if not math.isclose(v["izz_tip"], v["ixx_tip"] + v["iyy_tip"], rel_tol=1e-9, abs_tol=0.0):
        refuse("izz_tip", f"izz_tip {v['izz_tip']:g} differs from ixx_tip + iyy_tip = "
               f"{v['ixx_tip'] + v['iyy_tip']:g}; mykl's torsional inertia is the sum of the flap and lag inertias")
    _check_multipliers(deck)


def _check_multipliers(deck: Deck) -> None:
    """A negative multiplier of a mass, inertia or stiffness, refused by name (not as the section value it makes)."""
    v = deck.values
    for field in MULTIPLIERS:
        if v[field] < 0 and not field.endswith("offst_mult"):  # an offset's multiplier may mirror it
            raise _fail(deck.path, deck.lines[field], field, f"{field} = {v[field]:g} is negative; a multiplier of a "
                        "mass, inertia or stiffness must be >= 0 (1: the section file's values)", v[field])


def _check_sections(deck: Deck, rigid_axial: bool) -> None:
    s, p, rows = deck.sections, deck.section_path, deck.section_lines
    loc = s["sec_loc"]
    step = np.diff(loc)
    bad = step < 0
    bad[1:] |= (step[:-1] == 0) & (step[1:] == 0)  # a position three times
    bad = np.flatnonzero(bad)
    if loc[0] != 0 or loc[-1] != 1:
        raise _fail(p, rows[0] if loc[0] != 0 else rows[-1], "sec_loc", "sec_loc must run from 0 (hub) to 1 (tip)")
    if bad.size:
        raise _fail(p, rows[bad[0] + 1], "sec_loc", "sec_loc is not increasing (each position at most twice, "
                    "for a jump in the properties)", float(loc[bad[0] + 1]))
    for column, low in (("mass_den", 0.0), ("flp_iner", 0.0), ("edge_iner", 0.0), ("tor_stff", 0.0),
                        ("axial_stff", 0.0)):
        neg = np.flatnonzero(s[column] < low)
        if neg.size:
            raise _fail(p, rows[neg[0]], column, f"{column} {s[column][neg[0]]:g} is negative; give a value >= 0"
                        + (" (0 at every section: a blade rigid in torsion)" if column == "tor_stff" else ""),
                        float(s[column][neg[0]]))
    for column in ("flp_stff", "edge_stff"):
        neg = np.flatnonzero(s[column] <= 0)
        if neg.size:
            raise _fail(p, rows[neg[0]], column, f"{column} {s[column][neg[0]]:g} must be > 0",
                        float(s[column][neg[0]]))
    gj = s["tor_stff"]
    some = np.flatnonzero(gj <= 0)
    if some.size and some.size < gj.size:
        raise _fail(p, rows[some[0]], "tor_stff", f"tor_stff {gj[some[0]]:g} here but positive at other sections: "
                    "give the torsional stiffness at every section (or zero at all for a blade rigid in torsion)",
                    float(gj[some[0]]))
    for column in ("sc_offst", "tc_offst"):
        nz = np.flatnonzero(s[column] != 0)
        if nz.size:
            raise _fail(p, rows[nz[0]], column, f"{column} {s[column][nz[0]]:g}: shear-centre and tension-centre "
                        "offsets are not modelled by mykl (its elastic axis is both); only 0 is accepted",
                        float(s[column][nz[0]]))
    nz = np.flatnonzero(s["tw_iner"] != s["str_tw"])
    if nz.size:
        raise _fail(p, rows[nz[0]], "tw_iner", "an inertial twist different from the structural twist "
                    "(principal inertia axes off the principal stiffness axes) is not modelled by mykl",
                    float(s["tw_iner"][nz[0]]))
    if not rigid_axial and np.any(s["axial_stff"] != 0):
        j = int(np.flatnonzero(s["axial_stff"] != 0)[0])
        raise _fail(p, rows[j], "axial_stff", "mykl's blade is inextensional and has no axial stiffness; pass "
                    "rigid_axial=True (CLI: analyse the deck as axially rigid) to read the deck without its axial "
                    "modes", float(s["axial_stff"][j]))


def _integrate(loc: np.ndarray, a: np.ndarray, b: np.ndarray, f: Any) -> np.ndarray:
    """Integrals of ``f(x)`` over [a_i, b_i], 3-point Gauss on every piece between section points (exact
    for products of up to five of the linear interpolants, and for piecewise-constant stiffness)."""
    out = np.zeros(a.size)
    for i in range(a.size):
        cuts = np.unique(np.concatenate([[a[i], b[i]], loc[(loc > a[i]) & (loc < b[i])]]))
        lo, hi = cuts[:-1, None], cuts[1:, None]
        x = 0.5 * (lo + hi) + 0.5 * (hi - lo) * _GAUSS_T[None, :]
        out[i] = float(np.sum(0.5 * (hi - lo) * _GAUSS_W[None, :] * f(x)))
    return out


def _per_mass(s: dict[str, np.ndarray], loc: np.ndarray, name: str) -> Any:
    """Inertia per length ``m(x) k^2(x)``, the squared radius of gyration ``k^2 = inertia / mass_den`` linear
    between sections (BModes' interpolation); linear in the inertia itself where a section has no mass."""
    m = s["mass_den"]
    if np.all(m > 0):
        k2 = s[name] / m
        return lambda x: np.interp(x, loc, m) * np.interp(x, loc, k2)
    return lambda x: np.interp(x, loc, s[name])


def lump(deck: Deck, nodes: np.ndarray) -> dict[str, Any]:
    """Station arrays (SI) of the deck lumped onto the normalised positions ``nodes`` (see the module docstring)."""
    s, v = deck.sections, deck.values
    L = v["radius"] - v["hub_rad"]
    loc = s["sec_loc"] * L

    def column(name: str) -> Any:
        return lambda x: np.interp(x, loc, s[name])

    mids = 0.5 * (nodes[:-1] + nodes[1:]) * L
    a, b = np.concatenate([[0.0], mids]), np.concatenate([mids, [L]])
    mass = _integrate(loc, a, b, column("mass_den"))
    out: dict[str, Any] = {"radius": v["hub_rad"] + nodes * L, "mass": mass,
                           "flap_inertia": _integrate(loc, a, b, _per_mass(s, loc, "flp_iner")),
                           "lag_inertia": _integrate(loc, a, b, _per_mass(s, loc, "edge_iner")),
                           "twist": np.interp(nodes * L, loc, s["str_tw"]) + v["bl_thp"]}
    if np.any(s["cg_offst"] != 0):
        first = _integrate(loc, a, b, lambda x: column("mass_den")(x) * column("cg_offst")(x))
        out["cg_offset"] = np.divide(first, mass, out=np.zeros_like(mass), where=mass > 0)
    seg_a, seg_b = nodes[:-1] * L, nodes[1:] * L
    for name, key in (("flp_stff", "ei_flat"), ("edge_stff", "ei_edge"), ("tor_stff", "gj")):
        if key == "gj" and not np.all(s[name] > 0):
            continue
        seg = (seg_b - seg_a) / _integrate(loc, seg_a, seg_b, lambda x, name=name: 1.0 / column(name)(x))
        out[key] = np.concatenate([[seg[0]], seg])
    return out


def from_bmodes(path: str | Path, segments: int | None = None, rigid_axial: bool = False) -> Any:
    """A `mykl.Blade` (SI units, hingeless) from a BModes blade deck: ``.bmi`` main file and its section file.

    Parameters
    ----------
    path : str or Path
        The ``.bmi`` main input file (``beam_type`` 1); its ``sec_props_file`` is read from the
        same folder.
    segments : int, optional
        Equal segments to lump onto; default: the deck's own finite-element nodes ``el_loc``.
    rigid_axial : bool
        Read a deck with axial stiffness as axially rigid (mykl's blade is inextensional).

    The lumping, the accepted fields and the refusals are those of the module docstring; the
    rotor speed ``rot_rpm * rpm_mult`` becomes ``nominal_rpm``, ``hub_rad`` the root radius.
    """
    from .blade import Blade

    check_flag("rigid_axial", rigid_axial)
    if segments is not None:
        check_count("segments", segments, what="a number of segments")
    deck = read_deck(path)
    _check_main(deck)
    _check_sections(deck, rigid_axial)
    if segments is None:
        nodes = deck.el_loc
        if nodes[0] != 0 or nodes[-1] != 1 or np.any(np.diff(nodes) <= 0):
            raise _fail(deck.path, deck.lines["el_loc"], "el_loc", "el_loc must increase from 0 to 1")
    else:
        nodes = np.linspace(0.0, 1.0, int(segments) + 1)
    v = deck.values
    try:
        blade = Blade(**lump(deck, nodes), root="hingeless", units="si", name=deck.path.stem,
                      source=f"BModes deck {deck.path.name}", nominal_rpm=v["rot_rpm"] * v["rpm_mult"])
    except InputError as exc:  # a lumped value out of range: say which deck (its section file and multipliers)
        raise InputError(f"{exc.field}: {deck.path.name} and {deck.section_path.name}, lumped onto stations: "
                         f"{str(exc).partition(': ')[2]}", field=exc.field, value=exc.value) from None
    if v["tip_mass"] > 0:
        try:
            blade = blade.with_tip_mass(v["tip_mass"], cg_offset=v["cm_loc"], flap_inertia=v["iyy_tip"],
                                        lag_inertia=v["ixx_tip"])
        except InputError as exc:  # named as the deck names it, on its line
            field = TIP_FIELDS.get(exc.field, "tip_mass")
            raise _fail(deck.path, deck.lines[field], field, str(exc).partition(": ")[2], v[field]) from None
    return blade


# the writer, `mykl.bmodes_write.to_bmodes`, is part of this module's interface
from .bmodes_write import to_bmodes  # noqa: E402, F401
