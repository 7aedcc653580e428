"""An independent SymPy derivation from the Lagrangians agrees with eq. (36) term by term."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from rotbeam import VARIANTS, Blade, hub_beam_model
from rotbeam.coefficients.symbolic import derive, shortening_series

BEAMS = [
    Blade.uniform(),
    Blade.uniform(
        length=0.9,
        flexural_rigidity=40.0,
        mass_per_length=3.0,
        hub_radius=0.3,
        hub_mass=1.0,
        hub_inertia=0.2,
    ),
]


def test_inextensibility_series():
    w = sp.Symbol("v_s")
    assert sp.expand(shortening_series() - (w**2 / 2 + w**4 / 8)) == 0


@pytest.mark.parametrize("name", list(VARIANTS))
@pytest.mark.parametrize("mode", [1, 2])
def test_lagrangian_monomials(name, mode):
    """Each monomial of the derived L equals the generalized form's coefficient."""
    beam = BEAMS[mode - 1]
    sym = derive(name, mode, beam)
    model = hub_beam_model(name, mode, beam)
    c = model.coefficients
    q, qd, thd, _ = sym.states
    scale = 0.5 * beam.inertia_scale
    expected = {
        thd**2: c.beta1,
        thd**2 * q**2: model.c2,
        thd**2 * q**4: model.c4,
        thd * qd: c.beta3,
        thd * qd * q**2: c.beta12,
        qd**2: c.beta4,
        q**2 * qd**2: c.beta13,
        q**2: -c.beta_squared * c.beta5,
        q**4: -c.beta_squared * c.beta6,
    }
    derived = dict(sym.lagrangian_terms)
    for monomial, value in expected.items():
        got = derived.pop(monomial, 0.0)
        assert got == pytest.approx(scale * value, rel=1e-11, abs=1e-13 * scale), monomial
    for monomial, value in derived.items():  # nothing else survives
        assert abs(value) < 1e-12 * scale, monomial


@pytest.mark.parametrize("name", list(VARIANTS))
def test_equations_of_motion(name):
    """Mass matrix and forcing of Lagrange's equations equal eq. (36) at random states."""
    sym = derive(name, 1)
    model = hub_beam_model(name, 1)
    q, qd, thd, torque = sym.states
    mass = sp.lambdify((q,), sym.mass_matrix)
    forcing = sp.lambdify((q, qd, thd, torque), sym.forcing)
    scale = 0.5 * model.beam.inertia_scale
    rng = np.random.default_rng(1)
    for qv, qdv, thdv, tv in rng.uniform([-0.3, -40, -300, -3], [0.3, 40, 300, 3], (5, 4)):
        np.testing.assert_allclose(
            np.array(mass(qv)), scale * model.mass_matrix(qv), rtol=1e-11, atol=1e-14
        )
        ours = tv * np.array([1.0, 0.0]) - scale * (
            model.velocity_forces(qv, qdv, thdv) + model.elastic_forces(qv)
        )
        np.testing.assert_allclose(
            np.array(forcing(qv, qdv, thdv, tv), dtype=float).ravel(), ours, rtol=1e-10, atol=1e-9
        )


# --- Real blades: variable properties, flap and edge, precone, tip mass --------------------

from rotbeam.blade import Blade  # noqa: E402
from rotbeam.coefficients.basis import blade_basis  # noqa: E402
from rotbeam.coefficients.symbolic import derive_blade, section_curvature  # noqa: E402

BLADE = Blade(
    span=[0.0, 0.3, 1.0],
    mass_per_length=[300.0, 180.0, 40.0],
    flap_stiffness=[4e9, 1e9, 2e7],
    edge_stiffness=[9e9, 3e9, 8e7],
    twist=[15.0, 6.0, 0.0],
    flap_inertia=[2.0, 1.0, 0.1],
    edge_inertia=[6.0, 3.0, 0.4],
    length=40.0,
    hub_radius=2.0,
    precone=-3.0,
    pitch=4.0,
    tip_mass=50.0,
    tip_flap_inertia=3.0,
    tip_edge_inertia=8.0,
)


