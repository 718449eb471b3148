"""The assembled eigenproblem (mykl.eigen) against closed forms and the transfer-matrix path.

The two paths are the same lumped model, so their roots agree to rounding (1e-10 relative is
the budget, or 1e-11 of the highest root for a lag mode far below the rotor speed) and so do their shapes. The
assembled stiffness of an untensioned uniform beam must be the textbook beam stiffness matrix
(exact for a massless segment), which checks the assembly independently of the transfer chain.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mykl
from mykl import eigen, eigen_solve
from mykl.eigen_method import solve_eigen
from mykl.transfer import build, propagate

ROOT_RTOL = 1e-10
#: a mode far below the others (a lag mode with omega^2 << Omega^2, a hinged blade's flap barely turning) is a
#: small difference in both paths: there the rounding of omega^2 is absolute, up to a few thousand ulp of the highest
#: omega^2 computed (checked against 30-digit arithmetic on the same matrices)
ROOT_ATOL_W2 = 1e-12


def same_roots(a, b):
    """Roots (rad/s) equal to 1e-10 relative, or to the absolute rounding level of omega^2 (`ROOT_ATOL_W2`)."""
    a, b = np.asarray(a), np.asarray(b)
    top = float(np.max(b, initial=0.0)) ** 2
    return a.shape == b.shape and bool(np.all(np.abs(a**2 - b**2) <= 2 * ROOT_RTOL * b**2 + ROOT_ATOL_W2 * top))


def _same_modes(blade, rpm, axis, modes=6, pitch=0.0):
    tm = mykl.solve(blade, rpm, axis, modes=modes, pitch=pitch, method="transfer")
    ei = solve_eigen(blade, rpm, axis, modes=modes, pitch=pitch)
    assert same_roots(ei.omega, tm.omega), (ei.omega, tm.omega)
    for q in ("deflection", "slope", "moment", "shear"):
        a, b = getattr(ei.shapes, q), getattr(tm.shapes, q)
        # per mode, floored for a rigid mode's zero moment and shear (rounding there is relative to the others)
        ref = np.maximum(np.max(np.abs(b), axis=tuple(range(1, b.ndim)), keepdims=True), 1e-3 * np.abs(b).max())
        assert np.all(np.abs(a - b) <= 1e-8 * ref), (q, np.max(np.abs(a - b) / ref))
    return tm, ei


def _twisted(root="hingeless", n=12, twist=40.0, ratio=6.0):
    r = np.linspace(0.0 if root == "hingeless" else 0.3, 5.0, n)
    return mykl.Blade(radius=r, mass=np.full(n, 2.0), ei_flat=np.full(n, 4e4), ei_edge=np.full(n, 4e4 * ratio),
                      root=root, units="si", twist=np.linspace(0.0, twist, n))


def test_segment_matrices_are_symmetric_and_positive():
    """A conservative segment's field matrix is symplectic: its stiffness matrix is symmetric (before the
    symmetrisation) and positive semi-definite (two rigid-body modes at rest, one under tension)."""
    blade = mykl.h3()
    for rpm in (0.0, 203.0):
        chain = build(blade, rpm, "coupled")
        from mykl.transfer import _LAYOUT

        lay = _LAYOUT[8]
        fr, dr = list(lay["force"]), list(lay["disp"])
        F = chain.fields
        A_inv = np.linalg.inv(F[:, dr][:, :, fr])
        K_io = F[:, fr][:, :, dr] - F[:, fr][:, :, fr] @ A_inv @ F[:, dr][:, :, dr]
        # the off-diagonal blocks are each other's transposes: K_oi = -K_io^T
        assert np.allclose(A_inv, -np.swapaxes(K_io, -1, -2), rtol=0, atol=1e-9 * np.abs(A_inv).max())
        E = eigen.segment_matrices(F, 8)
        lam = np.linalg.eigvalsh(E)
        assert lam.min() >= -1e-9 * lam.max()


def test_untensioned_uniform_beam_assembles_the_textbook_stiffness_matrix():
    """Non-rotating, a massless segment's exact stiffness is the cubic beam element's (EI/l^3)[12 6l ...]."""
    EI, length, n_seg = 3.0e4, 6.0, 5
    blade = mykl.Blade.uniform(length=length, mass_per_length=1.5, ei_flat=EI, segments=n_seg, units="si")
    s = eigen.assemble(blade, 0.0, "flatwise")
    l = length / n_seg
    k = EI / l**3 * np.array([[12, 6 * l, -12, 6 * l], [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                              [-12, -6 * l, 12, -6 * l], [6 * l, 2 * l**2, -6 * l, 4 * l**2]])
    n = 2 * (n_seg + 1)
    K = np.zeros((n, n))
    for j in range(n_seg):
        K[2 * j:2 * j + 4, 2 * j:2 * j + 4] += k
    # dofs (Z, theta) per station, root first; the clamp removes station 0's two
    assert s.dofs[:2] == ((1, "Z"), (1, "theta"))
    assert np.allclose(s.K, K[2:, 2:], rtol=0, atol=1e-10 * np.abs(K).max())
    m = np.diagonal(s.M)
    assert np.allclose(m[0::2], blade.mass[1:]) and np.all(m[1::2] == 0) and np.all(s.M == np.diag(m))


def test_tensioned_segment_stiffness_matches_the_geometric_stiffness_to_first_order():
    """A small tension T adds the consistent geometric stiffness (T/30l)[36 3l -36 3l; ...] to first order."""
    EI, l, T = 1.0e4, 1.0, 1.0  # eps = T l^2 / EI = 1e-4: second-order terms ~1e-8 relative
    from mykl.derivation import numeric_field

    F0, F1 = numeric_field("exact")(0.0, l, EI), numeric_field("exact")(T, l, EI)
    dK = eigen.segment_matrices(F1, 4) - eigen.segment_matrices(F0, 4)
    kg = T / (30 * l) * np.array([[36, 3 * l, -36, 3 * l], [3 * l, 4 * l**2, -3 * l, -l**2],
                                  [-36, -3 * l, 36, -3 * l], [3 * l, -l**2, -3 * l, 4 * l**2]])
    # segment_matrices order is [Z_in, th_in, Z_out, th_out] with the chain's slope sign (theta = dZ/dr,
    # r outward): the same as the element above with node 1 = inboard
    assert np.allclose(dK, kg, rtol=0, atol=1e-6 * np.abs(kg).max())


@pytest.mark.parametrize("name", ["h3", "h3r"])
@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
@pytest.mark.parametrize("rpm", [0.0, 203.0, 260.0])
def test_bundled_blades_same_roots_and_shapes(name, axis, rpm):
    _same_modes(mykl.resolve(name), rpm, axis)


@pytest.mark.parametrize("root", ["hinged", "hingeless"])
@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_uniform_beams_same_roots_and_shapes(root, axis):
    blade = mykl.Blade.uniform(length=10.0, mass_per_length=2.0, ei_flat=1e5, ei_edge=4e5, segments=40,
                               root=root, units="si", root_radius=0.5 if root == "hinged" else 0.0)
    lam = 6.0  # Omega sqrt(m L^4 / EI)
    rpm = lam * math.sqrt(1e5 / (2.0 * 10.0**4)) * 30 / math.pi
    _same_modes(blade, rpm, axis, modes=8)


@pytest.mark.parametrize("root", ["hinged", "hingeless"])
@pytest.mark.parametrize("pitch", [0.0, 12.0])
def test_coupled_twisted_blades_same_roots_and_shapes(root, pitch):
    _same_modes(_twisted(root), 300.0, "coupled", modes=8, pitch=pitch)


def test_repeated_roots_split_into_flap_and_lag_like_the_transfer_path():
    """Untwisted, equal stiffnesses, at rest: every root is double. The eigenvectors span each eigenspace;
    split as the transfer path does they are pure flap and pure lag, mass-orthogonal."""
    blade = _twisted("hingeless", twist=0.0, ratio=1.0)
    tm, ei = _same_modes(blade, 0.0, "coupled", modes=6)
    assert np.allclose(ei.omega[0::2], ei.omega[1::2], rtol=1e-12)
    assert np.allclose(np.sort(ei.flap_fraction.reshape(3, 2), axis=1), [[0, 1]] * 3, atol=1e-10)
    d = ei.shapes.deflection.reshape(6, -1)
    gram = (d * np.repeat(blade.mass, 2)) @ d.T
    off = gram - np.diag(np.diag(gram))
    assert np.abs(off).max() <= 1e-10 * np.abs(np.diag(gram)).max()


def test_rigid_modes_are_exactly_zero():
    h3 = mykl.h3()
    assert solve_eigen(h3, 0.0, "coupled", modes=3).omega[:2].tolist() == [0.0, 0.0]
    hub = mykl.Blade.uniform(length=5.0, mass_per_length=1.0, ei_flat=1e4, segments=10, root="hinged", units="si")
    r = solve_eigen(hub, 200.0, "edgewise", modes=2)
    assert r.omega[0] == 0.0 and r.omega[1] > 0
    assert np.allclose(r.shapes.deflection[0], (hub.radius - hub.radius[0]) / hub.length)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
def test_inertia_count_is_the_wittrick_williams_count(axis):
    blade = mykl.h3r()
    s = eigen.assemble(blade, 203.0, axis)
    w = mykl.solve(blade, 203.0, axis, modes=6, method="transfer").omega
    trial = np.concatenate([0.5 * (w[:-1] + w[1:]), [0.9 * w[0], 1.1 * w[-1]]])
    J = propagate(build(blade, 203.0, axis), trial**2).count
    assert [s.count_below(t) for t in trial] == J.tolist()


def test_banded_lanczos_path_agrees_with_the_dense_path(monkeypatch):
    blade = mykl.Blade.uniform(length=10.0, mass_per_length=2.0, ei_flat=1e5, segments=120, units="si")
    dense = solve_eigen(blade, 250.0, "flatwise", modes=4)
    monkeypatch.setattr(eigen_solve, "DENSE_LIMIT", 10)
    banded = solve_eigen(blade, 250.0, "flatwise", modes=4)
    assert np.allclose(banded.omega, dense.omega, rtol=1e-11)
    assert np.allclose(banded.shapes.deflection, dense.shapes.deflection, rtol=0, atol=1e-8)


def test_omega_range_selects_the_same_modes():
    blade = mykl.h3()
    tm = mykl.solve(blade, 203.0, "flatwise", omega_range=(30.0, 200.0), method="transfer")
    ei = solve_eigen(blade, 203.0, "flatwise", omega_range=(30.0, 200.0))
    assert np.allclose(ei.omega, tm.omega, rtol=ROOT_RTOL)


def test_k_and_m_are_physical_and_read_only():
    """K and M in the blade's units give the same frequencies (static condensation of the massless slopes)."""
    import scipy.linalg

    s = eigen.assemble(mykl.h3(), 203.0, "edgewise")
    assert s.n == 2 * (s.blade.n_stations - 1) + 1  # hinged: the root slope is free
    m = np.diagonal(s.M)
    assert np.all(s.M == np.diag(m))  # no rotary inertia: M is diagonal
    a, b = s.massive, np.flatnonzero(m == 0)
    K_c = s.K[np.ix_(a, a)] - s.K[np.ix_(a, b)] @ np.linalg.solve(s.K[np.ix_(b, b)], s.K[np.ix_(b, a)])
    w2 = scipy.linalg.eigh(K_c, np.diag(m[a]), eigvals_only=True)
    tm = mykl.solve(s.blade, 203.0, "edgewise", modes=3, method="transfer")
    assert np.allclose(np.sqrt(w2[:3]), tm.omega, rtol=1e-9)
    assert np.allclose(m[a], s.blade.mass[[s.dofs[i][0] for i in a]])
    for arr in (s.K, s.M, s.elements):
        assert not arr.flags.writeable


