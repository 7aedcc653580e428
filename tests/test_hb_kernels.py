"""The compiled N-DOF harmonic-balance kernels against independent forms.

The kernels take shortcuts for speed: copies compiled for 1-4 degrees of freedom, zero
tensors skipped, the Jacobian at a converged point left unassembled, a Paterson-Stockmeyer
matrix exponential, half-period Floquet maps for half-wave symmetric orbits, and a
Newton stopping rule that trusts quadratic convergence. Each is checked here against a
form that takes none of them.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from rotbeam.models.nmode import multimode_model
from rotbeam.response import frequency_response, harmonic_basis, hbcore
from rotbeam.response._nkernels import expm_small, newton_converged


@pytest.mark.parametrize(("model", "n_modes"), [("KM", 3), ("PM", 3), ("KM", 5)])
def test_n_dof_jacobian_matches_finite_differences(model, n_modes):
    """KM has every tensor (M2, T, G), PM none of the optional ones; N = 5 takes the
    generic loops, N = 3 the copy compiled for its size."""
    system = multimode_model(model, n_modes).held_speed(
        1.0, mode=1, force=np.eye(n_modes)[0] * 0.01, damping=0.02
    )
    basis = harmonic_basis(3)
    rng = np.random.default_rng(5)
    x, w = 0.02 * rng.standard_normal(n_modes * basis.size), 1.3
    R, J = hbcore.residual(system, basis, x, w)
    h = 1e-6
    fd = np.column_stack(
        [
            (
                hbcore.residual(system, basis, x + h * e, w)[0]
                - hbcore.residual(system, basis, x - h * e, w)[0]
            )
            / (2 * h)
            for e in np.eye(x.size)
        ]
    )
    fdw = (
        hbcore.residual(system, basis, x, w + h)[0] - hbcore.residual(system, basis, x, w - h)[0]
    ) / (2 * h)
    scale = np.abs(J).max()
    assert np.max(np.abs(J[:, : x.size] - fd)) < 1e-7 * scale
    assert np.max(np.abs(J[:, x.size] - fdw)) < 1e-7 * scale


@pytest.mark.parametrize("n", [2, 6, 7])
@pytest.mark.parametrize("norm", [1e-3, 0.4, 3.0, 40.0])
def test_matrix_exponential_matches_scipy(n, norm):
    rng = np.random.default_rng(n)
    a = rng.standard_normal((n, n))
    a *= norm / np.abs(a).sum(axis=0).max()
    ref = scipy.linalg.expm(a)
    assert np.max(np.abs(expm_small(a) - ref)) < 2e-14 * max(1.0, np.abs(ref).max()) * (1.0 + norm)


def test_newton_stopping_rule():
    """Quadratic contraction is trusted, linear contraction is not."""
    floor, tol = 1e-9, 1e-11
    assert newton_converged(1e-12, tol, 1e-10, 0.0, floor)  # the update itself is small
    assert not newton_converged(1e-10, tol, 1e-12, 1e-6, floor)  # residual too large
    # quadratic: 1e-3 -> 1e-6 predicts 1e-12 next
    assert newton_converged(1e-12, tol, 1e-6, 1e-3, floor)
    # linear (halving): the next update would still be 5e-7
    assert not newton_converged(1e-12, tol, 1e-6, 2e-6, floor)
    assert not newton_converged(1e-12, tol, 1e-6, 0.0, floor)  # no history yet


def test_newton_solutions_meet_the_stated_accuracy():
    """The points a branch accepts are within the update floor of an exact Newton fixed
    point: more iterations from them move them by less than 1e-9."""
    system = multimode_model("KM", 3).held_speed(
        1.0, mode=1, force=np.array([0.005, 0.0, 0.0]), damping=0.01
    )
    basis = harmonic_basis(5)
    curve = frequency_response(system, harmonics=5, freq_range=(0.8, 2.5), stability=False)
    assert curve.status == "ok"
    worst = 0.0
    for x, w in zip(curve.coefficients[::7], curve.frequency[::7]):
        y = x.copy()
        for _ in range(3):
            R, J = hbcore.residual(system, basis, y, w)
            y = y - np.linalg.solve(J[:, : y.size], R)
        worst = max(worst, float(np.max(np.abs(y - x))))
    assert worst < 1e-9


@pytest.fixture(scope="module")
def pm_branch():
    system = multimode_model("PM", 3).held_speed(
        1.0, mode=1, force=np.array([0.005, 0.0, 0.0]), damping=0.01
    )
    curve = frequency_response(system, harmonics=5, freq_range=(0.8, 2.5))
    return system, harmonic_basis(5), curve


def test_half_period_map_squared_is_the_full_period_map(pm_branch, monkeypatch):
    """Odd-only orbits of the cubic PM model: the default (half period, squared) equals
    integrating the whole period."""
    system, basis, curve = pm_branch
    X, w = curve.coefficients, curve.frequency
    from rotbeam.response._nkernels import sampled_derivatives_many

    A3 = sampled_derivatives_many(
        basis.value, basis.d1, basis.d2, X.reshape(len(w), 3, -1).copy(), w, *system.arrays
    )
    assert hbcore._pi_periodic(A3, basis.harmonics).all()
    half = hbcore.monodromies(system, basis, X, w)
    monkeypatch.setattr(hbcore, "_pi_periodic", lambda A3, h: np.zeros(A3.shape[2], bool))
    full = hbcore.monodromies(system, basis, X, w)
    assert np.max(np.abs(half - full)) < 1e-12 * np.abs(full).max()


@pytest.mark.parametrize("name", ["PM", "KM"])
def test_half_period_map_one_mode(name, monkeypatch):
    """Eq. (40) is odd in q (KM's eps3 terms too): its orbits are half-wave symmetric,
    and the RK4 half-period map squared (Liouville-scaled) equals the full-period one."""
    import rotbeam
    from rotbeam.models.equations import from_equation

    eq = rotbeam.constant_speed_equation(name, 1, 1.0)
    system = from_equation(eq, force=0.01, damping=0.02)
    curve = frequency_response(system, harmonics=5, freq_range=(0.9, 1.6), stability=False)
    basis = harmonic_basis(5)
    X, w = curve.coefficients[::5], curve.frequency[::5]
    half = hbcore.monodromies(system, basis, X, w)
    monkeypatch.setattr(hbcore, "_pi_periodic", lambda A3, h: np.zeros(A3.shape[2], bool))
    full = hbcore.monodromies(system, basis, X, w)
    assert np.max(np.abs(half - full)) < 1e-10 * np.abs(full).max()


def test_quadratic_terms_break_half_wave_symmetry():
    """KM has the Coriolis term G(q) q', even in the harmonics it feeds: its orbits are
    not half-wave symmetric and take the whole period."""
    system = multimode_model("KM", 3).held_speed(
        1.0, mode=1, force=np.array([0.005, 0.0, 0.0]), damping=0.01
    )
    basis = harmonic_basis(5)
    curve = frequency_response(system, harmonics=5, freq_range=(1.0, 1.3), stability=False)
    from rotbeam.response._nkernels import sampled_derivatives_many

    X, w = curve.coefficients, curve.frequency
    A3 = sampled_derivatives_many(
        basis.value, basis.d1, basis.d2, X.reshape(len(w), 3, -1).copy(), w, *system.arrays
    )
    assert not hbcore._pi_periodic(A3, basis.harmonics).any()
