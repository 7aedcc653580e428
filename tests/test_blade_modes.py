"""Rotating-blade finite elements: convergence order, the uniform-beam limits, identities."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rotbeam import TABLE2
from rotbeam.blade import Blade
from rotbeam.modes.cantilever import cantilever_mode, eigenvalue
from rotbeam.modes.continuum import (
    continuum_inplane_frequency_ratios,
    rotating_cantilever_eigenvalues,
)
from rotbeam.modes.fem import Discretisation
from rotbeam.modes.mac import mac_matrix
from rotbeam.modes.rotating import RPM, BladeSolver, blade_modes

FINE = Discretisation(max_element=0.01)
TAPERED = Blade(
    span=[0.0, 0.3, 1.0],
    mass_per_length=[300.0, 180.0, 40.0],
    flap_stiffness=[4e9, 1e9, 2e7],
    edge_stiffness=[9e9, 3e9, 8e7],
    twist=[15.0, 6.0, 0.0],
    length=40.0,
    hub_radius=2.0,
    precone=-3.0,
    pitch=4.0,
)


def uniform(hub_radius: float = 0.0, **kw) -> Blade:
    return TABLE2.replace(hub_radius=hub_radius, **kw)


def beta() -> float:
    return math.sqrt(TABLE2.beta_squared)  # rad/s


def mu_squared(blade: Blade, lam: float, n: int, family: str) -> np.ndarray:
    """(omega/beta)^2 of the first ``n`` modes of ``family`` at ``lambda = Omega/beta``."""
    m = BladeSolver(blade, FINE).modes(lam * beta() / RPM, 2 * n)
    pick = [i for i, label in enumerate(m.labels) if label.endswith(family)][:n]
    return m.frequency_squared[pick] / beta() ** 2


def test_convergence_order_is_four():
    """Hermite cubics: frequency errors fall as h^4 (fitted log-log slope)."""
    ref = BladeSolver(TAPERED, Discretisation(max_element=1.0, refine=64)).modes(20.0, 6)
    splits = np.array([2, 4, 8, 16])
    errors = np.array(
        [
            np.abs(
                BladeSolver(TAPERED, Discretisation(max_element=1.0, refine=int(k)))
                .modes(20.0, 6)
                .frequencies_hz
                / ref.frequencies_hz
                - 1.0
            )
            for k in splits
        ]
    )
    for mode in range(2, 6):  # modes 1-2 reach round-off at the finest meshes
        slope = np.polyfit(np.log(1.0 / splits), np.log(errors[:, mode]), 1)[0]
        assert 3.6 < slope < 4.4, (mode, slope)


# Flapwise omega/beta, uniform cantilever, R = 0 (Wright, Smith, Thresher & Wang, J. Appl.
# Mech. 49 (1982) 197-202, Table 1), 4 decimals; the same table as tests/test_rotating_exact.py.
WRIGHT = {
    1.0: (3.6816, 22.1810, 61.8418),
    4.0: (5.5850, 24.2733, 63.9668),
    12.0: (13.1702, 37.6031, 79.6145),
}


@pytest.mark.parametrize("lam", sorted(WRIGHT))
def test_uniform_flapwise_against_wright_1982(lam):
    mu = np.sqrt(mu_squared(uniform(), lam, 3, "flap"))
    assert mu == pytest.approx(WRIGHT[lam], abs=6e-5)


@pytest.mark.parametrize("lam", [0.5, 3.0, 20.0])
def test_uniform_inplane_against_independent_collocation(lam):
    """In-plane = the paper's model (delta = R_H/l): Chebyshev solver, to FE accuracy."""
    blade = uniform(hub_radius=TABLE2.hub_radius)
    exact = rotating_cantilever_eigenvalues(lam, TABLE2.delta, count=4).mu_squared
    assert mu_squared(blade, lam, 4, "edge") == pytest.approx(exact, rel=1e-6)  # FE: h = 0.01
    flap = rotating_cantilever_eigenvalues(lam, TABLE2.delta, inplane=False, count=4).mu_squared
    assert mu_squared(blade, lam, 4, "flap") == pytest.approx(flap, rel=1e-6)


def test_uniform_limit_matches_exact_linear_ratios():
    """The paper's beam: (omega/omega_n)^2 at speed ratio Omega = 1, today's exact values."""
    blade = TABLE2
    omega_n = eigenvalue(1) ** 2 * beta()
    m = BladeSolver(blade, FINE).modes(1.0 * omega_n / RPM, 8)
    edge = [i for i, label in enumerate(m.labels) if label.endswith("edge")][:4]
    k4 = np.array([eigenvalue(j) ** 4 for j in range(1, 5)])
    ratios = m.frequency_squared[edge] / beta() ** 2 / k4
    exact = continuum_inplane_frequency_ratios(1, [1.0], count=4)[0]
    assert ratios == pytest.approx(exact, rel=1e-6)  # the FE's accuracy at h = 0.01 (mode 4)


def test_nonrotating_is_closed_form_cantilever():
    m = blade_modes(TABLE2, 0.0, n_modes=8, discretisation=FINE)
    mu = np.sqrt(m.frequency_squared) / beta()
    k2 = np.repeat([eigenvalue(j) ** 2 for j in range(1, 5)], 2)
    assert mu[:2] == pytest.approx(k2[:2], rel=1e-8)  # round-off level of the solver
    assert mu == pytest.approx(k2, rel=1e-6)  # FE error at h = 0.01, mode 4
    assert m.labels[:4] == ("1st flap", "1st edge", "2nd flap", "2nd edge")
    zeta = np.linspace(0.0, 1.0, 41)
    for j, i in enumerate((0, 2, 4)):  # flap modes: w is the cantilever shape, v = 0
        shape = m.shape(zeta)[i]
        assert np.max(np.abs(shape[0] - cantilever_mode(j + 1)(zeta))) < 1e-7
        assert np.max(np.abs(shape[1])) < 1e-12
        slope = m.shape(zeta, derivative=1)[i][0]
        assert np.max(np.abs(slope - cantilever_mode(j + 1)(zeta, 1))) < 1e-6


