"""Blade construction, validation messages, files and units."""

import math

import numpy as np
import pytest

import mykl
from mykl.blade import Blade, BladeError, load
from mykl.errors import InputError


def _ok(**kw):
    base = dict(radius=[0.0, 1.0, 2.0], mass=[0.0, 1.0, 1.0], ei_flat=[1.0, 1.0, 1.0])
    base.update(kw)
    return Blade(**base)


@pytest.mark.parametrize("kw, match", [
    (dict(mass=[1.0, 1.0]), r"mass: has 2 values but radius has 3 stations"),
    (dict(ei_edge=[1.0, 1.0, 1.0, 1.0]), r"ei_edge: has 4 values"),
    (dict(radius=[0.0, 2.0, 1.0]), r"radius: station radii are not sorted"),
    (dict(radius=[0.0, 1.0, 1.0]), r"radius: station radii are repeated"),
    (dict(radius=[-1.0, 1.0, 2.0]), r"radius: the innermost station is at -1 < 0"),
    (dict(radius=[0.0]), r"radius: a blade needs at least 2 stations"),
    (dict(mass=[0.0, -1.0, 1.0]), r"mass: station at radius 1 has a negative mass"),
    (dict(mass=[1.0, 0.0, 0.0]), r"mass: every station outboard of the root has zero mass"),
    (dict(ei_flat=[1.0, 0.0, 1.0]), r"ei_flat: the segment inboard of the station at radius 1 has stiffness 0"),
    (dict(ei_edge=[1.0, 1.0, -3.0]), r"ei_edge: the segment inboard of the station at radius 2 has stiffness -3"),
    (dict(mass=[0.0, float("nan"), 1.0]), r"mass: value nan at position 1 is not a finite number"),
    (dict(radius=[0.0, 1.0, float("inf")]), r"radius: value inf at position 2 is not a finite number"),
    (dict(root="pinned"), r"root: unknown root type 'pinned'"),
    (dict(units="cgs"), r"units: unknown unit system 'cgs'"),
    (dict(mass="1,2,3"), r"mass: expected a list of numbers, got the text"),
    (dict(mass=[[1.0, 1.0, 1.0]]), r"mass: expected a flat list of numbers"),
    (dict(mass=["a", 1.0, 1.0]), r"mass: value at position 0: .a. is not a number"),
    (dict(hinge_offset=0.5, root="hinged"), r"hinge_offset: no station at the hinge radius 0.5"),
    (dict(hinge_offset=0.0), r"hinge_offset: given for a hingeless blade"),
    (dict(nominal_rpm=-3.0), r"nominal_rpm: -3.0 is not a rotor speed"),
])
def test_bad_blades_name_the_field(kw, match):
    with pytest.raises(BladeError, match=match):
        _ok(**kw)


def test_blade_error_is_a_value_error():
    assert issubclass(BladeError, ValueError)


@pytest.mark.parametrize("kw, match", [
    (dict(length=0.0), r"length: 0.0 must be a finite number > 0"),
    (dict(length=-1.0), r"length: -1.0 must be"),
    (dict(mass_per_length=0.0), r"mass_per_length"),
    (dict(ei_flat=float("nan")), r"ei_flat"),
    (dict(ei_edge=-1.0), r"ei_edge"),
    (dict(segments=0), r"segments: 0 is not a number of segments"),
    (dict(segments=2.5), r"segments: 2.5"),
    (dict(root_radius=-1.0), r"root_radius"),
    (dict(root="x"), r"root: unknown root type"),
])
def test_bad_uniform_blades(kw, match):
    args = dict(length=1.0, mass_per_length=1.0, ei_flat=1.0)
    args.update(kw)
    with pytest.raises(BladeError, match=match):
        Blade.uniform(**args)


@pytest.mark.parametrize("kw, match", [
    (dict(rpm=-1.0), r"rpm: -1.0 is not a rotor speed"),
    (dict(rpm="fast"), r"rpm: 'fast' is not a rotor speed"),
    (dict(axis="radial"), r"axis: unknown axis 'radial'; use one of .*'torsion'"),
    (dict(convention="matlab"), r"convention: unknown convention 'matlab'"),
    (dict(modes=0), r"modes: 0 is not a number of modes"),
    (dict(modes=2.0), r"modes: 2.0 is not a number of modes"),
    (dict(modes=50), r"modes: the lumped blade has only 20 natural frequencies"),
    (dict(pitch=5.0), r"pitch: collective pitch only affects the coupled and torsion analyses"),
    (dict(omega_range=(60.0, 61.0)), r"omega_range: no natural frequency between 60 and 61 rad/s"),
    (dict(omega_range=(10.0, 5.0)), r"omega_range: .* must be 0 <= low < high"),
    (dict(omega_range=5.0), r"omega_range: 5.0 is not a pair"),
    (dict(omega_range=(1.0, 100.0), modes=3), r"modes: give either modes or omega_range"),
])
def test_bad_solve_arguments(kw, match):
    args = dict(rpm=203.0)
    args.update(kw)
    with pytest.raises(BladeError, match=match):
        mykl.solve(mykl.h3(), **args)


