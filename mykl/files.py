"""Blade files: TOML and CSV station tables, read and written; no code is ever evaluated.

TOML::

    [blade]
    name = "..."; units = "ips"; root = "hinged"; nominal_rpm = 203.0
    modulus = 1e7            # only with i_flat / i_edge
    source = "..."; notes = "..."; hinge_offset = 12.63
    [stations]               # any order, tip-to-root or root-to-tip
    radius = [...]
    mass = [...]             # or weight = [...] (lbf for ips, N for si; then units is required)
    ei_flat = [...]          # or i_flat = [...] with modulus
    ei_edge = [...]          # or i_edge; defaults to the flatwise values
    twist = [...]            # degrees, optional
    order = "tip-to-root"    # optional, informative ("tip-to-root" or "root-to-tip")
    gj = [...]               # optional: torsional stiffness (segment inboard, as EI)
    flap_inertia = [...]     # optional: station mass moments of inertia about the EA
    lag_inertia = [...]
    cg_offset = [...]        # optional: chordwise EA-to-cg distance, + toward the LE
    tension_radius = [...]   # optional: k_A of the tension-carrying area (segment inboard, as GJ)

The [blade] table may also hold ``pitch_link_stiffness`` (moment per radian; default: clamped in
pitch) and the root hardware ``flap_spring``, ``lag_spring``, ``lag_damper``, ``lag_hinge_offset``
(see `mykl.root`).

CSV: the same keys, ``# key = value`` header lines (TOML syntax) for the [blade] table, then a
header row of column names and one row per station.

Rules (each refusal is a `mykl.InputError` whose ``.field`` names the key, or ``"path"`` for
the file as a whole):

- files are UTF-8 text (a UTF-8 byte-order mark is accepted and ignored), at most
  ``LIMITS["file_size"]`` (8 MiB, checked before the file is read: a 5001-station file, the
  stations limit, is about 0.6 MB);
- only the tables ``[blade]`` and ``[stations]`` and the keys above exist: anything else (a
  misspelt or wrongly capitalised name) is refused with the closest known name;
- ``[stations]`` is one table of columns (not an ``[[stations]]`` array of tables); a CSV header
  names each column once;
- numbers are numbers: text, booleans, dates and integers too large for a float are refused.

`save` writes only what `load` reads back identically: every array bit for bit (``repr`` of
each float) and the texts with their control characters escaped.
"""

from __future__ import annotations

import csv
import io
import math
import os
import tempfile
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import tomllib

from .checks import LIMITS, as_array, check_choice, check_keys, check_range, did_you_mean
from .errors import InputError, shown
from .sections import SECTION_FIELDS
from .units import GRAVITY, check_units

if TYPE_CHECKING:  # pragma: no cover
    from .blade import Blade

TABLES = ("blade", "stations")
#: root hardware fields of a Blade (see `mykl.root`), in the [blade] table of a file
HARDWARE_KEYS = ("flap_spring", "lag_spring", "lag_damper", "lag_hinge_offset")
BLADE_KEYS = ("name", "units", "root", "source", "nominal_rpm", "hinge_offset", "modulus", "notes",
              "pitch_link_stiffness", *HARDWARE_KEYS)
STATION_KEYS = ("radius", "mass", "weight", "ei_flat", "ei_edge", "i_flat", "i_edge", "twist", "order",
                *SECTION_FIELDS)
ORDERS = ("tip-to-root", "root-to-tip")
FORMATS = (".toml", ".csv")
CSV_COLUMNS = ("radius", "mass", "ei_flat", "ei_edge", "twist")

#: blades shipped with mykl: name -> file in mykl/data
BUNDLED = {"h3": "h3.toml", "h3r": "h3r.toml"}


# ------------------------------------------------------------------ reading
def _format(fmt: str, where: str) -> str:
    fmt = str(fmt).lower()
    fmt = fmt if fmt.startswith(".") else "." + fmt
    if fmt not in FORMATS:
        raise InputError(f"path: cannot tell the format of {where!r}; use a .toml or .csv file", field="path",
                         value=where)
    return fmt


