"""The Blade Designer's widgets: layout, messages next to fields, the results table and the plots.

`DesignerView` builds the window (ipywidgets) and knows how to show things; what happens on a
change is `mykl.app.designer.BladeDesigner`'s. Figures are rendered with `mykl.widgets.base.png`,
as in every explorer.
"""

from __future__ import annotations

import html
import math
import re
from typing import Any

import ipywidgets as W
import numpy as np

from ..options import DEFAULT_MODES
from ..results import SHAPE_QUANTITIES, ModalResult
from ..units import LABELS
from ..widgets.base import png
from .forms import PRESETS, material_options, modulus_of
from .table import fmt

_CSS = """
<style>
.mykl-app {font-family: var(--jp-ui-font-family, sans-serif);}
.mykl-app .mykl-msg {font-size: 12px; line-height: 1.3; padding: 2px 6px; border-radius: 3px; display: block;
  white-space: normal; max-width: 390px;}
.mykl-app .mykl-msg-error {color: #8b0000; background: #fdecea; border-left: 3px solid #c62828;}
.mykl-app .mykl-msg-warning {color: #5d4200; background: #fff8e1; border-left: 3px solid #f9a825;}
.mykl-app .mykl-msg-info {color: #1b3d5f; background: #e8f1fb; border-left: 3px solid #1e88e5;}
.mykl-app table.mykl-freq {border-collapse: collapse; font-variant-numeric: tabular-nums;}
.mykl-app table.mykl-freq th, .mykl-app table.mykl-freq td {padding: 2px 10px; text-align: right;
  border-bottom: 1px solid #ddd;}
.mykl-app .mykl-stale {opacity: 0.45;}
.mykl-app textarea {font-family: var(--jp-code-font-family, monospace); font-size: 12px;}
.mykl-app .mykl-title {font-size: 18px; font-weight: 600;}
</style>
"""

#: fields a message widget exists for without an input row of their own
_EXTRA_MESSAGES = ("material", "file", "general", "units", "root", "axis", "form", "save", "convention")


def _css_name(key: str) -> str:
    return key.replace("_", "-")


