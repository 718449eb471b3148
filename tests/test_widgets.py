"""Widget callbacks (mykl.widgets) without a kernel: set slider values, compare with direct mykl calls.

The widgets compute nothing themselves, so every number they show must equal the library's answer exactly
(same calls, same inputs): comparisons are exact or at rounding level, except where a test checks physics
against an independent reference (then the tolerance is justified where it is used).
"""

import math

import numpy as np
import pytest

import mykl
from mykl import beams, sdof
from mykl.checks import RAD_S_TO_RPM
from mykl.transfer import build, propagate
from mykl.widgets import (
    DeterminantScan,
    OffsetExplorer,
    RotatingBeamExplorer,
    RPMExplorer,
    StationConvergence,
    check_answer,
    scan_roots,
)


def _png(widget) -> bytes:
    return widget.image.value


def test_offset_explorer_callbacks():
    w = OffsetExplorer(offset=0.04, rpm=203)
    first_png = _png(w)
    assert first_png[:4] == b"\x89PNG"
    w.offset.value = 0.1  # observe() calls update
    q = sdof.uniform_offset_ratio(0.1)
    assert w.result["offset_ratio"] == q
    assert w.result["flap_per_rev"] == sdof.flap_per_rev(q)
    assert w.result["lag_per_rev"] == sdof.lag_per_rev(q)
    assert w.result["flap_cpm"] == pytest.approx(203 * math.sqrt(1 + q), rel=1e-15)
    flap_line, lag_line, marker = w.axes[0].lines[:3]
    np.testing.assert_allclose(flap_line.get_ydata(), [sdof.flap_per_rev(sdof.uniform_offset_ratio(x))
                                                       for x in w.offsets])
    np.testing.assert_allclose(lag_line.get_xdata(), w.offsets)
    np.testing.assert_allclose(marker.get_xdata(), [0.1, 0.1])
    np.testing.assert_allclose(marker.get_ydata(), [w.result["flap_per_rev"], w.result["lag_per_rev"]])
    assert f"{w.result['lag_per_rev']:.6g} per rev" in w.text
    assert _png(w) != first_png
    w.rpm.value = 300
    w.update()  # calling the callback directly is harmless
    assert w.result["lag_cpm"] == pytest.approx(300 * sdof.lag_per_rev(q))
    assert "300 RPM" in w.text
    np.testing.assert_allclose(w.axes[1].lines[-1].get_ydata(), [w.result["flap_cpm"], w.result["lag_cpm"]])
    # zero offset: flap exactly 1 per rev, lag 0 (thesis Eqs. 3, 8)
    w.offset.value = 0.0
    assert w.result["flap_per_rev"] == 1.0 and w.result["lag_per_rev"] == 0.0


@pytest.mark.slow  # background or fan sweeps: several seconds
def test_rpm_explorer_callbacks():
    h3 = mykl.h3()
    w = RPMExplorer(h3, axis="flatwise", modes=3, fan_rpm=np.array([0.0, 100.0, 203.0, 300.0]))
    ref = mykl.solve(h3, 203, axis="flatwise", modes=3)
    np.testing.assert_array_equal(w.result.cpm, ref.cpm)
    assert w.text == str(ref.table())
    w.rpm.value = 250.0
    ref = mykl.solve(h3, 250, axis="flatwise", modes=3)
    np.testing.assert_array_equal(w.result.cpm, ref.cpm)
    lines = w.axes[0].lines
    for k in range(3):
        np.testing.assert_array_equal(lines[k].get_xdata(), ref.shapes.radius)
        np.testing.assert_array_equal(lines[k].get_ydata(), ref.shapes.deflection[k])
    marker = [ln for ln in w.axes[1].lines if ln.get_marker() == "o"][0]
    np.testing.assert_array_equal(marker.get_xdata(), [250.0] * 3)
    np.testing.assert_array_equal(marker.get_ydata(), ref.cpm)
    # fan: mykl.fan's default-convention curves at the fan speeds, which are each speed's roots
    # (warm-started, so equal to a cold solve to rounding: 1e-14)
    np.testing.assert_array_equal(w.axes[1].lines[0].get_ydata(),
                                  mykl.fan(h3, rpm=w.fan_rpm, axis="flatwise", modes=5, progress=False).cpm[0])
    np.testing.assert_allclose(w.axes[1].lines[0].get_ydata(),
                               [mykl.solve(h3, r, modes=5).cpm[0] for r in w.fan_rpm], rtol=1e-14)
    w.modes.value = 5
    assert w.result.n_modes == 5 and len(w.axes[0].lines) >= 5
    w.convention.value = "thesis"
    ref = mykl.solve(h3, 250, modes=5, convention="thesis")
    np.testing.assert_array_equal(w.result.cpm, ref.cpm)
    assert "thesis convention" in w.text and w.text == str(ref.table())


