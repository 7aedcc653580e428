"""Cascades (Figs. 3-6) and the simulate / cascade commands."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

import rotbeam
from rotbeam.cli import cli
from rotbeam.io import save_figure, write_netcdf
from rotbeam.plots.cascade import waterfall
from rotbeam.simulation.cascade import cascade


@pytest.fixture(scope="module")
def small():
    return cascade(["CM", "PM"], 1, [0.3, 0.8, 1.3], duration=2.0)


def test_cascade_shapes_and_status(small):
    assert small.amplitude.shape[:2] == (2, 3)
    cm, pm = small.index("CM"), small.index("PM")
    assert list(small.status[pm]) == ["ok"] * 3
    assert small.status[cm, 2] == "statically_unstable"  # CM critical speed is Omega = 1
    assert np.all(small.amplitude[cm, 2] == 0.0) and small.peak_frequency_ratio[cm, 2] == 0.0
    assert np.all(np.isfinite(small.amplitude))
    free = np.sqrt(small.free_frequency_squared_ratio[pm])
    assert np.allclose(small.peak_frequency_ratio[pm], free, rtol=2e-3)
    assert np.allclose(small.final_speed_ratio[pm], small.speed_ratio, rtol=1e-4)


def test_dataset_round_trip_and_figure(small, tmp_path):
    ds = small.to_dataset()
    assert ds["amplitude"].dims == ("model", "speed_ratio", "frequency")
    assert ds["frequency"].attrs["units"] == "1" and ds["frequency_hz"].attrs["units"] == "Hz"
    path = write_netcdf(tmp_path / "c.nc", ds)
    back = xr.open_dataset(path, engine="h5netcdf")
    np.testing.assert_allclose(back["amplitude"].values, small.amplitude)
    back.close()
    save_figure(waterfall(small, "CM"), tmp_path / "w")
    svg = (tmp_path / "w.svg").read_text()
    # omega_n = k_1^2 sqrt(EI / (rho l^4)) with k_1 = 1.875104 (Table 2): 163.79 rad/s, 26.07 Hz
    wn = 1.875104**2 * (75.0 / (1.35 * 0.4**4)) ** 0.5
    assert small.omega_n == pytest.approx(wn, rel=1e-6)
    assert f"$f_n$ = {wn / (2 * np.pi):.4g} Hz, $\\omega_n$ = {wn:.4g} rad/s" in svg
    assert "<!-- diverged run (1 of 3) -->" in svg  # CM at Omega = 1.3 is in the legend
    assert "<!-- free hub, linear -->" in svg and "<!-- held hub, eq. 37 -->" in svg


def test_progress_and_bad_input():
    calls = []
    cascade("PM", 1, [0.5], duration=0.5, progress=lambda d, n: calls.append((d, n)))
    assert calls == [(1, 1)]
    with pytest.raises(rotbeam.InputError, match="model"):
        cascade(["XM"], 1, [0.5])
    with pytest.raises(rotbeam.InputError, match="speed_ratios"):
        cascade(["PM"], 1, [])


def test_cli_simulate_json():
    res = CliRunner().invoke(
        cli,
        [
            "simulate",
            "--model",
            "PM",
            "--mode",
            "1",
            "--target-speed-ratio",
            "0.5",
            "--duration",
            "10",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    payload = json.loads(res.output)
    for key in (
        "final_speed_ratio",
        "vibration_frequency_ratio",
        "tip_amplitude",
        "energy_drift",
        "status",
    ):
        assert key in payload
    assert payload["status"] == "ok"
    assert payload["vibration_frequency_ratio"] == pytest.approx(2.7496, abs=2e-4)
    assert payload["final_speed_ratio"] == pytest.approx(0.5, rel=1e-4)


def test_cli_cascade_writes_data_and_figure(tmp_path):
    res = CliRunner().invoke(
        cli,
        [
            "cascade",
            "--model",
            "PM",
            "--mode",
            "1",
            "--speed-ratios",
            "0.1:1.5:3",
            "--duration",
            "2",
            "--out",
            str(tmp_path),
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    names = {p.name for p in tmp_path.iterdir()}
    assert {
        "cascade_mode1.nc",
        "cascade_mode1_peaks.csv",
        "cascade_mode1_PM.png",
        "cascade_mode1_PM.svg",
    } <= names


def test_cli_bad_input_is_one_line_exit_2():
    res = CliRunner().invoke(cli, ["simulate", "--target-speed-ratio", "-1", "--json"])
    assert res.exit_code == 2
    assert "target_speed_ratio" in res.output
