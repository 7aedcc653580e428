"""Nonlinear normal modes: single-mode, linear and shooting limits; resonances; the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.optimize import brentq

from rotbeam.cli import cli
from rotbeam.frequency.period import period_integral_frequency
from rotbeam.models.equations import PolynomialSystem, from_equation
from rotbeam.models.nmode import multimode_model
from rotbeam.models.single import constant_speed_equation
from rotbeam.nnm import nnm_backbone
from rotbeam.nnm.shooting import shoot_orbit
from rotbeam.response import hbcore
from rotbeam.response.harmonic import forced_residual, harmonic_basis


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


@pytest.mark.parametrize(("model", "speed"), [("KM", 1.0), ("PM", 1.0), ("KPM", 0.5), ("KM", 0.0)])
def test_single_mode_limit_is_the_period_integral(model, speed):
    """N = 1 NNM = eq. (38)'s exact energy-integral frequency (1e-10)."""
    amps = np.array([0.05, 0.1, 0.2])
    r = nnm_backbone(model, 1, 1, speed, amps, harmonics=25)
    eq = constant_speed_equation(model, 1, speed)
    exact = period_integral_frequency(eq.k1, eq.k3, eq.eps3, amps).frequency_ratio
    assert r.status == "ok"
    np.testing.assert_allclose(r.frequency_ratio, exact, rtol=0, atol=1e-10)


@pytest.mark.parametrize("mode", [1, 2])
def test_linear_limit_matches_rotbeam_linear(mode):
    """A -> 0: the NNM frequency is the N-mode linear frequency of ``rotbeam linear`` (1e-10)."""
    out = invoke(
        "linear", "--model", "KM", "--n-modes", "6", "--mode", str(mode),
        "--speed-ratio", "1", "--json",
    )  # fmt: skip
    linear = json.loads(out.output)["points"][0]["frequency_ratio"]
    r = nnm_backbone("KM", mode, 6, 1.0, [0.0, 1e-6])
    assert r.status == "ok"
    np.testing.assert_allclose(r.frequency_ratio, linear, rtol=0, atol=1e-10)


def _turning_state(r, i, n):
    b = harmonic_basis(r.harmonics)
    X = r.coefficients[i].reshape(n, b.size)
    return np.concatenate([X @ b.value[0], r.frequency_ratio[i] * (X @ b.d1[0])])


@pytest.mark.parametrize(
    ("n_modes", "amplitude", "harmonics"),
    [(2, 0.05, 17), pytest.param(3, 0.1, 25, marks=pytest.mark.slow)],
)
def test_shooting_agrees_with_harmonic_balance(n_modes, amplitude, harmonics):
    """Independent shooting (the multimode module's own RHS, DOP853) vs HB: 1e-8.

    Also the Floquet multipliers (finite-difference monodromy of the flow vs the
    HB variational RK4) agree, so both say the same about stability.
    """
    r = nnm_backbone("KM", 2, n_modes, 1.0, [amplitude], harmonics=harmonics)
    s = shoot_orbit(
        "KM", n_modes, 2, 1.0, amplitude, _turning_state(r, 0, n_modes), r.frequency_ratio[0]
    )
    assert s.converged
    assert abs(s.frequency_ratio - r.frequency_ratio[0]) < 1e-8
    np.testing.assert_allclose(s.initial_state, _turning_state(r, 0, n_modes), atol=1e-7)

    # the trivial pair (a Jordan block at +1) splits by sqrt(error): compare the rest
    def nontrivial(mu):
        return mu[np.argsort(np.abs(mu - 1.0))][2:]

    ang = np.sort(np.abs(np.angle(nontrivial(s.multipliers))))
    ang_hb = np.sort(np.abs(np.angle(nontrivial(r.multipliers[0]))))
    np.testing.assert_allclose(ang, ang_hb, atol=1e-5)
    assert r.stable[0] == (np.max(np.abs(nontrivial(s.multipliers))) < 1 + 1e-5)


def test_orbit_conserves_energy():
    """On an HB orbit E(q, q') is constant in phase, to the truncation error, which
    falls geometrically with H (x 300 from H = 17 to 25)."""
    sys_ = multimode_model("KM", 4).held_speed(1.0, mode=2)
    spread = []
    for H in (17, 25):
        r = nnm_backbone("KM", 2, 4, 1.0, [0.1], harmonics=H, stability=False)
        b = harmonic_basis(H)
        X = r.coefficients[0].reshape(4, b.size)
        V, D1, _ = b.matrices_at(np.linspace(0, 2 * np.pi, 50))
        E = sys_.energy((X @ V.T).T, r.frequency_ratio[0] * (X @ D1.T).T)
        np.testing.assert_allclose(E[0], r.energy[0], rtol=1e-12)
        spread.append(np.ptp(E) / E.mean())
    assert spread[1] < 1e-7 and spread[1] < spread[0] / 100


