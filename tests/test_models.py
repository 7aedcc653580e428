"""The generalized model: Table 1 as data, eq. (36) structure, constant-speed reduction."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotbeam import VARIANTS, InputError, constant_speed_equation, hub_beam_model, mode_coefficients

TABLE1 = {"CM": range(6, 14), "PM": range(9, 14), "KM": (7, 8), "KPM": ()}


@pytest.mark.parametrize("name", list(VARIANTS))
def test_table1_vanishing(name):
    m = hub_beam_model(name, 2)
    full = mode_coefficients(2)
    for i in range(1, 14):
        expected = 0.0 if i in TABLE1[name] else full.beta(i)
        assert m.coefficients.beta(i) == expected


def test_unknown_model():
    with pytest.raises(InputError, match="model: must be one of CM, PM, KM, KPM"):
        hub_beam_model("XM", 1)


states = st.tuples(st.floats(-0.3, 0.3), st.floats(-50, 50), st.floats(-400, 400))


@settings(max_examples=40, deadline=None)
@given(
    st.floats(0, 2).filter(lambda f: abs(f - 1) > 1e-6),
    st.sampled_from(list(VARIANTS)),
    st.integers(1, 3),
)
def test_mass_matrix_symmetric_and_definiteness_limit(fraction, name, mode):
    """Symmetric always (errata E5); positive definite exactly below mass_definite_limit."""
    model = hub_beam_model(name, mode)
    limit = model.mass_definite_limit()
    q = fraction * (limit if limit is not None else 1.0)
    m = model.mass_matrix(q)
    assert m[0, 1] == m[1, 0]
    assert np.all(np.linalg.eigvalsh(m) > 0) == (q < limit if limit is not None else True)


def test_definiteness_limits():
    """CM never loses definiteness; PM mode 3 does at |q| ~ 0.27 (a model limitation)."""
    assert hub_beam_model("CM", 3).mass_definite_limit() is None
    limit = hub_beam_model("PM", 3).mass_definite_limit()
    assert 0.26 < limit < 0.28
    m = hub_beam_model("PM", 3)
    assert np.linalg.det(m.mass_matrix(limit)) == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(states, st.sampled_from(list(VARIANTS)), st.floats(-5, 5))
def test_power_balance(state, name, torque):
    """dE/dt = T theta_dot along any trajectory: a check of eq. (36) against its energy."""
    q, qd, thd = state
    m = hub_beam_model(name, 1)
    thdd, qdd = m.accelerations(q, qd, thd, torque)

    def energy_along(t):
        return m.energy(q + qd * t + 0.5 * qdd * t * t, qd + qdd * t, thd + thdd * t)

    def central(h):
        return (energy_along(h) - energy_along(-h)) / (2 * h)

    h = 1e-3 / np.sqrt(1.0 + abs(qdd) + abs(thdd))  # well inside the motion's time scale
    rate = (4 * central(h / 2) - central(h)) / 3  # Richardson: O(h^4)
    scale = abs(m.energy(q, qd, thd)) + abs(torque * thd) + 1e-3
    assert rate == pytest.approx(torque * thd, abs=1e-7 * scale)


def test_accelerations_solve_mass_matrix():
    m = hub_beam_model("KPM", 1)
    q, qd, thd, torque = 0.1, 3.0, 200.0, 2.0
    acc = np.array(m.accelerations(q, qd, thd, torque))
    lhs = m.mass_matrix(q) @ acc + m.velocity_forces(q, qd, thd) + m.elastic_forces(q)
    np.testing.assert_allclose(lhs, [m.torque_scale() * torque, 0.0], atol=1e-9)


def test_constant_speed_eps_definitions():
    """eq. (39) with the corrected betas; CM has eps_1 = 1 (docs/theory.md)."""
    c = mode_coefficients(1)
    cm = constant_speed_equation("CM", 1)
    assert cm.eps1 == pytest.approx(1.0, rel=1e-14) and cm.eps2 == cm.eps3 == cm.eps4 == 0
    kpm = constant_speed_equation("KPM", 1, speed_ratio=1.0)
    assert kpm.eps1 == pytest.approx((c.beta2 - c.beta7 - c.beta9) / c.beta4)
    assert kpm.eps2 == pytest.approx(2 * (c.beta10 - c.beta8 - c.beta11) / c.beta4)
    assert kpm.eps3 == pytest.approx(c.beta13 / c.beta4)
    assert kpm.eps4 == pytest.approx(2 * c.beta6 / c.beta5)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_constant_speed_is_q_row_of_eq36(name):
    """Eq. (38) is the q row of eq. (36) with theta_ddot = 0, in t* = omega_n t."""
    model = hub_beam_model(name, 2)
    wn = model.coefficients.omega_n
    omega = 0.8
    eq = model.constant_speed(omega)
    q, qd_star = 0.07, 0.3  # q' in t*
    qd = qd_star * wn
    _, _, _, _, mm, dm = model.inertia_terms(q)
    _, da, *_ = model.inertia_terms(q)
    thd = omega * wn
    qdd = -(dm * qd**2 - da * thd**2 + model.potential_gradient(q)) / (2 * mm)
    assert qdd / wn**2 == pytest.approx(eq.acceleration(q, qd_star), rel=1e-12)


def test_energy_conserved_by_reduced_equation():
    eq = constant_speed_equation("KM", 3, speed_ratio=1.0)
    q, qd = 0.05, 0.2
    h = 1e-6
    qdd = eq.acceleration(q, qd)
    e = [eq.energy(q + qd * t + 0.5 * qdd * t * t, qd + qdd * t) for t in (-h, h)]
    assert (e[1] - e[0]) / (2 * h) == pytest.approx(0.0, abs=1e-8)


def test_scales_convert_the_ratios_once_and_back():
    """A model's scales turn Omega, omega/omega_n and A into rpm, Hz and metres and back
    exactly (Table 2, mode 1: omega_n = 163.79 rad/s, L = 0.4 m), arrays and scalars alike."""
    import math

    import numpy as np

    from rotbeam import multimode_model

    s = hub_beam_model("PM", 1).scales
    assert s.omega_n == pytest.approx(163.7927, rel=1e-6) and s.length == 0.4
    assert s.rpm(1.0) == pytest.approx(163.7927 * 60 / (2 * math.pi), rel=1e-6)
    assert s.hz(1.0) == pytest.approx(26.0683, rel=1e-5)
    assert s.tip_deflection_m(0.1) == pytest.approx(0.04, rel=1e-15)
    x = np.array([0.0, 0.3, 1.7])
    for there, back in (
        (s.rpm, s.speed_ratio),
        (s.hz, s.frequency_ratio),
        (s.tip_deflection_m, s.amplitude),
    ):
        np.testing.assert_allclose(back(there(x)), x, rtol=1e-15, atol=0)
        assert isinstance(there(0.5), float)
    m = multimode_model("KM", 3)
    assert m.scales(1).omega_n == pytest.approx(s.omega_n, rel=1e-14)
    assert m.scales(2).omega_n / m.scales(1).omega_n == pytest.approx(
        (4.69409 / 1.87510) ** 2, rel=1e-5
    )
