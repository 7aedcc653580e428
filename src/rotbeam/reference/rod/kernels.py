r"""Numba kernels of the exact rod: strains, element forces and tangents, banded algebra.

Per node the coordinates are the displacement ``u`` of the axis (3, m), its slope ``u'``
(3, -), the torsion angle ``phi`` (rad) and its rate ``phi'`` (rad/m), all in the blade
frame ``(E1, Ev, Ew)`` (blade axis, in the plane of rotation, out of it). An element
interpolates each of the four fields with cubic Hermite functions, so at a point the
*local variables* are ``x = (u', u'', phi, phi')`` (8 numbers) and the strains

.. math::
    \varepsilon = |g| - 1,\qquad
    \gamma = \phi' + \frac{(g \times h)\cdot E_1}{n (n + g_1)},\qquad
    \kappa_a = \frac{1}{n}\Big(h\cdot a - \frac{(g\cdot a)(n h_1 + g\cdot h)}{n(n+g_1)}\Big),

with ``g = E1 + u'`` (the axis tangent, ``n = |g|``), ``h = u''``, and
``a = a_f = (0, sin th, cos th)`` (flapwise) or ``a_e = (0, cos th, -sin th)``
(edgewise), ``th = theta_0(s) + phi``. These are exact: ``kappa_a = t'.d_a`` is the
curvature of the axis along the material director ``d_a = R(t) a``, ``R(t)`` the
smallest rotation taking ``E1`` to the tangent ``t = g/n``, and ``gamma`` is the twist
of the material frame ``d_2' . d_3`` minus the reference pretwist. Gradients are
analytic (:func:`strain_jacobian`); the second derivatives a Newton tangent needs are
the complex-step derivatives of that gradient (exact to round-off, no step-size error).

Axial and torsional strains are *assumed strains*: projected per element on Legendre
polynomials of low degree (:data:`rotbeam.reference.rod.model.PROJECTION_DEGREE`), so a
nearly inextensible, torsionally stiff rod does not lock (the pointwise ``|g| - 1`` of
cubic Hermite positions cannot vanish when the rod bends). Bending strains are taken
pointwise.
"""

from __future__ import annotations

import numpy as np
from numba import njit

NDOF = 8
"""Coordinates per node: ``u`` (3), ``u'`` (3), ``phi``, ``phi'``."""
NLOC = 8
"""Local variables at a point: ``u'`` (3), ``u''`` (3), ``phi``, ``phi'``."""
NSTRAIN = 4
"""Strains: axial, torsion, flapwise curvature, edgewise curvature."""
HALF_BAND = 2 * NDOF - 1
"""Half bandwidth of every assembled matrix (an element couples two adjacent nodes)."""
COMPLEX_STEP = 1e-30
"""Step of the complex-step derivative (its error is ``O(step^2)``: none at 1e-30)."""


@njit(cache=True)
def hermite(xi, le):  # pragma: no cover - compiled
    """Cubic Hermite functions on an element of length ``le`` at ``xi`` in [0, 1]:
    values, d/ds and d2/ds2 for dofs ``(f_a, f'_a, f_b, f'_b)``."""
    x2 = xi * xi
    x3 = x2 * xi
    n = np.empty(4)
    d = np.empty(4)
    dd = np.empty(4)
    n[0] = 1.0 - 3.0 * x2 + 2.0 * x3
    n[1] = le * (xi - 2.0 * x2 + x3)
    n[2] = 3.0 * x2 - 2.0 * x3
    n[3] = le * (x3 - x2)
    d[0] = (-6.0 * xi + 6.0 * x2) / le
    d[1] = 1.0 - 4.0 * xi + 3.0 * x2
    d[2] = (6.0 * xi - 6.0 * x2) / le
    d[3] = 3.0 * x2 - 2.0 * xi
    dd[0] = (-6.0 + 12.0 * xi) / (le * le)
    dd[1] = (-4.0 + 6.0 * xi) / le
    dd[2] = (6.0 - 12.0 * xi) / (le * le)
    dd[3] = (6.0 * xi - 2.0) / le
    return n, d, dd


