"""The SciPy path: SciPy's DOP853 with a right-hand side called from Python.

Used for user torque callables (which cannot run inside the Numba kernel) and as
the baseline of ``benchmarks/bench_simulation.py``. One mode: the right-hand side is
:meth:`HubBeamModel.accelerations` (eq. 36) in plain Python, state ``(theta, q,
theta_dot, q_dot)``. N modes: the compiled N-mode right-hand side of the kernel
(:func:`._nmode.nmode_rhs_into`), called once per evaluation with the torque of the
user's function, state ``(theta, q_1..q_N, theta_dot, q_dot_1..q_dot_N, W)``. The run
is split at ``torque_end`` so that a step ends there, as in the kernel.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, cast

import numpy as np
from scipy.integrate import solve_ivp

from ..models.single import HubBeamModel
from .options import SimulationOptions

if TYPE_CHECKING:
    from .system import System

__all__ = ["integrate_python", "python_rhs"]


def python_rhs(model: HubBeamModel, torque: Callable[[float], float]) -> Callable:
    """``f(t, y)`` of eq. (36) in plain Python, ``torque(t)`` in N m."""

    def rhs(t: float, y: np.ndarray) -> list[float]:
        th_dd, q_dd = model.accelerations(y[1], y[3], y[2], torque(t))
        return [y[2], y[3], th_dd, q_dd]

    return rhs


def _nmode_rhs(params: np.ndarray, n_modes: int, torque: Callable[[float], float]) -> Callable:
    """``f(t, y)`` of the N-mode free-hub system, the compiled kernel's own equations."""
    from ._nmode import nmode_rhs_into, workspace_size

    K = np.zeros((1, 2 * n_modes + 3))
    ws = np.zeros(workspace_size(n_modes))

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        nmode_rhs_into(False, t, y, params, 0.0, 0.0, float(torque(t)), K, 0, ws)
        return K[0].copy()

    return rhs


def integrate_python(
    sys_: System,
    torque: Callable[[float], float],
    *,
    duration: float,
    torque_end: float,
    sample_interval: float,
    options: SimulationOptions = SimulationOptions(),
) -> dict:
    """Integrate the free-hub system of ``sys_`` with SciPy; the kernel's outputs.

    Returns a dict with ``status`` (kernel code), ``t_reached``, ``nfev``, ``steps``,
    ``samples`` (n, state size), ``energy_drift``, ``momentum_drift``, ``theta_break``,
    ``theta_end`` and ``work_balance_drift`` (N modes: ``max |E - W - E(0)| / max |E|``
    over the samples; one mode: -1).
    """
    from . import _kernel as k
    from ._nmode import nmode_invariants, workspace_size

    n = sys_.n_modes
    nmode = sys_.state_size != k.NY
    if nmode:
        rhs = _nmode_rhs(sys_.params, n, torque)
        ws = np.zeros(workspace_size(n))

        def invariants(Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            e, p = zip(*(nmode_invariants(False, y, sys_.params, 0.0, ws)[:2] for y in Y.T))
            return np.array(e), np.array(p)
    else:
        model = cast(HubBeamModel, sys_.model)
        rhs = python_rhs(model, torque)

        def invariants(Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            q, thd, qd = Y[1], Y[2], Y[3]
            e = np.asarray(model.energy(q, qd, thd))
            return e, np.asarray(model.angular_momentum(q, qd, thd))

    limit = options.deflection_limit

    def diverged(t, y):  # the tip (every phi_i(1) = 1) or any modal coordinate
        q = y[1 : 1 + n]
        return limit - max(abs(float(np.sum(q))), float(np.max(np.abs(q))))

    diverged.terminal = True  # type: ignore[attr-defined]  # solve_ivp reads it
    count = int(np.floor(duration / sample_interval + 1e-9)) + 1
    t_samples = np.arange(count) * sample_interval
    kw = dict(
        method="DOP853",
        rtol=options.rtol,
        atol=options.atol,
        max_step=options.max_step,
        events=diverged,
    )
    y = np.zeros(sys_.state_size)
    out = []
    nfev = steps = 0
    status = k.OK
    t_reached = 0.0
    theta_break = 0.0
    e_drift = p_drift = 0.0
    balance = [0.0, 0.0]  # max |E - W - E(0)|, max |E|
    for t0, t1 in ((0.0, torque_end), (torque_end, duration)):
        if t1 <= t0:
            continue
        last = t1 >= duration
        inside = t_samples[(t_samples >= t0) & ((t_samples <= t1) if last else (t_samples < t1))]
        t_eval = np.unique(np.concatenate([[t0], inside, [t1]]))
        sol = solve_ivp(rhs, (t0, t1), y, t_eval=t_eval, **kw)
        nfev += sol.nfev
        steps += sol.nfev // 12  # SciPy does not report steps: 12 evaluations each
        keep = np.isin(sol.t, inside)
        out.append(sol.y.T[keep])
        t_reached = float(sol.t[-1]) if sol.t.size else t0
        if nmode and sol.t.size:
            e, _ = invariants(sol.y)
            balance[0] = max(balance[0], float(np.max(np.abs(e - sol.y[-1]))))
            balance[1] = max(balance[1], float(np.max(np.abs(e))))
        if sol.status == 1:
            status = k.UNSTABLE
            t_reached = float(sol.t_events[0][0])
            break
        if sol.status != 0:
            status = k.STEP_TOO_SMALL
            break
        if t0 >= torque_end:  # torque-free: invariants relative to the state at t0
            e, p = invariants(sol.y)
            e_drift = float(np.max(np.abs(e - e[0])) / abs(e[0]))
            p_drift = float(np.max(np.abs(p - p[0])) / abs(p[0]))
            theta_break = float(sol.y[0, 0])
        y = sol.y[:, -1]
    samples = np.concatenate(out) if out else np.zeros((0, sys_.state_size))
    return dict(
        status=status,
        t_reached=t_reached,
        nfev=nfev,
        steps=steps,
        samples=samples,
        energy_drift=e_drift,
        momentum_drift=p_drift,
        theta_break=theta_break,
        theta_end=float(y[0]) if status == k.OK else 0.0,
        work_balance_drift=balance[0] / max(balance[1], 1e-300) if nmode else -1.0,
    )
