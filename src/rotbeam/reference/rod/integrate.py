r"""Time integration of the exact rod: generalized-alpha at a fixed step, and its dispersion.

The equations ``M a + G v + f(u) - C u = F`` (:mod:`.model`) are integrated by the
generalized-alpha method of Chung and Hulbert (J. Appl. Mech. 60, 1993, 371-375) with
spectral radius ``rho_infinity``:

.. math::
    M a_{n+1-\alpha_m} + G v_{n+1-\alpha_f} + f(u_{n+1-\alpha_f}) - C u_{n+1-\alpha_f} = F,

``alpha_m = (2 rho - 1)/(rho + 1)``, ``alpha_f = rho/(rho + 1)``, Newmark's
``gamma = 1/2 - alpha_m + alpha_f``, ``beta = (1 - alpha_m + alpha_f)^2 / 4``; second
order, and for ``rho < 1`` it damps the stiff axial and torsional modes while the bending
modes keep their amplitude to ``O((omega dt)^3)`` per step. Newton on ``a_{n+1}`` builds
the iteration matrix at every iterate (the axial-bending coupling of a nearly
inextensible rod changes with the slopes, so a matrix kept from the last step converges
only linearly); its tangent is the material part plus the axial strain's geometric part
(:func:`~.kernels.element_internal`), which converges quadratically here.

**Dispersion.** The scheme's period error is known exactly for a linear oscillator
(:func:`discrete_frequency`, from the amplification matrix). The free vibration's
measured frequency is mapped back through it (:func:`continuous_frequency`), which
removes the ``O((omega dt)^2)`` error of the dominant line exactly; what remains is the
step's effect on the nonlinear terms (``O((omega dt)^2)`` times the amplitude shift),
which the reference measures with a second step size.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kernels import HALF_BAND, assemble_internal, band_lu, band_matvec, band_solve

__all__ = [
    "alpha_parameters",
    "discrete_frequency",
    "continuous_frequency",
    "integrate",
    "MAX_NEWTON",
]

MAX_NEWTON = 40
"""Newton iterations allowed per step before the step is declared failed."""


def alpha_parameters(rho: float) -> tuple[float, float, float, float]:
    """``(alpha_m, alpha_f, gamma, beta)`` of the generalized-alpha method.

    Parameters
    ----------
    rho : float
        Spectral radius at infinite step ``rho_infinity`` in [0, 1].

    Returns
    -------
    tuple of float
        The method's parameters (module docstring).
    """
    am = (2.0 * rho - 1.0) / (rho + 1.0)
    af = rho / (rho + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    return am, af, gamma, beta


def _amplification(omega_dt: float, rho: float) -> np.ndarray:
    am, af, gamma, beta = alpha_parameters(rho)
    w2 = omega_dt * omega_dt  # unit step: state (u, v dt, a dt^2)
    # (1-am) a1 + am a0 + w2 [(1-af) u1 + af u0] = 0 with the Newmark updates
    lhs = (1.0 - am) + w2 * (1.0 - af) * beta
    amp = np.zeros((3, 3))
    # a1 = -(am a0 + w2 [(1-af)(u0 + v0 + (1/2 - beta) a0) + af u0]) / lhs
    a_u = -(w2 * (1.0 - af) + w2 * af) / lhs
    a_v = -(w2 * (1.0 - af)) / lhs
    a_a = -(am + w2 * (1.0 - af) * (0.5 - beta)) / lhs
    amp[2] = [a_u, a_v, a_a]
    amp[0] = [1.0 + beta * a_u, 1.0 + beta * a_v, 0.5 - beta + beta * a_a]
    amp[1] = [gamma * a_u, 1.0 + gamma * a_v, 1.0 - gamma + gamma * a_a]
    return amp


def discrete_frequency(omega: float, dt: float, rho: float) -> float:
    """Frequency (rad/s) at which the scheme makes an oscillator of ``omega`` vibrate.

    Parameters
    ----------
    omega : float
        True angular frequency (rad/s), > 0.
    dt : float
        Time step (s).
    rho : float
        Spectral radius at infinity.

    Returns
    -------
    float
        ``arg(lambda) / dt`` of the principal root ``lambda`` of the amplification
        matrix (rad/s); below ``omega`` (the scheme lengthens the period).
    """
    lam = np.linalg.eigvals(_amplification(omega * dt, rho))
    phase = np.abs(np.angle(lam))
    return float(np.max(phase[np.abs(lam.imag) > 0])) / dt if np.any(lam.imag) else math.pi / dt


def continuous_frequency(measured: float, dt: float, rho: float) -> float:
    """Invert :func:`discrete_frequency`: the true frequency behind a measured one.

    Parameters
    ----------
    measured : float
        Frequency of the integrated record (rad/s), below ``pi / dt``.
    dt : float
        Time step (s).
    rho : float
        Spectral radius at infinity.

    Returns
    -------
    float
        ``omega`` with ``discrete_frequency(omega) = measured`` (rad/s), by secant
        iterations (at most 50; they converge in about five).
    """
    w = measured
    f0 = discrete_frequency(w, dt, rho) - measured
    w1 = measured * (1.0 + 1e-3)
    for _ in range(50):
        f1 = discrete_frequency(w1, dt, rho) - measured
        if f1 == f0:
            break
        w, w1, f0 = w1, w1 - f1 * (w1 - w) / (f1 - f0), f1
        if abs(w1 - w) <= 1e-15 * abs(w1):
            break
    return float(w1)


@njit(cache=True)
def _iteration(
    lu,
    uf,
    vf,
    acc_m,
    force,
    tmp,
    res,
    mass,
    gyro,
    cent,
    load,
    fixed,
    lengths,
    xi,
    w,
    theta0,
    stiff,
    proj,
    c_mass,
    c_gyro,
):  # pragma: no cover - compiled
    """Residual ``res`` (negated) at the alpha level and the factorised iteration matrix
    ``K_T + c_mass M + c_gyro G`` at ``uf``, from one assembly. False on a zero pivot."""
    n, width = lu.shape
    for i in range(n):
        for j in range(width):
            lu[i, j] = 0.0
    assemble_internal(uf, lengths, xi, w, theta0, stiff, proj, 1, force, lu)
    band_matvec(mass, acc_m, res)
    band_matvec(gyro, vf, tmp)
    for i in range(n):
        res[i] += tmp[i]
    band_matvec(cent, uf, tmp)
    for i in range(n):
        res[i] = -(res[i] + force[i] - tmp[i] - load[i])
    for i in range(n):
        for j in range(width):
            lu[i, j] += -cent[i, j] + c_mass * mass[i, j] + c_gyro * gyro[i, j]
    for i in range(n):
        if fixed[i]:
            res[i] = 0.0
            for j in range(width):
                lu[i, j] = 0.0
            for j in range(max(0, i - HALF_BAND), min(n, i + HALF_BAND + 1)):
                lu[j, i - j + HALF_BAND] = 0.0
            lu[i, HALF_BAND] = 1.0
    return band_lu(lu)


@njit(cache=True)
def _record(u, dofs, weights, record, row):  # pragma: no cover - compiled
    """``record[row, j] = sum_k weights[j, k] u[dofs[k]]``."""
    for j in range(weights.shape[0]):
        acc = 0.0
        for k in range(dofs.size):
            acc += weights[j, k] * u[dofs[k]]
        record[row, j] = acc


@njit(cache=True)
def _step_loop(
    u,
    v,
    a,
    mass,
    gyro,
    cent,
    load,
    fixed,
    lengths,
    xi,
    w,
    theta0,
    stiff,
    proj,
    dt,
    steps,
    am,
    af,
    gamma,
    beta,
    tol,
    out_dofs,
    out_weights,
    record,
    counters,
):  # pragma: no cover - compiled
    """Full Newton on ``a_{n+1}`` at every step; a step stops when the error estimate of
    quadratic convergence, ``d_k^3 / d_{k-1}^2`` (``d_k`` the k-th increment of the
    coordinates), or the increment itself is below ``tol``. Returns 0, the failed step,
    or -1 (zero pivot)."""
    n = u.size
    width = 2 * HALF_BAND + 1
    lu = np.zeros((n, width))
    force = np.empty(n)
    tmp = np.empty(n)
    res = np.empty(n)
    uf = np.empty(n)
    vf = np.empty(n)
    acc_m = np.empty(n)
    c_mass = (1.0 - am) / ((1.0 - af) * beta * dt * dt)
    c_gyro = gamma / (beta * dt)
    scale = (1.0 - af) * beta * dt * dt
    _record(u, out_dofs, out_weights, record, 0)
    a1 = a.copy()
    for step in range(steps):
        for i in range(n):
            a1[i] = a[i]  # predictor: constant acceleration
        converged = False
        last = 0.0
        for it in range(MAX_NEWTON):
            for i in range(n):
                u1 = u[i] + dt * v[i] + dt * dt * ((0.5 - beta) * a[i] + beta * a1[i])
                v1 = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i])
                uf[i] = (1.0 - af) * u1 + af * u[i]
                vf[i] = (1.0 - af) * v1 + af * v[i]
                acc_m[i] = (1.0 - am) * a1[i] + am * a[i]
            if not _iteration(
                lu,
                uf,
                vf,
                acc_m,
                force,
                tmp,
                res,
                mass,
                gyro,
                cent,
                load,
                fixed,
                lengths,
                xi,
                w,
                theta0,
                stiff,
                proj,
                c_mass,
                c_gyro,
            ):
                return -1
            counters[1] += 1
            band_solve(lu, res)  # the increment of u_f over (1 - af), times 1/scale of a
            big = 0.0
            for i in range(n):
                a1[i] += res[i] / scale
                d = abs(res[i])
                if d > big:
                    big = d
            big /= 1.0 - af  # increment of u_{n+1}
            counters[0] += 1
            estimate = big if it == 0 else big * (big / max(last, 1e-300)) ** 2
            if big <= tol or (it > 0 and big < last and estimate <= tol):
                converged = True
                break
            last = big
        if not converged:
            return step + 1
        for i in range(n):
            u[i] = u[i] + dt * v[i] + dt * dt * ((0.5 - beta) * a[i] + beta * a1[i])
            v[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i])
            a[i] = a1[i]
        _record(u, out_dofs, out_weights, record, step + 1)
    return 0


def integrate(
    rod,
    u0: np.ndarray,
    v0: np.ndarray,
    *,
    dt: float,
    steps: int,
    rho: float,
    tol: float,
    output: tuple[np.ndarray, np.ndarray],
) -> tuple[np.ndarray, int, int, int]:
    """Integrate ``rod`` from ``(u0, v0)`` for ``steps`` steps of ``dt`` s.

    Parameters
    ----------
    rod : Rod
        The assembled rod (:class:`rotbeam.reference.rod.model.Rod`).
    u0, v0 : ndarray
        Initial coordinates and rates.
    dt : float
        Step (s).
    steps : int
        Number of steps.
    rho : float
        Spectral radius at infinity.
    tol : float
        Newton tolerance on the coordinates' increment (their units, m or rad).
    output : tuple of ndarray
        Coordinates ``(k,)`` and weights ``(signal, k)`` of the recorded signals (each a
        weighted sum of coordinates).

    Returns
    -------
    tuple
        ``(record, failed_step, newton_iterations, matrices)``: the signals at every step
        (``(steps + 1, signal)``), 0 or the step whose Newton failed (-1: singular matrix),
        and the work done.
    """
    u, v = np.array(u0, dtype=float), np.array(v0, dtype=float)
    a = initial_acceleration(rod, u, v)
    am, af, gamma, beta = alpha_parameters(rho)
    dofs, weights = output
    weights = np.atleast_2d(np.asarray(weights, dtype=float))
    record = np.zeros((steps + 1, weights.shape[0]))
    counters = np.zeros(2, dtype=np.int64)
    code = _step_loop(
        u,
        v,
        a,
        rod.mass,
        rod.gyro,
        rod.centrifugal,
        rod.load,
        rod.fixed,
        rod.lengths,
        rod.xi,
        rod.w,
        rod.theta0,
        rod.stiff,
        rod.proj,
        float(dt),
        int(steps),
        am,
        af,
        gamma,
        beta,
        float(tol),
        np.asarray(dofs, dtype=np.int64),
        weights,
        record,
        counters,
    )
    return record, int(code), int(counters[0]), int(counters[1])


def initial_acceleration(rod, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``a`` from the equations of motion at ``(u, v)``; 0 on massless coordinates.

    Parameters
    ----------
    rod : Rod
        The assembled rod.
    u, v : ndarray
        Coordinates and rates.

    Returns
    -------
    ndarray
        Accelerations.
    """
    r = -rod.static_residual(u)
    gv = np.empty(rod.size)
    band_matvec(rod.gyro, v, gv)
    r -= gv
    band = rod.mass.copy()
    skip = rod.fixed | rod.massless
    for i in np.flatnonzero(skip):
        band[i, :] = 0.0
        for j in range(max(0, i - HALF_BAND), min(rod.size, i + HALF_BAND + 1)):
            band[j, i - j + HALF_BAND] = 0.0
        band[i, HALF_BAND] = 1.0
    r[skip] = 0.0
    band_lu(band)
    band_solve(band, r)
    return r
