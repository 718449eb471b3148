"""The entry points of the finite-element cross-check: `build` (the assembled model) and `solve`."""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from ..blade import Blade, resolve
from ..checks import BENDING_AXES, as_array, check_choice, check_count, check_modes, check_pitch, speed_of
from ..errors import InputError
from ..flt import refuse_flap_lag_only
from ..options import DEFAULT_MODES, SolverOptions, options_of
from ..results import ModalResult
from ..units import label
from .model import FEModel
from .recovery import mode_shapes

MASS_MODELS = ("lumped", "distributed")
AXES = BENDING_AXES


def _check_elements(n) -> int:
    return check_count("elements_per_segment", n, "elements", "a number of elements per segment")


def _check_point_masses(point_masses, n_stations: int) -> np.ndarray:
    if point_masses is None:
        return np.zeros(n_stations)
    extra = as_array("point_masses", point_masses)
    if extra.shape != (n_stations,) or not np.all(np.isfinite(extra)) or np.any(extra < 0):
        raise InputError(f"point_masses: give {n_stations} finite masses >= 0, one per station, root first",
                         field="point_masses", value=point_masses)
    return extra


def build(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", modes: int = DEFAULT_MODES,
          elements_per_segment: int = 4, mass: str = "lumped", pitch: float = 0.0,
          point_masses: Sequence[float] | np.ndarray | None = None,
          options: SolverOptions | None = None) -> FEModel:
    """The assembled `FEModel` of ``blade`` (arguments as in `solve`; ``modes`` is only validated).

    Its ``rounding`` attribute is the estimated rounding error of the assembled w^2 (rad^2/s^2).
    """
    blade = resolve(blade)
    check_choice("axis", axis, AXES)
    check_choice("mass", mass, MASS_MODELS)
    n_el = _check_elements(elements_per_segment)
    check_modes(modes)
    rpm = speed_of(blade, rpm)
    pitch = check_pitch(pitch, axis)
    extra = _check_point_masses(point_masses, blade.n_stations)
    model = FEModel(blade, rpm, axis, n_el, mass, pitch, extra, options_of(options))
    _check_conditioning(model)
    return model


class IllConditionedWarning(UserWarning):
    """The finite-element model has lost digits in its assembly (see `FEModel.conditioning`).

    ``modes``: the modes (1-based) the warning is about, those it does not vouch for: below the assembly's
    resolution (`FEModel.unresolved`), or confirmed only to more than
    `mykl.options.SolverOptions.fem_uncertainty_warn` (`FEModel.uncertainty`); empty when it is about the whole
    assembly (its conditioning).
    """

    def __init__(self, message: str, modes: tuple[int, ...] = ()):
        super().__init__(message)
        self.modes = modes


def _check_resolved(model: FEModel, w2: np.ndarray) -> None:
    """Warn of the modes whose w^2 the model cannot confirm to one digit (`FEModel.unresolved`), and of those it
    confirms only to more than `mykl.options.SolverOptions.fem_uncertainty_warn` (with that difference)."""
    rough = [int(k) + 1 for k in np.flatnonzero(model.uncertainty > model.options.fem_uncertainty_warn)
             if int(k) + 1 not in model.unresolved]
    if rough:
        spread = ", ".join(f"{model.uncertainty[k - 1]:.1g}" for k in rough)
        one = len(rough) == 1
        floor = (f"; the assembly's rounding floor, {model.rounding:.3g} rad^2/s^2, lies above "
                 f"{'its' if one else 'their'} w^2" if all(w2[k - 1] < model.rounding for k in rough) else "")
        warnings.warn(IllConditionedWarning(
            f"fem: mode{'' if one else 's'} {', '.join(map(str, rough))} {'is' if one else 'are'} confirmed only to a "
            f"relative {spread} in w^2 (the eigen-solve and the energy form differ by that much{floor}): check with "
            "mykl.solve or use fewer elements per segment", modes=tuple(rough)), stacklevel=3)
    if not model.unresolved:
        return
    ks = ", ".join(str(k) for k in model.unresolved)
    values = ", ".join(f"{w2[k - 1]:.3g}" for k in model.unresolved)
    warnings.warn(IllConditionedWarning(
        f"fem: mode {ks} is not resolved (w^2 = {values} rad^2/s^2, below the assembly's rounding floor of "
        f"{model.rounding:.3g}: a rotation-dominated mode, slow against the stiffest element; the eigen-solve "
        "and the energy form disagree by more than the value): check it with mykl.solve or use fewer elements",
        modes=model.unresolved), stacklevel=3)