def test_section_curvature_to_third_order():
    """kappa = kappa_0 + (psi' . kappa_0) psi' / 2; in plane kappa^2 = v''^2 (1 + v'^2) (E2)."""
    w1, v1, w2, v2 = sp.symbols("w1 v1 w2 v2", real=True)
    kw, kv = section_curvature()
    dot = w1 * w2 + v1 * v2
    assert sp.expand(kw - (w2 + dot * w1 / 2)) == 0
    assert sp.expand(kv - (v2 + dot * v1 / 2)) == 0
    planar = sp.series((kv**2).subs({w1: 0, w2: 0}), v1, 0, 4).removeO()
    assert sp.expand(planar - v2**2 * (1 + v1**2)) == 0


def _expected(name, mode, basis):
    model = hub_beam_model(name, mode, basis)
    c = model.coefficients
    return c, {
        "theta_dot**2": c.beta1,
        "q**2*theta_dot**2": model.c2,
        "q**4*theta_dot**2": model.c4,
        "q_dot*theta_dot": c.beta3,
        "q**2*q_dot*theta_dot": c.beta12,
        "q_dot**2": c.beta4,
        "q**2*q_dot**2": c.beta13,
        "q**2": -c.beta5,
        "q**4": -c.beta6,
    }


def _coning_load(basis, mode):
    """The term odd in q that precone adds: -2 c s <r phi_w> theta_dot^2 q."""
    b = basis.blade
    z, w = np.polynomial.legendre.leggauss(12)
    br = basis.shapes.breaks
    lo, hi = br[:-1, None], br[1:, None]
    zeta = (lo + (hi - lo) * 0.5 * (z + 1)).ravel()
    wz = ((hi - lo) * 0.5 * w).ravel()
    mu = np.interp(zeta, b.span, b.mass_per_length) / (b.mass / b.length)
    delta = b.hub_radius / b.length
    phi_w = basis.shapes.full(zeta, 0)[mode - 1, 0]
    tip = basis.shapes.full(np.array([1.0]), 0)[mode - 1, 0, 0]
    mean = np.sum(mu * (zeta + delta) * phi_w * wz) + b.tip_mass / b.mass * (1 + delta) * tip
    beta = np.radians(b.precone)
    return -2.0 * np.cos(beta) * np.sin(beta) * mean


@pytest.mark.parametrize(
    ("name", "mode"),
    [
        ("KPM", 1),  # every term, on the flap-dominated mode
        ("KPM", 2),  # and on the edge-dominated one
        ("CM", 2),
        pytest.param("PM", 2, marks=pytest.mark.slow),
        pytest.param("KM", 1, marks=pytest.mark.slow),
    ],
)
def test_blade_lagrangian_monomials(name, mode):
    """For a tapered, twisted, pitched, preconed blade with a tip mass, the Lagrangian
    derived from the kinematics equals the generalized form with the blade coefficients,
    monomial by monomial; the only other terms are the precone's odd ones (left out of
    the models, as the steady coning deflection is out of the linear modes)."""
    basis = blade_basis(BLADE, 10.0, n_modes=3)
    terms = {str(k): v for k, v in derive_blade(name, basis, mode).items()}
    c, expected = _expected(name, mode, basis)
    for monomial, value in expected.items():
        got = terms.pop(monomial, 0.0)
        assert got == pytest.approx(value, rel=1e-10, abs=1e-13), monomial
    assert terms.pop("q*theta_dot**2") == pytest.approx(_coning_load(basis, mode), rel=1e-10)
    cubic = terms.pop("q**3*theta_dot**2", 0.0)
    assert (cubic != 0.0) == (name in ("KM", "KPM"))  # coning times the kinetic shortening
    assert all(abs(v) < 1e-13 for v in terms.values()), terms


def test_blade_without_precone_is_even_in_q():
    basis = blade_basis(BLADE.replace(precone=0.0), 10.0, n_modes=2)
    terms = {str(k): v for k, v in derive_blade("KM", basis, 2).items()}
    for odd in ("q*theta_dot**2", "q**3*theta_dot**2"):
        assert abs(terms.get(odd, 0.0)) < 1e-14
