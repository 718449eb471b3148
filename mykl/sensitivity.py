"""Sensitivities of the natural frequencies to the blade's design parameters, from the mode shapes.

For the symmetric lumped problem ``(K(p) - omega^2 M(p)) x = 0`` of `mykl.eigen`, a simple root
moves with a parameter ``p`` as (first-order perturbation; Rayleigh's principle)

    d(omega^2)/dp = x^T (dK/dp - omega^2 dM/dp) x / (x^T M x),     d omega/dp = d(omega^2)/dp / (2 omega),

so one solution gives the derivatives with respect to every parameter at once: no re-solve.
The mode shape ``x`` (deflections and slopes at the stations) is the result's own; ``dK/dp`` and
``dM/dp`` are the changes of the assembled matrices, taken by central differences of the
segment energies ``x^T K x`` and ``x^T M x`` (`mykl.eigen._energy`, accurate to rounding), with
a relative step ``h`` (error ``O(h^2)``).

What moves a mode, and why: a station mass enters ``M`` as ``m_i Z_i^2`` (the mode's squared
deflection there: adding mass where the mode moves most lowers its frequency most) and, through
the centrifugal tension it adds inboard, stiffens the segments inboard of it; a segment's
stiffness enters as the mode's bending energy in that segment (its curvature squared).

Parameters (`NAMES`):

- ``"mass"``: d omega / d m_i for every station (rad/s per mass unit), shape (modes, stations); for a
  flap-lag-torsion result the station's translational mass with its cg offset and torsional and rotary
  inertias held (they are given separately);
- ``"ei"``: d omega / d EI_j for every station's segment (the segment inboard of station j, thesis
  layout; the root station's entry is 0), rad/s per stiffness unit; the flatwise stiffness for a
  flatwise analysis, the edgewise one for edgewise (coupled: ``"ei_flat"``, ``"ei_edge"``);
- ``"gj"``: d omega / d GJ_j for every station's torsion segment (the segment inboard of station j, as
  ``"ei"``; the root entry is 0), rad/s per stiffness unit (per lbf in^2 or per N m^2), for
  ``axis="torsion"`` and the flap-lag-torsion ``axis="coupled"`` (`mykl.sensitivity_torsion`: there
  ``d(omega^2)/d GJ_j = (phi_j - phi_{j-1})^2 / l_j`` for the mode normalised with the whole station
  mass matrix); a flap-lag-torsion result offers every name but ``"ei"``, a torsion result ``"gj"``, the
  inertias, ``"pitch_link_stiffness"``, ``"mass"`` (through the trapeze effect of
  `mykl.Blade.tension_radius` only: zero without it) and ``"rpm"``;
- ``"flap_inertia"``, ``"lag_inertia"``: d omega / d I_i of every station's section inertia about the elastic
  axis (rad/s per mass x length^2), (modes, stations): the rotary inertia of the bending analyses
  (`mykl.rotary`; flatwise sees only ``flap_inertia``, edgewise only ``lag_inertia``), the torsional inertia
  and propeller moment of the torsion analyses;
- ``"pitch_link_stiffness"``: d omega / d k_p of the pitch link (the root torsional spring,
  `mykl.Blade.pitch_link_stiffness`), rad/s per (force x length / rad), i.e. per lbf in/rad or per
  N m/rad, (modes,): ``phi_root^2 / (2 omega)`` for the mode normalised with the whole station mass matrix
  (`mykl.sensitivity_torsion`), exact; for ``axis="torsion"`` and the flap-lag-torsion ``axis="coupled"``
  only, and not for a root clamped in pitch (``inf``: give a finite stiffness);
- ``"hinge_offset"``: d omega / d e, the whole blade moved outboard by ``de`` (rad/s per length), (modes,);
- ``"rpm"``: d omega / d RPM (rad/s per RPM), (modes,).

A rigid mode (omega = 0: a hinged blade at rest, or lagging about a hinge on the axis, `mykl.eigen_solve.rigid_modes`)
stays rigid whatever the masses, stiffnesses and inertias are, so those derivatives are exactly 0; the rotor
speed can make it elastic (its frequency then grows like the speed, so ``omega = nu |Omega|`` has no derivative
at rest), and so can the hinge offset of a rotating blade (``omega`` grows like its square root): those are
NaN (`RIGIDITY_BREAKERS`). A repeated elastic root (no unique shape) has no derivative: NaN.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .checks import check_range
from .errors import InputError, shown
from .sensitivity_torsion import _per_omega

if TYPE_CHECKING:  # pragma: no cover
    from .blade import Blade
    from .results import ModalResult

NAMES = ("mass", "ei", "ei_flat", "ei_edge", "gj", "flap_inertia", "lag_inertia", "pitch_link_stiffness",
         "hinge_offset", "rpm")
#: the names only the torsion analyses (``axis="torsion"`` and flap-lag-torsion) depend on
TORSION_ONLY = ("gj", "pitch_link_stiffness")
#: the parameters that can make a rigid mode elastic: the rotor speed, and the hinge offset of a rotating blade
RIGIDITY_BREAKERS = ("rpm", "hinge_offset")
#: relative step of the central differences of the matrices (truncation h^2 ~ 1e-10, rounding ~ 1e-15 / h)
STEP = 1e-5


def _vectors(result: ModalResult, system) -> np.ndarray:
    """The result's shapes as unknowns of ``system`` (physical units), one column per mode."""
    sh = result.shapes
    j = result.blade.n_stations - system.analysed.n_stations  # stations inboard of an outboard lag hinge
    cols = {"Z": (sh.deflection, 0), "X": (sh.deflection, 1), "theta": (sh.slope, 0), "theta_F": (sh.slope, 0),
            "theta_E": (sh.slope, 1)}
    x = np.empty((system.n, result.n_modes))
    for i, (station, name) in enumerate(system.dofs):
        arr, comp = cols[name]
        if sh.coupled:
            x[i] = arr[:, j + station, comp]
        else:
            x[i] = arr[:, j + station]
    return x


