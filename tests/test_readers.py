"""Inputs read as their tools read them: BModes decks by position (blades and towers, both
support dialects), ElastoDyn files by label and column name (every layout in use), the
kind of file recognised before parsing, and no layout silently misread."""

from __future__ import annotations

import logging
import shutil
from pathlib import Path

import numpy as np
import pytest

from rotbeam import InputError
from rotbeam.blade import load_blade
from rotbeam.blade.bmodes import read_bmodes

DATA = Path(__file__).parent / "data" / "bmodes"
pybmodes = pytest.importorskip("pybmodes")
EXAMPLES = Path(pybmodes.__file__).parent / "_examples"
DECKS = EXAMPLES / "reference_decks"
TURBINES = EXAMPLES / "sample_inputs" / "reference_turbines"


def _copy(tmp_path: Path, *names: str) -> Path:
    for name in names:
        shutil.copy(DATA / name, tmp_path / name)
    return tmp_path / names[0]


def _replace_line(path: Path, label: str, new: str) -> int:
    """Replace the line whose second item is ``label``; returns its 1-based number."""
    lines = path.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == label.rstrip(":"):
            lines[i] = new
            path.write_text("\n".join(lines) + "\n", encoding="utf-8")
            return i + 1
    raise AssertionError(label)


# --- BModes: by position ---------------------------------------------------------------


def test_certification_blade_values_by_position():
    b = load_blade(DATA / "Test01_nonunif_blade.bmi", warn=False)
    rows = np.loadtxt(DATA / "blade_sec_props.dat", skiprows=5, max_rows=21)
    assert (b.kind, b.root, b.length, b.hub_radius, b.rotor_speed) == (
        "blade",
        "clamped",
        35.0 - 1.75,
        1.75,
        60.0,
    )
    for k, name in enumerate(
        (
            "span twist inertia_twist mass_per_length flap_inertia edge_inertia flap_stiffness "
            "edge_stiffness torsion_stiffness axial_stiffness mass_centre_offset "
            "shear_centre_offset tension_centre_offset"
        ).split()
    ):
        np.testing.assert_array_equal(getattr(b, name), rows[:, k], err_msg=name)
    assert [a.name for a in b.adjustments if a.applied][:2] == ["sec_mass_mult", "flp_iner_mult"]


def test_romg_deck_is_read_and_its_labels_are_synonyms(caplog):
    """NREL's own Test02 names the rotor speed 'romg': BModes reads by position, so do we."""
    with caplog.at_level(logging.WARNING, logger="rotbeam"):
        b = load_blade(DATA / "Test02_blade_with_tip_mass.bmi", warn=False)
    assert b.rotor_speed == 60.0 and b.tip_mass == 40.0
    assert (b.tip_offset, b.tip_axial_offset) == (0.05, 0.0)
    assert (b.tip_edge_inertia, b.tip_flap_inertia, b.tip_torsion_inertia) == (10.0, 1.75, 2.5)
    assert "labelled" not in caplog.text


def test_a_shifted_label_warns_and_the_value_is_read_by_position(tmp_path, caplog):
    deck = _copy(tmp_path, "Test01_nonunif_blade.bmi", "blade_sec_props.dat")
    line = _replace_line(deck, "rot_rpm:", "45.0      radius:  a label at the wrong line")
    with caplog.at_level(logging.WARNING, logger="rotbeam"):
        b = load_blade(deck, warn=False)
    assert b.rotor_speed == 45.0  # the position decides, as in BModes
    assert f"line {line}: read as rot_rpm" in caplog.text and "'radius'" in caplog.text


def test_section_columns_are_positional_and_a_reordered_header_warns(tmp_path, caplog):
    deck = _copy(tmp_path, "Test01_nonunif_blade.bmi", "blade_sec_props.dat")
    props = tmp_path / "blade_sec_props.dat"
    text = props.read_text(encoding="utf-8")
    props.write_text(text.replace("flp_stff    edge_stff", "edge_stff    flp_stff"), "utf-8")
    with caplog.at_level(logging.WARNING, logger="rotbeam"):
        b = load_blade(deck, warn=False)
    assert b.flap_stiffness[0] == 7681.46e6 and b.flap_stiffness[2] == 1020.62e6
    assert "read in BModes' order" in caplog.text


