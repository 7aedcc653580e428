"""N-mode models: exact reduction to one mode, Table 1 as data, convergence to the exact beam."""

from __future__ import annotations

import numpy as np
import pytest

import rotbeam
from rotbeam.coefficients.tensors import multimode_coefficients
from rotbeam.models.linear import linear_mode_shape, multimode_linear_frequencies
from rotbeam.models.nmode import multimode_model
from rotbeam.modes.continuum import continuum_inplane_frequency_ratios
from rotbeam.reference.free_vibration import multimode_free_vibration, single_mode_free_vibration


def test_one_mode_reproduces_betas():
    c1 = multimode_coefficients(1)
    c = rotbeam.mode_coefficients(1)
    for i in range(2, 14):
        assert float(np.ravel(c1[f"beta{i}"])[0]) == pytest.approx(c.beta(i), rel=1e-12, abs=1e-14)
    assert c1.beta1 == pytest.approx(c.beta1, rel=1e-15)


@pytest.mark.parametrize("name", list(rotbeam.VARIANTS))
def test_one_mode_model_matches_single_mode_model(name):
    m1 = multimode_model(name, 1)
    single = rotbeam.hub_beam_model(name, 1)
    assert float(m1.c2[0, 0]) == pytest.approx(single.c2, abs=1e-13)
    assert float(m1.c4[0, 0, 0, 0]) == pytest.approx(single.c4, abs=1e-13)
    lin = multimode_linear_frequencies(name, 1, [0.0, 0.5, 1.0, 2.0])
    ref = rotbeam.linear_frequencies(single, [0.0, 0.5, 1.0, 2.0])
    np.testing.assert_allclose(
        lin.frequency_squared_ratio[:, 0], ref.frequency_squared_ratio, rtol=1e-12, atol=1e-12
    )


def test_one_mode_nonlinear_matches_eq38():
    """Integrated N = 1 model (harmonic fit) = energy integral of eq. (38)."""
    a = multimode_free_vibration("KM", 1, mode=1, speed_ratio=1.0, amplitude=0.2)
    b = single_mode_free_vibration("KM", mode=1, speed_ratio=1.0, amplitude=0.2)
    assert b.status == "ok" and b.tip_amplitude == 0.2
    assert a.frequency_ratio == pytest.approx(b.frequency_ratio, rel=1e-6)


def test_single_mode_unstable_is_a_status():
    r = single_mode_free_vibration("CM", mode=1, speed_ratio=1.5, amplitude=0.1)
    assert r.status == "statically_unstable" and not r.success


def test_held_speed_rhs_matches_einsum_form():
    """The held-speed polynomial oscillator, integrated with the harmonic balance's compiled
    term kernel, against a direct transcription of Lagrange's equations (module docstring
    of rotbeam.models.nmode; time tau = beta t, speed lambda = theta_dot / beta)."""
    from rotbeam.response.timeint import polynomial_rhs

    m = multimode_model("KM", 3)
    c, n, lam = m.coefficients, 3, 4.0
    y = np.random.default_rng(1).normal(size=2 * n) * 0.2
    q, p = y[:n], y[n:]
    m13 = c["beta13"]
    mass = 2.0 * (c["beta4"] + np.einsum("ijkl,j,l->ik", m13, q, q))
    dm = np.einsum("ijkl,l->ikj", m13, q) + np.einsum("ilkj,l->ikj", m13, q)
    quad = 2.0 * np.einsum("ikj,j,k->i", dm, p, p) - np.einsum("jki,j,k->i", dm, p, p)
    jac = 2.0 * np.einsum("ijk,k->ij", c["beta12"], q)
    grad_a = 2.0 * m.c2 @ q + 4.0 * np.einsum("ijkl,j,k,l->i", m.c4, q, q, q)
    grad_v = 2.0 * c["beta5"] @ q + 4.0 * np.einsum("ijkl,j,k,l->i", c["beta6"], q, q, q)
    acc = np.linalg.solve(mass, -lam * (jac - jac.T) @ p - quad + lam**2 * grad_a - grad_v)
    k2 = c.k[0] ** 2  # t* = omega_1 t = k_1^2 tau
    rhs = polynomial_rhs(m.held_speed(lam / k2), time_scale=k2)
    np.testing.assert_allclose(rhs(0.0, y)[n:], acc, rtol=1e-11, atol=1e-11)