def _residual(blade: Blade, result: ModalResult, x: np.ndarray) -> np.ndarray:
    """``x^T K x - omega^2 x^T M x`` (physical) for the blade ``blade`` at the result's speed."""
    from .eigen import _energy, assemble

    s = assemble(blade, result.rpm, result.axis, result.pitch)
    xs = x * s.dof_scale[:, None]
    energy = _energy(s, xs)[0] / s.force_scale
    kinetic = s.mass_form(xs) / s.force_scale
    return energy - result.omega**2 * kinetic


def _derivative(result: ModalResult, x: np.ndarray, mass: np.ndarray, perturbed) -> np.ndarray:
    """``h`` d omega / dp by central differences of the residual energies (``perturbed(sign) -> Blade``
    moves the parameter by ``sign * h``)."""
    return _per_omega(result, (_residual(perturbed(1.0), result, x) - _residual(perturbed(-1.0), result, x))
                      / (2.0 * mass))


def sensitivity(result: ModalResult, name: str, step: float = STEP) -> np.ndarray:
    """Derivatives of the result's natural frequencies (rad/s) with respect to ``name`` (see `NAMES`).

    Parameters
    ----------
    result : ModalResult
        A default-convention result of `mykl.solve` (either method: the shapes are the same).
    name : str
        "mass", "ei" (or "ei_flat" / "ei_edge"), "gj", "flap_inertia", "lag_inertia", "pitch_link_stiffness",
        "hinge_offset" or "rpm".
    step : float
        Relative step of the central differences of the matrices.

    Returns
    -------
    numpy.ndarray
        (modes, stations) for "mass", the section inertias and the stiffnesses, (modes,) for
        "pitch_link_stiffness", "hinge_offset" and "rpm"; rad/s per unit of the parameter, in the blade's
        units; read-only.
    """
    from .results import ModalResult

    if not isinstance(result, ModalResult):
        raise InputError(f"result: {shown(result)[:60]} is not a result of mykl.solve; give one (r = mykl.solve(...); "
                         "r.sensitivity(name))", field="result", value=result)
    step = check_range("step", step, "step", "a relative step")
    if not isinstance(name, str) or name not in NAMES:
        raise InputError(f"name: unknown parameter {name!r}; use one of {', '.join(map(repr, NAMES))}",
                         field="name", value=name)
    if result.convention != "default":
        raise InputError("convention: sensitivities need the default convention's symmetric model; solve with "
                         "convention='default'", field="convention", value=result.convention)
    if result.axis == "torsion" or hasattr(result.shapes, "twist"):
        out = _torsion(result, name, step)
    else:
        out = _bending(result, name, step)
    out = _rigid_rows(result, name, _mask_repeated(result, out))
    out.setflags(write=False)
    return out


