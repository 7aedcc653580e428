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
    inertia, gyro = present(M2, T, G)
    terms_into(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro)
    return r, Aq, Ap, Aa, rw


@njit(cache=True)
def present(M2, T, G):  # pragma: no cover - compiled
    """``(M2 or T nonzero, G nonzero)``: which optional tensors :func:`terms_into` must
    contract (a zero tensor adds nothing, so skipping it is exact; found once per call
    of a kernel, not per sample)."""
    inertia = False
    for x in M2.ravel():
        if x != 0.0:
            inertia = True
            break
    if not inertia:
        for x in T.ravel():
            if x != 0.0:
                inertia = True
                break
    gyro = False
    for x in G.ravel():
        if x != 0.0:
            gyro = True
            break
    return inertia, gyro


@njit(cache=True)
def terms_into(
    q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro
):  # pragma: no cover - compiled
    """:func:`terms` writing into preallocated ``r, Aq, Ap, Aa, rw`` (overwritten).

    Each tensor is contracted one index at a time, innermost over its last index, and
    the partial contractions serve the residual and its derivatives alike (one
    multiply-add per tensor entry); the symmetries of :mod:`.polynomial` are used.
    ``inertia``, ``gyro``: contract ``M2, T`` and ``G`` (:func:`present`).
    One to four degrees of freedom get a copy compiled for their size (LLVM unrolls
    the short loops: about 2x faster at N = 3).
    """
    n = q.size
    if n == 1:
        _terms_n(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, 1)
    elif n == 2:
        _terms_n(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, 2)
    elif n == 3:
        _terms_n(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, 3)
    elif n == 4:
        _terms_n(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, 4)
    else:
        _terms_n(q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, n)


@njit(cache=True, inline="always")
def _terms_n(
    q, p, a, w, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro, n
):  # pragma: no cover - compiled
    w2 = w * w
    for i in range(n):
        for j in range(n):
            Aq[i, j] = K[i, j]
            Ap[i, j] = w * D[i, j]
        inert = 0.0
        visc = 0.0
        stiff = 0.0
        # M(q) a: M_ik = M0_ik + s_ikj q_j, s_ikj = M2_ikjm q_m; dM_ik/dq_j = 2 s_ikj
        for k in range(n):
            mik = M0[i, k]
            ak = a[k]
            if inertia:
                for j in range(n):
                    s = 0.0
                    for m in range(n):
                        s += M2[i, k, j, m] * q[m]
                    mik += s * q[j]
                    Aq[i, j] += 2.0 * w2 * s * ak
            Aa[i, k] = w2 * mik
            inert += mik * ak
            visc += D[i, k] * p[k]
        # T(q, p, p)_i = T_imjk q_m p_j p_k: u_mj = T_imjk p_k, v_m = u_mj p_j
        if inertia:
            for m in range(n):
                qm = q[m]
                vm = 0.0
                for j in range(n):
                    u = 0.0
                    for k in range(n):
                        u += T[i, m, j, k] * p[k]
                    vm += u * p[j]
                    Ap[i, j] += 2.0 * w2 * u * qm
                inert += vm * qm
                Aq[i, m] += w2 * vm
        # G(q) p: G_ijk q_k p_j
        if gyro:
            for j in range(n):
                gq = 0.0
                pj = p[j]
                for k in range(n):
                    g = G[i, j, k]
                    gq += g * q[k]
                    Aq[i, k] += w * g * pj
                visc += gq * pj
                Ap[i, j] += w * gq
        # K q + K3(q, q, q): s_j = K3_ijkm q_k q_m, d/dq_j = 3 s_j (K3 symmetric)
        for j in range(n):
            sj = 0.0
            for k in range(n):
                t = 0.0
                for m in range(n):
                    t += K3[i, j, k, m] * q[m]
                sj += t * q[k]
            stiff += (K[i, j] + sj) * q[j]
            Aq[i, j] += 3.0 * sj
        r[i] = w2 * inert + w * visc + stiff
        rw[i] = 2.0 * w * inert + visc


