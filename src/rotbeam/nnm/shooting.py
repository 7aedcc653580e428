r"""NNM orbits by shooting: the independent check of the harmonic balance.

The orbit is found in the state space of the N-mode held-speed equations exactly as
:mod:`rotbeam.models.nmode` integrates them (its own compiled right-hand side, in the time
:math:`\tau = \beta t`, DOP853 through :func:`scipy.integrate.solve_ivp`): unknowns the
initial state :math:`(q_0, q'_0)` and the period :math:`T`; equations periodicity
:math:`y(T) = y_0`, the phase condition :math:`\sum_i q'_{0,i} = 0` and the amplitude
:math:`\sum_i q_{0,i} = A`. The system has one equation more than unknowns but is
consistent (energy conservation makes one periodicity equation redundant), so Gauss-Newton
(least squares) converges quadratically. The Jacobian, and at the end the monodromy
matrix, are taken by central differences of the flow, so nothing is shared with the HB
code but the model's tensors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..models.nmode import multimode_model
from ..modes.cantilever import cantilever_mode
from ..response.timeint import polynomial_rhs

__all__ = ["ShootingOrbit", "shoot_orbit"]

_MAX_ITERATIONS = 20


@dataclass(frozen=True)
class ShootingOrbit:
    """A periodic orbit found by shooting.

    Attributes
    ----------
    frequency_ratio : float
        ``omega / omega_{n,mode}``.
    initial_state : numpy.ndarray
        ``(2N,)``: ``q`` and ``dq/dt*`` (``t* = omega_{n,mode} t``) at the turning point.
    multipliers : numpy.ndarray
        ``(2N,)`` Floquet multipliers of the finite-difference monodromy matrix.
    residual : float
        Max-norm of the periodicity defect.
    converged : bool
    iterations : int
    """

    frequency_ratio: float
    initial_state: np.ndarray
    multipliers: np.ndarray
    residual: float
    converged: bool
    iterations: int


def _flow(rhs, y0: np.ndarray, period: float, rtol: float) -> np.ndarray:
    sol = solve_ivp(rhs, (0.0, period), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    if sol.status != 0:
        raise RuntimeError(sol.message)
    return sol.y[:, -1]


def shoot_orbit(
    model: str,
    n_modes: int,
    mode: int,
    speed_ratio: float,
    amplitude: float,
    guess_state: np.ndarray,
    guess_frequency: float,
    *,
    rtol: float = 1e-12,
    tolerance: float = 1e-11,
    beam=None,
) -> ShootingOrbit:
    """Shoot the NNM orbit of tip amplitude ``A`` from a guess (e.g. the HB orbit).

    Parameters
    ----------
    model, n_modes, mode, speed_ratio
        As :func:`rotbeam.nnm.nnm_backbone`.
    amplitude : float
        Tip deflection / l at the turning point.
    guess_state : numpy.ndarray
        ``(2N,)`` initial ``q`` and ``dq/dt*``.
    guess_frequency : float
        Frequency ratio guess.
    rtol : float
        DOP853 relative tolerance.
    tolerance : float
        Stop when the defect and the update are below this.
    """
    from ..blade.beam import TABLE2

    m = multimode_model(model, n_modes, TABLE2 if beam is None else beam)
    km2 = cantilever_mode(mode).k ** 2
    rhs = polynomial_rhs(m.held_speed(speed_ratio, mode=mode), time_scale=km2)
    n = n_modes
    # unknowns in tau time: z = [q0, q0_tau, T_tau]
    z = np.concatenate(
        [guess_state[:n], guess_state[n:] * km2, [2.0 * math.pi / (guess_frequency * km2)]]
    )

    def defect(z: np.ndarray) -> np.ndarray:
        yT = _flow(rhs, z[: 2 * n], z[-1], rtol)
        return np.concatenate([yT - z[: 2 * n], [z[n : 2 * n].sum(), z[:n].sum() - amplitude]])

    F = defect(z)
    converged, iterations = False, 0
    while iterations < _MAX_ITERATIONS:
        iterations += 1
        J = np.empty((F.size, z.size))
        for k in range(z.size):
            h = 1e-6 * max(1.0, abs(z[k])) if k == z.size - 1 else 1e-6 * max(amplitude, 1e-3)
            zp, zm = z.copy(), z.copy()
            zp[k] += h
            zm[k] -= h
            J[:, k] = (defect(zp) - defect(zm)) / (2.0 * h)
        dz = np.linalg.lstsq(J, -F, rcond=None)[0]
        z = z + dz
        F = defect(z)
        if np.max(np.abs(F)) < tolerance and np.max(np.abs(dz)) < max(tolerance, 1e-10):
            converged = True
            break
    # monodromy by central differences of the flow over one period
    y0, T = z[: 2 * n], z[-1]
    Phi = np.empty((2 * n, 2 * n))
    for k in range(2 * n):
        h = 1e-6 * max(amplitude, 1e-3)
        yp, ym = y0.copy(), y0.copy()
        yp[k] += h
        ym[k] -= h
        Phi[:, k] = (_flow(rhs, yp, T, rtol) - _flow(rhs, ym, T, rtol)) / (2.0 * h)
    mu = np.linalg.eigvals(Phi)
    state = np.concatenate([y0[:n], y0[n:] / km2])
    return ShootingOrbit(
        2.0 * math.pi / (T * km2),
        state,
        mu[np.argsort(-np.abs(mu), kind="stable")],
        float(np.max(np.abs(F))),
        converged,
        iterations,
    )
