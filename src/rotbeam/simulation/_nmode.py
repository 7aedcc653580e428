r"""The N-mode hub-beam system inside the compiled integrator: parameters and right-hand side.

The N-mode Lagrangian of :mod:`rotbeam.models.nmode` (units ``m_b l^2 / 2``),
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

from ..coefficients.tensors import symmetric_part

__all__ = ["nmode_parameters", "nmode_state_size"]

# header of the flat parameter vector
H_N, H_B1, H_TS, H_DET_COUPLED, H_DET_HELD = range(5)
HEADER = 5


def nmode_state_size(n_modes: int) -> int:
    """``2 N + 3``: theta, q, theta_dot, q_dot and the hub work ``W``."""
    return 2 * n_modes + 3


def _pairs(n: int) -> list[tuple[int, int]]:
    """Index pairs ``j <= k`` in the kernel's loop order."""
    return [(j, k) for j in range(n) for k in range(j, n)]


def _triples(n: int) -> list[tuple[int, int, int]]:
    return [(j, k, l) for j in range(n) for k in range(j, n) for l in range(k, n)]


def nmode_parameters(model) -> np.ndarray:
    """Flat parameter vector of a :class:`~rotbeam.models.nmode.MultiModeModel`.

    The only place a model becomes numbers for the kernel. Every polynomial of the
    Lagrangian becomes a matrix acting on a vector of monomials (``q_j q_l`` and
    ``q_j q_k q_l`` with ``j <= k <= l``, ``q'_j q'_k``), so the right-hand side is
    four matrix-vector products with long rows:

    - ``LIN`` (stored by column ``c``): ``beta12_ijc``, ``c2_ic``, ``beta^2 beta5_ic``;
    - ``CUB``: ``c4`` and ``beta^2 beta6`` on the cubic monomials (grad a, grad V);
    - ``MQ``: ``M_ik - beta4_ik = beta13_ijkl q_j q_l`` on the quadratic monomials;
    - ``QV``: ``Y_il = beta13_iljk q'_j q'_k``, from which ``Q_i = 2 Y_il q_l``.

    The forms of ``a, b, V`` only see the symmetric parts of ``c2, c4, beta12, beta5,
    beta6``, so those are symmetrised first; ``Q`` uses ``beta13 = int G G`` with ``G``
    symmetric (module docstring).
    """
    c = model.coefficients
    n = c.n_modes
    pairs, triples = _pairs(n), _triples(n)
    n_p, n_t = len(pairs), len(triples)
    b3 = np.asarray(c["beta3"], dtype=float)
    m4 = np.asarray(c["beta4"], dtype=float)
    full = np.zeros((n + 1, n + 1))
    full[0, 0] = 2.0 * c.beta1
    full[0, 1:] = full[1:, 0] = b3
    full[1:, 1:] = 2.0 * m4
    c2 = symmetric_part(np.asarray(model.c2, dtype=float), (0, 1))
    k5 = symmetric_part(c.beta_squared * np.asarray(c["beta5"], dtype=float), (0, 1))
    b12 = symmetric_part(np.asarray(c["beta12"], dtype=float), (1, 2))
    m13 = np.asarray(c["beta13"], dtype=float)

    lin = np.zeros((n, n * n + 2 * n))
    for col in range(n):
        lin[col, : n * n] = b12[:, :, col].ravel()
        lin[col, n * n : n * n + n] = c2[:, col]
        lin[col, n * n + n :] = k5[:, col]
    cub = np.zeros((2 * n, n_t))
    c4s = symmetric_part(np.asarray(model.c4, dtype=float), (0, 1, 2, 3))
    k6s = symmetric_part(c.beta_squared * np.asarray(c["beta6"], dtype=float), (0, 1, 2, 3))
    for r, (j, k, l) in enumerate(triples):
        mult = len(set(itertools.permutations((j, k, l))))
        cub[:n, r] = mult * c4s[:, j, k, l]
        cub[n:, r] = mult * k6s[:, j, k, l]
    mq = np.zeros((n_p, n_p))
    qv = np.zeros((n_p, n_p))
    for row, (i, k) in enumerate(pairs):
        g = 0.5 * (m13[i, k] + m13[k, i])  # (j, k') block of Y_ik, symmetric in i, k
        for col, (j, l) in enumerate(pairs):
            if j < l:
                mq[row, col] = m13[i, j, k, l] + m13[i, l, k, j]
                qv[row, col] = g[j, l] + g[l, j]
            else:
                mq[row, col] = m13[i, j, k, j]
                qv[row, col] = g[j, j]
    m4p = np.array([m4[i, k] for i, k in pairs])
    head = [
        float(n),
        c.beta1,
        2.0 / model.beam.inertia_scale,
        float(np.linalg.det(full)),
        float(np.linalg.det(2.0 * m4)),
    ]
    parts = [np.asarray(head), b3, m4p, lin, cub, mq, qv]
    return np.ascontiguousarray(np.concatenate([np.ravel(x) for x in parts]), dtype=np.float64)