@njit(cache=True)
def dof_index(component, i):  # pragma: no cover - compiled
    """Element dof of Hermite function ``i`` (0..3) of field ``component`` (0..2: ``u_k``,
    3: ``phi``)."""
    node = i // 2
    slope = i % 2
    if component < 3:
        return NDOF * node + 3 * slope + component
    return NDOF * node + 6 + slope


@njit(cache=True)
def local_variables(q, n, d, dd, x):  # pragma: no cover - compiled
    """``x = (u', u'', phi, phi')`` at a point from element dofs ``q`` (16)."""
    for k in range(NLOC):
        x[k] = 0.0
    for i in range(4):
        for k in range(3):
            qi = q[dof_index(k, i)]
            x[k] += d[i] * qi
            x[3 + k] += dd[i] * qi
        qp = q[dof_index(3, i)]
        x[6] += n[i] * qp
        x[7] += d[i] * qp


@njit(cache=True)
def strains(x, theta0, e):  # pragma: no cover - compiled
    """The four strains (module docstring) at local variables ``x``; real or complex."""
    a0 = x[0]
    g1 = 1.0 + a0
    g2 = x[1]
    g3 = x[2]
    h1 = x[3]
    h2 = x[4]
    h3 = x[5]
    th = theta0 + x[6]
    c = np.cos(th)
    s = np.sin(th)
    stretch = 2.0 * a0 + a0 * a0 + g2 * g2 + g3 * g3  # |g|^2 - 1 without cancellation
    n = np.sqrt(1.0 + stretch)
    dd = n * (n + g1)
    p = n * h1 + g1 * h1 + g2 * h2 + g3 * h3
    qf = g2 * s + g3 * c
    pf = h2 * s + h3 * c
    qe = g2 * c - g3 * s
    pe = h2 * c - h3 * s
    e[0] = stretch / (n + 1.0)
    e[1] = x[7] + (g2 * h3 - g3 * h2) / dd
    e[2] = (pf - qf * p / dd) / n
    e[3] = (pe - qe * p / dd) / n


@njit(cache=True)
def strain_jacobian(x, theta0, e, jac):  # pragma: no cover - compiled
    """Strains ``e`` (4) and their exact derivatives ``jac`` (4 x 8) at ``x``."""
    a0 = x[0]
    g = np.empty(3, dtype=x.dtype)
    h = np.empty(3, dtype=x.dtype)
    g[0] = 1.0 + a0
    g[1] = x[1]
    g[2] = x[2]
    h[0] = x[3]
    h[1] = x[4]
    h[2] = x[5]
    th = theta0 + x[6]
    c = np.cos(th)
    s = np.sin(th)
    stretch = 2.0 * a0 + a0 * a0 + g[1] * g[1] + g[2] * g[2]
    n = np.sqrt(1.0 + stretch)
    dd = n * (n + g[0])
    gh = g[0] * h[0] + g[1] * h[1] + g[2] * h[2]
    p = n * h[0] + gh
    for i in range(NSTRAIN):
        for k in range(NLOC):
            jac[i, k] = 0.0
    e[0] = stretch / (n + 1.0)
    t = np.empty(3, dtype=x.dtype)
    for k in range(3):
        t[k] = g[k] / n
        jac[0, k] = t[k]
    # d(dd)/dg = t (2 n + g1) + n E1 ; dp/dg = h1 t + h ; dp/dh = n E1 + g
    d_dd = np.empty(3, dtype=x.dtype)
    d_p = np.empty(3, dtype=x.dtype)
    for k in range(3):
        d_dd[k] = t[k] * (2.0 * n + g[0])
        d_p[k] = h[0] * t[k] + h[k]
    d_dd[0] += n
    cross = g[1] * h[2] - g[2] * h[1]
    e[1] = x[7] + cross / dd
    # torsion: d(cross)/dg = (0, h3, -h2), d(cross)/dh = (0, -g3, g2)
    jac[1, 1] = h[2] / dd
    jac[1, 2] = -h[1] / dd
    for k in range(3):
        jac[1, k] -= cross * d_dd[k] / (dd * dd)
    jac[1, 4] = -g[2] / dd
    jac[1, 5] = g[1] / dd
    jac[1, 7] = 1.0
    # bending along a_f = (0, s, c) and a_e = (0, c, -s)
    for row in range(2):
        if row == 0:
            a1, a2 = s, c
        else:
            a1, a2 = c, -s
        av = np.empty(3, dtype=x.dtype)
        av[0] = 0.0
        av[1] = a1
        av[2] = a2
        qa = g[1] * a1 + g[2] * a2
        pa = h[1] * a1 + h[2] * a2
        kappa = (pa - qa * p / dd) / n
        e[2 + row] = kappa
        for k in range(3):
            ak = av[k]
            jac[2 + row, k] = (
                -ak * p / dd - qa * d_p[k] / dd + qa * p * d_dd[k] / (dd * dd)
            ) / n - kappa * t[k] / n
            e1k = 1.0 if k == 0 else 0.0
            jac[2 + row, 3 + k] = (ak - qa * (n * e1k + g[k]) / dd) / n
    # d/dth: a_f' = a_e, a_e' = -a_f
    jac[2, 6] = e[3]
    jac[3, 6] = -e[2]


