"""Sensitivities of the torsion and flap-lag-torsion frequencies, from the mode shapes.

The same first-order perturbation as `mykl.sensitivity`, for the lumped models of `mykl.torsion`
(Holzer) and `mykl.flt` (flap-lag-torsion): with the mode's station displacements
``q_n = (Z, theta_F, X, theta_E, phi)`` and the residual energy

    R(p) = sum_segments [E_bend(p) + ((GJ + T k_A^2) / l) (phi_out - phi_in)^2]
           + sum_stations q^T (K_p(p) - omega^2 M_p(p)) q,

which is zero and stationary at the mode, ``d(omega^2)/dp = dR/dp / sum_stations q^T M_p q``: the mode
normalised with the *whole* station mass matrix (translational mass, the cg offset's flap- and
lag-torsion couplings, torsional and rotary inertias), so for a torsion segment of length ``l_j``

    d(omega^2) / d GJ_j = (phi_j - phi_{j-1})^2 / l_j / (q^T M q)        exactly (no difference taken).

``E_bend`` is the tensioned bending segment's strain energy of the coupled flap-lag analysis
(`mykl.eigen.segment_energies`); ``M_p`` and ``K_p`` are the station matrices of
`mykl.derivation_torsion.station_matrices`. A station mass enters ``M_p`` and ``K_p`` linearly (the
inertias are about the elastic axis and given separately) and adds centrifugal tension to every
segment inboard of it; a bending stiffness enters its own segment only, so one pair of assemblies with
every segment's stiffness moved by the same relative step gives every segment's derivative.

The section inertias ``flap_inertia`` and ``lag_inertia`` (about the elastic axis) enter the station
matrices linearly, at their own station only: ``"flap_inertia"`` and ``"lag_inertia"`` are d omega / d I_i
(rad/s per mass x length^2) for every station, (modes, stations), exact.

The pitch link, a root torsional spring ``k_p`` (`mykl.Blade.pitch_link_stiffness`, moment per radian), adds
``k_p phi_root^2`` to the residual energy of both analyses, so

    d(omega^2) / d k_p = phi_root^2 / (q^T M q),      d omega / d k_p = phi_root^2 / (q^T M q) / (2 omega)

exactly (``phi_root`` the mode's twist at the root station): ``"pitch_link_stiffness"``, rad/s per (force x
length / rad), (modes,). A mode that does not twist the root does not feel the link. A root clamped in pitch
(``k_p = inf``) has no derivative: an `InputError` (give a finite stiffness).

The trapeze effect (`mykl.Blade.tension_radius`, `mykl.torsion.segment_gj`) adds ``T_j k_A,j^2`` to a segment's
``GJ``, with ``T_j = Omega^2 sum m_i r_i`` over the stations outboard of it (Eq. 24): a station mass stiffens the
torsion of every segment inboard of it, and the stiffness grows with ``Omega^2``; both derivatives include it,
exactly (``dR/dT_j = k_A,j^2 (phi_j - phi_{j-1})^2 / l_j``).

The uncoupled torsion analysis depends on ``gj``, the inertias, the pitch link and the rotor speed (the
propeller moment ``Omega^2 (I_lag - I_flap) cos 2 theta``), and on the station masses through the trapeze
effect only: it offers ``"gj"``, the inertias, ``"pitch_link_stiffness"``, ``"mass"`` (exactly zero for a blade
without ``tension_radius``) and ``"rpm"``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .checks import RPM_TO_RAD_S, rpm_to_rad_s
from .errors import InputError, shown

if TYPE_CHECKING:  # pragma: no cover
    from .blade import Blade
    from .results import ModalResult

#: the parameters of each analysis (see `mykl.sensitivity.NAMES` for their meaning)
TORSION_NAMES = ("gj", "flap_inertia", "lag_inertia", "pitch_link_stiffness", "mass", "rpm")
FLT_NAMES = ("mass", "ei_flat", "ei_edge", "gj", "flap_inertia", "lag_inertia", "pitch_link_stiffness",
             "hinge_offset", "rpm")
INERTIAS = ("flap_inertia", "lag_inertia")


def _per_omega(result: ModalResult, d_w2: np.ndarray) -> np.ndarray:
    """d omega = d(omega^2) / (2 omega), NaN for a rigid mode; ``d_w2`` has the modes first."""
    w = result.omega.reshape((-1,) + (1,) * (d_w2.ndim - 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(w > 0, d_w2 / (2.0 * w), np.nan)


def _gj(result: ModalResult, twist: np.ndarray, modal_mass: np.ndarray) -> np.ndarray:
    """d(omega^2)/d GJ_j = (phi_j - phi_{j-1})^2 / l_j / modal mass, (modes, stations), the root entry 0."""
    out = np.zeros(twist.shape)
    out[:, 1:] = np.diff(twist, axis=1) ** 2 / result.blade.segment_lengths / modal_mass[:, None]
    return out


def _trapeze_slope(blade: Blade, twist: np.ndarray) -> np.ndarray:
    """``dR/dT_j = k_A,j^2 (phi_j - phi_{j-1})^2 / l_j`` of every segment (modes, segments), root first: the
    residual's change per unit tension of a segment through the trapeze effect (zeros without it)."""
    return blade.section("tension_radius")[1:] ** 2 / blade.segment_lengths * np.diff(twist, axis=-1) ** 2