def test_nested_integral_identities_hold_for_tensors():
    """beta7 = beta9 and beta8 = beta11 as tensors: PM and KM share linear stiffening."""
    c = multimode_coefficients(5)
    np.testing.assert_allclose(c["beta7"], c["beta9"], atol=1e-10)
    np.testing.assert_allclose(c["beta8"], c["beta11"], atol=1e-9 * np.abs(c["beta8"]).max())
    np.testing.assert_allclose(c["beta4"], np.diag(np.diag(c["beta4"])), atol=1e-12)


def test_variants_zero_the_same_names():
    for name, var in rotbeam.VARIANTS.items():
        m = multimode_model(name, 3)
        for t in var.vanishing:
            assert not np.any(m.coefficients[t])


@pytest.mark.parametrize("mode,speed", [(1, 1.0), (2, 1.0), (1, 2.0)])
def test_linear_frequencies_converge_to_exact(mode, speed):
    """Galerkin with cantilever modes converges algebraically; fit the log-log slope."""
    exact = np.sqrt(continuum_inplane_frequency_ratios(mode, [speed])[0, mode - 1])
    ns = [4, 6, 8, 10]
    err = np.array(
        [
            multimode_linear_frequencies("PM", n, [speed], mode=mode).frequency_ratio[0, mode - 1]
            - exact
            for n in ns
        ]
    )
    assert np.all(err > 0)  # Rayleigh-Ritz: upper bounds
    slope = np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert slope < -2.5  # measured: -4.7 (mode 1), -3.2 (mode 2)
    assert err[-1] / exact < 7e-4


def test_km_equals_pm_linear_and_kpm_stiffer():
    pm = multimode_linear_frequencies("PM", 6, [1.0])
    km = multimode_linear_frequencies("KM", 6, [1.0])
    kpm = multimode_linear_frequencies("KPM", 6, [1.0])
    np.testing.assert_allclose(pm.frequency_squared_ratio, km.frequency_squared_ratio, rtol=1e-9)
    assert np.all(kpm.frequency_squared_ratio > pm.frequency_squared_ratio)


def test_cm_unstable_flag_not_nan():
    r = multimode_linear_frequencies("CM", 4, [2.0])
    assert not r.stable[0, 0] and np.isfinite(r.frequency_squared_ratio).all()
    assert r.points(1)[0]["frequency_ratio"] is None


def test_cli_point_mode2_8modes():
    r = multimode_linear_frequencies("PM", 8, [1.0], mode=2)
    exact = np.sqrt(continuum_inplane_frequency_ratios(2, [1.0])[0, 1])
    assert r.points()[0]["frequency_ratio"] == pytest.approx(exact, rel=1e-3)


def test_rotating_shape_is_the_eigenvector_with_unit_tip():
    from rotbeam.models.nmode import multimode_model, speed_lambda
    from rotbeam.modes.cantilever import cantilever_mode

    x = linear_mode_shape("PM", 6, 2, 1.0)
    # it solves the linear eigenproblem with the second eigenvalue of the same model
    m = multimode_model("PM", 6)
    mass, stiff = m.linear_matrices(speed_lambda(2, 1.0))
    r2 = multimode_linear_frequencies("PM", 6, [1.0], mode=2).frequency_squared_ratio[0, 1]
    lam = r2 * m.coefficients.k[1] ** 4
    assert np.abs(stiff @ x - lam * mass @ x).max() < 1e-9 * np.abs(stiff @ x).max()
    # the tip of w(z) = sum x_i phi_i(z), from the mode functions themselves, is 1
    tip = sum(xi * cantilever_mode(i + 1)(np.array([1.0]), 0)[0] for i, xi in enumerate(x))
    assert tip == pytest.approx(1.0, abs=1e-9)
    # the second cantilever mode dominates, and the shape converges with the basis
    assert np.argmax(np.abs(x)) == 1 and abs(x[1]) > 0.8
    assert np.abs(linear_mode_shape("PM", 10, 2, 1.0)[:6] - x).max() < 5e-3  # measured 1.9e-3
