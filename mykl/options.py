"""Numeric thresholds of the solvers, in one frozen object with documented defaults.

Every tolerance, limit and iteration cap that the transfer-matrix solver (`mykl.solver`),
the fan sweep (`mykl.fans`) and the finite-element cross-check (`mykl.fem`) use lives here,
so that a reader finds each number once, with its reason. Pass ``options=SolverOptions(...)``
to `mykl.solve` (or `mykl.fan`, `mykl.fem.solve`) to change one; the defaults are
`DEFAULT_OPTIONS`.

    >>> import dataclasses, mykl
    >>> opts = dataclasses.replace(mykl.DEFAULT_OPTIONS, bracket_width=1e-2)
    >>> mykl.fan(mykl.h3(), options=opts)  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .checks import RAD_S_TO_RPM, check_finite, check_positive
from .errors import InputError, shown

#: The number of modes every entry point computes by default (`mykl.solve`, `mykl.fan`,
#: `mykl.fem.solve`, `mykl.refinement`, the command line).
DEFAULT_MODES = 5


def _whole(name: str, value: Any, low: int) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < low:
        raise InputError(f"{name}: {shown(value)} is not a whole number >= {low}", field=name, value=value)
    return int(value)


@dataclass(frozen=True)
class SolverOptions:
    """Thresholds, limits and iteration caps of the solvers (all dimensionless).

    Parameters
    ----------
    rigid_tol : float
        Rigid-body modes: a root with ``|w^2| <= rigid_tol * Omega^2`` (rotating) or
        ``rigid_tol * min(EI) / (sum(m) L^3)`` (at rest) is a zero-frequency mode (see
        `rigid_threshold`). Relative to the rotation, not to the stiffness: a very stiff blade
        must not swamp the rotation's rigid flap mode, which sits at ``w^2 >= Omega^2``.
        Default 1e-10.
    rigid_floor : float
        The resolution of ``w^2`` near zero against the stiffness: the rigid-mode threshold is
        never below ``rigid_floor * min(EI) / (sum(m) L^3)``. The scaled root count resolves the
        rotation's rigid flap and lag modes of blades 1e13 times stiffer than their rotation
        (bending scale against ``Omega^2``) and more; 1e-20 keeps a margin below where it was
        seen to fail. Default 1e-20.
    repeat_tol : float
        Two roots (w^2) equal to ``repeat_tol`` *of themselves* are one repeated root (their mode
        shapes span its eigenspace; `same_root`). Roots that are merely small beside the largest are
        distinct: the near-rigid flap and lag of a hinged blade turning very slowly. Default 1e-10.
    x_max : float
        Largest ``l sqrt(T / EI)`` of a tensioned segment: beyond it its clamped stiffness loses
        every digit (a boundary layer thinner than the segment). Default 12.
    ladder_factor, ladder_steps : float, int
        The upper end of the search grows by ``ladder_factor`` in ``w^2``, ``ladder_steps`` trial
        frequencies per batched propagation, until the count reaches the modes asked for.
        Defaults 4 and 16.
    isolate_max_iter : int
        Bisection passes on the count that isolate each root (bounded by the float resolution,
        about 60 passes suffice). Default 200.
    refine_max_iter : int
        Anderson-Bjorck steps of the root polish on the boundary determinant. Default 200.
    thesis_grid : tuple of int
        Thesis convention (no exact count): grid points per interval between the default
        model's roots, tried in turn until enough sign changes are found. Default (64, 256, 1024).
    bracket_width : float
        Warm start (`mykl.solve` with ``near=``): initial relative half-width, in ``w^2``, of the
        bracket around each guess. Default 1e-3.
    bracket_width_min, bracket_width_max, bracket_gain : float
        The fan sweep adapts the width to ``bracket_gain`` times the last prediction's relative
        error, clipped to [min, max]. Defaults 1e-8, 1e-2 and 20.
    fan_extra_modes : int
        Modes tracked above the requested ones in a fan sweep, so that a mode coming down from
        above is recognised. Default 2.
    mac_warn : float
        `mykl.fan` warns when a speed step matched a mode with a MAC below this. Default 0.5.
    fem_dense_limit : int
        Finite elements: up to this many mass degrees of freedom the dense condensed eigensolver
        is used, above it sparse shift-invert Lanczos. Default 300.
    fem_polish_iter : int
        Finite elements: shift-invert polishing steps per mode (stops at rounding, usually
        after 1-2). Default 4.
    fem_condition_warn, fem_condition_max : float
        Finite elements: the estimated relative loss of stiffness in the assembly (``eps`` times
        the ratio of the stiffest element to the softest, `mykl.fem.FEModel.conditioning`)
        above which `mykl.fem` warns, and above which it refuses to answer. Defaults 1e-9
        (a ratio of about 5e6: a segment ~1/150 of its neighbour) and 1e-5.
    fem_uncertainty_warn : float
        Finite elements: `mykl.fem.solve` warns of the modes whose w^2 its eigen-solve and its energy form
        confirm only to this relative difference (`mykl.fem.FEModel.uncertainty`, an upper estimate of the
        error), naming them and the difference. Default 1e-2.
    """

    # roots and chains
    rigid_tol: float = 1e-10
    rigid_floor: float = 1e-20
    repeat_tol: float = 1e-10
    x_max: float = 12.0
    # the search
    ladder_factor: float = 4.0
    ladder_steps: int = 16
    isolate_max_iter: int = 200
    refine_max_iter: int = 200
    thesis_grid: tuple[int, ...] = (64, 256, 1024)
    # the warm start and the fan sweep
    bracket_width: float = 1e-3
    bracket_width_min: float = 1e-8
    bracket_width_max: float = 1e-2
    bracket_gain: float = 20.0
    fan_extra_modes: int = 2
    mac_warn: float = 0.5
    # the finite-element cross-check
    fem_dense_limit: int = 300
    fem_polish_iter: int = 4
    fem_condition_warn: float = 1e-9
    fem_condition_max: float = 1e-5
    fem_uncertainty_warn: float = 1e-2

    def __post_init__(self) -> None:
        """Refuse text, booleans and non-positive values: every threshold is a finite number > 0
        (``mac_warn`` from 0 to 1, ``fan_extra_modes`` >= 0) and every cap a whole number."""
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "thesis_grid":
                if isinstance(value, (str, bytes)) or not isinstance(value, tuple) or not value:
                    raise InputError(f"thesis_grid: {shown(value)} is not a tuple of grid sizes; give e.g. (64, 256)",
                                     field="thesis_grid", value=value)
                for v in value:
                    _whole(f.name, v, 2)
            elif f.type == "int":
                _whole(f.name, value, 0 if f.name == "fan_extra_modes" else 1)
            else:
                v = check_positive(f.name, value) if f.name != "mac_warn" else check_finite(f.name, value)
                if f.name == "mac_warn" and not 0.0 <= v <= 1.0:
                    raise InputError(f"mac_warn: {shown(value)} is not a MAC; give a number from 0 to 1",
                                     field="mac_warn", value=value)

    def rigid_threshold(self, blade: Any, Om: float, extra_mass: float = 0.0) -> float:
        """The w^2 (rad^2/s^2) at and below which a root is a rigid-body (zero-frequency) mode.

        ``max(rigid_tol * Omega^2, rigid_floor * bend)`` for a rotating blade and
        ``rigid_tol * bend`` at rest, ``bend = min(EI) / (sum(m) L^3)`` the
        blade's softest bending scale (``extra_mass`` adds to ``sum(m)``). A rotation so slow (or a
        blade so stiff) that the floor reaches a hundredth of ``Omega^2`` cannot have its rotation's
        modes told from rounding: an `InputError` naming ``rpm`` says so, with the slowest speed
        that can be resolved.
        """
        bend = bending_scale(blade, extra_mass=extra_mass)
        if Om == 0.0:
            return self.rigid_tol * bend
        floor = self.rigid_floor * bend
        if floor >= 1e-2 * Om**2:
            rpm_min = 10.0 * floor**0.5 * RAD_S_TO_RPM
            raise InputError(
                f"rpm: this blade's stiffness (min EI / (m L^3) = {bend:.3g} rad^2/s^2) swamps the rotation "
                f"(Omega^2 = {Om**2:.3g} rad^2/s^2): double precision cannot resolve the rotation's effect, such "
                f"as the rigid flap mode at 1/rev; give rpm=0 (at rest) or a speed above {rpm_min:.3g} RPM, "
                "or check the units of EI and mass", field="rpm", value=Om * RAD_S_TO_RPM)
        return max(self.rigid_tol * Om**2, floor)


def bending_scale(blade: Any, ei: float | None = None, extra_mass: float = 0.0) -> float:
    """``EI / (sum(m) L^3)`` (rad^2/s^2), the blade's bending frequency scale squared, for the softest segment's
    stiffness (`mykl.Blade._min_segment_ei`) or the given ``ei``; ``extra_mass`` adds to ``sum(m)``."""
    ei = blade._min_segment_ei if ei is None else ei
    return ei / ((blade.total_mass + extra_mass) * max(blade.length, 1e-300) ** 3)


#: The rounding of w^2 near zero of the coupled (8x8) transfer matrices, in units of eps times the stiffest
#: segment's `bending_scale`: the flatwise and edgewise stiffnesses share one matrix, so the rounding follows the
#: stiffest of them. Against the assembled eigenproblem, on random hinged, twisted and pitched blades, the
#: transfer roots near zero are off by at most about half of this (tests/test_low_speed.py checks it).
COUPLED_ROUNDING = 8.0


def coupled_rounding(blade: Any) -> float:
    """The rounding (rad^2/s^2) of the coupled transfer matrices' w^2 near zero (`COUPLED_ROUNDING`)."""
    return COUPLED_ROUNDING * float(np.finfo(float).eps) * bending_scale(blade, blade._max_segment_ei)


#: The defaults used when no ``options`` are given.
DEFAULT_OPTIONS = SolverOptions()


def same_root(a: float, b: float, repeat_tol: float) -> bool:
    """Whether two roots ``a``, ``b`` (w^2, rad^2/s^2) are one repeated root: ``|a - b| <= repeat_tol
    max(|a|, |b|)`` (`SolverOptions.repeat_tol`; two exact zeros, rigid modes, are one)."""
    return abs(a - b) <= repeat_tol * max(abs(a), abs(b))


def options_of(options: Any) -> SolverOptions:
    """``options`` if it is a `SolverOptions`, `DEFAULT_OPTIONS` for ``None``, else an InputError naming ``options``."""
    if options is None:
        return DEFAULT_OPTIONS
    if not isinstance(options, SolverOptions):
        raise InputError(f"options: {shown(options)} is not a SolverOptions; give mykl.SolverOptions(...) or None",
                         field="options", value=options)
    return options