@pytest.mark.parametrize(
    "label, value, needle",
    [
        ("radius:", "3x.0  radius:", "radius: expected a finite number, got '3x.0'"),
        ("hub_conn:", "7  hub_conn:", "hub_conn: must be 1 (clamped), 2 (free)"),
        ("beam_type", "3  beam_type", "beam_type: must be 1 (blade) or 2 (tower)"),
        ("id_mat:", "2  id_mat:", "id_mat: must be 1 (isotropic)"),
    ],
)
def test_bmodes_errors_name_the_line(tmp_path, label, value, needle):
    deck = _copy(tmp_path, "Test01_nonunif_blade.bmi", "blade_sec_props.dat")
    line = _replace_line(deck, label, value)
    with pytest.raises(InputError) as exc:
        load_blade(deck)
    text = str(exc.value)
    assert f"line {line}: {needle}" in text and "\n" not in text


def test_a_broken_section_table_is_refused(tmp_path):
    deck = _copy(tmp_path, "Test01_nonunif_blade.bmi", "blade_sec_props.dat")
    props = tmp_path / "blade_sec_props.dat"
    rows = props.read_text(encoding="utf-8").splitlines()
    short = rows.copy()
    short[8] = short[8][:30]  # a truncated row: list-directed reading would take the next line
    props.write_text("\n".join(short) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"sec_props\.dat line 9: expected 13 values"):
        load_blade(deck)
    props.write_text("\n".join(rows[:12]) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"n_secs = 21 but only \d+ rows follow"):
        load_blade(deck)


def test_pinned_and_other_roots(tmp_path):
    deck = _copy(tmp_path, "Test01_nonunif_blade.bmi", "blade_sec_props.dat")
    for code, root in ((1, "clamped"), (2, "free"), (3, "axial_torsion"), (4, "pinned")):
        _replace_line(deck, "hub_conn:", f"{code}  hub_conn:")
        assert read_bmodes(deck).root == root


# --- BModes towers and their supports -------------------------------------------------


def test_tower_with_top_mass():
    t = load_blade(DATA / "Test03_tower.bmi", warn=False)
    assert (t.kind, t.length, t.rotor_speed, t.support) == ("tower", 82.39, None, None)
    assert (t.tip_mass, t.tip_offset, t.tip_axial_offset) == (78055.8, -3.3, 1.1)
    assert (t.tip_edge_inertia, t.tip_flap_inertia, t.tip_torsion_inertia) == (
        2960437.0,
        3253223.0,
        3264220.0,
    )
    assert t.tip_torsion_edge_product == -18400.0
    np.testing.assert_array_equal(t.edge_stiffness, t.flap_stiffness)  # BModes' tower rule


def test_tower_wires_sit_on_the_deck_nodes():
    t = load_blade(DATA / "Test04_wires_supported_tower.bmi", warn=False)
    el_loc = np.array([0.0, 0.08, 0.16, 0.24, 0.32, 0.40, 0.48, 0.56, 0.64, 0.72, 0.80, 0.9, 1.0])
    wires = t.support.wires
    assert [w.height for w in wires] == pytest.approx(82.39 * el_loc[[5, 9]], rel=1e-15)
    assert [(w.count, w.stiffness, w.angle) for w in wires] == [(3, 9.0e9, 45.0), (3, 1.6e9, 30.0)]
    assert wires[0].lateral_stiffness == pytest.approx(3 * 9.0e9 * 0.5, rel=1e-12)


def test_monopile_deck_later_dialect():
    """tow_support 1 followed by a number: the platform block of the later BModes."""
    t = load_blade(DATA / "CS_Monopile.bmi", warn=False)
    assert (t.root, t.length) == ("axial_torsion", 87.6 + 20.0)
    p = t.support.platform
    assert p.mooring[0, 0] == 2574800000.0 and p.mooring[0, 4] == -22532500000.0
    assert p.reference_height == pytest.approx(-20.0 + 20.0)  # ref_msl 20 below, base at -20
    assert t.support.springs is None  # n_secs_k_distr = 0: its rows are placeholders