def _check_size(size: int, where: str) -> None:
    limit = LIMITS["file_size"].high
    if size > limit:
        raise InputError(f"path: {where} is {size / 2**20:.1f} MiB; blade files are limited to {limit / 2**20:g} MiB "
                         f"(mykl.checks.LIMITS['file_size']; {LIMITS['stations'].high} stations take about 0.6 MB)",
                         field="path", value=where)


def read_text(path: str | os.PathLike) -> str:
    """The text of a blade file: UTF-8 (a byte-order mark is dropped), size-checked before it is read."""
    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path: {shown(path)} is not a file path", field="path", value=path)
    path = Path(path)
    if not path.is_file():
        raise InputError(f"path: no blade file at {str(path)!r}", field="path", value=str(path))
    _check_size(path.stat().st_size, path.name)
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"path: {path.name} is not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset "
                         f"{exc.start}); save it as UTF-8", field="path", value=str(path)) from None
    except OSError as exc:
        raise InputError(f"path: cannot read {path.name} ({exc.strerror})", field="path", value=str(path)) from None


def _toml(text: str, where: str, what: str = "is not valid TOML") -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"path: {where} {what} ({exc})", field="path", value=where) from None
    except RecursionError:
        raise InputError(f"path: {where} nests lists or tables too deeply to be a blade file", field="path",
                         value=where) from None


def _csv_rows(body: list[str], where: str) -> list[list[str]]:
    try:
        return list(csv.reader(body))
    except csv.Error as exc:
        raise InputError(f"path: {where} is not a valid CSV table ({exc})", field="path", value=where) from None


def _parse_csv(text: str, where: str) -> dict[str, Any]:
    meta_lines, body = [], []
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            meta_lines.append(line.lstrip()[1:].strip())
        elif line.strip():
            body.append(line)
    meta = _toml("\n".join(x for x in meta_lines if "=" in x), where,
                 "has a '# key = value' header line that is not valid (TOML syntax: text in quotes, "
                 "e.g. # root = \"hinged\")")
    if len(body) - 1 > LIMITS["stations"].high:  # refused before the rows are read
        raise InputError(f"{where}: radius: {len(body) - 1} station rows; a blade has at most "
                         f"{LIMITS['stations'].high:g} stations (mykl.checks.LIMITS['stations'])", field="radius",
                         value=len(body) - 1)
    rows = _csv_rows(body, where)
    if not rows:
        raise InputError(f"path: {where} has no station table (a header row of column names, then one row per "
                         "station)", field="path", value=where)
    header = [h.strip() for h in rows[0]]
    check_keys(where, header, STATION_KEYS, "column")
    for h in header:
        if header.count(h) > 1:
            raise InputError(f"{where}: column {h!r} appears {header.count(h)} times in the header; name each column "
                             "once", field=h, value=h)
    stations: dict[str, list[float]] = {h: [] for h in header}
    for lineno, row in enumerate(rows[1:], start=1):
        if len(row) != len(header):
            raise InputError(f"{where}: station row {lineno} has {len(row)} values, the header has {len(header)} "
                             f"columns ({', '.join(header)})", field=header[min(len(row), len(header) - 1)],
                             value=row)
        for h, cell in zip(header, row):
            try:
                stations[h].append(float(cell))
            except ValueError:
                raise InputError(f"{where}: {h}: station row {lineno}: {cell!r} is not a number", field=h,
                                 value=cell) from None
    return {"blade": meta, "stations": stations}


