r"""Forced response of eq. (40) over a frequency range: HB + continuation + Floquet.

:func:`frequency_response` is the entry point. It continues the harmonic-balance solution
of (paper eq. 40, with viscous damping added)

.. math:: (1+\varepsilon_3 q^2)\ddot q + \varepsilon_3 q\dot q^2 + k_1 q + k_3 q^3
          + 2\zeta\dot q = F\sin(w t^*)

in the frequency ratio ``w`` (over omega_n) and classifies every point by its Floquet
multipliers.

**Both branches of the undamped curve.** Without damping the response consists of
separate branches either side of the backbone (for a hardening system: the in-phase
branch from low frequencies climbs to the right of the backbone without bound; the
anti-phase branch comes from high frequencies, folds, and climbs to its left). A branch
is therefore started at the *low* end of the range and continued upwards; then one is
started at the *high* end and continued downwards, unless the first branch already
ended at that very solution (the connected damped curve). Every branch stops on leaving
the range or on exceeding ``max_amplitude``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..errors import InputError
from ..limits import EXCITATION_RANGE
from ..models import ConstantSpeedEquation
from .continuation import Branch, ContinuationOptions, Correction, continue_branch
from .harmonic import HarmonicBasis, amplitude, harmonic_basis
from .results import Fold, ResponseCurve
from .stability import FLOQUET_STEPS, STABILITY_TOLERANCE, floquet_multipliers, is_stable

__all__ = ["frequency_response", "linear_guess", "solve_at_frequency"]

log = logging.getLogger(__name__)


def linear_guess(
    equation: ConstantSpeedEquation, basis: HarmonicBasis, w: float, *, force: float, damping: float
) -> np.ndarray:
    """First-harmonic solution of the linearised eq. (40): a starting guess."""
    x = np.zeros(basis.size)
    k = equation.k1 - w * w
    c = 2.0 * damping * w
    den = k * k + c * c
    if den == 0.0:
        den = 1e-12
    x[basis.index(1, "cos")] = -c * force / den
    x[basis.index(1, "sin")] = k * force / den
    return x


def solve_at_frequency(
    equation: ConstantSpeedEquation,
    w: float,
    *,
    force: float,
    damping: float = 0.0,
    harmonics: int = 5,
    odd_only: bool = False,
    guess: np.ndarray | None = None,
    options: ContinuationOptions = ContinuationOptions(),
) -> tuple[np.ndarray, float, bool]:
    """HB solution at one frequency by Newton from ``guess`` (default: linear solution).

    Returns ``(coefficients, residual max-norm, converged)``.
    """
    basis = harmonic_basis(harmonics, odd_only=odd_only)
    x0 = (
        linear_guess(equation, basis, w, force=force, damping=damping)
        if guess is None
        else np.asarray(guess, dtype=float)
    )
    system = _system(equation, basis, force, damping)
    c = system.correct_fixed(
        np.append(x0, w), tolerance=options.tolerance, max_iterations=4 * options.max_iterations
    )
    return c.y[:-1], c.residual, c.converged


@dataclass(frozen=True)
class _HBSystem:
    """The forced HB problem as a continuation :class:`.continuation.System`.

    Residual and correctors are the compiled kernels of :mod:`._kernels`, which
    implement :func:`.harmonic.forced_residual` and :func:`.continuation.correct`.
    """

    basis: HarmonicBasis
    consts: tuple

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        from ._kernels import hb_system

        b = self.basis
        return hb_system(b.value, b.d1, b.d2, b.project, y[:-1].copy(), float(y[-1]), *self.consts)

    def _newton(self, y_pred, t, fixed, tolerance, max_iterations) -> Correction:
        from ._kernels import hb_newton

        b = self.basis
        y, J, res, it, ok = hb_newton(
            b.value,
            b.d1,
            b.d2,
            b.project,
            *self.consts,
            np.asarray(y_pred, dtype=float),
            t,
            fixed,
            float(tolerance),
            int(max_iterations),
        )
        return Correction(y, J, float(res), int(it), bool(ok))

    def correct(self, y_pred, t, *, tolerance, max_iterations) -> Correction:
        try:
            return self._newton(y_pred, t, False, tolerance, max_iterations)
        except np.linalg.LinAlgError:
            return Correction(y_pred, self(y_pred)[1], np.inf, max_iterations, False)

    def correct_fixed(self, y_pred, *, tolerance, max_iterations) -> Correction:
        try:
            return self._newton(y_pred, np.zeros(y_pred.size), True, tolerance, max_iterations)
        except np.linalg.LinAlgError:
            return Correction(y_pred, self(y_pred)[1], np.inf, max_iterations, False)


def _system(
    equation: ConstantSpeedEquation, basis: HarmonicBasis, force: float, damping: float
) -> _HBSystem:
    i_sin = basis.index(1, "sin")
    if i_sin is None:
        raise InputError("harmonics: the harmonic set must contain sin(tau)")
    return _HBSystem(
        basis,
        (
            float(equation.eps3),
            float(equation.k1),
            float(equation.k3),
            float(damping),
            float(force),
            int(i_sin),
        ),
    )


def _locate_fold(s: np.ndarray, w: np.ndarray, a: np.ndarray) -> tuple[float, float]:
    """Vertex of the parabola ``w(s)`` through three points, and ``a`` there."""
    cw = np.polyfit(s, w, 2)
    ca = np.polyfit(s, a, 2)
    s_star = -cw[1] / (2.0 * cw[0]) if cw[0] != 0.0 else s[1]
    s_star = float(np.clip(s_star, s[0], s[-1]))
    return float(np.polyval(cw, s_star)), float(np.polyval(ca, s_star))


def _folds(branch: Branch, amp: np.ndarray, number: int) -> list[Fold]:
    out = []
    pts = branch.points
    for i in branch.folds:
        lo = max(0, min(int(i) - 1, len(pts) - 3))
        sl = slice(lo, lo + 3)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts[sl], axis=0), axis=1))])
        f, a = _locate_fold(s, pts[sl, -1], amp[sl])
        out.append(Fold(f, a, number, int(i)))
    return out


def frequency_response(
    equation: ConstantSpeedEquation,
    *,
    force: float,
    damping: float = 0.0,
    harmonics: int = 5,
    odd_only: bool = False,
    freq_range: tuple[float, float] = (0.8, 2.5),
    options: ContinuationOptions = ContinuationOptions(),
    stability: bool = True,
    floquet_steps: int = FLOQUET_STEPS,
    stability_tolerance: float = STABILITY_TOLERANCE,
) -> ResponseCurve:
    """Frequency-response curve of eq. (40) by harmonic balance and arc-length continuation.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Reduced equation (38) of one model, mode and speed (``constant_speed_equation``).
    force : float
        Forcing amplitude ``F`` in eq. (40) (dimensionless, time ``t* = omega_n t``), > 0.
    damping : float
        Viscous damping ratio ``zeta >= 0`` (term ``2 zeta q'``); the paper uses 0.
    harmonics : int
        Highest harmonic ``H`` (all harmonics 0..H unless ``odd_only``).
    odd_only : bool
        Drop even harmonics and the constant (valid for symmetric solutions only).
    freq_range : (float, float)
        Excitation frequency range, ratio to omega_n, ``0 < lo < hi``.
    options : ContinuationOptions
        Step control and stopping rules.
    stability : bool
        Compute Floquet multipliers (otherwise ``stable`` is all True, multipliers NaN).
    floquet_steps : int
        RK4 steps per period for the monodromy matrix.
    stability_tolerance : float
        Unstable when ``max|mu| > 1 + stability_tolerance``.

    Returns
    -------
    ResponseCurve
        All converged points of every branch, stability, folds, status and message.

    Examples
    --------
    >>> from rotbeam import constant_speed_equation
    >>> c = frequency_response(constant_speed_equation("PM", 1, 1.0), force=0.005,
    ...                        damping=0.01, harmonics=3)
    >>> c.status, len(c.folds)
    ('ok', 2)
    """
    F = _validate.real("force", force, minimum=0.0)
    zeta = _validate.real("damping", damping, minimum=0.0, strict=False)
    try:
        lo, hi = (float(v) for v in freq_range)
    except (TypeError, ValueError):
        raise InputError(f"freq_range: expected two numbers, got {freq_range!r}") from None
    for i, x in enumerate((lo, hi)):  # the Floquet step count is per forcing period
        _validate.in_range(f"freq_range[{i}]", x, EXCITATION_RANGE)
    if not hi > lo:
        raise InputError(f"freq_range: need 0 < low < high, got ({lo:g}, {hi:g})")
    basis = harmonic_basis(harmonics, odd_only=odd_only)
    fun = _system(equation, basis, F, zeta)

    def amp(y: np.ndarray) -> float:
        return float(np.max(np.abs(basis.value @ y[:-1])))

    def start(w: float) -> np.ndarray:
        return np.append(linear_guess(equation, basis, w, force=F, damping=zeta), w)

    branches = [
        continue_branch(fun, start(lo), +1.0, freq_range=(lo, hi), amplitude=amp, options=options)
    ]
    if not _ends_at(branches[0], fun, start(hi), options):
        branches.append(
            continue_branch(
                fun, start(hi), -1.0, freq_range=(lo, hi), amplitude=amp, options=options
            )
        )
    return _assemble(
        equation, basis, branches, F, zeta, (lo, hi), stability, floquet_steps, stability_tolerance
    )


def _ends_at(
    branch: Branch, fun: _HBSystem, y_guess: np.ndarray, options: ContinuationOptions
) -> bool:
    """Did ``branch`` end at the solution Newton finds from ``y_guess`` (same frequency)?"""
    if branch.reason != "range" or abs(branch.points[-1, -1] - y_guess[-1]) > 1e-12:
        return False
    c = fun.correct_fixed(
        y_guess, tolerance=options.tolerance, max_iterations=4 * options.max_iterations
    )
    return c.converged and float(np.max(np.abs(c.y - branch.points[-1]))) < 1e-7


def _assemble(
    equation, basis, branches, F, zeta, freq_range, stability, steps, tol
) -> ResponseCurve:
    kept = [b for b in branches if b.points.shape[0]]
    if kept:
        pts = np.vstack([b.points for b in kept])
    else:
        pts = np.empty((0, basis.size + 1))
    X, w = pts[:, :-1], pts[:, -1]
    amp = amplitude(basis, X) if len(w) else np.empty(0)
    if stability and len(w):
        mu, _ = floquet_multipliers(equation, basis, X, w, damping=zeta, steps=steps)
        stable = is_stable(mu, tol)
    else:
        mu = np.full((len(w), 2), np.nan + 0j)
        stable = np.ones(len(w), dtype=bool)
    number = (
        np.concatenate([np.full(b.points.shape[0], i) for i, b in enumerate(kept)])
        if kept
        else np.empty(0, int)
    )
    folds, offset = [], 0
    for i, b in enumerate(kept):
        n = b.points.shape[0]
        folds += [
            Fold(f.frequency, f.amplitude, f.branch, f.index + offset)
            for f in _folds(b, amp[offset : offset + n], i)
        ]
        offset += n
    res = np.concatenate([b.residuals for b in kept]) if kept else np.empty(0)
    statuses = [b.status for b in branches]
    status = (
        "ok"
        if all(s == "ok" for s in statuses)
        else ("failed" if "failed" in statuses else "max_points")
    )
    message = "; ".join(f"branch {i}: {b.message}" for i, b in enumerate(branches))
    calls = sum(b.newton_calls for b in branches)
    log.info("frequency response: %d points, %d folds, %s", len(w), len(folds), status)
    return ResponseCurve(
        equation,
        F,
        zeta,
        basis.harmonics,
        basis.odd_only,
        w,
        amp,
        stable,
        mu,
        X,
        res,
        number.astype(int),
        tuple(folds),
        status,
        message,
        calls,
        tuple(freq_range),
    )
