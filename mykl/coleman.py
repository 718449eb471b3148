"""Ground resonance: the Coleman model of a rotor's lag motion coupled with the hub on its landing gear.

The model (Coleman and Feingold, "Theory of Self-Excited Mechanical Oscillations of Helicopter
Rotors with Hinged Blades", NACA Report 1351, 1958) keeps, per blade, one degree of freedom, the
lag angle ``zeta_m`` about the lag hinge (radius ``e``; first and second mass moments ``S`` and
``I`` about it; positive in the direction of rotation), and for the airframe the in-plane hub
displacements ``x``, ``y`` on springs ``K_x``, ``K_y`` with dampers ``C_x``, ``C_y``. Blade ``m``
sits at ``psi_m = Omega t + 2 pi m / N_b``. Linearised, from Lagrange's equations::

    I (zeta_m'' + w_lag^2 zeta_m) + C zeta_m' + S (-x'' sin psi_m + y'' cos psi_m) = 0
    (M + N_b m_b) x'' + C_x x' + K_x x - S sum_m (zeta_m sin psi_m)'' = 0
    (M + N_b m_b) y'' + C_y y' + K_y y + S sum_m (zeta_m cos psi_m)'' = 0

with ``w_lag`` the blade's rotating lag frequency (``I w_lag^2 = K_spring + e S Omega^2`` for a rigid
blade; here the first edgewise frequency from `mykl.solve`, so the blade's elasticity and root
spring are in it) and ``C`` the lag damper. In the multiblade coordinates
``zeta_1c = (2/N_b) sum zeta_m cos psi_m``, ``zeta_1s = (2/N_b) sum zeta_m sin psi_m`` (N_b >= 3: the
collective and differential lag modes do not move the hub) the coefficients are constant::

    (N_b/2) [I (zc'' + 2 Omega zs' + (w_lag^2 - Omega^2) zc) + C (zc' + Omega zs)] + (N_b S/2) y'' = 0
    (N_b/2) [I (zs'' - 2 Omega zc' + (w_lag^2 - Omega^2) zs) + C (zs' - Omega zc)] - (N_b S/2) x'' = 0

and the motion is ``exp(s t)`` with ``s`` the eigenvalues of the 8x8 first-order system (all of
them, by `numpy.linalg.eigvals` of the companion matrix: none is missed). A positive real part is
an instability: ground resonance.

Classic results (used as checks)
--------------------------------
Isotropic hub (``K_x = K_y``, ``M``, no damping), complex coordinates ``z = x + i y``,
``B = zc + i zs`` and ``exp(i w t)``: the characteristic equation is the quartic::

    (w_h^2 - w^2) (w_lag^2 - (w - Omega)^2) = eps w^4,   eps = N_b S^2 / (2 I (M + N_b m_b)),

``w_h^2 = K / (M + N_b m_b)``. Its modes are the hub mode ``w_h`` and the lag modes seen in the fixed
frame at ``Omega +- w_lag``. For ``w_lag < Omega`` the regressing lag mode ``Omega - w_lag`` can meet
the hub mode; near the coincidence the roots are complex (an instability) when::

    |w_h - (Omega - w_lag)| < sqrt(eps w_h^3 / w_lag)        (weak coupling, eps << 1)

with the largest growth rate ``sqrt(eps w_h^3 / (4 w_lag))`` at the coincidence. With dampers,
the same expansion gives **Deutsch's criterion** (Deutsch, "Ground Vibrations of Helicopters",
Journal of the Aeronautical Sciences 13(5), 1946): no speed is unstable when::

    eta_h eta_lag > eps w_h^3 / (4 w_lag),   eta_h = C_h / (2 (M + N_b m_b)),  eta_lag = C / (2 I),

i.e. ``C_h C > N_b S^2 w_h^3 / (2 w_lag)`` at the coincidence (`deutsch_damper`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .blade import Blade, resolve
from .checks import as_array, check_count, check_nonnegative, check_positive, check_range, rpm_to_rad_s
from .errors import InputError, shown
from .plotting import axes_pair
from .response import readonly
from .root import hinge_moments, rigid_inertia, root_damper
from .units import check_units, label


def _pair(name: str, value) -> tuple[float, float]:
    vals = as_array(name, [value] if np.ndim(value) == 0 else value)
    if vals.size not in (1, 2):
        raise InputError(f"{name}: {shown(value)}; give one number (both directions) or a pair (x, y)",
                         field=name, value=value)
    x, y = (float(vals[0]), float(vals[-1]))
    return x, y


@dataclass(frozen=True)
class Coleman:
    """The Coleman ground-resonance model's constants (see the module docstring).

    Parameters
    ----------
    blades : int
        N_b >= 3.
    lag_inertia, lag_moment : float
        ``I`` (mass*length^2) and ``S`` (mass*length) of one blade about its lag hinge.
    blade_mass : float
        ``m_b`` of one blade (mass); it moves with the hub.
    lag_damper : float
        ``C`` (force*length*s/rad) per blade.
    hub_mass, hub_stiffness, hub_damping : (x, y) pairs
        Effective airframe mass at the hub (without the blades), landing-gear stiffness
        (force/length) and damping (force*s/length) in the two in-plane directions.
    units : str
        The unit system of the numbers ("ips" or "si").
    """

    blades: int
    lag_inertia: float
    lag_moment: float
    blade_mass: float
    lag_damper: float
    hub_mass: tuple[float, float]
    hub_stiffness: tuple[float, float]
    hub_damping: tuple[float, float] = (0.0, 0.0)
    units: str = "ips"

    def __post_init__(self) -> None:
        object.__setattr__(self, "blades", check_count(
            "blades", self.blades, what="a number of blades", low=3,
            why="the multiblade model needs three or more: a 2-bladed rotor has periodic coefficients"))
        check_units(self.units)
        for name in ("lag_inertia", "lag_moment", "blade_mass"):
            check_positive(name, getattr(self, name))
        if self.lag_moment**2 > self.lag_inertia * self.blade_mass * (1.0 + 1e-12):
            raise InputError(f"lag_moment: S = {self.lag_moment:g} exceeds sqrt(I m_b) = "
                             f"{math.sqrt(self.lag_inertia * self.blade_mass):g}, which no blade can (S^2 <= I m_b for "
                             "any mass distribution: Cauchy-Schwarz); check lag_moment, lag_inertia and blade_mass "
                             "(their units)", field="lag_moment", value=self.lag_moment)
        object.__setattr__(self, "lag_damper", check_nonnegative("lag_damper", self.lag_damper))
        for name, positive in (("hub_mass", True), ("hub_stiffness", True), ("hub_damping", False)):
            pair = _pair(name, getattr(self, name))
            for v in pair:
                if not math.isfinite(v) or v < 0 or (positive and v == 0):
                    raise InputError(f"{name}: {shown(getattr(self, name))} must be finite and "
                                     + ("> 0" if positive else ">= 0"), field=name, value=getattr(self, name))
            object.__setattr__(self, name, pair)

    @property
    def total_mass(self) -> tuple[float, float]:
        """Hub mass plus the blades' (x, y), mass."""
        nm = self.blades * self.blade_mass
        return self.hub_mass[0] + nm, self.hub_mass[1] + nm

    @property
    def hub_frequency(self) -> tuple[float, float]:
        """Uncoupled hub frequencies ``sqrt(K / (M + N_b m_b))`` (x, y), rad/s."""
        return tuple(math.sqrt(k / m) for k, m in zip(self.hub_stiffness, self.total_mass))

    @property
    def coupling(self) -> float:
        """``eps = N_b S^2 / (2 I (M + N_b m_b))`` (x direction), dimensionless."""
        return self.blades * self.lag_moment**2 / (2 * self.lag_inertia * self.total_mass[0])

    def matrices(self, omega: float, w_lag: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, D, K) of ``M q'' + D q' + K q = 0``, ``q = [zeta_1c, zeta_1s, x, y]``, at ``omega`` (rad/s)."""
        omega, w_lag = check_nonnegative("omega", omega), check_positive("w_lag", w_lag)
        n, i, s, c = self.blades, self.lag_inertia, self.lag_moment, self.lag_damper
        h = 0.5 * n
        mx, my = self.total_mass
        M = np.array([[h * i, 0, 0, h * s], [0, h * i, -h * s, 0], [0, -h * s, mx, 0], [h * s, 0, 0, my]])
        D = np.array([[h * c, 2 * h * i * omega, 0, 0], [-2 * h * i * omega, h * c, 0, 0],
                      [0, 0, self.hub_damping[0], 0], [0, 0, 0, self.hub_damping[1]]])
        k_lag = h * i * (w_lag**2 - omega**2)
        K = np.array([[k_lag, h * c * omega, 0, 0], [-h * c * omega, k_lag, 0, 0],
                      [0, 0, self.hub_stiffness[0], 0], [0, 0, 0, self.hub_stiffness[1]]])
        return M, D, K

    def eigenvalues(self, omega: float, w_lag: float) -> np.ndarray:
        """The 8 eigenvalues ``s`` (1/s) at rotor speed ``omega`` and lag frequency ``w_lag`` (rad/s), by frequency."""
        M, D, K = self.matrices(omega, w_lag)
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Minv @ K, -Minv @ D]])
        s = np.linalg.eigvals(A)
        return s[np.lexsort((s.real, s.imag))]

    def replace(self, **changes) -> Coleman:
        data = {k: getattr(self, k) for k in self.__dataclass_fields__}
        data.update(changes)
        return Coleman(**data)


