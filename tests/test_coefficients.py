"""beta_1 ... beta_13: identities, Table 2 values, convergence, independent quadrature."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from rotbeam import TABLE2, Blade, cantilever_mode, mode_coefficients

# Independent values (5 significant figures), docs/theory.md "Reference values for
# Table 2". beta_8 of mode 1 is checked separately against two independent quadratures
# (0.116558, test_beta8_mode1_independent).
NOTES = {
    1: dict(
        k=1.87510,
        beta2=0.25,
        beta5=3.0906,
        beta6=1.2638,
        beta7=0.34742,
        beta10=0.0718,
        beta13=0.28730,
    ),
    2: dict(
        k=4.69409,
        beta2=0.25,
        beta5=121.38,
        beta6=419.32,
        beta7=1.8898,
        beta8=5.0626,
        beta10=2.2613,
        beta13=9.0453,
    ),
    3: dict(
        k=7.85476,
        beta2=0.25,
        beta5=951.64,
        beta6=8261.4,
        beta7=5.2446,
        beta8=31.231,
        beta10=15.622,
        beta13=62.489,
    ),
}


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_table2_values(mode):
    c = mode_coefficients(mode)
    for name, ref in NOTES[mode].items():
        digits = len(f"{ref:.5g}".replace(".", "").lstrip("0"))
        assert getattr(c, name) == pytest.approx(ref, rel=0.6 * 10.0 ** (1 - digits)), name


def test_frequency_scales():
    c = mode_coefficients(1)
    assert c.omega_n == pytest.approx(163.79, abs=0.005)  # docs/theory.md, Table 2 values
    assert c.omega_n / np.sqrt(c.beta_squared) == pytest.approx(3.51602, abs=1e-5)


@pytest.mark.parametrize("mode", [1, 2, 3, 8, 20])
def test_identities(mode):
    """The identities of docs/theory.md; beta_7 = beta_9 swaps the order of nested integrals."""
    c = mode_coefficients(mode)
    assert c.beta2 == pytest.approx(c.beta4, rel=1e-14)
    assert c.beta7 == pytest.approx(c.beta9, rel=1e-12)
    assert c.beta8 == pytest.approx(c.beta11, rel=1e-12)
    assert c.beta10 == pytest.approx(c.beta13 / 4, rel=1e-14)
    assert c.beta5 / c.beta4 == pytest.approx(c.k**4, rel=1e-12)  # Rayleigh quotient


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_converged_to_1e12(mode):
    a = mode_coefficients(mode).to_dict()
    b = mode_coefficients(mode, nodes=307).to_dict()
    for key in (f"beta{i}" for i in range(1, 14)):
        assert a[key] == pytest.approx(b[key], rel=1e-12), key


# The paper's single-mode integrands with the errata's corrections (docs/errata.md E1-E4),
# stated here independently of the tensor quadrature that computes the betas.
INTEGRANDS = {
    "beta2": lambda s: s.phi**2,
    "beta3": lambda s: 2.0 * s.phi * (s.zeta + s.delta),
    "beta4": lambda s: s.phi**2,
    "beta5": lambda s: s.d2**2,
    "beta6": lambda s: s.d1**2 * s.d2**2,
    "beta7": lambda s: s.d1**2 * s.F,
    "beta8": lambda s: 0.25 * s.d1**4 * s.F,
    "beta9": lambda s: (s.zeta + s.delta) * s.G,
    "beta10": lambda s: 0.25 * s.G**2,
    "beta11": lambda s: 0.25 * (s.zeta + s.delta) * s.H,
    "beta12": lambda s: s.phi * s.G,
    "beta13": lambda s: s.G**2,
}


def test_high_mode_converged_to_roundoff():
    """Mode 10: beta_12 = int phi G is O(1) while phi G is O(k^2); the default rule
    agrees with a doubled one to round-off of the integrand's magnitude."""
    from rotbeam.coefficients.symbolic import mode_samples

    a = mode_coefficients(10).to_dict()
    b = mode_coefficients(10, nodes=401).to_dict()
    s, rule = mode_samples(cantilever_mode(10), TABLE2.delta, 401)
    for key, f in INTEGRANDS.items():
        scale = float(rule.integrate(np.abs(f(s))))
        assert abs(a[key] - b[key]) <= 1e-13 * scale, key


