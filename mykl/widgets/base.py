"""The one idiom of every mykl widget: a class owning its controls, one figure, a text panel.

Every explorer (`mykl.widgets`, the fan and coupled explorers, the Blade Designer's plots)

* owns a persistent matplotlib `Figure` (no pyplot, no global state), rendered to PNG bytes by
  `png` into an ``ipywidgets.Image`` on every change (no ``Output`` capture, which keeps headless
  execution by nbclient/nbval deterministic and lets tests read the picture);
* publishes ``.result`` (what was computed), ``.text`` (the numbers shown, plain text),
  ``.figure`` / ``.axes`` (the figure and its axes, whose lines hold the plotted data) and
  ``.widget`` (the whole ipywidgets box);
* displays itself as its ``.widget`` (`_repr_mimebundle_`), so the last expression of a cell,
  ``RPMExplorer(mykl.h3())``, shows it; ``.show()`` returns the box too;
* recomputes in `update` when a control's value changes (tests set ``control.value``), asking
  mykl for every number: no physics lives in a widget. Sliders and text boxes report their value
  when released (``continuous_update=False``): a redraw takes about half a second, and a drag
  would otherwise queue one for every step it passes.
"""

from __future__ import annotations

import html
import io
from collections.abc import Sequence
from typing import Any

import ipywidgets as W
import numpy as np
from matplotlib.figure import Figure

__all__ = ["Explorer", "png", "decorate"]


def png(fig: Figure, dpi: int = 90) -> bytes:
    """The matplotlib figure as PNG bytes, drawn off screen (no pyplot, no Output capture).

    A figure without a layout engine gets fixed margins (constrained layout would double the
    drawing time of the Blade Designer's plots).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.get_layout_engine() is None:
        fig.subplots_adjust(left=0.11, right=0.97, top=0.92, bottom=0.12)
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def decorate(ax: Any, xlabel: str, ylabel: str, title: str, legend: str | None = "small",
             which: str = "major") -> None:
    """Label an explorer's axes the same way everywhere: axis labels, title, light grid, legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which=which, alpha=0.3)
    if legend:
        ax.legend(fontsize=legend)


class Explorer:
    """Base of the workbook explorers: controls, a persistent figure shown as PNG, a text panel.

    Parameters
    ----------
    controls : sequence of widgets, or of rows of widgets
        The sliders and choices; a change of any ``value`` calls `update`. A flat sequence is
        one row; a sequence of sequences is one row each.
    ncols : int
        Axes side by side in the figure.
    figsize : tuple of float
        Figure size, inches.
    dpi : int
        Resolution of the PNG.
    """

    def __init__(self, controls: Sequence[Any], ncols: int = 2, figsize: tuple[float, float] = (11.0, 4.2),
                 dpi: int = 80):
        rows = [list(r) for r in controls] if controls and isinstance(controls[0], (list, tuple)) else [
            list(controls)]
        self.controls = [c for r in rows for c in r]
        self.figure = Figure(figsize=figsize, layout="constrained")
        self.axes = list(np.atleast_1d(self.figure.subplots(1, ncols)))
        self.dpi = int(dpi)
        self.image = W.Image(format="png")
        self.text_box = W.HTML()
        self.text = ""
        self.result: Any = None
        self.widget = W.VBox([W.HBox(r) for r in rows] + [self.image, self.text_box])
        for c in self.controls:
            if hasattr(c, "continuous_update"):
                c.continuous_update = False  # a redraw takes ~0.5 s: on release, not on every step of a drag
            if hasattr(c, "value"):
                c.observe(self.update, names="value")

    def _show(self, text: str) -> None:
        """Publish ``text`` and the redrawn figure."""
        self.text = text
        self.text_box.value = "<pre>" + html.escape(text, quote=False) + "</pre>"
        self.image.value = png(self.figure, dpi=self.dpi)

    def update(self, change: Any = None) -> None:  # pragma: no cover - overridden
        """Recompute for the current control values and redraw."""
        raise NotImplementedError

    def show(self) -> W.VBox:
        """The widget box (display it as the last expression of a cell)."""
        return self.widget

    def _repr_mimebundle_(self, **kwargs: Any):
        return self.widget._repr_mimebundle_(**kwargs)
