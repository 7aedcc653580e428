r"""The N-mode hub-beam system inside the compiled integrator: parameters and right-hand side.

The N-mode Lagrangian of :mod:`rotbeam.multimode` (units ``m_b l^2 / 2``),
``L = a(q) th'^2 + th' b_i(q) q_i' + q_i' M_ik(q) q_k' - V(q)``, gives with
``x = (theta, q_1 .. q_N)`` the symmetric mass matrix ``[[2a, b^T], [b, 2M]]`` and

.. math::
    2a\ddot\theta + b\cdot\ddot q = \tfrac{2T}{m_b l^2} - 2(\nabla a\cdot\dot q)\dot\theta
        - \dot q^T J\dot q,

    b\ddot\theta + 2M\ddot q = -\dot\theta(J - J^T)\dot q - Q + \dot\theta^2\nabla a - \nabla V,

``J_ij = db_i/dq_j = 2 beta12_ijk q_k`` and, since ``M = beta4 + int (G q)(G q)^T``,
``Q_i = sum_jk (2 dM_ik/dq_j - dM_jk/dq_i) q_j' q_k' = 2 U_kji q_j' q_k'`` with
``U_ijk = beta13_ijkl q_l``. For ``N = 1`` these are eq. (36) term by term.

The state is ``(theta, q_1..q_N, theta_dot, q_1'..q_N', W)``: ``W`` is the work
done on the hub (units ``m_b l^2 / 2``), integrated with the same stages but
left out of the error control, so ``E - W`` (energy minus work) is an invariant
of the whole run, pulse or ramp included, and the steps are those of the
mechanical state alone (``N = 1`` takes the single-mode kernel's steps).
``PRESCRIBED_N`` solves only the q rows with ``theta(t)`` given; the hub torque
the motion needs is the left side of the theta row, and its power ``T th'``
feeds ``W``.

Everything is in one flat float64 vector (:func:`nmode_parameters`), so the
integrator stays one compiled function for every ``N``.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numba import njit

__all__ = ["nmode_parameters", "nmode_state_size"]

# header of the flat parameter vector
H_N, H_B1, H_TS, H_DET_COUPLED, H_DET_HELD = range(5)
HEADER = 5


def nmode_state_size(n_modes: int) -> int:
    """``2 N + 3``: theta, q, theta_dot, q_dot and the hub work ``W``."""
    return 2 * n_modes + 3


def nmode_parameters(model) -> np.ndarray:
    """Flat parameter vector of a :class:`~rotbeam.multimode.MultiModeModel`.

    ``(N, beta1, 2/(m_b l^2), det M_full(0), det 2 beta4, c2, c4, beta3, beta12,
    beta4, beta13, beta^2 beta5, beta^2 beta6)``, the tensors C-ordered; the only
    place a model becomes numbers for the kernel. The fully symmetric ``c4`` and
    ``beta6`` are stored compressed (:func:`_compress`), ``beta13`` as ``(i, j, l, k)``.
    """
    c = model.coefficients
    n = c.n_modes
    b1 = c.beta1
    b3 = np.asarray(c["beta3"], dtype=float)
    m4 = np.asarray(c["beta4"], dtype=float)
    full = np.zeros((n + 1, n + 1))
    full[0, 0] = 2.0 * b1
    full[0, 1:] = full[1:, 0] = b3
    full[1:, 1:] = 2.0 * m4
    k6 = c["beta6"]
    head = [
        float(n),
        b1,
        2.0 / model.beam.inertia_scale,
        float(np.linalg.det(full)),
        float(np.linalg.det(2.0 * m4)),
    ]
    parts = [
        np.asarray(head),
        model.c2,
        _compress(model.c4),
        b3,
        c["beta12"],
        m4,
        np.transpose(c["beta13"], (0, 1, 3, 2)),
        c.beta_squared * c["beta5"],
        _compress(c.beta_squared * k6),
    ]
    return np.ascontiguousarray(np.concatenate([np.ravel(x) for x in parts]), dtype=np.float64)


def _compress(t: np.ndarray) -> np.ndarray:
    """A fully symmetric ``t_ijkl`` as ``(triple, i)``: the triples ``j <= k <= l`` in
    loop order, each times its number of distinct permutations, so that
    ``sum_r out[r, i] q_j q_k q_l = sum_jkl t_ijkl q_j q_k q_l`` with about a sixth
    of the products."""
    n = t.shape[0]
    rows = []
    for j in range(n):
        for k in range(j, n):
            for l in range(k, n):
                mult = len(set(itertools.permutations((j, k, l))))
                rows.append(mult * t[:, j, k, l])
    return np.array(rows)


@njit(cache=True, inline="always")
def _triples(n):
    return n * (n + 1) * (n + 2) // 6


@njit(cache=True, inline="always")
def _offsets(n):
    n2 = n * n
    n3 = n2 * n
    n4 = n3 * n
    nt = _triples(n) * n
    o_c2 = HEADER
    o_c4 = o_c2 + n2
    o_b3 = o_c4 + nt
    o_b12 = o_b3 + n
    o_m4 = o_b12 + n3
    o_m13 = o_m4 + n2
    o_k5 = o_m13 + n4
    o_k6 = o_k5 + n2
    return o_c2, o_c4, o_b3, o_b12, o_m4, o_m13, o_k5, o_k6


# workspace layout: [0] det of the last solve, then U (n^3), the matrix (m^2),
# rhs, grad a, grad V, b, J q', J^T q', cubic a, cubic V (m each), J^T (n^2),
# w = U q' (n^2)
@njit(cache=True, inline="always")
def _ws_offsets(n):
    """Start of each workspace block (layout above), then the total size."""
    m = n + 1
    o_u = 8
    o_mat = o_u + n * n * n
    o_rhs = o_mat + m * m
    o_ga = o_rhs + m
    o_gv = o_ga + m
    o_b = o_gv + m
    o_jq = o_b + m
    o_jtq = o_jq + m
    o_ca = o_jtq + m
    o_cv = o_ca + m
    o_jt = o_cv + m
    o_w = o_jt + n * n
    return o_u, o_mat, o_rhs, o_ga, o_gv, o_b, o_jq, o_jtq, o_ca, o_cv, o_jt, o_w, o_w + n * n


@njit(cache=True)
def workspace_size(n):
    """Scratch doubles the right-hand side needs for ``n`` modes."""
    return _ws_offsets(n)[12]


@njit(cache=True)
def _terms(n, q, qd, p, ws):
    """Fill the workspace with ``U, M, grad a, grad V, b, J q', J^T q'``; return
    ``(a, V, q'^T J q', q'^T M q')``; M goes into the matrix block at
    rows/columns 1..n (scaled by 2)."""
    o_c2, o_c4, o_b3, o_b12, o_m4, o_m13, o_k5, o_k6 = _offsets(n)
    m = n + 1
    o_u, o_mat, o_rhs, o_ga, o_gv, o_b, o_jq, o_jtq, o_ca, o_cv, o_jt, _, _ = _ws_offsets(n)
    # cubic parts: c4_ijkl q_j q_k q_l over the triples j <= k <= l (compressed)
    for i in range(n):
        ws[o_ca + i] = 0.0
        ws[o_cv + i] = 0.0
    r = 0
    for j in range(n):
        for k in range(j, n):
            qjk = q[j] * q[k]
            for l in range(k, n):
                t = qjk * q[l]
                base = r * n
                for i in range(n):
                    ws[o_ca + i] += p[o_c4 + base + i] * t
                    ws[o_cv + i] += p[o_k6 + base + i] * t
                r += 1
    # U_ijk = beta13_ijkl q_l, symmetric in i, j (beta13 = int G_ij G_kl); beta13 is
    # stored as (i, j, l, k), so the innermost loop runs over contiguous k
    for i in range(n):
        for j in range(i, n):
            ub = o_u + (i * n + j) * n
            for k in range(n):
                ws[ub + k] = 0.0
            for l in range(n):
                ql = q[l]
                base = o_m13 + ((i * n + j) * n + l) * n
                for k in range(n):
                    ws[ub + k] += p[base + k] * ql
            if j > i:
                um = o_u + (j * n + i) * n
                for k in range(n):
                    ws[um + k] = ws[ub + k]
    a = p[H_B1]
    vpot = 0.0
    for i in range(n):
        ca = ws[o_ca + i]
        cv = ws[o_cv + i]
        la = 0.0
        lv = 0.0
        for j in range(n):
            la += p[o_c2 + i * n + j] * q[j]
            lv += p[o_k5 + i * n + j] * q[j]
        ws[o_ga + i] = 2.0 * la + 4.0 * ca
        ws[o_gv + i] = 2.0 * lv + 4.0 * cv
        # a and V (q . c2 q + q . c4 qqq, the same for V)
        a += q[i] * (la + ca)
        vpot += q[i] * (lv + cv)
    # J_ij = 2 beta12_ijk q_k (kept transposed), b_i = beta3_i + beta12_ijk q_j q_k,
    # J q' and J^T q'
    for i in range(n):
        bi = p[o_b3 + i]
        jq = 0.0
        for j in range(n):
            acc = 0.0
            base = o_b12 + (i * n + j) * n
            for k in range(n):
                acc += p[base + k] * q[k]
            bi += acc * q[j]
            jq += 2.0 * acc * qd[j]
            ws[o_jt + j * n + i] = 2.0 * acc  # J^T
        ws[o_b + i] = bi
        ws[o_jq + i] = jq
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += ws[o_jt + i * n + j] * qd[j]
        ws[o_jtq + i] = acc
    # M_ik = beta4_ik + U_ijk q_j (into the matrix block, times 2) ; q' M q'
    for i in range(n):
        row = o_mat + (i + 1) * m + 1
        for k in range(i, n):  # M is symmetric: the upper triangle, then mirrored
            ws[row + k] = p[o_m4 + i * n + k]
        for j in range(n):
            qj = q[j]
            base = o_u + (i * n + j) * n
            for k in range(i, n):
                ws[row + k] += ws[base + k] * qj
    qmq = 0.0
    for i in range(n):
        row = o_mat + (i + 1) * m + 1
        for k in range(i, n):
            acc = ws[row + k]
            qmq += (2.0 if k > i else 1.0) * qd[i] * acc * qd[k]
            ws[row + k] = 2.0 * acc
            ws[o_mat + (k + 1) * m + (i + 1)] = 2.0 * acc
    qjq = 0.0
    for i in range(n):
        qjq += qd[i] * ws[o_jq + i]
    return a, vpot, qjq, qmq


@njit(cache=True)
def _cholesky_solve(ws, o_mat, o_rhs, m, first):
    """Solve the SPD block ``first..m-1`` of the ``m x m`` matrix in place (rhs
    overwritten by the solution); return its determinant, or -1 if not positive
    definite."""
    det = 1.0
    for j in range(first, m):
        s = ws[o_mat + j * m + j]
        for k in range(first, j):
            s -= ws[o_mat + j * m + k] ** 2
        if not s > 0.0:
            return -1.0
        d = math.sqrt(s)
        det *= s
        ws[o_mat + j * m + j] = d
        for i in range(j + 1, m):
            s = ws[o_mat + i * m + j]
            for k in range(first, j):
                s -= ws[o_mat + i * m + k] * ws[o_mat + j * m + k]
            ws[o_mat + i * m + j] = s / d
    for i in range(first, m):  # L z = r
        s = ws[o_rhs + i]
        for k in range(first, i):
            s -= ws[o_mat + i * m + k] * ws[o_rhs + k]
        ws[o_rhs + i] = s / ws[o_mat + i * m + i]
    for i in range(m - 1, first - 1, -1):  # L^T x = z
        s = ws[o_rhs + i]
        for k in range(i + 1, m):
            s -= ws[o_mat + k * m + i] * ws[o_rhs + k]
        ws[o_rhs + i] = s / ws[o_mat + i * m + i]
    return det


@njit(cache=True)
def nmode_rhs_into(prescribed, t, y, p, th_d_given, th_dd_given, torque, K, row, ws):
    """``dy/dt`` into ``K[row]``; ``ws[0]`` gets the mass determinant over its value at
    ``q = 0``. ``prescribed``: hub speed and acceleration given (``th_*_given``);
    otherwise ``torque`` (N m) drives a free hub."""
    n = int(p[H_N])
    m = n + 1
    q = y[1 : 1 + n]
    qd = y[2 + n : 2 + 2 * n]
    th_d = th_d_given if prescribed else y[1 + n]
    a, vpot, qjq, qmq = _terms(n, q, qd, p, ws)
    o_u, o_mat, o_rhs, o_ga, o_gv, o_b, o_jq, o_jtq, _, _, _, o_w, _ = _ws_offsets(n)
    ga_qd = 0.0
    for i in range(n):
        ga_qd += ws[o_ga + i] * qd[i]
    # q rows: r_q = -th'(J - J^T) q' - Q + th'^2 grad a - grad V
    # Q_i = 2 sum_jk U_kji q'_j q'_k: first w_ji = sum_k U_kji q'_k (contiguous blocks)
    nn = n * n
    for x in range(nn):
        ws[o_w + x] = 0.0
    for k in range(n):
        qk = qd[k]
        base = o_u + k * nn
        for x in range(nn):
            ws[o_w + x] += ws[base + x] * qk
    for i in range(n):
        quad = 0.0
        for j in range(n):
            quad += ws[o_w + j * n + i] * qd[j]
        ws[o_rhs + 1 + i] = (
            -th_d * (ws[o_jq + i] - ws[o_jtq + i])
            - 2.0 * quad
            + th_d * th_d * ws[o_ga + i]
            - ws[o_gv + i]
        )
    if prescribed:
        for i in range(n):
            ws[o_rhs + 1 + i] -= ws[o_b + i] * th_dd_given
        det = _cholesky_solve(ws, o_mat, o_rhs, m, 1)
        ws[0] = det / p[H_DET_HELD]
        th_dd = th_dd_given
    else:
        ws[o_mat] = 2.0 * a
        for i in range(n):
            ws[o_mat + 1 + i] = ws[o_b + i]
            ws[o_mat + (1 + i) * m] = ws[o_b + i]
        ws[o_rhs] = p[H_TS] * torque - 2.0 * ga_qd * th_d - qjq
        det = _cholesky_solve(ws, o_mat, o_rhs, m, 0)
        ws[0] = det / p[H_DET_COUPLED]
        th_dd = ws[o_rhs]
    out = K[row]
    if det < 0.0:  # not positive definite: a non-finite derivative rejects the step
        for i in range(out.size):
            out[i] = math.nan
        return
    out[0] = th_d
    for i in range(n):
        out[1 + i] = qd[i]
        out[2 + n + i] = ws[o_rhs + 1 + i]
    out[1 + n] = th_dd
    if prescribed:  # hub torque of the theta row, in units m_b l^2 / 2
        bq = 0.0
        for i in range(n):
            bq += ws[o_b + i] * ws[o_rhs + 1 + i]
        hub = 2.0 * a * th_dd + bq + 2.0 * ga_qd * th_d + qjq
        out[2 + 2 * n] = hub * th_d
    else:
        out[2 + 2 * n] = p[H_TS] * torque * th_d


@njit(cache=True)
def nmode_invariants(prescribed, y, p, th_d_given, ws):
    """``(E, p_theta, h)``: energy ``a th'^2 + th' b.q' + q'Mq' + V``, angular
    momentum ``2 a th' + b.q'`` and the held-speed Jacobi integral
    ``q'Mq' + V - a th'^2`` (units ``m_b l^2/2``)."""
    n = int(p[H_N])
    q = y[1 : 1 + n]
    qd = y[2 + n : 2 + 2 * n]
    th_d = th_d_given if prescribed else y[1 + n]
    a, vpot, _, qmq = _terms(n, q, qd, p, ws)
    o_b = _ws_offsets(n)[5]
    bqd = 0.0
    for i in range(n):
        bqd += ws[o_b + i] * qd[i]
    energy = a * th_d * th_d + th_d * bqd + qmq + vpot
    return energy, 2.0 * a * th_d + bqd, qmq + vpot - a * th_d * th_d
