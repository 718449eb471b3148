"""The result of a fan sweep: tracked curves, exports, n/rev crossings, placement, Southwell fits."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..blade import Blade
from ..checks import (
    RPM_TO_RAD_S,
    as_pair,
    check_choice,
    check_count,
    check_counts,
    check_range,
    check_rpm,
    rad_s_to_cpm,
    rpm_to_rad_s,
)
from ..errors import InputError, shown
from ..flt import needs_torsion
from ..results import ModalResult
from ..solver import solve
from ..tables import Table
from .tracking import mac_matrix, tracked_shapes


@dataclass(frozen=True, eq=False)
class FanResult:
    """Natural frequencies of tracked modes over a range of rotor speeds (a fan diagram).

    ``omega`` (curves, speeds) in rad/s; `cpm`, `hz`, `per_rev` (NaN at 0 RPM). Curve ``c``
    is mode ``index[c]`` (1-based, numbered by frequency at the first speed) of family
    ``family[c]`` ("flatwise", "edgewise", "coupled" or "torsion"), followed by shape continuity.
    ``flap_fraction`` (curves, speeds): share of the kinetic energy in flatwise motion
    (1 flatwise, 0 edgewise and torsion, in between for coupled modes); `torsion_fraction`: its share in
    torsion (a fan whose modes can twist, `has_torsion`); `character`: the
    dominant motion ("flap", "lag" or "torsion") of each curve at each speed. ``results[family][i]`` is the
    full `ModalResult` at speed ``rpm[i]`` (its modes in ascending order; ``perm[c, i]``
    is curve c's position in it). ``mac_min[family][i]``: the smallest MAC of the step
    into speed i, over simple roots (1 = the shapes did not change; well below 1 the shapes
    changed much within the step: a veering, or a step too coarse; below 0.5 `fan` warns).
    ``convention``: the model ("default" or "thesis", as in `mykl.solve`). ``fallbacks[family]``:
    the speeds (RPM) where the fast path could not vouch for its roots and the speed was solved on its
    own: with the transfer method, the speeds whose predicted roots the exact count did not confirm
    (the full search ran there); with the eigen method, the speeds of the batched solve whose roots
    were not certified (`mykl.eigen_speeds`: `mykl.solve` ran there). Same results, more time;
    empty when the fast path held everywhere.
    """

    blade: Blade
    axis: str
    rpm: np.ndarray
    omega: np.ndarray
    family: tuple[str, ...]
    index: tuple[int, ...]
    flap_fraction: np.ndarray
    perm: np.ndarray
    results: Mapping[str, tuple[ModalResult, ...]]
    mac_min: Mapping[str, np.ndarray]
    operating_rpm: float | None = None
    pitch: float = 0.0
    convention: str = "default"
    fallbacks: Mapping[str, tuple[float, ...]] = field(default_factory=dict)
    blades: int | None = None

    def __post_init__(self) -> None:
        for name in ("rpm", "omega", "flap_fraction", "perm"):
            arr = np.array(getattr(self, name), copy=True)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        for arr in self.mac_min.values():
            arr.setflags(write=False)
        # the per-family tables read-only too: mappings that cannot be changed, tuples for the per-speed results
        object.__setattr__(self, "results", MappingProxyType({k: tuple(v) for k, v in self.results.items()}))
        object.__setattr__(self, "mac_min", MappingProxyType(dict(self.mac_min)))
        object.__setattr__(self, "fallbacks", MappingProxyType({k: tuple(v) for k, v in self.fallbacks.items()}))

    # ---- units
    @property
    def n_curves(self) -> int:
        """Number of tracked curves (rows of ``omega``)."""
        return int(self.omega.shape[0])

    @property
    def speed(self) -> np.ndarray:
        """Rotor speed Omega in rad/s."""
        return rpm_to_rad_s(self.rpm)

    @property
    def cpm(self) -> np.ndarray:
        """(curves, speeds) natural frequencies in cycles per minute."""
        return rad_s_to_cpm(self.omega)

    @property
    def hz(self) -> np.ndarray:
        """(curves, speeds) natural frequencies in Hz."""
        return self.omega / (2 * math.pi)

    @property
    def per_rev(self) -> np.ndarray:
        """(curves, speeds) frequencies in per rev, ``omega / Omega`` (NaN at 0 RPM)."""
        with np.errstate(all="ignore"):
            return np.where(self.rpm > 0, self.omega / np.where(self.rpm > 0, self.speed, 1.0), np.nan)

    @property
    def degenerate(self) -> np.ndarray:
        """(curves, speeds): True where the curve's frequency repeats another computed mode's (relative 1e-9).

        At a repeated root (the rigid flap and lag pair of a hinged blade at rest, an exact flap-lag
        crossing) the mode shape is any combination of the pair, so its flap fraction means nothing there.
        """
        out = np.zeros(self.omega.shape, dtype=bool)
        for c in range(self.n_curves):
            fam = self.family[c]
            for i in range(self.rpm.size):
                w = self.results[fam][i].omega
                j = self.perm[c, i]
                others = np.delete(w, j)
                out[c, i] = bool(np.any(np.abs(others - w[j]) <= 1e-9 * max(abs(w[j]), 1e-12 * (1 + abs(w).max()))))
        return out

    def _per_curve(self, quantity: str) -> np.ndarray:
        """(curves, speeds): the per-mode ``quantity`` of each result (a `ModalResult` property), curve by curve."""
        return np.array([[getattr(self.results[self.family[c]][i], quantity)[self.perm[c, i]]
                          for i in range(self.rpm.size)] for c in range(self.n_curves)],
                        dtype=object if quantity == "character" else float).reshape(self.n_curves, self.rpm.size)

    @property
    def character(self) -> np.ndarray:
        """(curves, speeds): each curve's dominant motion at each speed, "flap", "lag" or "torsion".

        The `ModalResult.character` of its mode (coupled flap-lag: by `flap_fraction`; flap-lag-torsion:
        the largest kinetic-energy share of flap, lag and torsion).
        """
        return self._per_curve("character")

    @property
    def torsion_fraction(self) -> np.ndarray:
        """(curves, speeds): each curve's share of the kinetic energy in torsion, 0..1 (the
        flap-lag-torsion modes' `mykl.flt.FLTResult.torsion_fraction`; 1 for the torsion family, 0 for
        bending analyses, which have no twist degree of freedom)."""
        return self._per_curve("torsion_fraction")

    @property
    def has_torsion(self) -> bool:
        """True when the fan's modes can twist: a torsion family or flap-lag-torsion coupled modes."""
        return any(needs_torsion(self.blade, fam) for fam in set(self.family))

    @property
    def labels(self) -> list[str]:
        """Curve names: "flatwise 1", "edgewise 2", "torsion 1", "coupled 3 (flap)", "coupled 1 (flap to lag)",
        "coupled 2 (flap to torsion)" (character at the first and last speed) ..."""
        out = []
        character = self.character
        for c in range(self.n_curves):
            s = f"{self.family[c]} {self.index[c]}"
            if self.family[c] == "coupled":
                ok = np.flatnonzero(~self.degenerate[c])  # a repeated root's shape is arbitrary: skip it
                ok = ok if ok.size else np.arange(self.rpm.size)
                first, last = character[c, ok[[0, -1]]]
                s += f" ({first})" if first == last else f" ({first} to {last})"
            out.append(s)
        return out

    def curve(self, family: str, index: int) -> int:
        """Row of ``omega`` for mode ``index`` (1-based) of ``family``.

        Parameters
        ----------
        family : str
            ``"flatwise"``, ``"edgewise"``, ``"coupled"`` or ``"torsion"``.
        index : int
            Mode number within the family, 1-based.

        Returns
        -------
        int
            The curve's row in ``omega``, ``cpm``, ``labels`` (``KeyError`` if the fan has no such curve; an
            `InputError` if ``family`` or ``index`` is not a family or a mode number).
        """
        check_choice("family", family, ("flatwise", "edgewise", "coupled", "torsion"))
        index = check_count("index", index, "modes", "a mode number")
        for c in range(self.n_curves):
            if self.family[c] == family and self.index[c] == index:
                return c
        raise KeyError(f"no curve {family} {index}; curves are {self.labels}")

    # ---- exports
    def table(self) -> Table:
        """The curves as a long table, one row per curve and speed.

        Returns
        -------
        Table
            Columns ``rpm`` (RPM), ``family``, ``mode`` (1-based), ``omega_rad_s`` (rad/s), ``cpm``,
            ``hz``, ``per_rev`` (``omega / Omega``) and ``flap_fraction`` (dimensionless, 1 = all flap);
            a fan whose modes can twist (`has_torsion`: the torsion family, flap-lag-torsion) adds
            ``torsion_fraction`` (dimensionless, 1 = all torsion) and ``character`` ("flap", "lag" or
            "torsion", as `character`).
        """
        cols = ["rpm", "family", "mode", "omega_rad_s", "cpm", "hz", "per_rev", "flap_fraction"]
        pr = self.per_rev
        twist = self.has_torsion
        if twist:
            cols += ["torsion_fraction", "character"]
            torsion, character = self.torsion_fraction, self.character
        rows = []
        for c in range(self.n_curves):
            for i, r in enumerate(self.rpm):
                row = {"rpm": float(r), "family": self.family[c], "mode": self.index[c],
                       "omega_rad_s": float(self.omega[c, i]), "cpm": float(self.cpm[c, i]),
                       "hz": float(self.hz[c, i]), "per_rev": float(pr[c, i]),
                       "flap_fraction": float(self.flap_fraction[c, i])}
                if twist:
                    row.update(torsion_fraction=float(torsion[c, i]), character=str(character[c, i]))
                rows.append(row)
        return Table(tuple(cols), rows, title=f"{self.blade.name or 'blade'}: fan diagram ({self.axis})",
                     formats={"rpm": ".6g", "omega_rad_s": ".8g", "cpm": ".8g", "hz": ".8g", "per_rev": ".6g",
                              "flap_fraction": ".4f", "torsion_fraction": ".4f"})

    def to_csv(self, path: str | Path | None = None) -> str:
        """Write the curves (see `table`) as full-precision CSV.

        Parameters
        ----------
        path : str or Path, optional
            File to write (default: none, only the text is returned).

        Returns
        -------
        str
            The CSV text, one header line.
        """
        return self.table().to_csv(path)

    def __repr__(self) -> str:
        return (f"FanResult({self.blade.name or 'blade'}, axis={self.axis!r}, {self.rpm.size} speeds "
                f"{self.rpm[0]:g}..{self.rpm[-1]:g} RPM, curves={self.labels})")

    # ---- analysis
    def _mode_at(self, c: int, rpm: float, cache: dict[float, ModalResult] | None = None) -> tuple[float, float]:
        """(omega rad/s, MAC) of curve c at ``rpm`` from a fresh `mykl.solve`, identified by shape."""
        fam = self.family[c]
        i = int(np.argmin(np.abs(self.rpm - rpm)))
        ref = self.results[fam][i]
        key = (fam, float(rpm))
        res = cache.get(key) if cache is not None else None
        if res is None:
            res = solve(self.blade, rpm=float(rpm), axis=fam, modes=ref.n_modes, pitch=self.pitch,
                        convention=self.convention)
            if cache is not None:
                cache[key] = res
        shapes, mass = tracked_shapes(ref)
        mac = mac_matrix(shapes[self.perm[c, i]][None], tracked_shapes(res)[0], mass)[0]
        j = int(np.argmax(mac))
        return float(res.omega[j]), float(mac[j])

    def crossings(self, per_rev: Iterable[int] | int = range(1, 9), xtol: float = 1e-10) -> Table:
        """Every intersection of a curve with an n/rev line, root-found on the solver.

        Grid sign changes of ``omega_c - n Omega`` bracket each crossing; the crossing speed
        is then found by `scipy.optimize.brentq`, each evaluation a fresh `mykl.solve` at
        that speed with the mode identified by shape (MAC against the nearest swept speed),
        to a relative speed tolerance ``xtol``. A curve that lies on an n/rev line over a
        whole interval (the rigid flap mode of a hinged blade with zero offset is exactly
        1/rev) is a coincidence, not a crossing, and is left out (noted in the table).

        Parameters
        ----------
        per_rev : int or iterable of int
            The n/rev harmonics n, integers from 1 to 50 (default 1 to 8).
        xtol : float
            Relative tolerance on the crossing speed (dimensionless, default 1e-10).

        Returns
        -------
        Table
            Columns ``label`` (the curve), ``n``, ``rpm`` (RPM), ``cpm`` (= n rpm, the frequency),
            ``hz``, ``per_rev`` (= n) and ``direction`` (the mode "rising" above the line with speed
            or "falling" below it), sorted by speed.
        """
        from scipy.optimize import brentq

        ns = check_counts("per_rev", per_rev, what="an n/rev harmonic")
        xtol = check_range("xtol", xtol, "xtol", "a relative tolerance on the speed")
        rows, notes = [], []
        cache: dict[Any, ModalResult] = {}
        Om = self.speed
        labels = self.labels
        for c in range(self.n_curves):
            for n in ns:
                f = self.omega[c] - n * Om
                tiny = 1e-9 * np.maximum(self.omega[c], n * Om).clip(min=1e-300)
                zero = np.abs(f) <= tiny
                if np.count_nonzero(zero[self.rpm > 0]) >= 2:
                    notes.append(f"note: {labels[c]} coincides with {n}/rev (not a crossing)")
                    continue
                for i in range(self.rpm.size - 1):
                    if zero[i] and 0 < i and not zero[i - 1] and not zero[i + 1] and f[i - 1] * f[i + 1] < 0:
                        x, falling = float(self.rpm[i]), f[i - 1] > 0  # the grid hit the crossing (to 1e-9)
                    elif zero[i] or zero[i + 1] or f[i] * f[i + 1] > 0:
                        continue
                    else:
                        def h(x: float, c: int = c, n: int = n) -> float:
                            return self._mode_at(c, x, cache)[0] - n * x * RPM_TO_RAD_S

                        x = brentq(h, float(self.rpm[i]), float(self.rpm[i + 1]), xtol=xtol * float(self.rpm[i + 1]),
                                   rtol=4 * np.finfo(float).eps, maxiter=200)
                        falling = f[i] > 0
                    w, mac = self._mode_at(c, x, cache)
                    rows.append({"family": self.family[c], "mode": self.index[c], "label": labels[c], "n": n,
                                 "rpm": x, "cpm": rad_s_to_cpm(w), "hz": w / (2 * math.pi),
                                 "per_rev": w / rpm_to_rad_s(x),
                                 "direction": "falling" if falling else "rising", "mac": mac})
        rows.sort(key=lambda r: (r["rpm"], r["n"]))
        return Table(("label", "n", "rpm", "cpm", "hz", "per_rev", "direction"), rows,
                     title=f"{self.blade.name or 'blade'}: n/rev crossings ({self.axis})",
                     formats={"rpm": ".8g", "cpm": ".8g", "hz": ".6g", "per_rev": ".6f"}, notes=tuple(notes))

    def margins(self, rpm: float | None = None, margin: float = 10.0) -> Table:
        """Frequency placement at one rotor speed: each mode against the nearest n/rev harmonic.

        Frequencies come from a fresh `mykl.solve` at ``rpm``, modes identified by shape.

        Parameters
        ----------
        rpm : float, optional
            Rotor speed, RPM, > 0 (default: the fan's ``operating_rpm``).
        margin : float
            Placement margin, percent, 0 to 100 (default 10).

        Returns
        -------
        Table
            Columns ``mode``, ``cpm``, ``hz``, ``per_rev``, ``nearest_n`` (nearest harmonic n >= 1),
            ``separation_pct`` (``100 (omega - n Omega) / (n Omega)``, percent of the excitation
            frequency) and ``flag`` ("CLOSE" when ``|separation| < margin``); when the fan was
            given a blade count, the harmonics that reach the hub as well, those modes ranked first.
        """
        if rpm is None:
            rpm = self.operating_rpm
            if rpm is None:
                raise InputError("rpm: this fan has no operating speed; give the rotor speed in RPM", field="rpm")
        rpm = check_rpm(rpm)
        if rpm <= 0:
            raise InputError("rpm: frequency placement against n/rev needs a rotor speed > 0", field="rpm", value=rpm)
        margin = check_range("margin", margin, "margin", "a percentage; give a number such as 10")
        Om = rpm_to_rad_s(rpm)
        rows = []
        cache: dict[Any, ModalResult] = {}
        labels = self.labels
        for c in range(self.n_curves):
            w, _ = self._mode_at(c, rpm, cache)
            p = w / Om
            n = max(1, int(math.floor(p + 0.5)))
            sep = 100.0 * (p - n) / n
            rows.append({"mode": labels[c], "cpm": rad_s_to_cpm(w), "hz": w / (2 * math.pi), "per_rev": p,
                         "nearest_n": n, "separation_pct": sep, "flag": "CLOSE" if abs(sep) < margin else ""})
        columns = ("mode", "cpm", "hz", "per_rev", "nearest_n", "separation_pct", "flag")
        notes = ("separation = (omega - n Omega) / (n Omega), percent of the n/rev excitation frequency",)
        if self.blades is not None:
            rows, columns, notes = _rank_by_hub(self, rows, columns, notes, margin)
        return Table(columns, rows,
                     title=f"{self.blade.name or 'blade'}: frequency placement at {rpm:g} RPM (margin {margin:g} %)",
                     formats={"cpm": ".2f", "hz": ".3f", "per_rev": ".3f", "separation_pct": "+.1f",
                              "hub_separation_pct": "+.1f"}, notes=notes)

    def southwell(self, rpm_range: Sequence[float] | None = None) -> Table:
        """Least-squares Southwell fit ``omega^2 = omega_0^2 + K Omega^2`` per curve.

        K here is the secant slope over the range; it tends to the tangent d(omega^2)/d(Omega^2)
        at Omega = 0 as the range shrinks to small speeds.

        Parameters
        ----------
        rpm_range : (float, float), optional
            Lowest and highest rotor speed of the fit, RPM (default: every swept speed); it must
            hold at least 2 swept speeds.

        Returns
        -------
        Table
            Columns ``mode``, ``K`` (dimensionless), ``omega0`` (rad/s, the root of the fitted
            intercept; ``omega0_rad_per_s`` in the CSV), ``omega0_cpm``, ``r2`` (coefficient of
            determination of the fit in omega^2) and ``max_rel_residual`` (largest
            ``|omega_fit - omega| / omega``).
        """
        sel = np.ones(self.rpm.size, dtype=bool)
        if rpm_range is not None:
            lo, hi = (check_rpm(v, "rpm_range") for v in as_pair("rpm_range", rpm_range, "rotor speeds in RPM"))
            sel = (self.rpm >= lo) & (self.rpm <= hi)
        if np.count_nonzero(sel) < 2:
            raise InputError(f"rpm_range: {shown(rpm_range)} holds fewer than 2 swept speeds", field="rpm_range",
                             value=rpm_range)
        x = self.speed[sel] ** 2
        A = np.column_stack([np.ones_like(x), x])
        rows = []
        labels = self.labels
        for c in range(self.n_curves):
            y = self.omega[c, sel] ** 2
            (a, K), *_ = np.linalg.lstsq(A, y, rcond=None)
            fit = a + K * x
            ss_res = float(np.sum((y - fit) ** 2))
            ss_tot = float(np.sum((y - y.mean()) ** 2))
            r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
            w = self.omega[c, sel]
            with np.errstate(all="ignore"):
                rel = np.abs(np.sqrt(np.maximum(fit, 0.0)) - w) / np.where(w > 0, w, np.nan)
            w0 = math.sqrt(a) if a > 0 else 0.0
            rows.append({"mode": labels[c], "K": float(K), "omega0": w0, "omega0_cpm": rad_s_to_cpm(w0),
                         "r2": r2, "max_rel_residual": float(np.nanmax(rel)) if np.isfinite(rel).any() else 0.0})
        rng = f"{self.rpm[sel][0]:g}..{self.rpm[sel][-1]:g} RPM"
        return Table(("mode", "K", "omega0", "omega0_cpm", "r2", "max_rel_residual"), rows,
                     title=f"{self.blade.name or 'blade'}: Southwell fit omega^2 = omega0^2 + K Omega^2 over {rng}",
                     formats={"K": ".5f", "omega0": ".6g", "omega0_cpm": ".6g", "r2": ".8f", "max_rel_residual": ".2e"},
                     headers={"omega0_cpm": "omega0 (cpm)"}, units={"omega0": "rad/s"})

    def plot(self, ax=None, per_rev: int | Iterable[int] = 8, unit: str = "cpm", crossings: Table | None = None):
        """Fan diagram (matplotlib). See `mykl.fans.plot.plot_fan`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        per_rev : int or iterable of int
            The n/rev lines drawn: up to n (an int) or these harmonics (default up to 8).
        unit : str
            Frequency axis unit: ``"cpm"`` (default) or ``"hz"``.
        crossings : Table, optional
            A `crossings` table whose points are marked.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from .plot import plot_fan

        return plot_fan(self, ax=ax, per_rev=per_rev, unit=unit, crossings=crossings)


def _rank_by_hub(fan: FanResult, rows: list[dict[str, Any]], columns: tuple[str, ...], notes: tuple[str, ...],
                 margin: float) -> tuple[list[dict[str, Any]], tuple[str, ...], tuple[str, ...]]:
    """Margins with the blade count: the nearest harmonic that reaches the hub, those modes ranked first."""
    from ..hub import nearest_reaching, reaching_harmonics

    character = fan.character
    for c, row in enumerate(rows):
        # flap: the vertical shear's rule; lag and torsion (the pitch-link loads reach the swashplate as its
        # collective k N_b and its tilts k N_b +- 1): the in-plane rule
        flap = np.count_nonzero(character[c] == "flap") >= 0.5 * character[c].size
        family = "flatwise" if flap else "edgewise"
        n = row["nearest_n"]
        row["reaches_hub"] = "yes" if n in reaching_harmonics(fan.blades, family, n) else ""
        hub_n = nearest_reaching(row["per_rev"], fan.blades, family)
        row["hub_n"] = hub_n
        row["hub_separation_pct"] = 100.0 * (row["per_rev"] - hub_n) / hub_n
    rows = sorted(rows, key=lambda r: (r["reaches_hub"] != "yes", abs(r["hub_separation_pct"])))
    note = (f"{fan.blades} blades: flatwise (vertical) root loads reach the hub at k {fan.blades}/rev, edgewise "
            f"(in-plane) and torsion (pitch-link) at k {fan.blades} and k {fan.blades} +- 1/rev; modes whose nearest "
            "harmonic reaches the hub "
            "come first, ranked by their separation from the nearest hub-reaching harmonic (hub_n)")
    return rows, columns + ("reaches_hub", "hub_n", "hub_separation_pct"), notes + (note,)
