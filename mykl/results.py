"""Result objects: natural frequencies and mode shapes, with units, export and plotting."""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .checks import rad_s_to_cpm, rpm_to_rad_s
from .files import save_text
from .tables import Table
from .units import column_slug, label, quantity_label

if TYPE_CHECKING:  # pragma: no cover
    from .blade import Blade

#: the station quantities of a bending mode shape (`ModeShapes`), and of a forced response along the span
SHAPE_QUANTITIES = ("deflection", "slope", "moment", "shear")


def _freeze(obj: Any, name: str) -> None:
    """Make the array attribute ``name`` of a frozen result a read-only C-contiguous copy (nothing the
    caller holds can change it)."""
    value = getattr(obj, name)
    arr = value.copy(order="C") if type(value) is np.ndarray else np.array(value, copy=True, order="C")
    arr.setflags(write=False)
    object.__setattr__(obj, name, arr)


@dataclass(frozen=True, eq=False)
class ModeShapes:
    """Mode shapes at every station (root first), each mode scaled to unit tip deflection.

    ``deflection``, ``slope``, ``moment``, ``shear`` have shape (modes, stations) for an
    uncoupled analysis and (modes, stations, 2) for the coupled one, the last axis being
    (flatwise Z, edgewise X); a coupled mode is scaled so that its larger tip component is 1.
    Per unit tip deflection: deflection is dimensionless, slope in rad/length, moment in
    force*length/length, shear in force/length, in the blade's unit system ``units``
    (``mykl.units.quantity_label(units, name, "length")`` gives each label, e.g. "rad/in").
    """

    radius: np.ndarray
    deflection: np.ndarray
    slope: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    units: str
    coupled: bool = False

    def __post_init__(self) -> None:
        for name in ("radius", "deflection", "slope", "moment", "shear"):
            _freeze(self, name)

    def __repr__(self) -> str:
        kind = "coupled " if self.coupled else ""
        return f"ModeShapes({self.deflection.shape[0]} {kind}modes at {self.radius.size} stations, {self.units})"


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Natural frequencies and mode shapes of one blade at one rotor speed.

    ``omega`` in rad/s; `hz`, `cpm` (cycles per minute, the thesis's unit), `per_rev`
    (omega / Omega; NaN when the rotor is at rest). ``centrifugal_force`` is the tension at
    the root station (thesis Eq. 24), in lbf ("ips") or N ("si"). ``search`` says how the
    transfer-matrix roots were found: "full" (count-then-bracket search), "warm" (a warm start
    from ``near=`` guesses, confirmed by the count) or "fallback" (the guesses were not
    confirmed, so the full search ran); with ``method="eigen"`` it is "eigen" (the assembled
    eigenproblem, `mykl.eigen`) or "transfer" (a root below that problem's rounding level, so
    the transfer-matrix search answered).
    """

    blade: Blade
    rpm: float
    axis: str
    convention: str
    omega: np.ndarray
    centrifugal_force: float
    shapes: ModeShapes
    pitch: float = 0.0
    search: str = "full"

    def __post_init__(self) -> None:
        _freeze(self, "omega")

    @property
    def n_modes(self) -> int:
        return int(self.omega.size)

    @property
    def hz(self) -> np.ndarray:
        return self.omega / (2 * math.pi)

    @property
    def cpm(self) -> np.ndarray:
        return rad_s_to_cpm(self.omega)

    @property
    def per_rev(self) -> np.ndarray:
        if self.rpm == 0:
            return np.full(self.omega.shape, np.nan)
        return self.omega / rpm_to_rad_s(self.rpm)

    @property
    def flap_fraction(self) -> np.ndarray:
        """Share of each mode's kinetic energy in out-of-plane (flatwise) motion, 0..1.

        Kinetic energy at the station masses, ``sum m Z^2`` against ``sum m X^2`` (all of the
        blade's station masses, the tip's included). 1 for a flatwise analysis, 0 for edgewise.
        """
        if not self.shapes.coupled:
            return np.full(self.n_modes, 1.0 if self.axis == "flatwise" else 0.0)
        m = self.blade.mass
        d = self.shapes.deflection
        ez = np.sum(m * d[..., 0] ** 2, axis=1)
        ex = np.sum(m * d[..., 1] ** 2, axis=1)
        return ez / (ez + ex)

    @property
    def torsion_fraction(self) -> np.ndarray:
        """Share of each mode's kinetic energy in torsion, 0 to 1.

        0 for a bending analysis, which has no twist degree of freedom (the flap-lag-torsion and
        torsion results give theirs).
        """
        return np.zeros(self.n_modes)

    @property
    def character(self) -> list[str]:
        """Dominant character of each mode: "flap" or "lag" (by `flap_fraction`)."""
        return ["flap" if f >= 0.5 else "lag" for f in self.flap_fraction]

    @property
    def force_unit(self) -> str:
        return label(self.blade.units, "force")

    def table(self) -> Table:
        """The frequencies as a `mykl.tables.Table`: each mode in rad/s, cpm, Hz and per rev.

        Its title gives the blade, the analysis and the centrifugal force at the root (thesis
        Eq. 24); ``print(result.table())`` shows it as text, `Table.to_csv` and
        `Table.to_markdown` write it. Coupled analyses add each mode's character and flap share.
        """
        title = (f"{self.blade.name or 'blade'}: {self.axis}, {self.blade.root} root, {self.rpm:g} RPM, "
                 f"{self.convention} convention" + (f", pitch {self.pitch:g} deg" if self.pitch else "")
                 + f"\ncentrifugal force at the root: {self.centrifugal_force:.2f} {self.force_unit}")
        cols = ["mode", "omega (rad/s)", "cpm", "Hz", "per rev"]
        rows = [{"mode": k + 1, "omega (rad/s)": float(self.omega[k]), "cpm": float(self.cpm[k]),
                 "Hz": float(self.hz[k]), "per rev": float(self.per_rev[k])} for k in range(self.n_modes)]
        if self.shapes.coupled:
            cols += ["character", "flap %"]
            for k, row in enumerate(rows):
                row.update({"character": self.character[k], "flap %": 100 * float(self.flap_fraction[k])})
        return Table(tuple(cols), rows, title=title,
                     formats={"omega (rad/s)": ".6f", "cpm": ".6f", "Hz": ".6f", "per rev": ".5f", "flap %": ".2f"})

    def __repr__(self) -> str:
        cpm = ", ".join(f"{v:.1f}" for v in self.cpm[:6]) + (", ..." if self.n_modes > 6 else "")
        return (f"{type(self).__name__}({self.blade.name or 'blade'}, {self.axis}, {self.rpm:g} RPM, "
                f"{self.convention}: {self.n_modes} mode{'s' if self.n_modes != 1 else ''} at {cpm} cpm)")

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready): settings, frequencies in every unit, shapes root first."""
        sh = self.shapes
        return {
            "blade": self.blade.name, "units": self.blade.units, "rpm": self.rpm, "axis": self.axis,
            "root": self.blade.root, "convention": self.convention, "pitch_deg": self.pitch,
            "centrifugal_force": self.centrifugal_force, "centrifugal_force_unit": self.force_unit,
            "omega_rad_s": self.omega.tolist(), "character": self.character,
            "flap_fraction": self.flap_fraction.tolist(), "hz": self.hz.tolist(), "cpm": self.cpm.tolist(),
            "per_rev": [None if math.isnan(v) else v for v in self.per_rev.tolist()],
            "shapes": {"radius": sh.radius.tolist(), "radius_unit": label(self.blade.units, "length"),
                       "normalisation": "unit tip deflection" + (" (the larger of its flatwise and edgewise "
                                                                  "components)" if sh.coupled else ""),
                       "units": {q: quantity_label(self.blade.units, q, "length") for q in SHAPE_QUANTITIES},
                       "components": ["flatwise", "edgewise"] if sh.coupled else [self.axis],
                       **{q: getattr(sh, q).tolist() for q in SHAPE_QUANTITIES}},
        }

    def to_json(self, path: str | Path | None = None) -> str:
        text = json.dumps(self.to_dict(), indent=2)
        if path is not None:
            save_text(path, text + "\n")
        return text

    def to_csv(self, path: str | Path | None = None) -> str:
        """Mode shapes as a long table: mode, frequency (cpm), radius, deflection, slope, moment, shear.

        Each column name ends with its unit: ``radius_in``, and the shape quantities per unit tip
        deflection (``slope_rad_per_in``, ``moment_lbf_in_per_in``, ...; ``_m``, ``_per_m`` for SI);
        a coupled analysis has a flatwise and an edgewise column of each (``slope_flat_rad_per_in``).
        """
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        u = self.blade.units
        comps = ["_flat", "_edge"] if self.shapes.coupled else [""]
        qs = SHAPE_QUANTITIES
        w.writerow(["mode", "cpm", f"radius_{column_slug(label(u, 'length'))}"]
                   + [f"{q}{c}_{column_slug(quantity_label(u, q, 'length'))}" for q in qs for c in comps])
        sh = self.shapes
        for k in range(self.n_modes):
            for i, r in enumerate(sh.radius):
                vals = []
                for q in qs:
                    a = getattr(sh, q)[k, i]
                    vals += [repr(float(v)) for v in np.atleast_1d(a)]
                w.writerow([k + 1, repr(float(self.cpm[k])), repr(float(r))] + vals)
        text = out.getvalue()
        if path is not None:
            save_text(path, text)
        return text

    def sensitivity(self, name: str) -> np.ndarray:
        """d omega / d(parameter) of every mode: "mass", "ei" ("ei_flat", "ei_edge"), "gj", the section inertias,
        "pitch_link_stiffness", "hinge_offset", "rpm".

        From the mode shapes (no re-solve); see `mykl.sensitivity.sensitivity` for units and shapes.
        """
        from .sensitivity import sensitivity

        return sensitivity(self, name)

    def plot(self, ax=None, modes=None, quantity: str = "deflection"):
        """Mode-shape plot (matplotlib); returns the axes. See `mykl.plotting.plot_modes`."""
        from .plotting import plot_modes

        return plot_modes(self, ax=ax, modes=modes, quantity=quantity)
