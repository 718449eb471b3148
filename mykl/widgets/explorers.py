"""Interactive explorers for the workbook notebooks (ipywidgets + matplotlib).

Each explorer is a `mykl.widgets.base.Explorer`: it owns its sliders, one persistent matplotlib
`Figure` and an ``ipywidgets.Image`` that shows it (re-rendered as PNG on every change).
Moving a slider calls `update`, which asks mykl for the numbers (`mykl.solve`, `mykl.fan`,
`mykl.refinement.convergence`, `mykl.sdof`, `mykl.transfer`, `mykl.beams`), redraws the
figure and refreshes:

* ``.result``: what was computed for the current settings (a `ModalResult` or a dict);
* ``.text``: the numbers shown beside the figure, as a plain string;
* ``.figure``: the matplotlib figure (its lines hold the plotted data).

No physics lives here: the classes only choose what to compute and how to draw it, so the
tests can set ``slider.value`` without a kernel and compare with direct mykl calls.
In a notebook, the last expression ``RPMExplorer(mykl.h3())`` displays the whole widget.
"""

from __future__ import annotations

from typing import Any

import ipywidgets as W
import numpy as np

from .. import beams, sdof
from ..blade import Blade, resolve
from ..checks import RAD_S_TO_RPM, RPM_TO_RAD_S, renamed
from ..fans import fan
from ..options import DEFAULT_MODES
from ..refinement import convergence
from ..results import ModalResult
from ..solver import solve
from ..transfer import build, propagate
from .base import Explorer, decorate

__all__ = ["OffsetExplorer", "RPMExplorer", "StationConvergence", "DeterminantScan", "RotatingBeamExplorer",
           "scan_roots", "check_answer"]


def check_answer(value: Any, expected: Any, rtol: float = 1e-3, atol: float = 0.0) -> None:
    """Exercise checker for the notebooks: ``value`` (the student's answer) against ``expected``.

    ``None`` means not answered yet (prints a reminder); a wrong answer raises
    AssertionError (so the checking cell fails visibly); a right one prints "correct".
    Numbers (or arrays) are compared with ``numpy.isclose(value, expected, rtol, atol)``,
    anything else with ``==``.
    """
    if value is None:
        print("not answered yet: replace None with your answer and run this cell again")
        return
    try:
        ok = bool(np.all(np.isclose(np.asarray(value, dtype=float), np.asarray(expected, dtype=float),
                                    rtol=rtol, atol=atol)))
    except (TypeError, ValueError):
        ok = value == expected
    assert ok, f"not quite: {value!r} is not the expected answer (tolerance rtol={rtol:g}); try again"
    print("correct")


