"""Matplotlib figures of results. Reads result objects; computes no physics."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .checks import check_choice, check_mode_numbers
from .errors import InputError, shown
from .units import label, quantity_label

if TYPE_CHECKING:  # pragma: no cover
    from .results import ModalResult

def axes_of(ax: Any, figsize: tuple[float, float] | None = None) -> Any:
    """The matplotlib axes to draw on: ``ax`` itself, a new figure's when ``ax`` is None, else an InputError.

    Every ``plot(ax=...)`` of the package takes its axes here, so an argument that is not a matplotlib
    ``Axes`` is refused naming ``ax`` instead of failing inside matplotlib.
    """
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    if ax is None:
        return plt.subplots(figsize=figsize)[1]
    if not isinstance(ax, Axes):
        raise InputError(f"ax: {shown(ax)[:60]} is not a matplotlib Axes; give one (e.g. plt.subplots()[1]) or "
                         "leave it out for a new figure", field="ax", value=ax)
    return ax


def axes_pair(axes: Any, what: str, figsize: tuple[float, float]) -> Any:
    """Two matplotlib axes, top and bottom: ``axes`` itself, a new figure's (sharing x) when None, else an InputError.

    ``what`` names the two panels in the message ("frequency, growth rate").
    """
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    if axes is None:
        return plt.subplots(2, 1, figsize=figsize, sharex=True)[1]
    if not (isinstance(axes, Sequence | np.ndarray) and np.ndim(axes) == 1 and len(axes) == 2
            and all(isinstance(a, Axes) for a in axes)):
        raise InputError(f"axes: {shown(axes)[:60]} is not a pair of matplotlib Axes ({what}); give two (e.g. "
                         "plt.subplots(2, 1)[1]) or leave it out for a new figure", field="axes", value=axes)
    return axes


_QUANTITIES = {"deflection": "deflection", "slope": "slope", "moment": "bending moment", "shear": "shear"}

#: a mode shape's normalisation in words: "length" (per unit tip deflection) or "rad" (per unit tip twist)
NORMALISED_TO = {"length": "unit tip deflection", "rad": "unit tip twist"}


def shape_axis_label(name: str, units: str, quantity: str, per: tuple[str, ...] = ("length",)) -> str:
    """The axis label of a mode-shape quantity with its unit per unit tip deflection ("length") and/or
    per unit tip twist ("rad"), e.g. ``"slope per unit tip deflection (rad/in)"``."""
    if len(per) == 1:
        return f"{name} per {NORMALISED_TO[per[0]]} ({quantity_label(units, quantity, per[0])})"
    return f"{name} ({', '.join(f'{quantity_label(units, quantity, p)} per {NORMALISED_TO[p]}' for p in per)})"


def plot_modes(result: ModalResult, ax=None, modes: Sequence[int] | None = None, quantity: str = "deflection"):
    """Plot mode shapes against radius, one line per mode (1-based ``modes``, default all)."""

    check_choice("quantity", quantity, tuple(_QUANTITIES))
    n = result.n_modes
    modes = check_mode_numbers("modes", modes, n)
    ax = axes_of(ax, (7, 4.2))
    sh = result.shapes
    data = getattr(sh, quantity)
    for k in modes:
        f = f"{result.cpm[k - 1]:.1f} cpm"
        if sh.coupled:
            line, = ax.plot(sh.radius, data[k - 1, :, 0], label=f"mode {k} flatwise ({f})")
            ax.plot(sh.radius, data[k - 1, :, 1], "--", color=line.get_color(), label=f"mode {k} edgewise")
        else:
            ax.plot(sh.radius, data[k - 1], marker=".", label=f"mode {k} ({f})")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel(f"radius r ({label(result.blade.units, 'length')})")
    ax.set_ylabel(shape_axis_label(_QUANTITIES[quantity], result.blade.units, quantity))
    ax.set_title(f"{result.blade.name or 'blade'}: {result.axis} modes at {result.rpm:g} RPM ({result.convention})")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax
