"""Convergence studies: a blade family at increasing refinement, both solvers, Richardson extrapolation.

A *family* is a function ``n -> Blade`` (e.g. ``lambda n: Blade.uniform(L, m, EI, segments=n)``):
the same physical blade cut into ``n`` segments. `convergence` solves each member with the
transfer-matrix method (`mykl.solve`) and, optionally, the finite-element model (`mykl.fem`,
distributed mass by default: the continuous beam), and returns the frequencies, their relative
errors against a reference, and the observed orders of convergence
``p = log(e_i / e_{i+1}) / log(h_i / h_{i+1})`` with ``h = 1 / n``.

Expected orders: the lumped (Myklestad) model converges to the continuous beam as O(h^2)
(half-masses at the segment ends: a second-order quadrature of the inertia), the Hermite-cubic
FE as O(h^4). The transfer-matrix frequencies are Richardson-extrapolated from the two finest
levels, ``f_R = f_2 + (f_2 - f_1) / ((h_1/h_2)^p - 1)``, with ``p = 2`` (or the order observed
on the three finest levels); without a given reference the errors are measured against ``f_R``.
Frequencies in rad/s.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import fem as _fem
from .blade import Blade
from .checks import as_array, check_counts, check_flag, check_mode_numbers, check_positive
from .errors import InputError, shown
from .options import DEFAULT_MODES
from .plotting import axes_of
from .solver import solve as _solve
from .tables import Table


@dataclass(frozen=True)
class ConvergenceStudy:
    """Result of `convergence`; frequencies (levels, modes) in rad/s, errors relative."""

    segments: np.ndarray
    stations: np.ndarray
    transfer: np.ndarray
    fem: np.ndarray | None
    reference: np.ndarray
    reference_kind: str  # "given" or "richardson"
    richardson: np.ndarray
    richardson_order: np.ndarray
    errors_transfer: np.ndarray
    errors_fem: np.ndarray | None
    order_transfer: np.ndarray
    order_fem: np.ndarray | None

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                arr = value.copy()
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)

    def table(self) -> Table:
        """Largest relative error and the median observed order per level, both methods (a `Table`)."""
        rows = []
        for i, n in enumerate(self.segments):
            rows.append({
                "segments": int(n), "error_transfer": float(self.errors_transfer[i].max()),
                "order_transfer": None if i == 0 else float(np.median(self.order_transfer[i - 1])),
                "error_fem": None if self.errors_fem is None else float(self.errors_fem[i].max()),
                "order_fem": None if self.order_fem is None or i == 0 else float(np.median(self.order_fem[i - 1]))})
        return Table(("segments", "error_transfer", "order_transfer", "error_fem", "order_fem"), rows,
                     title=f"reference: {self.reference_kind}; Richardson orders "
                           f"{np.round(self.richardson_order, 3).tolist()}",
                     formats={"error_transfer": ".3e", "order_transfer": ".2f", "error_fem": ".3e", "order_fem": ".2f"},
                     headers={"error_transfer": "max err (transfer)", "order_transfer": "order",
                              "error_fem": "max err (fem)", "order_fem": "order"},
                     widths={"order_transfer": 6, "error_fem": 14, "order_fem": 6}, missing="")

    def __repr__(self) -> str:
        return (f"ConvergenceStudy({len(self.segments)} levels {self.segments[0]}..{self.segments[-1]} segments, "
                f"{self.transfer.shape[1]} modes, reference {self.reference_kind})")

    def plot(self, ax=None, modes: Sequence[int] | None = None):
        """Relative error against stations, log-log, both methods; returns the axes."""
        return plot_convergence(self, ax=ax, modes=modes)


def _orders(err: np.ndarray, n: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        return np.log(err[:-1] / err[1:]) / np.log(n[1:, None] / n[:-1, None])


def _observed_order(f: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Order p per mode from the three finest levels: (f1-f2)/(f2-f3) = (h1^p-h2^p)/(h2^p-h3^p)."""
    h = 1.0 / n[-3:].astype(float)
    out = np.full(f.shape[1], np.nan)
    for k in range(f.shape[1]):
        f1, f2, f3 = f[-3:, k]
        if f2 == f3 or f1 == f2:
            continue
        ratio = (f1 - f2) / (f2 - f3)
        if ratio <= 1:
            continue

        def eq(p: float, ratio: float = ratio) -> float:
            return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio

        try:
            out[k] = brentq(eq, 0.05, 20.0)
        except ValueError:
            pass
    return out


def richardson(f_coarse: np.ndarray, f_fine: np.ndarray, n_coarse: int, n_fine: int,
               order: float | np.ndarray = 2.0) -> np.ndarray:
    """Richardson extrapolation of values converging as O(h^order), h = 1/n."""
    ratio = (n_fine / n_coarse) ** np.asarray(order, dtype=float)
    return f_fine + (f_fine - f_coarse) / (ratio - 1.0)


def convergence(family: Callable[[int], Blade], refinements: Sequence[int], rpm: float = 0.0,
                axis: str = "flatwise", modes: int = DEFAULT_MODES, reference: Sequence[float] | None = None,
                fem: bool = True, fem_mass: str = "distributed", elements_per_segment: int = 1,
                order: float | str = 2.0) -> ConvergenceStudy:
    """Solve ``family(n)`` for every ``n`` in ``refinements`` with both methods.

    Parameters
    ----------
    family : callable
        ``n -> Blade``: the blade cut into ``n`` segments.
    refinements : sequence of int
        Increasing segment counts (at least 2; 3 for ``order="observed"``).
    rpm : float
        Rotor speed, RPM (default 0).
    axis : str
        As in `mykl.solve` (default ``"flatwise"``).
    modes : int
        How many of the lowest modes (default `mykl.options.DEFAULT_MODES`, 5).
    reference : sequence of float, optional
        Exact frequencies, rad/s, ``modes`` values (default: the Richardson extrapolation of the
        two finest transfer-matrix levels).
    fem : bool
        Whether to run `mykl.fem.solve` on every level as well (default True).
    fem_mass : str
        The FE mass model, as ``mass`` in `mykl.fem.solve` (default ``"distributed"``).
    elements_per_segment : int
        FE elements per segment (default 1).
    order : float or str
        The transfer-matrix order of convergence used by the extrapolation (default 2: the error
        falls as ``h^2``, ``h = 1/n``) or ``"observed"`` (each mode's order from the three finest levels).

    Returns
    -------
    ConvergenceStudy
        Frequencies (rad/s) by level and mode of both methods, the reference, the relative errors
        and their observed orders between successive levels.
    """
    if not callable(family):
        raise InputError(f"family: {shown(family)} is not a function; give a function n -> Blade, e.g. "
                         "lambda n: Blade.uniform(L, m, EI, segments=n)", field="family", value=family)
    n = np.array(check_counts("refinements", refinements, "segments", "a segment count"), dtype=int)
    if n.size < 2 or np.any(np.diff(n) <= 0):
        raise InputError(f"refinements: {shown(refinements)}; give at least two segment counts in increasing order, "
                         "e.g. [10, 20, 40]", field="refinements", value=refinements)
    fem = check_flag("fem", fem)
    if not isinstance(order, str):
        order = check_positive("order", order)
    blades = [family(int(k)) for k in n]
    transfer = np.array([_solve(b, rpm, axis=axis, modes=modes).omega for b in blades])
    fe = None
    if fem:
        fe = np.array([_fem.solve(b, rpm, axis=axis, modes=modes, mass=fem_mass,
                                  elements_per_segment=elements_per_segment).omega for b in blades])
    if order == "observed":
        if n.size < 3:
            raise InputError("order: 'observed' needs at least three refinements", field="order", value=order)
        p = _observed_order(transfer, n)
        p = np.where(np.isfinite(p), p, 2.0)
    elif isinstance(order, str):
        raise InputError(f"order: {order!r}; give a number or 'observed'", field="order", value=order)
    else:
        p = np.full(modes, float(order))
    rich = richardson(transfer[-2], transfer[-1], int(n[-2]), int(n[-1]), p)
    if reference is None:
        ref, kind = rich, "richardson"
    else:
        ref = as_array("reference", reference)
        if ref.shape != (modes,) or not np.all(np.isfinite(ref)) or np.any(ref < 0):
            raise InputError(f"reference: give {modes} finite frequencies >= 0 (rad/s), one per mode",
                             field="reference", value=reference)
        kind = "given"
    scale = np.where(ref == 0, 1.0, np.abs(ref))
    et = np.abs(transfer - ref) / scale
    ef = None if fe is None else np.abs(fe - ref) / scale
    return ConvergenceStudy(
        segments=n, stations=np.array([b.n_stations for b in blades]), transfer=transfer, fem=fe,
        reference=ref, reference_kind=kind, richardson=rich, richardson_order=p,
        errors_transfer=et, errors_fem=ef, order_transfer=_orders(et, n),
        order_fem=None if ef is None else _orders(ef, n))


def plot_convergence(study: ConvergenceStudy, ax=None, modes: Sequence[int] | None = None):
    """Log-log plot of relative frequency error against the number of stations (matplotlib, lazy)."""

    ks = [m - 1 for m in check_mode_numbers("modes", modes, study.transfer.shape[1])]
    ax = axes_of(ax)
    x = study.stations
    for k in ks:
        (line,) = ax.loglog(x, study.errors_transfer[:, k], "o-", label=f"transfer matrix, mode {k + 1}")
        if study.errors_fem is not None:
            ax.loglog(x, study.errors_fem[:, k], "s--", color=line.get_color(), label=f"FE, mode {k + 1}")
    ax.set_xlabel("stations")
    ax.set_ylabel(f"relative frequency error (vs {study.reference_kind} reference)")
    ax.set_title("frequency convergence: transfer matrix (circles)" + (", FE (squares)" if study.errors_fem is not None
                                                                      else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax


__all__ = ["ConvergenceStudy", "convergence", "plot_convergence", "richardson"]
