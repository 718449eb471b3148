"""Results whose mode shapes are named station arrays (torsion, flap-lag-torsion): export and plots."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from .checks import check_choice, check_mode_numbers
from .files import save_text
from .plotting import axes_of
from .results import ModalResult
from .units import label


@dataclass(frozen=True, eq=False, repr=False)
class StationShapesResult(ModalResult):
    """A `ModalResult` whose ``shapes`` hold (modes, stations) arrays named in ``QUANTITIES``.

    The table, the frequencies (``hz``, ``cpm``, ``per_rev``) and ``repr`` are `ModalResult`'s;
    subclasses define ``character`` and the normalisation they state in ``NORMALISATION``.
    """

    QUANTITIES: ClassVar[tuple[str, ...]] = ()
    NORMALISATION: ClassVar[str] = ""
    TITLE: ClassVar[str] = "modes"

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready): settings, frequencies, characters and shapes root first."""
        sh = self.shapes
        return {
            "blade": self.blade.name, "units": self.blade.units, "rpm": self.rpm, "axis": self.axis,
            "pitch_deg": self.pitch, "omega_rad_s": self.omega.tolist(), "hz": self.hz.tolist(),
            "cpm": self.cpm.tolist(), "character": self.character,
            "shapes": {"radius": sh.radius.tolist(), "radius_unit": label(self.blade.units, "length"),
                       "normalisation": self.NORMALISATION,
                       **{q: getattr(sh, q).tolist() for q in self.QUANTITIES}},
        }

    def to_csv(self, path: str | Path | None = None) -> str:
        """Mode shapes as a long table: mode, frequency (cpm), radius, then each quantity."""
        sh = self.shapes
        rows = [",".join(("mode", "cpm", "radius") + self.QUANTITIES)]
        for k in range(self.n_modes):
            for i, r in enumerate(sh.radius.tolist()):
                values = [repr(float(getattr(sh, q)[k, i])) for q in self.QUANTITIES]
                rows.append(",".join([str(k + 1), repr(float(self.cpm[k])), repr(r)] + values))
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
        ax.set_ylabel(f"{quantity} ({self.NORMALISATION})")
        ax.set_title(f"{self.TITLE}, {self.rpm:g} RPM")
        ax.legend()
        return ax
