"""The exact reference started on the KM NNM: initial state, and the mixing it removes."""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam.blade.beam import TABLE2
from rotbeam.modes.cantilever import cantilever_mode
from rotbeam.reference.initial import initial_state, nnm_start


def test_nnm_start_is_a_turning_point_of_the_tip():
    s = nnm_start(TABLE2, 2, 1.0, 0.1, n_modes=6)
    assert s.status == "ok"
    assert s.shape_coeffs.sum() == pytest.approx(1.0, abs=1e-12)
    omega_n = cantilever_mode(2).k ** 2 * np.sqrt(TABLE2.beta_squared)
    # the tip is at rest (phase condition) though the modal velocities are not all zero
    assert abs(s.velocity_coeffs.sum()) < 1e-9 * omega_n
    assert np.max(np.abs(s.velocity_coeffs)) > 1e-6 * omega_n


def test_initial_velocity_is_the_modal_rate_without_stretching():
    """Hub-frame rates: dy/dt = l sum qdot phi at the nodes, and x' dx'/dt + y' dy'/dt = 0."""
    s = nnm_start(TABLE2, 2, 1.0, 0.1, n_modes=6)
    omega = 1.0 * cantilever_mode(2).k ** 2 * np.sqrt(TABLE2.beta_squared)
    ea = 1e7 * TABLE2.flexural_rigidity / TABLE2.length**2
    kw = dict(elements=8, amplitude=0.1, shape_coeffs=s.shape_coeffs, hub_speed=omega,
              axial_stiffness=ea)  # fmt: skip
    rest = initial_state(TABLE2, **kw)
    moving = initial_state(TABLE2, **kw, velocity_coeffs=s.velocity_coeffs)
    rate = moving.velocities - rest.velocities
    zeta = moving.s / TABLE2.length
    phi = np.array([cantilever_mode(i + 1)(zeta) for i in range(6)])
    np.testing.assert_allclose(rate[:, 1], TABLE2.length * s.velocity_coeffs @ phi, atol=1e-12)
    c = moving.coordinates
    np.testing.assert_allclose(c[:, 2] * rate[:, 2] + c[:, 3] * rate[:, 3], 0.0, atol=1e-12)
    assert rate[0, 0] == 0.0 and np.all(rate[0, 1:] == 0.0)  # clamped root


@pytest.mark.slow
def test_nnm_start_removes_the_mixing_at_mode_2():
    """Mode 2, theta_dot = omega_2, A = 0.05: the released linear shape is 'mixed'
    (about 14 % other lines), the NNM start is clean (< 2 % outside the fundamental's
    harmonics)."""
    pytest.importorskip("exudyn")
    from rotbeam.reference import ReferenceOptions, reference_frequency

    nnm = reference_frequency(2, 1.0, 0.05, options=ReferenceOptions(shape="nnm", richardson=False))
    lin = reference_frequency(2, 1.0, 0.05, options=ReferenceOptions(richardson=False))
    assert lin.status == "mixed" and lin.mixing > 0.1
    assert nnm.status == "ok" and nnm.mixing < 0.02
    assert abs(nnm.tip_amplitude - 0.05) < 0.002
