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
    r = np.zeros(n)
    Aq = np.zeros((n, n))
    Ap = np.zeros((n, n))
    Aa = np.zeros((n, n))
    rw = np.zeros(n)
    terms_into(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw)
    return r, Aq, Ap, Aa, rw


@njit(cache=True)
def terms_into(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw):  # pragma: no cover
    """:func:`terms` writing into preallocated ``r, Aq, Ap, Aa, rw`` (overwritten)."""
    n = q.size
    w2 = w * w
    r[:] = 0.0
    Aq[:, :] = 0.0
    Ap[:, :] = 0.0
    Aa[:, :] = 0.0
    rw[:] = 0.0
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
    Q = value @ X.T  # (S, N): contiguous rows
    P1 = d1 @ X.T
    P2 = d2 @ X.T
    Dg = D + gamma * M0
    R = np.zeros(N * nb)
    J = np.zeros((N * nb, N * nb + 2))
    Aq_all = np.empty((S, N, N))
    Ap_all = np.empty((S, N, N))
    Aa_all = np.empty((S, N, N))
    rs = np.empty((S, N))
    rws = np.empty((S, N))
    rgs = np.zeros((S, N))
    for s in range(S):
        # rws includes gamma M0 p through Dg
        terms_into(
            Q[s], P1[s], P2[s], w, M0, M2, T, G, Dg, K, K3,
            rs[s], Aq_all[s], Ap_all[s], Aa_all[s], rws[s],
        )  # fmt: skip
        for i in range(N):
            acc = 0.0
            for k in range(N):
                acc += M0[i, k] * P1[s, k]
            rgs[s, i] = w * acc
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
    blk = np.empty((nb, nb))
    for i in range(N):
        for m in range(N):
            for s in range(S):
                aq, ap, aa = Aq_all[s, i, m], Ap_all[s, i, m], Aa_all[s, i, m]
                for c in range(nb):
                    tmp[s, c] = aq * value[s, c] + ap * d1[s, c] + aa * d2[s, c]
            np.dot(project, tmp, blk)
            for b in range(nb):
                for c in range(nb):
                    J[i * nb + b, m * nb + c] = blk[b, c]
    return R, J


@njit(cache=True)
def sampled_derivatives_many(value, d1, d2, X, w, M0, M2, T, G, D, K, K3):  # pragma: no cover
    """:func:`sampled_derivatives` for ``X (P, N, nb)``, ``w (P,)``: ``(3, S, P, N, N)``."""
    P, N, _ = X.shape
    S = value.shape[0]
    out = np.empty((3, S, P, N, N))
    for p in range(P):
        one = sampled_derivatives(value, d1, d2, X[p], w[p], M0, M2, T, G, D, K, K3)
        for k in range(3):
            for s in range(S):
                out[k, s, p] = one[k, s]
    return out


@njit(cache=True)
def monodromy_many(L, tr, steps):  # pragma: no cover - compiled
    """:func:`rk4_monodromy` for lower blocks ``L (P, nodes, N, 2N)``: ``(P, 2N, 2N)``."""
    P, _, N, _ = L.shape
    out = np.empty((P, 2 * N, 2 * N))
    for p in range(P):
        out[p] = rk4_monodromy(L[p], tr[p], steps)
    return out


@njit(cache=True)
def sampled_derivatives(value, d1, d2, X, w, M0, M2, T, G, D, K, K3):  # pragma: no cover
    """``(dr/dq, dr/dp, dr/da)`` at the AFT samples, each ``(S, N, N)``."""
    N = X.shape[0]
    S = value.shape[0]
    Q = value @ X.T
    P1 = d1 @ X.T
    P2 = d2 @ X.T
    out = np.empty((3, S, N, N))
    r = np.empty(N)
    rw = np.empty(N)
    for s in range(S):
        terms_into(
            Q[s], P1[s], P2[s], w, M0, M2, T, G, D, K, K3, r, out[0, s], out[1, s], out[2, s], rw
        )
    return out


@njit(cache=True)
def state_matrices(Aq, Ap, Aa):  # pragma: no cover - compiled
    """Lower block ``L = -Aa^-1 [Aq Ap]`` (S, N, 2N) of ``A = [[0, I], L]``, and ``tr A``.

    Gaussian elimination with partial pivoting in place: these are tiny systems at
    thousands of nodes, where a LAPACK call per node costs more than the arithmetic.
    """
    S, N, _ = Aq.shape
    L = np.empty((S, N, 2 * N))
    tr = np.zeros(S)
    a = np.empty((N, N))
    b = np.empty((N, 2 * N))
    for s in range(S):
        for i in range(N):
            for j in range(N):
                a[i, j] = Aa[s, i, j]
                b[i, j] = -Aq[s, i, j]
                b[i, N + j] = -Ap[s, i, j]
        for c in range(N):
            piv = c
            for r in range(c + 1, N):
                if abs(a[r, c]) > abs(a[piv, c]):
                    piv = r
            if piv != c:
                for j in range(N):
                    a[c, j], a[piv, j] = a[piv, j], a[c, j]
                for j in range(2 * N):
                    b[c, j], b[piv, j] = b[piv, j], b[c, j]
            inv = 1.0 / a[c, c]
            for r in range(c + 1, N):
                f = a[r, c] * inv
                if f != 0.0:
                    for j in range(c, N):
                        a[r, j] -= f * a[c, j]
                    for j in range(2 * N):
                        b[r, j] -= f * b[c, j]
        for c in range(N - 1, -1, -1):
            for j in range(2 * N):
                acc = b[c, j]
                for k in range(c + 1, N):
                    acc -= a[c, k] * L[s, k, j]
                L[s, c, j] = acc / a[c, c]
        for i in range(N):
            tr[s] += L[s, i, N + i]
    return L, tr


@njit(cache=True)
def _apply(L, Y, out):  # pragma: no cover - compiled
    """``out = [[0, I], L] @ Y`` for ``Y`` (2N, 2N)."""
    N = L.shape[0]
    M = Y.shape[1]
    for i in range(N):
        for j in range(M):
            out[i, j] = Y[N + i, j]
    for i in range(N):
        for j in range(M):
            acc = 0.0
            for k in range(2 * N):
                acc += L[i, k] * Y[k, j]
            out[N + i, j] = acc


@njit(cache=True)
def rk4_monodromy(L, tr, steps):  # pragma: no cover - compiled
    """Fundamental matrix over ``theta in [0, 2 pi]`` by RK4 on the nodes of ``L``.

    ``L`` holds the lower blocks at ``2 steps + 1`` nodes ``theta = k pi / steps``. With
    one degree of freedom the result is rescaled to Liouville's determinant
    ``exp(int tr A)`` (periodic trapezoid rule), which removes RK4's volume error
    exactly. With several it is not: the volume error sits in the fastest modes (RK4
    damps them slightly, which cannot fake an instability), and spreading it over all
    multipliers could.
    """
    N = L.shape[1]
    n = 2 * N
    h = 2.0 * np.pi / steps
    Y = np.eye(n)
    k1 = np.empty((n, n))
    k2 = np.empty((n, n))
    k3 = np.empty((n, n))
    k4 = np.empty((n, n))
    T = np.empty((n, n))
    for i in range(steps):
        j = 2 * i
        _apply(L[j], Y, k1)
        for a in range(n):
            for b in range(n):
                T[a, b] = Y[a, b] + 0.5 * h * k1[a, b]
        _apply(L[j + 1], T, k2)
        for a in range(n):
            for b in range(n):
                T[a, b] = Y[a, b] + 0.5 * h * k2[a, b]
        _apply(L[j + 1], T, k3)
        for a in range(n):
            for b in range(n):
                T[a, b] = Y[a, b] + h * k3[a, b]
        _apply(L[j + 2], T, k4)
        for a in range(n):
            for b in range(n):
                Y[a, b] += h / 6.0 * (k1[a, b] + 2.0 * k2[a, b] + 2.0 * k3[a, b] + k4[a, b])
    if n == 2:
        integral = 0.0
        for i in range(steps):
            integral += tr[2 * i]
        integral *= h
        det = Y[0, 0] * Y[1, 1] - Y[0, 1] * Y[1, 0]
        if det > 0.0:
            Y *= np.sqrt(np.exp(integral) / det)
    return Y


@njit(cache=True)
def hb_newton(
    value, d1, d2, project, M0, M2, T, G, D, K, K3, force, i_sin, y_pred, t, fixed, tol, max_it
):  # pragma: no cover - compiled
    """Newton corrector of the forced HB system, compiled (loop of :func:`.hbcore.newton`).

    ``y = [x (N nb), w]``. ``fixed``: hold ``w`` (square system in ``x``); otherwise the
    pseudo-arclength system ``R = 0, t.(y - y_pred) = 0``. Returns
    ``(y, [R_x R_w], residual max-norm, iterations, converged)``.
    """
    N = M0.shape[0]
    m = y_pred.size - 1
    nb = m // N
    y = y_pred.copy()
    R, J = hb_system(
        value, d1, d2, project, np.ascontiguousarray(y[:m]).reshape(N, nb), y[m], 0.0,
        M0, M2, T, G, D, K, K3, force, i_sin,
    )  # fmt: skip
    res = np.max(np.abs(R))
    floor = max(tol, 1e-9)
    for it in range(1, max_it + 1):
        if fixed:
            dx = np.linalg.solve(np.ascontiguousarray(J[:, :m]), -R)
            step = np.max(np.abs(dx))
            y[:m] += dx
        else:
            A = np.empty((m + 1, m + 1))
            A[:m, :] = J[:, : m + 1]
            A[m, :] = t
            b = np.empty(m + 1)
            b[:m] = -R
            b[m] = -np.dot(t, y - y_pred)
            dy = np.linalg.solve(A, b)
            step = np.max(np.abs(dy))
            y += dy
        R, J = hb_system(
            value, d1, d2, project, np.ascontiguousarray(y[:m]).reshape(N, nb), y[m], 0.0,
            M0, M2, T, G, D, K, K3, force, i_sin,
        )  # fmt: skip
        res = np.max(np.abs(R))
        if not (np.isfinite(res) and np.isfinite(step)):
            return y, J[:, : m + 1].copy(), res, it, False
        if res < tol and step < floor:
            return y, J[:, : m + 1].copy(), res, it, True
    return y, J[:, : m + 1].copy(), res, max_it, False


