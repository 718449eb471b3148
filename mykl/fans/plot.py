"""The fan diagram figure (matplotlib). Reads a `FanResult`; computes no physics."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from ..checks import check_choice, check_counts
from ..errors import InputError, shown
from ..hub import reaching_harmonics
from ..plotting import axes_of

if TYPE_CHECKING:  # pragma: no cover
    from ..tables import Table
    from .result import FanResult

def _crossings(crossings) -> bool:
    """True when there are crossings to mark: ``crossings`` is None or a `FanResult.crossings` table."""
    from ..tables import Table

    if crossings is not None and not isinstance(crossings, Table):
        raise InputError(f"crossings: {shown(crossings)[:60]} is not a crossings table; give FanResult.crossings(...)",
                         field="crossings", value=crossings)
    return crossings is not None and len(crossings) > 0


def plot_fan(result: FanResult, ax=None, per_rev: int | Iterable[int] = 8, unit: str = "cpm",
             crossings: Table | None = None):
    """Draw a fan diagram: each tracked mode against rotor speed, the n/rev rays, the operating speed.

    ``per_rev``: N (draws 1/rev .. N/rev) or the harmonics to draw (integers from 1 to 50; an
    empty list draws none); ``unit``: "cpm" or "hz" for the frequency axis (RPM on the speed
    axis). Flatwise curves are solid, edgewise dashed, torsion dash-dotted; coupled curves are
    solid where flap-dominated, dashed where lag-dominated and dash-dotted where torsion-dominated
    (flap-lag-torsion) at each speed. ``crossings``: a `FanResult.crossings` table to mark.
    """
    import matplotlib.pyplot as plt

    check_choice("unit", unit, ("cpm", "hz"))
    scale = 1.0 if unit == "cpm" else 1.0 / 60.0
    ns = check_counts("per_rev", per_rev, what="an n/rev harmonic")
    if isinstance(per_rev, (int, np.integer)):
        ns = list(range(1, ns[0] + 1))
    ax = axes_of(ax, (8, 5.5))
    rpm = result.rpm
    y = result.cpm * scale
    top = float(np.nanmax(y)) * 1.08 if y.size else 1.0
    hub = set()
    if result.blades is not None and ns:
        hub = set(reaching_harmonics(result.blades, "edgewise", max(ns)).tolist())
    for n in ns:
        at_hub = n in hub  # the harmonics whose root loads reach the hub (mykl.hub.reaching_harmonics)
        ax.plot(rpm, n * rpm * scale, color="darkorange" if at_hub else "0.55", lw=1.6 if at_hub else 0.8,
                ls="-" if n % (result.blades or 1) == 0 and at_hub else ":", zorder=1)
        x_end = min(rpm[-1], top / (n * scale)) if n * rpm[-1] * scale > top else rpm[-1]
        ax.annotate(f"{n}/rev", (x_end, n * x_end * scale), fontsize=7, color="darkorange" if at_hub else "0.4",
                    ha="left", va="bottom")
    cmaps = {"flatwise": plt.get_cmap("Blues"), "edgewise": plt.get_cmap("Reds"), "torsion": plt.get_cmap("Greens")}
    lines = {"flatwise": "-", "edgewise": "--", "torsion": "-.", "flap": "-", "lag": "--"}  # family or character
    character = result.character
    n_fam = {f: result.family.count(f) for f in set(result.family)}
    handles = []
    for c in range(result.n_curves):
        fam = result.family[c]
        if fam == "coupled":
            color = f"C{c % 10}"
            h = None
            for kind in ("flap", "lag", "torsion"):
                on = character[c] == kind
                if np.any(on) or (h is None and kind == "torsion"):
                    (line,) = ax.plot(rpm, np.where(on, y[c], np.nan), color=color, lw=1.8, ls=lines[kind],
                                      label=None if h is not None else result.labels[c])
                    h = h or line
            # join the styles where the character changes
            ax.plot(rpm, y[c], color=color, lw=0.6, alpha=0.5)
        else:
            shade = 0.95 - 0.5 * (result.index[c] - 1) / max(n_fam[fam] - 1, 1)
            (h,) = ax.plot(rpm, y[c], color=cmaps[fam](shade), lw=1.8, ls=lines[fam], label=result.labels[c])
        handles.append(h)
        ax.annotate(f"{fam[0].upper()}{result.index[c]}", (rpm[-1], y[c, -1]), fontsize=7,
                    color=h.get_color(), ha="left", va="center")
    if result.operating_rpm is not None and rpm[0] <= result.operating_rpm <= rpm[-1]:
        ax.axvline(result.operating_rpm, color="k", lw=1.0, ls="-.", zorder=1)
        ax.annotate(f"operating {result.operating_rpm:g} RPM", (result.operating_rpm, 0.98), rotation=90,
                    xycoords=ax.get_xaxis_transform(), fontsize=8, ha="right", va="top")
    if _crossings(crossings):
        ax.plot(crossings.column("rpm"), crossings.column("cpm") * scale, "o", ms=4, mfc="none", mec="k",
                label="n/rev crossing")
    ax.set_xlim(rpm[0], rpm[-1] * 1.06)
    ax.set_ylim(0, top)
    ax.set_xlabel("rotor speed (RPM)")
    ax.set_ylabel("natural frequency (cpm)" if unit == "cpm" else "natural frequency (Hz)")
    coupled = "solid: flap-dominated, dashed: lag-dominated"
    if np.any(character == "torsion") and "coupled" in result.family:
        coupled += ", dash-dot: torsion-dominated"
    styles = {"flatwise": "solid: flatwise", "edgewise": "dashed: edgewise", "torsion": "dash-dot: torsion",
              "coupled": coupled}
    ax.set_title(f"{result.blade.name or 'blade'}: fan diagram ({result.axis})\n"
                 + "; ".join(styles[f] for f in dict.fromkeys(result.family)) + "; dotted: n/rev"
                 + ("" if result.blades is None else
                    f"; orange: reach the hub of {result.blades} blades (solid k N_b: vertical, dotted k N_b +- 1: "
                    "in-plane)"), fontsize=9)
    ax.legend(fontsize="x-small", ncol=2, loc="upper left")
    ax.grid(True, alpha=0.3)
    return ax
