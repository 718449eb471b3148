"""The eigen method of the torsion analysis (`mykl.torsion_eigen`) against Holzer's transfer search and closed forms.

The two methods solve the same lumped model (station twists, massless GJ segments, the propeller moment, the
pitch link), so their roots agree to rounding and their shapes (twist, torque) to the accuracy of the vectors.
The references: the transfer search (`mykl.torsion.solve_torsion`, determinant roots with the exact count), the
uniform clamped-free closed form ``omega_k = (2k - 1) pi / (2L) sqrt(GJ / I)`` (second-order convergence) and
the propeller-moment shift ``omega^2 = omega_0^2 + Omega^2 (I_lag - I_flap) / I cos 2 theta``.
"""

import math

import numpy as np
import pytest

import mykl
from mykl import Blade

L, GJ, I_FLAP, I_LAG = 100.0, 1.0e6, 0.05, 0.45


def _uniform(n, **kw):
    return Blade.uniform(L, 0.01, 1e6, segments=n, gj=GJ, flap_inertia=I_FLAP, lag_inertia=I_LAG, **kw)


def _tapered(link):
    n = 24
    r = np.linspace(20.0, 260.0, n + 1)
    taper = 1.5 - r / 400
    return Blade(radius=r, mass=0.02 * taper, ei_flat=np.full(n + 1, 1e7), gj=2e6 * taper**3,
                 flap_inertia=0.01 * taper, lag_inertia=0.6 * taper**2, twist=-8.0 * (r - 20) / 240,
                 pitch_link_stiffness=link)


@pytest.mark.parametrize("link", [math.inf, 3.0e5, 50.0])
@pytest.mark.parametrize("rpm, pitch", [(0.0, 0.0), (300.0, 8.0)])
def test_the_eigen_method_gives_the_transfer_searchs_roots_and_shapes(link, rpm, pitch):
    b = _tapered(link)
    tm = mykl.solve(b, rpm, axis="torsion", modes=8, pitch=pitch)
    ei = mykl.solve(b, rpm, axis="torsion", modes=8, pitch=pitch, method="eigen")
    assert ei.search == "eigen" and tm.search != "eigen"
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10)
    np.testing.assert_allclose(ei.shapes.twist, tm.shapes.twist, rtol=0, atol=1e-8)
    scale = np.max(np.abs(tm.shapes.torque), axis=1, keepdims=True)
    np.testing.assert_allclose(ei.shapes.torque / scale, tm.shapes.torque / scale, rtol=0, atol=1e-8)


def test_uniform_clamped_free_converges_to_the_closed_form_at_second_order():
    k = np.arange(1, 4)
    exact = (2 * k - 1) * math.pi / (2 * L) * math.sqrt(GJ / (I_FLAP + I_LAG))
    ns = (20, 40, 80)
    err = np.array([mykl.solve(_uniform(n), 0, axis="torsion", modes=3, method="eigen").omega / exact - 1
                    for n in ns])
    order = np.log2(np.abs(err[:-1] / err[1:]))
    assert np.all(np.abs(order - 2) < 0.02), order


def test_the_propeller_moment_adds_omega_squared_to_every_mode():
    b = _uniform(30)
    rest = mykl.solve(b, 0, axis="torsion", modes=6, method="eigen").omega
    Om = 1000.0 * math.pi / 30
    spun = mykl.solve(b, 1000.0, axis="torsion", modes=6, method="eigen").omega
    np.testing.assert_allclose(spun**2, rest**2 + Om**2 * (I_LAG - I_FLAP) / (I_FLAP + I_LAG), rtol=1e-12)


def test_the_eigen_method_refuses_what_the_transfer_search_refuses():
    with pytest.raises(mykl.InputError) as info:
        mykl.solve(_uniform(5), 0, axis="torsion", modes=6, method="eigen")
    assert info.value.field == "modes"
    with pytest.raises(mykl.InputError) as info:
        mykl.solve(_uniform(5), 0, axis="torsion", method="eigen", pitch=float("nan"))
    assert info.value.field == "pitch"


def test_a_single_station_without_torsional_inertia_is_condensed():
    """One station carries no torsional inertia: its twist is the only massless unknown, condensed by itself
    (a 1 x 1 banded system); the roots and twists are the transfer search's."""
    b = _uniform(4)
    b = b.replace(flap_inertia=np.r_[b.flap_inertia[:2], 0.0, b.flap_inertia[3:]],
                  lag_inertia=np.r_[b.lag_inertia[:2], 0.0, b.lag_inertia[3:]])
    tm = mykl.solve(b, 200.0, axis="torsion", modes=3)
    ei = mykl.solve(b, 200.0, axis="torsion", modes=3, method="eigen")
    assert ei.search == "eigen"
    np.testing.assert_allclose(ei.omega, tm.omega, rtol=1e-10)
    np.testing.assert_allclose(ei.shapes.twist, tm.shapes.twist, rtol=0, atol=1e-8)
