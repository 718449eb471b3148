"""Counts with a model's own least value (`mykl.checks.check_count` with ``low``): one rule for every count."""

import pytest

import mykl
from mykl.checks import LIMITS
from mykl.coleman import Coleman
from mykl.errors import InputError
from mykl.hub import _check_blades
from mykl.resample import resample


@pytest.mark.parametrize("call, field, least", [
    (lambda v: Coleman(blades=v, lag_inertia=1.0, lag_moment=1.0, blade_mass=1.0, lag_damper=0.0,
                       hub_mass=(1.0, 1.0), hub_stiffness=(1.0, 1.0)), "blades", 3),
    (lambda v: _check_blades(v), "blades", 2),
    (lambda v: resample(mykl.Blade.uniform(1.0, 1.0, 1.0, segments=4, units="si"), v), "segments", 2),
])
def test_a_model_s_own_least_count_is_the_count_rule_with_a_higher_bound(call, field, least):
    """Coleman's three blades, the hub's two, a resampled blade's two segments: the same refusals (one too
    few, a float, a boolean, text, one past the table's upper limit) as every other count."""
    call(least)
    for bad in (least - 1, float(least), True, str(least), LIMITS[field].high + 1):
        with pytest.raises(InputError) as exc:
            call(bad)
        assert exc.value.field == field
        if bad == least - 1:
            assert f"from {least} to" in str(exc.value)


def test_lag_samples_is_a_count_of_speeds_from_four():
    rpm = [0.0, 100.0, 200.0]
    for bad in (3, 4.0, True, LIMITS["speeds"].high + 1):
        with pytest.raises(InputError) as exc:
            mykl.coleman.ground_resonance(mykl.h3(), rpm, 5, 60.0, 1e3, lag_samples=bad)
        assert exc.value.field == "lag_samples"
