"""Writing a `mykl.Blade` as a BModes blade deck (`to_bmodes`): the writer of `mykl.bmodes`' format.

The deck's sections are piecewise constant so that `mykl.bmodes.from_bmodes` lumps them back onto the blade's
own stations (see `to_bmodes`); what a deck cannot hold (a trapeze effect, a root spring, a hinged root) is
refused rather than dropped.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError, shown


def _piecewise(nodes: np.ndarray, per_station: np.ndarray, per_segment: dict[str, np.ndarray],
               twist: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Section rows reproducing the stations under `lump`: per-length values constant on each tributary
    interval (jumps at the segment midpoints) and stiffness constant on each segment (jumps at the nodes)."""
    mids = 0.5 * (nodes[:-1] + nodes[1:])
    cuts = np.unique(np.concatenate([nodes, mids]))
    loc = np.repeat(cuts, 2)[1:-1]  # every interior cut twice: left and right values
    centre = 0.5 * (loc[0::2] + loc[1::2])  # one point inside each piece
    trib = np.searchsorted(np.concatenate([mids, [np.inf]]), centre, side="right")
    seg = np.searchsorted(nodes, centre, side="right") - 1
    cols = {k: np.repeat(v[trib], 2) for k, v in per_station.items()}
    cols.update({k: np.repeat(v[seg], 2) for k, v in per_segment.items()})
    cols["str_tw"] = np.interp(loc, nodes, twist)
    return loc, cols


def _quoted(name: str) -> str:
    """``name`` quoted for the ``sec_props_file`` line (as BModes and `read_deck` read it): in single quotes, or in
    double quotes when it holds a single quote; an InputError naming ``path`` when it holds both."""
    if "'" not in name:
        return f"'{name}'"
    if '"' not in name:
        return f'"{name}"'
    raise InputError(f"path: the section file's name {name!r} holds both quote characters, which a BModes deck "
                     "cannot quote; choose a deck file name without them", field="path", value=name)


def _check_writable(blade: Any) -> None:
    """An InputError naming the first field of ``blade`` that a BModes deck cannot hold (the deck read back would
    be another blade, with other frequencies)."""
    if np.any(blade.section("tension_radius") != 0):
        raise InputError("tension_radius: a BModes section file has no tension-torsion (trapeze) column, so the "
                         "deck would lose the T k_A^2 term of this blade's torsion; write "
                         "blade.replace(tension_radius=None) to export the rest", field="tension_radius")
    if blade.root != "hingeless":
        raise InputError("root: a BModes blade deck has a cantilevered root; only hingeless blades can be written",
                         field="root", value=blade.root)
    for key in ("pitch_link_stiffness", "flap_spring", "lag_spring"):
        value = getattr(blade, key)
        if value is not None and math.isfinite(value):
            raise InputError(f"{key}: {shown(value)}: a BModes blade deck's root is clamped (hub_conn 1), so the deck "
                             f"would lose this root spring; write blade.replace({key}=math.inf) to export the blade "
                             "clamped at the root", field=key, value=value)