def test_polynomial_system_does_not_depend_on_its_reference_mode():
    """The same physical motion measured in mode 2's units (speed, time) or mode 1's: the
    held-speed accelerations agree once time is rescaled (t*_m = k_m^2 beta t)."""
    from rotbeam.response.timeint import polynomial_rhs

    n, omega2 = 4, 1.3  # Omega in omega_2
    m = multimode_model("KPM", n)
    k1, k2 = m.coefficients.k[0] ** 2, m.coefficients.k[1] ** 2
    by_2 = polynomial_rhs(m.held_speed(omega2, mode=2), time_scale=k2)
    by_1 = polynomial_rhs(m.held_speed(omega2 * k2 / k1, mode=1), time_scale=k1)
    rng = np.random.default_rng(3)
    for _ in range(5):
        y = np.concatenate([rng.normal(scale=0.1, size=n), rng.normal(scale=3.0, size=n)])
        np.testing.assert_allclose(by_2(0.0, y), by_1(0.0, y), rtol=1e-11, atol=1e-12)


def test_one_dof_core_is_eq40():
    """The N-DOF HB core with N = 1 is eq. (40)'s residual and Jacobian."""
    eq = constant_speed_equation("KM", 2, 0.7)
    b = harmonic_basis(5)
    x = np.random.default_rng(1).normal(scale=0.05, size=b.size)
    R0, Rx0, Rw0 = forced_residual(eq, b, x, 1.3, force=0.01, damping=0.02)
    R, J = hbcore.residual(from_equation(eq, force=0.01, damping=0.02), b, x, 1.3)
    np.testing.assert_allclose(R, R0, atol=1e-14)
    np.testing.assert_allclose(J[:, :-2], Rx0, atol=1e-13)
    np.testing.assert_allclose(J[:, -2], Rw0, atol=1e-13)


def _duffing_pair(k3: float, w2: float) -> PolynomialSystem:
    z4 = np.zeros((2, 2, 2, 2))
    K3 = z4.copy()
    K3[0, 0, 0, 0] = k3
    return PolynomialSystem(
        np.eye(2), z4, z4, np.zeros((2, 2, 2)), np.zeros((2, 2)),
        np.diag([1.0, w2**2]), K3, np.zeros(2), "Duffing + linear",
    )  # fmt: skip


def test_branch_point_at_the_commensurate_amplitude():
    """Hardening Duffing NNM next to a linear oscillator of frequency 3.3: the 3:1
    branch point lies where the exact Duffing frequency reaches 1.1."""
    amps = np.linspace(0.0, 0.8, 161)
    r = nnm_backbone("custom", 1, 2, 0.0, amps, harmonics=15, system=_duffing_pair(1.0, 3.3))
    assert r.status == "ok" and all(r.stable)

    def wd(a):
        return float(period_integral_frequency(1.0, 1.0, 0.0, a).frequency_ratio) - 1.1

    a_star = brentq(wd, 0.1, 0.8, xtol=1e-14)
    (bp,) = r.branch_points
    assert (bp.partner_mode, bp.ratio) == (2, "3:1")
    assert abs(bp.amplitude - a_star) < 1e-5
    assert abs(bp.frequency_ratio - 1.1) < 1e-6


def test_statically_unstable_speed_is_a_status():
    r = nnm_backbone("CM", 1, 3, 1.5, [0.0, 0.1])
    assert r.status == "statically_unstable" and r.points() == []


def test_cli_nnm_json_and_files(tmp_path):
    out = invoke(
        "nnm", "--model", "KM", "--mode", "2", "--n-modes", "3", "--speed-ratio", "1",
        "--amplitudes", "0:0.1:11", "--json", "--out", str(tmp_path),
    )  # fmt: skip
    d = json.loads(out.output)
    assert d["status"] == "ok" and len(d["points"]) == 11
    assert set(d["points"][0]) == {"amplitude", "frequency_ratio", "energy", "stable"}
    for bp in d["branch_points"]:
        assert set(bp) == {"amplitude", "frequency_ratio", "partner_mode", "ratio"}
    # the frequency falls with amplitude (KM mode 2 softens at Omega = 1)
    w = [p["frequency_ratio"] for p in d["points"]]
    assert all(b < a for a, b in zip(w, w[1:]))
    import xarray as xr

    with xr.open_dataset(tmp_path / "nnm.nc", engine="h5netcdf") as ds:
        np.testing.assert_allclose(ds.frequency_ratio.values, w)
    lines = (tmp_path / "nnm.csv").read_text().splitlines()
    assert len(lines) == 12 and lines[0].startswith("amplitude,frequency_ratio,energy")
    assert (tmp_path / "nnm_amplitude.png").exists() and (tmp_path / "nnm_energy.png").exists()


@pytest.mark.parametrize(
    "args",
    [["--mode", "4", "--n-modes", "3"], ["--amplitudes", "0:1.5:3"], ["--speed-ratio", "nan"]],
)
def test_cli_nnm_bad_input(args):
    res = CliRunner().invoke(cli, ["nnm", *args])
    assert res.exit_code == 2
    assert len(res.output.strip().splitlines()) == 1