@pytest.mark.parametrize("precone", [-10.0, 25.0])
def test_precone_identity(precone):
    """Tension scales by cos^2(beta); the flapwise softening is sin^2(beta) Omega^2:
    mu^2(lambda, beta) = mu^2_flap(lambda cos beta) - lambda^2 sin^2 beta (flap),
    and ... - lambda^2 (in-plane)."""
    lam, b = 6.0, math.radians(precone)
    base = uniform(hub_radius=0.02)
    coned = base.replace(precone=precone)
    flap0 = mu_squared(base, lam * math.cos(b), 3, "flap")
    assert mu_squared(coned, lam, 3, "flap") == pytest.approx(
        flap0 - lam**2 * math.sin(b) ** 2, rel=1e-8
    )
    assert mu_squared(coned, lam, 3, "edge") == pytest.approx(flap0 - lam**2, rel=1e-8)


def test_pitch_does_not_change_nonrotating_modes():
    """At rest nothing distinguishes directions: pitch only turns the shapes."""
    a = blade_modes(TAPERED, 0.0, n_modes=6)
    b = blade_modes(TAPERED.replace(pitch=37.0), 0.0, n_modes=6)
    assert b.frequency_squared == pytest.approx(a.frequency_squared, rel=1e-9)
    np.testing.assert_allclose(b.participation, a.participation, atol=1e-8)
    # rotating: the in-plane softening now sees the pitch, edge modes move
    c = blade_modes(TAPERED.replace(pitch=37.0), 20.0, n_modes=6)
    d = blade_modes(TAPERED, 20.0, n_modes=6)
    assert np.max(np.abs(c.frequency_squared / d.frequency_squared - 1)) > 1e-3


def test_twist_couples_flap_and_edge():
    untwisted = TAPERED.replace(twist=np.zeros(3), pitch=0.0)
    m = blade_modes(untwisted, 15.0, n_modes=6)
    assert np.all(np.min(m.participation, axis=1) < 1e-20)  # pure flap or pure edge
    t = blade_modes(TAPERED, 15.0, n_modes=6)
    assert np.all(np.min(t.participation, axis=1) > 1e-4)
    np.testing.assert_allclose(t.participation.sum(axis=1), 1.0, rtol=1e-14)


@pytest.mark.parametrize("j", [0.0, 0.05])
def test_tip_mass_frequency_equation(j):
    """Uniform cantilever at rest with a tip mass r m L and rotary inertia j m L^3:
    1 + cos k cosh k + r k (cos k sinh k - sin k cosh k) - j k^3 (cosh k sin k
    + sinh k cos k) + r j k^4 (1 - cos k cosh k) = 0, flapwise and edgewise."""
    r = 0.7
    m_l, length = TABLE2.beam_mass, TABLE2.length
    blade = uniform(
        tip_mass=r * m_l,
        tip_flap_inertia=j * m_l * length**2,
        tip_edge_inertia=j * m_l * length**2,
    )

    def f(k: float) -> float:
        c, ch, s, sh = math.cos(k), math.cosh(k), math.sin(k), math.sinh(k)
        return (
            1
            + c * ch
            + r * k * (c * sh - s * ch)
            - j * k**3 * (ch * s + sh * c)
            + r * j * k**4 * (1 - c * ch)
        )

    grid = np.linspace(0.3, 12.0, 2000)
    values = np.array([f(k) for k in grid])
    roots = [brentq(f, grid[i], grid[i + 1]) for i in np.flatnonzero(values[:-1] * values[1:] < 0)]
    for family in ("flap", "edge"):
        mu = np.sqrt(mu_squared(blade, 0.0, 3, family))
        assert mu == pytest.approx(np.square(roots[:3]), rel=1e-7)


def test_scaling_of_stiffness_and_mass():
    a = blade_modes(TAPERED, 0.0, n_modes=6)
    b = blade_modes(TAPERED.scaled(stiffness=3.0, mass=2.0), 0.0, n_modes=6)
    assert b.frequencies_hz == pytest.approx(a.frequencies_hz * math.sqrt(1.5), rel=1e-9)


def test_quadrature_and_mass_matrix_agree():
    """The span quadrature integrates the shapes exactly: x^T M x = L int m (w^2 + v^2)."""
    m = blade_modes(TAPERED, 12.0, n_modes=6)
    q = m.quadrature(4)
    uw = m.shape(q.zeta)  # (mode, 2, point)
    mass = TAPERED.at(q.zeta, "mass_per_length")
    gm = TAPERED.length * q.integrate(mass * (uw**2).sum(axis=1))
    assert gm == pytest.approx(m.generalized_mass(), rel=1e-12)
    assert TAPERED.length * q.integrate(mass) == pytest.approx(TAPERED.mass, rel=1e-14)


def test_modes_are_mass_orthogonal():
    m = blade_modes(TAPERED, 12.0, n_modes=6)
    mac = mac_matrix(m.vectors, m.vectors, m.matrices.mass)
    np.testing.assert_allclose(mac, np.eye(6), atol=1e-12)