@njit(cache=True)
def weighted_hessian(x, theta0, sigma, hess):  # pragma: no cover - compiled
    """``d^2 (sigma . e) / dx^2`` (8 x 8) at ``x``: complex-step derivative of the exact
    gradient ``sigma . jac`` (module docstring)."""
    xc = np.empty(NLOC, dtype=np.complex128)
    ec = np.empty(NSTRAIN, dtype=np.complex128)
    jc = np.empty((NSTRAIN, NLOC), dtype=np.complex128)
    for j in range(NLOC):
        for k in range(NLOC):
            xc[k] = x[k]
        xc[j] = x[j] + 1j * COMPLEX_STEP
        strain_jacobian(xc, theta0, ec, jc)
        for k in range(NLOC):
            acc = 0.0
            for i in range(NSTRAIN):
                acc += sigma[i] * jc[i, k].imag
            hess[k, j] = acc / COMPLEX_STEP
    for j in range(NLOC):  # symmetrise (equal to round-off)
        for k in range(j):
            m = 0.5 * (hess[k, j] + hess[j, k])
            hess[k, j] = m
            hess[j, k] = m


@njit(cache=True)
def element_internal(
    q, le, xi, w, theta0, stiff, proj, with_tangent, f, kmat
):  # pragma: no cover - compiled
    """Internal force ``f`` (16) and, if asked, tangent ``kmat`` (16 x 16) of one element.

    ``with_tangent``: 0 none; 1 the material part and the axial strain's geometric part
    (the centrifugal tension's stiffness; cheap, enough for Newton to converge fast);
    2 exact (complex-step Hessian of every strain).

    ``xi, w`` are the Gauss points on [0, 1] and their weights (sum 1); ``theta0`` the
    reference angle of the principal axes at each point (rad); ``stiff`` the section
    stiffness ``(point, 4, 4)`` in strains (axial, torsion, flap, edge); ``proj`` the
    projection of a point field on the assumed strains' polynomials
    (``e_bar = proj @ e``). Returns the element's strain energy (J).
    """
    ng = xi.size
    x = np.empty((ng, NLOC))
    e = np.empty((ng, NSTRAIN))
    jac = np.empty((ng, NSTRAIN, NLOC))
    fn = np.empty((ng, 4))
    fd = np.empty((ng, 4))
    fdd = np.empty((ng, 4))
    for g in range(ng):
        n, d, dd = hermite(xi[g], le)
        fn[g, :] = n
        fd[g, :] = d
        fdd[g, :] = dd
        local_variables(q, n, d, dd, x[g])
        strain_jacobian(x[g], theta0[g], e[g], jac[g])
    # assumed strains: axial and torsion projected, bending pointwise
    eb = e.copy()
    for g in range(ng):
        eb[g, 0] = 0.0
        eb[g, 1] = 0.0
        for k in range(ng):
            eb[g, 0] += proj[g, k] * e[k, 0]
            eb[g, 1] += proj[g, k] * e[k, 1]
    sig = np.empty((ng, NSTRAIN))
    energy = 0.0
    for g in range(ng):
        wg = w[g] * le
        for i in range(NSTRAIN):
            acc = 0.0
            for j in range(NSTRAIN):
                acc += stiff[g, i, j] * eb[g, j]
            sig[g, i] = wg * acc
            energy += 0.5 * sig[g, i] * eb[g, i]
    # stresses conjugate to the pointwise strains
    shat = sig.copy()
    for k in range(ng):
        shat[k, 0] = 0.0
        shat[k, 1] = 0.0
        for g in range(ng):
            shat[k, 0] += sig[g, 0] * proj[g, k]
            shat[k, 1] += sig[g, 1] * proj[g, k]
    # strain rows over the element dofs: dE[g, i, :] = jac[g, i, :] @ B_g
    de = np.zeros((ng, NSTRAIN, 16))
    for g in range(ng):
        for i in range(NSTRAIN):
            for m in range(4):
                for k in range(3):
                    de[g, i, dof_index(k, m)] += (
                        jac[g, i, k] * fd[g, m] + jac[g, i, 3 + k] * fdd[g, m]
                    )
                de[g, i, dof_index(3, m)] += jac[g, i, 6] * fn[g, m] + jac[g, i, 7] * fd[g, m]
    for a in range(16):
        acc = 0.0
        for g in range(ng):
            for i in range(NSTRAIN):
                acc += shat[g, i] * de[g, i, a]
        f[a] = acc
    if not with_tangent:
        return energy
    for a in range(16):
        for b in range(16):
            kmat[a, b] = 0.0
    # material part: projected strain rows, stiffness, rows
    deb = de.copy()
    for g in range(ng):
        for a in range(16):
            deb[g, 0, a] = 0.0
            deb[g, 1, a] = 0.0
            for k in range(ng):
                deb[g, 0, a] += proj[g, k] * de[k, 0, a]
                deb[g, 1, a] += proj[g, k] * de[k, 1, a]
    tmp = np.empty((NSTRAIN, 16))
    for g in range(ng):
        wg = w[g] * le
        for i in range(NSTRAIN):
            for b in range(16):
                acc = 0.0
                for j in range(NSTRAIN):
                    acc += stiff[g, i, j] * deb[g, j, b]
                tmp[i, b] = wg * acc
        for a in range(16):
            for b in range(16):
                acc = 0.0
                for i in range(NSTRAIN):
                    acc += deb[g, i, a] * tmp[i, b]
                kmat[a, b] += acc
    # geometric part: B_g^T H_g B_g with H the Hessian of shat . e; B_g maps each field's
    # four Hermite dofs on two local variables (u_k: u_k', u_k''; phi: phi, phi')
    hess = np.zeros((NLOC, NLOC))
    coef = np.empty((4, 4, 2))  # (field, hermite, which variable)
    for g in range(ng):
        if with_tangent == 2:
            weighted_hessian(x[g], theta0[g], shat[g], hess)
        else:  # the axial strain's exact Hessian only: shat_0 (I - t t^T) / n
            g1 = 1.0 + x[g, 0]
            nn = np.sqrt(g1 * g1 + x[g, 1] * x[g, 1] + x[g, 2] * x[g, 2])
            tv = np.array([g1 / nn, x[g, 1] / nn, x[g, 2] / nn])
            for r in range(NLOC):
                for c in range(NLOC):
                    hess[r, c] = 0.0
            for r in range(3):
                for c in range(3):
                    hess[r, c] = shat[g, 0] * ((r == c) - tv[r] * tv[c]) / nn
        for m in range(4):
            for k in range(3):
                coef[k, m, 0] = fd[g, m]
                coef[k, m, 1] = fdd[g, m]
            coef[3, m, 0] = fn[g, m]
            coef[3, m, 1] = fd[g, m]
        for p in range(4):
            vp0 = p if p < 3 else 6
            vp1 = 3 + p if p < 3 else 7
            for pp in range(4):
                vq0 = pp if pp < 3 else 6
                vq1 = 3 + pp if pp < 3 else 7
                h00 = hess[vp0, vq0]
                h01 = hess[vp0, vq1]
                h10 = hess[vp1, vq0]
                h11 = hess[vp1, vq1]
                if h00 == 0.0 and h01 == 0.0 and h10 == 0.0 and h11 == 0.0:
                    continue
                for m in range(4):
                    c0 = coef[p, m, 0]
                    c1 = coef[p, m, 1]
                    r0 = c0 * h00 + c1 * h10
                    r1 = c0 * h01 + c1 * h11
                    a = dof_index(p, m)
                    for mm in range(4):
                        kmat[a, dof_index(pp, mm)] += r0 * coef[pp, mm, 0] + r1 * coef[pp, mm, 1]
    return energy