def _check_tables(data: dict[str, Any], where: str) -> None:
    """Only [blade] and [stations], each a table of known keys (names refused with a "did you mean")."""
    for key, value in data.items():
        if key not in TABLES:
            kind = "table" if isinstance(value, dict) else "top-level key"
            raise InputError(f"{where}: unknown {kind} {shown(key)}{did_you_mean(key, TABLES)} (a blade file has "
                             "the tables [blade] and [stations])", field=str(key), value=key)
    if "stations" not in data:
        raise InputError(f"{where}: stations: no [stations] table; a blade file needs [blade] and [stations] tables",
                         field="stations")
    for table, keys in (("blade", BLADE_KEYS), ("stations", STATION_KEYS)):
        value = data.get(table, {})
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            raise InputError(f"{where}: {table}: is an array of tables ([[{table}]]); write one [{table}] table "
                             + ("with one list per column" if table == "stations" else "of keys"),
                             field=table, value=value)
        if not isinstance(value, dict):
            raise InputError(f"{where}: {table}: expected a table [{table}], got {shown(value)}", field=table,
                             value=value)
        check_keys(f"{where}: [{table}]", value, keys)


def parse(text: str, fmt: str, where: str = "blade data") -> dict[str, Any]:
    """The ``{"blade": {...}, "stations": {...}}`` tables of a blade file's text (``fmt`` ".toml" or ".csv").

    The structure is checked (known tables and keys, no arrays of tables); values are checked when
    the blade is built (`blade_fields`, `mykl.Blade`).
    """
    if not isinstance(text, str):
        raise InputError(f"path: the contents of {where} are {type(text).__name__}, not text", field="path")
    fmt = _format(fmt, where)
    _check_size(len(text), where)
    text = text.removeprefix("\ufeff")
    data = _toml(text, where) if fmt == ".toml" else _parse_csv(text, where)
    _check_tables(data, where)
    return data


def _mass(st: dict[str, Any], meta: dict[str, Any], units: str, where: str) -> Any:
    """The station masses: the ``mass`` column, or the ``weight`` column divided by the gravity of the file's
    units. Only this conversion turns on the unit system (every other quantity is read as given, in a consistent
    system), so a file of weights must say its units: read in the wrong ones, an SI weight in N would become a
    mass 39 times too small in the ips default, and every frequency at rest 6.3 times too high, without notice."""
    if ("mass" in st) == ("weight" in st):
        raise InputError(f"{where}: mass: give exactly one of 'mass' or 'weight' for the stations", field="mass")
    if "weight" not in st:
        return st["mass"]
    weight = as_array("weight", st["weight"])
    if "units" not in meta:
        raise InputError(f"{where}: units: a file of station weights must say its units, since the weight-to-mass "
                         "conversion depends on them: add units = \"ips\" (lbf, g = 386.09 in/s^2) or units = \"si\" "
                         "(N, g = 9.80665 m/s^2) to the [blade] table (CSV: a '# units = ...' line), or give masses",
                         field="units")
    return weight / GRAVITY[units]


def _stiffness(st: dict[str, Any], meta: dict[str, Any], axis: str, where: str) -> Any:
    ei, i = f"ei_{axis}", f"i_{axis}"
    if ei in st and i in st:
        raise InputError(f"{where}: {ei}: give either '{ei}' or '{i}' (with a modulus), not both", field=ei)
    if i not in st:
        return st.get(ei)
    if "modulus" not in meta:
        raise InputError(f"{where}: modulus: '{i}' (area moments) need 'modulus' (E) in the [blade] table",
                         field="modulus")
    return as_array(i, st[i]) * check_range("modulus", meta["modulus"], "modulus", "a modulus")