def test_blade_without_nominal_speed_needs_rpm():
    with pytest.raises(BladeError, match="rpm: this blade has no nominal_rpm"):
        mykl.solve(Blade.uniform(1.0, 1.0, 1.0))


def test_extreme_tension_is_a_clear_error():
    b = Blade.uniform(10.0, 1.0, 100.0, segments=10, root="hinged")
    with pytest.raises(BladeError, match=r"rpm: at 30000 RPM a segment is so strongly tensioned"):
        mykl.solve(b, 30000)


def test_station_order_does_not_matter():
    h = mykl.h3()
    flipped = Blade(radius=h.radius[::-1], mass=h.mass[::-1], ei_flat=h.ei_flat[::-1], ei_edge=h.ei_edge[::-1],
                    root="hinged")
    for a in ("radius", "mass", "ei_flat", "ei_edge"):
        np.testing.assert_array_equal(getattr(h, a), getattr(flipped, a))
    assert h.radius[0] == 12.63 and h.radius[-1] == 372.0


def test_bundled_blades_hold_the_thesis_tables():
    h = mykl.h3()
    assert h.n_stations == 21 and h.root == "hinged" and h.nominal_rpm == 203
    assert h.mass.sum() * 32.174 * 12 == pytest.approx(325.60, abs=0.005)  # sum of Table B-1 weights, lb
    assert h.ei_flat[-1] == pytest.approx(0.97e7) and h.ei_edge[1] == pytest.approx(75e7)
    r = mykl.h3r()
    assert r.n_stations == 22 and r.root == "hingeless" and r.radius[0] == 0.0 and r.mass[0] == 0.0
    # the three inboard segments (starting at 37.20, 18.60, 12.63 in) are 5.0 / 26.0 in^4
    np.testing.assert_allclose(r.ei_flat[1:4], 5.0e7)
    np.testing.assert_allclose(r.ei_edge[1:4], 26.0e7)
    np.testing.assert_allclose(r.ei_flat[4:], h.ei_flat[3:])


@pytest.mark.parametrize("suffix", [".toml", ".csv"])
def test_files_round_trip_exactly(tmp_path, suffix):
    b = Blade.uniform(3.0, 0.7, 11.0, 13.0, segments=7, twist=-8.0, root="hinged", root_radius=0.3,
                      units="si", name='odd "name"')
    path = b.save(tmp_path / f"blade{suffix}")
    c = load(path)
    for a in ("radius", "mass", "ei_flat", "ei_edge", "twist"):
        np.testing.assert_array_equal(getattr(b, a), getattr(c, a))
    assert (c.root, c.units, c.name) == (b.root, b.units, b.name)


def test_bundled_blade_saved_and_reloaded_gives_same_frequencies(tmp_path):
    h = mykl.h3()
    c = load(h.save(tmp_path / "h3.csv"))
    np.testing.assert_array_equal(mykl.solve(h).omega, mykl.solve(c).omega)


@pytest.mark.parametrize("text, suffix, match", [
    ("[blade]\nroot='hinged'\n", ".toml", r"no \[stations\] table"),
    ("[stations]\nradius=[0,1]\nmass=[0,1]\nweight=[0,1]\nei_flat=[1,1]\n", ".toml",
     r"exactly one of 'mass' or 'weight'"),
    ("[stations]\nradius=[0,1]\nmass=[0,1]\ni_flat=[1,1]\n", ".toml", r"'i_flat' \(area moments\) need 'modulus'"),
    ("[stations]\nradius=[0,1]\nmass=[0,1]\nei_flat=[1,1]\ncolour=[1,2]\n", ".toml", r"unknown key 'colour'"),
    ("[stations]\nradius=[0,1]\nmass=[0,1]\n", ".toml", r"stations need 'ei_flat'"),
    ("[stations\nradius=", ".toml", r"not valid TOML"),
    ("[blade]\nunits='furlong'\n[stations]\nradius=[0,1]\nmass=[0,1]\nei_flat=[1,1]\n", ".toml",
     r"unknown unit system"),
    ("[stations]\nradius=\"__import__('os').system('echo pwned')\"\nmass=[0,1]\nei_flat=[1,1]\n", ".toml",
     r"radius: expected a list of numbers, got the text"),
    ("radius,mass,ei_flat\n0,0,1\n1,x,1\n", ".csv", r"mass: station row 2: 'x' is not a number"),
    ("radius,mass,ei_flat\n0,0,1\n1,1\n", ".csv", r"station row 2 has 2 values, the header has 3 columns"),
    ("# root = hinged\nradius,mass,ei_flat\n0,0,1\n", ".csv", r"header line that is not valid"),
])
def test_bad_files_give_clear_errors(tmp_path, text, suffix, match):
    path = tmp_path / f"b{suffix}"
    path.write_text(text)
    with pytest.raises(BladeError, match=match):
        load(path)


