"""Matplotlib figures of results. Reads result objects; computes no physics."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from .checks import check_choice, check_mode_numbers
from .units import label

if TYPE_CHECKING:  # pragma: no cover
    from .results import ModalResult

_QUANTITIES = {"deflection": "deflection / tip deflection", "slope": "slope per unit tip deflection",
               "moment": "bending moment per unit tip deflection", "shear": "shear per unit tip deflection"}


def plot_modes(result: ModalResult, ax=None, modes: Sequence[int] | None = None, quantity: str = "deflection"):
    """Plot mode shapes against radius, one line per mode (1-based ``modes``, default all)."""
    import matplotlib.pyplot as plt

    check_choice("quantity", quantity, tuple(_QUANTITIES))
    n = result.n_modes
    modes = check_mode_numbers("modes", modes, n)
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.2))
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
    ax.set_ylabel(_QUANTITIES[quantity])
    ax.set_title(f"{result.blade.name or 'blade'}: {result.axis} modes at {result.rpm:g} RPM ({result.convention})")
    ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax
