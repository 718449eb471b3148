"""BModes decks: reading and lumping, writing and reading back, bad decks named by file, line and field."""

import math
from pathlib import Path

import numpy as np
import pytest

import mykl
from mykl.blade import Blade

DATA = Path(__file__).parent / "data" / "bmodes"
UNIFORM = DATA / "uniform_blade.bmi"
ROTATING = DATA / "rotating_blade.bmi"
BETA = np.array([1.8751040687, 4.6940911330, 7.8547574382])  # cos(bL) cosh(bL) = -1


def test_uniform_deck_lumps_its_properties():
    b = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    L = 31.623
    assert b.units == "si" and b.root == "hingeless" and b.n_stations == 21 and b.nominal_rpm == 0.0
    assert b.radius[0] == 0.0 and b.radius[-1] == pytest.approx(L, rel=1e-15)
    assert b.total_mass == pytest.approx(100.0 * L, rel=1e-14)
    assert np.sum(b.flap_inertia) == pytest.approx(1e-3 * L, rel=1e-14)
    assert np.allclose(b.ei_flat, 1e8) and np.allclose(b.ei_edge, 1e9) and np.allclose(b.gj, 1e5)
    assert b.cg_offset is None
    # halves at the ends, as Blade.uniform lumps
    assert b.mass[0] == pytest.approx(b.mass[1] / 2, rel=1e-14)


@pytest.mark.slow
def test_uniform_deck_converges_to_the_cantilever_closed_form():
    # EI / (rho A L^4) = 1 (to 5 digits): the flap frequencies are (beta L)^2 rad/s
    L = 31.623
    exact = BETA**2 * math.sqrt(1e8 / (100.0 * L**4))
    err = []
    for n in (40, 80, 160):
        res = mykl.solve(Blade.from_bmodes(UNIFORM, segments=n, rigid_axial=True), axis="coupled", modes=8)
        flap = res.omega[np.array(res.character) == "flap"][:3]
        err.append(flap / exact - 1)
    err = np.array(err)
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 2) < 0.03), order
    # the remainder after one Richardson step: the deck's rotary flap inertia (1e-3 kg m) and rounding
    assert np.all(np.abs((4 * err[-1] - err[-2]) / 3) < 1e-6)


def test_rotating_deck_reads_its_speed():
    b = Blade.from_bmodes(ROTATING, rigid_axial=True)
    assert b.nominal_rpm == pytest.approx(57.295780, rel=1e-12)
    assert mykl.solve(b, axis="coupled", modes=2).rpm == b.nominal_rpm


def _torsion_blade():
    r = np.linspace(1.5, 11.5, 13)
    taper = 1.3 - 0.05 * (r - 1.5)
    return Blade(radius=r, mass=20.0 * taper * np.r_[0.5, np.ones(11), 0.5], ei_flat=2e5 * taper**3,
                 ei_edge=1.6e6 * taper**3, gj=3e4 * taper**3, flap_inertia=0.01 * taper,
                 lag_inertia=0.4 * taper, cg_offset=0.05 * taper, twist=np.linspace(12.0, -2.0, 13), units="si",
                 nominal_rpm=45.0, name="tapered")


def test_written_deck_reads_back(tmp_path):
    b = _torsion_blade()
    path = b.to_bmodes(tmp_path / "tapered.bmi")
    assert (tmp_path / "tapered_sec_props.dat").is_file()
    back = Blade.from_bmodes(path, rigid_axial=True)
    for key in ("radius", "mass", "flap_inertia", "lag_inertia", "cg_offset", "twist"):
        np.testing.assert_allclose(getattr(back, key), getattr(b, key), rtol=1e-13, atol=1e-15, err_msg=key)
    for key in ("ei_flat", "ei_edge", "gj"):  # segment values; the root station's is not a deck quantity
        np.testing.assert_allclose(getattr(back, key)[1:], getattr(b, key)[1:], rtol=1e-13, err_msg=key)
    assert back.nominal_rpm == 45.0
    np.testing.assert_allclose(mykl.solve(back, axis="coupled", modes=6).omega,
                               mykl.solve(b, axis="coupled", modes=6).omega, rtol=1e-12)
    with pytest.raises(mykl.InputError) as err:
        b.replace(root="hinged").to_bmodes(tmp_path / "h.bmi")
    assert err.value.field == "root"


@pytest.mark.parametrize("name, stem", [("100 rot_rpm", "deck"), ("tapered\n0.5 radius\n3 n_secs", "deck"),
                                        ("tapered", "blade's deck")])
def test_a_written_deck_reads_back_whatever_the_names(tmp_path, name, stem):
    """The blade's name (a line of the deck's title) is not read as a field, and a file name with a quote is
    quoted so that the deck finds its section file: the deck reads back as the blade."""
    b = _torsion_blade().replace(name=name)
    back = Blade.from_bmodes(b.to_bmodes(tmp_path / f"{stem}.bmi"), rigid_axial=True)
    assert back.nominal_rpm == b.nominal_rpm and back.n_stations == b.n_stations
    np.testing.assert_allclose(back.radius, b.radius, rtol=1e-13)
    np.testing.assert_allclose(mykl.solve(back, axis="coupled", modes=4).omega,
                               mykl.solve(b, axis="coupled", modes=4).omega, rtol=1e-12)
    with pytest.raises(mykl.InputError) as err:
        b.to_bmodes(tmp_path / "both'\".bmi")
    assert err.value.field == "path" and not list(tmp_path.glob("both*"))


def test_tip_mass_joins_the_tip_station(tmp_path):
    text = UNIFORM.read_text()
    for key, value in (("tip_mass", "50.0"), ("cm_loc", "0.2"), ("ixx_tip", "3.0"), ("iyy_tip", "1.0"),
                       ("izz_tip", "4.0")):
        text = text.replace(f"0.        {key}", f"{value}        {key}", 1)
    (tmp_path / "uniform_blade_sec_props.dat").write_text((DATA / "uniform_blade_sec_props.dat").read_text())
    (tmp_path / "tip.bmi").write_text(text)
    b = Blade.from_bmodes(tmp_path / "tip.bmi", rigid_axial=True)
    plain = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    assert b.mass[-1] == pytest.approx(plain.mass[-1] + 50.0)
    assert b.lag_inertia[-1] == pytest.approx(plain.lag_inertia[-1] + 3.0 + 50.0 * 0.2**2)
    assert b.cg_offset[-1] == pytest.approx(50.0 * 0.2 / b.mass[-1])


def _deck(tmp_path, main_edit=None, sec_edit=None):
    main = UNIFORM.read_text()
    sec = (DATA / "uniform_blade_sec_props.dat").read_text()
    if main_edit:
        main = main_edit(main)
    if sec_edit:
        sec = sec_edit(sec)
    (tmp_path / "uniform_blade_sec_props.dat").write_text(sec)
    path = tmp_path / "deck.bmi"
    path.write_text(main)
    return path


def _row(sec, i, col, value):
    lines = sec.splitlines()
    rows = [k for k, x in enumerate(lines) if x.strip() and x.split()[0][0].isdigit() and len(x.split()) == 13]
    cells = lines[rows[i]].split()
    cells[col] = value
    lines[rows[i]] = "  ".join(cells)
    return "\n".join(lines) + "\n"


def _three_rows(sec):
    lines = sec.splitlines()
    last = lines[-1]
    mid = last.split()
    mid[0] = "0.5"
    lines.insert(len(lines) - 1, "  ".join(mid))
    return "\n".join(lines).replace("2         n_secs", "3         n_secs") + "\n"


@pytest.mark.parametrize("main_edit, sec_edit, field, line", [
    (lambda t: t.replace("1         beam_type", "2         beam_type"), None, "beam_type", 6),
    (lambda t: t.replace("0.        precone", "2.5        precone"), None, "precone", 11),
    (lambda t: t.replace("1         hub_conn", "4         hub_conn"), None, "hub_conn", 13),
    (lambda t: t.replace("0.0       rot_rpm", "fast       rot_rpm"), None, "rot_rpm", 7),
    (lambda t: t.replace("0.        izz_tip", "5.        izz_tip"), None, "izz_tip", 24),
    (None, lambda s: _row(_three_rows(s), 1, 0, "1.5"), "sec_loc", None),
    (None, lambda s: _row(s, 1, 6, "-1.0e8"), "flp_stff", 7),
    (None, lambda s: _row(s, 0, 8, "0.0"), "tor_stff", 6),
    (None, lambda s: _row(_row(s, 0, 8, "-1.0e5"), 1, 8, "-1.0e5"), "tor_stff", 6),  # not "rigid in torsion"
    (None, lambda s: _row(_row(s, 0, 10, "1e3"), 1, 10, "1e3"), "cg_offset", None),  # beyond the blade's length
    (None, lambda s: _row(_row(s, 0, 8, "1e300"), 1, 8, "1e300"), "gj", None),
    (None, lambda s: _row(s, 1, 11, "0.01"), "sc_offst", 7),
    (None, lambda s: _row(s, 0, 12, "0.01"), "tc_offst", 6),
    (None, lambda s: _row(s, 0, 2, "3.0"), "tw_iner", 6),
    (None, lambda s: s.replace("2         n_secs", "3         n_secs"), "n_secs", 7),
    (None, lambda s: s.replace("2         n_secs", "2.5       n_secs"), "n_secs", 2),
    (lambda t: t.replace("20        nselt", "20.5      nselt"), None, "nselt", 46),
    (None, lambda s: _row(s, 1, 3, "heavy"), "mass_den", 7),
    (None, lambda s: _row(s, 0, 7, "1.0e9x"), "edge_stff", 6),
    (lambda t: t.replace("1.0       flp_stff_mult", "1e300     flp_stff_mult"), None, "ei_flat", None),
    (lambda t: t.replace("1.0       sec_mass_mult", "-1.0      sec_mass_mult"), None, "sec_mass_mult", 34),
    (lambda t: t.replace("0.        tip_mass", "5.0       tip_mass").replace("0.        cm_loc", "40.0      cm_loc"),
     None, "cm_loc", 20),  # a tip mass 40 m ahead of the elastic axis of a 31.6 m blade
    (lambda t: t.replace("0.        tip_mass", "1e13      tip_mass"), None, "tip_mass", 19),
])
def test_bad_decks_name_file_line_and_field(tmp_path, main_edit, sec_edit, field, line):
    path = _deck(tmp_path, main_edit, sec_edit)
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(path, rigid_axial=True)
    assert err.value.field == field
    text = str(err.value)
    assert text.startswith(field) and (".bmi" in text or ".dat" in text)
    if line is not None:
        assert f"line {line}:" in text, text


