"""Matplotlib figures of forced responses (`mykl.respond`, `mykl.response.sweep`). Computes no physics."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .checks import check_choice
from .plotting import axes_of, axes_pair
from .results import SHAPE_QUANTITIES
from .units import label, quantity_label

if TYPE_CHECKING:  # pragma: no cover
    from .response import Response, Sweep

#: the two columns of a coupled response's quantities (rotor axes)
_COUPLED_NAMES = {"deflection": ("flatwise Z", "edgewise X"), "slope": ("flatwise theta_F", "edgewise theta_E"),
                  "moment": ("flatwise M_F", "edgewise M_E"), "shear": ("flatwise S_F", "edgewise S_E")}


def plot_response(response: Response, quantity: str = "deflection", axes=None):
    """Amplitude (top) and phase (bottom, degrees) of ``quantity`` along the span; returns the two axes."""
    check_choice("quantity", quantity, SHAPE_QUANTITIES)
    top, bottom = axes = axes_pair(axes, "amplitude, phase", (7, 5))
    value = getattr(response, quantity)
    r = response.radius
    coupled = value.ndim == 2
    columns = value.reshape(value.shape[0], -1)
    names = _COUPLED_NAMES[quantity] if coupled else (None,)
    floor = 1e-12 * max(float(np.abs(value).max()), 1e-300)
    for k, name in enumerate(names):
        top.plot(r, np.abs(columns[:, k]), marker=".", label=name)
        big = np.abs(columns[:, k]) > floor
        bottom.plot(r[big], np.degrees(np.angle(columns[big, k])), marker=".", label=name)
    top.set_ylabel(f"|{quantity}| ({quantity_label(response.blade.units, quantity)})")
    top.set_title(f"{response.blade.name or 'blade'}: {response.axis} response at "
                  + (f"{response.harmonic:g}/rev, " if not math.isnan(response.harmonic) else "")
                  + f"{response.omega:.4g} rad/s, {response.rpm:g} RPM, g = {response.damping:g}")
    if coupled:
        top.legend()
    bottom.set_ylabel("phase (deg, against the load's cosine)")
    bottom.set_xlabel(f"radius r ({label(response.blade.units, 'length')})")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return axes


def plot_sweep(sweep: Sweep, ax=None):
    """Tip amplitude against excitation frequency (per rev when rotating), log scale; returns the axes."""
    ax = axes_of(ax, (7, 4))
    rotating = sweep.rpm > 0
    x = sweep.per_rev if rotating else sweep.omega
    if sweep.tip.ndim == 2:  # coupled: one line per direction
        ax.semilogy(x, np.abs(sweep.tip[:, 0]), label="flatwise Z")
        ax.semilogy(x, np.abs(sweep.tip[:, 1]), label="edgewise X")
        ax.legend()
    else:
        ax.semilogy(x, np.abs(sweep.tip))
    ax.set_xlabel("excitation frequency (per rev)" if rotating else "excitation frequency (rad/s)")
    ax.set_ylabel(f"|tip deflection| ({label(sweep.blade.units, 'length')})")
    ax.set_title(f"{sweep.blade.name or 'blade'}: {sweep.axis} tip response, {sweep.rpm:g} RPM")
    ax.grid(True, which="both", alpha=0.3)
    return ax