def _rigid_rows(result: ModalResult, name: str, out: np.ndarray) -> np.ndarray:
    """The rows of the rigid modes (omega = 0) set to their exact derivative, 0, for every parameter that keeps
    them rigid (all but `RIGIDITY_BREAKERS`; the hinge offset keeps them rigid at rest), NaN for the others."""
    rigid = result.omega == 0.0
    if rigid.any():
        keeps = name not in RIGIDITY_BREAKERS or (name == "hinge_offset" and result.rpm == 0.0)
        out[rigid] = 0.0 if keeps else np.nan
    return out


def _torsion(result: ModalResult, name: str, step: float) -> np.ndarray:
    from .sensitivity_torsion import flt_sensitivity, torsion_sensitivity

    if result.axis == "torsion":
        return torsion_sensitivity(result, name)
    return flt_sensitivity(result, name, step)


def _bending(result: ModalResult, name: str, step: float) -> np.ndarray:
    """`sensitivity` of a flatwise, edgewise or coupled flap-lag result."""
    from .eigen import assemble

    if name in TORSION_ONLY:
        raise InputError(f"name: a {result.axis} bending analysis does not depend on {name}; the torsion analyses "
                         "offer it: solve with axis='torsion', or axis='coupled' on a blade with torsion properties",
                         field="name", value=name)
    blade = result.blade
    system = assemble(blade, result.rpm, result.axis, result.pitch)
    x = _vectors(result, system)
    mass = system.mass_form(x * system.dof_scale[:, None]) / system.force_scale
    if name in ("flap_inertia", "lag_inertia"):
        out = _rotary(result, system, x, mass, name)
    elif name == "rpm":
        h = step * max(result.rpm, 1.0)
        out = _rpm_derivative(result, x, mass, h)
    elif name == "hinge_offset":
        out = _per_omega(result, offset_difference(blade, step, lambda moved: _residual(moved, result, x)) / mass)
    else:
        field = {"mass": "mass", "ei_flat": "ei_flat", "ei_edge": "ei_edge"}.get(name)
        if name == "ei":
            if result.axis == "coupled":
                raise InputError("name: a coupled analysis has two stiffnesses; use 'ei_flat' or 'ei_edge'",
                                 field="name", value=name)
            field = "ei_flat" if result.axis == "flatwise" else "ei_edge"
        if field == "mass" or result.axis != "coupled":
            out = _from_segments(result, system, x, mass, field, step)
        else:
            out = _per_station(result, x, mass, field, step)
    return out


