"""Explorers of notebooks 14-16: forced response, hub loads, ground resonance (no physics here).

Each follows the `mykl.widgets.base.Explorer` idiom: controls, one persistent figure shown as PNG,
a text panel; every number comes from `mykl.respond`, `mykl.response.sweep`, `mykl.hub_loads` or
`mykl.coleman`.
"""

from __future__ import annotations

from typing import Any

import ipywidgets as W
import numpy as np

from .. import airloads
from ..blade import Blade, resolve
from ..checks import rpm_to_rad_s
from ..coleman import coleman_of, lag_frequencies, sweep
from ..hub import RootLoads, hub_loads
from ..options import DEFAULT_MODES
from ..response import respond
from ..response import sweep as response_sweep
from ..solver import solve
from ..units import convert, label
from .base import Explorer, decorate

LOADS = ("uniform", "linear (zero at the root)", "tip force")


def station_loads(blade: Blade, shape: str, total: float | None = None) -> np.ndarray:
    """Station forces of a named load shape with the given total (the blade's force unit; default 100 lbf
    in the blade's units, so that an ips and an SI blade see the same load)."""
    total = convert(100.0, "force", "ips", blade.units) if total is None else total
    if shape == "uniform":
        f = airloads.uniform(blade, 1.0)
    elif shape.startswith("linear"):
        f = airloads.linear(blade, 0.0, 1.0)
    else:
        f = np.zeros(blade.n_stations)
        f[-1] = 1.0
    return total * f / f.sum()


class ResponseExplorer(Explorer):
    """Tip response against excitation frequency (left) and the response along the span (right).

    Controls ``harmonic`` (n/rev), ``damping`` (loss factor g), ``shape`` (the load), ``axis`` and, for the
    coupled axis, ``pitch`` (degrees; the load then acts out of the plane only, and the lag it makes is the
    coupling). ``result`` is the `mykl.respond` result at the chosen harmonic; ``curve`` the
    `mykl.response.sweep`.
    """

    def __init__(self, blade: Blade | str, rpm: float | None = None, harmonic: float = 3.0, damping: float = 0.02,
                 pitch: float = 8.0):
        self.blade = resolve(blade)
        self.rpm = float(self.blade.nominal_rpm if rpm is None else rpm)
        self.harmonic = W.FloatSlider(value=harmonic, min=0.0, max=10.0, step=0.05, description="n/rev")
        self.damping = W.FloatLogSlider(value=damping, base=10, min=-3, max=-0.5, step=0.1, description="g")
        self.shape = W.Dropdown(options=LOADS, value="uniform", description="load")
        axes = ["flatwise", "edgewise"] + ([] if self.blade.has_torsion else ["coupled"])  # respond: flap-lag only
        self.axis = W.ToggleButtons(options=axes, value="flatwise", description="axis")
        self.pitch = W.FloatSlider(value=pitch, min=0.0, max=20.0, step=0.5, description="pitch (deg)")
        super().__init__([[self.harmonic, self.damping], [self.shape, self.axis], [self.pitch]])
        self.update()

    def update(self, change: Any = None) -> None:
        axis, g = str(self.axis.value), float(self.damping.value)
        coupled = axis == "coupled"
        self.pitch.disabled = not coupled
        load = station_loads(self.blade, str(self.shape.value))
        extra: dict[str, Any] = {}
        if coupled:  # the load out of the plane of rotation only: [F_Z, F_X] per station
            load = np.stack([load, np.zeros_like(load)], axis=1)
            extra = {"pitch": float(self.pitch.value)}
        n = np.linspace(0.05, 10.0, 200)
        self.curve = response_sweep(self.blade, self.rpm, load, harmonics=n, axis=axis, damping=g, **extra)
        self.result = respond(self.blade, self.rpm, load, harmonic=float(self.harmonic.value), axis=axis, damping=g,
                              **extra)
        modes = solve(self.blade, self.rpm, axis, modes=DEFAULT_MODES, **extra)
        a, b = self.axes
        a.clear()
        tip = np.abs(self.curve.tip).reshape(n.size, -1)
        for k, name in enumerate(("|tip flap Z|", "|tip lag X|") if coupled else ("|tip deflection|",)):
            a.semilogy(n, tip[:, k], label=name)
        for k, p in enumerate(modes.per_rev):
            a.axvline(p, color="C1", ls=":", lw=1, label="natural frequencies" if k == 0 else None)
        a.axvline(float(self.harmonic.value), color="k", lw=1, label="this n/rev")
        where = f", pitch {extra['pitch']:g} deg" if coupled else ""
        decorate(a, "excitation (per rev)", f"tip amplitude ({label(self.blade.units, 'length')})",
                 f"{axis} tip response, g = {g:.3g}{where}", legend="x-small")
        b.clear()
        span = np.abs(self.result.deflection).reshape(self.blade.n_stations, -1)
        for k, name in enumerate(("flap Z", "lag X") if coupled else ("deflection",)):
            b.plot(self.blade.radius, span[:, k], marker=".", label=name)
        length = label(self.blade.units, "length")
        decorate(b, f"radius ({length})", f"|deflection| ({length})", f"response at {float(self.harmonic.value):g}/rev",
                 legend="x-small" if coupled else None)
        self._show(repr(self.result))


