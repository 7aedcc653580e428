r"""The single-mode hub-beam system, eq. (36), inside the compiled integrator.

State ``(theta, q, theta_dot, q_dot)``; the model is the 10-number parameter
vector of :func:`model_parameters`. ``COUPLED``: hub free under the sin^2 torque
pulse; ``PRESCRIBED``: hub motion given (:func:`hub_motion`), the q row only.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

COUPLED = 0
PRESCRIBED = 1

# parameter vector layout (units m_b l^2 / 2; see HubBeamModel)
P_B1, P_C2, P_C4, P_B3, P_B12, P_B4, P_B13, P_K1, P_K3, P_TS = range(10)
N_PARAMS = 10
NY = 4  # state (theta, q, theta_dot, q_dot)


def model_parameters(model) -> np.ndarray:
    """The parameter vector of one :class:`~rotbeam.HubBeamModel` (the only mapping).

    ``(beta1, c2, c4, beta3, beta12, beta4, beta13, beta^2 beta5, beta^2 beta6,
    2/(m_b l^2))``: ``a = p0 + p1 q^2 + p2 q^4``, ``b = p3 + p4 q^2``,
    ``m = p5 + p6 q^2``, ``V = p7 q^2 + p8 q^4``; ``p9`` scales the torque (1/(kg m^2)).
    """
    c = model.coefficients
    return np.array(
        [
            c.beta1,
            model.c2,
            model.c4,
            c.beta3,
            c.beta12,
            c.beta4,
            c.beta13,
            c.beta_squared * c.beta5,
            c.beta_squared * c.beta6,
            model.torque_scale(),
        ],
        dtype=np.float64,
    )


@njit(cache=True, inline="always")
def sin2_torque(t, drive):
    """The sin^2 pulse ``T0 sin^2(pi t / tau)`` on ``[0, tau)`` (N m)."""
    if 0.0 <= t < drive[1]:
        s = math.sin(math.pi * t / drive[1])
        return drive[0] * s * s
    return 0.0


@njit(cache=True)
def hub_motion(t, drive):
    """``(theta_dot, theta_ddot)`` of the prescribed hub motion at ``t``."""
    w = drive[0]
    ts = drive[1]
    if ts > 0.0 and t < ts:
        x = 2.0 * math.pi * t / ts
        return w / ts * (t - ts / (2.0 * math.pi) * math.sin(x)), w / ts * (1.0 - math.cos(x))
    return w, 0.0


@njit(cache=True)
def _rhs(kind, t, y1, y2, y3, p, drive):
    """``dy/dt`` of the state ``(theta, q, theta_dot, q_dot)`` as a 4-tuple.

    ``p`` and ``drive`` are tuples (passed by value: no reference counting).
    """
    q = y1
    q_d = y3
    q2 = q * q
    da = 2.0 * p[P_C2] * q + 4.0 * p[P_C4] * q2 * q
    b = p[P_B3] + p[P_B12] * q2
    m = p[P_B4] + p[P_B13] * q2
    dm = 2.0 * p[P_B13] * q
    dv = 2.0 * p[P_K1] * q + 4.0 * p[P_K3] * q2 * q
    if kind == COUPLED:
        th_d = y2
        a = p[P_B1] + p[P_C2] * q2 + p[P_C4] * q2 * q2
        db = 2.0 * p[P_B12] * q
        torque = sin2_torque(t, drive)
        r1 = p[P_TS] * torque - (2.0 * da * th_d * q_d + db * q_d * q_d)
        r2 = -(dm * q_d * q_d - da * th_d * th_d + dv)
        det = 4.0 * a * m - b * b
        return th_d, q_d, (2.0 * m * r1 - b * r2) / det, (2.0 * a * r2 - b * r1) / det
    # prescribed: theta and theta_dot follow the given motion exactly; the q row of eq. 36
    th_d, th_dd = hub_motion(t, drive)
    return th_d, q_d, th_dd, -(b * th_dd + dm * q_d * q_d - da * th_d * th_d + dv) / (2.0 * m)


@njit(cache=True, inline="always")
def rhs_into(kind, t, y, p, drive, K, row):
    f0, f1, f2, f3 = _rhs(kind, t, y[1], y[2], y[3], p, drive)
    K[row, 0] = f0
    K[row, 1] = f1
    K[row, 2] = f2
    K[row, 3] = f3


@njit(cache=True)
def invariants(kind, t, y1, y2, y3, p, drive):
    """``(energy, angular momentum)`` in units of ``m_b l^2 / 2`` (see models.py).

    COUPLED: the Jacobi integral ``a th'^2 + b th' q' + m q'^2 + V`` and
    ``p_theta = 2 a th' + b q'``. PRESCRIBED: the Jacobi integral of the q equation
    at constant hub speed, ``m q'^2 + V - a th'^2``; no angular momentum (0).
    """
    q = y1
    th_d = y2 if kind == COUPLED else hub_motion(t, drive)[0]
    q_d = y3
    q2 = q * q
    a = p[P_B1] + p[P_C2] * q2 + p[P_C4] * q2 * q2
    b = p[P_B3] + p[P_B12] * q2
    m = p[P_B4] + p[P_B13] * q2
    v = p[P_K1] * q2 + p[P_K3] * q2 * q2
    if kind == COUPLED:
        return a * th_d * th_d + b * th_d * q_d + m * q_d * q_d + v, 2.0 * a * th_d + b * q_d
    return m * q_d * q_d + v - a * th_d * th_d, 0.0


@njit(cache=True)
def det_ratio(q, p):
    """``det M(q) / det M(0)`` of the 2x2 mass matrix of eq. (36), ``4 a m - b^2``."""
    q2 = q * q
    a = p[P_B1] + p[P_C2] * q2 + p[P_C4] * q2 * q2
    b = p[P_B3] + p[P_B12] * q2
    m = p[P_B4] + p[P_B13] * q2
    return (4.0 * a * m - b * b) / (4.0 * p[P_B1] * p[P_B4] - p[P_B3] * p[P_B3])
