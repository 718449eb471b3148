"""Rotary inertia of the sections in the bending analyses (flatwise, edgewise, flap-lag; `mykl.rotary`).

Independent references: the Rayleigh beam (Euler-Bernoulli plus rotary inertia) clamped-free, whose
frequency equation is written out here (the roots ``s^2`` of ``EI s^4 + rho I w^2 s^2 - rho A w^2 = 0``
and the 4x4 boundary determinant, the free tip's shear ``EI w''' + rho I w^2 w' = 0``), and, rotating,
the same beam's differential equation integrated from the root (shooting, DOP853 at 1e-12) with the
continuum tension. The lumped model converges to both at second order (the station lumping of
mass, rotary inertia and tension); one or two Richardson steps remove it. The two methods (transfer,
eigen) are one model and agree to rounding; a blade without rotary inertia is computed exactly as
before (the fields all zero change no bit).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import mykl
from mykl import eigen
from mykl.transfer import build, propagate

EI, RHO_A, RHO_I, L = 1.0, 1.0, 0.05**2, 1.0


def rayleigh_determinant(w: float, ei=EI, rho_a=RHO_A, rho_i=RHO_I, length=L) -> float:
    """Clamped-free Rayleigh beam: ``w = A cosh(a r) + B sinh(a r) + C cos(b r) + D sin(b r)``, with
    ``a^2, -b^2`` the roots ``s^2`` of ``EI s^4 + rho I w^2 s^2 - rho A w^2``; rows ``w(0), w'(0),
    EI w''(L)`` and ``EI w'''(L) + rho I w^2 w'(L)`` (the shear at the free tip)."""
    w2 = w * w
    disc = math.sqrt((rho_i * w2) ** 2 + 4 * ei * rho_a * w2)
    a = math.sqrt((disc - rho_i * w2) / (2 * ei))
    b = math.sqrt((disc + rho_i * w2) / (2 * ei))
    ch, sh, c, s = math.cosh(a * length), math.sinh(a * length), math.cos(b * length), math.sin(b * length)
    d1 = [a * sh, a * ch, -b * s, b * c]
    d2 = [a * a * ch, a * a * sh, -b * b * c, -b * b * s]
    d3 = [a**3 * sh, a**3 * ch, b**3 * s, -(b**3) * c]
    rows = [[1.0, 0.0, 1.0, 0.0], [0.0, a, 0.0, b], [ei * x for x in d2],
            [ei * x + rho_i * w2 * y for x, y in zip(d3, d1)]]
    return float(np.linalg.det(np.array(rows)) / ch)


def rayleigh_roots(count: int) -> np.ndarray:
    grid = np.linspace(0.5, 150.0, 6000)
    values = [rayleigh_determinant(w) for w in grid]
    roots = [brentq(rayleigh_determinant, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14)
             for i in range(grid.size - 1) if np.sign(values[i]) != np.sign(values[i + 1])]
    return np.array(roots[:count])


def rotating_residual(w: float, Om: float, direction: str) -> float:
    """Tip determinant of the rotating clamped-free Rayleigh beam, integrated from the root (r = 0).

    ``EI w'''' = (T w')' - (w^2 + c) rho I w'' + (w^2 + s) rho A w`` with the tension
    ``T = Omega^2 rho A (L^2 - r^2) / 2``; flatwise ``c = Omega^2`` (the centrifugal pull on the tilted
    section), ``s = 0``; edgewise ``c = 0``, ``s = Omega^2``. Free tip: ``EI w'' = 0`` and
    ``EI w''' + (w^2 + c) rho I w' = 0`` (T vanishes there)."""
    w2 = w * w
    c = Om**2 if direction == "flatwise" else 0.0
    s = Om**2 if direction == "edgewise" else 0.0

    def f(r, y):
        T, dT = Om**2 * RHO_A * (L**2 - r**2) / 2, -(Om**2) * RHO_A * r
        return [y[1], y[2], y[3], (T * y[2] + dT * y[1] - (w2 + c) * RHO_I * y[2] + (w2 + s) * RHO_A * y[0]) / EI]

    ends = []
    for y0 in ([0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]):
        y = solve_ivp(f, (0.0, L), y0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
        ends.append([EI * y[2], EI * y[3] + (w2 + c) * RHO_I * y[1]])
    return float(np.linalg.det(np.array(ends)))


def _beam(n, **kw):
    fields = dict(flap_inertia=RHO_I, lag_inertia=RHO_I)
    fields.update(kw)
    return mykl.Blade.uniform(length=L, mass_per_length=RHO_A, ei_flat=EI, ei_edge=EI, segments=n, units="si",
                              **fields)


def _blade(root="hingeless", twist=0.0, n=15, **kw):
    r = np.linspace(0.0 if root == "hingeless" else 0.3, 5.0, n)
    fields = dict(flap_inertia=np.full(n, 0.02), lag_inertia=np.full(n, 0.3))
    fields.update(kw)
    return mykl.Blade(radius=r, mass=np.full(n, 2.0), ei_flat=np.full(n, 4e4), ei_edge=np.full(n, 2.4e5),
                      root=root, units="si", twist=np.linspace(0.0, twist, n), **fields)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_rayleigh_beam_closed_form_second_order(axis):
    ref = rayleigh_roots(4)
    assert np.all(ref < np.array([1.8751, 4.6941, 7.8548, 10.9955]) ** 2)  # rotary inertia lowers them
    got = np.array([mykl.solve(_beam(n), 0.0, axis, modes=4).omega for n in (40, 80, 160)])
    err = got / ref - 1
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 2) < 0.03), order
    once = (4 * got[1:] - got[:-1]) / 3
    twice = (16 * once[1] - once[0]) / 15
    assert np.all(np.abs(once[1] / ref - 1) < 3e-7) and np.all(np.abs(twice / ref - 1) < 1e-9), twice / ref - 1


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_rotating_rayleigh_beam_against_the_integrated_equation(axis):
    Om = 6.0
    rpm = Om * 30 / math.pi
    got = np.array([mykl.solve(_beam(n), rpm, axis, modes=3).omega for n in (40, 80, 160)])
    ref = np.array([brentq(rotating_residual, g * 0.99, g * 1.01, args=(Om, axis), xtol=1e-13, rtol=1e-13)
                    for g in got[-1]])
    err = got / ref - 1
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 2) < 0.03), order
    once = (4 * got[1:] - got[:-1]) / 3
    twice = (16 * once[1] - once[0]) / 15
    assert np.all(np.abs(twice / ref - 1) < 1e-6), twice / ref - 1
    # the rotating flatwise section is pulled further by the centrifugal field (omega^2 + Omega^2)
    plain = mykl.solve(_beam(160, flap_inertia=None, lag_inertia=None), rpm, axis, modes=3).omega
    assert np.all(got[-1] < plain)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise", "coupled"])
def test_zero_inertia_fields_change_no_bit(axis):
    """A blade whose flap_inertia and lag_inertia are all zero is the blade without them, bit for bit."""
    plain = _blade(twist=30.0, flap_inertia=None, lag_inertia=None)
    zeros = _blade(twist=30.0, flap_inertia=np.zeros(15), lag_inertia=np.zeros(15))
    assert build(zeros, 300.0, axis).rotary is None
    for method in ("transfer", "eigen"):
        a = mykl.solve(plain, 300.0, axis, modes=5, method=method)
        b = mykl.solve(zeros, 300.0, axis, modes=5, method=method)
        assert np.array_equal(a.omega, b.omega)
        assert np.array_equal(a.shapes.deflection, b.shapes.deflection)
        assert np.array_equal(a.shapes.moment, b.shapes.moment)
    s = eigen.assemble(zeros, 300.0, axis)
    assert s.diagonal_mass and np.all(np.diagonal(s.M)[1::2] == 0) if axis != "coupled" else s.diagonal_mass


@pytest.mark.parametrize("root", ["hingeless", "hinged"])
@pytest.mark.parametrize("axis,twist,rpm", [("flatwise", 0.0, 0.0), ("flatwise", 0.0, 300.0),
                                            ("edgewise", 0.0, 300.0), ("coupled", 0.0, 300.0),
                                            ("coupled", 40.0, 0.0), ("coupled", 40.0, 300.0)])
def test_transfer_and_eigen_agree_with_rotary_inertia(root, axis, twist, rpm):
    blade = _blade(root, twist)
    tm = mykl.solve(blade, rpm, axis, modes=6, pitch=5.0 if axis == "coupled" else 0.0, method="transfer")
    ei = mykl.solve(blade, rpm, axis, modes=6, pitch=5.0 if axis == "coupled" else 0.0, method="eigen")
    assert ei.search == "eigen"
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10, atol=1e-9 * tm.omega.max())
    for q in ("deflection", "slope", "moment", "shear"):
        a, b = getattr(ei.shapes, q), getattr(tm.shapes, q)
        ref = np.maximum(np.max(np.abs(b), axis=tuple(range(1, b.ndim)), keepdims=True), 1e-3 * np.abs(b).max())
        assert np.all(np.abs(a - b) <= 1e-8 * ref), (q, np.max(np.abs(a - b) / ref))
    plain = mykl.solve(_blade(root, twist, flap_inertia=None, lag_inertia=None), rpm, axis, modes=6,
                       pitch=5.0 if axis == "coupled" else 0.0)
    elastic = plain.omega > 0
    assert np.all(tm.omega[elastic] < plain.omega[elastic])  # more inertia, lower frequencies


@pytest.mark.parametrize("axis", ["flatwise", "coupled"])
def test_counts_agree_and_the_slopes_add_modes(axis):
    """The Wittrick-Williams count of the chain is Sylvester's count of K - w^2 M, and every slope with
    rotary inertia is one more natural frequency of the lumped model."""
    blade = _blade("hinged", 40.0)
    chain = build(blade, 300.0, axis)
    system = eigen.assemble(blade, 300.0, axis)
    per = 2 if axis == "coupled" else 1
    assert chain.n_free == 2 * per * (blade.n_stations - 1) + per == np.linalg.matrix_rank(system.M)
    w = mykl.solve(blade, 300.0, axis, modes=9).omega
    probes = 0.5 * (w[:-1] + w[1:])
    counts = propagate(chain, probes**2).count
    assert list(counts) == [system.count_below(p) for p in probes] == list(range(1, 9))
    top = mykl.solve(blade, 300.0, axis, modes=chain.n_free)  # every mode, the slopes' ones included
    assert top.omega.size == chain.n_free


def test_flap_lag_torsion_without_offset_is_the_flap_lag_with_rotary_inertia():
    """With no cg offset the torsion does not couple (every coupling term of the station carries e):
    the flap-lag-torsion bending modes are the flap-lag analysis's with its rotary inertia (consistency,
    not an independent check: the two share the station relations)."""
    blade = _blade(twist=30.0)
    flt = mykl.solve(blade.replace(gj=np.full(15, 1e9)), 300.0, "coupled", modes=8, pitch=4.0)
    bending = flt.omega[np.array(flt.character) != "torsion"][:6]
    fl = mykl.solve(blade, 300.0, "coupled", modes=6, pitch=4.0)
    np.testing.assert_allclose(bending, fl.omega, rtol=1e-10)


@pytest.mark.parametrize("axis,root", [("coupled", "hingeless"), ("both", "hinged")])
def test_batched_fan_with_rotary_inertia_equals_the_per_speed_solves(axis, root):
    """The batched fan (`mykl.eigen_speeds`: station stiffness Omega^2 C at every speed, the mass
    reduced once) gives each speed's `mykl.solve` roots."""
    blade = _blade(root, 30.0)
    fan = mykl.fan(blade, rpm=np.linspace(0.0, 300.0, 7), axis=axis, modes=4, pitch=3.0 if axis == "coupled" else 0.0)
    assert not any(fan.fallbacks.values())
    for results in fan.results.values():
        for res in results:
            ref = mykl.solve(blade, res.rpm, res.axis, modes=res.omega.size, pitch=res.pitch, method="transfer")
            np.testing.assert_allclose(res.omega, ref.omega, rtol=1e-10, atol=1e-9 * ref.omega.max())


# ------------------------------------------------------------------ mykl.fem with rotary inertia
def test_fem_distributed_rayleigh_beam_fourth_order():
    """The consistent rotary mass of the Hermite elements: the Rayleigh closed form at order 4."""
    import mykl.fem as fem

    ref = rayleigh_roots(4)
    err = np.array([fem.solve(_beam(n), 0.0, "flatwise", modes=4, mass="distributed",
                              elements_per_segment=1).omega / ref - 1 for n in (10, 20, 40)])
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 4) < 0.1), order
    assert np.all(np.abs(err[-1]) < 4e-6)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_fem_distributed_rotating_rayleigh_beam_against_the_integrated_equation(axis):
    """Rotating: the elements' centrifugal rotary terms against the integrated equation, and mykl's lumped
    model (Richardson on 40, 80, 160 stations) against the elements, both to 1e-6."""
    import mykl.fem as fem

    Om = 6.0
    rpm = Om * 30 / math.pi
    fe = fem.solve(_beam(40), rpm, axis, modes=3, mass="distributed", elements_per_segment=2).omega
    ref = np.array([brentq(rotating_residual, g * 0.99, g * 1.01, args=(Om, axis), xtol=1e-13, rtol=1e-13)
                    for g in fe])
    assert np.all(np.abs(fe / ref - 1) < 1e-6), fe / ref - 1
    got = np.array([mykl.solve(_beam(n), rpm, axis, modes=3).omega for n in (40, 80, 160)])
    once = (4 * got[1:] - got[:-1]) / 3
    twice = (16 * once[1] - once[0]) / 15
    assert np.all(np.abs(twice / fe - 1) < 1e-6), twice / fe - 1


@pytest.mark.parametrize("axis,twist", [("flatwise", 0.0), ("edgewise", 0.0), ("coupled", 40.0)])
def test_fem_lumped_is_the_myklestad_model_with_rotary_inertia(axis, twist):
    """The lumped elements carry the station inertias at the station slopes: mykl's lumped model, to the
    elements' representation of a tensioned massless segment (exact at rest)."""
    import mykl.fem as fem

    blade = _blade("hingeless", twist)
    for rpm, tol in ((0.0, 1e-9), (300.0, 1e-8)):
        f = fem.solve(blade, rpm, axis, modes=5, mass="lumped", elements_per_segment=8, pitch=2.0 if twist else 0.0)
        m = mykl.solve(blade, rpm, axis, modes=5, pitch=2.0 if twist else 0.0)
        np.testing.assert_allclose(f.omega, m.omega, rtol=tol)


@pytest.mark.parametrize("root", ["hinged", "hingeless"])
def test_fem_lumped_with_a_rank_one_station_inertia(root):
    """A twisted blade with one station's lag inertia zero: that station's rotary mass, turned to the flatwise
    and edgewise slopes, is of rank one (both slopes carry mass, one combination none). The FE's mass on its
    mass dofs is then singular and has no Cholesky factor; the inverse problem is taken on the principal
    coordinates that carry inertia, and gives mykl's lumped model (at rest: exact, to rounding), including
    the count of its modes."""
    import mykl.fem as fem

    lag = np.full(15, 0.3)
    lag[7] = 0.0
    blade = _blade(root, 30.0, lag_inertia=lag)
    f = fem.solve(blade, 0.0, "coupled", modes=6, mass="lumped", elements_per_segment=2)
    m = mykl.solve(blade, 0.0, "coupled", modes=6)
    rigid = 2 if root == "hinged" else 0
    assert np.all(f.omega[:rigid] == 0.0) and np.all(m.omega[:rigid] == 0.0)
    np.testing.assert_allclose(f.omega[rigid:], m.omega[rigid:], rtol=1e-9)
    model = fem.build(blade, 0.0, "coupled", mass="lumped", elements_per_segment=2)
    free_mass = model.M[model.free][:, model.free]
    n_mass = np.count_nonzero(np.asarray(abs(free_mass).sum(axis=1)).ravel() > 0)  # free dofs with mass
    fem.solve(blade, 0.0, "coupled", modes=n_mass - 1, mass="lumped", elements_per_segment=2)  # all the modes
    with pytest.raises(mykl.InputError, match="only") as err:  # one of those dofs moves no mass of its own
        fem.solve(blade, 0.0, "coupled", modes=n_mass, mass="lumped", elements_per_segment=2)
    assert err.value.field == "modes"


def test_fem_without_rotary_inertia_changes_no_bit():
    import mykl.fem as fem

    plain = _blade(twist=30.0, flap_inertia=None, lag_inertia=None)
    zeros = _blade(twist=30.0, flap_inertia=np.zeros(15), lag_inertia=np.zeros(15))
    for mass in ("lumped", "distributed"):
        a = fem.solve(plain, 300.0, "coupled", modes=4, mass=mass)
        b = fem.solve(zeros, 300.0, "coupled", modes=4, mass=mass)
        assert np.array_equal(a.omega, b.omega) and np.array_equal(a.shapes.deflection, b.shapes.deflection)


@pytest.mark.parametrize("axis", ["flatwise", "edgewise"])
def test_forced_response_is_the_superposition_of_every_mode_with_rotary_inertia(axis):
    """`mykl.respond`'s chain carries the slopes' rotary inertia: its response is the sum over every mode
    of the lumped model (the slopes' modes included), each with its modal mass ``sum m Z^2 + I theta^2``."""
    from mykl.response import respond

    blade = _blade()
    inertia = blade.section("flap_inertia" if axis == "flatwise" else "lag_inertia")
    load = np.linspace(0.0, 1.0, blade.n_stations) ** 2
    r = respond(blade, 300.0, load, harmonic=2.3, axis=axis)
    res = mykl.solve(blade, 300.0, axis, modes=build(blade, 300.0, axis).n_free)
    phi, theta = res.shapes.deflection, res.shapes.slope
    q = (phi @ load) / ((np.sum(blade.mass * phi**2, axis=1) + np.sum(inertia * theta**2, axis=1))
                        * (res.omega**2 - r.omega**2))
    for direct, modal in ((r.deflection, q @ phi), (r.slope, q @ theta), (r.moment, q @ res.shapes.moment)):
        np.testing.assert_allclose(modal, direct, rtol=0, atol=1e-9 * np.abs(direct).max())