def test_missing_file_and_unknown_format(tmp_path):
    with pytest.raises(BladeError, match="path: no blade file"):
        load(tmp_path / "nope.toml")
    (tmp_path / "b.txt").write_text("x")
    with pytest.raises(BladeError, match="cannot tell the format"):
        load(tmp_path / "b.txt")
    with pytest.raises(BladeError, match="cannot tell the format"):
        mykl.h3().save(tmp_path / "b.xlsx")


def test_weights_and_units():
    b = Blade.from_weights([0, 10], [0, 386.088], [1, 1], modulus=2.0, root="hinged")
    assert b.mass[1] == pytest.approx(1.0) and b.ei_flat[1] == 2.0
    si = b.to_units("si")
    assert si.radius[1] == pytest.approx(0.254) and si.mass[1] == pytest.approx(175.126835, rel=1e-8)
    back = si.to_units("ips")
    np.testing.assert_allclose(back.ei_flat, b.ei_flat, rtol=1e-14)
    with pytest.raises(BladeError, match="modulus"):
        Blade.from_weights([0, 10], [0, 1], [1, 1], modulus=0.0)


def test_a_file_of_weights_must_say_its_units(tmp_path):
    """Only the weight-to-mass conversion turns on the unit system: read as ips, an SI file of weights
    would give masses 386.09 / 9.80665 = 39.4 times too small and frequencies at rest sqrt(39.4) = 6.3
    times too high. Such a file is refused; with its units it reads as the SI blade it describes."""
    si = Blade.uniform(5.0, 10.0, 1e5, segments=8, units="si")
    columns = zip(si.radius.tolist(), (si.mass * 9.80665).tolist(), si.ei_flat.tolist())
    rows = "".join(f"{r!r},{w!r},{e!r}\n" for r, w, e in columns)
    bare = tmp_path / "weights.csv"
    bare.write_text("radius,weight,ei_flat\n" + rows, encoding="utf-8")
    with pytest.raises(InputError, match="units = ") as err:
        mykl.load(bare)
    assert err.value.field == "units"
    stated = tmp_path / "weights_si.csv"
    stated.write_text('# units = "si"\nradius,weight,ei_flat\n' + rows, encoding="utf-8")
    got = mykl.load(stated)
    assert got.units == "si"
    np.testing.assert_allclose(got.mass, si.mass, rtol=1e-15)
    ips = tmp_path / "weights_ips.csv"
    ips.write_text('# units = "ips"\nradius,weight,ei_flat\n' + rows, encoding="utf-8")
    ratio = mykl.solve(mykl.load(ips), 0.0, modes=2).omega / mykl.solve(got, 0.0, modes=2).omega
    np.testing.assert_allclose(ratio, math.sqrt(32.174 * 12 / 9.80665), rtol=1e-12)  # the misreading refused above


def test_replace_validates_and_keeps_original():
    h = mykl.h3()
    with pytest.raises(BladeError, match="mass: has 3 values"):
        h.replace(mass=[1.0, 2.0, 3.0])
    assert h.mass.size == 21
    with pytest.raises(BladeError, match="name: no bundled blade"):
        mykl.blade.bundled("h5")


def test_messages_show_numpy_values_as_plain_numbers():
    with pytest.raises(BladeError, match=r"^rpm: -1.0 is not a rotor speed"):
        mykl.solve(mykl.h3(), np.float64(-1.0))
    with pytest.raises(BladeError, match=r"^modes: 0 is not a number of modes"):
        mykl.solve(mykl.h3(), 203, modes=np.int64(0))
    with pytest.raises(BladeError, match=r"only 1 natural frequency \(1 moving station mass\)"):
        mykl.solve(Blade([0.1, 1.0], [0.0, 1.0], [1.0, 1.0], root="hinged"), 100, modes=2)