def lag_frequencies(blade: Blade, rpm: np.ndarray, samples: int | None = 12) -> np.ndarray:
    """The blade's first edgewise (lag) frequency at each speed ``rpm``, rad/s (root hardware included).

    Computed by `mykl.solve` at ``samples`` speeds spread over the range (every speed when None or
    when there are fewer) and interpolated between them by a cubic spline in ``Omega^2``: the
    lag frequency squared is close to linear in ``Omega^2`` (Southwell; exactly linear for a rigid
    blade, ``I w^2 = K + e S Omega^2``), so the spline is accurate to far below the model's own
    approximations (`tests/test_ground_resonance.py` checks 1e-6).
    """
    from scipy.interpolate import CubicSpline

    from .solver import solve

    rpm = np.asarray(rpm, dtype=float)
    if samples is None or rpm.size <= samples:
        return np.array([solve(blade, float(r), "edgewise", modes=1).omega[0] for r in rpm])
    at = np.linspace(rpm[0], rpm[-1], samples)
    w2 = np.array([solve(blade, float(r), "edgewise", modes=1).omega[0] ** 2 for r in at])
    return np.sqrt(CubicSpline(at**2, w2)(rpm**2))


def coleman_of(blade: Blade | str, blades: int, hub_mass, hub_stiffness, hub_damping=0.0,
               lag_damper: float | None = None) -> Coleman:
    """The Coleman constants of a rotor of ``blades`` copies of ``blade`` on the given landing gear.

    ``S`` about the lag hinge (`mykl.root.hinge_moments`), ``I`` the rigid blade's lag inertia about it
    (`mykl.root.rigid_inertia`: the station masses' ``sum m (r - e)^2`` plus the sections' ``sum I_lag``,
    which turn with the blade), the blade's mass, and its lag damper (the blade's ``lag_damper`` unless
    ``lag_damper`` is given), in the blade's units.
    """
    blade = resolve(blade)
    _, s, _ = hinge_moments(blade, "edgewise")
    i, _ = rigid_inertia(blade, "edgewise")
    c = root_damper(blade, "edgewise") if lag_damper is None else lag_damper
    return Coleman(blades=blades, lag_inertia=i, lag_moment=s, blade_mass=blade.total_mass, lag_damper=c,
                   hub_mass=hub_mass, hub_stiffness=hub_stiffness, hub_damping=hub_damping, units=blade.units)


@dataclass(frozen=True, eq=False)
class GroundResonance:
    """Eigenvalues of the Coleman model over rotor speed.

    ``eigenvalues`` (speeds, 8) in 1/s; `frequency` (fixed frame, rad/s, the positive imaginary
    parts) and `decay` (``-Re s``; negative = growing) of the four oscillatory roots; ``w_lag`` the
    blade's lag frequency at each speed (rad/s).
    """

    model: Coleman
    rpm: np.ndarray
    w_lag: np.ndarray
    eigenvalues: np.ndarray

    @property
    def growth(self) -> np.ndarray:
        """Largest real part of the roots at each speed (1/s): > 0 is unstable."""
        return self.eigenvalues.real.max(axis=1)

    @property
    def unstable(self) -> np.ndarray:
        """Mask of the speeds with a growing root (real part above the rounding of the eigenvalues)."""
        return np.array([_growing(s) for s in self.eigenvalues])

    def regions(self) -> list[tuple[float, float]]:
        """The unstable speed ranges (RPM), each end found by bisection between the sweep's speeds.

        Between two speeds of the sweep the lag frequency is interpolated linearly.
        """
        flags = self.unstable
        out, start = [], None
        for k in range(flags.size):
            if flags[k] and start is None:
                start = self.rpm[0] if k == 0 else self._edge(k - 1)
            if not flags[k] and start is not None:
                out.append((float(start), float(self._edge(k - 1))))
                start = None
        if start is not None:
            out.append((float(start), float(self.rpm[-1])))
        return out

    def _edge(self, k: int) -> float:
        """The speed (RPM) between samples k and k + 1 where the stability changes, to rounding."""
        lo, hi = float(self.rpm[k]), float(self.rpm[k + 1])
        a, b = float(self.w_lag[k]), float(self.w_lag[k + 1])
        first = bool(self.unstable[k])
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            w_lag = a + (b - a) * (mid - self.rpm[k]) / (self.rpm[k + 1] - self.rpm[k])
            s = self.model.eigenvalues(rpm_to_rad_s(mid), w_lag)
            if _growing(s) == first:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def __repr__(self) -> str:
        reg = ", ".join(f"{a:.1f}-{b:.1f}" for a, b in self.regions()) or "none"
        return (f"GroundResonance({self.model.blades} blades, {self.rpm.size} speeds {self.rpm[0]:g}-{self.rpm[-1]:g} "
                f"RPM; unstable RPM: {reg})")

    def plot(self, axes=None):
        """Fixed-frame frequencies (top) and growth rates (bottom) against rotor speed; returns the two axes."""
        axes = axes_pair(axes, "frequency, growth rate", (7, 6))
        top, bottom = axes
        s = self.eigenvalues
        up = s.imag > 0
        om = rpm_to_rad_s(self.rpm)
        for j in range(s.shape[1]):
            top.plot(self.rpm, np.where(up[:, j], s[:, j].imag, np.nan), ".", ms=3, color="C0")
            bottom.plot(self.rpm, np.where(up[:, j], s[:, j].real, np.nan), ".", ms=3, color="C0")
        top.plot(self.rpm, np.abs(om - self.w_lag), "--", color="C1", label="regressing lag |Omega - w_lag|")
        for wh, name in zip(self.model.hub_frequency, ("x", "y")):
            top.axhline(wh, color="C2", ls=":", label=f"hub {name} {wh:.3g} rad/s")
        for a, b in self.regions():
            for ax in axes:
                ax.axvspan(a, b, color="red", alpha=0.15)
        bottom.axhline(0.0, color="k", lw=0.8)
        top.set_ylabel("frequency, fixed frame (rad/s)")
        bottom.set_ylabel("Re s (1/s): > 0 grows")
        bottom.set_xlabel("rotor speed (RPM)")
        top.set_title(f"Coleman ground resonance, {self.model.blades} blades, lag damper "
                      f"{self.model.lag_damper:.4g} {label(self.model.units, 'damper')} (red: unstable)")
        top.legend(fontsize="small")
        for ax in axes:
            ax.grid(True, alpha=0.3)
        return axes


def _growing(s: np.ndarray) -> bool:
    """A root with a real part above the eigenvalues' rounding (1e-9 of the largest |s|)."""
    return bool(s.real.max() > 1e-9 * np.abs(s).max())


def sweep(model: Coleman, rpm: Sequence[float] | np.ndarray, w_lag: Sequence[float] | np.ndarray) -> GroundResonance:
    """Eigenvalues of ``model`` at each rotor speed ``rpm`` (RPM) with the lag frequencies ``w_lag`` (rad/s)."""
    rpm = as_array("rpm", rpm)
    w_lag = as_array("w_lag", [w_lag] if np.ndim(w_lag) == 0 else w_lag)
    if w_lag.size not in (1, rpm.size):
        raise InputError(f"w_lag: {w_lag.size} lag frequencies for {rpm.size} rotor speeds; give one per speed (or one "
                         "for all)", field="w_lag", value=w_lag)
    w_lag = np.broadcast_to(w_lag, rpm.shape)
    if rpm.ndim != 1 or rpm.size < 2 or not np.all(np.isfinite(rpm)) or np.any(rpm < 0) or np.any(np.diff(rpm) <= 0):
        raise InputError("rpm: give at least two increasing rotor speeds >= 0 (RPM)", field="rpm", value=rpm)
    if not np.all(np.isfinite(w_lag)) or np.any(w_lag <= 0):
        raise InputError("w_lag: lag frequencies must be finite and > 0 (rad/s)", field="w_lag", value=w_lag)
    s = np.array([model.eigenvalues(om, wl) for om, wl in zip(rpm_to_rad_s(rpm), w_lag)])
    return GroundResonance(model=model, rpm=readonly(rpm), w_lag=readonly(w_lag), eigenvalues=readonly(s))


def ground_resonance(blade: Blade | str, rpm: Sequence[float] | np.ndarray, blades: int, hub_mass, hub_stiffness,
                     hub_damping=0.0, lag_damper: float | None = None, lag_samples: int | None = 12) -> GroundResonance:
    """Coleman ground-resonance sweep of a rotor of ``blades`` copies of ``blade`` over ``rpm``.

    The lag frequency at each speed is the blade's first edgewise frequency from `mykl.solve`
    (elastic blade, root spring, outboard lag hinge included; at ``lag_samples`` speeds,
    interpolated between them: see `lag_frequencies`); the lag damper is the blade's
    ``lag_damper`` unless given. Hub values (mass without the blades, gear stiffness, gear
    damping) as a number for both directions or an (x, y) pair, in the blade's units.
    """
    blade = resolve(blade)
    model = coleman_of(blade, blades, hub_mass, hub_stiffness, hub_damping, lag_damper)
    rpm = as_array("rpm", rpm)
    if rpm.size < 2 or not np.all(np.isfinite(rpm)) or np.any(np.diff(rpm) <= 0) or rpm[0] < 0:
        return sweep(model, rpm, 1.0)  # the speed check's error
    if lag_samples is not None:
        lag_samples = check_count("lag_samples", lag_samples, "speeds", "a number of sample speeds", low=4,
                                  why="the lag frequency's cubic spline; or None: every speed")
    w_lag = lag_frequencies(blade, rpm, lag_samples)
    if not np.all(w_lag > 0):
        at = float(rpm[np.flatnonzero(~(w_lag > 0))[0]])
        raise InputError(f"rpm: the blade's lag frequency is 0 at {at:g} RPM (a lag hinge without a lag spring has no "
                         "stiffness at rest), so the Coleman model has no lag mode there; start the speeds above 0 "
                         "or give the blade a lag_spring", field="rpm", value=at)
    return sweep(model, rpm, w_lag)


# ------------------------------------------------------------------ closed forms
def isotropic_quartic_roots(model: Coleman, omega: float, w_lag: float) -> np.ndarray:
    """Roots ``w`` (rad/s, of ``exp(i w t)``) of the undamped isotropic quartic of the module docstring."""
    omega, w_lag = check_nonnegative("omega", omega), check_positive("w_lag", w_lag)
    wh2 = model.hub_stiffness[0] / model.total_mass[0]
    eps = model.coupling
    # (wh2 - w^2)(w_lag^2 - (w - Om)^2) - eps w^4 = 0, expanded in powers of w
    a = np.poly1d([-1.0, 0.0, wh2])
    b = np.poly1d([-1.0, 2 * omega, w_lag**2 - omega**2])
    return (a * b - np.poly1d([eps, 0, 0, 0, 0])).roots


def weak_coupling_half_width(model: Coleman, omega: float, w_lag: float) -> float:
    """``sqrt(eps w_h^3 / w_lag)``: half-width in ``w_h - (Omega - w_lag)`` of the undamped unstable band (rad/s)."""
    wh = model.hub_frequency[0]
    return math.sqrt(model.coupling * wh**3 / check_positive("w_lag", w_lag))


def deutsch_damper(model: Coleman, w_lag: float) -> float:
    """Lag damper (per blade) that Deutsch's criterion asks for: ``C > N_b S^2 w_h^3 / (2 w_lag C_h)``.

    The weak-coupling stability boundary at the coincidence ``w_h = Omega - w_lag`` (module
    docstring), for the hub damper ``C_h`` of the x direction.
    """
    w_lag = check_positive("w_lag", w_lag)
    ch = model.hub_damping[0]
    if ch <= 0:
        raise InputError("hub_damping: Deutsch's criterion needs a hub damper > 0 (without one no lag damper "
                         "suffices in this estimate)", field="hub_damping", value=model.hub_damping)
    wh = model.hub_frequency[0]
    return model.blades * model.lag_moment**2 * wh**3 / (2 * w_lag * ch)


def required_lag_damper(model: Coleman, rpm: Sequence[float] | np.ndarray, w_lag: Sequence[float] | np.ndarray,
                        rtol: float = 1e-6) -> float:
    """The smallest lag damper (per blade) for which no speed in ``rpm`` is unstable, by bisection on the model."""
    rtol = check_range("rtol", rtol, "xtol", "a relative tolerance")

    def stable(c: float) -> bool:
        return not sweep(model.replace(lag_damper=c), rpm, w_lag).unstable.any()

    if stable(model.lag_damper * 0.0):
        return 0.0
    hi = max(model.lag_damper, 1e-6 * model.lag_inertia * float(np.max(w_lag)))
    for _ in range(200):
        if stable(hi):
            break
        hi *= 2.0
    else:  # pragma: no cover - a large damper always decouples
        raise InputError("lag_damper: no lag damper stabilises this rotor over the speeds given (the hub needs "
                         "damping)", field="lag_damper")
    lo = 0.0
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if stable(mid) else (mid, hi)
    return hi