def _segment_energy_and_slope(blade: Blade, rpm: float, axis: str, pitch: float, system, x: np.ndarray,
                              step: float):
    """Each segment's strain energy ``x_e^T E x_e`` (physical, (n_seg, k)), its derivative with respect to
    the segment's tension, and the tensions (n_seg,), root first.

    The tension derivative is a central difference in which every segment's tension moves by the same
    relative step at once (the rotor speed squared scaled by ``1 -+ step``): the segment energies are
    separate, so one pair of assemblies gives them all.
    """
    from .eigen import assemble, segment_energies

    def energies(speed: float):
        s = assemble(blade, speed, axis, pitch)
        xs = x * s.dof_scale[:, None]
        return segment_energies(s, xs)[0] / s.force_scale, s.chain.tension[::-1]

    E0, T0 = energies(rpm)
    if rpm > 0:
        (Ep, Tp), (Em, Tm) = (energies(rpm * np.sqrt(1.0 + sg * step)) for sg in (1.0, -1.0))
    else:  # at rest: a forward difference from a small speed (the energies are entire functions of T)
        from .checks import RAD_S_TO_RPM

        (Ep, Tp), (Em, Tm) = energies(np.sqrt(step * system.chain.k_clamped.max()) * RAD_S_TO_RPM), (E0, T0)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where((Tp - Tm)[:, None] > 0, (Ep - Em) / (Tp - Tm)[:, None], 0.0)
    return E0, slope, T0


def _through_tension(radius: np.ndarray, Om2: float, slope: np.ndarray) -> np.ndarray:
    """``d/dm_i`` of ``sum_j T_j s_j`` for every station (stations first, zero at the root): a station mass adds
    ``Omega^2 r_i`` to the tension of every segment inboard of it (Eq. 24), so the derivative is
    ``Omega^2 r_i sum_{j <= i} s_j``. ``slope`` (segments, ...) root first, ``s_j = dR/dT_j``."""
    out = np.zeros((radius.size,) + slope.shape[1:])
    out[1:] = Om2 * radius[1:].reshape((-1,) + (1,) * (slope.ndim - 1)) * np.cumsum(slope, axis=0)
    return out


def _from_segments(result: ModalResult, system, x: np.ndarray, mass: np.ndarray, field: str,
                   step: float) -> np.ndarray:
    """d omega / d m_i or d omega / d EI_j for every station at once, from the segment energies.

    A station mass adds ``Omega^2 r_i`` to the tension of every segment inboard of it and ``m Z^2``
    (edgewise also ``-Omega^2 m X^2``) to the inertia; a segment's stiffness scales its relation
    (``E(EI, T) = EI e(T/EI)``: the same shape under proportional stiffness and tension), so
    ``dE/dEI = (E - T dE/dT) / EI``.
    """
    from .checks import RPM_TO_RAD_S

    analysed = system.analysed
    j0 = result.blade.n_stations - analysed.n_stations
    E, slope, T = _segment_energy_and_slope(result.blade, result.rpm, result.axis, result.pitch, system, x, step)
    Om2 = (result.rpm * RPM_TO_RAD_S) ** 2
    if field == "mass":
        d_w2 = _through_tension(analysed.radius, Om2, slope)  # station i tensions the segments inboard of it
        for k, (st, name) in enumerate(system.dofs):
            if name in ("Z", "X"):
                d_w2[st] -= (result.omega**2 + (Om2 if name == "X" else 0.0)) * x[k] ** 2
    else:
        ei = np.asarray(getattr(analysed, field), dtype=float)[1:]
        d_w2 = np.zeros((analysed.n_stations, result.n_modes))
        d_w2[1:] = (E - T[:, None] * slope) / ei[:, None]
    out = np.zeros((result.n_modes, result.blade.n_stations))
    out[:, j0:] = _per_omega(result, (d_w2 / mass).T)
    return out


