"""The fan sweep: solve and track every mode family over the rotor speeds (`fan`).

With the eigen method (the default convention's default), every speed is solved in one batched
eigen solve (`mykl.eigen_speeds.solve_speeds`: the speeds' stiffness matrices stacked, one LAPACK
call), then the modes are tracked speed by speed by MAC; a speed the batch cannot certify is
solved on its own by `mykl.solve` and listed in `FanResult.fallbacks`. Blades the batch does not
cover (torsion, more than `mykl.eigen_solve.DENSE_LIMIT` moving unknowns) are solved speed by speed.

With the transfer method, speed sweeps reuse the work that does not depend on the speed: the
resolved blade, its mass for the MAC, and above all the previous speeds' roots. Each speed's
roots are predicted by `mykl.fans.tracking.predict` and handed to `mykl.solve` as a warm start
(``near=``): the exact Wittrick-Williams count confirms them (one batched propagation) before
they are refined on the boundary determinant. A prediction the count does not confirm falls back
to the full search, so the fast path never changes a result; every fallback is listed in
`FanResult.fallbacks`. The thesis convention has no exact count: its sweep runs the full search
at every speed."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..blade import Blade, resolve
from ..checks import LIMITS, as_array, check_choice, check_flag, check_modes, check_pitch, check_rpm
from ..eigen_speeds import batched, solve_speeds
from ..errors import InputError
from ..flt import needs_torsion
from ..options import DEFAULT_MODES, SolverOptions, options_of
from ..solver import METHODS, default_method, solve
from ..transfer import CONVENTIONS
from .result import FanResult
from .tracking import match, predict, tracked_shapes

FAN_AXES = ("flatwise", "edgewise", "both", "coupled", "torsion", "all")
#: the families of each fan axis
FAMILIES = {"both": ("flatwise", "edgewise"), "all": ("flatwise", "edgewise", "torsion")}
#: number of rotor speeds of a default sweep (0 .. 120 % of the nominal speed)
DEFAULT_SPEEDS = 61


def _check_speeds(rpm: Any) -> np.ndarray:
    arr = as_array("rpm", rpm)  # booleans, text, None, complex numbers and nested lists are not speeds
    if arr.size < 2:
        raise InputError(f"rpm: a fan diagram needs at least 2 rotor speeds, got {arr.size}", field="rpm", value=rpm)
    if arr.size > LIMITS["speeds"].high:
        raise InputError(f"rpm: {arr.size} rotor speeds; a fan diagram takes at most {LIMITS['speeds'].high:g} "
                         "(mykl.checks.LIMITS['speeds'])", field="rpm", value=arr.size)
    for v in arr:
        check_rpm(v)
    if np.any(np.diff(arr) <= 0):
        raise InputError("rpm: the rotor speeds must be strictly increasing", field="rpm", value=rpm)
    return arr


def fan_axes(blade: Blade) -> tuple[str, ...]:
    """The fan axes that apply to ``blade``: `FAN_AXES`, less "torsion" and "all" without torsion properties."""
    return FAN_AXES if blade.has_torsion else tuple(a for a in FAN_AXES if a not in ("torsion", "all"))


def families(axis: str, blade: Blade) -> tuple[str, ...]:
    """The mode families of a fan ``axis`` on ``blade`` (an `InputError` naming ``axis`` if it does not apply)."""
    check_choice("axis", axis, FAN_AXES)
    if axis in ("torsion", "all") and not blade.has_torsion:
        raise InputError(f"axis: {axis!r} needs a blade with torsion properties (gj, flap_inertia, lag_inertia); "
                         "use 'flatwise', 'edgewise', 'both' or 'coupled', or give the blade gj and the inertias",
                         field="axis", value=axis)
    return FAMILIES.get(axis, (axis,))


def _progress(total: int, progress: bool | None, desc: str):
    """A tqdm bar (auto: only for sweeps of 20 speeds or more, and only on a terminal)."""
    from tqdm.auto import tqdm

    disable = (None if total >= 20 else True) if progress is None else not progress
    return tqdm(total=total, desc=desc, unit="speed", disable=disable, leave=False)


class _Sweep:
    """One family over the speeds: the results, the tracking permutation, the warm-start width."""

    def __init__(self, blade: Blade, axis: str, modes: int, pitch: float, convention: str, options: SolverOptions,
                 method: str | None = None):
        self.blade, self.axis, self.modes, self.pitch = blade, axis, modes, pitch
        self.convention, self.options = convention, options
        # torsion and flap-lag-torsion: mykl.solve's own default method, and no warm start (they take none)
        self.torsion = needs_torsion(blade, axis)
        self.method = method if self.torsion else method or default_method(convention)
        self.width = options.bracket_width
        self.results, self.perm, self.w2, self.mac_min, self.fallbacks = [], [], [], [], []

    def _solve(self, rpm: float, n: int, near: np.ndarray | None = None):
        opts = self.options if near is None else _with_width(self.options, self.width)
        return solve(self.blade, rpm=rpm, axis=self.axis, modes=n, pitch=self.pitch, convention=self.convention,
                     near=near, options=opts, method=self.method)

    def first(self, rpm: float) -> None:
        """The first speed: a full search with a margin of extra modes (if the lumped model has them)."""
        n_track = self.modes + self.options.fan_extra_modes
        try:
            res = self._solve(rpm, n_track)
        except InputError:
            n_track = self.modes  # the lumped model has no extra modes to spare (raises if modes is too many)
            res = self._solve(rpm, n_track)
        order = np.arange(n_track)
        self.results.append(res)
        self.perm.append(order)
        self.w2.append(res.omega[order] ** 2)
        self.mac_min.append(1.0)

    def step(self, speeds: np.ndarray, rpm: float) -> None:
        """The next speed: a warm start from the prediction, then the match by MAC."""
        n_track = self.perm[0].size
        guess = None
        if self.convention == "default" and self.method == "transfer" and not self.torsion:  # eigen: no guesses
            guess = predict(list(speeds[: len(self.w2)]), self.w2, rpm)
        near = None if guess is None or np.any(guess <= 0) else np.sqrt(np.sort(guess))
        res = self._solve(rpm, n_track, near)
        if res.search == "fallback":
            self.fallbacks.append(float(rpm))
        self.track(res)
        if near is not None:
            with np.errstate(all="ignore"):
                err = np.nanmax(np.abs(np.sort(guess) / np.sort(self.w2[-1]) - 1.0))
            o = self.options
            self.width = (float(np.clip(o.bracket_gain * err, o.bracket_width_min, o.bracket_width_max))
                          if np.isfinite(err) else o.bracket_width)

    def track(self, res) -> None:
        """Append the next speed's result, its modes matched to the previous speed's by MAC."""
        prev = self.results[-1]
        shapes, mass = tracked_shapes(prev)
        order, mac = match(shapes[self.perm[-1]], tracked_shapes(res)[0], mass)
        # continuity is only meaningful from a simple root: a repeated root's shape is arbitrary
        w_prev = prev.omega[self.perm[-1]]
        tol = 1e-9 * max(float(np.max(np.abs(w_prev))), 1e-300)
        simple = np.array([np.count_nonzero(np.abs(prev.omega - w) <= tol) == 1 for w in w_prev])
        got = mac[: self.modes][simple[: self.modes]]
        self.mac_min.append(float(got.min()) if got.size else 1.0)
        self.results.append(res)
        self.perm.append(order)
        self.w2.append(res.omega[order] ** 2)

    def batch(self, speeds: np.ndarray, bar) -> None:
        """Every speed in one batched eigen solve (`mykl.eigen_speeds`), then the tracking speed by speed.

        The speeds the batch could not certify were solved one by one: they are the fallbacks."""
        n_track = self.modes + self.options.fan_extra_modes
        try:
            results, alone = solve_speeds(self.blade, speeds, self.axis, n_track, self.pitch, self.options)
        except InputError as exc:
            if exc.field != "modes":
                raise
            n_track = self.modes  # the lumped model has no extra modes to spare (raises if modes is too many)
            results, alone = solve_speeds(self.blade, speeds, self.axis, n_track, self.pitch, self.options)
        self.fallbacks.extend(alone)
        self.results.append(results[0])
        self.perm.append(np.arange(n_track))
        self.w2.append(results[0].omega ** 2)
        self.mac_min.append(1.0)
        for res in results[1:]:
            self.track(res)
        if bar is not None:
            bar.update(len(results))

    def arrays(self) -> dict[str, Any]:
        """(curves, speeds) arrays of the ``modes`` tracked curves."""
        perm = np.array(self.perm)[:, : self.modes].T  # index of curve c in result i
        n_sp = len(self.results)
        omega = np.array([[self.results[i].omega[perm[c, i]] for i in range(n_sp)] for c in range(self.modes)])
        flap = np.array([[self.results[i].flap_fraction[perm[c, i]] for i in range(n_sp)]
                         for c in range(self.modes)])
        return dict(results=self.results, perm=perm, omega=omega, flap=flap, mac_min=np.array(self.mac_min))


def _with_width(options: SolverOptions, width: float) -> SolverOptions:
    if width == options.bracket_width:
        return options
    from dataclasses import replace

    return replace(options, bracket_width=width)


def _sweep(blade: Blade, speeds: np.ndarray, axis: str, modes: int, pitch: float, convention: str,
           options: SolverOptions, bar, method: str | None = None) -> _Sweep:
    """Solve and track one family over the speeds."""
    sw = _Sweep(blade, axis, modes, pitch, convention, options, method)
    if convention == "default" and sw.method == "eigen" and batched(blade, axis):
        sw.batch(speeds, bar)
        return sw
    sw.first(float(speeds[0]))
    if bar is not None:
        bar.update(1)
    for rpm in speeds[1:]:
        sw.step(speeds, float(rpm))
        if bar is not None:
            bar.update(1)
    return sw


def fan(blade: Blade | str, rpm: Sequence[float] | np.ndarray | None = None, axis: str = "both",
        modes: int = DEFAULT_MODES, pitch: float = 0.0, operating_rpm: float | None = None,
        progress: bool | None = None, convention: str = "default",
        options: SolverOptions | None = None, blades: int | None = None, method: str | None = None) -> FanResult:
    """Natural frequencies of a blade over a range of rotor speeds, modes tracked by shape.

    Parameters
    ----------
    blade : Blade or str
        A `Blade`, a bundled name or a blade file (see `mykl.solve`).
    rpm : sequence of float, optional
        Increasing rotor speeds, RPM. Default: 61 speeds from 0 to 120 % of the blade's
        ``nominal_rpm`` (an error naming ``rpm`` if the blade has none).
    axis : str
        "flatwise", "edgewise", "both" (the two bending families, each with ``modes`` modes:
        torsion is not among them, even for a blade with torsion properties), "coupled"
        (flatwise-edgewise coupled through twist + pitch; for a blade with torsion properties the
        flap-lag-torsion analysis of `mykl.flt`, as `mykl.solve` does, its modes tracked on the whole
        station shape weighted by the station mass matrices), "torsion" (the uncoupled torsion modes,
        `mykl.torsion`, with the propeller moment) or "all" (flatwise, edgewise and torsion, each
        with ``modes`` modes). "torsion" and "all" need a blade with torsion properties.
    modes : int
        Modes per family (default `mykl.options.DEFAULT_MODES`, 5).
    pitch : float
        Collective pitch, degrees (coupled, and torsion: the propeller moment's angle).
    operating_rpm : float, optional
        The speed marked on the plot and used by `FanResult.margins`, RPM (default: the
        blade's ``nominal_rpm``).
    progress : bool, optional
        Show a tqdm bar (default: only for 20 speeds or more, on a terminal).
    convention : str
        "default" or "thesis" (the thesis's Appendix A model, as in `mykl.solve`; its sweep
        runs the full search at every speed).
    options : SolverOptions, optional
        Numeric thresholds (`mykl.options.SolverOptions`: warm-start bracket widths, extra
        tracked modes, the MAC warning level).
    blades : int, optional
        The rotor's number of blades N_b: the plot marks the harmonics whose loads reach the hub
        and `FanResult.margins` ranks the modes near them first (see `mykl.hub.reaching_harmonics`).
    method : str, optional
        The method of `mykl.solve` at each speed (default: its default, the assembled eigenproblem
        for the default convention; "transfer" sweeps with the count-confirmed warm start). The torsion
        analysis defaults to Holzer's transfer search: ``axis="torsion"`` takes "transfer", None or
        "eigen" (`mykl.torsion_eigen`), and with ``axis="all"`` the method applies to the bending
        families (the torsion family keeps its default). The flap-lag-torsion
        "coupled" fan takes "eigen" (default) or "transfer", without the warm start.

    Returns
    -------
    FanResult
        The tracked curves (rad/s), each speed's `ModalResult`, and the speeds whose warm start
        fell back to the full search (`FanResult.fallbacks`).
    """
    blade = resolve(blade)
    fams = families(axis, blade)
    check_choice("convention", convention, CONVENTIONS)
    options = options_of(options)
    if rpm is None:
        if blade.nominal_rpm is None:
            raise InputError("rpm: this blade has no nominal_rpm; give the rotor speeds (RPM) for the fan diagram",
                             field="rpm")
        rpm = np.linspace(0.0, 1.2 * blade.nominal_rpm, DEFAULT_SPEEDS)
    speeds = _check_speeds(rpm)
    modes = check_modes(modes)
    pitch = check_pitch(pitch, axis)
    op = blade.nominal_rpm if operating_rpm is None else check_rpm(operating_rpm)
    if blades is not None:
        from ..hub import reaching_harmonics

        reaching_harmonics(blades, "flatwise", 1)  # the blade-count check
    if method is not None:
        check_choice("method", method, tuple(METHODS))
    progress = check_flag("progress", progress, none=True)
    bar = _progress(speeds.size * len(fams), progress, f"fan {blade.name or 'blade'}")
    try:
        # "all": the torsion family by the torsion analysis's own method, whatever the bending families use
        sweeps = {f: _sweep(blade, speeds, f, modes, pitch, convention, options, bar,
                            None if f == "torsion" and axis == "all" else method) for f in fams}
    finally:
        bar.close()
    data = {f: sweeps[f].arrays() for f in fams}
    mac_min = {f: data[f]["mac_min"] for f in fams}
    worst = min(float(v.min()) for v in mac_min.values())
    if worst < options.mac_warn:
        warnings.warn(f"fan: mode tracking is uncertain (a step matched with MAC {worst:.2f}); "
                      "use finer rotor speed steps", stacklevel=2)
    return FanResult(blade=blade, axis=axis, rpm=speeds, omega=np.concatenate([data[f]["omega"] for f in fams]),
                     family=tuple(f for f in fams for _ in range(modes)),
                     index=tuple(k + 1 for _ in fams for k in range(modes)),
                     flap_fraction=np.concatenate([data[f]["flap"] for f in fams]),
                     perm=np.concatenate([data[f]["perm"] for f in fams]),
                     results={f: data[f]["results"] for f in fams}, mac_min=mac_min, operating_rpm=op, pitch=pitch,
                     convention=convention, fallbacks={f: tuple(sweeps[f].fallbacks) for f in fams},
                     blades=None if blades is None else int(blades))