@pytest.mark.parametrize("mode", [1, 2, 3, 10, 30])
def test_tensor_diagonal_is_the_papers_single_mode_integral(mode):
    """The one quadrature of every basis (the N-mode tensors' diagonal) equals the paper's
    single-mode integrals evaluated on their own Gauss rule, to round-off of the
    integrand's magnitude."""
    from rotbeam.coefficients.symbolic import mode_samples
    from rotbeam.quadrature import nodes_for_wavenumber

    shape = cantilever_mode(mode)
    c = mode_coefficients(mode).to_dict()
    s, rule = mode_samples(shape, TABLE2.delta, nodes_for_wavenumber(shape.k))
    for key, f in INTEGRANDS.items():
        scale = float(rule.integrate(np.abs(f(s))))
        assert abs(c[key] - float(rule.integrate(f(s)))) <= 2e-14 * scale, key
    d = TABLE2.delta
    assert c["beta1"] == pytest.approx(1 / 3 + d + d * d + 0.5 * 3.18 * 0.05**2 / 0.54 / 0.16)


def _G(mode, z, power=2):
    return quad(lambda x: mode(x, 1) ** power, 0, z, epsabs=1e-14, epsrel=1e-13)[0]


def test_nested_integrals_against_adaptive_quadrature():
    """beta_9, beta_12, beta_13 by nested adaptive quadrature (an independent method)."""
    m = cantilever_mode(2)
    c = mode_coefficients(2)
    d = TABLE2.delta
    opts = dict(epsabs=1e-13, epsrel=1e-12, limit=200)
    b9 = quad(lambda z: (z + d) * _G(m, z), 0, 1, **opts)[0]
    b12 = quad(lambda z: m(z) * _G(m, z), 0, 1, **opts)[0]
    b13 = quad(lambda z: _G(m, z) ** 2, 0, 1, **opts)[0]
    assert c.beta9 == pytest.approx(b9, rel=1e-11)
    assert c.beta12 == pytest.approx(b12, rel=1e-11)
    assert c.beta13 == pytest.approx(b13, rel=1e-11)


def test_beta8_mode1_independent():
    m = cantilever_mode(1)
    F = lambda z: TABLE2.delta * (1 - z) + 0.5 * (1 - z * z)  # noqa: E731
    ref = quad(lambda z: 0.25 * m(z, 1) ** 4 * F(z), 0, 1, epsabs=1e-14, epsrel=1e-13)[0]
    assert mode_coefficients(1).beta8 == pytest.approx(ref, rel=1e-12)
    assert round(ref, 6) == 0.116558


def test_beta1_rigid_inertia():
    """beta_1 m_b l^2 is the rigid inertia about the axis: beam + hub (errata E1)."""
    beam = Blade.uniform(
        length=0.7, flexural_rigidity=10, mass_per_length=2.0, hub_radius=0.2, hub_mass=5.0
    )
    c = mode_coefficients(1, beam)
    rho, l, r = 2.0, 0.7, 0.2
    beam_inertia = rho * ((r + l) ** 3 - r**3) / 3
    assert c.beta1 * rho * l * l**2 == pytest.approx(beam_inertia + 0.5 * 5.0 * r**2, rel=1e-14)


def test_hub_radius_zero():
    c = mode_coefficients(1, Blade.uniform(hub_radius=0.0, hub_mass=0.0))
    assert c.beta1 == pytest.approx(1 / 3)
    assert c.beta3 == pytest.approx(2 * quad(lambda z: z * cantilever_mode(1)(z), 0, 1)[0])
