"""`BladeDesigner`: the thesis's MATLAB GUI (Ozturk 2002, Appendices D and E) as an ipywidgets app.

Inputs
    material (the thesis's four, `mykl.blade.MATERIALS_PSI`, or a custom modulus E), number of
    modes, root (hinged / hingeless), axis (flatwise / edgewise / coupled / torsion), blade form (uniform:
    length, total weight or mass per length, I; nonuniform: an editable station table), presets
    (the bundled H-3 and H-3R blades, the thesis's uniform validation beam), a blade file
    (TOML/CSV) to open (what it holds beyond the fields, such as torsion and section properties, a
    pitch link or an outboard lag hinge, is kept, and named, while the table keeps its stations; a
    flap-lag-torsion blade's coupled axis is then solved as such, and its torsion axis offered),
    saving and downloads, rotor speed (RPM), hinge offset e, units (inch-pound or SI), model
    convention and collective pitch (coupled and torsion).
Outputs
    centrifugal force at the root (thesis Eq. 24), each natural frequency in cpm, Hz and per
    rev, the mode-shape plot and a fan plot (`mykl.fan`) around the chosen speed; a forced-response
    panel (`mykl.app.response_panel`): a uniform or linear load at n/rev, its `mykl.respond` tip
    deflection (amplitude, phase), root shear and root moment, and the response along the span.
Checks
    `mykl.app.forms` reads the fields; every problem is shown in words next to its field (a core
    `mykl.InputError` at the field its ``.field`` names). What was typed is never changed by a
    check and no traceback is shown.

No physics lives here: the fields become a `mykl.Blade` (`mykl.app.forms`), `mykl.solve` and
`mykl.fan` compute, and the view formats what they return. Light work runs at once; heavy work
(many stations, and the fan sweep) runs on a latest-wins background lane (`mykl.app.jobs`).

    >>> from mykl.app import BladeDesigner
    >>> app = BladeDesigner()          # the H-3 preset at 203 RPM, computed
    >>> app.set(rpm="250"); app.result.cpm
"""

from __future__ import annotations

import html
import math
import time
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from ..blade import BUNDLED, Blade, bundled
from ..checks import PITCH_AXES
from ..errors import InputError
from ..fans import fan
from ..files import bundled_text
from ..results import ModalResult
from ..solver import solve
from . import forms
from .files import FileMixin
from .jobs import Jobs
from .response_panel import ResponsePanel
from .view import DesignerView

__all__ = ["BladeDesigner"]

_HEAVY = 800  # stations x (4 if coupled) above which the solve runs in the background
_FAN_SPEEDS = 21