def test_rpm_explorer_edgewise_thesis_numbers():
    # the thesis's hinged edgewise table at 203 RPM (Chapter III.B.3, Appendix C), modes 2-3 to ~7 digits
    w = RPMExplorer("h3", axis="edgewise", convention="thesis", fan_rpm=np.array([0.0, 203.0]))
    np.testing.assert_allclose(w.result.cpm[1:3], [713.63831, 1828.18136], rtol=1e-6)
    assert w.result.axis == "edgewise"


@pytest.mark.slow  # a three-mesh convergence study per root
@pytest.mark.parametrize("root", ["hingeless", "hinged"])
def test_station_convergence_callbacks(root):
    w = StationConvergence(root=root, segments=20, sweep=(10, 20, 40), modes=3)
    w.segments.value = 40
    rigid = 1 if root == "hinged" else 0
    ref = mykl.solve(mykl.Blade.uniform(1.0, 1.0, 1.0, segments=40, root=root), 0.0, modes=3 + rigid)
    np.testing.assert_array_equal(w.result.omega, ref.omega)
    exact = beams.clamped_free_frequencies(3) if root == "hingeless" else beams.pinned_free_frequencies(3)[1:]
    np.testing.assert_array_equal(w.exact, exact)
    np.testing.assert_allclose(w.errors, (ref.omega[rigid:] - exact) / exact, rtol=1e-12)
    # lumped masses converge at second order: the log-log slope over 10-40 segments is 2 within 2 %
    np.testing.assert_allclose(w.slopes, 2.0, atol=0.04)
    # and the error at 40 segments is small: ~1.4 (n/N)^2 relative for the n-th mode (notebook 4), < 0.3 %
    assert np.all(np.abs(w.errors) < 3e-3)
    stars = [ln for ln in w.axes[0].lines if ln.get_marker() == "*"]
    np.testing.assert_allclose([s.get_ydata()[0] for s in stars], np.abs(w.errors))
    assert all(s.get_xdata()[0] == 40 for s in stars)
    dots = [ln for ln in w.axes[1].lines if ln.get_marker() == "."]
    np.testing.assert_array_equal(dots[0].get_ydata(), 2.0 * ref.shapes.deflection[rigid])
    for k in range(3):
        assert f"{w.frequencies[k]:>12.7g}" in w.text
    assert "N = 40 segments" in w.text


def test_determinant_scan_callbacks():
    h3r = mykl.h3r()
    w = DeterminantScan(h3r, rpm=203, convention="thesis", points=3, f_max=1200.0, fine=200)
    ref = mykl.solve(h3r, 203, modes=3, convention="thesis")
    np.testing.assert_allclose(w.result["solve"].cpm, ref.cpm)
    # 0, 600, 1200 cpm: two roots (223, 584) in the first step, so only the third is seen
    assert w.result["scan_cpm"].size == 1 and w.result["missed"] == 2
    assert "missed by the scan: 2" in w.text
    w.points.value = 200
    chain = build(h3r, 203, "flatwise", "thesis")
    f = np.linspace(0.0, 1200.0, 200)
    g = propagate(chain, (f * math.pi / 30) ** 2, count=False).g
    scan_line = w.axes[0].lines[1]
    np.testing.assert_array_equal(scan_line.get_xdata(), f)
    np.testing.assert_allclose(scan_line.get_ydata(), g, rtol=1e-12)
    assert w.result["missed"] == 0
    # a 6 cpm step with linear interpolation: within 0.5 cpm of the converged roots (g is smooth on that scale)
    np.testing.assert_allclose(w.result["scan_cpm"], ref.cpm, atol=0.5)
    assert "223.33" in w.text
    # the count panel: 3 natural frequencies below 1200 cpm (default convention)
    assert w.axes[1].lines[0].get_ydata()[-1] == 3
    w.rpm.value = 0.0
    assert w.result["solve"].rpm == 0.0


@pytest.mark.slow  # background or fan sweeps: several seconds
def test_rotating_beam_explorer_callbacks():
    w = RotatingBeamExplorer(lam=6.0, segments=40, modes=3)
    ref = mykl.solve(mykl.Blade.uniform(1.0, 1.0, 1.0, segments=40), 6.0 * RAD_S_TO_RPM, modes=3)
    np.testing.assert_array_equal(w.result.omega, ref.omega)
    table = beams.rotating_cantilever_table()
    np.testing.assert_array_equal(w.reference, [table[f"mode{k}"][6] for k in (1, 2, 3)])
    # 40 lumped segments against the converged table: second-order error, < 0.2 % for modes 1-3
    np.testing.assert_allclose(w.result.omega, w.reference, rtol=2e-3)
    star = [ln for ln in w.axes[0].lines if ln.get_marker() == "*"][0]
    np.testing.assert_array_equal(star.get_ydata(), ref.omega)
    assert "7.3604" in w.text
    w.lam.value = 6.5
    assert w.reference is None and "  -  " not in w.text.splitlines()[0]
    assert w.text.splitlines()[2].split()[2] == "-"
    w.segments.value = 80
    ref80 = mykl.solve(mykl.Blade.uniform(1.0, 1.0, 1.0, segments=80), 6.5 * RAD_S_TO_RPM, modes=3)
    np.testing.assert_array_equal(w.result.omega, ref80.omega)
    np.testing.assert_array_equal(w.axes[0].lines[0].get_ydata(), w.fan[:, 0])
    assert w.fan[0, 0] == pytest.approx(
        mykl.solve(mykl.Blade.uniform(1.0, 1.0, 1.0, segments=80), 0.0, modes=3).omega[0], rel=1e-14)


