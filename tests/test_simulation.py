"""Spin-up and prescribed-motion simulation: invariants, accuracy, failure as data."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

import rotbeam
from rotbeam.simulation import (
    SimulationOptions,
    SineSquaredPulse,
    prescribed_motion,
    simulate,
    spin_up,
)

FULL = os.environ.get("ROTBEAM_FULL") == "1"


@pytest.fixture(scope="module")
def pm1() -> rotbeam.HubBeamModel:
    return rotbeam.hub_beam_model("PM", 1)


@pytest.fixture(scope="module")
def pm_run(pm1):
    """The issue's reference run: PM, mode 1, Omega = 0.5, 10 s, default options."""
    return spin_up(pm1, 0.5, duration=10.0)


def test_invariants_drift_below_1e8_over_10s(pm_run):
    assert pm_run.status == "ok"
    assert pm_run.time_reached == pytest.approx(10.0)
    assert pm_run.energy_drift < 1e-8
    assert pm_run.angular_momentum_drift < 1e-8


def test_free_hub_frequency_is_the_coupled_linear_one(pm1, pm_run):
    # A free-hub spin-up of PM at Omega = 0.5 vibrates at 2.750 omega_1, not at the
    # held-hub 1.048 of eq. (37) (docs/theory.md, "Free hub versus held speed").
    free = rotbeam.linear_frequencies(pm1, [pm_run.final_speed_ratio], hub="free")
    held = rotbeam.linear_frequencies(pm1, [pm_run.final_speed_ratio], hub="held")
    measured = pm_run.spectrum().peak_frequency_ratio
    assert pm_run.peak_deflection < 0.01  # small amplitude: the linear limit applies
    assert measured == pytest.approx(free.frequency_ratio[0], rel=1e-4)
    assert measured == pytest.approx(2.750, abs=5e-4)
    assert measured > 2.5 * held.frequency_ratio[0]


def test_prescribed_speed_frequency_is_the_held_linear_one(pm1):
    r = prescribed_motion(pm1, 0.5, duration=10.0, initial_deflection=1e-3)
    assert r.status == "ok" and r.hub == "prescribed"
    held = rotbeam.linear_frequencies(pm1, [0.5], hub="held").frequency_ratio[0]
    assert r.spectrum().peak_frequency_ratio == pytest.approx(held, rel=1e-4)
    assert r.spectrum().peak_amplitude == pytest.approx(1e-3, rel=1e-3)
    assert r.energy_drift < 1e-8  # Jacobi integral of the q equation at held speed
    assert r.angular_momentum_drift is None


def test_prescribed_smooth_spin_up_profile(pm1):
    ts = 0.2
    r = prescribed_motion(pm1, 0.8, duration=1.0, ramp_time=ts)
    w = 0.8 * pm1.coefficients.omega_n
    t = r.time
    ramp = t < ts
    theta = w / ts * (t**2 / 2 + (ts / (2 * np.pi)) ** 2 * (np.cos(2 * np.pi * t / ts) - 1))
    assert np.allclose(r.theta[ramp], theta[ramp], rtol=1e-8, atol=1e-9)
    assert np.allclose(r.theta_dot[~ramp], w, rtol=1e-9)
    assert r.status == "ok" and r.energy_drift < 1e-8
    assert r.peak_deflection > 0  # the ramp excites the beam through beta_3


@pytest.mark.parametrize("model, speed", [("CM", 0.5), ("PM", 0.5), ("KM", 1.0), ("KPM", 1.5)])
def test_target_speed_reached(model, speed):
    r = spin_up(rotbeam.hub_beam_model(model, 1), speed, duration=2.0)
    assert r.status == "ok", r.message
    assert abs(r.speed_error) < 1e-4
    assert r.energy_drift < 1e-8 and r.angular_momentum_drift < 1e-8


def test_results_unchanged_when_tolerances_tightened_tenfold(pm1):
    base = SimulationOptions()
    tight = SimulationOptions(rtol=base.rtol / 10, atol=base.atol / 10)
    a = spin_up(pm1, 0.7, duration=3.0, options=base)
    b = spin_up(pm1, 0.7, duration=3.0, options=tight)
    assert b.steps > a.steps
    sa, sb = a.to_dict(), b.to_dict()
    # reported digits: 6 significant for frequencies and speeds, 4 for amplitudes
    for key in ("vibration_frequency_ratio", "final_speed_ratio"):
        assert f"{sa[key]:.6g}" == f"{sb[key]:.6g}"
    assert f"{sa['tip_amplitude']:.4g}" == f"{sb['tip_amplitude']:.4g}"
    assert np.max(np.abs(a.q - b.q)) < 1e-6 * np.max(np.abs(a.q))


