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
from rotbeam.blade import blade_from_beam, load_blade
from rotbeam.modes.campbell import CampbellOptions, campbell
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
    blade = blade_from_beam(TABLE2).replace(
        edge_stiffness=1.3 * blade_from_beam(TABLE2).flap_stiffness
    )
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
    found = {(c["mode"], c["harmonic"]): c["rpm"] for c in sweep.crossings}
    assert ("1st flap", 4) in found and ("1st edge", 6) in found
    for (label, h), r in found.items():
        i = sweep.labels.index(label)
        assert label == blade_modes(nrel, r, n_modes=8).labels[i]

        def g(x: float, i: int = i, h: int = h) -> float:
            return blade_modes(nrel, x, n_modes=8).frequencies_hz[i] - h * x / 60.0

        exact = brentq(g, r - 0.5, min(r + 0.5, 12.1), xtol=1e-10)
        assert r == pytest.approx(exact, abs=2e-3)  # linear interpolation, 0.4 rpm steps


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
    assert {"rpm", "modes", "crossings", "ignored"} <= set(data)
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
        (("campbell", str(BMI), "--rpm", "-5"), "rpm: must be in [0, 1e+06] rpm"),
        (("modes", str(BMI), "--rpm", "-1"), "--rpm"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args, needle, run):
    out = run(*args)
    assert out.returncode == 2
    assert needle in out.stderr and out.stderr.count("\n") == 1