class BladeDesigner(FileMixin, ResponsePanel, DesignerView):
    """The Blade Designer window: inputs, frequencies and mode shapes side by side.

    Parameters
    ----------
    preset : str
        The blade shown first ("h3", "h3r", "uniform"; see `mykl.app.forms.PRESETS`).
    background : bool
        Run heavy work (many stations, the fan sweep) in a background thread (True in a live
        notebook or Voila; False computes everything at once, for tests).
    fan : bool
        Show the fan-plot panel.
    workdir : str or Path, optional
        The folder saves go to (default: the current directory); see `save`.

    Attributes
    ----------
    result : ModalResult or None
        The result shown.
    blade : Blade or None
        The blade built from the fields.
    fan_result : FanResult or None
        The fan shown.
    problems : dict of str to str
        Field -> message of the last check.
    fields, messages : dict
        Name -> input widget, name -> message widget.
    """

    def __init__(self, preset: str = "h3", background: bool = True, fan: bool = True,
                 workdir: str | Path | None = None):
        self.background = bool(background)
        self.workdir = Path(workdir) if workdir is not None else Path.cwd()
        self.result: ModalResult | None = None
        self.blade: Blade | None = None
        self.fan_result: Any = None
        self.problems: dict[str, str] = {}
        self.notices: dict[str, str] = {}
        self.last_exception: BaseException | None = None
        self.elapsed = 0.0
        self.ran_in_background = False  # whether the last change was solved in the background
        self._units = "ips"
        self._suspend = 0
        self._name = ""
        self._loaded_table: str | None = None
        self._loaded: Blade | None = None  # the blade last opened: what it holds beyond the fields is kept
        self._fan_enabled = bool(fan)
        self.jobs = Jobs(on_progress=self._show_progress, on_error=self._unexpected)
        self._lock = self.jobs.lock
        self._build(self._fan_enabled)
        self.plots_box.children += (self._build_response(),)
        self._connect()
        self._connect_response()
        self.load_preset(preset)

    def _connect(self) -> None:
        self.load_button.on_click(self._safe(lambda _b: self.load_preset(self.preset.value)))
        self.upload.observe(self._safe(self._on_upload), names="value")
        self.save_button.on_click(self._safe(lambda _b: self.save()))
        self.compute_button.on_click(self._safe(lambda _b: self._request(force=True)))
        self.quantity.observe(self._safe(lambda _c: self._suspend or self._draw_modes()), names="value")
        self.show_fan.observe(self._safe(lambda _c: self._request_fan()), names="value")
        self.units.observe(self._safe(self._on_units), names="value")
        self.material.observe(self._safe(self._on_material), names="value")
        self.form.observe(self._safe(self._on_form), names="value")
        self.axis.observe(self._safe(self._on_axis), names="value")
        self.weight_kind.observe(self._safe(lambda _c: self._refresh_units(self._units)), names="value")
        self.rpm_slider.observe(self._safe(self._on_slider), names="value")
        self.rpm.observe(self._safe(self._on_rpm_text), names="value")
        for key in ("modulus", "modes", "root", "convention", "pitch", "hinge_offset", "length", "weight",
                    "i_flat", "i_edge", "segments", "twist", "table", "flap_spring", "lag_spring", "lag_damper"):
            self.fields[key].observe(self._safe(self._on_input), names="value")
        self._refresh_units(self._units)
        self._on_form(None)
        self._on_axis(None)

    # ------------------------------------------------------------ helpers
    def _safe(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        """Wrap a callback: any unexpected exception becomes a message, never a traceback."""
        def wrapper(*args: Any) -> Any:
            try:
                return fn(*args)
            except Exception as exc:  # noqa: BLE001 - the page must never show a traceback
                self._unexpected(exc)
                return None
        return wrapper

    def _unexpected(self, exc: BaseException) -> None:
        self.last_exception = exc
        self._show_message("general", f"Something unexpected went wrong ({type(exc).__name__}: "
                                      f"{html.escape(str(exc))}). Your inputs are kept; please report this.")

    @contextmanager
    def _suspended(self):
        """Field changes inside do not trigger a computation."""
        self._suspend += 1
        try:
            yield
        finally:
            self._suspend -= 1

    def _apply(self, values: dict[str, Any]) -> None:
        """Write field values (material options first, so that a material of the new units exists)."""
        with self._suspended():
            if "units" in values:
                self._units = values["units"]
                self.units.value = values["units"]
                self._set_material_options(self._units)
            for key, value in values.items():
                if key != "units":
                    self.fields[key].value = value
            self.modulus.disabled = self.material.value != "custom"
            if "rpm" in values:
                self._sync_slider(float(values["rpm"]))
            self._refresh_units(self._units)

    def _set_material_options(self, units: str) -> None:
        """Relabel the materials for ``units`` keeping the choice and the typed E (a Dropdown resets both)."""
        mat, typed = self.material.value, self.modulus.value
        with self._suspended():
            self.material.options = forms.material_options(units)
            self.material.value = mat
            self.modulus.value = typed
            self.modulus.disabled = mat != "custom"

    def _sync_slider(self, rpm: float) -> None:
        with self._suspended():
            if rpm > self.rpm_slider.max:
                self.rpm_slider.max = float(10 ** math.ceil(math.log10(rpm * 1.5)))
            self.rpm_slider.value = rpm

    def set(self, **values: Any) -> None:
        """Set several fields at once (names of `fields`, values as typed), then compute once."""
        with self._suspended():
            for key, value in values.items():
                if key not in self.fields:
                    raise KeyError(f"no field {key!r}; fields are {', '.join(self.fields)}")
                self.fields[key].value = value
        self._request()

    # --------------------------------------------------------- reactions
    def _on_input(self, _change: Any) -> None:
        if not self._suspend and self.auto.value:
            self._request()

    def _on_rpm_text(self, change: Any) -> None:
        try:
            v = float(str(change["new"]).strip())
        except ValueError:
            v = None
        if v is not None and math.isfinite(v) and v >= 0:
            self._sync_slider(v)
        self._on_input(change)

    def _on_slider(self, change: Any) -> None:
        if not self._suspend:
            self.rpm.value = forms.fmt(change["new"])  # observer of rpm computes

    def _on_material(self, change: Any) -> None:
        name = self.material.value
        self.modulus.disabled = name != "custom"
        if name == "custom":
            return
        with self._suspended():
            self.modulus.value = forms.fmt(forms.modulus_of(name, self._units))
        self._on_input(change)

    def _on_form(self, change: Any) -> None:
        uniform = self.form.value == "uniform"
        self.uniform_box.layout.display = None if uniform else "none"
        self.nonuniform_box.layout.display = "none" if uniform else None
        if change is not None:
            self._on_input(change)

    def _on_axis(self, change: Any) -> None:
        self.pitch.disabled = self.axis.value not in PITCH_AXES
        if change is not None:
            self._on_input(change)

    def _on_units(self, change: Any) -> None:
        """Switch unit system, converting every field that holds a valid number (others are kept)."""
        old, new = change["old"], change["new"]
        if old == new:
            return
        values, kept = forms.convert_fields(self.field_values(), old, new)
        unedited = self.table.value == self._loaded_table
        self._units = new
        self._set_material_options(new)
        self._apply(values)
        if unedited:  # the same blade in other units: still the one loaded (its name and source stand)
            self._loaded_table = self.table.value
        if kept:
            self._show_message("units", "Converted to the new units, except " + ", ".join(kept)
                               + " (not valid numbers, so kept as typed: fix them for the new units).", "warning")
        else:
            self._show_message("units", "")
        self._request()

    # ------------------------------------------------------------ presets
    def load_preset(self, name: str) -> None:
        """Fill the fields with a preset: "h3", "h3r" (bundled blades) or "uniform" (thesis validation beam)."""
        if name not in forms.PRESETS:
            raise KeyError(f"no preset {name!r}; choose one of {', '.join(forms.PRESETS)}")
        if self.preset.value != name:
            self.preset.value = name
        if name in BUNDLED:
            self.load_blade(bundled(name), modulus=forms.file_modulus(bundled_text(BUNDLED[name]), ".toml"))
            return
        self._loaded = None
        self._apply(forms.preset_fields(name))
        self._on_form(None)
        self._on_axis(None)
        self._request()

    def load_blade(self, blade: Blade, modulus: float | None = None) -> None:
        """Show ``blade`` in the fields (nonuniform form) and compute.

        The table lists station weights W = m*g and area moments I = EI/E with E = ``modulus``
        (in the blade's units; default: the modulus of the selected material), as the thesis does. What
        the fields do not show (torsion and section properties, a pitch link, an outboard lag hinge, the
        source) is kept while the table keeps the blade's stations (`mykl.app.forms.with_unshown`).
        """
        self._apply(forms.blade_fields(blade, self.material.value, self.modulus.value, modulus))
        self._loaded = blade
        self._name = blade.name
        self._loaded_table = self.table.value
        self._on_form(None)
        self._request()

    def _blade_name(self) -> str:
        """The loaded blade's name, marked "(edited)" once the station table differs from what was loaded."""
        name = self._name or "my blade"
        if self.table.value != self._loaded_table:
            return "my blade" if name == "my blade" else f"{name} (edited)"
        return name

    # -------------------------------------------------------------- reading
    def _prepare(self) -> forms.Reading | None:
        reading = forms.read(self.field_values(), name=self._blade_name(), loaded=self._loaded,
                             edited=self.table.value != self._loaded_table)
        self.notices = reading.notices
        if not reading.ok:
            self.problems = {}
            self._flag(reading.problems)
            return None
        self.problems = {}
        return reading

    def _current_blade(self) -> Blade | None:
        reading = self._prepare()
        return None if reading is None else reading.blade

    def _flag(self, problems: dict[str, str]) -> None:
        self._clear_messages()
        self.problems = {**self.problems, **problems}
        for key, text in self.problems.items():
            self._show_message(key, html.escape(text))
        for key, text in self.notices.items():
            if key not in self.problems:
                self._show_message(key, html.escape(text), "warning")
        self.results_box.add_class("mykl-stale")
        self.plots_box.add_class("mykl-stale")
        n = len(self.problems)
        stale = " The results shown are for your previous inputs." if self.result is not None else ""
        self.status.value = (f"<span class='mykl-msg mykl-msg-error'>Please fix the {n} marked input"
                             f"{'s' if n > 1 else ''}.{stale}</span>")

    # -------------------------------------------------------------- compute
    def compute(self) -> ModalResult | None:
        """Read the fields, check them, solve and show the result (at once, in this thread).

        Returns the `ModalResult` shown, or None if an input problem was shown instead. The fan
        plot follows (in the background when ``background`` is set).
        """
        gen = self.jobs.ticket("solve")
        reading = self._prepare()
        if reading is None:
            return None
        result = self._solve_and_show(reading, gen)
        if result is not None:
            self._after_solve()
        return result

    def _request(self, force: bool = False) -> None:
        """React to a change: compute now if light, else in the background with progress."""
        if self._suspend and not force:
            return
        gen = self.jobs.ticket("solve")
        reading = self._prepare()
        if reading is None:
            return
        blade, args = reading.blade, reading.solve_args
        coupled = args["axis"] == "coupled"
        self.ran_in_background = bool(self.background and blade.n_stations * (4 if coupled else 1) > _HEAVY)
        if not self.ran_in_background:
            if self._solve_and_show(reading, gen) is not None:
                self._after_solve()
            return

        def work() -> None:
            if self._solve_and_show(reading, gen) is not None and self.jobs.current("solve", gen):
                self._after_solve()

        estimate = 2e-4 * blade.n_stations * (6 if coupled else 1) * args["modes"]
        label = f"computing {args['modes']} {args['axis']} modes of a {blade.n_stations}-station blade…"
        self.jobs.submit("solve", gen, work, estimate, label)

    def _solve_and_show(self, reading: forms.Reading, gen: int) -> ModalResult | None:
        t0 = time.perf_counter()
        try:
            res = solve(reading.blade, **reading.solve_args)
        except InputError as exc:
            with self._lock:
                if self.jobs.current("solve", gen):
                    self._flag(dict([forms.core_problem(exc, reading.form)]))
            return None
        except Exception as exc:  # noqa: BLE001 - shown as a message, the inputs are kept
            with self._lock:
                if self.jobs.current("solve", gen):
                    self._unexpected(exc)
            return None
        elapsed = time.perf_counter() - t0
        with self._lock:
            if not self.jobs.current("solve", gen):
                return None  # superseded by a newer change
            self.elapsed = elapsed
            self.blade, self.result = reading.blade, res
            self._clear_messages()
            for key, text in self.notices.items():
                self._show_message(key, html.escape(text), "warning")
            self.results_box.remove_class("mykl-stale")
            self.plots_box.remove_class("mykl-stale")
            # the plot first, the numbers last: a page that shows the new numbers shows the new plot
            self._sync_mode_toggles(res.n_modes)
            self._draw_modes()
            self._show_table(res, elapsed)
            self._update_downloads(reading.blade)
        return res

    def _after_solve(self) -> None:
        """What follows a new result: the fan plot and the forced response."""
        self._request_fan()
        self._request_response()

    # ----------------------------------------------------------------- fan
    def _request_fan(self) -> None:
        gen = self.jobs.ticket("fan")
        if not (self.show_fan.value and self._fan_enabled and self.result is not None):
            self.fan_plot.layout.display = "none"
            return
        self.fan_plot.layout.display = None
        res, blade = self.result, self.blade
        rpm0 = res.rpm if res.rpm > 0 else (blade.nominal_rpm or 200.0)
        speeds = np.linspace(0.5 * rpm0, 1.5 * rpm0, _FAN_SPEEDS)

        def work() -> None:
            try:
                fr = fan(blade, rpm=speeds, axis=res.axis, modes=min(res.n_modes, 5), pitch=res.pitch,
                         operating_rpm=res.rpm if res.rpm > 0 else None, progress=False)
                image = fr_png(fr)
            except InputError as exc:
                if self.jobs.current("fan", gen):
                    _, text = forms.core_problem(exc, "uniform")
                    self.fan_note.value = (f"<span class='mykl-msg mykl-msg-warning'>No fan plot: "
                                           f"{html.escape(text)}</span>")
                return
            with self._lock:
                if self.jobs.current("fan", gen):
                    self.fan_result = fr
                    self.fan_plot.value = image
                    self.fan_note.value = ""
                    self.fan_caption.value = (f"<small>{fr.rpm[0]:g} to {fr.rpm[-1]:g} RPM, {fr.rpm.size} speeds, "
                                              f"{res.axis}; chosen speed {res.rpm:g} RPM</small>")

        if not self.background:
            self._safe(work)()
            return
        estimate = max(self.elapsed, 0.005) * _FAN_SPEEDS * (0.5 if res.axis != "coupled" else 1.0)
        self.jobs.submit("fan", gen, work, estimate, f"fan plot: {_FAN_SPEEDS} speeds…")

    def wait(self, timeout: float = 60.0) -> None:
        """Block until background work has finished (for scripts and tests)."""
        self.jobs.wait(timeout)


def fr_png(fr: Any) -> bytes:
    """The fan plot of a `FanResult` as PNG bytes."""
    from matplotlib.figure import Figure

    from ..widgets.base import png

    fig = Figure(figsize=(7.0, 4.2))
    fr.plot(ax=fig.add_subplot(), per_rev=6)
    return png(fig)