def test_cm_above_critical_speed_is_detected_as_static_instability():
    cm = rotbeam.hub_beam_model("CM", 1)
    r = spin_up(cm, 1.3, duration=10.0)
    assert r.status == "statically_unstable"
    assert 0.0 < r.time_reached < 1.0
    assert f"{r.time_reached:.6g}" in r.message
    assert r.spectrum() is None
    assert r.q.size > 0 and np.all(np.isfinite(r.q)) and np.all(np.isfinite(r.theta_dot))
    assert abs(r.q[-1]) < 2 * SimulationOptions().deflection_limit  # stopped right after
    assert r.to_dict()["vibration_frequency_ratio"] is None


def test_failure_is_data_and_names_the_time():
    r = spin_up(
        rotbeam.hub_beam_model("PM", 1), 0.5, duration=1.0, options=SimulationOptions(max_steps=50)
    )
    assert r.status == "failed"
    assert "max_steps" in r.message and f"{r.time_reached:.6g}" in r.message
    assert r.time_reached < 1.0


def test_compiled_kernel_takes_scipys_dop853_steps(pm1):
    pulse = SineSquaredPulse(80.0, 0.06)
    fast = simulate(pm1, pulse, duration=0.3)
    slow = simulate(pm1, lambda t: pulse(t), duration=0.3, torque_end=0.06)
    assert fast.status == slow.status == "ok"
    n = min(fast.q.size, slow.q.size)
    assert np.max(np.abs(fast.q[:n] - slow.q[:n])) < 1e-9
    assert np.max(np.abs(fast.theta_dot[:n] - slow.theta_dot[:n])) < 1e-7
    assert fast.final_speed_ratio == pytest.approx(slow.final_speed_ratio, rel=1e-9)


def test_user_torque_shape_reaches_the_target(pm1):
    tau = 0.08

    def shape(t):
        return math.sin(math.pi * t / tau) ** 4 if t < tau else 0.0

    r = spin_up(pm1, 0.4, duration=0.5, pulse_duration=tau, torque_shape=shape)
    assert r.status == "ok", r.message
    assert abs(r.speed_error) < 1e-4
    assert r.energy_drift < 1e-8


def test_results_hold_no_nan(pm_run):
    for arr in (pm_run.time, pm_run.theta, pm_run.q, pm_run.theta_dot, pm_run.q_dot):
        assert np.all(np.isfinite(arr))
    assert pm_run.time[0] == 0.0 and 10.0 - pm_run.sample_interval < pm_run.time[-1] <= 10.0
    assert pm_run.nfev > 12 * pm_run.steps


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(target_speed_ratio=-0.1), "target_speed_ratio"),
        (dict(target_speed_ratio=0.5, duration=0.01), "duration"),
        (dict(target_speed_ratio=0.5, pulse_duration=0.0), "pulse_duration"),
        (dict(target_speed_ratio="fast"), "target_speed_ratio"),
    ],
)
def test_bad_spin_up_input(pm1, kwargs, field):
    with pytest.raises(rotbeam.InputError, match=field):
        spin_up(pm1, **kwargs)


def test_bad_options_and_model():
    with pytest.raises(rotbeam.InputError, match="rtol"):
        SimulationOptions(rtol=0.0)
    with pytest.raises(rotbeam.InputError, match="rtoll"):
        SimulationOptions.from_mapping({"rtoll": 1e-9})
    with pytest.raises(rotbeam.InputError, match="model"):
        spin_up("PM", 0.5)
    with pytest.raises(rotbeam.InputError, match="initial_deflection"):
        prescribed_motion(rotbeam.hub_beam_model("PM", 1), 0.5)
    with pytest.raises(TypeError):
        SimulationOptions(1e-9)  # keyword-only


@pytest.mark.slow
@pytest.mark.skipif(not FULL, reason="exhaustive; set ROTBEAM_FULL=1")
@pytest.mark.parametrize("mode", [1, 2, 3])
@pytest.mark.parametrize("model", ["CM", "PM", "KM", "KPM"])
def test_all_models_and_modes_full(model, mode):
    m = rotbeam.hub_beam_model(model, mode)
    r = spin_up(m, 0.5, duration=10.0)
    assert r.status == "ok", r.message
    assert abs(r.speed_error) < 1e-4
    assert r.energy_drift < 1e-8 and r.angular_momentum_drift < 1e-8
    free = rotbeam.linear_frequencies(m, [r.final_speed_ratio], hub="free").frequency_ratio[0]
    assert r.spectrum().peak_frequency_ratio == pytest.approx(free, rel=2e-3)


def test_modes_2_and_3_reduced():
    for mode in (2, 3):
        r = spin_up(rotbeam.hub_beam_model("PM", mode), 0.5, duration=0.5)
        assert r.status == "ok", r.message
        assert abs(r.speed_error) < 1e-4
        assert r.energy_drift < 1e-8
