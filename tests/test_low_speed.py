"""A hinged blade turning very slowly, on the coupled axis: the near-rigid flap and lag, and what cannot be resolved.

At a slow rotation a hinged blade flaps and lags almost rigidly about its hinge, at the rigid-blade frequencies
(thesis Eqs. 3 and 8: ``nu_flap^2 = 1 + e S / I``, ``nu_lag^2 = e S / I``, with ``S = sum m x`` and
``I = sum m x^2``, ``x = r - e``), exact up to an elastic correction of order ``(Omega / omega_elastic)^2``.
Those roots are tiny beside the elastic ones. The coupled transfer matrices, which hold both bending stiffnesses,
resolve w^2 near zero only to `mykl.options.coupled_rounding` (a multiple of eps times the stiffest segment's
bending scale): below ``1e10`` times it a root is refused, naming ``rpm``, rather than returned from rounding (or
a root count upset by rounding taken for a statically unstable blade). The assembled eigenproblem resolves them
far further.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mykl
from mykl.checks import RPM_TO_RAD_S
from mykl.options import COUPLED_ROUNDING, coupled_rounding


def _rigid_nu(blade):
    """The rigid-blade flap and lag frequencies per rev (thesis Eqs. 3 and 8), ascending: lag, flap."""
    e = blade.radius[0]
    x = blade.radius - e
    ratio = e * np.sum(blade.mass * x) / np.sum(blade.mass * x**2)
    return np.sqrt([ratio, 1.0 + ratio])


def _axis_blade():
    """A uniform hinged blade with its hinge on the axis: its lag is an exact zero at any speed."""
    return mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=20, root="hinged")


@pytest.mark.parametrize("pitch", [0.0, 8.0])
def test_the_default_path_finds_the_rigid_blade_frequencies_of_a_slow_h3(pitch):
    """Down to 1e-5 RPM the eigen path gives the H-3's near-rigid lag and flap at the rigid-blade frequencies
    (0.2345 and 1.0271 per rev) to 1e-11 (the elastic correction is 2e-10 at 0.1 RPM and falls as Omega^2)."""
    h3 = mykl.h3()
    nu = _rigid_nu(h3)
    for rpm in (1e-2, 1e-3, 1e-4, 1e-5):
        r = mykl.solve(h3, rpm, "coupled", modes=2, pitch=pitch)
        np.testing.assert_allclose(r.omega / (rpm * RPM_TO_RAD_S), nu, rtol=1e-11)


def test_too_slow_is_refused_naming_rpm_never_a_wrong_root_or_a_false_instability():
    """At 3e-6 RPM the eigen path cannot certify the H-3's near-rigid pair and the transfer matrices cannot
    resolve it: refused naming rpm (the transfer search returned the flap 9 % off). At 1e-6 RPM, pitched, the
    transfer search's root count, upset by rounding, called the blade statically unstable."""
    for rpm, pitch in ((3e-6, 0.0), (3e-6, 8.0), (1e-6, 8.0)):
        with pytest.raises(mykl.InputError) as exc:
            mykl.solve(mykl.h3(), rpm, "coupled", modes=2, pitch=pitch)
        assert exc.value.field == "rpm" and "cannot resolve" in str(exc.value) and "unstable" not in str(exc.value)


def test_the_transfer_search_takes_the_coupled_axis_only_where_it_resolves_the_pair():
    """method='transfer' on the H-3: refused at 0.5 RPM, where the lag root's w^2 (0.055 Omega^2) is below
    1e10 times the rounding; at 2 RPM both methods agree to 1e-10."""
    h3 = mykl.h3()
    level = coupled_rounding(h3) / 1e-10
    lag = _rigid_nu(h3)[0]
    assert (lag * 0.5 * RPM_TO_RAD_S) ** 2 < level < (lag * 2.0 * RPM_TO_RAD_S) ** 2
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(h3, 0.5, "coupled", modes=3, method="transfer")
    assert exc.value.field == "rpm"
    t = mykl.solve(h3, 2.0, "coupled", modes=3, method="transfer").omega
    e = mykl.solve(h3, 2.0, "coupled", modes=3, method="eigen").omega
    np.testing.assert_allclose(t, e, rtol=1e-10)


