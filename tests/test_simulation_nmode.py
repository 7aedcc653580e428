"""N-mode time simulation: the equations against independent forms, N = 1 against the
single-mode kernel, invariants, and the free-hub linearisation against spin-up spectra."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import rotbeam
from rotbeam.models.linear import multimode_linear_frequencies
from rotbeam.models.nmode import multimode_model
from rotbeam.simulation import prescribed_motion, spin_up
from rotbeam.simulation._nmode import nmode_parameters, nmode_rhs_into, workspace_size

LIGHT_HUB = rotbeam.Blade.uniform(
    length=10.0, flexural_rigidity=14000.0, mass_per_length=1.2, hub_radius=0.0, hub_mass=0.0
)


def _kernel_rhs(model, y, *, prescribed=False, th_d=0.0, th_dd=0.0, torque=0.0):
    n = model.n_modes
    K = np.zeros((16, y.size))
    nmode_rhs_into(
        prescribed,
        0.0,
        y,
        nmode_parameters(model),
        th_d,
        th_dd,
        torque,
        K,
        0,
        np.zeros(workspace_size(n)),
    )
    return K[0]


def _lagrangian(model, x, xd):
    """L of the N-mode module docstring, in plain NumPy (units m_b l^2 / 2)."""
    c = model.coefficients
    q, th_d, qd = x[1:], xd[0], xd[1:]
    a = c.beta1 + q @ model.c2 @ q + np.einsum("ijkl,i,j,k,l", model.c4, q, q, q, q)
    b = c["beta3"] + np.einsum("ijk,j,k->i", c["beta12"], q, q)
    m = c["beta4"] + np.einsum("ijkl,j,l->ik", c["beta13"], q, q)
    v = c.beta_squared * (q @ c["beta5"] @ q + np.einsum("ijkl,i,j,k,l", c["beta6"], q, q, q, q))
    return a * th_d**2 + th_d * (b @ qd) + qd @ m @ qd - v


def test_coupled_rhs_is_lagrange_equations_by_finite_differences():
    """Euler-Lagrange equations of L, differentiated numerically, for KPM with 3 modes
    (every tensor present), a free hub and a torque."""
    model = multimode_model("KPM", 3)
    n = 3
    rng = np.random.default_rng(7)
    x = np.concatenate([[0.3], 0.08 * rng.normal(size=n)])
    xd = np.concatenate([[40.0], 3.0 * rng.normal(size=n)])
    torque = 2.5
    dim = n + 1
    eye = np.eye(dim)

    def d(fun, z, h):
        """Central differences: exact for L's quadratic velocity dependence (h = 1),
        O(h^2) in the positions (L is a quartic in q)."""
        return np.array([(fun(z + h * e) - fun(z - h * e)) / (2 * h) for e in eye])

    def p_of(xx, vv):  # dL/dxd
        return d(lambda w: _lagrangian(model, xx, w), vv, 1.0)

    mass = d(lambda w: p_of(x, w), xd, 1.0).T
    dpdx = d(lambda w: p_of(w, xd), x, 1e-4).T
    dldx = d(lambda w: _lagrangian(model, w, xd), x, 1e-4)
    force = dldx - dpdx @ xd
    force[0] += 2.0 / model.beam.inertia_scale * torque
    expect = np.linalg.solve(mass, force)
    y = np.concatenate([x, xd, [0.0]])
    f = _kernel_rhs(model, y, torque=torque)
    np.testing.assert_allclose(f[:dim], xd, rtol=0, atol=0)
    np.testing.assert_allclose(
        f[dim : 2 * dim], expect, rtol=1e-6, atol=1e-7 * np.abs(expect).max()
    )
    # the hub work rate is the torque's power
    assert f[-1] == pytest.approx(2.0 / model.beam.inertia_scale * torque * xd[0], rel=1e-14)


@pytest.mark.parametrize("name", ["PM", "KM"])
def test_prescribed_constant_speed_rhs_is_the_held_speed_form(name):
    """The q rows at held speed against the einsum form of rotbeam.models.nmode."""
    model = multimode_model(name, 4)
    beta = math.sqrt(model.beam.beta_squared)
    lam = 3.0
    rng = np.random.default_rng(3)
    q, qd = 0.05 * rng.normal(size=4), 0.05 * beta * rng.normal(size=4)
    y = np.concatenate([[0.0], q, [lam * beta], qd, [0.0]])
    f = _kernel_rhs(model, y, prescribed=True, th_d=lam * beta)
    from rotbeam.response.timeint import polynomial_rhs

    k2 = model.coefficients.k[0] ** 2
    rhs = polynomial_rhs(model.held_speed(lam / k2), time_scale=k2)
    ref = rhs(0.0, np.concatenate([q, qd / beta]))[4:] * beta**2
    np.testing.assert_allclose(f[6:10], ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())


@pytest.mark.parametrize("name", list(rotbeam.VARIANTS))
def test_one_mode_reproduces_the_single_mode_kernel(name):
    """N = 1 takes the single-mode kernel's steps in a spin-up: results equal to round-off
    (both models have bit-identical coefficients: one quadrature makes them)."""
    speed = 0.5 if name == "CM" else 1.2
    a = spin_up(rotbeam.hub_beam_model(name, 1), speed, duration=2.0)
    b = spin_up(multimode_model(name, 1), speed, duration=2.0)
    assert a.status == b.status == "ok"
    assert a.steps == b.steps and a.nfev == b.nfev
    assert np.max(np.abs(a.q - b.q)) < 1e-13
    assert np.max(np.abs(a.theta - b.theta)) < 1e-10
    assert b.final_speed_ratio == pytest.approx(a.final_speed_ratio, rel=1e-12)


@pytest.mark.parametrize("name", list(rotbeam.VARIANTS))
def test_one_mode_right_hand_sides_are_the_single_mode_kernels(name):
    """The N-mode kernel at N = 1 evaluates eq. (36) as the single-mode kernel does, free hub
    and prescribed hub, at random states: the same equations to round-off."""
    from rotbeam.simulation._single import COUPLED, PRESCRIBED, model_parameters, rhs_into

    single, one = rotbeam.hub_beam_model(name, 1), multimode_model(name, 1)
    p = tuple(model_parameters(single))
    rng = np.random.default_rng(11)
    for _ in range(20):
        q, qd = 0.2 * rng.normal(), 300.0 * rng.normal()
        th_d = 200.0 * rng.uniform(0.1, 1.5)
        K = np.zeros((1, 4))
        y = np.array([0.0, q, th_d, qd])
        rhs_into(COUPLED, 10.0, y, p, (0.0, 0.0, 0.0), K, 0)  # pulse over: no torque
        f = _kernel_rhs(one, np.array([0.0, q, th_d, qd, 0.0]))
        np.testing.assert_allclose(f[2:4], K[0, 2:4], rtol=1e-13, atol=1e-13 * abs(K[0, 3]))
        rhs_into(PRESCRIBED, 10.0, y, p, (th_d, 0.0, 0.0), K, 0)  # ramp over: speed held
        f = _kernel_rhs(one, np.array([0.0, q, th_d, qd, 0.0]), prescribed=True, th_d=th_d)
        assert f[3] == pytest.approx(K[0, 3], rel=1e-13, abs=1e-13 * abs(K[0, 3]))


@pytest.mark.parametrize("name", list(rotbeam.VARIANTS))
def test_one_mode_prescribed_motion_agrees_with_the_single_mode_kernel(name):
    """The prescribed spin-up of N = 1 and of the single-mode kernel: the same equations
    (previous test), integrated by two arithmetic orderings. The adaptive step controller
    amplifies round-off here: a 2-ulp change of beta_5 alone turns KPM's 948 steps into 949
    and moves q(end) by 1.3e-9 relative, so the trajectories are held to that scale."""
    a = prescribed_motion(rotbeam.hub_beam_model(name, 1), 0.8, duration=2.0, ramp_time=0.5)
    b = prescribed_motion(multimode_model(name, 1), 0.8, duration=2.0, ramp_time=0.5)
    assert a.status == b.status == "ok"
    assert abs(a.steps - b.steps) <= 0.01 * a.steps
    assert np.max(np.abs(a.q - b.q)) < 1e-9 * np.max(np.abs(a.q))


def test_free_hub_invariants_and_energy_balance_with_six_modes():
    """Energy (with the pulse's work) and angular momentum of a 6-mode spin-up."""
    r = spin_up(multimode_model("KM", 6, LIGHT_HUB), 0.3, duration=5.0)
    assert r.status == "ok", r.message
    assert r.n_modes == 6 and r.modal.shape == (r.time.size, 6)
    np.testing.assert_allclose(r.q, r.modal.sum(axis=1), rtol=0, atol=0)
    assert r.energy_drift < 1e-8
    assert r.angular_momentum_drift < 1e-8
    assert r.work_balance_drift < 1e-8
    assert abs(r.speed_error) < 1e-4


def test_prescribed_ramp_energy_balance_with_ten_modes():
    """Hub work of the prescribed ramp balances the energy; Jacobi integral after it."""
    beam = LIGHT_HUB
    r = prescribed_motion(
        multimode_model("KPM", 10, beam), final_speed=6.0, ramp_time=1.0, duration=1.5
    )
    assert r.status == "ok", r.message
    assert r.work_balance_drift < 1e-8
    assert r.energy_drift < 1e-8
    assert r.theta_dot[-1] == pytest.approx(6.0, rel=1e-12)


def test_spin_up_spectrum_is_the_nmode_free_hub_frequency():
    """FFT peak of a 3-mode spin-up = the 3-mode free-hub linearisation (not the held one)."""
    r = spin_up(multimode_model("PM", 3), 0.5, duration=10.0)
    assert r.status == "ok" and r.peak_deflection < 0.01
    free = multimode_linear_frequencies("PM", 3, [r.final_speed_ratio], hub="free")
    held = multimode_linear_frequencies("PM", 3, [r.final_speed_ratio], hub="held")
    measured = r.spectrum().peak_frequency_ratio
    assert measured == pytest.approx(free.frequency_ratio[0, 0], rel=2e-4)
    assert measured > 2.0 * held.frequency_ratio[0, 0]


def test_free_hub_linearisation_one_mode_is_the_single_mode_one():
    single = rotbeam.linear_frequencies(
        rotbeam.hub_beam_model("KM", 1), [0.0, 0.5, 1.0], hub="free"
    )
    multi = multimode_linear_frequencies("KM", 1, [0.0, 0.5, 1.0], hub="free")
    np.testing.assert_allclose(
        multi.frequency_squared_ratio[:, 0], single.frequency_squared_ratio, rtol=1e-12
    )


def test_free_hub_linearisation_converges_in_modes():
    """Adding modes lowers the free-hub frequency (Rayleigh-Ritz) and converges."""
    f = [
        multimode_linear_frequencies("KM", n, [1.0], hub="free").frequency_ratio[0, 0]
        for n in (1, 2, 4, 8, 12)
    ]
    assert all(b <= a + 1e-12 for a, b in zip(f, f[1:]))
    assert abs(f[-1] - f[-2]) < 1e-3 * abs(f[0] - f[-1])


def test_free_hub_linearisation_matches_the_exact_beam():
    """A cheap exact-beam point: Omega = 0.5, 8 ANCF elements, small amplitude."""
    pytest.importorskip("exudyn")
    from rotbeam.reference import ReferenceOptions, reference_frequency

    r = reference_frequency(
        1,
        0.5,
        1e-3,
        options=ReferenceOptions(elements=8, free_hub=True, periods=3.0, steps_per_period=400),
    )
    assert r.success, r.message
    n_mode = multimode_linear_frequencies("PM", 8, [0.5], hub="free").frequency_ratio[0, 0]
    one = multimode_linear_frequencies("PM", 1, [0.5], hub="free").frequency_ratio[0, 0]
    assert abs(n_mode / r.frequency_ratio - 1) < 2e-3
    assert abs(one / r.frequency_ratio - 1) > 5 * abs(n_mode / r.frequency_ratio - 1)


def test_user_torque_with_n_modes_runs_on_scipy_and_matches_the_kernel():
    """A user torque shape equal to the default sin^2 pulse: SciPy's DOP853 on the
    SciPy path lands on the kernel's result (same target speed, same invariants)."""
    model = multimode_model("KM", 3)
    ref = spin_up(model, 0.5, duration=3.0)
    tau = ref.pulse_end
    user = spin_up(
        model,
        0.5,
        duration=3.0,
        torque_shape=lambda t: math.sin(math.pi * t / tau) ** 2 if t < tau else 0.0,
    )
    assert ref.status == user.status == "ok", user.message
    assert user.n_modes == 3 and user.modal.shape == ref.modal.shape
    assert abs(user.speed_error) < 1e-4
    assert user.final_speed_ratio == pytest.approx(ref.final_speed_ratio, rel=1e-6)
    scale = np.max(np.abs(ref.q))
    assert np.max(np.abs(user.q - ref.q)) < 1e-5 * scale
    assert user.energy_drift < 1e-7 and user.angular_momentum_drift < 1e-7
    assert user.work_balance_drift < 1e-7


def test_n_mode_bad_mode_and_torque_shape_are_input_errors():
    with pytest.raises(rotbeam.InputError, match="torque_shape"):
        spin_up(multimode_model("PM", 2), 0.5, duration=1.0, torque_shape=3.0)
    with pytest.raises(rotbeam.InputError, match="mode"):
        spin_up(multimode_model("PM", 2), 0.5, mode=3)


def test_cli_simulate_and_linear_with_n_modes():
    from click.testing import CliRunner

    from rotbeam.cli import cli as main

    runner = CliRunner()
    res = runner.invoke(
        main,
        [
            "simulate",
            "--model",
            "KM",
            "--n-modes",
            "2",
            "--target-speed-ratio",
            "0.5",
            "--duration",
            "2",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["status"] == "ok" and out["n_modes"] == 2
    assert out["energy_drift"] < 1e-8 and out["work_balance_drift"] < 1e-8
    res = runner.invoke(
        main, ["linear", "--model", "KM", "--hub", "free", "--n-modes", "4", "0.5", "--json"]
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    expect = multimode_linear_frequencies("KM", 4, [0.5], hub="free").frequency_ratio[0, 0]
    assert out["hub"] == "free" and out["points"][0]["frequency_ratio"] == pytest.approx(expect)


def test_cli_final_speed_and_rpm_agree(tmp_path):
    from click.testing import CliRunner

    from rotbeam.cli import cli as main

    beam = tmp_path / "b.toml"
    beam.write_text(LIGHT_HUB.to_toml())
    common = [
        "simulate",
        "--beam",
        str(beam),
        "--model",
        "KM",
        "--n-modes",
        "2",
        "--hub",
        "prescribed",
        "--ramp-time",
        "1",
        "--duration",
        "1.5",
        "--sample-interval",
        "0.05",
        "--json",
    ]
    runner = CliRunner()
    a = json.loads(runner.invoke(main, common + ["--final-speed", "3"]).output)
    b = json.loads(runner.invoke(main, common + ["--rpm", str(3 * 60 / (2 * math.pi))]).output)
    assert a["status"] == "ok" and len(a["t"]) == 31
    assert a["t"][-1] == pytest.approx(1.5)
    np.testing.assert_allclose(a["tip_deflection_m"], b["tip_deflection_m"], rtol=1e-9, atol=1e-12)
    res = runner.invoke(main, common + ["--final-speed", "3", "--rpm", "10"])
    assert res.exit_code == 2 and "rpm" in res.output


def test_cli_cascade_with_n_modes_and_netcdf(tmp_path):
    import xarray as xr
    from click.testing import CliRunner

    from rotbeam.cli import cli as main

    res = CliRunner().invoke(
        main,
        [
            "cascade",
            "--model",
            "KM",
            "--n-modes",
            "2",
            "--speed-ratios",
            "0.3,0.6",
            "--duration",
            "1.5",
            "--out",
            str(tmp_path),
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output[res.output.index("{") :])
    assert out["n_modes"] == 2 and out["status"]["KM"] == ["ok", "ok"]
    free = multimode_linear_frequencies("KM", 2, [0.3, 0.6], hub="free").frequency_ratio[:, 0]
    np.testing.assert_allclose(out["peak_frequency_ratio"]["KM"], free, rtol=2e-2)
    res = CliRunner().invoke(
        main,
        ["simulate", "--model", "PM", "--n-modes", "3", "--duration", "1", "--out", str(tmp_path)],
    )
    assert res.exit_code == 0, res.output
    ds = xr.open_dataset(tmp_path / "simulate_PM_mode1_3modes_free.nc")
    assert ds["modal_q"].shape[1] == 3
    np.testing.assert_allclose(ds["modal_q"].sum("basis_mode"), ds["q"], rtol=1e-12)
    ds.close()


def test_simulate_with_the_spin_up_pulse_repeats_the_spin_up():
    from rotbeam.simulation import SineSquaredPulse, simulate

    model = multimode_model("KM", 2)
    a = spin_up(model, 0.4, duration=1.0)
    b = simulate(model, SineSquaredPulse(a.torque_amplitude, a.pulse_end), duration=1.0)
    assert b.status == "ok" and b.n_modes == 2
    assert b.final_speed_ratio == pytest.approx(a.final_speed_ratio, rel=1e-12)
    assert b.angular_momentum_drift < 1e-8 and b.work_balance_drift < 1e-8
