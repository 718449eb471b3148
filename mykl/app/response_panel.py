"""The Blade Designer's forced-response panel: a load case in, `mykl.respond`'s answer out.

The user picks a load shape (uniform or linear, `mykl.airloads`), its amplitude (force per
length), the harmonic n (0..10 per rev), the axis and a structural loss factor; the panel
shows the tip deflection (amplitude and phase), the root shear and the root moment with their
units (the coupled axis: flap and lag each, under a flatwise load, at the solved analysis's
pitch), and the amplitude and phase along the span (`mykl.Response.plot`, rendered with
`mykl.widgets.base.png` like the app's other figures). It follows the blade and the rotor speed
of the solved result. `mykl.app.response_form` reads the fields; `mykl.respond` computes. An
unbounded (undamped resonant) case is a `mykl.InputError` of the core, shown next to the
harmonic field. Work runs at once, or on the "response" lane of `mykl.app.jobs` in the background.
"""

from __future__ import annotations

import html
import math

import ipywidgets as W
import numpy as np

from ..errors import InputError
from ..response import Response, respond
from ..results import SHAPE_QUANTITIES
from ..units import label
from ..widgets.base import png
from .response_form import RESPONSE_DEFAULTS, amplitude_unit, read_response, response_problem

__all__ = ["ResponsePanel"]

_FIELDS = tuple(RESPONSE_DEFAULTS)


class ResponsePanel:
    """Mixin of `BladeDesigner`: the response panel's widgets and its computation.

    Attributes
    ----------
    response_result : Response or None
        The response shown (None before the first, or while the panel's inputs have a problem).
    """

    response_result: Response | None = None

    def _build_response(self) -> W.VBox:
        d = RESPONSE_DEFAULTS
        self.load_shape = self._choice("load_shape", W.ToggleButtons(
            options=[("uniform", "uniform"), ("linear (0 at root)", "linear")], value=d["load_shape"],
            style={"button_width": "120px"}))
        self.load_amplitude = self._text("load_amplitude", d["load_amplitude"], width="100px")
        self.harmonic = self._text("harmonic", d["harmonic"], width="60px")
        self.response_axis = self._choice("response_axis", W.ToggleButtons(
            options=["flatwise", "edgewise", "coupled"], value=d["response_axis"], style={"button_width": "80px"}))
        self.loss_factor = self._text("loss_factor", d["loss_factor"], width="60px")
        self._amplitude_unit = W.HTML(layout=W.Layout(width="80px"))
        amp_row = self._row("load_amplitude", "load amplitude", self.load_amplitude, None,
                            "load per length, amplitude of cos(n Ω t); linear: this value at the tip")
        amp_row.children[0].children = (*amp_row.children[0].children[:2], self._amplitude_unit)
        self.response_values = W.HTML(value="")
        self.response_values.add_class("mykl-response-values")
        self.response_quantity = W.Dropdown(options=SHAPE_QUANTITIES,
                                            value="deflection", layout=W.Layout(width="130px"))
        self.response_quantity.add_class("mykl-response-quantity")
        self.response_plot = W.Image(format="png", layout=W.Layout(width="620px"))
        self.response_plot.add_class("mykl-response-plot")
        box = W.VBox([
            W.HTML("<b>Forced response</b> <small>(mykl.respond, at the rotor speed above)</small>"),
            self._row("load_shape", "load shape", self.load_shape, None, "uniform, or linear from 0 at the root"),
            amp_row,
            self._row("harmonic", "harmonic n (per rev)", self.harmonic, None, "0 (static) to 10"),
            self._row("response_axis", "response axis", self.response_axis, None,
                      "flatwise, edgewise, or coupled (a flatwise load; the twist and pitch above make it lag)"),
            self._row("loss_factor", "loss factor g", self.loss_factor, None,
                      "structural damping, EI (1 + i g); 0: undamped (the lag damper still acts edgewise)"),
            self._message("response_general"), self.response_values,
            W.HBox([W.HTML("show:&nbsp;"), self.response_quantity]), self.response_plot])
        box.add_class("mykl-response")
        return box

    def _connect_response(self) -> None:
        for key in _FIELDS:
            self.fields[key].observe(self._safe(lambda _c: self._request_response()), names="value")
        self.response_quantity.observe(self._safe(lambda _c: self._draw_response()), names="value")

    def _response_messages(self, problems: dict[str, str]) -> None:
        for key in (*_FIELDS, "response_general"):
            self._show_message(key, html.escape(problems.get(key, "")))

    # ------------------------------------------------------------ compute
    def _request_response(self) -> None:
        """Compute the panel's response on the solved blade (at once, or in the background)."""
        self._amplitude_unit.value = amplitude_unit(self.blade.units if self.blade else self._units)
        gen = self.jobs.ticket("response")
        if self._suspend or self.result is None or self.blade is None:
            return
        blade, rpm = self.blade, self.result.rpm
        reading = read_response({k: self.fields[k].value for k in _FIELDS}, blade)
        if not reading.ok:
            self._response_failed(reading.problems)
            return
        args = dict(reading.args)
        if args["axis"] == "coupled":
            args["pitch"] = float(self.result.pitch)  # the solved analysis's pitch

        def work() -> None:
            try:
                res = respond(blade, rpm, **args)
                image = _png(res, self.response_quantity.value)
            except InputError as exc:
                with self._lock:
                    if self.jobs.current("response", gen):
                        self._response_failed(dict([response_problem(exc)]))
                return
            with self._lock:
                if self.jobs.current("response", gen):
                    self._show_response(res, image)

        if not self.background:
            self._safe(work)()
            return
        self.jobs.submit("response", gen, work, 2e-5 * blade.n_stations, "forced response…")

    def _response_failed(self, problems: dict[str, str]) -> None:
        self.response_result = None
        self._response_messages(problems)
        self.response_values.value = ("<span class='mykl-msg mykl-msg-error'>No response: fix the marked "
                                      "input.</span>")
        self.response_plot.layout.display = "none"

    def _show_response(self, res: Response, image: bytes) -> None:
        self.response_result = res
        self._response_messages({})
        self.response_plot.value = image
        self.response_plot.layout.display = None
        body = "".join(f"<tr><td>{name}</td><td class='{cls}' data-value='{value!r}'>{value:.5g}</td>"
                       f"<td>{unit}</td></tr>" for name, cls, value, unit in _rows(res))
        rate = "static (at rest)" if math.isnan(res.harmonic) else f"{res.harmonic:g}/rev"
        where = f", pitch {res.pitch:g} deg" if res.axis == "coupled" else ""
        self.response_values.value = (f"<small>{res.axis}{where}, {rate} = {res.omega:.4g} rad/s at {res.rpm:g} RPM, "
                                      f"g = {res.damping:g} (amplitudes; phase against the load's cosine)"
                                      f"</small><table class='mykl-freq'>{body}</table>")

    def _draw_response(self) -> None:
        if self.response_result is not None:
            self.response_plot.value = _png(self.response_result, self.response_quantity.value)

    def shown_response(self) -> dict[str, float]:
        """The numbers the panel shows: "tip", "phase" (deg), "shear", "moment" (full precision)."""
        import re

        return {m.group(1): float(m.group(2)) for m in
                re.finditer(r"class='mykl-response-(\w+)' data-value='([^']+)'", self.response_values.value)}