def _pitch_link(result: ModalResult, twist: np.ndarray, modal_mass: np.ndarray) -> np.ndarray:
    """d(omega^2)/d k_p = phi_root^2 / modal mass, (modes,); refused for a root clamped in pitch."""
    from .sections import finite_pitch_link

    finite_pitch_link(result.blade, "a derivative with respect to an infinite stiffness is not defined")
    return twist[:, 0] ** 2 / modal_mass


def _require(result: ModalResult, analysis: str, coupled: bool) -> None:
    """InputError naming ``result`` unless it is a result of ``analysis`` (torsion, or flap-lag-torsion)."""
    axis = getattr(result, "axis", None)
    twists = hasattr(getattr(result, "shapes", None), "twist")
    if not (twists and axis == ("coupled" if coupled else "torsion")):
        raise InputError(f"result: {shown(result)[:60]} is not a {analysis} result; give one, or use "
                         "mykl.sensitivity.sensitivity (result.sensitivity(name)), which takes every analysis",
                         field="result", value=result)


def torsion_sensitivity(result: ModalResult, name: str) -> np.ndarray:
    """d omega / dp of an uncoupled torsion result (``axis="torsion"``): "gj", the inertias,
    "pitch_link_stiffness" or "rpm", exact."""
    _require(result, "torsion (axis='torsion')", coupled=False)
    if name not in TORSION_NAMES:
        raise InputError(f"name: the uncoupled torsion analysis depends on gj, the section inertias, the pitch link, "
                         f"the rotor speed and (through the trapeze effect) the masses only, not on {name!r}; use "
                         f"{', '.join(map(repr, TORSION_NAMES))} (axis='coupled' for the bending stiffnesses)",
                         field="name", value=name)
    from .sensitivity import _through_tension
    from .torsion import propeller_stiffness
    from .transfer import tensions

    blade = result.blade
    phi = result.shapes.twist
    inertia = blade.section("flap_inertia") + blade.section("lag_inertia")
    modal_mass = np.sum(inertia * phi**2, axis=1)
    if name == "gj":
        return _per_omega(result, _gj(result, phi, modal_mass))
    if name == "pitch_link_stiffness":
        return _per_omega(result, _pitch_link(result, phi, modal_mass))
    if name == "mass":  # a station mass tensions every segment inboard of it
        d = _through_tension(blade.radius, rpm_to_rad_s(result.rpm) ** 2, _trapeze_slope(blade, phi).T).T
        return _per_omega(result, d / modal_mass[:, None])
    if name in INERTIAS:  # I enters the inertia I_flap + I_lag and the propeller moment, both linearly
        from .derivation_torsion import numeric_propeller

        unit = _unit(blade, name)
        angle = np.deg2rad(blade.twist + result.pitch)
        dp = numeric_propeller()(rpm_to_rad_s(result.rpm), unit["flap_inertia"], unit["lag_inertia"], angle)
        return _per_omega(result, (dp[None, :] - result.omega[:, None] ** 2) * phi**2 / modal_mass[:, None])
    # P = Omega^2 p(theta) and T = Omega^2 t: d(omega^2)/d RPM = (sum p phi^2 + sum t dR/dT) / modal mass
    # * d(Omega^2)/d RPM
    p = propeller_stiffness(blade, 1.0, result.pitch)
    t = tensions(blade, 1.0)[::-1] * _trapeze_slope(blade, phi)  # the tension per Omega^2, root first
    d_om2 = 2.0 * result.rpm * RPM_TO_RAD_S**2
    return _per_omega(result, (np.sum(p * phi**2, axis=1) + np.sum(t, axis=1)) / modal_mass * d_om2)


