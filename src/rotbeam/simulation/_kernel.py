r"""Numba-compiled adaptive DOP853 integration of eq. (36), with dense sampled output.

The whole integration (step loop, error control, dense output, invariant
monitoring, divergence detection and the spin-up secant) runs compiled. The
Runge-Kutta tableau, error estimator, step-size controller and initial-step
selection are those of :class:`scipy.integrate.DOP853` (Hairer, Norsett & Wanner,
*Solving ODEs I*, Sec. II.5); the tableau is read from SciPy so both take the
same steps.

A model enters only as the parameter vector built by :func:`model_parameters`
(the one place that maps a :class:`~rotbeam.HubBeamModel` to numbers); a drive
(torque pulse or prescribed hub motion) as a second small vector. Nothing here
knows about CM/PM/KM/KPM.

Systems (``kind``)
------------------
``COUPLED``: state ``(theta, q, theta_dot, q_dot)``, eq. (36) with the torque
``T(t) = T0 sin^2(pi t / tau)`` for ``0 <= t < tau`` and zero after;
drive = ``(T0 [N m], tau [s])``.

``PRESCRIBED``: the same state, ``theta`` and ``theta_dot`` following the given
motion exactly (their derivatives are the prescribed ``theta_dot``,
``theta_ddot``), ``q`` from the q row of eq. (36) with the hub motion
given: ``theta_dot = W/T_s (t - T_s/(2 pi) sin(2 pi t/T_s))`` for ``t < T_s`` and
``W`` after (``T_s = 0``: constant speed ``W``); drive = ``(W [rad/s], T_s [s])``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _dop853 as _dop  # Hairer's dop853.f tableau, equal to SciPy's (test_dop853.py)

COUPLED = 0
PRESCRIBED = 1

# status codes returned by the kernel
OK, UNSTABLE, STEP_TOO_SMALL, TOO_MANY_STEPS, NOT_FINITE, SINGULAR = 0, 1, 2, 3, 4, 5
MIN_DET_RATIO = 1e-3  # det M(q) / det M(0) below this: the model has broken down

# --- the DOP853 tableau (SciPy's, so the steps are identical) ----------------------
N_STAGES = _dop.N_STAGES  # 12
A = np.ascontiguousarray(_dop.A, dtype=np.float64)  # (16, 16), extra stages in rows 13-15
B = np.ascontiguousarray(_dop.B, dtype=np.float64)
C = np.ascontiguousarray(_dop.C, dtype=np.float64)
E3 = np.ascontiguousarray(_dop.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_dop.E5, dtype=np.float64)
D = np.ascontiguousarray(_dop.D, dtype=np.float64)
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / 8.0  # error estimator order 7

# parameter vector layout (units m_b l^2 / 2; see HubBeamModel)
P_B1, P_C2, P_C4, P_B3, P_B12, P_B4, P_B13, P_K1, P_K3, P_TS = range(10)
N_PARAMS = 10
NY = 4  # state (theta, q, theta_dot, q_dot) for both systems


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


@njit(cache=True)
def _hub_motion(t, drive):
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
        torque = 0.0
        if 0.0 <= t < drive[1]:
            s = math.sin(math.pi * t / drive[1])
            torque = drive[0] * s * s
        r1 = p[P_TS] * torque - (2.0 * da * th_d * q_d + db * q_d * q_d)
        r2 = -(dm * q_d * q_d - da * th_d * th_d + dv)
        det = 4.0 * a * m - b * b
        return th_d, q_d, (2.0 * m * r1 - b * r2) / det, (2.0 * a * r2 - b * r1) / det
    # prescribed: theta and theta_dot follow the given motion exactly; the q row of eq. 36
    th_d, th_dd = _hub_motion(t, drive)
    return th_d, q_d, th_dd, -(b * th_dd + dm * q_d * q_d - da * th_d * th_d + dv) / (2.0 * m)


@njit(cache=True, inline="always")
def _rhs_into(kind, t, y, p, drive, K, row):
    f0, f1, f2, f3 = _rhs(kind, t, y[1], y[2], y[3], p, drive)
    K[row, 0] = f0
    K[row, 1] = f1
    K[row, 2] = f2
    K[row, 3] = f3


@njit(cache=True)
def _invariants(kind, t, y1, y2, y3, p, drive):
    """``(energy, angular momentum)`` in units of ``m_b l^2 / 2`` (see models.py).

    COUPLED: the Jacobi integral ``a th'^2 + b th' q' + m q'^2 + V`` and
    ``p_theta = 2 a th' + b q'``. PRESCRIBED: the Jacobi integral of the q equation
    at constant hub speed, ``m q'^2 + V - a th'^2``; no angular momentum (0).
    """
    q = y1
    th_d = y2 if kind == COUPLED else _hub_motion(t, drive)[0]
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
def _det_ratio(q, p):
    """``det M(q) / det M(0)`` of the 2x2 mass matrix of eq. (36), ``4 a m - b^2``."""
    q2 = q * q
    a = p[P_B1] + p[P_C2] * q2 + p[P_C4] * q2 * q2
    b = p[P_B3] + p[P_B12] * q2
    m = p[P_B4] + p[P_B13] * q2
    return (4.0 * a * m - b * b) / (4.0 * p[P_B1] * p[P_B4] - p[P_B3] * p[P_B3])


@njit(cache=True)
def _rms(x, scale):
    s = 0.0
    for i in range(x.size):
        r = x[i] / scale[i]
        s += r * r
    return math.sqrt(s / x.size)


@njit(cache=True)
def _initial_step(kind, t0, y0, f0, t_bound, max_step, rtol, atol, p, drive):
    """SciPy's ``select_initial_step`` (Hairer's algorithm), order 7 estimator."""
    scale = atol + np.abs(y0) * rtol
    d0 = _rms(y0, scale)
    d1 = _rms(f0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_bound - t0)
    y1 = y0 + h0 * f0
    f1 = np.array(_rhs(kind, t0 + h0, y1[1], y1[2], y1[3], p, drive))
    d2 = _rms(f1 - f0, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, t_bound - t0, max_step)


@njit(cache=True, nogil=True)
def integrate(
    kind,
    y0,
    t_end,
    t_break,
    p_arr,
    drive_arr,
    rtol,
    atol,
    max_step,
    sample_dt,
    n_samples,
    q_limit,
    max_steps,
    samples,
):
    """Integrate from ``t = 0`` to ``t_end``; fill ``samples[k] = y(k sample_dt)``.

    A step always ends exactly at ``t_break`` (end of the torque pulse or of the
    prescribed ramp), where the reference invariants are taken; their largest
    relative deviation over accepted steps after ``t_break`` is returned.

    Returns
    -------
    stats : float64[10]
        ``status, t_reached, nfev, steps, rejected, n_filled, energy_drift,
        momentum_drift, theta_at_break, theta_end``. Status: OK; UNSTABLE (``|q| >
        q_limit``); STEP_TOO_SMALL; TOO_MANY_STEPS; SINGULAR (the mass matrix of
        eq. 36 is close to singular, ``det M(q) < MIN_DET_RATIO det M(0)``: the
        truncated model has left its range of validity).
    """
    n = NY
    p = (
        p_arr[0],
        p_arr[1],
        p_arr[2],
        p_arr[3],
        p_arr[4],
        p_arr[5],
        p_arr[6],
        p_arr[7],
        p_arr[8],
        p_arr[9],
    )
    drive = (drive_arr[0], drive_arr[1])
    K = np.empty((16, n))
    y = y0.copy()
    y_new = np.empty(n)
    f = np.empty(n)
    ytmp = np.empty(n)
    err5 = np.empty(n)
    err3 = np.empty(n)
    scale = np.empty(n)
    F = np.empty((7, n))
    t = 0.0
    _rhs_into(kind, t, y, p, drive, K, 0)
    f[:] = K[0]
    nfev = 1
    h_abs = _initial_step(kind, t, y, f, t_end, max_step, rtol, atol, p, drive)
    nfev += 1
    steps = 0
    rejected = 0
    status = OK
    k_sample = 0
    e0 = 0.0
    p0 = 0.0
    have_ref = t_break <= 0.0
    if have_ref:
        e0, p0 = _invariants(kind, t, y[1], y[2], y[3], p, drive)
    e_drift = 0.0
    p_drift = 0.0
    theta_break = y[0]
    if n_samples > 0:
        samples[0, :] = y
        k_sample = 1
    while t < t_end:
        if steps >= max_steps:
            status = TOO_MANY_STEPS
            break
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        stop = t_break if t < t_break else t_end
        accepted = False
        was_rejected = False
        while not accepted:
            if h_abs < min_step:
                status = STEP_TOO_SMALL
                break
            t_new = t + h_abs
            t_new = min(t_new, stop)
            h = t_new - t
            h_abs = abs(h)
            # the 12 stages of the 8(5,3) pair
            K[0, :] = f
            for s in range(1, N_STAGES):
                for i in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * K[j, i]
                    ytmp[i] = y[i] + h * acc
                _rhs_into(kind, t + C[s] * h, ytmp, p, drive, K, s)
            for i in range(n):
                acc = 0.0
                for j in range(N_STAGES):
                    acc += B[j] * K[j, i]
                y_new[i] = y[i] + h * acc
            _rhs_into(kind, t_new, y_new, p, drive, K, N_STAGES)
            nfev += N_STAGES
            finite = True
            for i in range(n):
                if not math.isfinite(y_new[i]) or not math.isfinite(K[N_STAGES, i]):
                    finite = False
                scale[i] = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                a5 = 0.0
                a3 = 0.0
                for j in range(N_STAGES + 1):
                    a5 += E5[j] * K[j, i]
                    a3 += E3[j] * K[j, i]
                err5[i] = a5 / scale[i]
                err3[i] = a3 / scale[i]
            if not finite:
                error_norm = 1e10  # reject and shrink; a real blow-up ends as too small
            else:
                e5 = 0.0
                e3 = 0.0
                for i in range(n):
                    e5 += err5[i] * err5[i]
                    e3 += err3[i] * err3[i]
                if e5 == 0.0 and e3 == 0.0:
                    error_norm = 0.0
                else:
                    error_norm = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            if error_norm < 1.0:
                if error_norm == 0.0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
                if was_rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            else:
                h_abs *= max(MIN_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
                was_rejected = True
                rejected += 1
        if not accepted:
            if kind == COUPLED and _det_ratio(y[1], p) < 10.0 * MIN_DET_RATIO:
                status = SINGULAR
            break
        steps += 1
        # dense output for the samples inside (t, t_new]
        if k_sample < n_samples and k_sample * sample_dt <= t_new:
            for s in range(N_STAGES + 1, 16):
                for i in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * K[j, i]
                    ytmp[i] = y[i] + h * acc
                _rhs_into(kind, t + C[s] * h, ytmp, p, drive, K, s)
            nfev += 3
            for i in range(n):
                dy = y_new[i] - y[i]
                F[0, i] = dy
                F[1, i] = h * K[0, i] - dy
                F[2, i] = 2.0 * dy - h * (K[N_STAGES, i] + K[0, i])
                for r in range(4):
                    acc = 0.0
                    for j in range(16):
                        acc += D[r, j] * K[j, i]
                    F[3 + r, i] = h * acc
            while k_sample < n_samples and k_sample * sample_dt <= t_new:
                x = (k_sample * sample_dt - t) / h
                for i in range(n):
                    v = 0.0
                    for r in range(7):
                        v += F[6 - r, i]
                        if r % 2 == 0:
                            v *= x
                        else:
                            v *= 1.0 - x
                    samples[k_sample, i] = v + y[i]
                k_sample += 1
        t = t_new
        for i in range(n):
            y[i] = y_new[i]
            f[i] = K[N_STAGES, i]
        if abs(y[1]) > q_limit:
            status = UNSTABLE
            break
        if kind == COUPLED and _det_ratio(y[1], p) < MIN_DET_RATIO:
            status = SINGULAR
            break
        if t >= t_break:
            e, pt = _invariants(kind, t, y[1], y[2], y[3], p, drive)
            if not have_ref:
                e0, p0 = e, pt
                have_ref = True
                theta_break = y[0]
            else:
                de = abs(e - e0) / max(abs(e0), 1e-300)
                dp = abs(pt - p0) / max(abs(p0), 1e-300)
                e_drift = max(e_drift, de)
                p_drift = max(p_drift, dp)
    stats = np.empty(10)
    stats[0] = status
    stats[1] = t
    stats[2] = nfev
    stats[3] = steps
    stats[4] = rejected
    stats[5] = k_sample
    stats[6] = e_drift
    stats[7] = p_drift
    stats[8] = theta_break
    stats[9] = y[0]
    return stats


@njit(cache=True)
def mean_speed(stats, t_end, t_break):
    """Mean hub speed after the pulse, ``(theta(t_end) - theta(tau)) / (t_end - tau)``."""
    return (stats[9] - stats[8]) / (t_end - t_break)


@njit(cache=True, nogil=True)
def spin_up(
    p,
    tau,
    target_speed,
    t_end,
    rtol,
    atol,
    max_step,
    sample_dt,
    n_samples,
    q_limit,
    max_steps,
    speed_rtol,
    max_iterations,
    samples,
):
    """Spin-up with the sin^2 torque amplitude solved for the target mean speed.

    The first amplitude comes from the angular impulse: ``p_theta = T0 tau / 2``
    must equal ``m_b l^2 beta_1 W`` (rigid inertia), i.e.
    ``T0 = 4 beta_1 W / (p9 tau)``. The vibration shifts the mean speed only at
    second order in its amplitude, so this first run usually meets ``speed_rtol``;
    otherwise the ratio update ``T0 W / W_achieved`` and then secant steps on
    ``W_achieved(T0) - W`` follow, at most ``max_iterations`` runs in all.

    Returns
    -------
    stats : float64[10]
        As :func:`integrate`, for the last run.
    info : float64[5]
        ``amplitude T0 (N m), achieved mean speed (rad/s), runs, converged (0/1),
        total nfev``.
    """
    # a plain int64 variable (not a literal), so integrate() is compiled only once
    coupled = np.int64(COUPLED)
    y0 = np.zeros(NY)
    drive = np.empty(2)
    drive[1] = tau
    x = 4.0 * p[P_B1] * target_speed / (p[P_TS] * tau)
    info = np.zeros(5)
    stats = np.zeros(10)
    x_prev = x
    f_prev = 0.0
    for it in range(max_iterations):
        drive[0] = x
        stats = integrate(
            coupled,
            y0,
            t_end,
            tau,
            p,
            drive,
            rtol,
            atol,
            max_step,
            sample_dt,
            n_samples,
            q_limit,
            max_steps,
            samples,
        )
        info[0] = x
        info[2] = it + 1
        info[4] += stats[2]
        if stats[0] != OK:
            return stats, info
        w = mean_speed(stats, t_end, tau)
        info[1] = w
        fx = w - target_speed
        if abs(fx) <= speed_rtol * abs(target_speed):
            info[3] = 1.0
            return stats, info
        if it == 0:
            x_next = x * target_speed / w if w > 0.0 else 2.0 * x
        elif fx == f_prev:
            break
        else:
            x_next = x - fx * (x - x_prev) / (fx - f_prev)
        x_prev = x
        f_prev = fx
        x = x_next
    return stats, info
