"""Results whose mode shapes are named station arrays (torsion, flap-lag-torsion): export and plots."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from .checks import check_choice, check_mode_numbers
from .files import save_text
from .plotting import NORMALISED_TO as _PER
from .plotting import axes_of, shape_axis_label
from .results import ModalResult
from .units import column_slug, label, quantity_label


@dataclass(frozen=True, eq=False, repr=False)
class StationShapesResult(ModalResult):
    """A `ModalResult` whose ``shapes`` hold (modes, stations) arrays named in ``QUANTITIES``.

    The table, the frequencies (``hz``, ``cpm``, ``per_rev``) and ``repr`` are `ModalResult`'s;
    subclasses define ``character`` and the normalisation they state in ``NORMALISATION``; ``PER``
    names the tip references a mode can be scaled to ("length": unit tip deflection, "rad": unit tip
    twist; with both, a mode whose `character` is "torsion" is scaled to its tip twist).
    """

    QUANTITIES: ClassVar[tuple[str, ...]] = ()
    NORMALISATION: ClassVar[str] = ""
    TITLE: ClassVar[str] = "modes"
    PER: ClassVar[tuple[str, ...]] = ("rad",)

    def _per_mode(self) -> list[str]:
        """Each mode's tip reference: "rad" (unit tip twist) or "length" (unit tip deflection)."""
        if len(self.PER) == 1:
            return [self.PER[0]] * self.n_modes
        return ["rad" if c == "torsion" else "length" for c in self.character]

    def _units(self) -> dict[str, Any]:
        """Each quantity's unit per its normalisation (a dict by normalisation when there are two)."""
        u = self.blade.units
        if len(self.PER) == 1:
            return {q: quantity_label(u, q, self.PER[0]) for q in self.QUANTITIES}
        return {q: {_PER[p]: quantity_label(u, q, p) for p in self.PER} for q in self.QUANTITIES}

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready): settings, frequencies, characters and shapes root first."""
        sh = self.shapes
        return {
            "blade": self.blade.name, "units": self.blade.units, "rpm": self.rpm, "axis": self.axis,
            "pitch_deg": self.pitch, "omega_rad_s": self.omega.tolist(), "hz": self.hz.tolist(),
            "cpm": self.cpm.tolist(), "character": self.character,
            "shapes": {"radius": sh.radius.tolist(), "radius_unit": label(self.blade.units, "length"),
                       "normalisation": self.NORMALISATION, "units": self._units(),
                       "normalised_to": [_PER[p] for p in self._per_mode()],
                       **{q: getattr(sh, q).tolist() for q in self.QUANTITIES}},
        }

    def to_csv(self, path: str | Path | None = None) -> str:
        """Mode shapes as a long table: mode, frequency (cpm), radius, then each quantity.

        Column names end with their unit (``radius_in``; ``torque_lbf_in_per_rad`` per unit tip
        twist). A result whose modes have two normalisations (flap-lag-torsion) names each quantity
        in its own unit (``flap_in``, ``twist_rad``) and adds ``normalised_to``: each mode's
        "unit tip deflection" (a tip deflection of one length unit) or "unit tip twist" (one rad).
        """
        sh = self.shapes
        u = self.blade.units
        single = len(self.PER) == 1
        names = [f"{q}_{column_slug(quantity_label(u, q, self.PER[0] if single else None))}" for q in self.QUANTITIES]
        rows = [",".join(["mode", "cpm", f"radius_{column_slug(label(u, 'length'))}"] + names
                         + ([] if single else ["normalised_to"]))]
        per = [[] if single else [_PER[p]] for p in self._per_mode()]
        for k in range(self.n_modes):
            for i, r in enumerate(sh.radius.tolist()):
                values = [repr(float(getattr(sh, q)[k, i])) for q in self.QUANTITIES]
                rows.append(",".join([str(k + 1), repr(float(self.cpm[k])), repr(r)] + values + per[k]))
        text = "\n".join(rows) + "\n"
        if path is not None:
            save_text(path, text)
        return text

    def plot(self, ax: Any = None, modes: Any = None, quantity: str | None = None) -> Any:
        """One shape quantity (default the first of ``QUANTITIES``) against radius; returns the axes."""

        quantity = check_choice("quantity", self.QUANTITIES[0] if quantity is None else quantity, self.QUANTITIES)
        modes = check_mode_numbers("modes", modes, self.n_modes)  # 1-based, every mode when None
        ax = axes_of(ax)
        values = getattr(self.shapes, quantity)
        for k in (m - 1 for m in modes):
            ax.plot(self.shapes.radius, values[k], marker=".",
                    label=f"mode {k + 1} ({self.character[k]}): {self.hz[k]:.4g} Hz")
        ax.set_xlabel(f"radius ({label(self.blade.units, 'length')})")
        ax.set_ylabel(shape_axis_label(quantity, self.blade.units, quantity, self.PER))
        ax.set_title(f"{self.TITLE}, {self.rpm:g} RPM")
        ax.legend()
        return ax