@njit(cache=True)
def acceleration(y, s, t, w, f, M0, M2, T, G, D, K, K3, inertia, gyro):  # pragma: no cover
    """``dy/dtau`` of the oscillator in a time ``tau`` with ``t* = s tau``, state
    ``y = (q, dq/dtau)``, force ``f sin(w t*)``: the residual of :func:`terms_into` at zero
    acceleration (``T + G p + D p + K q + K3``) and its ``dr/da = M(q)`` give
    ``M(q) q'' = f sin(w t*) - r``, so the time integration evaluates exactly the equations
    the harmonic balance balances."""
    n = M0.shape[0]
    q = y[:n]
    p = y[n:] / s
    r = np.zeros(n)
    Aq = np.zeros((n, n))
    Ap = np.zeros((n, n))
    Aa = np.zeros((n, n))
    rw = np.zeros(n)
    terms_into(q, p, np.zeros(n), 1.0, M0, M2, T, G, D, K, K3, r, Aq, Ap, Aa, rw, inertia, gyro)
    load = np.sin(w * s * t)
    rhs = np.empty(n)
    for i in range(n):
        rhs[i] = f[i] * load - r[i]
    out = np.empty(2 * n)
    out[:n] = y[n:]
    out[n:] = np.linalg.solve(Aa, rhs) * (s * s)
    return out


@njit(cache=True)
def hb_system(
    value, d1, d2, project, X, w, gamma, M0, M2, T, G, D, K, K3, force, i_sin
):  # pragma: no cover - compiled
    """HB residual ``R`` (N nb,) and ``[R_x R_w R_gamma]`` (N nb, N nb + 2).

    ``X`` is ``(N, nb)`` (DOF-major unknowns); ``gamma`` adds the artificial damping
    ``gamma M0 q_dot`` used to regularise free (NNM) continuation; ``force (N,)`` acts on
    the ``sin`` coefficient ``i_sin`` (``-1``: none).
    """
    R, J, Aq_all, Ap_all, Aa_all = _hb_residual(
        value, d1, d2, project, X, w, gamma, M0, M2, T, G, D, K, K3, force, i_sin
    )
    _hb_jacobian_x(value, d1, d2, project, Aq_all, Ap_all, Aa_all, J)
    return R, J


