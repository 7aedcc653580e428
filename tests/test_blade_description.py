"""The blade description and its readers: values as in the files, one-line errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from rotbeam import TABLE2, InputError
from rotbeam.blade import Blade, load_blade

pybmodes = pytest.importorskip("pybmodes")
EXAMPLES = Path(pybmodes.__file__).parent / "_examples"
BMI = EXAMPLES / "sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
ED = EXAMPLES / "reference_decks/nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"


def _rows(path: Path, start: str) -> np.ndarray:
    """The numeric table that follows the header line starting with ``start``."""
    lines = path.read_text(encoding="utf-8").splitlines()
    i = next(k for k, line in enumerate(lines) if line.split()[:1] == [start])
    rows = []
    for line in lines[i + 2 :]:
        try:
            rows.append([float(x) for x in line.split()])
        except ValueError:
            break
        if not line.strip():
            break
    return np.array([r for r in rows if r])


def test_bmodes_deck_values():
    b = load_blade(BMI)
    table = _rows(BMI.with_name("01_nrel5mw_land_blade_sec_props.dat"), "sec_loc")
    assert (b.length, b.hub_radius, b.tip_radius) == (61.5, 1.5, 63.0)
    assert (b.precone, b.pitch, b.rotor_speed, b.tip_mass) == (-2.5, 0.0, 12.1, 0.0)
    assert b.n_stations == 49
    np.testing.assert_array_equal(b.span, table[:, 0])
    np.testing.assert_array_equal(b.twist, table[:, 1])
    np.testing.assert_array_equal(b.mass_per_length, table[:, 3])
    np.testing.assert_array_equal(b.flap_stiffness, table[:, 6])
    np.testing.assert_array_equal(b.edge_stiffness, table[:, 7])
    from rotbeam.modes.rotating import unused_inputs

    np.testing.assert_array_equal(b.torsion_stiffness, table[:, 8])
    # the deck's EA is 1e6 EI: a stand-in for "inextensible", listed and not used
    assert b.axial_stiffness is None
    stand_in = next(i for i in b.ignored if i.name == "axial_stff")
    assert stand_in.max_abs == table[:, 9].max() and "inextensible" in stand_in.reason
    assert not b.has_offsets  # the deck's offsets are 0
    assert not any(i.warn and i.nonzero for i in unused_inputs(b))


def test_elastodyn_matches_bmodes_deck():
    """The ElastoDyn deck of the same blade: stations equal, mass adjusted by AdjBlMs."""
    e, b = load_blade(ED), load_blade(BMI)
    assert (e.length, e.hub_radius, e.precone, e.rotor_speed) == (61.5, 1.5, -2.5, 12.1)
    np.testing.assert_allclose(e.span, b.span, atol=1e-6)
    np.testing.assert_allclose(e.flap_stiffness, b.flap_stiffness, rtol=1e-3)
    table = _rows(ED.with_name("NRELOffshrBsline5MW_Blade.dat"), "BlFract")
    np.testing.assert_allclose(e.mass_per_length, 1.04536 * table[:, 2], rtol=1e-15)


def _toml(tmp_path: Path, stations: str, extra: str = "") -> Path:
    path = tmp_path / "b.toml"
    path.write_text(
        '[blade]\nname = "t"\ntip_radius = 11.0\nhub_radius = 1.0\nprecone = 2.0\n'
        f"pitch = 3.0\n{extra}[tip]\nmass = 5.0\n[stations]\n{stations}",
        encoding="utf-8",
    )
    return path


STATIONS = (
    "span = [0.0, 0.4, 1.0]\nmass_per_length = [30.0, 20.0, 10.0]\n"
    "flap_stiffness = [3e6, 2e6, 1e6]\nedge_stiffness = [6e6, 4e6, 2e6]\ntwist = [10.0, 5.0, 0.0]\n"
)


def test_toml_inline_csv_and_round_trip(tmp_path):
    inline = load_blade(_toml(tmp_path, STATIONS))
    assert inline.length == 10.0 and inline.tip_mass == 5.0 and inline.pitch == 3.0
    csv = tmp_path / "sections.csv"
    csv.write_text(
        "# section table\nspan,mass_per_length,flap_stiffness,edge_stiffness,twist\n"
        "0,30,3e6,6e6,10\n0.4,20,2e6,4e6,5\n1,10,1e6,2e6,0\n",
        encoding="utf-8",
    )
    table = load_blade(_toml(tmp_path, 'table = "sections.csv"\n'))
    assert table.same_as(inline)
    again = tmp_path / "again.toml"
    again.write_text(inline.to_toml(), encoding="utf-8")
    assert load_blade(again).same_as(inline)
    # linear between stations: mass is the trapezoid rule, exactly
    assert inline.mass == pytest.approx(10.0 * (0.4 * 25.0 + 0.6 * 15.0), rel=1e-15)
    assert inline.at(0.2, "flap_stiffness") == pytest.approx(2.5e6, rel=1e-15)


@pytest.mark.parametrize(
    "stations, extra, needle",
    [
        (STATIONS.replace("twist", "twst"), "", "stations.twst: unknown key"),
        (STATIONS.replace("twist = [10.0, 5.0, 0.0]\n", ""), "", "stations.twist: missing"),
        (STATIONS.replace("[30.0, 20.0", "[30.0, -20.0"), "", "stations.mass_per_length[1]"),
        (STATIONS.replace("[0.0, 0.4", "[0.0, 0.0"), "", "span[1]"),
        (STATIONS.replace("[10.0, 5.0, 0.0]", "[1.0]"), "", "twist: expected 3 values"),
        (STATIONS, "length = 3.0\n", "blade.length: give exactly one"),
        (STATIONS, "precone = 95\n", "precone"),
    ],
)
def test_toml_errors_name_file_and_key(tmp_path, stations, extra, needle):
    if extra.startswith("precone"):
        path = _toml(tmp_path, stations)
        path.write_text(path.read_text().replace("precone = 2.0", "precone = 95.0"))
    else:
        path = _toml(tmp_path, stations, extra)
    with pytest.raises(InputError) as exc:
        load_blade(path)
    text = str(exc.value)
    assert str(path) in text and needle in text and "\n" not in text


def test_csv_error_names_line(tmp_path):
    (tmp_path / "s.csv").write_text(
        "span,mass_per_length,flap_stiffness,edge_stiffness,twist\n0,1,1,1,0\n1,x,1,1,0\n"
    )
    with pytest.raises(InputError, match=r"s\.csv line 3: mass_per_length is not a number"):
        load_blade(_toml(tmp_path, 'table = "s.csv"\n'))


def _copy_deck(tmp_path: Path) -> Path:
    for f in BMI.parent.glob("01_nrel5mw_land_blade*"):
        shutil.copy(f, tmp_path / f.name)
    return tmp_path / BMI.name


def test_bmodes_errors_name_line(tmp_path):
    deck = _copy_deck(tmp_path)
    text = deck.read_text(encoding="utf-8")
    deck.write_text(text.replace("63.0      radius", "6x.0      radius"), encoding="utf-8")
    line = 1 + text.splitlines().index(next(x for x in text.splitlines() if "radius:" in x))
    with pytest.raises(InputError, match=rf"line {line}: radius: expected a finite number"):
        load_blade(deck)
    deck.write_text(text.replace("1         beam_type", "3         beam_type"), encoding="utf-8")
    with pytest.raises(InputError, match=r"beam_type: must be 1 \(blade\) or 2 \(tower\)"):
        load_blade(deck)
    deck.write_text(text, encoding="utf-8")
    props = deck.with_name("01_nrel5mw_land_blade_sec_props.dat")
    rows = props.read_text(encoding="utf-8").splitlines()
    rows[8] = rows[8][:30]  # a truncated row
    props.write_text("\n".join(rows) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"sec_props\.dat line 9: expected 13 values"):
        load_blade(deck)


def test_offsets_are_read(tmp_path):
    deck = _copy_deck(tmp_path)
    props = deck.with_name("01_nrel5mw_land_blade_sec_props.dat")
    rows = props.read_text(encoding="utf-8").splitlines()
    cells = rows[10].split()
    cells[10] = "0.25"  # cg_offst at one station
    rows[10] = "  ".join(cells)
    props.write_text("\n".join(rows) + "\n", encoding="utf-8")
    b = load_blade(deck)
    assert b.mass_centre_offset[5] == 0.25 and np.count_nonzero(b.mass_centre_offset) == 1
    assert b.has_offsets


def test_elastodyn_error_names_line(tmp_path):
    for f in ED.parent.glob("*.dat"):
        shutil.copy(f, tmp_path / f.name)
    main = tmp_path / ED.name
    lines = main.read_text(encoding="utf-8").splitlines()
    main.write_text("\n".join(lines[:40]) + "\n", encoding="utf-8")  # truncated
    with pytest.raises(InputError, match=rf"ElastoDyn file .*{ED.name}: \w+: missing entry"):
        load_blade(main)


def test_uniform_beam_is_one_instance():
    b = TABLE2
    assert b.length == TABLE2.length and b.hub_radius == TABLE2.hub_radius
    assert b.mass == pytest.approx(TABLE2.beam_mass, rel=1e-15)
    np.testing.assert_array_equal(b.flap_stiffness, b.edge_stiffness)
    assert not b.twist.any() and b.pitch == 0 and b.precone == 0


def test_frozen_and_validated():
    b = TABLE2
    with pytest.raises(AttributeError):
        b.length = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        b.span[0] = 0.5
    with pytest.raises(InputError, match="span: must run from 0 to 1"):
        Blade(
            span=[0.1, 1.0],
            mass_per_length=[1, 1],
            flap_stiffness=[1, 1],
            edge_stiffness=[1, 1],
            twist=[0, 0],
            length=1.0,
        )


def test_elastodyn_and_bmodes_decks_give_the_same_blade():
    """Same stations and stiffness (to the decks' rounding); ElastoDyn's AdjBlMs = 1.04536
    scales the mass, so frequencies at rest scale by 1/sqrt(1.04536)."""
    from rotbeam.modes.rotating import blade_modes

    e = blade_modes(load_blade(ED), 0.0, n_modes=6).frequencies_hz
    b = blade_modes(load_blade(BMI), 0.0, n_modes=6).frequencies_hz
    assert e == pytest.approx(b / 1.04536**0.5, rel=2e-4)


def test_uniform_blade_is_the_table2_beam_and_keeps_its_hub(tmp_path):
    """``Blade.uniform()`` is the paper's Table 2 beam on its hub: the same description as the
    beam file's, the disc inertia M_H R_H^2 / 2 by default, and a TOML round trip keeps the
    hub (it drives the free-hub spin-up, not the modes at a held speed)."""
    from rotbeam.blade import read_blade_toml

    u = Blade.uniform()
    assert u.is_uniform and u.same_as(TABLE2.replace(name=u.name))
    assert (u.length, u.mass, u.hub_radius, u.hub_mass) == (0.4, 0.54, 0.05, 3.18)
    assert u.hub_inertia is None
    assert u.hub_inertia_value == pytest.approx(0.5 * 3.18 * 0.05**2, rel=1e-15)
    given = Blade.uniform(hub_inertia=0.02, axial_stiffness=1e7)
    assert given.hub_inertia_value == 0.02
    np.testing.assert_array_equal(given.axial_stiffness, [1e7, 1e7])
    path = tmp_path / "u.toml"
    path.write_text(given.to_toml(), encoding="utf-8")
    back = read_blade_toml(path)
    assert back.same_as(given) and back.hub_inertia == 0.02 and back.hub_mass == 3.18
    assert not u.replace(twist=[0.0, 1.0]).is_uniform
    assert not u.replace(pitch=2.0).is_uniform
    with pytest.raises(InputError, match=r"hub_mass: must be in \[0, 1e\+07\] kg"):
        Blade.uniform(hub_mass=-1.0)
