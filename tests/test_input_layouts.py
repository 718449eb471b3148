"""Array layouts: the same numbers in any NumPy layout give the same answer, and nothing the caller holds is
changed or kept.

Each case compares with the answer for the same values given as a float64 list (bit for bit: converting a
float32 or big-endian array to float64 is exact), and checks that the caller's arrays keep their values,
dtype and flags, and that mutating them afterwards does not change a blade or a result.
"""

from __future__ import annotations

import numpy as np
import pytest

import mykl
from mykl import Blade

RADIUS = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
MASS = [0.0, 1.0, 2.0, 1.0, 2.0, 3.0]
EI = [0.0, 1e4, 2e4, 1e4, 3e4, 1e4]


def _layouts(values):
    a = np.asarray(values, dtype=float)
    readonly = a.copy()
    readonly.setflags(write=False)
    return {
        "float32": a.astype(np.float32),
        "big-endian": a.astype(">f8"),
        "strided view": np.repeat(a, 2)[::2],
        "Fortran column": np.asfortranarray(np.c_[a, a])[:, 0],
        "read-only": readonly,
        "NumPy scalars": [np.float64(x) for x in a],
        "integers": a.astype(np.int64),
        "tuple": tuple(a.tolist()),
    }


def _same_blade(a: Blade, b: Blade) -> None:
    for key in ("radius", "mass", "ei_flat", "ei_edge", "twist"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
        assert getattr(a, key).dtype == np.float64 and not getattr(a, key).flags.writeable


@pytest.mark.parametrize("field", ["radius", "mass", "ei_flat"])
@pytest.mark.parametrize("layout", list(_layouts(MASS)))
def test_station_arrays_in_any_layout(field, layout):
    base = {"radius": RADIUS, "mass": MASS, "ei_flat": EI}
    given = _layouts(base[field])[layout]
    kept = np.array(given, copy=True)
    flags = given.flags.writeable if isinstance(given, np.ndarray) else None
    blade = Blade(**{**base, field: given}, root="hinged", units="si")
    reference = Blade(**{**base, field: [float(x) for x in np.asarray(given, dtype=float)]}, root="hinged", units="si")
    _same_blade(blade, reference)
    assert np.array_equal(np.asarray(given), kept) and np.asarray(given).dtype == kept.dtype
    if isinstance(given, np.ndarray):
        assert given.flags.writeable == flags, "the caller's array must stay as writeable as it was"
        if given.flags.writeable:
            given[...] = 7
            _same_blade(blade, reference)


def test_scalar_fields_are_stored_as_floats_not_the_callers_arrays():
    rpm, hinge = np.array(300.0), np.array([1.0])[0:1].reshape(())
    blade = Blade(RADIUS, MASS, EI, root="hinged", units="si", nominal_rpm=rpm, hinge_offset=hinge)
    assert type(blade.nominal_rpm) is float and type(blade.hinge_offset) is float
    rpm[...] = 5.0
    hinge[...] = 2.0
    assert blade.nominal_rpm == 300.0 and blade.hinge_offset == 1.0


@pytest.mark.parametrize("rpm", [np.float32(300.0), np.array(300.0, dtype=">f8"), np.int64(300), np.longdouble(300.0)])
def test_rotor_speed_as_numpy_scalar(rpm):
    blade = Blade(RADIUS, MASS, EI, root="hinged", units="si")
    assert np.array_equal(mykl.solve(blade, rpm, modes=3).omega, mykl.solve(blade, 300.0, modes=3).omega)


def test_fan_speeds_in_any_layout_and_untouched():
    blade = Blade(RADIUS, MASS, EI, root="hinged", units="si")
    speeds = [0.0, 100.0, 200.0, 300.0]
    reference = mykl.fan(blade, speeds, axis="flatwise", modes=2, progress=False).omega
    for layout, given in _layouts(speeds).items():
        kept = np.array(given, copy=True)
        fan = mykl.fan(blade, given, axis="flatwise", modes=2, progress=False)
        assert np.array_equal(fan.omega, reference), layout
        assert np.array_equal(np.asarray(given), kept), layout
        if isinstance(given, np.ndarray) and given.flags.writeable:
            given[...] = 7
            assert np.array_equal(fan.omega, reference), layout
