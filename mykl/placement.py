"""Frequency placement: the least tuning mass that moves chosen modes out of bands around n/rev.

    >>> import mykl
    >>> p = mykl.place(mykl.h3(), 203, [mykl.Target(mode=3, per_rev=5, margin=0.10)])
    >>> p.total_added_mass, p.per_rev_after, p.plot()

A blade whose natural frequency sits near an n/rev harmonic of the rotor speed resonates with the
airloads at that harmonic. Adding a point mass at a station where the mode moves (its
deflection squared is large there) lowers the mode's frequency most per unit mass: at rest
``d omega/d m_i = -omega Z_i^2 / (2 sum m Z^2)``; rotating, the mass also adds centrifugal tension
to the segments inboard of it, which stiffens (`mykl.sensitivity`). The design problem

    minimise  sum_i dm_i   over dm_i >= 0 at the chosen stations
    such that omega_k(dm) <= (1 - margin) n Omega   or   omega_k(dm) >= (1 + margin) n Omega

(for every target; or ``omega_k = omega_target``) is solved by SLSQP (`scipy.optimize.minimize`)
with the analytic gradients ``d omega_k / d m_i`` from the mode shapes, once for each side of each
band; the feasible answer with the least added mass is returned.

Stiffness instead of (or with) mass: each `mykl.Region` (a range of segments) scales its EI (flat,
edge) and/or GJ by a factor ``s_r`` within bounds; stiffening where the mode bends most (its
curvature squared, for torsion its twist rate squared) raises its frequency most. The cost becomes

    sum_i dm_i + c sum_r |s_r - 1|        (c = ``stiffness_cost``, mass per unit factor change),

made smooth by writing ``s_r = 1 + u_r - d_r`` with ``u_r, d_r >= 0`` (at the optimum one of them
is 0), with the gradients ``d omega / d s_r = sum_{j in r} p_j d omega / d p_j`` of
`mykl.stiffness_regions`.

The pitch link too: a `mykl.PitchLink` in ``stiffness`` (beside the regions) scales the root torsional spring
``k_p`` (`mykl.Blade.pitch_link_stiffness`) by a factor within its bounds, at the same cost per unit factor
change, with ``d omega / d s = k_p d omega / d k_p``; the first torsion frequency depends on it most. It acts in
the torsion analyses only (``axis="torsion"`` and flap-lag-torsion).

    >>> p = mykl.place(blade, 300, [mykl.Target(mode=1, per_rev=1.1, margin=0.03)], axis="torsion",
    ...                stiffness=[mykl.PitchLink(bounds=(0.25, 4.0))])  # a blade with gj and a finite link
    >>> p.pitch_link_factor, p.tuned.pitch_link_stiffness
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .blade import Blade, resolve
from .checks import RPM_TO_RAD_S, as_array, check_choice, check_indices, check_positive, speed_of
from .errors import InputError
from .plotting import axes_of
from .stiffness_regions import PitchLink, Region, ResolvedRegion, factor_gradient, resolve_regions, scaled
from .units import label


@dataclass(frozen=True)
class Target:
    """One mode's placement goal: out of ``margin`` (fraction) around ``per_rev`` times the rotor speed,
    or onto the frequency ``omega`` (rad/s). ``mode`` is 1-based among the analysis's modes."""

    mode: int
    per_rev: float | None = None
    margin: float = 0.10
    omega: float | None = None


