"""`rotbeam coefficients` and `rotbeam linear`: JSON shapes, values, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "rotbeam", *args], capture_output=True, text=True, timeout=120
    )


def test_coefficients_json():
    out = run("coefficients", "--mode", "1", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {f"beta{i}" for i in range(1, 14)} | {"k", "omega_n_rad_s"} <= set(data)
    assert data["omega_n_rad_s"] == pytest.approx(163.79, abs=0.005)
    assert data["natural_frequency_hz"] == pytest.approx(
        163.79 / (2 * 3.141592653589793), abs=0.001
    )
    assert data["beta7"] == pytest.approx(0.34742, abs=5e-6)


def test_coefficients_table():
    out = run("coefficients", "--mode", "2")
    assert out.returncode == 0, out.stderr
    printed = {
        name: float(value)
        for name, value in (ln.split() for ln in out.stdout.splitlines()[1:] if ln.strip())
    }
    assert list(printed) == [f"beta_{i}" for i in range(1, 14)]
    k = 4.694091132974175  # second root of cos k cosh k = -1
    # identities of a tip-normalised clamped-free mode: int phi^2 = 1/4,
    # int phi''^2 = k^4 int phi^2; beta_7 = beta_9 (PM and KM share the linear stiffening)
    assert printed["beta_4"] == pytest.approx(0.25, rel=1e-11)
    assert printed["beta_5"] == pytest.approx(k**4 / 4, rel=1e-9)
    assert printed["beta_7"] == pytest.approx(printed["beta_9"], rel=1e-11)
    head = out.stdout.splitlines()[0]
    # omega_n = k^2 sqrt(EI / (rho l^4)), Table 2
    assert f"omega_n = {k**2 * (75 / (1.35 * 0.4**4)) ** 0.5:.4f} rad/s" in head
    data = json.loads(run("coefficients", "--mode", "2", "--json").stdout)
    for i in range(1, 14):  # the table prints the same numbers as the JSON, 12 digits
        assert printed[f"beta_{i}"] == pytest.approx(data[f"beta{i}"], rel=1e-11)


@pytest.mark.parametrize(("model", "ratio"), [("KPM", 1.667), ("PM", 1.179), ("KM", 1.179)])
def test_linear_json(model, ratio):
    out = run("linear", "--model", model, "--mode", "1", "--speed-ratio", "1", "--json")
    data = json.loads(out.stdout)
    assert data["model"] == model and data["mode"] == 1
    (point,) = data["points"]
    assert point["stable"] is True
    assert round(point["frequency_ratio"], 3) == ratio


def test_linear_cm_unstable_and_several_speeds():
    out = run(
        "linear", "--model", "CM", "--mode", "1", "--speed-ratio", "0", "0.5", "1", "1.5", "--json"
    )
    data = json.loads(out.stdout)
    assert [p["speed_ratio"] for p in data["points"]] == [0, 0.5, 1, 1.5]
    assert [p["stable"] for p in data["points"]] == [True, True, False, False]
    assert data["points"][2]["frequency_ratio"] is None
    assert data["critical_speed_ratio"] == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("coefficients", "--mode", "0"), "--mode"),
        (("linear", "--model", "XX"), "--model"),
        (("linear", "--speed-ratio", "-1"), "speed-ratio"),
        (("coefficients", "--beam", "/nonexistent.toml"), "beam file"),
    ],
)
def test_bad_input_one_line_exit_2(args, needle):
    out = run(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in out.stderr


def test_bad_beam_file(tmp_path):
    path = tmp_path / "beam.toml"
    path.write_text(
        "[beam]\nlength = 0.4\nflexural_rigidity = 75\nmass_per_length = 1.35\n"
        "[hub]\nradius = 0.05\nmass = -3\n"
    )
    out = run("linear", "--beam", str(path), "--json")
    assert out.returncode == 2 and out.stderr.strip() == (
        "rotbeam: error: hub.mass: must be in [0, 1e+07] kg, got -3"
    )


def test_linear_n_modes():
    """Mode 2 of the 8-mode PM model at Omega = 1 (exact rotating beam: 2.7173)."""
    out = run(
        "linear", "--model", "PM", "--mode", "2", "--n-modes", "8", "--speed-ratio", "1", "--json"
    )
    data = json.loads(out.stdout)
    assert data["n_modes"] == 8 and data["mode"] == 2
    assert data["points"][0]["frequency_ratio"] == pytest.approx(2.7173, rel=1e-3)
    single = json.loads(
        run("linear", "--model", "PM", "--mode", "2", "--speed-ratio", "1", "--json").stdout
    )
    assert single["points"][0]["frequency_ratio"] > data["points"][0]["frequency_ratio"]
    bad = run("linear", "--mode", "5", "--n-modes", "4")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1
