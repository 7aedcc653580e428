r"""Harmonic balance of the N-DOF polynomial oscillator: residual, Newton, Floquet.

Every coordinate is the truncated series of :mod:`.harmonic` in the phase
:math:`\theta = w t^*`; the unknowns are stacked DOF-major,
``x = [x_1 (nb), x_2 (nb), ..., x_N (nb)]``. The residual is balanced by AFT with
``4H+1`` samples, exact for these cubic polynomials (the argument of :mod:`.harmonic`
holds term by term), and the Jacobian is exact: it is assembled from the analytic
partial derivatives of the time-domain residual (:func:`._nkernels.terms`).

Stability: a perturbation obeys :math:`A_a\delta'' + A_p\delta' + A_q\delta = 0` with
the same partial derivatives evaluated along the orbit; its fundamental matrix over one
period is the monodromy matrix, whose eigenvalues are the Floquet multipliers. With
several degrees of freedom it is integrated by the fourth-order Magnus method
(:func:`._nkernels.magnus_monodromy`): the matrix exponential of each step carries the
fast modes' oscillation exactly, so the step count follows the variation of the
coefficients (:func:`magnus_steps`), not the period of the fastest mode as RK4 must
(about 10x fewer steps with N = 3). An orbit whose coefficients have period ``pi``
(half-wave symmetric, :func:`_pi_periodic`) is integrated over half the period and the
map squared (both integrators). Hill's method (:mod:`.hill`) is the independent check in
the tests. One degree of freedom keeps RK4 rescaled to Liouville's determinant (see
:func:`._nkernels.rk4_monodromy`), exact in volume and cheap for a 2x2 system.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..models.equations import PolynomialSystem
from .harmonic import HarmonicBasis

__all__ = [
    "FLOQUET_STEPS_PER_CYCLE",
    "serial_blas",
    "with_serial_blas",
    "floquet_steps",
    "magnus_steps",
    "monodromy",
    "multipliers",
    "residual",
    "split",
]

FLOQUET_STEPS_PER_CYCLE = 40
"""RK4 steps per cycle of the fastest linear mode (at least 400 per period): its
multiplier modulus is then within 1e-5 per cycle, always on the damped side."""

MAGNUS_STEP_PHASE = 1.0
"""Phase (rad) of the fastest linear mode per Magnus step. The error falls as the
fourth power of the step: along the 3-mode forced branch of the benchmark, 1.0 rad
puts the multipliers' moduli within 5e-7 of Hill's method (64 steps everywhere:
1.7e-6, 128: 1.2e-7)."""

MAGNUS_MIN_STEPS = 32
"""Fewest Magnus steps per period: the coefficients hold harmonics up to ``2H``."""


def serial_blas():
    """Context manager: one BLAS thread while HB solves its small dense systems.

    The matrices (a few hundred rows at most) are far below the size where threads pay;
    on a shared or loaded machine OpenBLAS's spinning threads made a 100-point NNM
    backbone 10x slower. The caller's thread settings are restored on exit.
    """
    return _controller().limit(limits=1, user_api="blas")


@functools.lru_cache(maxsize=1)
def _controller():
    """The BLAS libraries loaded in this process (found once: the scan costs ms)."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def with_serial_blas(func):
    """Decorator: run ``func`` under :func:`serial_blas` (signature and docs kept)."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with serial_blas():
            return func(*args, **kwargs)

    return wrapper


def split(basis: HarmonicBasis, n_dof: int, x: np.ndarray) -> np.ndarray:
    """Flat unknowns ``(N nb,)`` -> coefficient array ``(N, nb)``."""
    return np.asarray(x, dtype=float).reshape(n_dof, basis.size)


def residual(
    system: PolynomialSystem,
    basis: HarmonicBasis,
    x: np.ndarray,
    w: float,
    *,
    gamma: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """HB residual and exact Jacobian ``[R_x R_w R_gamma]`` of ``system`` at ``(x, w)``.

    Parameters
    ----------
    system : PolynomialSystem
    basis : HarmonicBasis
        Retained harmonics (forcing needs the ``sin`` term).
    x : numpy.ndarray
        ``(N nb,)`` Fourier coefficients, DOF-major.
    w : float
        Frequency over omega_{n,m}.
    gamma : float
        Artificial damping ``gamma M0 q_dot`` (free continuation only; 0 on a solution).
    """
    from ._nkernels import hb_system

    i_sin = basis.index(1, "sin")
    return hb_system(
        basis.value,
        basis.d1,
        basis.d2,
        basis.project,
        np.ascontiguousarray(split(basis, system.n_dof, x)),
        float(w),
        float(gamma),
        *system.arrays,
        np.ascontiguousarray(system.force, dtype=float),
        -1 if i_sin is None else int(i_sin),
    )


def _fastest(system: PolynomialSystem, w: float | np.ndarray) -> np.ndarray:
    """Fastest linear frequency of ``system`` per orbit frequency ``w`` (cycles per period)."""
    lam = system.linear_eigenvalues()
    top = math.sqrt(max(float(np.max(np.abs(lam))), 1e-30))
    return top / np.maximum(np.abs(np.asarray(w, dtype=float)), 1e-12)


def floquet_steps(system: PolynomialSystem, w: float) -> int:
    """RK4 steps per period: :data:`FLOQUET_STEPS_PER_CYCLE` per cycle of the fastest mode.

    ``w`` is the lowest orbit frequency the steps must serve (rounded up to 64s).
    """
    steps = max(400, math.ceil(FLOQUET_STEPS_PER_CYCLE * float(_fastest(system, w))))
    return int(64 * math.ceil(steps / 64))  # a few distinct values: cached node matrices


def magnus_steps(system: PolynomialSystem, w: float | np.ndarray, harmonics: int = 0):
    """Magnus steps per period: :data:`MAGNUS_STEP_PHASE` of the fastest mode per step.

    At least :data:`MAGNUS_MIN_STEPS` and ``8 H`` (four steps per period of the
    coefficients' highest harmonic ``2H``); rounded up to 16s (few distinct values).
    ``w`` may be an array of orbit frequencies (then an integer array is returned).
    """
    cycles = 2.0 * np.pi * _fastest(system, w)
    floor = max(MAGNUS_MIN_STEPS, 8 * int(harmonics))
    steps = np.ceil(np.maximum(floor, np.ceil(cycles)) / MAGNUS_STEP_PHASE)
    steps = (16 * np.ceil(steps / 16)).astype(int)
    return int(steps) if steps.ndim == 0 else steps


@functools.lru_cache(maxsize=32)
def _gauss_interpolation(harmonics: int, steps: int) -> np.ndarray:
    """Samples at the ``4H+1`` AFT phases -> values at the two Gauss nodes of each step."""
    h = 2.0 * np.pi / steps
    g = np.array([0.5 - math.sqrt(3.0) / 6.0, 0.5 + math.sqrt(3.0) / 6.0])
    return _interpolation_at(harmonics, (h * (np.arange(steps)[:, None] + g)).ravel())


def _interpolation_at(harmonics: int, nodes: np.ndarray) -> np.ndarray:
    n_s = 4 * harmonics + 1
    theta = 2.0 * np.pi * np.arange(n_s) / n_s
    k = np.arange(1, 2 * harmonics + 1)
    c = np.cos(np.outer(nodes, k)) @ np.cos(np.outer(k, theta))
    c += np.sin(np.outer(nodes, k)) @ np.sin(np.outer(k, theta))
    return (1.0 + 2.0 * c) / n_s


@functools.lru_cache(maxsize=32)
def _interpolation(harmonics: int, steps: int) -> np.ndarray:
    """Samples at the ``4H+1`` AFT phases -> values at the RK4 nodes ``k pi / steps``.

    The partial derivatives are quadratic in ``q`` and so contain harmonics up to ``2H``,
    which ``4H+1`` equispaced samples determine exactly (trigonometric interpolation).
    """
    # Dirichlet kernel: (1 + 2 sum_k cos k(theta - theta_s)) / n_s, cos of a difference
    return _interpolation_at(harmonics, np.pi / steps * np.arange(2 * steps + 1))


def monodromy(
    system: PolynomialSystem,
    basis: HarmonicBasis,
    x: np.ndarray,
    w: float,
    *,
    steps: int | None = None,
) -> np.ndarray:
    """Monodromy matrix ``(2N, 2N)`` of the HB orbit ``(x, w)`` (state ``[delta, delta']``).

    The variational equation's coefficients are evaluated at the AFT samples (exactly
    as in the Jacobian) and interpolated exactly to the integrator's nodes.
    """
    return monodromies(system, basis, np.atleast_2d(x), np.atleast_1d(w), steps=steps)[0]


def monodromies(
    system: PolynomialSystem,
    basis: HarmonicBasis,
    X: np.ndarray,
    w: np.ndarray,
    *,
    steps: int | None = None,
    min_steps: int = 0,
) -> np.ndarray:
    """Monodromy matrices ``(P, 2N, 2N)`` of many orbits, batched by step count.

    N > 1: Magnus steps, ``steps=None``: :func:`magnus_steps` of each orbit's
    frequency. N = 1: RK4 steps, ``steps=None``: :func:`floquet_steps`, at least
    ``min_steps``. Step counts are rounded, so a branch needs only a few batches.
    """
    from ._nkernels import magnus_many, monodromy_many, sampled_derivatives_many

    N = system.n_dof
    X = np.ascontiguousarray(np.atleast_2d(X), dtype=float).reshape(-1, N, basis.size)
    w = np.ascontiguousarray(np.atleast_1d(w), dtype=float)
    P = X.shape[0]
    magnus = N > 1
    if steps is not None:
        n_steps = np.full(P, int(steps))
    elif magnus:
        n_steps = np.atleast_1d(magnus_steps(system, w, basis.harmonics))
    else:
        n_steps = np.array([max(min_steps, floquet_steps(system, f)) for f in w])
    # (S, 3, P, N, N): the partial derivatives at the AFT samples
    A3 = sampled_derivatives_many(basis.value, basis.d1, basis.d2, X, w, *system.arrays)
    S = A3.shape[0]
    half = _pi_periodic(A3, basis.harmonics) & (n_steps % 2 == 0)
    out = np.empty((P, 2 * N, 2 * N))
    for n in np.unique(n_steps):
        for sym in (False, True):
            sel = np.flatnonzero((n_steps == n) & (half == sym))
            if not sel.size:
                continue
            E = (_gauss_interpolation if magnus else _interpolation)(basis.harmonics, int(n))
            if sym:  # the nodes of the first half period: n/2 steps
                E = E[: int(n)] if magnus else E[: int(n) + 1]
            # exact trigonometric interpolation to the integrator's nodes, all kinds at
            # once: (nodes, 3, |sel|, N, N), read in place by the kernels
            part = A3 if sel.size == P else A3[:, :, sel]
            at_nodes = (E @ part.reshape(S, -1)).reshape(E.shape[0], 3, sel.size, N, N)
            many = magnus_many if magnus else monodromy_many
            out[sel] = many(at_nodes, 2.0 * np.pi / int(n), sym)
    return out


PI_PERIODIC_TOLERANCE = 1e-12
"""Odd-harmonic content of the variational coefficients, relative to their size, below
which an orbit counts as half-wave symmetric (its monodromy is the half-period map
squared)."""


def _pi_periodic(A3: np.ndarray, harmonics: int) -> np.ndarray:
    """Which orbits have variational coefficients of period ``pi``: ``(P,)`` bool.

    An orbit with only odd harmonics (``q(theta + pi) = -q(theta)``, e.g. a cubic
    oscillator forced by ``sin``) makes every term even in the state, such as ``K3 q q``
    and ``T p p``, ``pi``-periodic; a quadratic term (``G``) does not. Tested
    numerically, not assumed: the coefficients are trigonometric polynomials of degree
    ``2H``, which the ``4H+1`` samples determine, so their odd harmonics are computed
    exactly. Then ``Phi(2 pi) = Phi(pi)^2`` and the Magnus steps are halved.
    """
    S, _, P = A3.shape[:3]
    theta = 2.0 * np.pi * np.arange(S) / S
    k = np.arange(1, 2 * harmonics + 1, 2)
    F = np.vstack([np.cos(np.outer(k, theta)), np.sin(np.outer(k, theta))]) * (2.0 / S)
    per_point = np.moveaxis(A3, 2, 1).reshape(S, P, -1)  # (S, P, 3 N N)
    odd = np.abs(np.tensordot(F, per_point, axes=(1, 0))).max(axis=(0, 2))
    size = np.abs(per_point).max(axis=(0, 2))
    return odd <= PI_PERIODIC_TOLERANCE * np.maximum(size, 1e-300)


def multipliers(
    system: PolynomialSystem,
    basis: HarmonicBasis,
    X: np.ndarray,
    w: np.ndarray,
    *,
    steps: int | None = None,
    min_steps: int = 0,
) -> np.ndarray:
    """Floquet multipliers ``(P, 2N)`` (complex, by decreasing modulus) of many orbits."""
    phi = monodromies(system, basis, X, w, steps=steps, min_steps=min_steps)
    mu = np.linalg.eigvals(phi)
    order = np.argsort(-np.abs(mu), axis=1, kind="stable")
    return np.take_along_axis(mu, order, axis=1)


def newton(
    fun,
    y: np.ndarray,
    *,
    tolerance: float,
    max_iterations: int,
) -> tuple[np.ndarray, np.ndarray, float, int, bool]:
    """Newton on a square system ``fun(y) -> (F, dF/dy)``; stops on residual and update
    (:func:`._nkernels.newton_converged`, the rule of every corrector).

    Returns ``(y, jacobian at y, residual max-norm, iterations, converged)``.
    """
    from ._nkernels import newton_converged

    y = np.array(y, dtype=float)
    F, J = fun(y)
    res = float(np.max(np.abs(F)))
    floor = max(tolerance, 1e-9)
    previous = 0.0
    for it in range(1, max_iterations + 1):
        try:
            dy = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return y, J, res, it, False
        y = y + dy
        F, J = fun(y)
        res = float(np.max(np.abs(F)))
        step = float(np.max(np.abs(dy)))
        if not (math.isfinite(res) and math.isfinite(step)):
            return y, J, res, it, False
        if newton_converged(res, tolerance, step, previous, floor):
            return y, J, res, it, True
        previous = step
    return y, J, res, max_iterations, False