def _check_conditioning(model: FEModel) -> None:
    c, opts = model.conditioning, model.options
    if c <= opts.fem_condition_warn:
        return
    h = np.diff(model.blade.radius)
    where = (f"segment lengths {h.min():.3g} to {h.max():.3g} {label(model.blade.units, 'length')}, "
             f"element stiffness ratio {c / np.finfo(float).eps:.3g}")
    if c > opts.fem_condition_max:
        raise InputError(f"radius: the finite-element model is ill-conditioned ({where}): the assembly keeps "
                         f"only about {max(-np.log10(c), 0):.0f} digits of the soft elements' stiffness; merge "
                         "stations that nearly coincide, or use mykl.solve (the transfer matrix does not assemble)",
                         field="radius", value=model.blade.radius)
    warnings.warn(IllConditionedWarning(f"fem: the model lost digits in its assembly ({where}): expect a relative "
                                        f"error near {c:.1g}"), stacklevel=3)


def _eig(model: FEModel, modes: int) -> tuple[np.ndarray, np.ndarray]:
    """`FEModel.eig`; a model the count or the polish finds too ill-conditioned names ``elements_per_segment``
    when the subdivision is the cause: the assembly's rounding grows like the fourth power of the element
    count, so when the blade's own stations (one element per segment) do resolve the modes, fewer elements
    per segment is the fix; otherwise the stations are at fault and the refusal names ``radius``."""
    n_el = model.mesh.eps
    try:
        return model.eig(modes)
    except InputError as exc:
        if exc.field != "radius" or n_el == 1 or not _resolves(model, modes):
            raise
        total = n_el * (model.blade.n_stations - 1)
        raise InputError(f"elements_per_segment: with {n_el} elements per segment ({total} in all) the finite-element "
                         "model is too ill-conditioned to resolve its modes (its rounding grows like the fourth "
                         "power of the element count; one element per segment resolves them); use fewer elements "
                         "per segment, or mykl.solve", field="elements_per_segment", value=n_el) from exc


def _resolves(model: FEModel, modes: int) -> bool:
    """Whether the same model with one element per segment resolves the modes."""
    coarse = FEModel(model.blade, model.rpm, model.axis, 1, model.mass_model, model.pitch, model.extra, model.options)
    try:
        coarse.eig(modes)
    except InputError:
        return False
    return True


def solve(blade: Blade | str, rpm: float | None = None, axis: str = "flatwise", modes: int = DEFAULT_MODES,
          elements_per_segment: int = 4, mass: str = "lumped", pitch: float = 0.0,
          point_masses: Sequence[float] | np.ndarray | None = None,
          options: SolverOptions | None = None) -> ModalResult:
    """Natural frequencies and mode shapes of a rotating blade by Hermite-cubic finite elements.

    Parameters
    ----------
    blade : Blade or str
        A `Blade`, a bundled name ("h3", "h3r") or a .toml/.csv path.
    rpm : float, optional
        Rotor speed, RPM (default: the blade's ``nominal_rpm``).
    axis : str
        "flatwise" (out of plane), "edgewise" (in plane, with the ``-m Omega^2`` term of thesis
        Eq. 29) or "coupled" (both directions through twist + pitch). Bending only: "coupled" is
        refused for a blade with torsion properties, whose coupled analysis in `mykl.solve` is
        flap-lag-torsion.
    modes : int
        How many of the lowest modes (default `mykl.options.DEFAULT_MODES`, 5).
    elements_per_segment : int
        Equal elements between two stations (>= 1).
    mass : str
        "lumped" (station point masses on massless elements: the Myklestad model) or
        "distributed" (each station mass spread over its tributary length: the continuous beam).
    pitch : float
        Collective pitch, degrees, added to the twist (coupled only).
    point_masses : sequence of float, optional
        Extra point masses at the stations (mass units, one per station, root first); they add
        to the inertia and to the tension.
    options : SolverOptions, optional
        Numeric thresholds (`mykl.options.SolverOptions`).

    Returns
    -------
    ModalResult
        Convention "fem-lumped" / "fem-distributed"; shapes at the stations scaled to unit tip
        deflection (coupled: the larger tip component = 1). Rigid-body modes are exact zeros.
    """
    refuse_flap_lag_only(resolve(blade), axis, "mykl.fem")
    model = build(blade, rpm, axis, modes, elements_per_segment, mass, pitch, point_masses, options)
    blade = model.blade
    w2, q = _eig(model, int(modes))
    _check_resolved(model, w2)
    zero = model.options.rigid_threshold(blade, model.Om, float(np.sum(model.extra)))
    if w2[0] < -zero:
        raise InputError("blade: the blade is statically unstable at this speed (negative w^2 modes); "
                         "check the stiffnesses and the hinge offset", field="blade")
    omega = np.sqrt(np.maximum(w2, 0.0))
    omega[w2 <= zero] = 0.0
    return ModalResult(blade=blade, rpm=model.rpm, axis=axis, convention=f"fem-{mass}", omega=omega,
                       centrifugal_force=blade.centrifugal_force(model.rpm), shapes=mode_shapes(model, q, w2),
                       pitch=pitch)