class DesignerView:
    """The widgets of the Blade Designer and how results and messages are shown."""

    fields: dict[str, W.Widget]
    messages: dict[str, W.HTML]

    # ------------------------------------------------------------ layout
    def _text(self, key: str, value: str = "", placeholder: str = "", width: str = "150px") -> W.Text:
        w = W.Text(value=value, placeholder=placeholder, continuous_update=False, layout=W.Layout(width=width))
        w.add_class(f"mykl-{_css_name(key)}")
        self.fields[key] = w
        return w

    def _choice(self, key: str, widget: W.Widget) -> W.Widget:
        widget.add_class(f"mykl-{_css_name(key)}")
        self.fields[key] = widget
        return widget

    def _message(self, key: str) -> W.HTML:
        msg = W.HTML(value="", layout=W.Layout(display="none"))
        msg.add_class("mykl-message")
        msg.add_class(f"mykl-error-{_css_name(key)}")
        self.messages[key] = msg
        return msg

    def _row(self, key: str, label: str, widget: W.Widget, unit_quantity: str | None = None,
             help_text: str = "") -> W.VBox:
        lab = W.HTML(value=f"<span title='{html.escape(help_text)}'>{label}</span>",
                     layout=W.Layout(width="140px"))
        unit = W.HTML(value="", layout=W.Layout(width="80px"))
        if unit_quantity:
            self._unit_labels.append((unit, unit_quantity))
        box = W.VBox([W.HBox([lab, widget, unit], layout=W.Layout(align_items="center")), self._message(key)])
        box.add_class(f"mykl-row-{_css_name(key)}")
        return box

    def _build_blade_inputs(self) -> list[W.Widget]:
        self.preset = W.Dropdown(options=[(v, k) for k, v in PRESETS.items()], value="h3",
                                 layout=W.Layout(width="300px"))
        self.preset.add_class("mykl-preset")
        self.load_button = W.Button(description="Load preset", icon="folder-open", layout=W.Layout(width="120px"))
        self.load_button.add_class("mykl-load-preset")
        self.upload = W.FileUpload(accept=".toml,.csv", multiple=False, description="Open file…")
        self.upload.add_class("mykl-upload")
        self.units = self._choice("units", W.ToggleButtons(options=[("inch-pound", "ips"), ("SI", "si")],
                                                           value="ips", style={"button_width": "90px"}))
        self.material = self._choice("material", W.Dropdown(options=material_options("ips"), value="aluminium",
                                                            layout=W.Layout(width="230px")))
        self.modulus = self._text("modulus", fmt(modulus_of("aluminium", "ips")))
        self.modulus.disabled = True
        self.root = self._choice("root", W.ToggleButtons(options=["hinged", "hingeless"], value="hinged",
                                                         style={"button_width": "90px"}))
        self.hinge_offset = self._text("hinge_offset", "12.63", width="100px")
        self.flap_spring = self._text("flap_spring", "", "none", width="100px")
        self.lag_spring = self._text("lag_spring", "", "none", width="100px")
        self.lag_damper = self._text("lag_damper", "", "none", width="100px")
        self.form = self._choice("form", W.ToggleButtons(options=["uniform", "nonuniform"], value="nonuniform",
                                                         style={"button_width": "90px"}))
        for key in _EXTRA_MESSAGES:
            self._message(key)
        return [W.HTML("<b>Blade</b>"), W.HBox([self.preset, self.load_button]),
                W.HBox([self.upload, self.messages["file"]]),
                self._row("units", "units", self.units, None, "inch-pound-second (the thesis's) or SI"),
                self.messages["units"],
                W.HBox([W.HTML("material", layout=W.Layout(width="140px")), self.material]),
                self.messages["material"],
                self._row("modulus", "Young's modulus E", self.modulus, "modulus",
                          "choose 'custom E' to type your own"),
                self._row("root", "blade root", self.root, None, "hinged (articulated) or hingeless (cantilever)"),
                self._row("hinge_offset", "hinge offset e", self.hinge_offset, "length",
                          "radius of the flapping/lagging hinge; 0 for a hingeless blade (thesis rule)"),
                self._row("flap_spring", "flap hinge spring", self.flap_spring, "spring",
                          "moment per radian at the root; empty: none (free hinge, or the clamp)"),
                self._row("lag_spring", "lag hinge spring", self.lag_spring, "spring",
                          "moment per radian in plane; on a hingeless root it makes the root elastic"),
                self._row("lag_damper", "lag damper", self.lag_damper, "damper",
                          "moment per rad/s; used by the damped analyses (mykl.damped_modes, mykl.respond)"),
                self._row("form", "blade form", self.form)]

    def _build_uniform(self) -> W.VBox:
        self.length = self._text("length", "372")
        self.weight_kind = self._choice("weight_kind", W.Dropdown(
            options=[("total weight", "total"), ("mass per length", "per_length")], value="total",
            layout=W.Layout(width="136px")))
        self.weight = self._text("weight", "316.6")
        self.i_flat = self._text("i_flat", "58.23")
        self.i_edge = self._text("i_edge", "", "same as I_flat")
        self.segments = self._text("segments", "50", width="80px")
        self.twist = self._text("twist", "0", width="80px")
        self._weight_unit = W.HTML(layout=W.Layout(width="80px"))
        weight_row = self._row("weight", "", self.weight)
        weight_row.children[0].children = (self.weight_kind, self.weight, self._weight_unit)
        box = W.VBox([
            self._row("length", "blade length L", self.length, "length",
                      "the thesis's 'radius' box for a uniform blade: the blade runs from the hinge (r = e) "
                      "or the clamp (r = 0) to r = e + L"),
            weight_row,
            self._row("i_flat", "I_flat", self.i_flat, "inertia", "flatwise area moment of inertia"),
            self._row("i_edge", "I_edge", self.i_edge, "inertia", "edgewise area moment (empty: same as I_flat)"),
            self._row("segments", "segments", self.segments, None, "number of equal segments (stations - 1)"),
            self._row("twist", "tip twist (deg)", self.twist, None, "linear twist, 0 at the root (coupled axis)"),
        ])
        box.add_class("mykl-uniform-box")
        return box

    def _build_table(self) -> W.VBox:
        self.table = self._choice("table", W.Textarea(value="", continuous_update=False, rows=14,
                                                      layout=W.Layout(width="400px")))
        box = W.VBox([W.HTML("<b>Station table</b> <small>(edit, paste from a spreadsheet, or open a .toml/.csv "
                             "file)</small>"), self.table, self._message("table")])
        box.add_class("mykl-nonuniform-box")
        return box

    def _build_analysis(self) -> list[W.Widget]:
        self.axis = self._choice("axis", W.Dropdown(options=["flatwise", "edgewise", "coupled", "torsion"],
                                                    value="flatwise", layout=W.Layout(width="130px")))
        self.pitch = self._text("pitch", "0", width="80px")
        self.rpm = self._text("rpm", "203", width="100px")
        self.rpm_slider = W.FloatSlider(value=203, min=0, max=600, step=1, continuous_update=False,
                                        readout=False, layout=W.Layout(width="230px"))
        self.rpm_slider.add_class("mykl-rpm-slider")
        self.modes = self._choice("modes", W.BoundedIntText(value=DEFAULT_MODES, min=1, max=20,
                                                            layout=W.Layout(width="80px")))
        self.convention = self._choice("convention", W.Dropdown(
            options=[("corrected (default)", "default"), ("thesis App. A", "thesis")], value="default",
            layout=W.Layout(width="180px")))
        self.auto = W.Checkbox(value=True, description="update as I type", indent=False,
                               layout=W.Layout(width="160px"))
        self.auto.add_class("mykl-auto")
        self.compute_button = W.Button(description="Compute", button_style="primary", icon="play",
                                       layout=W.Layout(width="120px"))
        self.compute_button.add_class("mykl-compute")
        self.save_path = self._text("save_path", "my_blade.toml", "file.toml or file.csv", width="190px")
        self.save_button = W.Button(description="Save", icon="save", layout=W.Layout(width="80px"))
        self.save_button.add_class("mykl-save")
        self.downloads = W.HTML(value="")
        self.downloads.add_class("mykl-downloads")
        return [W.HTML("<b>Analysis</b>"),
                self._row("axis", "axis", self.axis, None, "flatwise (out of plane), edgewise (in plane) or coupled"),
                self._row("pitch", "collective pitch (deg)", self.pitch, None, "coupled axis only"),
                self._row("rpm", "rotor speed (RPM)", self.rpm, None, "revolutions per minute"),
                W.HBox([W.HTML("", layout=W.Layout(width="140px")), self.rpm_slider]),
                self._row("modes", "number of modes", self.modes),
                self._row("convention", "model", self.convention, None,
                          "corrected: tip mass included; thesis: its Appendix A equations as printed"),
                W.HBox([self.compute_button, self.auto]),
                W.HTML("<b>Save</b>"), W.HBox([self.save_path, self.save_button]), self.messages["save"],
                self.downloads]

    def _build_outputs(self, fan_available: bool) -> tuple[W.VBox, W.VBox]:
        self.status = W.HTML(value="")
        self.status.add_class("mykl-status")
        self.progress = W.FloatProgress(value=0.0, min=0.0, max=1.0, bar_style="info",
                                        layout=W.Layout(width="260px", visibility="hidden"))
        self.progress.add_class("mykl-progress")
        self.progress_label = W.HTML(value="")
        self.cf = W.HTML(value="")
        self.cf.add_class("mykl-cf")
        self.freq = W.HTML(value="")
        self.freq.add_class("mykl-freq-table")
        self.results_box = W.VBox([W.HTML("<b>Results</b>"), self.cf, self.freq])
        self.results_box.add_class("mykl-results")
        self.mode_toggles = W.HBox([])
        self.mode_toggles.add_class("mykl-mode-select")
        self.quantity = W.Dropdown(options=SHAPE_QUANTITIES, value="deflection", layout=W.Layout(width="130px"))
        self.quantity.add_class("mykl-quantity")
        self.mode_plot = W.Image(format="png", layout=W.Layout(width="620px"))
        self.mode_plot.add_class("mykl-mode-plot")
        self.show_fan = W.Checkbox(value=fan_available, description="fan plot (0.5 to 1.5 × RPM)", indent=False,
                                   disabled=not fan_available)
        self.show_fan.add_class("mykl-show-fan")
        self.fan_plot = W.Image(format="png", layout=W.Layout(width="620px"))
        self.fan_plot.add_class("mykl-fan-plot")
        self.fan_note = W.HTML(value="")
        self.fan_note.add_class("mykl-fan-note")
        self.fan_caption = W.HTML(value="")
        self.fan_caption.add_class("mykl-fan-caption")
        plots = W.VBox([
            W.HBox([W.HTML("<b>Mode shapes</b>&nbsp;show:"), self.mode_toggles, self.quantity],
                   layout=W.Layout(align_items="center", flex_flow="row wrap")),
            self.mode_plot, W.HBox([W.HTML("<b>Fan plot</b>&nbsp;"), self.show_fan]),
            self.fan_note, self.fan_plot, self.fan_caption])
        plots.add_class("mykl-plots")
        outputs = W.VBox([self.status, W.HBox([self.progress, self.progress_label]), self.messages["general"],
                          self.results_box], layout=W.Layout(width="380px", padding="0 12px 0 0"))
        outputs.add_class("mykl-outputs")
        return outputs, plots

    def _build(self, fan_available: bool) -> None:
        self.fields = {}
        self.messages = {}
        self._unit_labels: list[tuple[W.HTML, str]] = []
        blade_rows = self._build_blade_inputs()
        self.uniform_box = self._build_uniform()
        self.nonuniform_box = self._build_table()
        inputs = W.VBox(blade_rows + [self.uniform_box, self.nonuniform_box] + self._build_analysis(),
                        layout=W.Layout(width="440px", padding="0 12px 0 0"))
        inputs.add_class("mykl-inputs")
        outputs, self.plots_box = self._build_outputs(fan_available)
        title = W.HTML(_CSS + "<div class='mykl-title'>Blade Designer</div><div>Natural frequencies and mode "
                       "shapes of a rotating blade by the Myklestad-Prohl method (mykl); the thesis's MATLAB GUI, "
                       "inputs, frequencies and mode shapes side by side. Hover a label for help.</div>")
        self.widget = W.VBox([title, W.HBox([inputs, outputs, self.plots_box],
                                            layout=W.Layout(flex_flow="row wrap"))])
        self.widget.add_class("mykl-app")

    def _repr_mimebundle_(self, **kwargs: Any):
        return self.widget._repr_mimebundle_(**kwargs)

    # ---------------------------------------------------------- showing
    def field_values(self) -> dict[str, Any]:
        """Field name -> the text or choice it holds now (the input of `mykl.app.forms.read`)."""
        return {key: w.value for key, w in self.fields.items()}

    def _refresh_units(self, units: str) -> None:
        u = LABELS[units]
        for lab, q in self._unit_labels:
            lab.value = u[q]
        self._weight_unit.value = u["weight"] if self.weight_kind.value == "total" else u["mass_per_length"]

    def _show_message(self, key: str, text: str, level: str = "error") -> None:
        w = self.messages.get(key) or self.messages["general"]
        if not text:
            w.value = ""
            w.layout.display = "none"
            return
        w.value = f"<span class='mykl-msg mykl-msg-{level}'>{text}</span>"
        w.layout.display = None

    def _clear_messages(self) -> None:
        for key in self.messages:
            if key not in ("file", "save", "units"):
                self._show_message(key, "")

    def _show_progress(self, fraction: float | None, label: str) -> None:
        if fraction is None:
            self.progress.value = 1.0
            self.progress.layout.visibility = "hidden"
            self.progress_label.value = ""
            return
        self.progress.layout.visibility = "visible"
        self.progress_label.value = html.escape(label)
        self.progress.value = fraction

    def _show_table(self, res: ModalResult, elapsed: float) -> None:
        u = LABELS[res.blade.units]
        status = (f"<span class='mykl-msg mykl-msg-info'>{html.escape(res.blade.name or 'blade')}: "
                  f"{res.axis}, {res.blade.root}, {res.rpm:g} RPM, {res.blade.n_stations} stations "
                  f"— solved in {elapsed * 1e3:.0f} ms</span>")
        cf = res.centrifugal_force
        coupled = res.shapes.coupled
        head = "<tr><th>mode</th><th>cpm</th><th>Hz</th><th>per rev</th>" + (
            "<th>flap share</th>" if coupled else "") + "</tr>"
        rows = []
        for k in range(res.n_modes):
            pr = res.per_rev[k]
            pr_txt = "—" if math.isnan(pr) else f"{pr:.4f}"
            extra = f"<td>{res.flap_fraction[k]:.2f} ({res.character[k]})</td>" if coupled else ""
            rows.append(f"<tr class='mykl-mode-row' data-mode='{k + 1}'><td>{k + 1}</td>"
                        f"<td class='mykl-cpm' data-value='{float(res.cpm[k])!r}'>{res.cpm[k]:.3f}</td>"
                        f"<td class='mykl-hz'>{res.hz[k]:.4f}</td><td class='mykl-per-rev'>{pr_txt}</td>{extra}</tr>")
        note = "<div><small>per rev is undefined at 0 RPM.</small></div>" if res.rpm == 0 else ""
        if np.any(res.omega == 0):
            note += "<div><small>A 0 cpm mode is a rigid-body motion with no restoring force.</small></div>"
        self.cf.value = (f"Centrifugal force at the root: <b class='mykl-cf-value' data-value='{cf!r}'>"
                         f"{cf:.2f}</b> {u['force']}")
        self.freq.value = f"<table class='mykl-freq'>{head}{''.join(rows)}</table>{note}"
        self.status.value = status

    def _sync_mode_toggles(self, n: int) -> None:
        """Show one toggle per mode; toggles come from a pool that only grows to the largest mode count
        asked for (at most the modes field's maximum): no new widget per change, since the kernel keeps
        every widget (and sends its state to each page) until it is closed."""
        pool = self.__dict__.setdefault("_toggle_pool", [])
        for k in range(len(pool), n):
            t = W.ToggleButton(value=True, description=str(k + 1), tooltip=f"show mode {k + 1}",
                               layout=W.Layout(width="36px"))
            t.add_class(f"mykl-show-mode-{k + 1}")
            t.observe(self._safe(lambda _c: self._draw_modes()), names="value")
            pool.append(t)
        if len(self.mode_toggles.children) != n:
            self.mode_toggles.children = pool[:n]

    @property
    def shown_modes(self) -> list[int]:
        """The modes (1-based) drawn on the mode-shape plot."""
        return [k + 1 for k, t in enumerate(self.mode_toggles.children) if t.value]

    def _draw_modes(self) -> None:
        res = self.result
        if res is None:
            return
        from matplotlib.figure import Figure

        quantities = list(getattr(res, "QUANTITIES", SHAPE_QUANTITIES))  # flap-lag-torsion shapes: flap, lag, twist
        if list(self.quantity.options) != quantities:
            with self._suspended():
                keep = self.quantity.value if self.quantity.value in quantities else quantities[0]
                self.quantity.options = quantities
                self.quantity.value = keep
        fig = Figure(figsize=(7.0, 4.2))
        ax = fig.add_subplot()
        if self.shown_modes:
            res.plot(ax=ax, modes=self.shown_modes, quantity=self.quantity.value)
        else:
            ax.text(0.5, 0.5, "no mode selected", ha="center", va="center", transform=ax.transAxes)
            ax.set_xlabel(f"radius r ({LABELS[res.blade.units]['length']})")
        self.mode_plot.value = png(fig)

    # ------------------------------------------------------------- reading
    def shown_frequencies(self) -> list[float]:
        """The cpm values in the frequency table, as displayed (3 decimals)."""
        return [float(v) for v in re.findall(r"class='mykl-cpm'[^>]*>([-0-9.]+)<", self.freq.value)]

    def message(self, key: str) -> str:
        """The plain text of the message shown next to field ``key`` ('' if none)."""
        w = self.messages[key]
        if w.layout.display == "none":
            return ""
        return html.unescape(re.sub(r"<[^>]+>", "", w.value))
