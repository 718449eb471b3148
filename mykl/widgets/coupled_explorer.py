"""Jupyter widget for the coupled flatwise-edgewise analysis: twist and collective pitch sliders.

`CoupledExplorer` (a `mykl.widgets.base.Explorer`) re-solves a blade with
``mykl.solve(..., axis="coupled", pitch=...)`` whenever a slider moves and shows the frequencies
(cpm, per rev), each mode's character (flap/lag by kinetic energy, `ModalResult.flap_fraction`)
next to the uncoupled flatwise/edgewise frequencies, and a plot of the coupled mode shapes. It
computes no physics itself.

    >>> from mykl.coupled_widgets import CoupledExplorer
    >>> CoupledExplorer(mykl.h3())          # in a notebook (``.show()`` returns the same box)
"""

from __future__ import annotations

from typing import Any

import ipywidgets as W
import numpy as np

from ..blade import Blade, resolve
from ..checks import check_angle, check_modes, check_rpm
from ..options import DEFAULT_MODES
from ..results import ModalResult
from ..solver import solve
from .base import Explorer

__all__ = ["CoupledExplorer", "comparison_table", "twisted"]


def twisted(blade: Blade, twist_tip: float) -> Blade:
    """``blade`` with a linear twist from 0 at the root station to ``twist_tip`` (degrees) at the tip."""
    r = blade.radius
    return blade.replace(twist=twist_tip * (r - r[0]) / (r[-1] - r[0]))


def comparison_table(coupled: ModalResult, flat: ModalResult, edge: ModalResult) -> str:
    """Text table: each coupled mode (cpm, per rev, character, flap share) beside the nearest uncoupled mode."""
    lines = [f"{'mode':>4}  {'coupled cpm':>12}  {'per rev':>8}  {'character':>9}  {'flap %':>7}  "
             f"{'uncoupled cpm':>14}  {'shift %':>8}"]
    for k in range(coupled.n_modes):
        fam = flat if coupled.character[k] == "flap" else edge
        ref = fam.cpm[int(np.argmin(np.abs(fam.cpm - coupled.cpm[k])))]
        shift = 100 * (coupled.cpm[k] / ref - 1) if ref > 0 else 0.0
        lines.append(f"{k + 1:>4}  {coupled.cpm[k]:>12.3f}  {coupled.per_rev[k]:>8.4f}  {coupled.character[k]:>9}  "
                     f"{100 * coupled.flap_fraction[k]:>7.2f}  {ref:>14.3f}  {shift:>+8.3f}")
    return "\n".join(lines)


class CoupledExplorer(Explorer):
    """Sliders for tip twist (deg, linear from the root), collective pitch (deg) and rotor speed (RPM).

    Parameters
    ----------
    blade : Blade or str
        A `Blade` or a bundled name.
    modes : int
        Coupled modes shown (default `mykl.options.DEFAULT_MODES`, 5; the uncoupled analyses use
        as many modes of each family, which covers every coupled mode's counterpart).
    twist, pitch : float
        Initial tip twist and collective pitch, degrees.
    rpm : float, optional
        Initial rotor speed, RPM (default the blade's nominal).
    """

    def __init__(self, blade: Blade | str = "h3", modes: int = DEFAULT_MODES, twist: float = -8.0, pitch: float = 8.0,
                 rpm: float | None = None):
        self.blade = resolve(blade)
        self.modes = check_modes(modes)
        rpm = float(self.blade.nominal_rpm or 0.0) if rpm is None else check_rpm(rpm)
        twist, pitch = check_angle("twist", twist), check_angle("pitch", pitch, "pitch")
        self.twist = W.FloatSlider(value=twist, min=-30.0, max=30.0, step=0.5, description="twist (deg)")
        self.pitch = W.FloatSlider(value=pitch, min=-10.0, max=40.0, step=0.5, description="pitch (deg)")
        self.rpm = W.FloatSlider(value=rpm, min=0.0, max=max(2.0 * rpm, 100.0), step=1.0, description="RPM")
        super().__init__([self.twist, self.pitch, self.rpm], ncols=1, figsize=(8.0, 4.5))
        self.update()

    def compute(self) -> tuple[ModalResult, ModalResult, ModalResult]:
        """(coupled, flatwise, edgewise) results at the current slider values."""
        b = twisted(self.blade, self.twist.value)
        rpm = self.rpm.value
        coupled = solve(b, rpm, "coupled", self.modes, pitch=self.pitch.value)
        flat = solve(b, rpm, "flatwise", self.modes)
        edge = solve(b, rpm, "edgewise", self.modes)
        return coupled, flat, edge

    def update(self, change: Any = None) -> None:
        """Re-solve at the current sliders and redraw."""
        coupled, flat, edge = self.compute()
        self.result = coupled
        ax = self.axes[0]
        ax.clear()
        coupled.plot(ax=ax)
        ax.set_title("coupled modes: flatwise Z (solid), edgewise X (dashed)")
        self._show(f"{self.blade.name}: tip twist {self.twist.value:g} deg, pitch {self.pitch.value:g} deg, "
                   f"{self.rpm.value:g} RPM\n" + comparison_table(coupled, flat, edge))
