r"""Numba-compiled adaptive DOP853 integration of eq. (36), with dense sampled output.

The whole integration (step loop, error control, dense output, invariant
monitoring, divergence detection and the spin-up secant) runs compiled. The
Runge-Kutta tableau, error estimator, step-size controller and initial-step
selection are those of :class:`scipy.integrate.DOP853` (Hairer, Norsett & Wanner,
*Solving ODEs I*, Sec. II.5); the tableau is rotbeam's own copy of Hairer's
``dop853.f`` constants (:mod:`._dop853`), bit-equal to SciPy's, so both take the same
steps.

A model enters only as the parameter vector built by
:func:`._single.model_parameters` (a :class:`~rotbeam.HubBeamModel`) or
:func:`._nmode.nmode_parameters` (N modes), the one place each maps a model to
numbers; the right-hand sides live beside them. A drive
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

``COUPLED_N``, ``PRESCRIBED_N``: the same two systems with N modes
(:mod:`._nmode`), state ``(theta, q_1..q_N, theta_dot, q_dot_1..q_dot_N, W)`` with
the hub work ``W`` outside the error control, parameters from
:func:`._nmode.nmode_parameters`. With ``N = 1`` they take the single-mode steps.

Numba's on-disk cache checks only the timestamp of the file a function lives in:
after editing ``_single.py`` or ``_nmode.py`` alone (a development checkout),
delete ``simulation/__pycache__`` so that :func:`integrate` is compiled afresh.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import _dop853 as _dop  # Hairer's dop853.f tableau, equal to SciPy's (test_dop853.py)
from ._nmode import (
    H_B1,
    H_N,
    H_TS,
    nmode_invariants,
    nmode_rhs_into,
    stored_invariants,
    workspace_size,
)
from ._single import (
    COUPLED,
    NY,
    P_B1,
    P_TS,
    det_ratio,
    hub_motion,
    invariants,
    rhs_into,
    sin2_torque,
)

COUPLED_N = 2
PRESCRIBED_N = 3

# status codes returned by the kernel
OK, UNSTABLE, STEP_TOO_SMALL, TOO_MANY_STEPS, NOT_FINITE, SINGULAR = 0, 1, 2, 3, 4, 5
MIN_DET_RATIO = 1e-3  # det M(q) / det M(0) below this: the model has broken down

# --- the DOP853 tableau (Hairer's, equal to SciPy's: identical steps) ----------------------
N_STAGES = _dop.N_STAGES  # 12
A = np.ascontiguousarray(_dop.A, dtype=np.float64)  # (16, 16), extra stages in rows 13-15
B = np.ascontiguousarray(_dop.B, dtype=np.float64)
C = np.ascontiguousarray(_dop.C, dtype=np.float64)
E3 = np.ascontiguousarray(_dop.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_dop.E5, dtype=np.float64)
D = np.ascontiguousarray(_dop.D, dtype=np.float64)
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / 8.0  # error estimator order 7

N_STATS = 11


@njit(cache=True, inline="always")
def _eval(kind, t, y, p, p_arr, drive, K, row, ws):
    """``dy/dt`` of any system into ``K[row]`` (single-mode or N-mode)."""
    if kind == COUPLED_N:
        nmode_rhs_into(False, t, y, p_arr, 0.0, 0.0, sin2_torque(t, drive), K, row, ws)
    elif kind == PRESCRIBED_N:
        th_d, th_dd = hub_motion(t, drive)
        nmode_rhs_into(True, t, y, p_arr, th_d, th_dd, 0.0, K, row, ws)
    else:
        rhs_into(kind, t, y, p, drive, K, row)


@njit(cache=True)
def _rms(x, scale):
    s = 0.0
    for i in range(x.size):
        r = x[i] / scale[i]
        s += r * r
    return math.sqrt(s / x.size)


@njit(cache=True)
def _initial_step(kind, t0, y0, f0, t_bound, max_step, rtol, atol, p, p_arr, drive, K, ws, n_err):
    """SciPy's ``select_initial_step`` (Hairer's algorithm), order 7 estimator,
    over the first ``n_err`` (error-controlled) components."""
    scale = atol + np.abs(y0[:n_err]) * rtol
    d0 = _rms(y0[:n_err], scale)
    d1 = _rms(f0[:n_err], scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_bound - t0)
    y1 = y0 + h0 * f0
    _eval(kind, t0 + h0, y1, p, p_arr, drive, K, 1, ws)
    d2 = _rms(K[1, :n_err] - f0[:n_err], scale) / h0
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
    stats : float64[11]
        ``status, t_reached, nfev, steps, rejected, n_filled, energy_drift,
        momentum_drift, theta_at_break, theta_end, work_balance_drift``; the last
        (N-mode systems only, else -1) is ``max |E - W - E(0)| / max |E|`` over the
        whole run. Status: OK; UNSTABLE (``|q| > q_limit``, or any ``|q_i|``);
        STEP_TOO_SMALL; TOO_MANY_STEPS; SINGULAR (the mass matrix is close to
        singular, ``det M(q) < MIN_DET_RATIO det M(0)``: the truncated model has
        left its range of validity).
    """
    n = y0.size
    nmode = kind >= COUPLED_N
    n_err = n - 1 if nmode else n
    n_q = (n - 3) // 2 if nmode else 1
    if nmode:
        p = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        ws = np.zeros(workspace_size(n_q))
    else:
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
        ws = np.zeros(1)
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
    _eval(kind, t, y, p, p_arr, drive, K, 0, ws)
    f[:] = K[0]
    nfev = 1
    h_abs = _initial_step(kind, t, y, f, t_end, max_step, rtol, atol, p, p_arr, drive, K, ws, n_err)
    nfev += 1
    steps = 0
    rejected = 0
    status = OK
    k_sample = 0
    e0 = 0.0
    p0 = 0.0
    have_ref = t_break <= 0.0
    if have_ref:
        e0, p0 = _reference(kind, t, y, p, p_arr, drive, ws)
    e_drift = 0.0
    p_drift = 0.0
    balance0 = 0.0
    balance_dev = 0.0
    e_max = 0.0
    if nmode:
        e_full = nmode_invariants(kind == PRESCRIBED_N, y, p_arr, hub_motion(t, drive)[0], ws)[0]
        balance0 = e_full - y[n - 1]
        e_max = abs(e_full)
    theta_break = y[0]
    if n_samples > 0:
        samples[0, :] = y
        k_sample = 1
    det_new = 1.0
    terms_new = np.zeros(4)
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
                _eval(kind, t + C[s] * h, ytmp, p, p_arr, drive, K, s, ws)
            for i in range(n):
                acc = 0.0
                for j in range(N_STAGES):
                    acc += B[j] * K[j, i]
                y_new[i] = y[i] + h * acc
            _eval(kind, t_new, y_new, p, p_arr, drive, K, N_STAGES, ws)
            if nmode:  # the invariants at y_new from this evaluation, before dense output
                det_new = ws[0]
                for i in range(4):
                    terms_new[i] = ws[1 + i]
            nfev += N_STAGES
            finite = True
            for i in range(n):
                if not math.isfinite(y_new[i]) or not math.isfinite(K[N_STAGES, i]):
                    finite = False
            for i in range(n_err):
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
                for i in range(n_err):
                    e5 += err5[i] * err5[i]
                    e3 += err3[i] * err3[i]
                if e5 == 0.0 and e3 == 0.0:
                    error_norm = 0.0
                else:
                    error_norm = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n_err)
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
            if nmode:
                if det_new < 10.0 * MIN_DET_RATIO:
                    status = SINGULAR
            elif kind == COUPLED and det_ratio(y[1], p) < 10.0 * MIN_DET_RATIO:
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
                _eval(kind, t + C[s] * h, ytmp, p, p_arr, drive, K, s, ws)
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
        if _beyond(nmode, n_q, y, q_limit):
            status = UNSTABLE
            break
        if nmode:
            if det_new < MIN_DET_RATIO:
                status = SINGULAR
                break
        elif kind == COUPLED and det_ratio(y[1], p) < MIN_DET_RATIO:
            status = SINGULAR
            break
        e = 0.0
        pt = 0.0
        if nmode:  # one evaluation serves the energy balance and the invariants
            for i in range(4):
                ws[1 + i] = terms_new[i]
            th_d_new = hub_motion(t, drive)[0] if kind == PRESCRIBED_N else y[1 + n_q]
            e_full, p_full, jacobi = stored_invariants(th_d_new, ws)
            e_max = max(e_max, abs(e_full))
            balance_dev = max(balance_dev, abs(e_full - y[n - 1] - balance0))
            if kind == COUPLED_N:
                e, pt = e_full, p_full
            else:
                e = jacobi
        if t >= t_break:
            if not nmode:
                e, pt = invariants(kind, t, y[1], y[2], y[3], p, drive)
            if not have_ref:
                e0, p0 = e, pt
                have_ref = True
                theta_break = y[0]
            else:
                de = abs(e - e0) / max(abs(e0), 1e-300)
                dp = abs(pt - p0) / max(abs(p0), 1e-300) if p0 != 0.0 else 0.0
                e_drift = max(e_drift, de)
                p_drift = max(p_drift, dp)
    stats = np.empty(N_STATS)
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
    stats[10] = balance_dev / max(e_max, 1e-300) if nmode else -1.0
    return stats