@njit(cache=True)
def _matmul(A, B, out):  # pragma: no cover - compiled
    """``out = A @ B`` for small square matrices (no allocation, no BLAS call)."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(n):
                acc += A[i, k] * B[k, j]
            out[i, j] = acc


@njit(cache=True)
def _expm_small(A, out, work):  # pragma: no cover - compiled
    """``out = exp(A)`` of a small matrix: scaling and squaring of the degree-8 Taylor
    polynomial (Horner), scaled to 1-norm <= 1/8 (truncation 4e-14 relative).
    ``A`` is overwritten; ``work`` is a scratch matrix of the same shape."""
    n = A.shape[0]
    norm = 0.0
    for j in range(n):
        col = 0.0
        for i in range(n):
            col += abs(A[i, j])
        norm = max(norm, col)
    s = 0
    while norm > 0.125 and s < 60:
        norm *= 0.5
        s += 1
    f = 0.5**s
    for i in range(n):
        for j in range(n):
            A[i, j] *= f
            out[i, j] = 1.0 if i == j else 0.0
    for k in range(8, 0, -1):
        _matmul(A, out, work)
        inv = 1.0 / k
        for i in range(n):
            for j in range(n):
                out[i, j] = work[i, j] * inv + (1.0 if i == j else 0.0)
    for _ in range(s):
        _matmul(out, out, work)
        out[:, :] = work


@njit(cache=True)
def magnus_monodromy(L, steps):  # pragma: no cover - compiled
    """Fundamental matrix over ``theta in [0, 2 pi]`` by the fourth-order Magnus method.

    ``L`` holds the lower blocks at the two Gauss-Legendre nodes of each of ``steps``
    equal steps (``(2 steps, N, 2N)``). Per step ``exp(h/2 (A1 + A2) + sqrt(3)/12 h^2
    [A2, A1])``: the matrix exponential carries the fast linear oscillation exactly,
    so the steps need only follow the variation of the coefficients, not the period
    of the fastest mode as an explicit method must.
    """
    N = L.shape[1]
    n = 2 * N
    h = 2.0 * np.pi / steps
    c = np.sqrt(3.0) / 12.0 * h * h
    # balanced state z = [delta, delta'/f], f ~ the fastest frequency: the blocks of A
    # are then all O(f), so the exponential needs few squarings
    big = 0.0
    for k in range(L.shape[0]):
        for i in range(N):
            for j in range(N):
                big = max(big, abs(L[k, i, j]))
    f = max(np.sqrt(big), 1.0)
    A1 = np.zeros((n, n))
    A2 = np.zeros((n, n))
    for i in range(N):
        A1[i, N + i] = f
        A2[i, N + i] = f
    Y = np.eye(n)
    E = np.empty((n, n))
    Om = np.empty((n, n))
    C1 = np.empty((n, n))
    C2 = np.empty((n, n))
    for k in range(steps):
        for i in range(N):
            for j in range(N):
                A1[N + i, j] = L[2 * k, i, j] / f
                A2[N + i, j] = L[2 * k + 1, i, j] / f
                A1[N + i, N + j] = L[2 * k, i, N + j]
                A2[N + i, N + j] = L[2 * k + 1, i, N + j]
        _matmul(A2, A1, C1)
        _matmul(A1, A2, C2)
        for i in range(n):
            for j in range(n):
                Om[i, j] = 0.5 * h * (A1[i, j] + A2[i, j]) + c * (C1[i, j] - C2[i, j])
        _expm_small(Om, E, C1)
        _matmul(E, Y, C2)
        Y[:, :] = C2
    # back to [delta, delta']: Y = D^-1 Y_z D with D = diag(I, I/f)
    for i in range(N):
        for j in range(N):
            Y[i, N + j] /= f
            Y[N + i, j] *= f
    return Y


@njit(cache=True)
def magnus_many(L, steps):  # pragma: no cover - compiled
    """:func:`magnus_monodromy` for ``L (P, 2 steps, N, 2N)``: ``(P, 2N, 2N)``."""
    P, _, N, _ = L.shape
    out = np.empty((P, 2 * N, 2 * N))
    for p in range(P):
        out[p] = magnus_monodromy(L[p], steps)
    return out