def test_fortran_notation_reads_as_the_plain_deck(tmp_path):
    """BModes is Fortran: double-precision exponents (1.0D+08, 1.0d8), Windows line endings, tabs and blank
    lines read as the plain deck does, field by field."""
    import re

    def fortran(text):
        text = re.sub(r"(\d)[eE]([+-]?\d)", r"\1D\2", text)
        return re.sub(r"(?m)^0\.00 0\.05", "0.0d0\t0.5d-1", text).replace("\n", "\r\n\n")

    plain = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    path = _deck(tmp_path, fortran, fortran)
    assert "D" in (tmp_path / "uniform_blade_sec_props.dat").read_text()
    edited = Blade.from_bmodes(path, rigid_axial=True)
    for key in ("radius", "mass", "ei_flat", "ei_edge", "gj", "flap_inertia", "lag_inertia", "twist"):
        assert np.array_equal(getattr(edited, key), getattr(plain, key)), key


def test_a_byte_order_mark_and_notes_after_a_row_read_as_the_plain_deck(tmp_path):
    """A UTF-8 byte-order mark (Windows editors) before a value on the first line, and a note after a section
    row's 13 values (ignored by BModes' list-directed read and by pybmodes), read as the plain deck."""
    def sec(text):
        text = text[text.index("2         n_secs"):]  # the n_secs line first, so the mark sits before a value
        lines = text.splitlines()
        lines[-1] += "   ! tip section"
        return "\n".join(lines) + "\n"

    plain = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    path = _deck(tmp_path, lambda t: t[t.index("1         beam_type"):], sec)
    for name in (path, tmp_path / "uniform_blade_sec_props.dat"):
        name.write_bytes(b"\xef\xbb\xbf" + name.read_bytes())
    edited = Blade.from_bmodes(path, rigid_axial=True)
    for key in ("radius", "mass", "ei_flat", "ei_edge", "gj", "flap_inertia", "lag_inertia", "twist"):
        assert np.array_equal(getattr(edited, key), getattr(plain, key)), key


@pytest.mark.parametrize("title", ["61.5 radius of the blade", "Rotor radius 31.6 m", "57.3 rot_rpm"])
def test_a_title_is_not_read_as_a_field(tmp_path, title):
    """BModes reads a main file's second line as its title: a title whose second word is a field's label is
    text, not that field (61.5 radius was read as the tip radius, doubling the blade)."""
    plain = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    path = _deck(tmp_path, lambda t: "\n".join([t.splitlines()[0], title, *t.splitlines()[2:]]) + "\n")
    edited = Blade.from_bmodes(path, rigid_axial=True)
    assert edited.nominal_rpm == plain.nominal_rpm
    for key in ("radius", "mass", "ei_flat", "gj"):
        assert np.array_equal(getattr(edited, key), getattr(plain, key)), key