@njit(cache=True)
def assemble_internal(
    u, lengths, xi, w, theta0, stiff, proj, with_tangent, force, band
):  # pragma: no cover - compiled
    """Internal forces (``force``, all dofs) and, if asked, the tangent added into the
    banded ``band`` (row-major: ``band[i, j - i + HALF_BAND]``). Returns the strain
    energy (J). ``theta0`` and ``stiff`` are per element and point."""
    ne = lengths.size
    for i in range(force.size):
        force[i] = 0.0
    qe = np.empty(16)
    fe = np.empty(16)
    ke = np.empty((16, 16))
    energy = 0.0
    for el in range(ne):
        base = NDOF * el
        for a in range(16):
            qe[a] = u[base + a]
        energy += element_internal(
            qe, lengths[el], xi, w, theta0[el], stiff[el], proj, with_tangent, fe, ke
        )
        for a in range(16):
            force[base + a] += fe[a]
        if with_tangent:
            for a in range(16):
                for b in range(16):
                    band[base + a, b - a + HALF_BAND] += ke[a, b]
    return energy


@njit(cache=True)
def band_matvec(band, x, out):  # pragma: no cover - compiled
    """``out = A x`` for banded ``A``."""
    n = x.size
    hb = (band.shape[1] - 1) // 2
    for i in range(n):
        acc = 0.0
        lo = max(0, i - hb)
        hi = min(n - 1, i + hb)
        for j in range(lo, hi + 1):
            acc += band[i, j - i + hb] * x[j]
        out[i] = acc


