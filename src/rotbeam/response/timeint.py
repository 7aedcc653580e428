r"""Direct time integration of the held-speed equations: the independent check of HB.

:func:`polynomial_rhs` integrates any :class:`~rotbeam.models.equations.PolynomialSystem`
(free vibration of the N-mode models, shooting of NNMs, the forced single mode), with the
harmonic balance's own compiled term kernel.

:func:`steady_state` integrates eq. (40) with damping in the time ``t* = omega_n t``
with SciPy's DOP853 at tight tolerances until the transient has decayed (it decays like
:math:`e^{-\zeta t^*}`), then measures :math:`\max|q|` over the last period from the located extrema
(events ``q' = 0``). Used by the tests and as the brute-force baseline of the benchmark.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ..models.equations import PolynomialSystem, from_equation
from ..models.single import ConstantSpeedEquation
from ..results import Result

__all__ = ["SteadyState", "polynomial_rhs", "steady_state", "sweep"]


@dataclass(frozen=True)
class SteadyState(Result):
    """Outcome of one long integration.

    Parameters
    ----------
    frequency : float
        Excitation frequency ratio ``w`` (over omega_n).
    amplitude : float
        ``max|q|`` over the last period (tip deflection / l).
    drift : float
        Change of that maximum between the last two periods (a convergence indicator).
    state : ndarray
        The final ``(q, q')``, ready to seed the next frequency of a sweep.
    periods : int
        Excitation periods integrated.
    status : str
        ``"ok"`` or ``"failed"`` (the integrator's failure).
    message : str
        What happened.
    """

    frequency: float
    amplitude: float
    drift: float
    state: np.ndarray
    periods: int
    status: str
    message: str


def polynomial_rhs(
    system: PolynomialSystem, *, time_scale: float = 1.0, frequency: float = 0.0
) -> Callable[[float, np.ndarray], np.ndarray]:
    """The right-hand side of a :class:`~rotbeam.models.equations.PolynomialSystem` for
    :func:`scipy.integrate.solve_ivp`, compiled: the same term kernel as the harmonic balance.

    Parameters
    ----------
    system : PolynomialSystem
        The held-speed equations (time ``t* = omega_{n,m} t``), with its force vector.
    time_scale : float
        ``s`` with ``t* = s tau``: the integration runs in the caller's time ``tau``
        (``s = k_m^2`` for ``tau = beta t``), the state is ``(q, dq/dtau)``.
    frequency : float
        Excitation frequency ``w`` (over ``omega_{n,m}``): the force is ``f sin(w t*)``.

    Returns
    -------
    callable
        ``f(tau, y) -> dy/dtau`` (``y`` of size ``2N``).
    """
    from ._nkernels import acceleration, present

    arrays = system.arrays
    inertia, gyro = present(arrays[1], arrays[2], arrays[3])
    force = np.ascontiguousarray(system.force, dtype=float)
    s, w = float(time_scale), float(frequency)

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        return acceleration(
            np.asarray(y, dtype=float), s, float(t), w, force, *arrays, inertia, gyro
        )

    return rhs


def _period_max(
    f, t0: float, y0: np.ndarray, period: float, rtol: float, atol: float
) -> tuple[float, np.ndarray]:
    def ext(t, y):
        return y[1]

    sol = solve_ivp(
        f,
        (t0, t0 + period),
        y0,
        method="DOP853",
        rtol=rtol,
        atol=atol,
        events=ext,
        dense_output=False,
    )
    peaks = [abs(y[0]) for y in sol.y_events[0]] + [abs(y0[0]), abs(sol.y[0, -1])]
    return max(peaks), sol.y[:, -1]


def steady_state(
    equation: ConstantSpeedEquation,
    frequency: float,
    *,
    force: float,
    damping: float,
    initial: tuple[float, float] = (0.0, 0.0),
    decay: float = 1e-10,
    max_periods: int = 20000,
    rtol: float = 1e-11,
    atol: float = 1e-13,
) -> SteadyState:
    """Integrate until the transient decays by ``decay``, then measure ``max|q|``.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Reduced equation (38).
    frequency : float
        Excitation frequency ratio ``w`` (over omega_n).
    force, damping : float
        ``F`` and ``zeta > 0`` of eq. (40) with damping.
    initial : (float, float)
        ``(q, q')`` at ``t* = 0``.
    decay : float
        Transient reduction factor: integrates ``ln(1/decay)/zeta`` time units (the
        slowest free decay rate is ``zeta / m_max``, ``m`` close to 1 here), rounded up to
        whole periods and at most ``max_periods``.
    max_periods : int
        Cap on the integrated excitation periods.
    rtol, atol : float
        Tolerances of the DOP853 integration.

    Returns
    -------
    SteadyState
        The amplitude of the last period and its drift, with a status.
    """
    period = 2.0 * np.pi / frequency
    f = polynomial_rhs(from_equation(equation, force=force, damping=damping), frequency=frequency)
    span = np.log(1.0 / decay) / max(damping, 1e-12)
    periods = int(min(max_periods, np.ceil(span / period)))
    sol = solve_ivp(
        f,
        (0.0, periods * period),
        np.asarray(initial, float),
        method="DOP853",
        rtol=rtol,
        atol=atol,
    )
    if not sol.success:
        return SteadyState(
            frequency, np.nan, np.nan, np.asarray(initial, float), periods, "failed", sol.message
        )
    y = sol.y[:, -1]
    t_end = periods * period
    a1, y = _period_max(f, t_end, y, period, rtol, atol)
    a2, y = _period_max(f, t_end + period, y, period, rtol, atol)
    return SteadyState(
        frequency, a2, abs(a2 - a1), y, periods + 2, "ok", f"integrated {periods + 2} periods"
    )


def sweep(
    equation: ConstantSpeedEquation,
    frequencies: Iterable[float],
    *,
    force: float,
    damping: float,
    **kwargs: Any,
) -> list[SteadyState]:
    """Brute-force frequency sweep: each steady state seeds the next frequency.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Reduced equation (38).
    frequencies : iterable of float
        Excitation frequency ratios ``w`` (over omega_n), in sweep order.
    force, damping : float
        ``F`` and ``zeta > 0`` of eq. (40) with damping.
    **kwargs
        Passed to :func:`steady_state` (``decay``, ``max_periods``, ``rtol``, ``atol``).

    Returns
    -------
    list of SteadyState
        One per frequency; a failed one does not seed the next.
    """
    out, state = [], (0.0, 0.0)
    for w in frequencies:
        s = steady_state(equation, float(w), force=force, damping=damping, initial=state, **kwargs)
        out.append(s)
        if s.status == "ok":
            state = tuple(s.state)
    return out