@dataclass(frozen=True, eq=False)
class PlacementResult:
    """Added masses (blade units, per station, root first), the tuned blade, the frequencies before and after."""

    blade: Blade
    tuned: Blade
    rpm: float
    axis: str
    targets: tuple[Target, ...]
    added_mass: np.ndarray
    omega_before: np.ndarray
    omega_after: np.ndarray
    success: bool
    message: str
    regions: tuple[Region | PitchLink, ...] = ()
    stiffness_factors: np.ndarray = field(default_factory=lambda: np.ones(0))

    @property
    def total_added_mass(self) -> float:
        return float(self.added_mass.sum())

    @property
    def pitch_link_factor(self) -> float:
        """The factor on the pitch-link stiffness (1.0 unless a `PitchLink` was a design variable); the tuned
        blade's ``pitch_link_stiffness`` is this times the blade's."""
        return next((float(s) for g, s in zip(self.regions, self.stiffness_factors) if isinstance(g, PitchLink)),
                    1.0)

    @property
    def per_rev_before(self) -> np.ndarray:
        """Frequencies before, per rev (NaN at rest)."""
        return self._per_rev(self.omega_before)

    @property
    def per_rev_after(self) -> np.ndarray:
        """Frequencies after, per rev (NaN at rest)."""
        return self._per_rev(self.omega_after)

    def _per_rev(self, omega: np.ndarray) -> np.ndarray:
        if self.rpm == 0:
            return np.full(omega.shape, np.nan)
        return omega / (self.rpm * RPM_TO_RAD_S)

    def __repr__(self) -> str:
        length = label(self.blade.units, "length")
        where = ", ".join(f"{m:.4g} at r = {r:g} {length}" for m, r in zip(self.added_mass, self.blade.radius)
                          if m > 0)
        if self.rpm > 0:
            b, a, num, unit = self.per_rev_before, self.per_rev_after, "{:.3f}", "/rev"
        else:
            b, a, num, unit = self.omega_before, self.omega_after, "{:.4g}", " rad/s"
        modes = "; ".join(f"mode {t.mode}: {num.format(b[t.mode - 1])} -> {num.format(a[t.mode - 1])}{unit}"
                          for t in self.targets)
        stiff = "".join(f"; {'/'.join(g.fields)} x {s:.4g} ({_where(g, length)})"
                        for g, s in zip(self.regions, self.stiffness_factors))
        return (f"PlacementResult({self.axis}, {self.rpm:g} RPM, added mass {self.total_added_mass:.4g} "
                f"{label(self.blade.units, 'mass')} "
                f"({where or 'none'}){stiff}; {modes}; {'ok' if self.success else self.message})")

    def plot(self, ax=None, rpm: Sequence[float] | None = None, per_rev: int = 8):
        """Fan diagram of the tuned blade (solid) over the original (dashed); returns the axes."""

        from .fans import fan

        speeds = np.linspace(0.0, 1.2 * self.rpm, 31) if rpm is None else as_array("rpm", rpm)
        ax = axes_of(ax, (7, 5))
        n = max(t.mode for t in self.targets) + 1
        before = fan(self.blade, speeds, axis=self.axis, modes=n, progress=False)
        after = fan(self.tuned, speeds, axis=self.axis, modes=n, progress=False)
        after.plot(ax=ax, per_rev=per_rev)
        for c in range(before.n_curves):
            ax.plot(before.rpm, before.cpm[c], "--", color="0.5", lw=1, label="original" if c == 0 else None)
        ax.axvline(self.rpm, color="k", lw=0.8)
        stiff = "".join(f", {'/'.join(g.fields)} x {s:.3g}" for g, s in zip(self.regions, self.stiffness_factors))
        ax.set_title(f"{self.blade.name or 'blade'}: tuned with {self.total_added_mass:.3g} "
                     f"{label(self.blade.units, 'mass')} added{stiff} (dashed: original)", fontsize=10)
        ax.legend(loc="upper left", fontsize=8)
        return ax


def _where(region: Region | PitchLink, length: str) -> str:
    if isinstance(region, PitchLink):
        return "root"
    if region.stations is not None:
        return f"stations {region.stations[0]}-{region.stations[1]}"
    return f"r {region.radius[0]:g}-{region.radius[1]:g} {length}"