@njit(cache=True, inline="always")
def _offsets(n):
    """Start of each parameter block: beta3, beta4 (pairs), LIN, CUB, MQ, QV."""
    n_p = n * (n + 1) // 2
    n_t = n * (n + 1) * (n + 2) // 6
    o_b3 = HEADER
    o_m4 = o_b3 + n
    o_lin = o_m4 + n_p
    o_cub = o_lin + n * (n * n + 2 * n)
    o_mq = o_cub + 2 * n * n_t
    o_qv = o_mq + n_p * n_p
    return o_b3, o_m4, o_lin, o_cub, o_mq, o_qv


# workspace: [0] det of the last solve over its value at q = 0, [1:5] a, V, q'Mq', b.q'
# of the last evaluation (the invariants at the end of a step come free), then the
# monomials w2 = q q, a2 = q' q', w3 = q q q, the products LIN q, CUB w3, MQ w2, QV a2,
# the matrix and right-hand side of the solve, and b, J q', J^T q'
@njit(cache=True, inline="always")
def _ws_offsets(n):
    """Start of each workspace block (layout above), then the total size."""
    m = n + 1
    n_p = n * (n + 1) // 2
    n_t = n * (n + 1) * (n + 2) // 6
    o_w2 = 8
    o_a2 = o_w2 + n_p
    o_w3 = o_a2 + n_p
    o_lin = o_w3 + n_t
    o_cub = o_lin + n * n + 2 * n
    o_mv = o_cub + 2 * n
    o_yv = o_mv + n_p
    o_mat = o_yv + n_p
    o_rhs = o_mat + m * m
    o_b = o_rhs + m
    o_jq = o_b + n
    o_jtq = o_jq + n
    return (o_w2, o_a2, o_w3, o_lin, o_cub, o_mv, o_yv, o_mat, o_rhs, o_b, o_jq, o_jtq,
            o_jtq + n)  # fmt: skip


@njit(cache=True)
def workspace_size(n):
    """Scratch doubles the right-hand side needs for ``n`` modes."""
    return _ws_offsets(n)[12]


@njit(cache=True, inline="always")
def _matvec(p, o_mat, rows, cols, ws, o_x, o_out):
    """``ws[o_out + r] = sum_c p[o_mat + r cols + c] ws[o_x + c]`` (rows contiguous)."""
    for r in range(rows):
        base = o_mat + r * cols
        acc = 0.0
        for c in range(cols):
            acc += p[base + c] * ws[o_x + c]
        ws[o_out + r] = acc