@njit(cache=True)
def _reference(kind, t, y, p, p_arr, drive, ws):
    """The invariants compared after ``t_break``: ``(energy, angular momentum)``;
    held hub: ``(Jacobi integral of the q equations, 0)``."""
    if kind == COUPLED_N:
        e, pt, _ = nmode_invariants(False, y, p_arr, 0.0, ws)
        return e, pt
    if kind == PRESCRIBED_N:
        _, _, h = nmode_invariants(True, y, p_arr, hub_motion(t, drive)[0], ws)
        return h, 0.0
    return invariants(kind, t, y[1], y[2], y[3], p, drive)


@njit(cache=True)
def _beyond(nmode, n_q, y, q_limit):
    """Tip deflection (sum of the modal coordinates, every ``phi_i(1) = 1``) or any
    modal coordinate beyond ``q_limit``."""
    if not nmode:
        return abs(y[1]) > q_limit
    tip = 0.0
    for i in range(n_q):
        tip += y[1 + i]
        if abs(y[1 + i]) > q_limit:
            return True
    return abs(tip) > q_limit


@njit(cache=True)
def mean_speed(stats, t_end, t_break):
    """Mean hub speed after the pulse, ``(theta(t_end) - theta(tau)) / (t_end - tau)``."""
    return (stats[9] - stats[8]) / (t_end - t_break)


@njit(cache=True, nogil=True)
def spin_up(
    kind,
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

    ``kind`` is ``COUPLED`` or ``COUPLED_N`` (a plain int64, so :func:`integrate` is
    compiled once).

    Returns
    -------
    stats : float64[11]
        As :func:`integrate`, for the last run.
    info : float64[5]
        ``amplitude T0 (N m), achieved mean speed (rad/s), runs, converged (0/1),
        total nfev``.
    """
    if kind == COUPLED_N:
        y0 = np.zeros(2 * int(p[H_N]) + 3)
        beta1, t_scale = p[H_B1], p[H_TS]
    else:
        y0 = np.zeros(NY)
        beta1, t_scale = p[P_B1], p[P_TS]
    drive = np.empty(2)
    drive[1] = tau
    x = 4.0 * beta1 * target_speed / (t_scale * tau)
    info = np.zeros(5)
    stats = np.zeros(N_STATS)
    x_prev = x
    f_prev = 0.0
    for it in range(max_iterations):
        drive[0] = x
        stats = integrate(
            kind,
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