def _rotary(result: ModalResult, system, x: np.ndarray, mass: np.ndarray, name: str) -> np.ndarray:
    """d omega / d I_i of a station's section inertia: its rotary blocks (`mykl.rotary`) are linear in it,
    ``d(omega^2) = theta^T (Omega^2 C_rot' - omega^2 M_rot') theta / modal mass``, exact."""
    from .checks import RPM_TO_RAD_S
    from .rotary import section_rotary

    analysed = system.analysed
    n = analysed.n_stations
    unit = [np.full(n, 1.0 if key == name else 0.0) for key in ("flap_inertia", "lag_inertia")]
    beta = np.deg2rad(analysed.twist + result.pitch) if result.axis == "coupled" else 0.0
    M, C = section_rotary(unit[0], unit[1], beta, result.axis)
    slopes = ("theta_F", "theta_E") if result.axis == "coupled" else ("theta",)
    theta = np.zeros((n, len(slopes), result.n_modes))
    for k, (station, dof) in enumerate(system.dofs):
        if dof in slopes:
            theta[station, slopes.index(dof)] = x[k]
    Om2 = (result.rpm * RPM_TO_RAD_S) ** 2
    d_w2 = (Om2 * np.einsum("nim,nij,njm->nm", theta, C, theta)
            - result.omega**2 * np.einsum("nim,nij,njm->nm", theta, M, theta))
    out = np.zeros((result.n_modes, result.blade.n_stations))
    out[:, result.blade.n_stations - n:] = _per_omega(result, (d_w2 / mass).T)
    return out


def _rpm_derivative(result: ModalResult, x: np.ndarray, mass: np.ndarray, h: float) -> np.ndarray:
    import dataclasses

    if result.rpm == 0:  # the model depends on Omega^2: an even function of the speed
        return np.where(result.omega > 0, 0.0, np.nan)

    plus = _residual(result.blade, dataclasses.replace(result, rpm=result.rpm + h), x)
    minus = _residual(result.blade, dataclasses.replace(result, rpm=result.rpm - h), x)
    return _per_omega(result, (plus - minus) / (2 * h) / mass)


def offset_difference(blade: Blade, step: float, residual) -> np.ndarray:
    """``d R / d e``: the derivative of ``residual(moved blade)`` as the whole blade moves outboard (`_moved`), by
    differences with the step ``h = step * blade.length``: central, or, for a root closer to the axis than ``h``
    (it cannot move to a negative radius), the second-order forward difference ``(-3 R(0) + 4 R(h) - R(2h)) / 2h``."""
    h = step * blade.length
    moves, weights = ((0.0, 1.0, 2.0), (-1.5, 2.0, -0.5)) if blade.radius[0] < h else ((1.0, -1.0), (0.5, -0.5))
    return sum(w * residual(_moved(blade, k * h)) for k, w in zip(moves, weights)) / h


def _moved(blade: Blade, de: float) -> Blade:
    """The blade moved radially by ``de`` (hinge and every station)."""
    changes = {"radius": blade.radius + de}
    for key in ("hinge_offset", "lag_hinge_offset"):
        if getattr(blade, key, None) is not None:
            changes[key] = getattr(blade, key) + de
    return blade.replace(**changes)


def _per_station(result: ModalResult, x: np.ndarray, mass: np.ndarray, field: str, step: float) -> np.ndarray:
    blade = result.blade
    values = np.asarray(getattr(blade, field), dtype=float)
    first = 0 if field == "mass" else 1  # the root station's stiffness is not used
    out = np.zeros((result.n_modes, blade.n_stations))
    for i in range(first, blade.n_stations):
        h = step * values[i] if values[i] > 0 else step * float(np.max(values))

        def perturbed(sign: float, i: int = i, h: float = h) -> Blade:
            v = values.copy()
            v[i] += sign * h
            return blade.replace(**{field: v})

        out[:, i] = _derivative(result, x, mass, perturbed) / h
    return out


def _mask_repeated(result: ModalResult, out: np.ndarray) -> np.ndarray:
    w = result.omega
    tol = 1e-9 * max(float(np.max(w, initial=0.0)), 1e-300)
    repeated = np.array([np.count_nonzero(np.abs(w - v) <= tol) > 1 for v in w])
    out = np.array(out, dtype=float)
    out[repeated] = np.nan
    return out
