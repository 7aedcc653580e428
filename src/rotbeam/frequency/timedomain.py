"""Independent check: integrate eq. (38) from rest at ``q = A`` and time its zero crossings."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..models.single import ConstantSpeedEquation
from ..status import STATUS_DTYPE
from .period import NOT_CONVERGED, OK, FrequencyResult, orbit_status

__all__ = ["time_domain_frequency"]


def time_domain_frequency(
    equation: ConstantSpeedEquation, amplitude: float, *, periods: int = 6, rtol: float = 1e-13
) -> FrequencyResult:
    """Frequency ratio from the zero crossings of a DOP853 solution of eq. (38).

    Starts at ``q = A``, ``q' = 0``; the crossing times are located by the solver's
    event root finding on its dense output, and the period is the least-squares
    slope of crossing time against half-period index.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) at its held speed.
    amplitude : float
        Tip amplitude ``A = q(0)`` (-).
    periods : int
        Periods integrated (their half-period crossings enter the fit).
    rtol : float
        Relative tolerance of the integrator; the absolute one is ``rtol * A``.

    Returns
    -------
    FrequencyResult
        Zero-dimensional result: ``omega / omega_n`` and its status.
    """
    status = orbit_status(equation.k1, equation.k3, equation.eps3, amplitude)
    if str(status) != OK or amplitude == 0.0:
        freq = np.sqrt(equation.k1) if str(status) == OK else np.nan
        return FrequencyResult(np.asarray(freq), np.asarray(status), "time_domain", np.zeros(()))

    def rhs(t, y):
        return (y[1], equation.acceleration(y[0], y[1]))

    def crossing(t, y):
        return y[0]

    guess = (
        2
        * math.pi
        / math.sqrt(max(equation.k1 + 0.75 * equation.k3 * amplitude**2, 1e-3 * equation.k1))
    )
    sol = solve_ivp(
        rhs,
        (0.0, (periods + 1) * guess * 3),
        (amplitude, 0.0),
        method="DOP853",
        rtol=rtol,
        atol=rtol * amplitude,
        events=crossing,
        dense_output=False,
    )
    times = sol.t_events[0]
    if sol.status != 0 or times.size < 3:  # the integrator stopped, or too few crossings
        return FrequencyResult(
            np.asarray(np.nan),
            np.asarray(NOT_CONVERGED, dtype=STATUS_DTYPE),
            "time_domain",
            np.zeros(()),
        )
    n = min(times.size, 2 * periods)
    idx = np.arange(n)
    coef = np.polyfit(idx, times[:n], 1)
    half_period = coef[0]
    resid = times[:n] - np.polyval(coef, idx)
    freq = math.pi / half_period
    return FrequencyResult(
        np.asarray(freq),
        np.asarray(OK, dtype=STATUS_DTYPE),
        "time_domain",
        np.asarray(float(np.max(np.abs(resid))) / half_period),
    )