def test_floating_deck_and_the_v300_dialect(tmp_path):
    t = load_blade(DATA / "OC3Hywind.bmi", warn=False)
    p = t.support.platform
    assert t.root == "free" and p.mass[0, 0] == 7466.33e3 and p.mass[3, 3] == 4229.23e6
    assert p.mass_height == pytest.approx(-89.9155 - 10.0)  # cm_pform below MSL, base 10 above
    assert p.added_mass[0, 4] == -483140617.5 and p.hydrostatic[3, 3] == -4999184000.0
    # BModes v3.00's own dialect: tow_support 2, no wires block after the platform
    deck = _copy(tmp_path, "OC3Hywind.bmi", "OC3Hywind_tower_secs.dat")
    lines = deck.read_text(encoding="utf-8").splitlines()
    i = next(k for k, x in enumerate(lines) if "tow_support" in x)
    lines[i] = "2   tow_support"
    j = next(k for k, x in enumerate(lines) if x.startswith("Tension wires data"))
    deck.write_text("\n".join(lines[: j - 1]) + "\n", encoding="utf-8")
    v300 = load_blade(deck, warn=False)
    np.testing.assert_array_equal(v300.support.platform.mooring, p.mooring)
    np.testing.assert_array_equal(v300.support.platform.added_mass, p.added_mass)


def test_every_pybmodes_deck_is_read():
    decks = sorted(TURBINES.rglob("*.bmi")) + sorted((EXAMPLES / "sample_inputs").glob("0*/*.bmi"))
    assert len(decks) >= 26
    kinds = {load_blade(d, warn=False).kind for d in decks}
    assert kinds == {"blade", "tower"}
    pile = load_blade(TURBINES / "02_nrel5mw_oc3monopile/02_nrel5mw_oc3monopile_tower.bmi")
    assert np.count_nonzero(np.diff(pile.span) == 0.0) == 1  # the pile-tower joint: a step


# --- ElastoDyn: by label and column name -----------------------------------------------


ED_MAINS = sorted(DECKS.glob("*/*ElastoDyn.dat"))


@pytest.mark.parametrize("main", ED_MAINS, ids=[m.parent.name for m in ED_MAINS])
def test_every_elastodyn_layout_is_read(main):
    b = load_blade(main, warn=False)
    t = load_blade(main, part="tower", warn=False)
    assert b.kind == "blade" and t.kind == "tower" and t.tip_mass > 1e5
    assert np.all(np.diff(b.span) > 0) and b.mass > 1e4 and t.mass > 1e5


def test_older_blade_layout_takes_twist_from_its_column():
    """IEA-3.4's blade file has PitchAxis between BlFract and StrcTwst (v1.03 main file)."""
    main = DECKS / "iea34_land/IEA-3.4-130-RWT_ElastoDyn.dat"
    b = load_blade(main, warn=False)
    rows = np.loadtxt(main.with_name("IEA-3.4-130-RWT_Blade.dat"), skiprows=16, max_rows=30)
    np.testing.assert_array_equal(b.twist, rows[:, 2])
    np.testing.assert_array_equal(b.mass_per_length, rows[:, 3])
    pitch_axis = next(i for i in b.ignored if i.name == "PitchAxis")
    assert pitch_axis.max_abs == 0.5 and "AeroDyn" in pitch_axis.reason
    from rotbeam.modes.rotating import blade_modes

    f = blade_modes(b, 0.0, n_modes=2).frequencies_hz
    assert 0.5 < f[0] < 1.5  # a 63 m blade's first flap, not a misread 0.002 Hz


def test_a_header_that_does_not_fit_its_rows_is_refused(tmp_path):
    src = DECKS / "iea34_land"
    for f in src.glob("*.dat"):
        shutil.copy(f, tmp_path / f.name)
    blade = tmp_path / "IEA-3.4-130-RWT_Blade.dat"
    text = blade.read_text(encoding="utf-8")
    blade.write_text(text.replace("PitchAxis ", ""), encoding="utf-8")  # a 5-name header
    with pytest.raises(InputError, match=r"line 17: expected 5 values .*, got 6"):
        load_blade(tmp_path / "IEA-3.4-130-RWT_ElastoDyn.dat")


def test_tuners_are_applied_or_listed():
    main = DECKS / "nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    b = load_blade(main, warn=False)
    adj = {a.name: a for a in b.adjustments}
    assert adj["AdjBlMs"].value == 1.04536 and adj["AdjBlMs"].applied
    assert not adj["FlStTunr(1)"].applied and "modal stiffness" in adj["FlStTunr(1)"].effect
    t = load_blade(main, part="tower", warn=False)
    assert {"AdjTwMa", "FAStTunr(1)", "SSStTunr(2)"} <= {a.name for a in t.adjustments}


