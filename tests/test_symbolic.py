"""An independent SymPy derivation from the Lagrangians agrees with eq. (36) term by term."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from rotbeam import VARIANTS, BeamHub, hub_beam_model
from rotbeam.symbolic import derive, shortening_series

BEAMS = [
    BeamHub(),
    BeamHub(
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
