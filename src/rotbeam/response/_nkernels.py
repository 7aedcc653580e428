"""Numba kernels of the N-DOF harmonic balance (:mod:`.hbcore`) and its Floquet analysis.

One function, :func:`terms`, evaluates the time-domain residual of the polynomial
oscillator (:mod:`.polynomial`) at one phase together with its exact partial derivatives;
the HB Jacobian (AFT), the monodromy matrix and the shooting variational equations are all
built from it, so the three can never disagree. Compiled on first use, cached on disk.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def terms(q, p, a, w, M0, M2, T, G, D, K, K3):  # pragma: no cover - compiled
    """Residual and derivatives at one phase, ``' = d/dtheta``, ``theta = w t*``.

    ``r = w^2 (M(q) a + T(q,p,p)) + w (G(q) p + D p) + K q + K3(q,q,q)`` with ``p = q'``,
    ``a = q''``. Returns ``(r, dr/dq, dr/dp, dr/da, dr/dw)``.
    """
    n = q.size
    w2 = w * w
    r = np.zeros(n)
    Aq = np.zeros((n, n))
    Ap = np.zeros((n, n))
    Aa = np.zeros((n, n))
    rw = np.zeros(n)
    for i in range(n):
        inert = 0.0
        visc = 0.0
        for k in range(n):
            mik = M0[i, k]
            for j in range(n):
                s = 0.0
                for m in range(n):
                    s += M2[i, k, j, m] * q[m]
                mik += s * q[j]
                # dM_ik/dq_j = 2 M2[i,k,j,l] q_l (symmetric in j, l)
                Aq[i, j] += w2 * 2.0 * s * a[k]
            Aa[i, k] = w2 * mik
            inert += mik * a[k]
            visc += D[i, k] * p[k]
            Ap[i, k] += w * D[i, k]
        for m in range(n):
            for j in range(n):
                for k in range(n):
                    t = T[i, m, j, k]
                    inert += t * q[m] * p[j] * p[k]
                    Aq[i, m] += w2 * t * p[j] * p[k]
                    Ap[i, j] += w2 * 2.0 * t * q[m] * p[k]
        for j in range(n):
            for k in range(n):
                g = G[i, j, k]
                visc += g * q[k] * p[j]
                Aq[i, k] += w * g * p[j]
                Ap[i, j] += w * g * q[k]
        stiff = 0.0
        for j in range(n):
            stiff += K[i, j] * q[j]
            Aq[i, j] += K[i, j]
            for k in range(n):
                for m in range(n):
                    c = K3[i, j, k, m]
                    stiff += c * q[j] * q[k] * q[m]
                    Aq[i, j] += 3.0 * c * q[k] * q[m]  # K3 symmetric in (j, k, m)
        r[i] = w2 * inert + w * visc + stiff
        rw[i] = 2.0 * w * inert + visc
    return r, Aq, Ap, Aa, rw


@njit(cache=True)
def hb_system(
    value, d1, d2, project, X, w, gamma, M0, M2, T, G, D, K, K3, force, i_sin
):  # pragma: no cover - compiled
    """HB residual ``R`` (N nb,) and ``[R_x R_w R_gamma]`` (N nb, N nb + 2).

    ``X`` is ``(N, nb)`` (DOF-major unknowns); ``gamma`` adds the artificial damping
    ``gamma M0 q_dot`` used to regularise free (NNM) continuation; ``force (N,)`` acts on
    the ``sin`` coefficient ``i_sin`` (``-1``: none).
    """
    N, nb = X.shape
    S = value.shape[0]
    Q = X @ value.T  # (N, S)
    P1 = X @ d1.T
    P2 = X @ d2.T
    Dg = D + gamma * M0
    R = np.zeros(N * nb)
    J = np.zeros((N * nb, N * nb + 2))
    Aq_all = np.empty((S, N, N))
    Ap_all = np.empty((S, N, N))
    Aa_all = np.empty((S, N, N))
    rs = np.empty((S, N))
    rws = np.empty((S, N))
    rgs = np.empty((S, N))
    for s in range(S):
        r, Aq, Ap, Aa, rw = terms(
            Q[:, s].copy(), P1[:, s].copy(), P2[:, s].copy(), w, M0, M2, T, G, Dg, K, K3
        )
        rs[s] = r
        rws[s] = rw  # includes gamma M0 p through Dg
        rgs[s] = w * (M0 @ np.ascontiguousarray(P1[:, s]))
        Aq_all[s] = Aq
        Ap_all[s] = Ap
        Aa_all[s] = Aa
    for i in range(N):
        for b in range(nb):
            acc = 0.0
            accw = 0.0
            accg = 0.0
            for s in range(S):
                acc += project[b, s] * rs[s, i]
                accw += project[b, s] * rws[s, i]
                accg += project[b, s] * rgs[s, i]
            R[i * nb + b] = acc
            J[i * nb + b, N * nb] = accw
            J[i * nb + b, N * nb + 1] = accg
        if i_sin >= 0:
            R[i * nb + i_sin] -= force[i]
    tmp = np.empty((S, nb))
    for i in range(N):
        for m in range(N):
            for s in range(S):
                aq, ap, aa = Aq_all[s, i, m], Ap_all[s, i, m], Aa_all[s, i, m]
                for c in range(nb):
                    tmp[s, c] = aq * value[s, c] + ap * d1[s, c] + aa * d2[s, c]
            blk = project @ tmp
            for b in range(nb):
                for c in range(nb):
                    J[i * nb + b, m * nb + c] = blk[b, c]
    return R, J


@njit(cache=True)
def sampled_derivatives(value, d1, d2, X, w, M0, M2, T, G, D, K, K3):  # pragma: no cover
    """``(dr/dq, dr/dp, dr/da)`` at the AFT samples, each ``(S, N, N)``."""
    N = X.shape[0]
    S = value.shape[0]
    Q = X @ value.T
    P1 = X @ d1.T
    P2 = X @ d2.T
    out = np.empty((3, S, N, N))
    for s in range(S):
        _, Aq, Ap, Aa, _ = terms(
            Q[:, s].copy(), P1[:, s].copy(), P2[:, s].copy(), w, M0, M2, T, G, D, K, K3
        )
        out[0, s] = Aq
        out[1, s] = Ap
        out[2, s] = Aa
    return out


@njit(cache=True)
def state_matrices(Aq, Ap, Aa):  # pragma: no cover - compiled
    """``A = [[0, I], [-Aa^-1 Aq, -Aa^-1 Ap]]`` at every node, and its trace."""
    S, N, _ = Aq.shape
    A = np.zeros((S, 2 * N, 2 * N))
    tr = np.zeros(S)
    rhs = np.empty((N, 2 * N))
    for s in range(S):
        rhs[:, :N] = Aq[s]
        rhs[:, N:] = Ap[s]
        low = -np.linalg.solve(Aa[s], rhs)
        for i in range(N):
            A[s, i, N + i] = 1.0
            tr[s] += low[i, N + i]
            for j in range(2 * N):
                A[s, N + i, j] = low[i, j]
    return A, tr


@njit(cache=True)
def rk4_monodromy(A, tr, steps):  # pragma: no cover
    """Fundamental matrix over ``theta in [0, 2 pi]`` by RK4 on nodes ``A[0], A[1], ...``.

    ``A`` holds ``2 steps + 1`` matrices at ``theta = k pi / steps``. The result is
    rescaled to Liouville's determinant ``exp(int tr A)`` (periodic trapezoid rule).
    """
    n = A.shape[1]
    h = 2.0 * np.pi / steps
    Y = np.eye(n)
    for i in range(steps):
        j = 2 * i
        k1 = A[j] @ Y
        k2 = A[j + 1] @ (Y + 0.5 * h * k1)
        k3 = A[j + 1] @ (Y + 0.5 * h * k2)
        k4 = A[j + 2] @ (Y + h * k3)
        Y = Y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    integral = 0.0
    for i in range(steps):
        integral += tr[2 * i]
    integral *= h
    det = np.linalg.det(Y)
    if det > 0.0:
        Y *= (np.exp(integral) / det) ** (1.0 / n)
    return Y
