"""Harmonic balance building blocks: exact AFT, exact Jacobian, compiled kernels, Duffing."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import rotbeam
from rotbeam.models.equations import from_equation
from rotbeam.response import ContinuationOptions, frequency_response, harmonic_basis, hbcore
from rotbeam.response.harmonic import amplitude, evaluate, forced_residual

KM1 = rotbeam.constant_speed_equation("KM", 1, 1.0)
PM1 = rotbeam.constant_speed_equation("PM", 1, 1.0)


def _galerkin(eq, basis, x, w, force, damping, n=2048):
    """Residual projected with a very fine grid: the continuous Galerkin projection."""
    tau = 2 * np.pi * np.arange(n) / n
    q, q1, q2 = (evaluate(basis, x, tau, d) for d in range(3))
    r = (
        w * w * ((1 + eq.eps3 * q * q) * q2 + eq.eps3 * q * q1 * q1)
        + 2 * damping * w * q1
        + eq.k1 * q
        + eq.k3 * q**3
        - force * np.sin(tau)
    )
    V, _, _ = basis.matrices_at(tau)
    weight = np.where(basis.kinds == 0, 1.0, 2.0) / n
    return weight * (V.T @ r)


@pytest.mark.parametrize("H", [1, 2, 5])
def test_aft_with_4h_plus_1_samples_is_exact(H):
    rng = np.random.default_rng(H)
    basis = harmonic_basis(H)
    assert basis.samples == 4 * H + 1
    x = 0.2 * rng.standard_normal(basis.size)
    R, _, _ = forced_residual(KM1, basis, x, 1.3, force=0.01, damping=0.02)
    exact = _galerkin(KM1, basis, x, 1.3, 0.01, 0.02)
    assert np.max(np.abs(R - exact)) < 1e-14 * max(1.0, np.max(np.abs(exact)))
    # one sample fewer and the cubic terms alias onto the retained harmonics
    n = 4 * H
    tau = 2 * np.pi * np.arange(n) / n
    V, D1, D2 = basis.matrices_at(tau)
    P = (np.where(basis.kinds == 0, 1.0, 2.0) / n)[:, None] * V.T
    short = replace(basis, samples=n, value=V, d1=D1, d2=D2, project=P)
    R_short, _, _ = forced_residual(KM1, short, x, 1.3, force=0.01, damping=0.02)
    assert np.max(np.abs(R_short - exact)) > 1e-6


def test_jacobian_matches_finite_differences():
    rng = np.random.default_rng(0)
    basis = harmonic_basis(4)
    x, w = 0.3 * rng.standard_normal(basis.size), 1.1
    R, Rx, Rw = forced_residual(KM1, basis, x, w, force=0.01, damping=0.03)
    h = 1e-6
    fd = np.column_stack(
        [
            (
                forced_residual(KM1, basis, x + h * e, w, force=0.01, damping=0.03)[0]
                - forced_residual(KM1, basis, x - h * e, w, force=0.01, damping=0.03)[0]
            )
            / (2 * h)
            for e in np.eye(basis.size)
        ]
    )
    fdw = (
        forced_residual(KM1, basis, x, w + h, force=0.01, damping=0.03)[0]
        - forced_residual(KM1, basis, x, w - h, force=0.01, damping=0.03)[0]
    ) / (2 * h)
    assert np.max(np.abs(Rx - fd)) < 1e-8
    assert np.max(np.abs(Rw - fdw)) < 1e-8


def test_compiled_kernel_equals_numpy_reference():
    rng = np.random.default_rng(1)
    basis = harmonic_basis(5)
    x, w = 0.2 * rng.standard_normal(basis.size), 1.4
    R, Rx, Rw = forced_residual(KM1, basis, x, w, force=0.02, damping=0.01)
    Rk, Jk = hbcore.residual(from_equation(KM1, force=0.02, damping=0.01), basis, x, w)
    assert np.allclose(Rk, R, atol=1e-15, rtol=1e-13)
    assert np.allclose(Jk[:, :-1], np.column_stack([Rx, Rw]), atol=1e-15, rtol=1e-13)


def test_harmonic_sets():
    assert harmonic_basis(3).size == 7  # a0, (a_k, b_k) k = 1..3
    assert harmonic_basis(5, odd_only=True).size == 6  # k = 1, 3, 5
    assert harmonic_basis(4, cosine_only=True).size == 5
    with pytest.raises(rotbeam.InputError, match="harmonics"):
        harmonic_basis(0)


def test_amplitude_is_the_true_maximum():
    basis = harmonic_basis(3)
    x = np.zeros(basis.size)
    x[basis.index(1, "sin")] = 1.0
    x[basis.index(3, "sin")] = -0.2
    tau = np.linspace(0, 2 * np.pi, 200001)
    assert amplitude(basis, x) == pytest.approx(np.max(np.abs(evaluate(basis, x, tau))), abs=1e-10)


@pytest.mark.parametrize("damping", [0.0, 0.02])
def test_single_harmonic_duffing_closed_form(damping):
    """eps3 = 0, H = 1: [(k1 - w^2) A + 3 k3 A^3 / 4]^2 + (2 zeta w A)^2 = F^2 at every point.

    The left side is the squared force balance of the cos and sin terms, so it meets F to
    within the norm of the HB residual (at most sqrt(3) times its max-norm, three terms)."""
    F = 0.01
    c = frequency_response(PM1, force=F, damping=damping, harmonics=1, freq_range=(0.8, 2.0))
    assert PM1.eps3 == 0.0 and c.status == "ok" and len(c) > 20
    w, A = c.frequency, c.amplitude
    lhs = ((PM1.k1 - w**2) * A + 0.75 * PM1.k3 * A**3) ** 2 + (2 * damping * w * A) ** 2
    assert np.all(np.abs(np.sqrt(lhs) - F) <= math.sqrt(3.0) * c.residual + 1e-16)
    assert np.max(c.residual) < 1e-11  # the corrector's tolerance


def test_odd_only_agrees_with_all_harmonics():
    a = frequency_response(
        KM1, force=0.01, damping=0.02, harmonics=5, freq_range=(1.0, 1.4), stability=False
    )
    x, _, ok = rotbeam.response.solve_at_frequency(
        KM1, 1.2, force=0.01, damping=0.02, harmonics=5, odd_only=True
    )
    i = np.argmin(np.abs(a.frequency - 1.2))
    y, _, ok2 = rotbeam.response.solve_at_frequency(
        KM1,
        float(a.frequency[i]),
        force=0.01,
        damping=0.02,
        harmonics=5,
        odd_only=True,
        guess=a.coefficients[i][[1, 2, 5, 6, 9, 10]],
    )
    assert ok and ok2
    assert amplitude(harmonic_basis(5, odd_only=True), y) == pytest.approx(
        a.amplitude[i], rel=1e-12
    )
    # the even harmonics of the all-harmonic solution vanish (symmetric response)
    even = [0, 3, 4, 7, 8]
    assert np.max(np.abs(a.coefficients[:, even])) < 1e-12
    assert ContinuationOptions().tolerance < 1e-10