@pytest.mark.parametrize("quote", ["'", ""])
def test_a_windows_section_file_path_reads_as_the_plain_deck(tmp_path, quote):
    """A deck written on Windows names its section file with backslashes (``'sub\\blade.dat'``, quoted or not):
    read as a path, as pybmodes reads it, not as escapes."""
    plain = Blade.from_bmodes(UNIFORM, rigid_axial=True)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "blade.dat").write_text((DATA / "uniform_blade_sec_props.dat").read_text())
    text = UNIFORM.read_text().replace("'uniform_blade_sec_props.dat'", f"{quote}sub\\blade.dat{quote}")
    assert "sub\\blade.dat" in text
    (tmp_path / "deck.bmi").write_text(text)
    edited = Blade.from_bmodes(tmp_path / "deck.bmi", rigid_axial=True)
    for key in ("radius", "mass", "ei_flat", "gj"):
        assert np.array_equal(getattr(edited, key), getattr(plain, key)), key


def test_a_refused_deck_prints_nothing(tmp_path, capsys):
    from mykl.cli import main

    path = _deck(tmp_path, None, lambda s: _row(s, 1, 3, "heavy"))
    assert main(["analyze", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "mass_den" in err and "Traceback" not in err


def test_axial_stiffness_is_refused_unless_read_as_rigid(tmp_path):
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(UNIFORM)
    assert err.value.field == "axial_stff" and "rigid_axial=True" in str(err.value)


def test_missing_files(tmp_path):
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(tmp_path / "none.bmi")
    assert err.value.field == "path"
    (tmp_path / "deck.bmi").write_text(UNIFORM.read_text())
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(tmp_path / "deck.bmi")
    assert err.value.field == "sec_props_file" and "line 31" in str(err.value)
    (tmp_path / "deck.bmi").write_text("not a deck\n")
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(tmp_path / "deck.bmi")
    assert err.value.field == "beam_type"
    with pytest.raises(mykl.InputError) as err:
        Blade.from_bmodes(UNIFORM, segments=0, rigid_axial=True)
    assert err.value.field == "segments"


def test_cli_analyses_a_deck(capsys):
    from mykl.cli import main

    assert main(["analyze", str(UNIFORM), "--axis", "coupled", "--modes", "8"]) == 0
    out = capsys.readouterr().out
    assert "axial stiffness not modelled" in out and out.count(" flap ") >= 4 and " lag " in out
    assert main(["analyze", str(UNIFORM), "--axis", "torsion", "--modes", "2"]) == 0
    first = float(capsys.readouterr().out.splitlines()[-2].split()[1])
    L, gj, ip = 31.623, 1e5, 2e-3
    assert first == pytest.approx(math.pi / (2 * L) * math.sqrt(gj / ip), rel=2e-3)  # 20 segments, 2nd order


def test_cli_fans_a_deck(capsys, tmp_path):
    """`mykl fan` reads a BModes deck as `mykl analyze` does (axially rigid, said so), up to 1.2 times the deck's
    rotor speed, and prints and writes the curves of `mykl.fan` on that blade."""
    from mykl.cli import main

    deck = DATA / "rotating_blade.bmi"
    blade = Blade.from_bmodes(deck, rigid_axial=True)
    out_csv = tmp_path / "fan.csv"
    assert main(["fan", str(deck), "--axis", "flatwise", "--modes", "2", "--speeds", "4", "--no-progress",
                 "--csv", str(out_csv)]) == 0
    out = capsys.readouterr().out
    assert "axial stiffness not modelled" in out
    expected = mykl.fan(blade, np.linspace(0.0, 1.2 * blade.nominal_rpm, 4), axis="flatwise", modes=2,
                        progress=False)
    assert out_csv.read_text(encoding="utf-8") == expected.to_csv()


def test_the_v103_layout_reads_as_the_current_one(tmp_path):
    """NREL's CertTest deck Test01 as distributed in the BModes v1.03 layout (the rotor speed labelled ``romg``
    and ``romg_mult``, no ``cm_axial`` line) and its values in the current layout are the same blade, field by
    field (the shear-centre offsets, which mykl refuses, zeroed in both)."""
    import dataclasses
    import shutil

    from test_bmodes_twisted import edited_deck

    source = tmp_path / "as_distributed"
    source.mkdir()
    shutil.copy(DATA / "certtest_v103_nonunif_blade.bmi", source)
    shutil.copy(DATA / "certtest_blade_sec_props.dat", source / "blade_sec_props.dat")
    old = Blade.from_bmodes(edited_deck(source / "certtest_v103_nonunif_blade.bmi", tmp_path / "old",
                                        columns={"sc_offst": 0.0}), rigid_axial=True)
    new = Blade.from_bmodes(edited_deck(DATA / "certtest_nonunif_blade.bmi", tmp_path / "new",
                                        columns={"sc_offst": 0.0}), rigid_axial=True)
    assert old.nominal_rpm == 120.0  # 60 RPM x 2
    for f in dataclasses.fields(Blade):
        a, b = getattr(old, f.name), getattr(new, f.name)
        if f.name in ("name", "source"):
            continue
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name
