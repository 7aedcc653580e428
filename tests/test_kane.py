"""Kane, Ryan & Banerjee (1987) spin-up: the exact beam pinned, the reduced models against it.

Converged exact-beam values (docs/kane.md, convergence table): 16 ANCF elements
(32 change them by < 1e-6 m), time steps 2.5 and 1.25 ms Richardson-extrapolated
(second order: successive differences fall by 4.0), generalized alpha
rho_inf = 0.9, Newton tolerance 1e-8.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import rotbeam
from rotbeam.models.nmode import multimode_model
from rotbeam.simulation import SimulationOptions, prescribed_motion

KANE = rotbeam.load_beam(Path(__file__).resolve().parents[1] / "examples" / "kane.toml")
W, T_S = 6.0, 15.0
# t (s) -> converged hub-frame tip deflection (m) of the exact beam
EXACT = {5.0: -0.468442, 7.5: -0.559039, 10.0: -0.362764, 15.0: 0.001290}
EXACT_MIN = -0.57378  # at t = 6.75 s


def _exact(elements: int, time_step: float, duration: float = 20.0):
    pytest.importorskip("exudyn")
    from rotbeam.reference.prescribed import SpinUpOptions, prescribed_spin_up

    r = prescribed_spin_up(
        KANE,
        final_speed=W,
        ramp_time=T_S,
        duration=duration,
        sample_interval=0.05,
        options=SpinUpOptions(elements=elements, time_step=time_step),
    )
    assert r.success, r.message
    return r


def test_kane_beam_file():
    assert KANE.axial_rigidity == 2.8e7 and KANE.hub_radius == 0.0
    assert KANE.mean_mass_per_length * KANE.length == pytest.approx(12.0)


def test_exact_beam_tip_deflection_coarse():
    """8 elements, 10 ms: within the discretisation error of the table (<= 1.1e-3 m)."""
    r = _exact(8, 0.01, duration=10.0)
    for t, value in EXACT.items():
        if t <= 10.0:
            assert float(r.at(t)) == pytest.approx(value, abs=1.5e-3), t
    assert r.tip_deflection_m.min() == pytest.approx(EXACT_MIN, abs=1e-3)
    assert r.theta_dot[-1] == pytest.approx(
        W * (10.0 - 15.0 / (2 * math.pi) * math.sin(2 * math.pi * 10.0 / 15.0)) / 15.0, rel=1e-6
    )


@pytest.mark.slow
def test_exact_beam_converges_second_order_in_time_and_fast_in_elements():
    dts = (0.01, 0.005, 0.0025)
    runs = [_exact(16, dt) for dt in dts]
    tip = np.array([[float(r.at(t)) for t in EXACT] for r in runs])
    d1, d2 = np.abs(tip[0] - tip[1]), np.abs(tip[1] - tip[2])
    order = np.log2(d1[:3] / d2[:3])
    assert np.all(order > 1.6), order
    rich = tip[2] + (tip[2] - tip[1]) / 3.0
    np.testing.assert_allclose(rich, list(EXACT.values()), atol=4e-5)
    coarse = [float(_exact(el, 0.005).at(10.0)) for el in (4, 8)]
    fine = float(runs[1].at(10.0))
    assert abs(coarse[1] - fine) < abs(coarse[0] - fine) / 8.0


@pytest.mark.parametrize(
    ("name", "n_modes", "low", "high"),
    [
        ("KM", 4, 0.0, 4e-4),  # converges on the exact beam: 2.6e-4 m (4), 1.2e-4 m (6)
        ("KM", 6, 0.0, 1.5e-4),
        ("PM", 4, 1e-3, 2e-3),  # lacks the shortening's inertia: stays 1.5 mm off
        ("KPM", 4, 0.1, 0.4),  # keeps the shortening twice: 0.22 m too stiff
    ],
)
def test_reduced_models_against_the_exact_beam(name, n_modes, low, high):
    r = prescribed_motion(
        multimode_model(name, n_modes, KANE),
        final_speed=W,
        ramp_time=T_S,
        duration=20.0,
        options=SimulationOptions(sample_rate=20.0),
    )
    assert r.status == "ok" and r.work_balance_drift < 1e-8 and r.energy_drift < 1e-8
    err = max(abs(float(np.interp(t, r.time, r.tip_deflection_m)) - v) for t, v in EXACT.items())
    assert low < err < high


def test_cm_diverges():
    r = prescribed_motion(
        multimode_model("CM", 4, KANE), final_speed=W, ramp_time=T_S, duration=20.0
    )
    assert r.status == "statically_unstable"
    assert 8.0 < r.time_reached < 10.0


def test_cli_kane_json_keys():
    from click.testing import CliRunner

    from rotbeam.cli import cli

    beam = Path(__file__).resolve().parents[1] / "examples" / "kane.toml"
    res = CliRunner().invoke(
        cli,
        [
            "simulate",
            "--beam",
            str(beam),
            "--model",
            "KM",
            "--n-modes",
            "4",
            "--hub",
            "prescribed",
            "--ramp-time",
            "15",
            "--final-speed",
            "6",
            "--duration",
            "20",
            "--sample-interval",
            "0.05",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["status"] == "ok" and len(out["t"]) == len(out["tip_deflection_m"]) == 401
    assert out["tip_deflection_m"][200] == pytest.approx(EXACT[10.0], abs=1.5e-3)


def test_cli_reference_spin_up_json_keys():
    pytest.importorskip("exudyn")
    from click.testing import CliRunner

    from rotbeam.cli import cli

    beam = Path(__file__).resolve().parents[1] / "examples" / "kane.toml"
    res = CliRunner().invoke(
        cli,
        [
            "reference",
            "--beam",
            str(beam),
            "--prescribed-spin-up",
            "--ramp-time",
            "15",
            "--final-speed",
            "6",
            "--duration",
            "2",
            "--sample-interval",
            "0.05",
            "--elements",
            "4",
            "--time-step",
            "0.01",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output[res.output.index("{") :])
    assert out["status"] == "ok" and len(out["t"]) == len(out["tip_deflection_m"]) == 41
    assert out["t"][-1] == pytest.approx(2.0) and out["elements"] == 4
    bad = CliRunner().invoke(cli, ["reference", "--beam", str(beam), "--prescribed-spin-up"])
    assert bad.exit_code == 2 and "ramp-time" in bad.output


def test_axial_stiffness_key_is_optional_and_validated(tmp_path):
    text = rotbeam.beam_toml(KANE)
    assert "axial_stiffness = 28000000.0" in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("28000000.0", "-1.0"))
    with pytest.raises(rotbeam.InputError, match=r"beam\.axial_stiffness: must be in \[0\.001, "):
        rotbeam.load_beam(bad)
    # stamps of older beams unchanged
    assert "axial_stiffness" not in rotbeam.TABLE2.beam_parameters()