def test_bad_inputs_name_the_field():
    with pytest.raises(mykl.InputError) as exc:
        eigen.assemble(mykl.h3(), 203.0, "flatwise", convention="thesis")
    assert exc.value.field == "convention"
    with pytest.raises(mykl.InputError) as exc:
        solve_eigen(mykl.h3(), 203.0, "flatwise", modes=25)
    assert exc.value.field == "modes"
    with pytest.raises(mykl.InputError) as exc:
        eigen.assemble(mykl.h3(), 203.0, "diagonal")
    assert exc.value.field == "axis"


@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
@pytest.mark.parametrize("spring", [0.0, 3e6, 2e8, math.inf])
def test_root_springs_same_roots_and_shapes(axis, spring):
    """A hinge spring is a diagonal stiffness on the root slope (an infinite one clamps it)."""
    blade = mykl.h3().replace(flap_spring=spring, lag_spring=spring)
    _same_modes(blade, 203.0, axis, modes=5)
    s = eigen.assemble(blade, 203.0, axis)
    per = 4 if axis == "coupled" else 2
    assert s.n == per * blade.n_stations - per // 2 * (2 if math.isinf(spring) else 1)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_outboard_lag_hinge_same_roots_and_shapes(axis):
    blade = mykl.h3().replace(lag_hinge_offset=float(mykl.h3().radius[1]))
    _same_modes(blade, 203.0, axis, modes=5)


@pytest.mark.parametrize("axis", ["flatwise", "coupled"])
@pytest.mark.parametrize("bare", [1, 3])
def test_a_single_slope_without_inertia_is_condensed(axis, bare):
    """Rotary inertia at every station but one: that one slope is the only massless unknown, condensed
    by itself (a 1 x 1 banded system), and both paths give the same roots and shapes."""
    n = 5
    inertia = np.full(n, 0.1)
    inertia[bare] = 0.0
    blade = mykl.Blade(radius=np.linspace(0.0, 5.0, n), mass=np.full(n, 2.0), ei_flat=np.full(n, 4e4),
                       ei_edge=np.full(n, 2e5), units="si", flap_inertia=inertia, lag_inertia=np.full(n, 0.1),
                       twist=np.linspace(0.0, 20.0, n))
    _same_modes(blade, 100.0, axis, modes=4)