def blade_fields(data: dict[str, Any], where: str = "blade data") -> dict[str, Any]:
    """The `mykl.Blade` arguments of a blade file's tables (weights and area moments turned into masses and EI)."""
    if not isinstance(data, dict):
        raise InputError(f"{where}: stations: expected the tables of a blade file (a dict holding a 'stations' "
                         f"table), got {type(data).__name__}",
                         field="stations", value=data)
    _check_tables(data, where)
    meta, st = data.get("blade", {}), data["stations"]
    units = check_units(meta.get("units", "ips"))
    if "order" in st:
        check_choice("order", st["order"], ORDERS)
    for key in ("notes",):
        if key in meta and not isinstance(meta[key], str):
            raise InputError(f"{where}: {key}: expected text, got {shown(meta[key])}", field=key, value=meta[key])
    if "radius" not in st:
        raise InputError(f"{where}: radius: the stations need a 'radius' column", field="radius")
    fields = {k: meta[k] for k in ("name", "source", "nominal_rpm", "hinge_offset", "pitch_link_stiffness",
                                   *HARDWARE_KEYS) if k in meta}
    fields.update({k: st[k] for k in SECTION_FIELDS if k in st})
    ei_flat = _stiffness(st, meta, "flat", where)
    if ei_flat is None:
        raise InputError(f"{where}: ei_flat: the stations need 'ei_flat' (or 'i_flat' with a modulus)",
                         field="ei_flat")
    return dict(fields, radius=st["radius"], mass=_mass(st, meta, units, where), ei_flat=ei_flat,
                ei_edge=_stiffness(st, meta, "edge", where), twist=st.get("twist"), units=units,
                root=meta.get("root", "hingeless"))