# ------------------------------------------------------------------ flap-lag-torsion
def _displacements(result: ModalResult) -> np.ndarray:
    """The mode's station displacements ``(Z, theta_F, X, theta_E, phi)``, (modes, stations, 5), physical."""
    from .flt import DISP

    return np.asarray(result.shapes.states)[..., list(DISP)]


def _station_forms(blade: Blade, rpm: float, pitch: float, q: np.ndarray,
                   values: dict[str, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``q^T K_p q`` and ``q^T M_p q`` of every station, (stations, modes); ``values`` replaces the blade's
    mass and inertias."""
    from .derivation_torsion import numeric_station

    v = values or {"mass": blade.mass, **{key: blade.section(key) for key in INERTIAS}}
    M, K = numeric_station()(v["mass"], blade.section("cg_offset"), v["flap_inertia"], v["lag_inertia"],
                             blade.radius, np.deg2rad(blade.twist + pitch), rpm * RPM_TO_RAD_S)
    return (np.einsum("mni,nij,mnj->nm", q, K, q), np.einsum("mni,nij,mnj->nm", q, M, q))


def _bending(blade: Blade, rpm: float, pitch: float, q: np.ndarray):
    """The coupled flap-lag system of ``blade`` and the mode's bending unknowns in it (physical), (n, modes)."""
    from .eigen import assemble

    system = assemble(blade, rpm, "coupled", pitch)
    if system.analysed.n_stations != blade.n_stations:  # pragma: no cover - the flt analysis has no lag hinge cut
        raise InputError("lag_hinge_offset: sensitivities of a flap-lag-torsion blade cut at an outboard lag hinge "
                         "are not available", field="lag_hinge_offset")
    column = {"Z": 0, "theta_F": 1, "X": 2, "theta_E": 3}
    x = np.stack([q[:, st, column[dof]] for st, dof in system.dofs])
    return system, x


def _bending_energies(blade: Blade, rpm: float, pitch: float, q: np.ndarray) -> np.ndarray:
    """Each bending segment's strain energy (physical), (segments, modes), root first."""
    from .eigen import segment_energies

    system, x = _bending(blade, rpm, pitch, q)
    return segment_energies(system, x * system.dof_scale[:, None])[0] / system.force_scale


def _residual(blade: Blade, result: ModalResult, q: np.ndarray, rpm: float) -> np.ndarray:
    """The parameter-dependent part of ``x^T (K - omega^2 M) x`` (physical), (modes,): the root springs and
    the pitch link are left out (no parameter moves them)."""
    from .torsion import segment_gj

    k_form, m_form = _station_forms(blade, rpm, result.pitch, q)
    gj = segment_gj(blade, rpm_to_rad_s(rpm))
    torsion = gj[:, None] / blade.segment_lengths[:, None] * np.diff(q[..., 4], axis=1).T ** 2
    return (_bending_energies(blade, rpm, result.pitch, q).sum(axis=0) + torsion.sum(axis=0)
            + (k_form - result.omega**2 * m_form).sum(axis=0))


def _stiffness(result: ModalResult, q: np.ndarray, field: str, step: float) -> np.ndarray:
    """d(omega^2 q^T M q)/d EI_j of every segment at once (each segment's energy depends on its own EI only)."""
    blade = result.blade
    ei = np.asarray(getattr(blade, field), dtype=float)
    E = [_bending_energies(blade.replace(**{field: ei * (1.0 + s * step)}), result.rpm, result.pitch, q)
         for s in (1.0, -1.0)]
    out = np.zeros((result.n_modes, blade.n_stations))
    out[:, 1:] = ((E[0] - E[1]) / (2.0 * step * ei[1:, None])).T
    return out


def _unit(blade: Blade, name: str) -> dict[str, np.ndarray]:
    """A unit value of ``name`` ("mass" or an inertia) and zero of the others at every station: the station
    matrices are linear in them, so the matrices of these values are their derivatives."""
    return {key: np.full(blade.n_stations, 1.0 if key == name else 0.0) for key in ("mass", *INERTIAS)}


def _inertia(result: ModalResult, q: np.ndarray, name: str) -> np.ndarray:
    """d(omega^2 q^T M q)/d p_i of every station's station terms, p = "mass" or an inertia (modes, stations)."""
    k_form, m_form = _station_forms(result.blade, result.rpm, result.pitch, q, _unit(result.blade, name))
    return (k_form - result.omega**2 * m_form).T


def _mass(result: ModalResult, q: np.ndarray, step: float) -> np.ndarray:
    """d(omega^2 q^T M q)/d m_i: the station's own terms (linear in m) and the tension it adds inboard."""
    from .sensitivity import _segment_energy_and_slope, _through_tension

    blade = result.blade
    d = _inertia(result, q, "mass")  # dK_p/dm, dM_p/dm (linear in m)
    system, x = _bending(blade, result.rpm, result.pitch, q)
    _, slope, _ = _segment_energy_and_slope(blade, result.rpm, "coupled", result.pitch, system, x, step)
    slope = slope + _trapeze_slope(blade, q[..., 4]).T  # (segments, modes): the tension's work on the twist
    return d + _through_tension(blade.radius, (result.rpm * RPM_TO_RAD_S) ** 2, slope).T


def flt_sensitivity(result: ModalResult, name: str, step: float) -> np.ndarray:
    """d omega / dp of a flap-lag-torsion result (``axis="coupled"`` with torsion properties)."""
    from .sensitivity import offset_difference

    _require(result, "flap-lag-torsion (axis='coupled' on a blade with torsion properties)", coupled=True)
    if name not in FLT_NAMES:
        raise InputError(f"name: a flap-lag-torsion analysis offers {', '.join(map(repr, FLT_NAMES))}"
                         + ("; it has two bending stiffnesses, use 'ei_flat' or 'ei_edge'" if name == "ei" else ""),
                         field="name", value=name)
    blade = result.blade
    q = _displacements(result)
    modal_mass = _station_forms(blade, result.rpm, result.pitch, q)[1].sum(axis=0)
    if name == "gj":
        return _per_omega(result, _gj(result, q[..., 4], modal_mass))
    if name == "pitch_link_stiffness":
        return _per_omega(result, _pitch_link(result, q[..., 4], modal_mass))
    if name == "mass":
        d = _mass(result, q, step)
    elif name in INERTIAS:
        d = _inertia(result, q, name)
    elif name in ("ei_flat", "ei_edge"):
        d = _stiffness(result, q, name, step)
    elif name == "rpm" and result.rpm == 0:
        d = np.zeros(result.n_modes)  # the model depends on Omega^2: an even function of the speed
    elif name == "rpm":
        h = step * result.rpm
        d = (_residual(blade, result, q, result.rpm + h) - _residual(blade, result, q, result.rpm - h)) / (2 * h)
    else:
        d = offset_difference(blade, step, lambda moved: _residual(moved, result, q, result.rpm))
    return _per_omega(result, d / (modal_mass[:, None] if d.ndim == 2 else modal_mass))


def residual_check(result: ModalResult) -> np.ndarray:
    """``R / (omega^2 q^T M q)`` of each mode without the root springs: near rounding for a root without springs
    (a check that the energies above are those of the analysed model)."""
    q = _displacements(result)
    modal_mass = _station_forms(result.blade, result.rpm, result.pitch, q)[1].sum(axis=0)
    return _residual(result.blade, result, q, result.rpm) / (result.omega**2 * modal_mass)
