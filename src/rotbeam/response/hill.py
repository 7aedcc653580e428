r"""Floquet multipliers by Hill's method, from the harmonic-balance Jacobian's blocks.

A perturbation of a periodic orbit obeys :math:`A_a\delta'' + A_p\delta' + A_q\delta = 0`
(the partial derivatives of :func:`._nkernels.terms` along the orbit, phase
:math:`\tau`, period :math:`2\pi`). Floquet's ansatz :math:`\delta = e^{\lambda\tau} p(\tau)`
with :math:`p` periodic, expanded in the harmonics :math:`0..H` and Galerkin-projected,
is the quadratic eigenproblem

.. math:: (J_0 + \lambda J_1 + \lambda^2 J_2)\,\hat p = 0,

with :math:`J_0` the HB Jacobian :math:`R_x` (projection of
:math:`A_a p'' + A_p p' + A_q p`), :math:`J_1` that of :math:`2A_a p' + A_p p` and
:math:`J_2` that of :math:`A_a p`. The projections use the AFT samples of
:mod:`.hbcore`, exact here: the entries are trigonometric polynomials of degree
:math:`3H` sampled at :math:`4H+1` phases.

Each Floquet exponent appears as a family :math:`\lambda + ik` (the same perturbation with
:math:`p` multiplied by :math:`e^{-ik\tau}`); the truncated matrix resolves the family's
members with a low-harmonic :math:`p` accurately and the ones at its edge poorly. The
selection by eigenvector weight (Lazarus & Thomas 2010, *C. R. Mecanique* 338:510-517)
keeps, from the :math:`2N(2H+1)` eigenvalues, the :math:`2N` whose eigenvectors are
closest to the centre of the spectrum: writing :math:`p = \sum_k c_k e^{ik\tau}`, the
centroid :math:`\kappa = \sum_k k|c_k|^2 / \sum_k |c_k|^2` shifts by one per family
member, and the :math:`2N` eigenvalues of smallest :math:`|\kappa|` are kept (one per
family; a real perturbation has :math:`\kappa = 0`). The multipliers are
:math:`\mu = e^{2\pi\lambda}`.

The perturbation basis always holds every harmonic ``0..H`` (sines, cosines, constant),
whatever the orbit's basis, so perturbations that break the orbit's symmetry are seen.
"""

from __future__ import annotations

import functools

import numpy as np

from ..models.equations import PolynomialSystem
from .harmonic import HarmonicBasis, harmonic_basis

__all__ = ["hill_matrices", "hill_multipliers"]


@functools.lru_cache(maxsize=16)
def _full(harmonics: int) -> HarmonicBasis:
    return harmonic_basis(harmonics)


def hill_matrices(
    system: PolynomialSystem, basis: HarmonicBasis, X: np.ndarray, w: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``J0, J1, J2`` of the quadratic Hill problem, each ``(P, N nf, N nf)``.

    ``X`` holds ``P`` orbits in ``basis`` (``(P, N nb)``), ``w`` their frequencies; the
    perturbation basis is the full harmonic set ``0..H`` (``nf = 2H + 1`` terms).
    """
    from ._nkernels import sampled_derivatives_many

    N = system.n_dof
    X = np.ascontiguousarray(np.atleast_2d(X), dtype=float).reshape(-1, N, basis.size)
    w = np.ascontiguousarray(np.atleast_1d(w), dtype=float)
    full = _full(basis.harmonics)
    # same 4H+1 phases for every basis of this H, so the samples serve the full basis
    A3 = sampled_derivatives_many(basis.value, basis.d1, basis.d2, X, w, *system.arrays)
    Aq, Ap, Aa = (A3[:, k] for k in range(3))
    V, D1, D2, Pr = full.value, full.d1, full.d2, full.project
    P, nf = X.shape[0], full.size

    def project(A: np.ndarray, B: np.ndarray) -> np.ndarray:
        # sum_s Pr[b, s] A[s, p, i, m] B[s, c] -> (P, i, b, m, c)
        return np.einsum("bs,spim,sc->pibmc", Pr, A, B, optimize=True).reshape(P, N * nf, N * nf)

    J0 = project(Aq, V) + project(Ap, D1) + project(Aa, D2)
    J1 = project(Ap, V) + 2.0 * project(Aa, D1)
    J2 = project(Aa, V)
    return J0, J1, J2


def hill_multipliers(
    system: PolynomialSystem, basis: HarmonicBasis, X: np.ndarray, w: np.ndarray
) -> np.ndarray:
    """Floquet multipliers ``(P, 2N)`` (complex, by decreasing modulus) by Hill's method.

    Parameters
    ----------
    system : PolynomialSystem
    basis : HarmonicBasis
        Basis of the orbits ``X``.
    X : numpy.ndarray
        ``(P, N nb)`` HB solutions (DOF-major).
    w : numpy.ndarray
        ``(P,)`` their frequencies (over omega_{n,m}).
    """
    N = system.n_dof
    J0, J1, J2 = hill_matrices(system, basis, X, w)
    P, n, _ = J0.shape
    if P == 0:
        return np.empty((0, 2 * N), complex)
    # companion form of the quadratic problem: z = [p, lambda p]
    inv = np.linalg.solve(J2, np.concatenate([J0, J1], axis=2))
    C = np.zeros((P, 2 * n, 2 * n))
    C[:, :n, n:] = np.eye(n)
    C[:, n:, :] = -inv
    lam, vec = np.linalg.eig(C)
    full = _full(basis.harmonics)
    nf = n // N
    # complex-exponential content of p: |c_k|^2 = (a_k^2 + b_k^2)/4 split by the sign of
    # k through Im(a_k conj(b_k)); its centroid over k is kappa (shifted by k per member)
    p = vec[:, :n, :].reshape(P, N, nf, 2 * n)
    i0 = full.index(0, "const")
    ic = np.flatnonzero(full.kinds == 1)
    is_ = np.array([full.index(int(k), "sin") for k in full.orders[ic]])
    a, b = p[:, :, ic, :], p[:, :, is_, :]
    k = full.orders[ic][None, None, :, None]
    plus = np.abs(a + 1j * b) ** 2  # 4 |c_{-k}|^2 ... and
    minus = np.abs(a - 1j * b) ** 2  # 4 |c_{+k}|^2 (c_{+-k} = (a -+ i b)/2)
    power = np.sum(np.abs(p[:, :, i0, :]) ** 2, axis=1) + 0.25 * np.sum(plus + minus, axis=(1, 2))
    kappa = 0.25 * np.sum(k * (minus - plus), axis=(1, 2)) / np.maximum(power, 1e-300)
    pick = np.argsort(np.abs(kappa), axis=1, kind="stable")[:, : 2 * N]
    mu = np.exp(2.0 * np.pi * np.take_along_axis(lam, pick, axis=1))
    order = np.argsort(-np.abs(mu), axis=1, kind="stable")
    return np.take_along_axis(mu, order, axis=1)
