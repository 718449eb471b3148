"""Frequency placement: the constraint is met, and no single-station tuning mass does it with less.

The independent check: for a few candidate stations, the mass that alone moves the mode exactly
to the band edge is found by a scalar root find on mykl.solve (brentq); the optimiser's total
must not exceed the smallest of them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import mykl

MARGIN = 0.10


def _alone(blade, station, edge_rpm_multiple):
    def f(dm):
        m = np.array(blade.mass)
        m[station] += dm
        return mykl.solve(blade.replace(mass=m), 203.0, "flatwise", modes=4).per_rev[2] - edge_rpm_multiple

    if f(0.0) * f(blade.total_mass) > 0:
        return np.inf  # no mass up to the blade's own reaches the edge from this station
    return brentq(f, 0.0, blade.total_mass, xtol=1e-12)


@pytest.mark.slow
def test_h3_mode_near_5_per_rev_is_moved_to_a_10_percent_margin_with_the_least_mass():
    blade = mykl.h3()
    p = mykl.place(blade, 203.0, [mykl.Target(mode=3, per_rev=5, margin=MARGIN)])
    assert abs(p.per_rev_before[2] - 5) < 5 * MARGIN  # it started inside the band (4.75/rev)
    assert p.per_rev_after[2] <= 5 * (1 - MARGIN) + 1e-8
    assert p.total_added_mass > 0 and np.all(p.added_mass >= 0)
    assert np.allclose(p.tuned.mass - blade.mass, p.added_mass)
    singles = [_alone(blade, i, 5 * (1 - MARGIN)) for i in (4, 5, 6, 12, 16)]
    assert np.isfinite(min(singles))
    assert p.total_added_mass <= min(singles) * (1 + 1e-6), (p.total_added_mass, singles)
    assert "added mass" in repr(p)


def test_a_mode_can_be_placed_on_a_target_frequency():
    blade = mykl.h3()
    w1 = mykl.solve(blade, 203.0, "flatwise", modes=2).omega
    p = mykl.place(blade, 203.0, [mykl.Target(mode=2, omega=0.98 * w1[1])], stations=[12, 16, 20])
    assert p.omega_after[1] == pytest.approx(0.98 * w1[1], rel=1e-7)
    assert set(np.flatnonzero(p.added_mass)) <= {12, 16, 20}


def test_bad_targets_and_stations_name_the_field():
    for bad, field in (([mykl.Target(mode=0, per_rev=5)], "targets"), ([{"mode": 2}], "targets"),
                       ([mykl.Target(mode=1, per_rev=2, omega=3.0)], "targets")):
        with pytest.raises(mykl.InputError) as exc:
            mykl.place(mykl.h3(), 203.0, bad)
        assert exc.value.field == field
    with pytest.raises(mykl.InputError) as exc:
        mykl.place(mykl.h3(), 203.0, [mykl.Target(mode=1, per_rev=1)], stations=[0])
    assert exc.value.field == "stations"


def test_a_one_mass_blade_is_placed_on_its_only_mode_as_the_single_dof_formula_says():
    """A rigid lagging mass m at r = 2 on a hinge at e = 1 with a lag spring K: w^2 = K / (m (r - e)^2) + Omega^2
    e / (r - e), so w = 0.99 w_0 needs m = K / ((0.99 w_0)^2 - Omega^2). place follows the targets' mode and the one
    above it where there is one; this blade has one mode (it was refused naming modes, which the user never gave),
    and a target beyond it is refused naming targets."""
    blade = mykl.Blade(radius=[1.0, 2.0], mass=[0.0, 1.0], ei_flat=[1.0, 1e9], root="hinged", lag_spring=10.0)
    om = 100 * math.pi / 30
    w0 = math.sqrt(10.0 + om**2)
    p = mykl.place(blade, 100, [mykl.Target(1, omega=0.99 * w0)], axis="edgewise")
    assert p.omega_before[0] == pytest.approx(w0, rel=1e-7)
    assert p.omega_after[0] == pytest.approx(0.99 * w0, rel=1e-7)
    assert p.added_mass[1] == pytest.approx(10.0 / ((0.99 * w0) ** 2 - om**2) - 1.0, rel=1e-6)
    with pytest.raises(mykl.InputError) as exc:
        mykl.place(blade, 100, [mykl.Target(2, omega=5.0)], axis="edgewise")
    assert exc.value.field == "targets"