def _rows(res: Response) -> list[tuple[str, str, float, str]]:
    """(label, class, value, unit) of the shown numbers; coupled: the flap (Z) and the lag (X) of each."""
    u = res.blade.units
    length, force = label(u, "length"), label(u, "force")
    parts = [("tip deflection", "tip", res.tip, length), ("root shear", "shear", res.root_shear, force),
             ("root moment", "moment", res.root_moment, label(u, "moment"))]
    if res.axis != "coupled":
        tip = complex(res.tip)
        return [("tip deflection", "mykl-response-tip", abs(tip), length),
                ("tip phase", "mykl-response-phase", math.degrees(float(np.angle(tip))), "deg"),
                *[(name, f"mykl-response-{key}", abs(value), unit) for name, key, value, unit in parts[1:]]]
    rows = []
    for k, (direction, suffix) in enumerate((("flap", ""), ("lag", "_lag"))):
        for name, key, value, unit in parts:
            rows.append((f"{name}, {direction}", f"mykl-response-{key}{suffix}", float(abs(value[k])), unit))
        rows.insert(len(rows) - 2, (f"tip phase, {direction}", f"mykl-response-phase{suffix}",
                                    math.degrees(float(np.angle(res.tip[k]))), "deg"))
    return rows


def _png(res: Response, quantity: str) -> bytes:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 4.6))
    axes = fig.subplots(2, 1, sharex=True)
    res.plot(quantity=quantity, axes=axes)
    return png(fig)