def _targets(targets) -> tuple[Target, ...]:
    out = []
    for t in targets if isinstance(targets, (list, tuple)) else [targets]:
        t = _target(t)
        out.append(t)
    if not out:
        raise InputError("targets: no target given; give at least one Target(mode, per_rev=n, margin=...) or "
                         "Target(mode, omega=...)", field="targets", value=targets)
    return tuple(out)


def _target(t) -> Target:
    """One target checked: a Target (or the dict of its fields) with exactly one of per_rev and omega."""
    try:
        t = Target(**t) if isinstance(t, dict) else t
    except TypeError as exc:
        raise InputError(f"targets: {exc}; a target has the fields mode, per_rev, margin and omega",
                         field="targets", value=t) from None
    if not isinstance(t, Target) or (t.per_rev is None) == (t.omega is None):
        raise InputError("targets: each target is a Target(mode, per_rev=n, margin=...) or Target(mode, "
                         "omega=...), exactly one of per_rev and omega", field="targets", value=t)
    given = [t.margin] + [v for v in (t.per_rev, t.omega) if v is not None]  # margin is never optional
    numbers_ok = all(not isinstance(v, (bool, np.bool_)) and isinstance(v, (int, float, np.integer, np.floating))
                     and abs(v) < 1e300 for v in given)  # finite (and an int too large for a float is refused)
    mode_ok = isinstance(t.mode, (int, np.integer)) and not isinstance(t.mode, (bool, np.bool_)) and t.mode >= 1
    if not (mode_ok and numbers_ok) or not 0 < t.margin < 1 or (t.omega is not None and t.omega <= 0) \
            or (t.per_rev is not None and t.per_rev <= 0):
        raise InputError("targets: mode is a 1-based int, margin a fraction in (0, 1), per_rev or omega a "
                         "positive number", field="targets", value=t)
    return t


class _Model:
    """omega(x) and d omega/d x, memoised on the last point; ``x = [dm at the stations, u, d]`` with the
    regions' factors ``s = 1 + u - d``."""

    def __init__(self, blade: Blade, rpm: float, axis: str, stations: np.ndarray, modes: int,
                 regions: tuple[ResolvedRegion, ...] = ()):
        self.blade, self.rpm, self.axis, self.stations, self.modes = blade, rpm, axis, stations, modes
        self.regions = regions
        self._key, self._val = None, None

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Added masses and the regions' factors."""
        n, k = self.stations.size, len(self.regions)
        return np.maximum(x[:n], 0.0), 1.0 + x[n:n + k] - x[n + k:]

    def tuned(self, x: np.ndarray) -> Blade:
        dm, factors = self.split(x)
        m = np.array(self.blade.mass)
        m[self.stations] += dm
        return self.blade.replace(mass=m, **scaled(self.blade, self.regions, factors))

    def _name(self, field: str) -> str:
        """The sensitivity name of a stiffness field in this analysis."""
        return "ei" if self.axis in ("flatwise", "edgewise") else field

    def __call__(self, x: np.ndarray):
        from .solver import solve

        key = tuple(np.round(x, 15))
        if key != self._key:
            r = solve(self.tuned(x), self.rpm, self.axis, modes=self.modes)
            parts = [r.sensitivity("mass")[:, self.stations]] if self.stations.size else []
            if self.regions:
                fields = {f for g in self.regions for f in g.fields}
                g = factor_gradient(self.blade, self.regions, {f: r.sensitivity(self._name(f)) for f in fields})
                parts += [g, -g]
            self._key, self._val = key, (r.omega, np.hstack(parts))
        return self._val


def _constraints(model: _Model, targets: tuple[Target, ...], sides: tuple[int, ...], Om: float):
    cons = []
    for t, side in zip(targets, sides):
        k = t.mode - 1
        if t.omega is not None:
            cons.append({"type": "eq", "fun": lambda x, k=k, w=t.omega: (model(x)[0][k] - w) / w,
                         "jac": lambda x, k=k, w=t.omega: model(x)[1][k] / w})
            continue
        edge = t.per_rev * Om * (1.0 + side * t.margin)
        # side -1: omega <= edge (below the band); side +1: omega >= edge (above it)
        cons.append({"type": "ineq", "fun": lambda x, k=k, e=edge, s=side: s * (model(x)[0][k] - e) / e,
                     "jac": lambda x, k=k, e=edge, s=side: s * model(x)[1][k] / e})
    return cons


