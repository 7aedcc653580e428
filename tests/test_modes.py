"""Clamped-free modes: eigenvalues, boundary conditions, orthogonality to 1e-10 up to
mode 30, Rayleigh quotient k^4 = int phi''^2 / int phi^2 up to mode 50."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotbeam import cantilever_mode
from rotbeam.modes.cantilever import eigenvalue
from rotbeam.quadrature import gauss_rule

# Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1 (clamped-free).
PUBLISHED_K = [1.87510407, 4.69409113, 7.85475744, 10.99554073, 14.13716839]


def test_eigenvalues_published():
    for i, k in enumerate(PUBLISHED_K, start=1):
        assert eigenvalue(i) == pytest.approx(k, abs=1e-8)


@pytest.mark.parametrize("i", [1, 2, 5, 10, 25, 50])
def test_frequency_equation_and_asymptote(i):
    k = eigenvalue(i)
    assert abs(1 + math.cos(k) * math.cosh(k)) < 1e-9 * math.cosh(k)
    if i >= 6:  # k_i -> (2i - 1) pi / 2 exponentially fast
        assert k == pytest.approx((i - 0.5) * math.pi, abs=1e-6)


@pytest.mark.parametrize("i", [1, 2, 3, 10, 30, 50])
def test_boundary_conditions(i):
    m = cantilever_mode(i)
    assert float(m(1.0)) == pytest.approx(1.0, abs=1e-14)
    assert abs(float(m(0.0))) < 1e-13 and abs(float(m(0.0, 1))) < 1e-12 * m.k
    assert abs(float(m(1.0, 2))) < 1e-12 * m.k**2
    assert abs(float(m(1.0, 3))) < 1e-12 * m.k**3


def test_derivatives_by_finite_differences():
    m = cantilever_mode(7)
    z = np.linspace(0.05, 0.95, 13)
    h = 1e-6
    for d in range(3):
        fd = (m(z + h, d) - m(z - h, d)) / (2 * h)
        np.testing.assert_allclose(fd, m(z, d + 1), rtol=0, atol=1e-6 * m.k ** (d + 1))


def _gram(n_modes: int, derivative: int) -> np.ndarray:
    rule = gauss_rule(400)
    vals = np.array([cantilever_mode(i)(rule.x, derivative) for i in range(1, n_modes + 1)])
    return (vals * rule.w) @ vals.T


@pytest.mark.parametrize("derivative", [0, 2])
def test_orthogonality_to_mode_30(derivative):
    g = _gram(30, derivative)
    diag = np.sqrt(np.diag(g))
    off = g / np.outer(diag, diag) - np.eye(30)
    assert np.max(np.abs(off)) < 1e-10


def test_rayleigh_quotient_to_mode_50():
    rule = gauss_rule(400)
    for i in range(1, 51):
        m = cantilever_mode(i)
        ratio = rule.integrate(m(rule.x, 2) ** 2) / rule.integrate(m(rule.x) ** 2)
        assert ratio == pytest.approx(m.k**4, rel=1e-10), i


def test_textbook_form_would_fail():
    """The naive cosh/sinh form loses all digits near mode 20: our form is needed."""
    k = eigenvalue(20)
    s = (math.cosh(k) + math.cos(k)) / (math.sinh(k) + math.sin(k))
    z = 0.9
    naive = math.cosh(k * z) - math.cos(k * z) - s * (math.sinh(k * z) - math.sin(k * z))
    stable = cantilever_mode(20)(z) / cantilever_mode(20)._scale
    assert abs(naive - stable) > 1e-3 * abs(stable)
