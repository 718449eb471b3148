"""Rotary inertia of the blade sections in the bending analyses (flatwise, edgewise, flap-lag).

A lumped station is a slice of blade, not a point: besides translating with the elastic axis it
turns with it, by the slopes ``theta_F = dZ/dr`` (flap, about the chordwise in-plane axis) and
``theta_E = dX/dr`` (lag, about the axis normal to the plane of rotation). The `mykl.Blade`
fields ``flap_inertia`` (about the chordwise axis) and ``lag_inertia`` (about the axis normal to
the chord), station mass moments of inertia through the elastic axis (mass x length^2), give
that turning its inertia. The station relations are the slope rows of the flap-lag-torsion
station matrices of `mykl.derivation_torsion.station_matrices` (one derivation, from the section's
kinetic energy and centrifugal potential in the rotating frame); on the slopes they hold

``M_rot`` (mass x length^2 / rad^2)
    the kinetic energy ``1/2 theta_dot^T M_rot theta_dot`` of the section turning: with the
    chord at ``beta`` to the plane of rotation (the twist, plus the pitch in the flap-lag
    analysis), ``M_rot = [[I_flap c^2 + I_lag s^2, (I_lag - I_flap) s c], [., I_flap s^2 + I_lag c^2]]``
    (``c, s = cos beta, sin beta``): the section's inertia about the rotor's in-plane and
    out-of-plane axes;
``K_rot = Omega^2 C_rot`` (force x length / rad^2)
    the centrifugal potential ``1/2 theta^T K_rot theta`` of the turned section: tilting the section
    in flap moves its mass above and below the chord radially, outward on one side and inward on
    the other, and the centrifugal field pulls the tilt further (``K_FF = -Omega^2 M_rot,FF``, a
    softening like the edgewise ``-m Omega^2``); turning it in lag, about an axis parallel to the
    rotor shaft, leaves every distance to the shaft unchanged to second order (``K_EE = 0``);
    ``K_FE = Omega^2 (I_flap - I_lag) s c / 2`` couples the two on a twisted section.

The uncoupled analyses take the principal axes in the rotor axes (``beta = 0``, as their
stiffnesses do): flatwise ``M_rot = I_flap``, ``K_rot = -Omega^2 I_flap``; edgewise
``M_rot = I_lag``, ``K_rot = 0``.

Sign convention: the point relation of the transfer chain (`mykl.transfer`, thesis Eq. 25's
rule ``S_n = S_{n+1} + m omega^2 Z_n`` extended to the moments) is
``M_n = M_{n+1} + (omega^2 M_rot - K_rot) theta_n`` with the moments ``(M_F, M_E)`` conjugate to
the slopes: flatwise ``M_n = M_{n+1} + I_flap (omega^2 + Omega^2) theta_n``, edgewise
``M_n = M_{n+1} + I_lag omega^2 theta_n``. In the assembled problem (`mykl.eigen`) ``M_rot`` is
the slope block of the station mass matrix and ``K_rot`` the slope block of its station
stiffness. Blades without the fields (or with them all zero) have no such terms at all.
"""

from __future__ import annotations

import numpy as np

from .blade import Blade
from .derivation_torsion import numeric_station

#: the slopes among the station dofs ``(Z, theta_F, X, theta_E, phi)`` of each bending analysis
SLOPES = {"flatwise": (1,), "edgewise": (3,), "coupled": (1, 3)}


def has_rotary_inertia(blade: Blade) -> bool:
    """Whether any station of ``blade`` has a nonzero ``flap_inertia`` or ``lag_inertia``."""
    return any(value is not None and bool(np.any(value)) for value in (blade.flap_inertia, blade.lag_inertia))


def rotary_blocks(blade: Blade, axis: str, pitch: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Rotary mass and centrifugal stiffness per unit ``Omega^2`` of every station on the slopes of ``axis``.

    Every centrifugal term is proportional to ``Omega^2``: ``K_rot = Omega^2 C_rot``.

    Parameters
    ----------
    blade : Blade
        The analysed blade (any units).
    axis : str
        "flatwise" (slope ``theta``), "edgewise" (``theta``) or "coupled" (``theta_F, theta_E``).
    pitch : float
        Collective pitch, degrees, added to the twist (coupled only).

    Returns
    -------
    (M_rot, C_rot) : numpy.ndarray, each (n_stations, r, r), root first, r = 1 uncoupled, 2 coupled
        Mass x length^2 (per rad^2), and ``K_rot / Omega^2`` in the same unit (see the module text).
    """
    beta = np.deg2rad(blade.twist + pitch) if axis == "coupled" else 0.0
    return section_rotary(blade.section("flap_inertia"), blade.section("lag_inertia"), beta, axis)


def section_rotary(flap_inertia: np.ndarray, lag_inertia: np.ndarray, beta: np.ndarray | float,
                   axis: str) -> tuple[np.ndarray, np.ndarray]:
    """``(M_rot, C_rot)`` (..., r, r) of sections with the inertias ``flap_inertia``, ``lag_inertia``
    (per station, or per unit length for a distributed model) whose chord is at ``beta`` (rad) to the
    plane of rotation, on the slopes of ``axis``; broadcast over the arguments (see `rotary_blocks`)."""
    flap_inertia, lag_inertia, beta = np.broadcast_arrays(np.asarray(flap_inertia, dtype=float),
                                                          np.asarray(lag_inertia, dtype=float),
                                                          np.asarray(beta, dtype=float))
    zero = np.zeros_like(flap_inertia)
    M, K = numeric_station()(zero, zero, flap_inertia, lag_inertia, zero, beta, 1.0)
    idx = list(SLOPES[axis])
    return M[..., idx, :][..., idx], K[..., idx, :][..., idx]
