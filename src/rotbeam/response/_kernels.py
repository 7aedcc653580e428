"""Numba kernels for the HB residual/Jacobian and the monodromy matrix.

They implement exactly the formulas documented in :mod:`.harmonic` and :mod:`.stability`
(the NumPy expressions there are the reference; ``tests/test_response_harmonic.py``
checks the two agree). The matrices are tiny (``4H+1`` by ``2H+1``), so interpreter and
BLAS-call overhead, not arithmetic, dominates a NumPy version; compiled loops remove it.
Compiled on first use and cached on disk.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def hb_system(value, d1, d2, project, x, w, e3, k1, k3, zeta, force, i_sin):  # pragma: no cover
    """``R`` (n,) and ``[R_x R_w]`` (n, n+1) of the forced HB residual (see harmonic.py)."""
    N, n = value.shape
    q = value @ x
    q1 = d1 @ x
    q2 = d2 @ x
    w2 = w * w
    r = np.empty(N)
    g0 = np.empty(N)
    g1 = np.empty(N)
    g2 = np.empty(N)
    rw = np.empty(N)
    for j in range(N):
        m = 1.0 + e3 * q[j] * q[j]
        inertia = m * q2[j] + e3 * q[j] * q1[j] * q1[j]
        r[j] = w2 * inertia + 2.0 * zeta * w * q1[j] + k1 * q[j] + k3 * q[j] ** 3
        g0[j] = w2 * e3 * (2.0 * q[j] * q2[j] + q1[j] * q1[j]) + k1 + 3.0 * k3 * q[j] * q[j]
        g1[j] = 2.0 * w2 * e3 * q[j] * q1[j] + 2.0 * zeta * w
        g2[j] = w2 * m
        rw[j] = 2.0 * w * inertia + 2.0 * zeta * q1[j]
    R = project @ r
    if i_sin >= 0:
        R[i_sin] -= force
    J = np.empty((n, n + 1))
    for c in range(n):
        for i in range(n):
            s = 0.0
            for j in range(N):
                s += project[i, j] * (g0[j] * value[j, c] + g1[j] * d1[j, c] + g2[j] * d2[j, c])
            J[i, c] = s
    J[:, n] = project @ rw
    return R, J


@njit(cache=True)
def monodromy(value, d1, d2, X, w, e3, k1, k3, zeta, steps):  # pragma: no cover
    """RK4 fundamental matrix over tau in [0, 2 pi] for each row of ``X``.

    ``value, d1, d2`` are the basis matrices at the ``2 steps + 1`` RK4 nodes/midpoints.
    The result is rescaled to Liouville's exact determinant (trapezoid rule on the
    nodes); returns ``(monodromy (P, 2, 2), multipliers (P, 2) complex)``.
    """
    P = X.shape[0]
    mu = np.empty((P, 2), dtype=np.complex128)
    h = 2.0 * np.pi / steps
    out = np.empty((P, 2, 2))
    M = value.shape[0]
    a = np.empty(M)
    b = np.empty(M)
    for p in range(P):
        q = value @ X[p]
        q1 = d1 @ X[p]
        q2 = d2 @ X[p]
        ww = w[p] * w[p]
        inv_mass = 0.0
        for j in range(M):
            m = 1.0 + e3 * q[j] * q[j]
            if j % 2 == 0 and j < M - 1:
                inv_mass += 1.0 / m
            a[j] = -(
                ww * e3 * (2.0 * q[j] * q2[j] + q1[j] * q1[j]) + k1 + 3.0 * k3 * q[j] * q[j]
            ) / (ww * m)
            b[j] = -(2.0 * ww * e3 * q[j] * q1[j] + 2.0 * zeta * w[p]) / (ww * m)
        for col in range(2):
            y0 = 1.0 if col == 0 else 0.0
            y1 = 0.0 if col == 0 else 1.0
            for i in range(steps):
                j = 2 * i
                k10, k11 = y1, a[j] * y0 + b[j] * y1
                t0, t1 = y0 + 0.5 * h * k10, y1 + 0.5 * h * k11
                k20, k21 = t1, a[j + 1] * t0 + b[j + 1] * t1
                t0, t1 = y0 + 0.5 * h * k20, y1 + 0.5 * h * k21
                k30, k31 = t1, a[j + 1] * t0 + b[j + 1] * t1
                t0, t1 = y0 + h * k30, y1 + h * k31
                k40, k41 = t1, a[j + 2] * t0 + b[j + 2] * t1
                y0 += h / 6.0 * (k10 + 2.0 * k20 + 2.0 * k30 + k40)
                y1 += h / 6.0 * (k11 + 2.0 * k21 + 2.0 * k31 + k41)
            out[p, 0, col] = y0
            out[p, 1, col] = y1
        det_exact = np.exp(-2.0 * zeta / w[p] * h * inv_mass)
        det = out[p, 0, 0] * out[p, 1, 1] - out[p, 0, 1] * out[p, 1, 0]
        out[p] *= np.sqrt(abs(det_exact / det))
        tr = out[p, 0, 0] + out[p, 1, 1]
        disc = np.sqrt(complex(0.25 * tr * tr - det_exact))
        r1, r2 = 0.5 * tr + disc, 0.5 * tr - disc
        if abs(r1) >= abs(r2):
            mu[p, 0], mu[p, 1] = r1, r2
        else:
            mu[p, 0], mu[p, 1] = r2, r1
    return out, mu


@njit(cache=True)
def solve(A, b):  # pragma: no cover
    """``np.linalg.solve`` without NumPy's per-call overhead (small dense systems)."""
    return np.linalg.solve(A, b)


@njit(cache=True)
def hb_newton(
    value,
    d1,
    d2,
    project,
    e3,
    k1,
    k3,
    zeta,
    force,
    i_sin,
    y_pred,
    t,
    fixed,
    tolerance,
    max_iterations,
):  # pragma: no cover
    """Newton corrector of :mod:`.continuation` for the HB system, compiled.

    ``fixed``: hold the frequency (``R = 0`` in x only); otherwise the pseudo-arclength
    system ``R = 0, t.(y - y_pred) = 0``. Returns ``(y, J, residual, iterations, ok)``.
    """
    n = y_pred.size - 1
    y = y_pred.copy()
    R, J = hb_system(value, d1, d2, project, y[:n].copy(), y[n], e3, k1, k3, zeta, force, i_sin)
    floor = max(tolerance, 1e-9)
    for it in range(1, max_iterations + 1):
        if fixed:
            A = np.ascontiguousarray(J[:, :n])
            dx = np.linalg.solve(A, -R)
            step = np.max(np.abs(dx))
            y[:n] += dx
        else:
            A = np.empty((n + 1, n + 1))
            A[:n, :] = J
            A[n, :] = t
            b = np.empty(n + 1)
            b[:n] = -R
            b[n] = -np.dot(t, y - y_pred)
            dy = np.linalg.solve(A, b)
            step = np.max(np.abs(dy))
            y += dy
        R, J = hb_system(value, d1, d2, project, y[:n].copy(), y[n], e3, k1, k3, zeta, force, i_sin)
        res = np.max(np.abs(R))
        if not np.isfinite(res) or not np.isfinite(step):
            return y, J, res, it, False
        if res < tolerance and step < floor:
            return y, J, res, it, True
    return y, J, np.max(np.abs(R)), max_iterations, False