# ------------------------------------------------------------------ writing
def _escape(text: str) -> str:
    """A TOML basic string: quotes, backslashes, control and line-separator characters escaped."""
    out = []
    for ch in text:
        code = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif code < 0x20 or 0x7F <= code <= 0x9F or ch in "\u2028\u2029":
            out.append(f"\\u{code:04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _toml_value(v: Any) -> str:
    if isinstance(v, str):
        return _escape(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def blade_data(blade: Blade) -> dict[str, Any]:
    """Plain data (lists, floats, strings): the schema of the TOML file, root first."""
    meta: dict[str, Any] = {"name": blade.name, "units": blade.units, "root": blade.root, "source": blade.source}
    if blade.nominal_rpm is not None:
        meta["nominal_rpm"] = float(blade.nominal_rpm)
    if blade.hinge_offset is not None:
        meta["hinge_offset"] = float(blade.hinge_offset)
    if math.isfinite(blade.pitch_link_stiffness):
        meta["pitch_link_stiffness"] = float(blade.pitch_link_stiffness)
    for key in HARDWARE_KEYS:
        if getattr(blade, key) not in (None, 0.0):
            meta[key] = float(getattr(blade, key))
    keys = CSV_COLUMNS + tuple(k for k in SECTION_FIELDS if getattr(blade, k) is not None)
    stations = {k: [float(x) for x in getattr(blade, k)] for k in keys}
    return {"blade": meta, "stations": stations}


def _to_toml(data: dict[str, Any]) -> str:
    lines = ["# mykl blade file: stations root first; units and layout in mykl.blade"]
    for table, content in data.items():
        lines.append(f"\n[{table}]")
        lines += [f"{key} = {_toml_value(value)}" for key, value in content.items()]
    return "\n".join(lines) + "\n"


def _to_csv(data: dict[str, Any]) -> str:
    out = io.StringIO()
    for key, value in data["blade"].items():
        out.write(f"# {key} = {_toml_value(value)}\n")
    writer = csv.writer(out, lineterminator="\n")
    columns = tuple(data["stations"])
    writer.writerow(columns)
    for row in zip(*(data["stations"][c] for c in columns)):
        writer.writerow([repr(x) for x in row])
    return out.getvalue()


def dumps(blade: Blade, fmt: str) -> str:
    """The text of ``blade`` as a TOML file or a CSV station table (``fmt`` ".toml" or ".csv")."""
    fmt = str(fmt).lower() if str(fmt).startswith(".") else "." + str(fmt).lower()
    if fmt not in FORMATS:
        raise InputError(f"fmt: unknown blade file format {fmt!r}; use .toml or .csv", field="fmt", value=fmt)
    return (_to_toml if fmt == ".toml" else _to_csv)(blade_data(blade))


def write_atomic(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder, then rename it into place.

    A failed write (a full disk, an interrupted program) leaves any existing file at ``path`` intact.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode("utf-8") if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def writable(path: Any) -> Path:
    """``path`` as a Path to a file that can be written: a str or path-like naming a file (not a folder) in
    an existing folder, else an InputError naming ``path``."""
    if not isinstance(path, (str, os.PathLike)) or not str(path):
        raise InputError(f"path: {shown(path)} is not a file path", field="path", value=path)
    path = Path(path)
    if not path.parent.is_dir() or path.is_dir():
        raise InputError(f"path: cannot write {str(path)!r}: " + ("it is a folder" if path.is_dir() else
                         f"the folder {str(path.parent)!r} does not exist"), field="path", value=str(path))
    return path


def save_text(path: Any, text: str) -> Path:
    """Write a result's export (CSV, JSON) to ``path`` atomically (`writable`, `write_atomic`); an existing
    file there is replaced."""
    return write_atomic(writable(path), text)


def save(blade: Blade, path: str | os.PathLike) -> Path:
    """Write ``blade`` to ``path`` (TOML for ``.toml``, a CSV station table for ``.csv``), atomically."""
    if isinstance(path, (str, os.PathLike)) and Path(path).suffix.lower() not in FORMATS:
        raise InputError(f"path: cannot tell the format of {Path(path).name!r}; use a .toml or .csv file name",
                         field="path", value=str(path))
    path = writable(path)
    return write_atomic(path, dumps(blade, path.suffix))


# ------------------------------------------------------- blades from files
def loads(text: str, fmt: str, where: str = "blade data") -> Blade:
    """A blade from the text of a TOML file or CSV station table (``fmt`` ".toml" or ".csv"); see `load`."""
    from .blade import Blade

    return Blade.from_dict(parse(text, fmt, where), where)


def load(path: str | os.PathLike) -> Blade:
    """Read a blade from a TOML file or a CSV station table (the format is in the module docstring)."""
    text = read_text(path)
    path = Path(path)
    return loads(text, path.suffix or "?", path.name)


def bundled_text(*parts: str) -> str:
    """The text of a file shipped in ``mykl/data`` (``parts``: its path inside it), UTF-8."""
    return resources.files("mykl").joinpath("data", *parts).read_text(encoding="utf-8")


def bundled(name: str) -> Blade:
    """A blade shipped with mykl: ``"h3"`` (articulated H-3/S-61) or ``"h3r"`` (hingeless H-3R)."""
    if not isinstance(name, str) or name not in BUNDLED:
        raise InputError(f"name: no bundled blade {shown(name)}; choose one of {', '.join(BUNDLED)}"
                         + did_you_mean(name, BUNDLED), field="name", value=name)
    return loads(bundled_text(BUNDLED[name]), ".toml", BUNDLED[name])


def h3() -> Blade:
    """The articulated H-3 (S-61) blade of the thesis (Table B-1 of TRECOM TR 64-15), 203 RPM nominal."""
    return bundled("h3")


def h3r() -> Blade:
    """The hingeless H-3R variant of the thesis (Appendix A programs C and D), 203 RPM nominal."""
    return bundled("h3r")


def resolve(spec: str | os.PathLike | Blade) -> Blade:
    """A blade from a bundled name ('h3', 'h3r'), a .toml/.csv path, or a Blade (returned as it is)."""
    from .blade import Blade

    if isinstance(spec, Blade):
        return spec
    if isinstance(spec, str) and spec in BUNDLED:
        return bundled(spec)
    if isinstance(spec, str) and not Path(spec).suffix and not Path(spec).exists():
        raise InputError(f"blade: {spec!r} is neither a bundled blade ({', '.join(BUNDLED)}) nor a .toml/.csv "
                         "blade file" + did_you_mean(spec, BUNDLED), field="blade", value=spec)
    if not isinstance(spec, (str, os.PathLike)):
        hint = "; mykl.Blade.from_dict(...) builds a Blade from the tables of a file" if isinstance(spec, dict) else ""
        raise InputError(f"blade: {shown(spec)[:60]} is not a blade; give a mykl.Blade, a bundled name "
                         f"({', '.join(BUNDLED)}) or a .toml/.csv path{hint}", field="blade", value=spec)
    return load(spec)