@njit(cache=True)
def _hb_residual(
    value, d1, d2, project, X, w, gamma, M0, M2, T, G, D, K, K3, force, i_sin
):  # pragma: no cover - compiled
    """:func:`hb_system` but for ``R_x``: ``(R, J with its R_w, R_gamma columns, and the
    partial derivatives at the samples)``, which :func:`_hb_jacobian_x` turns into
    ``R_x`` when it is needed."""
    N, nb = X.shape
    S = value.shape[0]
    Q = np.zeros((S, N))  # q, q', q'' at the samples (loops: three tiny BLAS calls cost more)
    P1 = np.zeros((S, N))
    P2 = np.zeros((S, N))
    for s in range(S):
        for i in range(N):
            q0 = 0.0
            q1 = 0.0
            q2 = 0.0
            for c in range(nb):
                x = X[i, c]
                q0 += value[s, c] * x
                q1 += d1[s, c] * x
                q2 += d2[s, c] * x
            Q[s, i] = q0
            P1[s, i] = q1
            P2[s, i] = q2
    Dg = D + gamma * M0
    R = np.zeros(N * nb)
    J = np.zeros((N * nb, N * nb + 2))
    Aq_all = np.empty((S, N, N))
    Ap_all = np.empty((S, N, N))
    Aa_all = np.empty((S, N, N))
    rs = np.empty((S, N))
    rws = np.empty((S, N))
    rgs = np.zeros((S, N))
    inertia, gyro = present(M2, T, G)
    for s in range(S):
        # rws includes gamma M0 p through Dg
        terms_into(
            Q[s], P1[s], P2[s], w, M0, M2, T, G, Dg, K, K3,
            rs[s], Aq_all[s], Ap_all[s], Aa_all[s], rws[s], inertia, gyro,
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
    return R, J, Aq_all, Ap_all, Aa_all


@njit(cache=True)
def _hb_jacobian_x(value, d1, d2, project, Aq_all, Ap_all, Aa_all, J):  # pragma: no cover
    """Fill the ``R_x`` columns of ``J`` from the partial derivatives at the samples."""
    S, N, _ = Aq_all.shape
    nb = value.shape[1]
    # every (i, m) block of R_x is project @ (sampled partials x basis values): all N^2
    # blocks side by side in one product (one BLAS call instead of N^2)
    tmp = np.empty((S, N * N * nb))
    for i in range(N):
        for m in range(N):
            col = (i * N + m) * nb
            for s in range(S):
                aq, ap, aa = Aq_all[s, i, m], Ap_all[s, i, m], Aa_all[s, i, m]
                for c in range(nb):
                    tmp[s, col + c] = aq * value[s, c] + ap * d1[s, c] + aa * d2[s, c]
    blk = project @ tmp
    for i in range(N):
        for m in range(N):
            col = (i * N + m) * nb
            for b in range(nb):
                for c in range(nb):
                    J[i * nb + b, m * nb + c] = blk[b, col + c]


@njit(cache=True)
def sampled_derivatives_many(value, d1, d2, X, w, M0, M2, T, G, D, K, K3):  # pragma: no cover
    """:func:`sampled_derivatives` for ``X (P, N, nb)``, ``w (P,)``: ``(S, 3, P, N, N)``
    (sample-major, so that interpolating in the phase is one matrix product)."""
    P, N, _ = X.shape
    S = value.shape[0]
    out = np.empty((S, 3, P, N, N))
    for p in range(P):
        one = sampled_derivatives(value, d1, d2, X[p], w[p], M0, M2, T, G, D, K, K3)
        for k in range(3):
            for s in range(S):
                out[s, k, p] = one[k, s]
    return out


@njit(cache=True)
def monodromy_many(at_nodes, h, square):  # pragma: no cover - compiled
    """:func:`rk4_monodromy` of every orbit in ``at_nodes`` ``(nodes, 3, P, N, N)``
    (``dr/dq, dr/dp, dr/da`` at the RK4 nodes), steps of length ``h``: ``(P, 2N, 2N)``.
    ``square``: the nodes span half the period (coefficients of period ``pi``), and the
    result is that half-period map squared."""
    _, _, P, N, _ = at_nodes.shape
    out = np.empty((P, 2 * N, 2 * N))
    for p in range(P):
        L, tr = state_matrices(at_nodes[:, 0, p], at_nodes[:, 1, p], at_nodes[:, 2, p])
        phi = rk4_monodromy(L, tr, h)
        out[p] = phi @ phi if square else phi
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
    inertia, gyro = present(M2, T, G)
    for s in range(S):
        terms_into(
            Q[s], P1[s], P2[s], w, M0, M2, T, G, D, K, K3,
            r, out[0, s], out[1, s], out[2, s], rw, inertia, gyro,
        )  # fmt: skip
    return out


@njit(cache=True)
def state_matrices(Aq, Ap, Aa):  # pragma: no cover - compiled
    """Lower block ``L = -Aa^-1 [Aq Ap]`` (S, N, 2N) of ``A = [[0, I], L]``, and ``tr A``.

    Gaussian elimination with partial pivoting in place: these are tiny systems at
    thousands of nodes, where a LAPACK call per node costs more than the arithmetic.
    One degree of freedom (RK4 path) gets a copy compiled for its size; the Magnus
    kernels compile their own for theirs (:func:`magnus_many`).
    """
    N = Aq.shape[1]
    if N == 1:
        return _state_matrices(Aq, Ap, Aa, 1)
    return _state_matrices(Aq, Ap, Aa, N)


@njit(cache=True, inline="always")
def _state_matrices(Aq, Ap, Aa, N):  # pragma: no cover - compiled
    S = Aq.shape[0]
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
def rk4_monodromy(L, tr, h):  # pragma: no cover - compiled
    """Fundamental matrix over ``(L.shape[0] - 1) / 2`` RK4 steps of length ``h`` (one
    period: ``h = 2 pi / steps``).

    ``L`` holds the lower blocks at ``2 steps + 1`` nodes ``theta = k h / 2``. With
    one degree of freedom the result is rescaled to Liouville's determinant
    ``exp(int tr A)`` (trapezoid rule, spectrally exact over a period of ``tr``), which
    removes RK4's volume error exactly. With several it is not: the volume error sits in
    the fastest modes (RK4 damps them slightly, which cannot fake an instability), and
    spreading it over all multipliers could.
    """
    N = L.shape[1]
    n = 2 * N
    steps = (L.shape[0] - 1) // 2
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
def newton_converged(res, tol, step, previous, floor):  # pragma: no cover - compiled
    """Newton's stopping rule, for every corrector: the residual is below ``tol`` and the
    iterate's error is below ``floor``. The error is the last update ``step``, or, when
    the updates contract quadratically, the next update they predict,
    ``(step / previous^2) step^2`` (which spares the iteration that would only confirm
    it). ``previous``: the update before (0 on the first iteration)."""
    if not res < tol:
        return False
    if step < floor:
        return True
    return 0.0 < step < 0.1 * previous and step**3 < floor * previous**2


@njit(cache=True)
def hb_newton(
    value, d1, d2, project, M0, M2, T, G, D, K, K3, force, i_sin, y_pred, t, fixed, tol, max_it
):  # pragma: no cover - compiled
    """Newton corrector of the forced HB system, compiled (loop of :func:`.hbcore.newton`).

    ``y = [x (N nb), w]``. ``fixed``: hold ``w`` (square system in ``x``); otherwise the
    pseudo-arclength system ``R = 0, t.(y - y_pred) = 0``, and on convergence the unit
    tangent of the branch, oriented like ``t`` (the predictor's), from the last
    iteration's factorisation. Returns
    ``(y, [R_x R_w], residual max-norm, iterations, converged, tangent, has_tangent)``;
    the tangent is not computed at a fixed frequency, without convergence or when the
    bordered matrix is singular. When
    the tangent is returned, the Jacobian is the last iterate's (the point's own ``R_x``
    is not assembled: nothing needs it).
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
    none = np.zeros(m + 1)
    A = np.empty((m + 1, m + 1))
    b = np.zeros((m + 1, 2))
    b[m, 1] = 1.0
    tau = none
    previous = 0.0
    for it in range(1, max_it + 1):
        if fixed:
            # a 2-D right-hand side, as below: one LAPACK instantiation to compile
            dx = np.linalg.solve(np.ascontiguousarray(J[:, :m]), -R.reshape(m, 1))[:, 0]
            step = np.max(np.abs(dx))
            y[:m] += dx
        else:
            # the same factorisation gives the update and the tangent [R_x R_w; t] tau =
            # e_last at this iterate; at convergence the iterate is within the update
            # tolerance of the point, so is the tangent (it only steers the predictor)
            A[:m, :] = J[:, : m + 1]
            A[m, :] = t
            b[:m, 0] = -R
            b[m, 0] = -np.dot(t, y - y_pred)
            sol = np.linalg.solve(A, b)
            dy = np.ascontiguousarray(sol[:, 0])
            tau = np.ascontiguousarray(sol[:, 1])
            step = np.max(np.abs(dy))
            y += dy
        R, J_new, Aq_s, Ap_s, Aa_s = _hb_residual(
            value, d1, d2, project, np.ascontiguousarray(y[:m]).reshape(N, nb), y[m], 0.0,
            M0, M2, T, G, D, K, K3, force, i_sin,
        )  # fmt: skip
        res = np.max(np.abs(R))
        done = newton_converged(res, tol, step, previous, floor)
        previous = step
        if not done or fixed:  # the tangent (not fixed) needs no R_x at the new point
            _hb_jacobian_x(value, d1, d2, project, Aq_s, Ap_s, Aa_s, J_new)
            J = J_new
        if not (np.isfinite(res) and np.isfinite(step)):
            return y, J[:, : m + 1].copy(), res, it, False, none, False
        if done:
            if fixed:
                return y, J[:, : m + 1].copy(), res, it, True, none, False
            norm = np.sqrt(np.dot(tau, tau))
            if not (np.isfinite(norm) and norm > 0.0):
                return y, J[:, : m + 1].copy(), res, it, True, none, False
            tau = tau / (norm if np.dot(tau, t) >= 0.0 else -norm)
            return y, J[:, : m + 1].copy(), res, it, True, tau, True
    return y, J[:, : m + 1].copy(), res, max_it, False, none, False


@njit(cache=True, inline="always")
def _matmul_n(A, B, out, n):  # pragma: no cover - compiled
    """``out = A @ B`` for ``n x n`` matrices (no allocation, no BLAS call)."""
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(n):
                acc += A[i, k] * B[k, j]
            out[i, j] = acc


# 1/k!, k = 0..12: the Taylor coefficients of exp
_INV_FACTORIAL = np.array([1.0 / float(np.prod(np.arange(1, k + 1))) for k in range(13)])


@njit(cache=True, inline="always")
def _expm_n(A, out, work, a2, x, n):  # pragma: no cover - compiled
    """``out = exp(A)`` of an ``n x n`` matrix: scaling and squaring of the degree-12
    Taylor polynomial, scaled to 1-norm <= 1/2 (truncation ``0.5^13 / 13! = 2e-14``),
    the polynomial in Paterson-Stockmeyer form (5 products instead of Horner's 12).
    ``A`` is overwritten; ``work, a2, x`` are scratch matrices of the same shape."""
    norm = 0.0
    for j in range(n):
        col = 0.0
        for i in range(n):
            col += abs(A[i, j])
        norm = max(norm, col)
    s = 0
    while norm > 0.5 and s < 60:
        norm *= 0.5
        s += 1
    f = 0.5**s
    for i in range(n):
        for j in range(n):
            A[i, j] *= f
    c = _INV_FACTORIAL
    _matmul_n(A, A, a2, n)
    _matmul_n(a2, A, x, n)  # x = A^3
    # p = B3 x^3 + B2 x^2 + B1 x + B0, B_j = c_3j + c_3j+1 A + c_3j+2 A^2 (B3 adds c12 x)
    for i in range(n):
        for j in range(n):
            out[i, j] = c[10] * A[i, j] + c[11] * a2[i, j] + c[12] * x[i, j]
        out[i, i] += c[9]
    for b in range(3):  # a loop, not a tuple: one copy of the product in the code
        blk = 6 - 3 * b
        _matmul_n(out, x, work, n)
        for i in range(n):
            for j in range(n):
                out[i, j] = work[i, j] + c[blk + 1] * A[i, j] + c[blk + 2] * a2[i, j]
            out[i, i] += c[blk]
    for _ in range(s):
        _matmul_n(out, out, work, n)
        for i in range(n):
            for j in range(n):
                out[i, j] = work[i, j]


@njit(cache=True)
def expm_small(A):  # pragma: no cover - compiled
    """``exp(A)`` of a small square matrix by :func:`_expm_n` (tests check it against
    SciPy)."""
    n = A.shape[0]
    out = np.empty((n, n))
    w = np.empty((3, n, n))
    _expm_n(A.copy(), out, w[0], w[1], w[2], n)
    return out


@njit(cache=True)
def magnus_monodromy(L, h):  # pragma: no cover - compiled
    """Fundamental matrix over ``L.shape[0] / 2`` steps of length ``h`` (one period:
    ``h = 2 pi / steps``) by the fourth-order Magnus method.

    ``L`` holds the lower blocks at the two Gauss-Legendre nodes of each of the
    equal steps (``(2 steps, N, 2N)``). Per step ``exp(h/2 (A1 + A2) + sqrt(3)/12 h^2
    [A2, A1])``: the matrix exponential carries the fast linear oscillation exactly,
    so the steps need only follow the variation of the coefficients, not the period
    of the fastest mode as an explicit method must.
    """
    return _magnus(L, h, L.shape[1])


@njit(cache=True, inline="always")
def _magnus(L, h, N):  # pragma: no cover - compiled
    n = 2 * N
    steps = L.shape[0] // 2
    c = np.sqrt(3.0) / 12.0 * h * h
    # balanced state z = [delta, delta'/f], f ~ the fastest frequency: the blocks of A
    # are then all O(f), so the exponential needs few squarings
    big = 0.0
    for k in range(L.shape[0]):
        for i in range(N):
            for j in range(N):
                big = max(big, abs(L[k, i, j]))
    f = max(np.sqrt(big), 1.0)
    inv_f = 1.0 / f
    w = np.zeros((9, n, n))
    A1, A2, Y, Y2, E, Om, C1, S1, S2 = w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], w[8]
    for i in range(N):
        A1[i, N + i] = f
        A2[i, N + i] = f
    for i in range(n):
        Y[i, i] = 1.0
    for k in range(steps):
        for i in range(N):
            for j in range(N):
                A1[N + i, j] = L[2 * k, i, j] * inv_f
                A2[N + i, j] = L[2 * k + 1, i, j] * inv_f
                A1[N + i, N + j] = L[2 * k, i, N + j]
                A2[N + i, N + j] = L[2 * k + 1, i, N + j]
        # the commutator of A_k = [[0, f I], [P_k, Q_k]] in N x N blocks:
        # [A2, A1] = [[f (P1 - P2), f (Q1 - Q2)], [Q2 P1 - Q1 P2, f (P2 - P1) + [Q2, Q1]]]
        for i in range(N):
            for j in range(N):
                qp = 0.0
                qq = 0.0
                for m in range(N):
                    qp += A2[N + i, N + m] * A1[N + m, j] - A1[N + i, N + m] * A2[N + m, j]
                    qq += A2[N + i, N + m] * A1[N + m, N + j] - A1[N + i, N + m] * A2[N + m, N + j]
                dp = A1[N + i, j] - A2[N + i, j]
                C1[i, j] = f * dp
                C1[i, N + j] = f * (A1[N + i, N + j] - A2[N + i, N + j])
                C1[N + i, j] = qp
                C1[N + i, N + j] = qq - f * dp
        for i in range(n):
            for j in range(n):
                Om[i, j] = 0.5 * h * (A1[i, j] + A2[i, j]) + c * C1[i, j]
        _expm_n(Om, E, C1, S1, S2, n)
        _matmul_n(E, Y, Y2, n)  # Y <- E Y, swapping the two buffers
        Y, Y2 = Y2, Y
    # back to [delta, delta']: Y = D^-1 Y_z D with D = diag(I, I/f)
    out = Y.copy()
    for i in range(N):
        for j in range(N):
            out[i, N + j] /= f
            out[N + i, j] *= f
    return out


@njit(cache=True, inline="always")
def _magnus_many(at_nodes, h, square, N):  # pragma: no cover - compiled
    P = at_nodes.shape[2]
    out = np.empty((P, 2 * N, 2 * N))
    for p in range(P):
        L, _ = _state_matrices(at_nodes[:, 0, p], at_nodes[:, 1, p], at_nodes[:, 2, p], N)
        phi = _magnus(L, h, N)
        out[p] = phi @ phi if square else phi
    return out


@njit(cache=True)
def _magnus_many_2(at_nodes, h, square):  # pragma: no cover - compiled
    return _magnus_many(at_nodes, h, square, 2)


@njit(cache=True)
def _magnus_many_3(at_nodes, h, square):  # pragma: no cover - compiled
    return _magnus_many(at_nodes, h, square, 3)


@njit(cache=True)
def _magnus_many_4(at_nodes, h, square):  # pragma: no cover - compiled
    return _magnus_many(at_nodes, h, square, 4)


@njit(cache=True)
def _magnus_many_any(at_nodes, h, square):  # pragma: no cover - compiled
    return _magnus_many(at_nodes, h, square, at_nodes.shape[3])


_MAGNUS_BY_SIZE = {2: _magnus_many_2, 3: _magnus_many_3, 4: _magnus_many_4}


def magnus_many(at_nodes: np.ndarray, h: float, square: bool) -> np.ndarray:
    """:func:`magnus_monodromy` of every orbit in ``at_nodes`` ``(2 steps, 3, P, N, N)``
    (``dr/dq, dr/dp, dr/da`` at the Gauss nodes), steps of length ``h``: ``(P, 2N, 2N)``.
    ``square``: the nodes span half the period of orbits whose coefficients have period
    ``pi``, and the result is that half-period map squared.

    Two to four degrees of freedom run a copy compiled for their size, whose small loops
    LLVM unrolls (about 1.5x faster); each copy is compiled on the first use of its size
    only, so a run pays for the sizes it uses.
    """
    kernel = _MAGNUS_BY_SIZE.get(at_nodes.shape[3], _magnus_many_any)
    return kernel(at_nodes, float(h), bool(square))
