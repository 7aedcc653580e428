"""The plain-Python path: SciPy's DOP853 with a Python right-hand side.

Used for user torque callables (which cannot run inside the Numba kernel) and as
the baseline of ``benchmarks/bench_simulation.py``. The right-hand side is
:meth:`HubBeamModel.accelerations` (eq. 36), the state ``(theta, q, theta_dot,
q_dot)`` as in the kernel, and the run is split at ``torque_end`` so that a step
ends there, as in the kernel.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp

from ..models import HubBeamModel
from .options import SimulationOptions

__all__ = ["integrate_python", "python_rhs"]


def python_rhs(model: HubBeamModel, torque: Callable[[float], float]) -> Callable:
    """``f(t, y)`` of eq. (36) in plain Python, ``torque(t)`` in N m."""

    def rhs(t: float, y: np.ndarray) -> list[float]:
        th_dd, q_dd = model.accelerations(y[1], y[3], y[2], torque(t))
        return [y[2], y[3], th_dd, q_dd]

    return rhs


def integrate_python(
    model: HubBeamModel,
    torque: Callable[[float], float],
    *,
    duration: float,
    torque_end: float,
    sample_interval: float,
    options: SimulationOptions = SimulationOptions(),
) -> dict:
    """Integrate eq. (36) with SciPy; same outputs as the kernel's ``integrate``.

    Returns a dict with ``status`` (kernel code), ``t_reached``, ``nfev``, ``steps``,
    ``samples`` (n, 4), ``energy_drift``, ``momentum_drift``, ``theta_break``,
    ``theta_end``.
    """
    from . import _kernel as k

    rhs = python_rhs(model, torque)
    limit = options.deflection_limit

    def diverged(t, y):
        return limit - abs(y[1])

    diverged.terminal = True  # type: ignore[attr-defined]  # solve_ivp reads it
    n = int(np.floor(duration / sample_interval + 1e-9)) + 1
    t_samples = np.arange(n) * sample_interval
    kw = dict(
        method="DOP853",
        rtol=options.rtol,
        atol=options.atol,
        max_step=options.max_step,
        events=diverged,
    )
    y = np.zeros(4)
    out = []
    nfev = steps = 0
    status = k.OK
    t_reached = 0.0
    theta_break = 0.0
    e_drift = p_drift = 0.0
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
        if sol.status == 1:
            status = k.UNSTABLE
            t_reached = float(sol.t_events[0][0])
            break
        if sol.status != 0:
            status = k.STEP_TOO_SMALL
            break
        if t0 >= torque_end:  # torque-free: invariants relative to the state at t0
            q, qd, thd = sol.y[1], sol.y[3], sol.y[2]
            e = np.asarray(model.energy(q, qd, thd))
            p = np.asarray(model.angular_momentum(q, qd, thd))
            e_drift = float(np.max(np.abs(e - e[0])) / abs(e[0]))
            p_drift = float(np.max(np.abs(p - p[0])) / abs(p[0]))
            theta_break = float(sol.y[0, 0])
        y = sol.y[:, -1]
    samples = np.concatenate(out) if out else np.zeros((0, 4))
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
    )
