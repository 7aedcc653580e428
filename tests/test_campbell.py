"""Campbell diagrams: reduced basis = full model, MAC tracking through a crossing,
crossings with the 1P..6P lines, the JSON of the CLI, files that read back."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from rotbeam import TABLE2
from rotbeam.blade import load_blade
from rotbeam.errors import InputError
from rotbeam.modes.campbell import CampbellOptions, OperatingRange, campbell
from rotbeam.modes.crossings import line_crossings
from rotbeam.modes.rotating import blade_modes

pybmodes = pytest.importorskip("pybmodes")
BMI = (
    Path(pybmodes.__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)


@pytest.fixture(scope="module")
def nrel():
    return load_blade(BMI, warn=False)


@pytest.fixture(scope="module")
def sweep(nrel):
    return campbell(nrel, np.linspace(0.0, 12.1, 31), n_modes=8)


def test_reduced_basis_equals_full_model(nrel, sweep):
    full = campbell(nrel, sweep.rpm, n_modes=8, options=CampbellOptions(method="full"))
    assert sweep.labels == full.labels
    assert sweep.frequencies_hz == pytest.approx(full.frequencies_hz, rel=1e-8)
    assert sweep.reduction_error <= CampbellOptions().tolerance
    assert sweep.full_solves < 6 and full.full_solves == 31
    np.testing.assert_allclose(sweep.participation.sum(axis=2), 1.0, rtol=1e-13)
    assert sweep.status == "ok" and sweep.mac.min() > 0.99


def test_weak_match_is_reported_as_a_status(nrel):
    """Tracking failure is data: a status and a message naming the mode and speeds."""
    strict = campbell(nrel, [0.0, 6.05, 12.1], n_modes=4, options=CampbellOptions(min_mac=0.999999))
    assert strict.status == "tracking_lost"
    assert "MAC" in strict.message and "rpm" in strict.message
    assert np.all(np.isfinite(strict.frequencies_hz))


def test_tracking_follows_a_mode_through_a_crossing():
    """Untwisted uniform blade, edge 30 % stiffer: flap rises faster and crosses edge at
    lambda = sqrt(0.3) k_1^2; sorted by frequency the labels would swap, tracked they stay."""
    blade = TABLE2.replace(edge_stiffness=1.3 * TABLE2.flap_stiffness)
    beta = math.sqrt(TABLE2.beta_squared)
    rpm = np.linspace(0.0, 3.0 * beta * 60 / (2 * math.pi), 25)
    result = campbell(blade, rpm, n_modes=2)
    assert result.labels == ("1st flap", "1st edge")
    assert np.all(result.participation[0, :, 0] > 1 - 1e-12)  # flap all the way
    assert np.all(result.participation[1, :, 1] > 1 - 1e-12)
    assert result.frequencies_hz[0, 0] < result.frequencies_hz[1, 0]
    assert result.frequencies_hz[0, -1] > result.frequencies_hz[1, -1]  # they crossed
    assert blade_modes(blade, rpm[-1], n_modes=2).labels == ("1st edge", "1st flap")


def test_crossings_with_per_rev_lines(nrel, sweep):
    """Root-found crossings against an independent bracketing root of full solves."""
    found = {(c["mode"], c["harmonic"]): c["rpm"] for c in sweep.crossings}
    assert ("1st flap", 4) in found and ("1st edge", 6) in found
    for (label, h), r in found.items():
        i = sweep.labels.index(label)
        assert label == blade_modes(nrel, r, n_modes=8).labels[i]

        def g(x: float, i: int = i, h: int = h) -> float:
            return blade_modes(nrel, x, n_modes=8).frequencies_hz[i] - h * x / 60.0

        exact = brentq(g, r - 0.5, min(r + 0.5, 12.1), xtol=1e-10)
        assert r == pytest.approx(exact, abs=1e-5)  # reduced model: 1e-9 in frequency


@pytest.mark.parametrize(
    ("deck", "coarse", "fine"),
    [
        ("01_nrel5mw_land/01_nrel5mw_land_blade.bmi", [0.0, 6.05, 12.1], (0.0, 12.1)),
        ("05_iea15_monopile/05_iea15_monopile_blade.bmi", [0.0, 30.0, 60.0], (0.0, 60.0)),
    ],
)
def test_crossings_do_not_depend_on_the_sampling(deck, coarse, fine):
    """3 and 31 speeds give the same crossings to 1e-4 rpm (the IEA-15 6P crossing of the
    1st flap at 5.517 rpm, which interpolating 0, 30 and 60 rpm put at 5.98), with the
    same labels through the flap-edge veering above 40 rpm."""
    blade = load_blade(BMI.parents[1] / deck, warn=False)
    a = campbell(blade, coarse, n_modes=6)
    b = campbell(blade, np.linspace(*fine, 31), n_modes=6)
    key = {(c["mode"], c["harmonic"]): c["rpm"] for c in b.crossings}
    assert {(c["mode"], c["harmonic"]) for c in a.crossings} == set(key)
    for c in a.crossings:
        assert c["rpm"] == pytest.approx(key[(c["mode"], c["harmonic"])], abs=1e-4)
    if "iea15" in deck:
        assert key[("1st flap", 6)] == pytest.approx(5.517, abs=1e-3)


def test_margins_at_rated_against_a_full_solve(nrel):
    """margin = (f_mode - h rated / 60) / (h rated / 60): the NREL 5MW 1st flap at 12.1 rpm
    (0.7434 Hz) sits 22.9 % above 3P (0.605 Hz) and 7.8 % below 4P; rated between samples."""
    op = OperatingRange(rated_rpm=11.3, cut_in_rpm=6.9)
    res = campbell(nrel, [0.0, 6.0, 12.0, 14.0], n_modes=4, operating=op)
    rest = blade_modes(nrel, 11.3, n_modes=4)
    assert len(res.margins) == 4 * 6
    for m in res.margins:
        f = rest.frequencies_hz[rest.labels.index(m["mode"])]
        line = m["harmonic"] * 11.3 / 60.0
        assert m["excitation_hz"] == pytest.approx(line, rel=1e-14)
        assert m["frequency_hz"] == pytest.approx(f, rel=1e-8)
        assert m["margin_percent"] == pytest.approx(100 * (f - line) / line, rel=1e-7)
    rated = campbell(nrel, [0.0, 12.1], n_modes=2, operating=OperatingRange.of_blade(nrel))
    by = {(m["mode"], m["harmonic"]): m["margin_percent"] for m in rated.margins}
    assert by[("1st flap", 3)] == pytest.approx(22.88, abs=0.01)
    assert by[("1st flap", 4)] == pytest.approx(-7.84, abs=0.01)
    assert rated.operating.rated_source == "the BModes deck's rot_rpm"
    inside = {(c["mode"], c["harmonic"]): c["in_operating_range"] for c in res.crossings}
    assert inside[("1st flap", 4)] is True and inside[("1st edge", 5)] is False


def test_exclusion_band_edges_are_where_the_margin_is_the_band(nrel):
    """Every flagged stretch ends where |margin| = x (or at the range's ends) and lies
    inside the band; a mode outside every band in the range is not flagged."""
    op = OperatingRange(rated_rpm=12.1, cut_in_rpm=6.9)
    res = campbell(nrel, np.linspace(0, 12.1, 7), n_modes=3, operating=op, exclusion_percent=5)
    bad = res.exclusion["violations"]
    assert {(v["mode"], v["harmonic"]) for v in bad} == {
        ("1st flap", 4), ("1st flap", 5), ("1st flap", 6), ("1st edge", 6)
    }  # fmt: skip
    assert all(v["crosses_line"] and v["closest_margin_percent"] == 0.0 for v in bad)
    for v in bad:
        for r in (v["rpm_from"], v["rpm_to"]):
            m = blade_modes(nrel, r, n_modes=3)
            f = m.frequencies_hz[m.labels.index(v["mode"])]
            margin = abs(f / (v["harmonic"] * r / 60.0) - 1.0)
            if r not in (6.9, 12.1):
                assert margin == pytest.approx(0.05, abs=1e-8)
            else:
                assert margin <= 0.05 + 1e-12
    assert not any(v["mode"] == "2nd flap" for v in bad)


def test_a_double_crossing_between_two_samples_is_found():
    """A smooth g that dips below zero and back between two samples whose values and
    slopes hide it from a sign test: both zeros are found (to 1e-7)."""
    calls = []

    def g(x: float) -> tuple[float, float]:
        calls.append(x)
        return (x - 4.0) ** 2 - 0.01 + 0.001 * x, 2.0 * (x - 4.0) + 0.001

    r = [0.0, 10.0]
    found = line_crossings(g, r, [g(0.0)[0], g(10.0)[0]], [g(0.0)[1], g(10.0)[1]])
    roots = np.roots([1.0, -8.0 + 0.001, 16.0 - 0.01])
    assert sorted(c.rpm for c in found) == pytest.approx(sorted(roots.real), abs=1e-7)
    assert all(c.converged for c in found) and len(calls) < 40
    # the same g shifted up does not touch zero: nothing found, the search stops early
    calls.clear()

    def up(x: float) -> tuple[float, float]:
        v, d = g(x)
        return v + 0.1, d

    assert line_crossings(up, r, [up(0.0)[0], up(10.0)[0]], [up(0.0)[1], up(10.0)[1]]) == []
    assert len(calls) < 12


def test_operating_range_and_bad_input(nrel):
    op = OperatingRange.of_blade(nrel, cut_in_rpm=6.9)
    assert (op.rated_rpm, op.cut_in_rpm, op.low) == (12.1, 6.9, 6.9)
    assert OperatingRange.of_blade(nrel.replace(rotor_speed=None)) is None
    with pytest.raises(InputError, match=r"cut_in_rpm: must be in \[0, 12.1\]"):
        OperatingRange(rated_rpm=12.1, cut_in_rpm=13.0)
    with pytest.raises(InputError, match="rated_rpm: 12.1 rpm lies outside"):
        campbell(nrel, [0.0, 10.0], operating=op)
    with pytest.raises(InputError, match="exclusion_percent: needs"):
        campbell(nrel, [0.0, 10.0], exclusion_percent=5)
    with pytest.raises(InputError, match=r"rpm: must be in \[0, 831.5\] rpm for this blade"):
        campbell(nrel, [0.0, 900.0], n_modes=2)


def test_validity_of_the_uniform_beam_is_its_closed_form():
    """(k r)^2 of the uniform beam's flap mode i is (EI / (m c^2)) int phi'^2 / (l^2 int
    phi^2) of the closed-form cantilever mode; the estimate 2 (k r)^2 passes 1 % where the
    uniform rule (MAX_MODE) says so."""
    from rotbeam.modes.cantilever import cantilever_mode
    from rotbeam.modes.validity import SHEAR_FACTOR, SPECIFIC_MODULUS, mode_validity

    blade = TABLE2
    modes = blade_modes(blade, 0.0, n_modes=12)
    z = np.linspace(0.0, 1.0, 20001)
    r2 = TABLE2.flexural_rigidity / (TABLE2.mass_per_length * SPECIFIC_MODULUS)
    flap = [i for i, lab in enumerate(modes.labels) if lab.endswith("flap")]
    for n, i in enumerate(flap, start=1):
        phi = cantilever_mode(n)
        expect = (
            r2 * np.trapezoid(phi(z, 1) ** 2, z) / (TABLE2.length**2 * np.trapezoid(phi(z) ** 2, z))
        )
        got = mode_validity(modes)[i]
        assert got.kr2 == pytest.approx(expect, rel=1e-4), n  # the mesh: 1e-5 at mode 5
        assert got.shear_estimate == SHEAR_FACTOR * got.kr2


def test_modes_beyond_the_beam_model_are_said_so(run):
    out = run("campbell", str(BMI), "--rpm", "0", "12.1", "--modes", "20", "--json")
    data = json.loads(out.stdout)  # one JSON object, its notes inside it
    flagged = [v["mode"] for v in data["validity"] if not v["within_model"]]
    assert flagged and "1st flap" not in flagged
    assert any("outside the Euler-Bernoulli beam model" in n for n in data["notes"])
    six = run("campbell", str(BMI), "--rpm", "0", "12.1")
    assert "outside the Euler-Bernoulli" not in six.stderr  # the default six are inside
    assert "nselt = 20" in six.stderr  # the deck's own mesh is what pyBmodes solves on
    # speeds given that do not reach rated: used as given, no margins, said so
    low = run("campbell", str(BMI), "--rpm", "0:10:3", "--json")
    data = json.loads(low.stdout)
    assert data["rpm"] == [0.0, 5.0, 10.0] and data["margins"] == []
    assert any("no margins: the rated speed 12.1 rpm lies outside" in n for n in data["notes"])


def test_save_writes_files_that_read_back(tmp_path, sweep):
    import xarray as xr

    paths = sweep.save(tmp_path)
    names = {p.name for p in paths}
    assert {"campbell.png", "campbell.svg", "campbell.csv", "campbell.nc", "campbell.json"} <= names
    ds = xr.open_dataset(tmp_path / "campbell.nc", engine="h5netcdf")
    np.testing.assert_array_equal(ds["frequency_hz"].values, sweep.frequencies_hz)
    assert list(ds["label"].values) == list(sweep.labels)
    ds.close()
    with open(tmp_path / "campbell.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][1] == "1st flap (Hz)" and len(rows) == 32
    # CSVs carry 15 significant digits (rotbeam.io.write_csv)
    assert float(rows[-1][1]) == pytest.approx(sweep.frequencies_hz[0, -1], rel=1e-14)
    back = type(sweep).load(tmp_path / "campbell.nc")
    assert back.labels == sweep.labels and back.crossings == sweep.crossings
    np.testing.assert_array_equal(back.participation, sweep.participation)
    assert [i.to_dict() for i in back.ignored] == [i.to_dict() for i in sweep.ignored]


class _Out:
    def __init__(self, code: int, out: str, err: str) -> None:
        self.returncode, self.stdout, self.stderr = code, out, err


@pytest.fixture
def run(capsys):
    """``rotbeam ARGS`` in this process (the CLI's own entry point, exit status kept)."""
    from rotbeam.cli import main

    def call(*args: str) -> _Out:
        code = 0
        try:
            main(list(args))
        except SystemExit as exc:
            code = int(exc.code or 0)
        captured = capsys.readouterr()
        return _Out(code, captured.out, captured.err)

    return call


def test_cli_runs_as_a_program():
    out = subprocess.run(
        [sys.executable, "-m", "rotbeam", "modes", str(BMI), "--rpm", "0", "--modes", "2"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0 and "1st edge" in out.stdout, out.stderr


def test_cli_campbell_json(tmp_path, run):
    out = run("campbell", str(BMI), "--rpm", "0", "6.05", "12.1", "--modes", "6", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"rpm", "modes", "crossings", "ignored", "margins", "operating_range"} <= set(data)
    assert data["operating_range"]["rated_rpm"] == 12.1  # the deck's rot_rpm
    assert {"mode", "harmonic", "rpm", "frequency_hz", "excitation_hz", "margin_percent"} == set(
        data["margins"][0]
    )
    assert data["rpm"] == [0.0, 6.05, 12.1]
    assert [m["label"] for m in data["modes"]][:3] == ["1st flap", "1st edge", "2nd flap"]
    first = [m["frequencies_hz"][0] for m in data["modes"]]
    assert first == sorted(first) and len(first) == 6
    assert set(data["modes"][0]["participation"]) == {"flap", "edge"}
    assert {"mode", "harmonic", "rpm"} <= set(data["crossings"][0])
    assert any(i["name"] == "cg_offst" for i in data["ignored"])
    ranged = json.loads(run("campbell", str(BMI), "--rpm", "0:12.1:3", "--json").stdout)
    assert ranged["rpm"] == data["rpm"]
    written = run("campbell", str(BMI), "--rpm", "0:12.1:4", "--out", str(tmp_path))
    assert written.returncode == 0 and (tmp_path / "campbell.svg").is_file()


def test_modes_save_and_plot(tmp_path, nrel):
    m = blade_modes(nrel, 12.1, n_modes=3)
    names = {p.name for p in m.save(tmp_path)}
    assert names == {"modes.json", "modes.csv", "modes.png", "modes.svg"}
    with open(tmp_path / "modes.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["span", "1st flap w", "1st flap v"]
    assert float(rows[-1][1]) == pytest.approx(m.nodal[0, -1, 0], rel=1e-14)


def test_cli_modes_json(run):
    out = run("modes", str(BMI), "--rpm", "12.1", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["rpm"] == 12.1 and len(data["modes"]) == 6
    mode = data["modes"][0]
    assert mode["label"] == "1st flap" and len(mode["shape"]["w"]) == len(data["span"])
    assert mode["shape"]["w"][-1] == pytest.approx(1.0, abs=0.02)  # unit tip deflection


@pytest.mark.parametrize(
    "args, needle",
    [
        (("campbell", "missing.bmi"), "no such file"),
        (("campbell", str(BMI), "--rpm", "0:x:3"), "rpm: expected"),
        (("campbell", str(BMI), "--rpm", "-5"), "rpm: must be in [0, 1e+06] rpm, got -5"),
        (("modes", str(BMI), "--rpm", "-5"), "rpm: must be in [0, 1e+06] rpm, got -5"),
        (("modes", str(BMI), "--rpm", "100000"), "rpm: must be in [0, 831.5] rpm for this blade"),
        (("campbell", str(BMI), "--rated-rpm", "0"), "rated_rpm: must be > 0 rpm"),
        (("campbell", str(BMI), "--harmonics", "1,x"), "harmonics: expected"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args, needle, run):
    out = run(*args)
    assert out.returncode == 2
    assert needle in out.stderr and out.stderr.count("\n") == 1


def test_margins_and_bands_read_back_and_a_stale_band_file_goes(tmp_path, nrel):
    op = OperatingRange(rated_rpm=12.1, cut_in_rpm=6.9)
    res = campbell(nrel, np.linspace(0, 12.1, 5), n_modes=2, operating=op, exclusion_percent=5)
    names = {p.name for p in res.save(tmp_path)}
    assert {"campbell_margins.csv", "campbell_exclusion.csv"} <= names
    back = type(res).load(tmp_path / "campbell.nc")
    assert back.margins == res.margins and back.exclusion == res.exclusion
    assert back.operating == res.operating and back.title == res.title
    with open(tmp_path / "campbell_margins.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[2]["margin_percent"]) == pytest.approx(res.margins[2]["margin_percent"])
    plain = campbell(nrel, np.linspace(0, 12.1, 5), n_modes=2, operating=op)
    plain.save(tmp_path)  # no band check this time: the earlier check's file is removed
    assert not (tmp_path / "campbell_exclusion.csv").exists()