def _stations(blade: Blade, stations, regions) -> np.ndarray:
    """Station indices where tuning mass may go: default every station outboard of the root, or none when
    stiffness regions are given."""
    if stations is None:
        return np.arange(1, blade.n_stations) if not regions else np.zeros(0, dtype=int)
    st = np.array(check_indices("stations", stations, 1, blade.n_stations - 1,
                                "a station index (the root cannot move)"), dtype=int)
    if np.unique(st).size != st.size:
        twice = int(next(j for j in st if np.count_nonzero(st == j) > 1))
        raise InputError(f"stations: station {twice} is given twice; give each station once (its added mass is one "
                         "design variable)", field="stations", value=stations)
    if st.size == 0 and not regions:
        raise InputError(f"stations: give station indices from 1 to {blade.n_stations - 1} (the root cannot move)",
                         field="stations", value=stations)
    return st


def _solve_sides(model: _Model, tg: tuple[Target, ...], Om: float, cap: float, cost: float):
    """SLSQP for each choice of band sides; the feasible answer of least cost (or None)."""
    from scipy.optimize import minimize

    n, k = model.stations.size, len(model.regions)
    weights = np.concatenate([np.ones(n), np.full(2 * k, cost)]) / cap
    bounds = ([(0.0, cap)] * n + [(0.0, g.high - 1.0) for g in model.regions]
              + [(0.0, 1.0 - g.low) for g in model.regions])
    x0 = np.concatenate([np.full(n, 1e-3 * cap), np.zeros(2 * k)])
    best = None
    side_choices = [(-1, 1) if t.per_rev is not None else (0,) for t in tg]
    for sides in itertools.product(*side_choices):
        cons = _constraints(model, tg, sides, Om)
        res = minimize(lambda x: float(weights @ x), x0, jac=lambda x: weights, method="SLSQP", bounds=bounds,
                       constraints=cons, options={"maxiter": 200, "ftol": 1e-12})
        feasible = all(c["fun"](res.x) >= -1e-8 if c["type"] == "ineq" else abs(c["fun"](res.x)) <= 1e-8
                       for c in cons)
        if feasible and (best is None or weights @ res.x < weights @ best.x):
            best = res
    return best


def _before(blade: Blade, rpm: float, axis: str, top: int) -> tuple[int, np.ndarray]:
    """The number of modes to follow and the blade's frequencies: the targets' highest mode and the one above it,
    or that mode alone where the lumped blade has no more; a target beyond its modes is refused naming targets."""
    from .solver import solve

    for modes in (top + 1, top):
        try:
            return modes, solve(blade, rpm, axis, modes=modes).omega
        except InputError as exc:
            if exc.field != "modes":
                raise
            reason = str(exc).partition(": ")[2]
    raise InputError(f"targets: mode {top} is not a mode of this blade: {reason}", field="targets", value=top)