def scan_roots(x: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Roots estimated from a sampled function: linear interpolation inside each sign change of ``g``.

    This is the coarse step of the thesis's Figure 10 search (it can miss two roots between
    two samples, where the sign changes twice, and it shifts every root by the sampling error).
    """
    x, g = np.asarray(x, dtype=float), np.asarray(g, dtype=float)
    idx = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)
    zero = x[np.flatnonzero(g == 0)]
    with np.errstate(all="ignore"):
        est = x[idx] - g[idx] * (x[idx + 1] - x[idx]) / (g[idx + 1] - g[idx])
    return np.sort(np.concatenate([est, zero]))


# ---------------------------------------------------------------- notebook 01
class OffsetExplorer(Explorer):
    """Rigid hinged blade (thesis Eqs. 1-8): flap and lag frequency against hinge offset e/R and RPM.

    Uses the uniform rigid blade (`mykl.sdof.uniform_offset_ratio`, ``e S/I = 3e/(2(R-e))``);
    sliders ``offset`` (e/R) and ``rpm``. ``result``: dict with ``offset_ratio`` (e S/I),
    ``flap_per_rev``, ``lag_per_rev``, ``flap_cpm``, ``lag_cpm``.
    """

    def __init__(self, offset: float = 0.04, rpm: float = 203.0, max_offset: float = 0.2,
                 rpm_max: float | None = None, max_rpm: float | None = None):
        rpm_max = renamed(rpm_max, max_rpm, "rpm_max", "max_rpm", 400.0)
        self.offset = W.FloatSlider(value=offset, min=0.0, max=max_offset, step=0.005, description="e/R",
                                    readout_format=".3f")
        self.rpm = W.FloatSlider(value=rpm, min=0.0, max=rpm_max, step=1.0, description="RPM")
        self.offsets = np.linspace(0.0, max_offset, 81)
        super().__init__([self.offset, self.rpm])
        self.update()

    def update(self, change: Any = None) -> None:
        e, rpm = float(self.offset.value), float(self.rpm.value)
        q = sdof.uniform_offset_ratio(e)
        flap, lag = sdof.flap_per_rev(q), sdof.lag_per_rev(q)
        self.result = {"offset_ratio": q, "flap_per_rev": flap, "lag_per_rev": lag,
                       "flap_cpm": flap * rpm, "lag_cpm": lag * rpm}
        ratios = [sdof.uniform_offset_ratio(x) for x in self.offsets]
        a, b = self.axes
        a.clear()
        a.plot(self.offsets, [sdof.flap_per_rev(x) for x in ratios], label="flap (Eq. 3)")
        a.plot(self.offsets, [sdof.lag_per_rev(x) for x in ratios], label="lag (Eq. 8)")
        a.plot([e, e], [flap, lag], "ko", label=f"e/R = {e:.3f}")
        decorate(a, "hinge offset e/R (-)", "frequency / rotor speed (per rev)", "uniform rigid blade")
        rpms = np.linspace(0.0, float(self.rpm.max), 41)
        b.clear()
        b.plot(rpms, flap * rpms, label="flap")
        b.plot(rpms, lag * rpms, label="lag")
        b.plot(rpms, rpms, ":", color="0.5", label="1 per rev")
        b.plot([rpm, rpm], [flap * rpm, lag * rpm], "ko")
        decorate(b, "rotor speed (RPM)", "natural frequency (cpm)", f"e/R = {e:.3f}")
        self._show(f"e/R = {e:.4g}: e S/I = {q:.6g}\n"
                   f"flap {flap:.6g} per rev = {flap * rpm:.6g} cpm at {rpm:g} RPM\n"
                   f"lag  {lag:.6g} per rev = {lag * rpm:.6g} cpm at {rpm:g} RPM")


# ------------------------------------------------------------ notebooks 05, 06
class RPMExplorer(Explorer):
    """Mode shapes and fan diagram of one blade: sliders ``rpm``, ``modes``, toggle ``convention``.

    ``result`` is ``mykl.solve(blade, rpm, axis, modes, convention)``; the fan diagram (right)
    is ``mykl.fan`` (default convention, ``max(DEFAULT_MODES, modes)`` tracked modes) over ``fan_rpm`` (computed once,
    ``fan_result``), with per-rev lines, and the current result's frequencies marked.
    """

    def __init__(self, blade: Blade | str, axis: str = "flatwise", rpm: float | None = None, modes: int = DEFAULT_MODES,
                 convention: str = "default", rpm_max: float | None = None, fan_rpm: np.ndarray | None = None,
                 max_rpm: float | None = None):
        rpm_max = renamed(rpm_max, max_rpm, "rpm_max", "max_rpm", 400.0)
        self.blade = resolve(blade)
        self.axis = axis
        rpm = float(self.blade.nominal_rpm if rpm is None else rpm)
        self.rpm = W.FloatSlider(value=rpm, min=0.0, max=rpm_max, step=1.0, description="RPM")
        shown = max(DEFAULT_MODES, int(modes))
        self.modes = W.IntSlider(value=modes, min=1, max=shown, description="modes")
        self.convention = W.ToggleButtons(options=["default", "thesis"], value=convention, description="convention")
        self.fan_rpm = np.linspace(0.0, rpm_max, 17) if fan_rpm is None else np.asarray(fan_rpm, dtype=float)
        self.fan_result = fan(self.blade, rpm=self.fan_rpm, axis=axis, modes=shown, progress=False)
        self.fan = self.fan_result.cpm.T  # (speeds, modes), cpm
        super().__init__([self.rpm, self.modes, self.convention])
        self.update()

    def update(self, change: Any = None) -> None:
        res = solve(self.blade, float(self.rpm.value), axis=self.axis, modes=int(self.modes.value),
                    convention=str(self.convention.value))
        self.result = res
        a, b = self.axes
        a.clear()
        res.plot(ax=a)
        b.clear()
        for k in range(self.fan.shape[1]):
            b.plot(self.fan_rpm, self.fan[:, k], color=f"C{k}", label=f"mode {k + 1} (default)")
        top = float(self.fan.max())
        for p in range(1, 1 + int(top / max(self.fan_rpm.max(), 1.0)) + 1):
            b.plot(self.fan_rpm, p * self.fan_rpm, ":", color="0.6", lw=0.8)
        b.plot(np.full(res.n_modes, res.rpm), res.cpm, "ko", label=f"{res.convention}, {res.rpm:g} RPM")
        b.set_ylim(0, top * 1.05)
        decorate(b, "rotor speed (RPM)", "natural frequency (cpm)",
                 f"fan diagram ({self.axis}; dotted: 1, 2, ... per rev)", legend="x-small")
        self._show(str(res.table()))


# ---------------------------------------------------------------- notebook 04
class StationConvergence(Explorer):
    """Uniform non-rotating beam against the exact (beta L)^2: slider ``segments``.

    The beam is ``Blade.uniform(1, 1, 1, segments, root)`` (L = m = EI = 1, so omega in rad/s is
    the nondimensional ``omega sqrt(m L^4/EI)``), solved at 0 RPM. Left: relative error of the
    first ``modes`` elastic frequencies (default `mykl.options.DEFAULT_MODES`, 5) against segments
    (log-log, sweep ``sweep``: its coarsest level needs ``modes`` moving masses, plus one when hinged), the
    current count marked; right: mode shapes (scaled to 2 at the tip) against `mykl.beams`.
    ``result``: the current `ModalResult`; ``frequencies``/``exact``/``errors``: elastic modes only;
    ``study``: the `mykl.refinement.convergence` study over the sweep (against the exact values);
    ``sweep_errors``: its signed relative errors (sweep, modes); ``slopes``: the observed order of
    each mode between the two finest levels of the sweep.
    """

    def __init__(self, root: str = "hingeless", segments: int = 20, modes: int = DEFAULT_MODES, max_segments: int = 200,
                 sweep: tuple[int, ...] = (10, 20, 40, 80, 160)):
        self.root = root
        self.n_modes = modes
        self.segments = W.IntSlider(value=segments, min=2, max=max_segments, description="segments")
        self.exact = (beams.clamped_free_frequencies(modes) if root == "hingeless"
                      else beams.pinned_free_frequencies(modes, rigid=False))
        self.sweep = np.array(sweep)
        rigid = 1 if root == "hinged" else 0
        self.study = convergence(self._beam, self.sweep, rpm=0.0, modes=modes + rigid, fem=False,
                                 reference=np.concatenate([np.zeros(rigid), self.exact]))
        self.sweep_errors = (self.study.transfer[:, rigid:] - self.exact) / self.exact
        self.slopes = self.study.order_transfer[-1, rigid:]
        super().__init__([self.segments])
        self.update()

    def _beam(self, n: int) -> Blade:
        return Blade.uniform(1.0, 1.0, 1.0, segments=n, root=self.root)

    def _solve(self, n: int) -> ModalResult:
        rigid = 1 if self.root == "hinged" else 0
        return solve(self._beam(n), 0.0, modes=self.n_modes + rigid)

    def _errors(self, res: ModalResult) -> tuple[np.ndarray, np.ndarray]:
        elastic = res.omega[1:] if self.root == "hinged" else res.omega
        return elastic, (elastic - self.exact) / self.exact

    def update(self, change: Any = None) -> None:
        n = int(self.segments.value)
        res = self._solve(n)
        self.result = res
        self.frequencies, self.errors = self._errors(res)
        a, b = self.axes
        a.clear()
        for k in range(self.n_modes):
            a.loglog(self.sweep, np.abs(self.sweep_errors[:, k]), "o-", color=f"C{k}",
                     label=f"mode {k + 1} (order {self.slopes[k]:.2f})")
            a.loglog([n], [abs(self.errors[k])], "k*", ms=10)
        decorate(a, "number of segments N (-)", "|relative frequency error| (-)",
                 f"{self.root} uniform beam: convergence (star: N = {n})", which="both")
        b.clear()
        x = np.linspace(0.0, 1.0, 201)
        first = 1 if self.root == "hinged" else 0
        for k in range(self.n_modes):
            mode = beams.clamped_free_mode if self.root == "hingeless" else beams.pinned_free_mode
            exact = mode(k + 1, x)
            b.plot(x, exact, color=f"C{k}", lw=1, label=f"analytic mode {k + 1}")
            b.plot(res.shapes.radius, 2.0 * res.shapes.deflection[first + k], ".", color=f"C{k}")
        decorate(b, "x / L (-)", "deflection (2 at the tip)", "mode shapes: dots mykl, lines analytic")
        lines = [f"{self.root}, N = {n} segments ({n + 1} stations)",
                 f"{'mode':>4}  {'mykl':>12}  {'exact':>12}  {'rel. error':>11}"]
        for k in range(self.n_modes):
            lines.append(f"{k + 1:>4}  {self.frequencies[k]:>12.7g}  {self.exact[k]:>12.7g}  {self.errors[k]:>11.3e}")
        self._show("\n".join(lines))


# ---------------------------------------------------------------- notebook 03
class DeterminantScan(Explorer):
    """The boundary determinant against trial frequency (thesis Figure 10), and a coarse scan of it.

    Sliders ``points`` (samples of the coarse scan between 0 and ``f_max`` cpm) and ``rpm``.
    Left: the scaled determinant ``g`` of `mykl.transfer.propagate` (fine line), the coarse
    samples, and the converged roots of `mykl.solve` (vertical lines); right: the
    Wittrick-Williams count (default convention, exact). ``result``: dict with ``scan_cpm``
    (roots estimated from the coarse scan), ``solve`` (the `ModalResult`), ``missed`` (how many
    converged roots below ``f_max`` the scan did not find).
    """

    def __init__(self, blade: Blade | str, rpm: float | None = None, axis: str = "flatwise",
                 convention: str = "thesis", points: int = 12, f_max: float = 1200.0, rpm_max: float | None = None,
                 fine: int = 1500, max_rpm: float | None = None):
        rpm_max = renamed(rpm_max, max_rpm, "rpm_max", "max_rpm", 400.0)
        self.blade = resolve(blade)
        self.axis, self.conv, self.f_max, self.fine = axis, convention, float(f_max), int(fine)
        rpm = float(self.blade.nominal_rpm if rpm is None else rpm)
        self.points = W.IntSlider(value=points, min=3, max=200, description="scan points")
        self.rpm = W.FloatSlider(value=rpm, min=0.0, max=rpm_max, step=1.0, description="RPM")
        super().__init__([self.points, self.rpm])
        self.update()

    def update(self, change: Any = None) -> None:
        rpm, npts = float(self.rpm.value), int(self.points.value)
        to_w2 = RPM_TO_RAD_S**2
        chain = build(self.blade, rpm, self.axis, self.conv)
        f_fine = np.linspace(0.0, self.f_max, self.fine)
        g_fine = propagate(chain, f_fine**2 * to_w2, count=False).g
        f_scan = np.linspace(0.0, self.f_max, npts)
        g_scan = propagate(chain, f_scan**2 * to_w2, count=False).g
        count = propagate(build(self.blade, rpm, self.axis, "default"), f_fine**2 * to_w2).count
        scan = scan_roots(f_scan, g_scan)
        n_below = int(count[-1])
        res = solve(self.blade, rpm, axis=self.axis, modes=max(n_below, 1), convention=self.conv)
        roots = res.cpm[res.cpm <= self.f_max]
        self.result = {"scan_cpm": scan, "solve": res, "missed": max(int(roots.size) - int(scan.size), 0),
                       "f_scan": f_scan, "g_scan": g_scan}
        a, b = self.axes
        a.clear()
        a.plot(f_fine, g_fine, color="C0", lw=1, label="g (fine)")
        a.plot(f_scan, g_scan, "o--", color="C1", ms=4, lw=0.8, label=f"coarse scan ({npts} points)")
        for k, f in enumerate(roots):
            a.axvline(f, color="C2", lw=0.8, label="converged roots" if k == 0 else None)
        a.axhline(0.0, color="0.5", lw=0.8)
        decorate(a, "trial frequency (cpm)", "scaled boundary determinant g (-)",
                 f"{self.blade.name or 'blade'} {self.axis}, {rpm:g} RPM, {self.conv} convention", legend="x-small")
        b.clear()
        b.step(f_fine, count, where="post", color="C3")
        decorate(b, "trial frequency (cpm)", "natural frequencies below (count J)",
                 "Wittrick-Williams count (default convention)", legend=None)
        lines = [f"coarse scan, {npts} points from 0 to {self.f_max:g} cpm: {scan.size} sign changes",
                 "scan estimates (cpm): " + ", ".join(f"{x:.2f}" for x in scan),
                 "converged roots (cpm): " + ", ".join(f"{x:.2f}" for x in roots),
                 f"missed by the scan: {self.result['missed']}"]
        self._show("\n".join(lines))


# ---------------------------------------------------------------- notebook 07
class RotatingBeamExplorer(Explorer):
    """Rotating uniform cantilever: sliders ``lam`` (lambda = Omega sqrt(m L^4/EI)) and ``segments``.

    The beam is ``Blade.uniform(1, 1, 1, segments)`` clamped on the axis (L = m = EI = 1), so the
    rotor speed is ``Omega = lambda`` rad/s and omega is the nondimensional frequency. Left:
    mykl's first ``modes`` frequencies against lambda (lines) and the reference table
    (`mykl.beams.rotating_cantilever_table`, markers); right: the current mode shapes.
    ``result``: the current `ModalResult`; ``reference``: the table row at lambda (or None).
    """

    def __init__(self, lam: float = 6.0, segments: int = 40, modes: int = DEFAULT_MODES, max_segments: int = 200):
        self.table = beams.rotating_cantilever_table()
        self.n_modes = modes
        self.lam = W.FloatSlider(value=lam, min=0.0, max=12.0, step=0.5, description="lambda")
        self.segments = W.IntSlider(value=segments, min=4, max=max_segments, description="segments")
        self.lam_grid = np.asarray(self.table["lambda"], dtype=float)
        self._fan_segments: int | None = None
        super().__init__([self.lam, self.segments])
        self.update()

    def _solve(self, lam: float, n: int) -> ModalResult:
        return solve(Blade.uniform(1.0, 1.0, 1.0, segments=n), lam * RAD_S_TO_RPM, modes=self.n_modes)

    def update(self, change: Any = None) -> None:
        lam, n = float(self.lam.value), int(self.segments.value)
        if self._fan_segments != n:
            beam = Blade.uniform(1.0, 1.0, 1.0, segments=n)
            self.fan = fan(beam, rpm=self.lam_grid * RAD_S_TO_RPM, axis="flatwise", modes=self.n_modes,
                           progress=False).omega.T  # (lambdas, modes), rad/s = nondimensional
            self._fan_segments = n
        res = self._solve(lam, n)
        self.result = res
        hit = np.flatnonzero(np.isclose(self.lam_grid, lam))
        self.reference = (np.array([self.table[f"mode{k + 1}"][hit[0]] for k in range(self.n_modes)])
                          if hit.size else None)
        a, b = self.axes
        a.clear()
        for k in range(self.n_modes):
            a.plot(self.lam_grid, self.fan[:, k], color=f"C{k}", label=f"mykl mode {k + 1}")
            a.plot(self.lam_grid, self.table[f"mode{k + 1}"], "s", mfc="none", color=f"C{k}")
        a.plot(np.full(self.n_modes, lam), res.omega, "k*", ms=10)
        decorate(a, "nondimensional speed lambda = Omega sqrt(m L^4/EI) (-)", "omega sqrt(m L^4/EI) (-)",
                 f"rotating cantilever, N = {n} (squares: reference table)")
        b.clear()
        for k in range(self.n_modes):
            b.plot(res.shapes.radius, res.shapes.deflection[k], ".-", color=f"C{k}", label=f"mode {k + 1}")
        decorate(b, "x / L (-)", "deflection / tip deflection (-)", f"mode shapes at lambda = {lam:g}")
        lines = [f"lambda = {lam:g}, N = {n} segments",
                 f"{'mode':>4}  {'mykl':>10}  {'table':>10}  {'difference':>11}"]
        for k in range(self.n_modes):
            if self.reference is None:
                lines.append(f"{k + 1:>4}  {res.omega[k]:>10.5f}  {'-':>10}  {'-':>11}")
            else:
                lines.append(f"{k + 1:>4}  {res.omega[k]:>10.5f}  {self.reference[k]:>10.4f}  "
                             f"{res.omega[k] - self.reference[k]:>+11.2e}")
        self._show("\n".join(lines))

