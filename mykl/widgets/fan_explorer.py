"""Interactive fan-diagram explorer for the workbook (a `mykl.widgets.base.Explorer`).

`FanExplorer` owns an RPM-range slider, an axis choice, a mode count and an operating-speed
slider. Changing a control calls `update`, which asks `mykl.fan` for the curves, redraws the fan
diagram with `mykl.fans.plot_fan` and refreshes:

* ``.result``: the `FanResult` for the current settings;
* ``.placement``: the `FanResult.margins` table at the operating speed (a `Table`);
* ``.text``: the numbers shown under the figure, as a plain string;
* ``.figure`` / ``.ax``: the matplotlib figure and its axes.

No physics lives here. Tests set e.g. ``explorer.rpm_range.value = (0, 300)`` without a
kernel and compare ``explorer.result`` with a direct `mykl.fan` call.
"""

from __future__ import annotations

from typing import Any

import ipywidgets as W
import numpy as np

from ..blade import Blade, resolve
from ..checks import check_count, check_modes, check_range, check_rpm
from ..fans import fan, fan_axes, plot_fan
from ..fans.sweep import families
from ..options import DEFAULT_MODES
from .base import Explorer

__all__ = ["FanExplorer"]


class FanExplorer(Explorer):
    """Fan diagram of one blade with an RPM-range slider.

    Parameters
    ----------
    blade : Blade or str
        A `Blade` or a bundled name.
    axis : str
        See `mykl.fan` (the choice offers "torsion" and "all" only for blades with torsion properties).
    modes : int
        Modes per family (default `mykl.options.DEFAULT_MODES`, 5).
    speeds : int
        Number of swept speeds.
    rpm_max : float, optional
        Slider end, RPM (default 2 x nominal).
    operating_rpm : float, optional
        RPM (default the blade's nominal).
    margin : float
        Placement margin, percent.
    per_rev : int
        n/rev lines drawn.
    """

    def __init__(self, blade: Blade | str, axis: str = "both", modes: int = DEFAULT_MODES, speeds: int = 31,
                 rpm_max: float | None = None, operating_rpm: float | None = None, margin: float = 10.0,
                 per_rev: int = 8):
        self.blade = resolve(blade)
        nominal = self.blade.nominal_rpm if self.blade.nominal_rpm else 300.0
        op = nominal if operating_rpm is None else check_rpm(operating_rpm, "operating_rpm")
        top = 2.0 * max(nominal, op) if rpm_max is None else check_rpm(rpm_max, "rpm_max")
        modes = check_modes(modes)
        families(axis, self.blade)  # an InputError naming axis (torsion and all need torsion properties)
        self.speeds = check_count("speeds", speeds, what="a number of rotor speeds")
        self.margin = check_range("margin", margin, "margin", "a margin in percent")
        self.per_rev = check_count("per_rev", per_rev, what="a number of n/rev lines")
        self.rpm_range = W.FloatRangeSlider(value=(0.0, min(top, 1.2 * op)), min=0.0, max=top, step=top / 200,
                                            description="RPM range", readout_format=".0f")
        self.axis = W.Dropdown(options=list(fan_axes(self.blade)), value=axis, description="axis")
        self.modes = W.IntSlider(value=modes, min=1, max=max(8, int(modes)), description="modes")
        self.operating = W.FloatSlider(value=op, min=0.0, max=top, step=top / 200, description="operating",
                                       readout_format=".0f")
        self.placement: Any = None
        super().__init__([[self.rpm_range, self.axis], [self.modes, self.operating]], ncols=1, figsize=(8.5, 5.5))
        self.ax = self.axes[0]
        self.update()

    def update(self, change: Any = None) -> None:
        """Recompute the fan for the current controls and redraw."""
        lo, hi = (float(v) for v in self.rpm_range.value)
        if hi <= lo:
            hi = lo + max(self.rpm_range.step, 1.0)
        rpm = np.linspace(lo, hi, self.speeds)
        self.result = fan(self.blade, rpm=rpm, axis=self.axis.value, modes=int(self.modes.value),
                          operating_rpm=float(self.operating.value), progress=False)
        self.ax.clear()
        plot_fan(self.result, ax=self.ax, per_rev=self.per_rev)
        text = str(self.result.southwell())
        if self.operating.value > 0:
            self.placement = self.result.margins(float(self.operating.value), margin=self.margin)
            text = str(self.placement) + "\n\n" + text
        else:
            self.placement = None
        self._show(text)