@njit(cache=True)
def band_lu(band):  # pragma: no cover - compiled
    """In-place LU factorisation of a banded matrix without pivoting (the matrices here
    are mass- or stiffness-dominated and nonsingular). Returns False on a zero pivot."""
    n = band.shape[0]
    hb = (band.shape[1] - 1) // 2
    for k in range(n):
        piv = band[k, hb]
        if piv == 0.0 or not np.isfinite(piv):
            return False
        hi = min(n - 1, k + hb)
        for i in range(k + 1, hi + 1):
            lik = band[i, k - i + hb] / piv
            band[i, k - i + hb] = lik
            if lik != 0.0:
                for j in range(k + 1, hi + 1):
                    band[i, j - i + hb] -= lik * band[k, j - k + hb]
    return True


@njit(cache=True)
def band_solve(lu, b):  # pragma: no cover - compiled
    """Solve ``A x = b`` in place with the factors of :func:`band_lu`."""
    n = b.size
    hb = (lu.shape[1] - 1) // 2
    for i in range(n):
        acc = b[i]
        for j in range(max(0, i - hb), i):
            acc -= lu[i, j - i + hb] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, min(n - 1, i + hb) + 1):
            acc -= lu[i, j - i + hb] * b[j]
        b[i] = acc / lu[i, hb]