def test_a_hinge_on_the_axis_lags_exactly_rigidly_and_is_not_refused_for_it():
    """A hinge on the axis: the lag is an exact zero at any speed, the flap the rigid 1/rev; the eigen path
    gives both at 1e-4 RPM; the transfer search refuses the flap there (it called the blade unstable) and takes
    it at 300 RPM, where both methods agree."""
    blade = _axis_blade()
    r = mykl.solve(blade, 1e-4, "coupled", modes=2)
    assert r.omega[0] == 0.0
    assert r.omega[1] / (1e-4 * RPM_TO_RAD_S) == pytest.approx(1.0, rel=1e-11)
    with pytest.raises(mykl.InputError) as exc:
        mykl.solve(blade, 1e-4, "coupled", modes=2, method="transfer")
    assert exc.value.field == "rpm" and "1 lowest root " in str(exc.value)
    t = mykl.solve(blade, 300.0, "coupled", modes=3, method="transfer").omega
    e = mykl.solve(blade, 300.0, "coupled", modes=3).omega
    assert t[0] == e[0] == 0.0
    np.testing.assert_allclose(t[1:], e[1:], rtol=1e-10)


def test_a_lag_root_below_the_rigid_threshold_is_a_zero_mode_not_an_unresolved_root():
    """A hinge 1e-10 in from the axis: the lag's w^2 = nu^2 Omega^2 (nu^2 = e S / I, about 1.5e-12) is below the
    rigid-mode threshold (1e-10 Omega^2), so both methods report it as a zero mode, at a normal speed as at a slow
    one where the rounding is still far below that threshold; the transfer search refused it as unresolved."""
    blade = mykl.Blade.uniform(100.0, 0.01, 1e6, ei_edge=3e7, segments=20, root="hinged", root_radius=1e-10)
    for rpm in (300.0, 10.0):
        e = mykl.solve(blade, rpm, "coupled", modes=3).omega
        t = mykl.solve(blade, rpm, "coupled", modes=3, method="transfer").omega
        assert e[0] == t[0] == 0.0
        np.testing.assert_allclose(t[1:], e[1:], rtol=1e-10)
        assert t[1] / (rpm * RPM_TO_RAD_S) == pytest.approx(1.0, rel=1e-3)  # the rigid flap, 1/rev (e ~ 0)


@pytest.mark.slow
def test_the_coupled_rounding_bounds_the_transfer_roots_near_zero_on_random_blades():
    """`mykl.options.COUPLED_ROUNDING`: on random hinged, twisted, pitched blades (3 to 120 stations, edgewise
    up to 300 times the flatwise stiffness, which varies 30-fold along the blade), where the eigen path
    certifies the near-rigid pair and the transfer search takes it, the two differ in w^2 by less than
    `coupled_rounding` (about half of it is the most seen)."""
    rng = np.random.default_rng(2026)
    eps = float(np.finfo(float).eps)
    worst, compared = 0.0, 0
    for _ in range(40):
        n = int(rng.choice([3, 8, 20, 60, 120]))
        steps = rng.uniform(0.3, 1.0, n - 1)
        offset = float(rng.choice([0.0, rng.uniform(0.001, 0.3)]))
        radius = offset + np.concatenate([[0.0], np.cumsum(steps) / steps.sum()])
        ei = 10 ** rng.uniform(-1.5, 0.0, n)
        blade = mykl.Blade(radius=radius, mass=rng.uniform(1 / 30, 1, n) / n, ei_flat=ei,
                           ei_edge=ei * 10 ** rng.uniform(0.0, 2.5), root="hinged", units="si",
                           twist=np.linspace(0.0, rng.uniform(-45.0, 45.0), n))
        bend = blade._min_segment_ei / (blade.total_mass * blade.length**3)
        pitch = rng.uniform(-10.0, 20.0)
        for lam in (0.3, 0.03):
            rpm = lam * math.sqrt(bend) / RPM_TO_RAD_S
            try:
                e = mykl.solve(blade, rpm, "coupled", modes=3, pitch=pitch)
                t = mykl.solve(blade, rpm, "coupled", modes=3, pitch=pitch, method="transfer")
            except mykl.InputError as exc:
                assert exc.field == "rpm" and "cannot resolve" in str(exc)
                continue
            if e.search != "eigen":
                continue
            gap = float(np.max(np.abs(t.omega[:2] ** 2 - e.omega[:2] ** 2)))
            worst = max(worst, gap / coupled_rounding(blade))
            compared += 1
    assert compared >= 30
    assert worst <= 1.0, f"transfer w^2 near zero off by {worst * COUPLED_ROUNDING:.2f} eps x the stiffest scale"
    print(f"worst transfer error near zero: {worst:.2f} of coupled_rounding ({compared} pairs; eps {eps:.2g})")