def test_scan_roots():
    x = np.linspace(0.0, 10.0, 101)
    est = scan_roots(x, np.sin(x))
    np.testing.assert_allclose(est, [0.0, math.pi, 2 * math.pi, 3 * math.pi], atol=2e-3)
    # two roots inside one step are invisible
    assert scan_roots(np.array([0.5, 3.0 * math.pi - 0.5]), np.sin([0.5, 3.0 * math.pi - 0.5])).size == 0


def test_check_answer(capsys):
    check_answer(None, 1.0)
    assert "not answered" in capsys.readouterr().out
    check_answer(1.0005, 1.0, rtol=1e-3)
    assert "correct" in capsys.readouterr().out
    with pytest.raises(AssertionError, match="not quite"):
        check_answer(1.1, 1.0)
    check_answer("abc", "abc")


def test_widget_display_bundle():
    w = OffsetExplorer()
    bundle = w._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle


@pytest.mark.slow
def test_coupled_explorer_callbacks():
    from mykl.coupled_widgets import CoupledExplorer, twisted

    w = CoupledExplorer(mykl.h3(), modes=4, twist=-8.0, pitch=8.0)
    ref = mykl.solve(twisted(mykl.h3(), -8.0), 203, "coupled", 4, pitch=8.0)
    np.testing.assert_array_equal(w.result.cpm, ref.cpm)
    assert w.show() is w.widget and _png(w)[:4] == b"\x89PNG"
    w.pitch.value = 0.0
    ref = mykl.solve(twisted(mykl.h3(), -8.0), 203, "coupled", 4, pitch=0.0)
    np.testing.assert_array_equal(w.result.cpm, ref.cpm)
    assert "pitch 0 deg" in w.text and f"{ref.cpm[0]:.3f}" in w.text


@pytest.mark.slow
def test_fan_explorer_is_drawn_as_an_image():
    from mykl.fan_widgets import FanExplorer

    w = FanExplorer(mykl.h3(), axis="flatwise", modes=2, speeds=5)
    first = _png(w)
    w.operating.value = 250.0
    assert _png(w) != first and w.placement is not None
    np.testing.assert_array_equal(w.ax.lines[0].get_xdata()[[0, -1]], w.result.rpm[[0, -1]])


@pytest.mark.slow
def test_one_idiom_for_every_explorer():
    import ipywidgets

    from mykl.widgets import CoupledExplorer, Explorer, FanExplorer

    explorers = [OffsetExplorer(), CoupledExplorer(mykl.h3(), modes=2), FanExplorer(mykl.h3(), modes=1, speeds=3),
                 StationConvergence(segments=10, sweep=(5, 10, 20))]
    for w in explorers:
        assert isinstance(w, Explorer)
        assert isinstance(w.widget, ipywidgets.VBox) and w.show() is w.widget
        assert "application/vnd.jupyter.widget-view+json" in w._repr_mimebundle_()
        assert w.image.value[:4] == b"\x89PNG" and w.text
        # a redraw takes about half a second: sliders report on release, not on every step of a drag
        assert all(not c.continuous_update for c in w.controls if hasattr(c, "continuous_update"))
        assert any(hasattr(c, "continuous_update") for c in w.controls)
        # no Output capture anywhere in the box: what is shown is the image and the text
        stack = [w.widget]
        while stack:
            child = stack.pop()
            assert not isinstance(child, ipywidgets.Output)
            stack.extend(getattr(child, "children", ()))


def test_every_explorer_defaults_to_the_package_number_of_modes():
    import inspect

    from mykl.options import DEFAULT_MODES
    from mykl.widgets import CoupledExplorer, FanExplorer
    from mykl.widgets.stations import StationsExplorer

    explorers = (RPMExplorer, StationConvergence, RotatingBeamExplorer, CoupledExplorer, FanExplorer, StationsExplorer)
    for cls in explorers:
        assert inspect.signature(cls).parameters["modes"].default == DEFAULT_MODES, cls.__name__