def place(blade: Blade | str, rpm: float | None, targets, stations: Sequence[int] | None = None,
          axis: str = "flatwise", max_mass: float | None = None,
          stiffness: Sequence[Region | PitchLink] | Region | PitchLink | None = None,
          stiffness_cost: float | None = None) -> PlacementResult:
    """The least added station mass (and stiffness change) that meets the frequency ``targets`` (module text).

    Parameters
    ----------
    blade : Blade, bundled name or file.
    rpm : float, rotor speed (RPM); default the blade's ``nominal_rpm``.
    targets : Target or sequence of Target (or dicts with its fields).
    stations : indices (root first) where tuning mass may be added; default every station outboard of
        the root, or none when ``stiffness`` is given (then give them to combine mass and stiffness).
    axis : "flatwise", "edgewise", "coupled" or "torsion" (stiffness regions on "gj" and the pitch link only:
        the uncoupled torsion feels the station masses only through the trapeze effect, and takes no tuning
        masses).
    max_mass : float, optional
        Upper bound of the mass added at any one station (mass units); default the blade's total mass.
    stiffness : Region, PitchLink or a sequence of them, optional
        Regions whose stiffness (``fields``: "ei_flat", "ei_edge", "gj" as the analysis sees them) one
        factor per region scales, within the region's ``bounds``; and at most one `PitchLink`, whose factor
        within its ``bounds`` scales the blade's (finite) ``pitch_link_stiffness`` (``axis="torsion"`` and
        flap-lag-torsion only). The factors are reported as ``stiffness_factors``, in the order given (the
        link's also as ``pitch_link_factor``).
    stiffness_cost : float, optional
        Cost of a unit change of a factor (``|s - 1| = 1``, a doubling), in mass units, against the added
        mass; default the blade's total mass. With stiffness only, the sum of ``|s_r - 1|`` is minimised
        whatever its value.

    Returns
    -------
    PlacementResult
        ``added_mass`` per station, ``stiffness_factors`` per region (and pitch link), the tuned blade and
        the frequencies before and after (solved again on the tuned blade).
    """
    from .solver import solve

    blade = resolve(blade)
    rpm = speed_of(blade, rpm)
    check_choice("axis", axis, ("flatwise", "edgewise", "coupled", "torsion"))
    tg = _targets(targets)
    kind = "flt" if axis == "coupled" and blade.has_torsion else axis
    regions = () if stiffness is None else resolve_regions(blade, stiffness, kind)
    if axis == "torsion" and (not regions or stations is not None):
        name, value = ("stations", stations) if stations is not None else ("stiffness", stiffness)
        raise InputError(f"{name}: tuning masses are not placed in the uncoupled torsion analysis (it feels the "
                         "station masses only through the trapeze effect of their tension); give "
                         "stiffness=[mykl.Region(..., fields=('gj',))] and/or mykl.PitchLink(bounds=...) and no "
                         "stations (or axis='coupled')", field=name, value=value)
    st = _stations(blade, stations, regions)
    Om = rpm * RPM_TO_RAD_S
    if Om == 0 and any(t.per_rev is not None for t in tg):
        raise InputError("rpm: n/rev bands need a rotor speed > 0", field="rpm", value=rpm)
    cost = blade.total_mass if stiffness_cost is None else check_positive("stiffness_cost", stiffness_cost)
    modes, before = _before(blade, rpm, axis, max(t.mode for t in tg))
    model = _Model(blade, rpm, axis, st, modes, regions)
    cap = blade.total_mass if max_mass is None else check_positive("max_mass", max_mass)
    res = _solve_sides(model, tg, Om, cap, cost)
    if res is None:
        raise InputError(f"targets: no tuning within the bounds (max_mass = {cap:g} per station and the regions' "
                         "factor bounds) meets the targets; allow more stations, mass or stiffness change",
                         field="targets", value=targets)
    x = np.array(res.x)
    x[: st.size] = np.where(x[: st.size] > 1e-9 * cap, x[: st.size], 0.0)
    x[st.size:] = np.where(x[st.size:] > 1e-12, x[st.size:], 0.0)
    dm, factors = model.split(x)
    added = np.zeros(blade.n_stations)
    added[st] = dm
    tuned = model.tuned(x)
    after = solve(tuned, rpm, axis, modes=modes).omega
    for arr in (added, before, after, factors):
        arr.setflags(write=False)
    return PlacementResult(blade=blade, tuned=tuned, rpm=rpm, axis=axis, targets=tg, added_mass=added,
                           omega_before=before, omega_after=after, success=bool(res.success), message=res.message,
                           regions=tuple(g.region for g in regions), stiffness_factors=factors)