def test_tower_top_mass_of_the_nrel_5mw():
    """The rotor-nacelle assembly lumped from the ElastoDyn inputs agrees with the one NREL
    wrote into its BModes monopile deck (mass to 0.2 %, mass centre to 2 cm, inertias
    about the centre to 1-2 %: the deck's are rounded and its makers' lumping choices
    are not recorded)."""
    t = load_blade(DECKS / "nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", part="tower")
    deck = load_blade(DATA / "CS_Monopile.bmi", warn=False)
    assert t.tip_mass == pytest.approx(deck.tip_mass, rel=2e-3)
    assert t.tip_offset == pytest.approx(deck.tip_offset, abs=0.02)
    assert t.tip_axial_offset == pytest.approx(deck.tip_axial_offset, abs=0.02)
    assert t.tip_edge_inertia == pytest.approx(deck.tip_edge_inertia, rel=0.02)
    assert t.tip_flap_inertia == pytest.approx(deck.tip_flap_inertia, rel=0.02)
    assert t.tip_torsion_inertia == pytest.approx(deck.tip_torsion_inertia, rel=0.02)


# --- what the file is -------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda d: _png(d), "this is a PNG image; pass a TOML blade file"),
        (lambda d: _text(d, "span,mass_per_length\n0,1\n1,1\n"), "this is a CSV table"),
        (
            lambda d: DECKS / "nrel5mw_land/NRELOffshrBsline5MW_Blade.dat",
            "this is an ElastoDyn blade file; pass the ElastoDyn main file that names it",
        ),
        (
            lambda d: DECKS / "nrel5mw_land/NRELOffshrBsline5MW_Tower.dat",
            "this is an ElastoDyn tower file; pass the ElastoDyn main file",
        ),
        (lambda d: DATA / "blade_sec_props.dat", "this is a BModes section-properties file"),
        (lambda d: _text(d, "hello\n"), "this is a text file of no format rotbeam reads"),
    ],
)
def test_what_the_file_is_and_what_to_pass(tmp_path, make, needle):
    path = make(tmp_path)
    with pytest.raises(InputError) as exc:
        load_blade(path)
    text = str(exc.value)
    assert needle in text and "\n" not in text and "Error" not in text


def _png(d: Path) -> Path:
    p = d / "campbell.png"
    p.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(64))
    return p


def _text(d: Path, body: str) -> Path:
    p = d / "x.dat"
    p.write_text(body, encoding="utf-8")
    return p


def test_a_toml_blade_file_whose_comments_name_elastodyn_is_toml(tmp_path):
    """Recognised by its tables, not by the words of its comments."""
    p = tmp_path / "b.toml"
    p.write_text(
        "# NREL 5-MW ElastoDyn blade, as OpenFAST's ElastoDyn has it (BlFract, NBlInpSt)\n"
        '[blade]\nname = "b"\ntip_radius = 11.0\nhub_radius = 1.0\n'
        "[stations]\nspan = [0.0, 1.0]\nmass_per_length = [10.0, 5.0]\n"
        "flap_stiffness = [1e6, 1e5]\nedge_stiffness = [2e6, 2e5]\ntwist = [0.0, 0.0]\n",
        encoding="utf-8",
    )
    assert load_blade(p, warn=False).length == 10.0


def test_openfast_main_file_leads_to_its_elastodyn_file(tmp_path):
    for f in (DECKS / "nrel5mw_land").glob("*.dat"):
        shutil.copy(f, tmp_path / f.name)
    fst = tmp_path / "model.fst"
    fst.write_text(
        "------- OpenFAST INPUT FILE -------\ntest\n"
        '"NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"    EDFile  - Name of file\n',
        encoding="utf-8",
    )
    b = load_blade(fst, warn=False)
    assert b.length == 61.5 and b.kind == "blade"
    assert load_blade(fst, part="tower", warn=False).length == 87.6


def test_part_must_match_a_bmodes_deck():
    with pytest.raises(InputError, match="describes a tower, not a blade"):
        load_blade(DATA / "Test03_tower.bmi", part="blade")
