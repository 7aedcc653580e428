"""Floquet stability: Liouville's identity, a direct monodromy and the long-time fate."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rotbeam
from rotbeam.response import floquet_multipliers, frequency_response, harmonic_basis
from rotbeam.response.timeint import steady_state

PM1 = rotbeam.constant_speed_equation("PM", 1, 1.0)
KM1 = rotbeam.constant_speed_equation("KM", 1, 1.0)
F, ZETA, H = 0.03, 0.03, 9


@pytest.fixture(scope="module")
def curve():
    """PM mode 1, damped, two folds with an unstable middle branch."""
    return frequency_response(PM1, force=F, damping=ZETA, harmonics=H, freq_range=(0.9, 1.6))


@pytest.fixture(scope="module")
def km_curve():
    """KM mode 1 (nonlinear inertia): exercises the eps3 terms of the variational equation."""
    return frequency_response(KM1, force=F, damping=ZETA, harmonics=H, freq_range=(0.9, 1.6))


def _state0(c, i):
    basis = harmonic_basis(c.harmonics)
    V, D1, _ = basis.matrices_at(np.array([0.0]))
    x = c.coefficients[i]
    return np.array([V[0] @ x, c.frequency[i] * (D1[0] @ x)])


def _rhs(eq, w):
    def f(t, y):
        q, v = y
        return [
            v,
            (F * np.sin(w * t) - 2 * ZETA * v - eq.eps3 * q * v * v - eq.k1 * q - eq.k3 * q**3)
            / (1 + eq.eps3 * q * q),
        ]

    return f


def test_determinant_obeys_liouville(km_curve):
    curve, KM = km_curve, KM1
    basis = harmonic_basis(H)
    _, phi = floquet_multipliers(
        KM, basis, curve.coefficients, curve.frequency, damping=ZETA, steps=2000
    )
    _, phi_coarse = floquet_multipliers(
        KM, basis, curve.coefficients, curve.frequency, damping=ZETA, steps=400
    )
    assert np.allclose(phi, phi_coarse, atol=1e-7)  # RK4 converged at 400 steps
    tau = 2 * np.pi * np.arange(4096) / 4096
    V, _, _ = basis.matrices_at(tau)
    q = curve.coefficients @ V.T
    det = np.exp(
        -2 * ZETA / curve.frequency * np.mean(1 / (1 + KM1.eps3 * q * q), axis=1) * 2 * np.pi
    )
    assert np.allclose(np.linalg.det(phi), det, rtol=1e-12)


@pytest.mark.parametrize("which", ["PM", "KM"])
def test_monodromy_matches_the_flow_of_the_full_equation(curve, km_curve, which):
    """Central differences of the nonlinear flow over one period (DOP853, rtol 1e-12)."""
    curve, eq = (curve, PM1) if which == "PM" else (km_curve, KM1)
    basis = harmonic_basis(H)
    picks = [5, int(np.argmax(curve.amplitude))] + list(np.flatnonzero(~curve.stable)[:1])
    for i in picks:
        w = curve.frequency[i]
        y0, T, d = _state0(curve, i), 2 * np.pi / w, 1e-5
        cols = []
        for e in np.eye(2):
            end = [
                solve_ivp(
                    _rhs(eq, w), (0, T), y0 + s * d * e, method="DOP853", rtol=1e-12, atol=1e-14
                ).y[:, -1]
                for s in (1, -1)
            ]
            cols.append((end[0] - end[1]) / (2 * d))
        direct = np.column_stack(cols)
        # the HB monodromy is in tau: rescale the velocity row/column by w
        S = np.diag([1.0, w])
        _, phi = floquet_multipliers(eq, basis, curve.coefficients[i : i + 1], [w], damping=ZETA)
        assert np.allclose(S @ phi[0] @ np.linalg.inv(S), direct, atol=2e-6)


def test_unstable_middle_point_leaves_for_another_branch(curve):
    c = curve
    mid = np.flatnonzero(~c.stable)
    i = mid[len(mid) // 2]
    w = float(c.frequency[i])
    ends = []
    for sign in (1, -1):
        y0 = _state0(c, i) * (1 + sign * 1e-3)
        s = steady_state(PM1, w, force=F, damping=ZETA, initial=tuple(y0), decay=1e-8)
        ends.append(s.amplitude)
        assert abs(s.amplitude / c.amplitude[i] - 1) > 0.05  # it did not stay
    # it settles on the stable amplitudes the curve has at this frequency
    stable_here = []
    for b in (np.flatnonzero(c.stable),):
        w_s, a_s = c.frequency[b], c.amplitude[b]
        near = np.abs(w_s - w) < 0.02
        stable_here = a_s[near]
    for a in ends:
        assert np.min(np.abs(stable_here / a - 1)) < 0.05
    assert max(ends) > c.amplitude[i] > min(ends)  # one up, one down


def test_stable_point_returns_after_a_kick(curve):
    i = int(np.argmax(np.where(curve.stable, curve.amplitude, 0)))
    y0 = _state0(curve, i) * 1.02
    s = steady_state(
        PM1, float(curve.frequency[i]), force=F, damping=ZETA, initial=tuple(y0), decay=1e-8
    )
    assert abs(s.amplitude / curve.amplitude[i] - 1) < 1e-5


def test_undamped_stable_multipliers_on_the_unit_circle():
    c = frequency_response(KM1, force=0.01, damping=0.0, harmonics=5, freq_range=(0.9, 1.5))
    mod = np.abs(c.multipliers)
    assert np.allclose(mod[c.stable], 1.0, atol=1e-9)
    assert np.all(np.prod(mod, axis=1) == pytest.approx(1.0, abs=1e-9))
    assert (~c.stable).any()