@njit(cache=True)
def _terms(n, q, qd, p, ws):
    """Fill the workspace (layout above) at ``(q, q')``; return ``(a, V, q'^T J q',
    q'^T M q', b.q')``; ``2 M`` goes into rows/columns 1..n of the matrix block."""
    o_b3, o_m4, o_lin, o_cub, o_mq, o_qv = _offsets(n)
    o_w2, o_a2, o_w3, o_l, o_c, o_mv, o_yv, o_mat, _, o_b, o_jq, o_jtq, _ = _ws_offsets(n)
    m = n + 1
    n_p = n * (n + 1) // 2
    n_t = n * (n + 1) * (n + 2) // 6
    r = 0
    t = 0
    for j in range(n):
        for k in range(j, n):
            qjk = q[j] * q[k]
            ws[o_w2 + r] = qjk
            ws[o_a2 + r] = qd[j] * qd[k]
            r += 1
            for l in range(k, n):
                ws[o_w3 + t] = qjk * q[l]
                t += 1
    # LIN q, column by column (the columns are long, q is short)
    n_lin = n * n + 2 * n
    for x in range(n_lin):
        ws[o_l + x] = 0.0
    for col in range(n):
        qc = q[col]
        base = o_lin + col * n_lin
        for x in range(n_lin):
            ws[o_l + x] += p[base + x] * qc
    _matvec(p, o_cub, 2 * n, n_t, ws, o_w3, o_c)
    _matvec(p, o_mq, n_p, n_p, ws, o_w2, o_mv)
    _matvec(p, o_qv, n_p, n_p, ws, o_a2, o_yv)
    a = p[H_B1]
    vpot = 0.0
    bqd = 0.0
    qjq = 0.0
    for i in range(n):
        la = ws[o_l + n * n + i]
        lv = ws[o_l + n * n + n + i]
        ca = ws[o_c + i]
        cv = ws[o_c + n + i]
        a += q[i] * (la + ca)
        vpot += q[i] * (lv + cv)
        # b_i = beta3_i + A_ij q_j, J = 2 A with A_ij = beta12_ijk q_k
        bi = p[o_b3 + i]
        jq = 0.0
        jtq = 0.0
        for j in range(n):
            bi += ws[o_l + i * n + j] * q[j]
            jq += ws[o_l + i * n + j] * qd[j]
            jtq += ws[o_l + j * n + i] * qd[j]
        ws[o_b + i] = bi
        ws[o_jq + i] = 2.0 * jq
        ws[o_jtq + i] = 2.0 * jtq
        bqd += bi * qd[i]
        qjq += 2.0 * jq * qd[i]
    # M = beta4 + MQ w2 into the matrix block (times 2); q' M q' on the monomials q' q'
    qmq = 0.0
    r = 0
    for i in range(n):
        for k in range(i, n):
            mik = p[o_m4 + r] + ws[o_mv + r]
            qmq += (2.0 if k > i else 1.0) * mik * ws[o_a2 + r]
            ws[o_mat + (i + 1) * m + (k + 1)] = 2.0 * mik
            ws[o_mat + (k + 1) * m + (i + 1)] = 2.0 * mik
            r += 1
    ws[1] = a
    ws[2] = vpot
    ws[3] = qmq
    ws[4] = bqd
    return a, vpot, qjq, qmq, bqd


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
    a, vpot, qjq, qmq, bqd = _terms(n, q, qd, p, ws)
    o_l = _ws_offsets(n)[3]
    o_c = _ws_offsets(n)[4]
    o_yv = _ws_offsets(n)[6]
    o_mat, o_rhs, o_b, o_jq, o_jtq = _ws_offsets(n)[7:12]
    # q rows: r_q = -th'(J - J^T) q' - Q + th'^2 grad a - grad V, Q_i = 2 Y_il q_l,
    # grad a = 2 c2 q + 4 c4 qqq, grad V likewise
    for i in range(n):
        ws[o_rhs + 1 + i] = 0.0
    r = 0
    for i in range(n):  # Q / 2 = Y q over the upper triangle of the symmetric Y
        for k in range(i, n):
            y_ik = ws[o_yv + r]
            ws[o_rhs + 1 + i] += y_ik * q[k]
            if k > i:
                ws[o_rhs + 1 + k] += y_ik * q[i]
            r += 1
    ga_qd = 0.0
    for i in range(n):
        ga = 2.0 * ws[o_l + n * n + i] + 4.0 * ws[o_c + i]
        gv = 2.0 * ws[o_l + n * n + n + i] + 4.0 * ws[o_c + n + i]
        ga_qd += ga * qd[i]
        ws[o_rhs + 1 + i] = (
            -th_d * (ws[o_jq + i] - ws[o_jtq + i]) - 2.0 * ws[o_rhs + 1 + i] + th_d * th_d * ga - gv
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
def stored_invariants(th_d, ws):
    """:func:`nmode_invariants` at the state of the last right-hand side evaluation,
    from what it left in the workspace (``th_d``: the hub speed it used)."""
    a, vpot, qmq, bqd = ws[1], ws[2], ws[3], ws[4]
    energy = a * th_d * th_d + th_d * bqd + qmq + vpot
    return energy, 2.0 * a * th_d + bqd, qmq + vpot - a * th_d * th_d


@njit(cache=True)
def nmode_invariants(prescribed, y, p, th_d_given, ws):
    """``(E, p_theta, h)``: energy ``a th'^2 + th' b.q' + q'Mq' + V``, angular
    momentum ``2 a th' + b.q'`` and the held-speed Jacobi integral
    ``q'Mq' + V - a th'^2`` (units ``m_b l^2/2``)."""
    n = int(p[H_N])
    q = y[1 : 1 + n]
    qd = y[2 + n : 2 + 2 * n]
    th_d = th_d_given if prescribed else y[1 + n]
    _terms(n, q, qd, p, ws)
    return stored_invariants(th_d, ws)