class HubLoadsExplorer(Explorer):
    """Root loads of one blade by harmonic (left) and what reaches the hub of N_b blades (right).

    Blade-element loads (`mykl.airloads.blade_element`, a teaching model) at ``advance_ratio`` with
    cyclic ``theta1s``; the blade's response at harmonics 0..``top`` (`mykl.respond`); the hub
    loads of ``blades`` blades (`mykl.hub_loads`). ``result`` is the `mykl.hub.HubLoads`.
    """

    def __init__(self, blade: Blade | str, rpm: float | None = None, chord: float | None = None, top: int = 11):
        self.blade = resolve(blade)
        self.rpm = float(self.blade.nominal_rpm if rpm is None else rpm)
        # default: the H-3's 18.25 in chord, in the blade's unit system
        self.chord = convert(18.25, "length", "ips", self.blade.units) if chord is None else chord
        self.top = int(top)
        self.blades = W.IntSlider(value=5, min=2, max=7, description="blades")
        self.mu = W.FloatSlider(value=0.25, min=0.0, max=0.4, step=0.01, description="mu")
        self.theta1s = W.FloatSlider(value=-4.0, min=-8.0, max=0.0, step=0.5, description="theta_1s")
        super().__init__([self.blades, self.mu, self.theta1s])
        self.update()

    def update(self, change: Any = None) -> None:
        inflow = [0.05] + [0.01 / k for k in range(1, self.top + 1)]  # a decaying inflow spectrum (teaching)
        loads = airloads.blade_element(self.blade, self.rpm, chord=self.chord, advance_ratio=float(self.mu.value),
                                       theta1s=float(self.theta1s.value), inflow=inflow, harmonics=self.top,
                                       samples=max(64, 3 * self.top + 1))  # no aliasing (airloads)
        self.responses = [respond(self.blade, self.rpm, loads.harmonic(n), harmonic=n, damping=0.02)
                          for n in range(self.top + 1)]
        self.root_loads = RootLoads.from_responses(self.responses)
        self.result = hub_loads(self.root_loads, blades=int(self.blades.value))
        a, b = self.axes
        a.clear()
        a.bar(np.arange(self.top + 1), np.abs(self.root_loads.vertical))
        a.set_yscale("log")
        force = label(self.blade.units, "force")
        decorate(a, "rotating harmonic (per rev)", f"|root vertical shear| ({force})", "one blade, rotating frame",
                 legend=None)
        b.clear()
        fz = np.abs(self.result.fz)
        b.bar(np.arange(fz.size), np.where(fz > 0, fz, np.nan), label="|Fz|")
        b.set_yscale("log")
        decorate(b, "fixed-frame harmonic (per rev)", f"|hub vertical force| ({force})",
                 f"hub of {int(self.blades.value)} blades", legend=None)
        self._show(str(self.result.table()))


class GroundResonanceExplorer(Explorer):
    """Coleman eigenvalues over rotor speed: fixed-frame frequencies (left) and growth rates (right).

    Controls ``lag_damper`` (per blade), ``hub_frequency`` (rad/s) and ``hub_damping`` (ratio of
    critical). The lag frequencies come from `mykl.solve` once (they do not depend on the controls).
    """

    def __init__(self, blade: Blade | str, rpm: np.ndarray, blades: int = 5, hub_mass: float | None = None,
                 hub_frequency: float = 7.0, max_damper: float = 1e6):
        self.blade = resolve(blade)
        self.speeds = np.asarray(rpm, dtype=float)
        # default hub mass: 60 lbf s^2/in (notebook 16's airframe), in the blade's unit system
        self.nb = int(blades)
        self.hub_mass = convert(60.0, "mass", "ips", self.blade.units) if hub_mass is None else float(hub_mass)
        self.w_lag = lag_frequencies(self.blade, self.speeds)
        self.lag_damper = W.FloatSlider(value=0.0, min=0.0, max=max_damper, step=max_damper / 100,
                                        description="lag damper")
        self.hub_frequency = W.FloatSlider(value=hub_frequency, min=1.0, max=12.0, step=0.1, description="hub w")
        self.hub_damping = W.FloatSlider(value=0.04, min=0.0, max=0.2, step=0.01, description="hub zeta")
        super().__init__([self.lag_damper, self.hub_frequency, self.hub_damping])
        self.update()

    def update(self, change: Any = None) -> None:
        total = self.hub_mass + self.nb * self.blade.total_mass
        wh, zh = float(self.hub_frequency.value), float(self.hub_damping.value)
        model = coleman_of(self.blade, self.nb, self.hub_mass, total * wh**2, 2 * zh * wh * total,
                           lag_damper=float(self.lag_damper.value))
        self.result = sweep(model, self.speeds, self.w_lag)
        for ax in self.axes:
            ax.clear()
        self.result.plot(axes=self.axes)
        self.axes[0].set_xlabel("rotor speed (RPM)")
        om = rpm_to_rad_s(self.speeds)
        self.axes[0].set_ylim(0, max(float(np.max(om - self.w_lag)), wh) * 2.2)
        self._show(repr(self.result))
