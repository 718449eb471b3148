"""Natural frequencies and mode shapes by the Myklestad-Prohl transfer-matrix method.

The root-finding strategy (the thesis's fixed-step scan of its Figure 10 and its refinement
loop miss, shift or duplicate roots: thesis errata, Defects 1 and 7, book/errata.md):

1. **Count, then bracket** (default convention). The Wittrick-Williams count ``J(w^2)``
   (see `mykl.transfer`) is the exact number of natural frequencies below ``w``. The
   upper end of the search is grown until ``J`` reaches the number of modes asked for,
   then every mode ``k`` is isolated by bisection on ``J`` into an interval holding exactly
   one root. Nothing can be missed or duplicated, and poles play no role (the determinant
   of a lumped model with massless segments is a polynomial in ``w^2``).
2. **Refine** each isolated root on the scaled boundary determinant ``g`` by a bracketing
   Illinois (safeguarded regula falsi) iteration, vectorised over the modes, to machine
   precision. Coincident roots (multiplicity > 1, possible in the coupled analysis) are
   resolved by the count alone, to machine precision.

**Warm start** (``solve(..., near=guesses)``, used by the fan sweep): each guess's bracket
``guess (1 -+ width)`` (failing that, the midpoints between the guesses) is accepted only if
the exact count confirms that it holds mode ``k`` alone; one batched propagation replaces the
search. Any doubt runs the full search instead, and the result says so
(`ModalResult.search` = ``"fallback"``): a warm start never changes a result.

The thesis convention's relations (Eqs. 26-28) are not the transfer matrices of a
conservative (symmetric) segment, so the count is not exact for them; its roots are
bracketed by sign changes of ``g`` on a grid refined to a fraction of the spacing of the
default model's (provably complete) roots, which differ from the thesis's by a few percent.

Rigid-body modes (the flapping and lagging rigid modes of a non-rotating hinged blade,
and the lag mode of a hinged blade with zero offset) are the roots at ``w = 0`` exactly,
found from the count on either side of zero.

Methods
-------
`solve` dispatches on ``method`` through `METHODS`, a table ``name -> function(Problem)``
returning a `ModalResult`; ``"transfer"`` (this module) is the default. Every method receives
the same checked `Problem`, so a new method is one entry of the table.

Numeric thresholds are those of `mykl.options.SolverOptions`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .blade import Blade, resolve
from .checks import RAD_S_TO_RPM, RPM_TO_RAD_S, as_array, as_pair, check_choice, check_modes, check_pitch, speed_of
from .errors import InputError, shown
from .flt import needs_torsion, solve_with_torsion
from .options import DEFAULT_MODES, SolverOptions, bending_scale, coupled_rounding, options_of
from .results import ModalResult
from .roots import Counter, exact_roots, isolate_by_count, refine, thesis_roots, upper_bound
from .shapes import mode_shapes
from .transfer import AXES, CONVENTIONS, Chain, build, propagate


def frequency_scale(blade: Blade, Om: float) -> float:
    """A reference w^2 (rad^2/s^2) of the blade: rotation ``Om^2`` plus its softest bending scale.

    ``Om^2 + min(EI) / (sum(m) L^3)``: the rigid-mode threshold and the start of the search
    are taken relative to it (see `SolverOptions.rigid_tol`).
    """
    return Om**2 + bending_scale(blade)


# ------------------------------------------------------------------ the checked problem
@dataclass(frozen=True)
class Problem:
    """One checked modal analysis, as every solution method receives it.

    Parameters
    ----------
    blade : Blade
        The resolved blade.
    rpm : float
        Rotor speed, RPM (>= 0).
    axis : str
        "flatwise", "edgewise" or "coupled".
    modes : int or None
        Number of lowest modes; None with ``omega_range``.
    convention : str
        "default" or "thesis".
    omega_range : tuple of float or None
        ``(low, high)``, rad/s.
    pitch : float
        Collective pitch, degrees (0 unless coupled).
    near : numpy.ndarray or None
        Warm-start guesses of the ``modes`` lowest w, rad/s, ascending.
    options : SolverOptions
        Numeric thresholds.
    """

    blade: Blade
    rpm: float
    axis: str
    modes: int | None
    convention: str
    omega_range: tuple[float, float] | None
    pitch: float
    near: np.ndarray | None
    options: SolverOptions

    @property
    def Om(self) -> float:
        """Rotor speed, rad/s."""
        return self.rpm * RPM_TO_RAD_S

    @property
    def exact_count(self) -> bool:
        """Whether the Wittrick-Williams count is exact for this model (symmetric relations).

        The default convention, and the thesis convention at rest (its Eqs. 26-28 are then the
        static beam: it differs only by the tip mass)."""
        return self.convention == "default" or self.Om == 0.0


def _check_range(omega_range: Sequence[float]) -> tuple[float, float]:
    lo, hi = as_pair("omega_range", omega_range, "frequencies in rad/s")
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        raise InputError(f"omega_range: {shown(omega_range)} must be 0 <= low < high, in rad/s",
                         field="omega_range", value=omega_range)
    return lo, hi


def _check_near(near: Sequence[float], modes: int) -> np.ndarray:
    p = np.sort(as_array("near", [near] if np.ndim(near) == 0 else near))
    if p.size != modes or not np.all(np.isfinite(p)) or np.any(p < 0):
        raise InputError(f"near: give {modes} finite frequencies >= 0 in rad/s (one guess per mode asked for)",
                         field="near", value=near)
    return p


def problem(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", modes: int | None = None,
            convention: str = "default", omega_range: Sequence[float] | None = None, pitch: float = 0.0,
            near: Sequence[float] | None = None, options: SolverOptions | None = None) -> Problem:
    """Check the arguments of `solve` once and return them as a `Problem` (same parameters)."""
    blade = resolve(blade)
    check_choice("axis", axis, AXES)
    check_choice("convention", convention, CONVENTIONS)
    rpm = speed_of(blade, rpm)
    pitch = check_pitch(pitch, axis)
    rng = None if omega_range is None else _check_range(omega_range)
    if modes is None:
        modes = DEFAULT_MODES if rng is None else None
    else:
        modes = check_modes(modes)
        if rng is not None:
            raise InputError("modes: give either modes or omega_range, not both", field="modes", value=modes)
    guesses = None
    if near is not None:
        if modes is None:
            raise InputError("near: a warm start needs modes (not omega_range)", field="near")
        guesses = _check_near(near, modes)
        if convention != "default" and rpm != 0.0:
            raise InputError("near: the warm start is confirmed by the exact root count, which the thesis "
                             "convention does not have; use convention='default' or leave near out",
                             field="near")
    return Problem(blade=blade, rpm=rpm, axis=axis, modes=modes, convention=convention, omega_range=rng,
                   pitch=pitch, near=guesses, options=options_of(options))


# ------------------------------------------------------------------ transfer-matrix frequencies
def _rigid_count(counter: Counter, delta: float) -> int:
    """Roots within +-delta of w^2 = 0 (rigid modes); negative ones mean a statically unstable blade."""
    J_neg, J_pos = counter.eval(np.array([-delta, delta]))[1]
    if J_neg > 0:
        raise InputError("blade: the blade is statically unstable at this speed (negative w^2 modes); "
                         "check the stiffnesses and the hinge offset", field="blade")
    return int(J_pos)


def _check_near_zero(guide: Chain, pb: Problem) -> None:
    """Refuse a rotating coupled analysis whose lowest roots the transfer matrices cannot resolve.

    The coupled transfer matrices hold both bending stiffnesses, so near zero they resolve w^2 only to
    `mykl.options.coupled_rounding` of the stiffest. A hinged blade turning so slowly that a near-rigid flap or
    lag root (w^2 ~ Omega^2) lies below ``1 / ACCURACY`` times that rounding would get that root, and the root
    count about it, from rounding: it is refused, naming ``rpm``. A zero root is not such a root: one at or
    below the rigid-mode threshold (`SolverOptions.rigid_threshold`, reported as 0), when the rounding is well
    below that threshold so that the count at it can be trusted; else only an exact one (the lag about a hinge
    on the axis, `mykl.eigen_solve.rigid_modes`).
    """
    if pb.axis != "coupled" or pb.Om == 0.0:
        return
    from .eigen import _assemble_chain
    from .eigen_solve import ACCURACY, rigid_modes

    rounding = coupled_rounding(pb.blade)
    level = rounding / ACCURACY
    delta = pb.options.rigid_threshold(pb.blade, pb.Om)
    counted = np.array([level, delta]) if 10.0 * rounding <= delta else np.array([level])
    counts = propagate(guide, counted, count=True).count
    if counts[0] == 0:
        return
    zeros = counts[1] if counted.size == 2 else rigid_modes(
        _assemble_chain(pb.blade, pb.rpm, pb.axis, pb.pitch, guide)).shape[1]
    unresolved = int(counts[0] - zeros)
    if unresolved > 0:
        raise InputError(
            f"rpm: at {pb.rpm:g} RPM the coupled analysis cannot resolve this blade's {unresolved} lowest "
            f"root{'s' if unresolved > 1 else ''} (the near-rigid flap or lag of a slowly turning hinged blade, "
            f"w^2 below {level:.3g} rad^2/s^2) to {ACCURACY:g}: near zero its w^2 is known only to about "
            f"{rounding:.2g} rad^2/s^2, the rounding of the stiffest bending stiffness; give rpm=0 (at rest these "
            "modes are exact zeros) or a faster speed", field="rpm", value=pb.rpm)


def _mode_span(counter: Counter, pb: Problem, n_free: int, delta: float) -> tuple[int, int]:
    """First and last mode number (1-based) to compute."""
    if pb.omega_range is None:
        return 1, pb.modes
    lo, hi = pb.omega_range
    k_first = int(counter.eval(np.array([lo**2 if lo > 0 else -delta]))[1][0]) + 1
    k_last = int(counter.eval(np.array([hi**2]))[1][0])
    if k_last < k_first:
        raise InputError(
            f"omega_range: no natural frequency between {lo:g} and {hi:g} rad/s "
            f"({lo * RAD_S_TO_RPM:g} to {hi * RAD_S_TO_RPM:g} cpm) for this blade; widen omega_range",
            field="omega_range", value=pb.omega_range)
    if not pb.exact_count:
        # the count is the default model's: take a margin of modes, solve the thesis model, then filter
        return 1, min(n_free, k_last + 2)
    return k_first, k_last


def _check_available(chain: Chain, k_last: int) -> None:
    n_free = chain.n_free
    if k_last > n_free:
        if chain.dim == 10 or getattr(chain, "rotary", None) is not None:  # slopes or twists carry inertia too
            what = "its stations' masses and inertias"
        else:
            n_mass = n_free // (chain.dim // 4)
            what = (f"{n_mass} moving station mass{'' if n_mass == 1 else 'es'}"
                    f"{' x 2 directions' if chain.dim == 8 else ''}")
        raise InputError(
            f"modes: the lumped blade has only {n_free} natural frequenc{'y' if n_free == 1 else 'ies'} "
            f"({what}); ask for modes <= {n_free} or add stations", field="modes", value=k_last)

def _frequencies(chain: Chain, guide: Chain, pb: Problem) -> np.ndarray:
    """Natural frequencies w^2 (rad^2/s^2), ascending, by the full count-then-bracket search."""
    opts = pb.options
    scale = frequency_scale(pb.blade, pb.Om)
    delta = opts.rigid_threshold(pb.blade, pb.Om)  # rigid modes: roots within +-delta of w^2 = 0 are zero
    counter = Counter(guide)
    n_rigid = _rigid_count(counter, delta)
    k_first, k_last = _mode_span(counter, pb, chain.n_free, delta)
    _check_available(chain, k_last)
    w2_hi = upper_bound(counter, k_last, scale, opts)
    out = np.zeros(k_last - k_first + 1)
    elastic_first = max(k_first, n_rigid + 1)
    if elastic_first > k_last:
        return out
    brackets = isolate_by_count(counter, elastic_first, k_last, delta, w2_hi, 4 * (k_last - elastic_first + 1),
                                 opts)
    offset = elastic_first - k_first
    if pb.exact_count:
        out[offset:] = exact_roots(chain, counter, brackets, opts)
    else:
        guide_roots = np.array([0.5 * (b[0] + b[1]) for b in brackets])
        out[offset:] = thesis_roots(chain, guide_roots, delta, scale, opts)
    return out


def _warm_brackets(p: np.ndarray, width: float) -> list[np.ndarray]:
    """Candidate bracket sets around ascending guesses p (w^2): narrow ones, then midpoints."""
    n = p.size
    out = []
    lo, hi = p * (1.0 - width), p * (1.0 + width)
    if np.all(hi[:-1] < lo[1:]):
        out.append(np.concatenate([lo, hi]))
    mid = 0.5 * (p[:-1] + p[1:])
    top = p[-1] + (0.5 * (p[-1] - p[-2]) if n > 1 else 0.5 * p[-1])
    bottom = max(p[0] - (mid[0] - p[0] if n > 1 else 0.5 * p[0]), 0.25 * p[0])
    q = np.concatenate([[bottom], mid, [top]])
    out.append(np.concatenate([q[:-1], q[1:]]))
    return out


def _warm_frequencies(chain: Chain, pb: Problem) -> np.ndarray | None:
    """w^2 of the ``modes`` lowest modes from guesses, or None when the count does not confirm them.

    A bracket set is accepted only if the exact count is ``k - 1`` at the lower end of bracket
    ``k`` and ``k`` at its upper end for every mode (so each holds mode k alone, and no mode
    lies below the first), and ``g`` changes sign in each.
    """
    n = pb.modes
    scale = frequency_scale(pb.blade, pb.Om)
    p = pb.near**2
    if p[0] <= 1e-6 * scale or pb.rpm == 0.0:  # a rigid (zero) mode: its bracket cannot enclose it
        return None
    k = np.arange(n)
    for ends in _warm_brackets(p, pb.options.bracket_width):
        pr = propagate(chain, ends, count=True)
        if not (np.array_equal(pr.count[:n], k) and np.array_equal(pr.count[n:], k + 1)):
            continue
        g_lo, g_hi = pr.g[:n], pr.g[n:]
        if np.any(g_lo * g_hi > 0):
            continue
        return refine(chain, ends[:n], ends[n:], g_lo, g_hi, pb.options)
    return None


def _solve_transfer(pb: Problem) -> ModalResult:
    """`solve` by the transfer-matrix method (``method="transfer"``)."""
    chain = build(pb.blade, pb.rpm, pb.axis, pb.convention, pb.pitch, x_max=pb.options.x_max)
    guide = chain if pb.exact_count else build(pb.blade, pb.rpm, pb.axis, "default", pb.pitch,
                                               x_max=pb.options.x_max)
    _check_near_zero(guide, pb)
    w2, search = None, "full"
    if pb.near is not None:
        try:
            w2 = _warm_frequencies(chain, pb)
        except (ArithmeticError, np.linalg.LinAlgError):
            w2 = None
        search = "warm" if w2 is not None else "fallback"
    if w2 is None:
        w2 = _frequencies(chain, guide, pb)
    if pb.omega_range is not None and not pb.exact_count:
        lo, hi = pb.omega_range
        w = np.sqrt(np.maximum(w2, 0.0))
        w2 = w2[(w > lo) & (w <= hi)]
        if w2.size == 0:
            raise InputError(f"omega_range: no natural frequency between {lo:g} and {hi:g} rad/s for this "
                             "blade in the thesis convention; widen omega_range", field="omega_range",
                             value=pb.omega_range)
    omega = np.sqrt(np.maximum(w2, 0.0))
    omega[w2 <= pb.options.rigid_threshold(pb.blade, pb.Om)] = 0.0
    shapes = mode_shapes(chain, pb.blade, np.where(omega == 0, 0.0, w2), pb.options)
    return ModalResult(blade=pb.blade, rpm=pb.rpm, axis=pb.axis, convention=pb.convention, omega=omega,
                       centrifugal_force=pb.blade.centrifugal_force(pb.rpm), shapes=shapes, pitch=pb.pitch,
                       search=search)

def _solve_eigen(pb: Problem) -> ModalResult:
    """`solve` by the assembled symmetric eigenproblem (``method="eigen"``, `mykl.eigen`)."""
    from .eigen_method import solve_problem

    return solve_problem(pb)


METHODS: dict[str, Callable[[Problem], ModalResult]] = {"transfer": _solve_transfer, "eigen": _solve_eigen}


def default_method(convention: str, near: Sequence[float] | None = None) -> str:
    """The method `solve` uses when none is given: the faster exact one for the convention.

    The assembled eigenproblem (`mykl.eigen`) for the default convention (same roots and shapes as
    the transfer matrices, an order of magnitude faster); the transfer matrices for the thesis's
    convention, whose relations are not symmetric, and for a warm start (``near=``, a feature
    of the transfer-matrix search).
    """
    return "eigen" if isinstance(convention, str) and convention == "default" and near is None else "transfer"


def solve(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", modes: int | None = None,
          convention: str = "default", omega_range: Sequence[float] | None = None, pitch: float = 0.0, *,
          near: Sequence[float] | None = None, method: str | None = None,
          options: SolverOptions | None = None) -> ModalResult:
    """Natural frequencies and mode shapes of a rotating blade (Myklestad-Prohl).

    Parameters
    ----------
    blade : Blade or str
        A `Blade`, a bundled name ("h3", "h3r") or a .toml/.csv path.
    rpm : float, optional
        Rotor speed, revolutions per minute (default: the blade's ``nominal_rpm``).
    axis : str
        "flatwise" (out of plane, thesis Eqs. 25-28), "edgewise" (in plane, Eqs. 29-32) or
        "coupled" (flatwise-edgewise through the twist and pitch, Eqs. 15-23; flap-lag-torsion,
        `mykl.flt`, when the blade has torsion properties) or "torsion" (`mykl.torsion`).
    modes : int, optional
        How many of the lowest modes (default `mykl.options.DEFAULT_MODES`, 5); with
        ``omega_range`` the default is every mode inside the range.
    convention : str
        "default" (point mass at every station including the tip, exact tensioned segments) or
        "thesis" (thesis Appendix A as printed: the tip mass out of the inertia and Eqs. 26-28).
    omega_range : (float, float), optional
        ``(low, high)`` in rad/s: return the modes with ``low < w <= high``.
    pitch : float
        Collective pitch, degrees, added to the twist (coupled axis only).
    near : sequence of float, optional
        Warm start: guesses of the ``modes`` lowest natural frequencies, rad/s. Each guess's
        bracket is accepted only when the exact count confirms it holds that mode alone;
        otherwise the full search runs. The frequencies are the same either way;
        `ModalResult.search` says which ran ("warm" or "fallback"). Default convention only.
    method : str, optional
        Solution method, a key of `METHODS`: "transfer" (the transfer-matrix search) or "eigen"
        (the same lumped model as a symmetric matrix eigenproblem, `mykl.eigen`; default
        convention only). Default `default_method`: "eigen" for the default convention,
        "transfer" for the thesis's and for a warm start (torsion: "transfer", Holzer's search, with
        "eigen" available, `mykl.torsion_eigen`; flap-lag-torsion: "eigen").
    options : SolverOptions, optional
        Numeric thresholds (default `mykl.options.DEFAULT_OPTIONS`).

    Returns
    -------
    ModalResult
        Frequencies (rad/s; `ModalResult.cpm`, `hz`, `per_rev`), shapes at the stations.
    """
    blade = resolve(blade)
    check_choice("axis", axis, (*AXES, "torsion"))
    if needs_torsion(blade, axis):
        return solve_with_torsion(blade, rpm, axis, modes, convention, omega_range, pitch, near, method)
    if method is None:
        method = default_method(convention, near)
    check_choice("method", method, tuple(METHODS))
    pb = problem(blade, rpm, axis, modes, convention, omega_range, pitch, near, options)
    return METHODS[method](pb)