def to_bmodes(blade: Any, path: str | Path) -> Path:
    """Write ``blade`` (a Blade, a bundled name or a blade file, `mykl.files.resolve`) as a BModes deck: ``path``
    (.bmi) and ``<stem>_sec_props.dat`` beside it.

    The deck reproduces the blade under `from_bmodes` (default segments): its element nodes are the
    stations, its sections are piecewise constant so that the lumping gives back every station
    mass, inertia and offset and every segment stiffness (the root station's unused stiffness
    becomes the first segment's). Only hingeless blades (BModes' cantilever) are written; SI units.
    BModes needs an axial stiffness: the deck carries ``AXIAL_FACTOR * max EI / L^2`` (axial modes far
    above the bending ones), so reading it back needs ``rigid_axial=True``. A deck has no column for the
    trapeze effect, and its root is clamped: a blade with a nonzero ``tension_radius``, a finite
    ``pitch_link_stiffness`` or a finite root spring (``flap_spring``, ``lag_spring``) is refused rather than
    written without it. Both files are written atomically (an existing file is replaced, as by `mykl.Blade.save`).
    """
    from .bmodes import AXIAL_FACTOR, COLUMNS, MULTIPLIERS  # here: mykl.bmodes imports this module
    from .files import resolve, writable, write_atomic

    blade = resolve(blade)
    path = writable(path)
    _check_writable(blade)
    b = blade.to_units("si")
    L = b.length
    nodes = (b.radius - b.radius[0]) / L
    mids = 0.5 * (nodes[:-1] + nodes[1:])
    width = np.diff(np.concatenate([[0.0], mids, [1.0]])) * L
    e = b.section("cg_offset")
    per_station = {"mass_den": b.mass / width, "flp_iner": b.section("flap_inertia") / width,
                   "edge_iner": b.section("lag_inertia") / width, "cg_offst": e}
    gj = b.gj[1:] if b.gj is not None else np.zeros(b.n_stations - 1)
    per_segment = {"flp_stff": b.ei_flat[1:], "edge_stff": b.ei_edge[1:], "tor_stff": gj}
    loc, cols = _piecewise(nodes, per_station, per_segment, b.twist)
    # BModes needs an axial stiffness: one that puts the axial modes far above the bending ones
    axial = AXIAL_FACTOR * max(float(np.max(b.ei_flat[1:])), float(np.max(b.ei_edge[1:]))) / L**2
    cols.update(sec_loc=loc, tw_iner=cols["str_tw"], axial_stff=np.full(loc.size, axial),
                sc_offst=np.zeros(loc.size), tc_offst=np.zeros(loc.size))
    sec_name = f"{path.stem}_sec_props.dat"
    quoted = _quoted(sec_name)
    # the name after fixed words, on one line: a name such as "100 rot_rpm" must not read as a field
    title = " ".join((b.name or "mykl blade").splitlines())
    table = ["\n".join([f"Section properties written by mykl (SI): {title}",
                        f"{loc.size}    n_secs:  number of stations at which properties are specified (-)", "",
                        "  ".join(COLUMNS),
                        "(-) (deg) (deg) (kg/m) (kg-m) (kg-m) (Nm^2) (Nm^2) (Nm^2) (N) (m) (m) (m)"])]
    table += ["  ".join(repr(float(cols[c][i])) for c in COLUMNS) for i in range(loc.size)]
    write_atomic(path.parent / sec_name, "\n".join(table) + "\n")
    rpm = 0.0 if b.nominal_rpm is None else float(b.nominal_rpm)
    main = [
        "==========================   Main Input File   ==========================",
        f"Blade written by mykl: {title}", "",
        "--------- General parameters ---------",
        "false     Echo        Echo input file contents to *.echo file if true.",
        "1         beam_type   1: blade, 2: tower (-)",
        f"{rpm!r}  rot_rpm:    rotor speed (rpm)",
        "1.0       rpm_mult:   rotor speed multiplicative factor (-)",
        f"{float(b.radius[-1])!r}  radius:     blade tip radius (m)",
        f"{float(b.radius[0])!r}  hub_rad:    hub radius (m)",
        "0.        precone:    built-in precone angle (deg)",
        "0.        bl_thp:     blade pitch setting (deg)",
        "1         hub_conn:   1: cantilevered root",
        "20        modepr:     number of modes to be printed (-)",
        "t         TabDelim    (true: tab-delimited output tables)",
        "f         mid_node_tw  (false: no mid-node twist outputs)", "",
        "--------- Blade-tip or tower-top mass properties ---------",
        *[f"0.        {k}" for k in ("tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip",
                                     "izx_tip", "iyz_tip")], "",
        "--------- Distributed-property identifiers ---------",
        "1         id_mat:     material_type [1: isotropic]",
        f"{quoted} sec_props_file   name of beam section properties file (-)", "",
        "Property scaling factors..............................",
        *[f"1.0       {k}" for k in MULTIPLIERS], "",
        "--------- Finite element discretization ---------",
        f"{nodes.size - 1}        nselt:     number of beam elements (-)",
        "Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()",
        " ".join(repr(float(x)) for x in nodes), "",
        "END of Main Input File Data",
    ]
    return write_atomic(path, "\n".join(main) + "\n")
