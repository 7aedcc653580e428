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

import functools
import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..limits import EXCITATION_RANGE
from ..models.equations import PolynomialSystem, from_equation
from ..models.single import ConstantSpeedEquation
from . import hbcore
from .continuation import Branch, ContinuationOptions, Correction, continue_branch
from .harmonic import HarmonicBasis, amplitude, harmonic_basis
from .results import Fold, ResponseCurve
from .stability import FLOQUET_STEPS, STABILITY_TOLERANCE, is_stable

__all__ = [
    "frequency_response",
    "linear_guess",
    "modal_frequency_response",
    "solutions_at",
    "solve_at_frequency",
]

log = logging.getLogger(__name__)


def _as_system(
    equation: ConstantSpeedEquation | PolynomialSystem, force: float | None, damping: float | None
) -> PolynomialSystem:
    """Eq. (40) with ``force``/``damping``, or an N-DOF system (which carries its own)."""
    if isinstance(equation, PolynomialSystem):
        if force is not None or damping is not None:
            raise InputError("force, damping: an N-mode system carries its own; pass None")
        return equation
    if force is None:
        raise InputError("force: required for eq. (40)")
    F = _validate.real("force", force, minimum=0.0)
    zeta = _validate.real("damping", 0.0 if damping is None else damping, minimum=0.0, strict=False)
    return from_equation(equation, force=F, damping=zeta)


def linear_guess(
    equation: ConstantSpeedEquation | PolynomialSystem,
    basis: HarmonicBasis,
    w: float,
    *,
    force: float | None = None,
    damping: float | None = None,
) -> np.ndarray:
    """First-harmonic solution of the linearised equations: a starting guess ``(N nb,)``.

    ``(K - w^2 M0) a + w D b = 0``, ``(K - w^2 M0) b - w D a = f`` for
    ``q = a cos + b sin``.
    """
    s = _as_system(equation, force, damping)
    n = s.n_dof
    Kd = s.K - w * w * s.M0
    A = np.block([[Kd, w * s.D], [-w * s.D, Kd]])
    rhs = np.concatenate([np.zeros(n), s.force])
    try:
        ab = np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        ab = np.linalg.lstsq(A + 1e-12 * np.eye(2 * n), rhs, rcond=None)[0]
    x = np.zeros((n, basis.size))
    x[:, basis.index(1, "cos")] = ab[:n]
    x[:, basis.index(1, "sin")] = ab[n:]
    return x.ravel()


def solve_at_frequency(
    equation: ConstantSpeedEquation | PolynomialSystem,
    w: float,
    *,
    force: float | None = None,
    damping: float | None = None,
    harmonics: int = 5,
    odd_only: bool = False,
    guess: np.ndarray | None = None,
    options: ContinuationOptions = ContinuationOptions(),
) -> tuple[np.ndarray, float, bool]:
    """Harmonic-balance solution of eq. (40) at one excitation frequency, by Newton.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) at its held speed.
    w : float
        Excitation frequency over omega_n (-).
    force : float
        Forcing amplitude ``F`` of eq. (40) (dimensionless).
    damping : float
        Viscous damping ratio ``zeta`` (-).
    harmonics : int
        Highest harmonic ``H``.
    odd_only : bool
        Keep only odd harmonics.
    guess : ndarray, optional
        Starting Fourier coefficients ``[a0, a1, b1, ...]``; default the linear solution.
    options : ContinuationOptions
        Newton tolerance and iteration cap (4 x ``max_iterations``).

    Returns
    -------
    coefficients : ndarray
        Fourier coefficients of ``q(tau)``.
    residual : float
        Max-norm of the HB residual (force units).
    converged : bool
        Whether Newton met the tolerance.
    """
    basis = harmonic_basis(harmonics, odd_only=odd_only)
    system = _HBSystem(_as_system(equation, force, damping), basis)
    x0 = linear_guess(system.system, basis, w) if guess is None else np.asarray(guess, dtype=float)
    c = system.correct_fixed(
        np.append(x0, w), tolerance=options.tolerance, max_iterations=4 * options.max_iterations
    )
    return c.y[:-1], c.residual, c.converged


@dataclass(frozen=True)
class _HBSystem:
    """The forced HB problem as a continuation :class:`.continuation.System` (any N)."""

    system: PolynomialSystem
    basis: HarmonicBasis

    def __post_init__(self) -> None:
        if self.basis.index(1, "sin") is None:
            raise InputError("harmonics: the harmonic set must contain sin(tau)")

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R, J = hbcore.residual(self.system, self.basis, y[:-1], float(y[-1]))
        return R, J[:, :-1]

    @functools.cached_property
    def _kernel_arguments(self) -> tuple:
        """The fixed arguments of the compiled corrector (built once per branch set)."""
        b = self.basis
        i_sin = b.index(1, "sin")
        assert i_sin is not None  # every forced basis holds sin(tau)
        force = np.ascontiguousarray(self.system.force, dtype=float)
        return (b.value, b.d1, b.d2, b.project, *self.system.arrays, force, int(i_sin))

    @functools.cached_property
    def _corrector(self):
        from ._nkernels import hb_newton  # compiled on first use

        return hb_newton

    def _newton(self, y_pred, t, fixed, tolerance, max_iterations) -> Correction:
        try:
            y, J, res, it, ok, tau, has_tangent = self._corrector(
                *self._kernel_arguments,
                np.ascontiguousarray(y_pred, dtype=float),
                np.ascontiguousarray(t, dtype=float),
                bool(fixed),
                float(tolerance),
                int(max_iterations),
            )
        except np.linalg.LinAlgError:
            y = np.asarray(y_pred, dtype=float)
            return Correction(y, self(y)[1], np.inf, max_iterations, False)
        return Correction(y, J, float(res), int(it), bool(ok), tau if has_tangent else None)

    def correct(self, y_pred, t, *, tolerance, max_iterations) -> Correction:
        """Newton on the pseudo-arclength system ``R = 0, t.(y - y_pred) = 0``."""
        return self._newton(y_pred, t, False, tolerance, max_iterations)

    def correct_fixed(self, y_pred, *, tolerance, max_iterations) -> Correction:
        """Newton in the coefficients at the frequency ``y_pred[-1]``."""
        return self._newton(y_pred, np.zeros(len(y_pred)), True, tolerance, max_iterations)


def _parabola(s: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """``(c2, c1, c0)`` of the parabola through three points (divided differences)."""
    d01 = (y[1] - y[0]) / (s[1] - s[0])
    d12 = (y[2] - y[1]) / (s[2] - s[1])
    c2 = (d12 - d01) / (s[2] - s[0])
    c1 = d01 - c2 * (s[0] + s[1])
    return float(c2), float(c1), float(y[0] - (c2 * s[0] + c1) * s[0])


def _locate_fold(s: np.ndarray, w: np.ndarray, a: np.ndarray) -> tuple[float, float]:
    """Vertex of the parabola ``w(s)`` through three points, and ``a`` there."""
    cw = _parabola(s, w)
    ca = _parabola(s, a)
    s_star = -cw[1] / (2.0 * cw[0]) if cw[0] != 0.0 else float(s[1])
    s_star = min(max(s_star, float(s[0])), float(s[-1]))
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


@hbcore.with_serial_blas
def frequency_response(
    equation: ConstantSpeedEquation | PolynomialSystem,
    *,
    force: float | None = None,
    damping: float | None = None,
    harmonics: int = 5,
    odd_only: bool = False,
    freq_range: tuple[float, float] = (0.8, 2.5),
    options: ContinuationOptions = ContinuationOptions(),
    stability: bool = True,
    floquet_steps: int = FLOQUET_STEPS,
    stability_tolerance: float = STABILITY_TOLERANCE,
) -> ResponseCurve:
    """Frequency-response curve by harmonic balance and arc-length continuation.

    One code for one and N degrees of freedom: eq. (40) of one mode, or an N-mode
    :class:`~rotbeam.response.polynomial.PolynomialSystem` (built by
    :func:`modal_frequency_response`).

    Parameters
    ----------
    equation : ConstantSpeedEquation or PolynomialSystem
        Reduced equation (38) of one model, mode and speed (``constant_speed_equation``),
        or an N-DOF system carrying its own force vector and damping matrix.
    force : float
        Forcing amplitude ``F`` in eq. (40) (dimensionless, time ``t* = omega_n t``), > 0
        (eq. 40 only).
    damping : float
        Viscous damping ratio ``zeta >= 0`` (term ``2 zeta q'``; eq. 40 only; default 0).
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
        One mode: RK4 steps per period for the monodromy matrix (at least this many,
        :func:`rotbeam.response.hbcore.floquet_steps`). N modes: the fourth-order
        Magnus method with :func:`rotbeam.response.hbcore.magnus_steps` steps.
    stability_tolerance : float
        Unstable when ``max|mu| > 1 + stability_tolerance``.

    Returns
    -------
    ResponseCurve
        All converged points of every branch, stability, folds, status and message;
        ``amplitude`` is the tip amplitude ``max |sum_i q_i|``.

    Examples
    --------
    >>> from rotbeam import constant_speed_equation
    >>> c = frequency_response(constant_speed_equation("PM", 1, 1.0), force=0.005,
    ...                        damping=0.01, harmonics=3)
    >>> c.status, len(c.folds)
    ('ok', 2)
    """
    system = _as_system(equation, force, damping)
    try:
        lo, hi = (float(v) for v in freq_range)
    except (TypeError, ValueError):
        raise InputError(f"freq_range: expected two numbers, got {freq_range!r}") from None
    for i, x in enumerate((lo, hi)):  # the Floquet step count is per forcing period
        _validate.in_range(f"freq_range[{i}]", x, EXCITATION_RANGE)
    if not hi > lo:
        raise InputError(f"freq_range: need 0 < low < high, got ({lo:g}, {hi:g})")
    basis = harmonic_basis(harmonics, odd_only=odd_only)
    fun = _HBSystem(system, basis)
    amp = _tip_amplitude(system, basis)

    def start(w: float) -> np.ndarray:
        return np.append(linear_guess(system, basis, w), w)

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
        equation if isinstance(equation, ConstantSpeedEquation) else None,
        system,
        basis,
        branches,
        (lo, hi),
        stability,
        floquet_steps,
        stability_tolerance,
    )


def modal_frequency_response(
    model: str,
    mode: int,
    n_modes: int,
    speed_ratio: float,
    *,
    force: float,
    damping: float = 0.0,
    load: str | int = "mode",
    beam: Blade | None = None,
    **kwargs: Any,
) -> ResponseCurve:
    """Forced response of the N-mode held-speed model (:mod:`rotbeam.models.nmode`).

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"}
        The axial-shortening model.
    mode : int
        Reference mode ``m``: frequencies are ratios to ``omega_{n,m}``, the speed is
        ``Omega = theta_dot / omega_{n,m}``.
    n_modes : int
        Cantilever modes ``1..n_modes`` in the basis.
    speed_ratio : float
        ``Omega`` (-).
    force : float
        Amplitude ``F`` (eq. 40 units: for ``load = "mode"`` the generalised force on
        mode ``m`` is exactly eq. (40)'s ``F``).
    damping : float
        Modal damping ratio ``zeta`` of every mode.
    load : {"mode", "uniform", "linear", "tip"} or int
        Spanwise load shape projected on the modes
        (:func:`rotbeam.response.polynomial.load_vector`); an integer forces that mode.
    beam : Blade, optional
        Beam and hub; default the paper's Table 2.
    **kwargs
        Passed to :func:`frequency_response` (harmonics, freq_range, options, ...).

    Returns
    -------
    ResponseCurve
        The branches with stability and folds; the amplitude is the tip deflection / l.
    """
    from ..models.nmode import multimode_model
    from .polynomial import load_vector

    F = _validate.real("force", force, minimum=0.0)
    n_modes = _validate.integer("n_modes", n_modes, minimum=1, maximum=40)
    mode = _validate.integer("mode", mode, minimum=1, maximum=n_modes)
    f = F * load_vector(n_modes, load, mode=mode)
    system = multimode_model(model, n_modes, TABLE2 if beam is None else beam).held_speed(
        speed_ratio, mode=mode, force=f, damping=damping
    )
    if np.min(system.linear_eigenvalues()) <= 0.0:
        raise InputError(
            f"speed_ratio: the straight {model} beam is statically unstable at "
            f"Omega = {speed_ratio:g} ({n_modes} modes); no periodic response about it"
        )
    return frequency_response(system, **kwargs)


def _tip_amplitude(system: PolynomialSystem, basis: HarmonicBasis):
    # the tip is the sum of the modal coordinates: one matrix maps y to its samples
    tip_samples = np.tile(basis.value, (1, system.n_dof))

    def amp(y: np.ndarray) -> float:
        return float(np.abs(tip_samples @ y[:-1]).max())

    return amp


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


def _stability(system, basis, X, w, steps, tol):
    """Multipliers ``(P, 2N)`` and stability of HB solutions ``X (P, N nb)``."""
    if not len(w):
        return np.empty((0, 2 * system.n_dof), complex), np.empty(0, bool)
    mu = hbcore.multipliers(system, basis, X, w, min_steps=int(steps))
    return mu, is_stable(mu, tol)


def _assemble(
    equation, system, basis, branches, freq_range, stability, steps, tol
) -> ResponseCurve:
    kept = [b for b in branches if b.points.shape[0]]
    n = system.n_dof
    if kept:
        pts = np.vstack([b.points for b in kept])
    else:
        pts = np.empty((0, n * basis.size + 1))
    X, w = pts[:, :-1], pts[:, -1]
    tip = X.reshape(-1, n, basis.size).sum(axis=1)
    amp = amplitude(basis, tip) if len(w) else np.empty(0)
    if stability:
        mu, stable = _stability(system, basis, X, w, steps, tol)
    else:
        mu = np.full((len(w), 2 * n), np.nan + 0j)
        stable = np.ones(len(w), dtype=bool)
    number = (
        np.concatenate([np.full(b.points.shape[0], i) for i, b in enumerate(kept)])
        if kept
        else np.empty(0, int)
    )
    folds, offset = [], 0
    for i, b in enumerate(kept):
        m = b.points.shape[0]
        folds += [
            Fold(f.frequency, f.amplitude, f.branch, f.index + offset)
            for f in _folds(b, amp[offset : offset + m], i)
        ]
        offset += m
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
        float(np.max(np.abs(system.force))),
        system.zeta,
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
        n_dof=n,
        label=system.label,
    )


def solutions_at(
    curve: ResponseCurve,
    frequencies: ArrayLike,
    *,
    system: PolynomialSystem | None = None,
    options: ContinuationOptions = ContinuationOptions(),
    stability_tolerance: float = STABILITY_TOLERANCE,
) -> list[dict]:
    """Every coexisting periodic solution of ``curve`` at each of ``frequencies``.

    Each crossing of ``w = W`` by a branch (including the far side of folds) is refined
    by Newton at ``W`` from the interpolated neighbours; duplicates are merged.

    Parameters
    ----------
    curve : ResponseCurve
        A computed response curve.
    frequencies : array_like
        Excitation frequencies ``W`` over omega_n (-).
    system : PolynomialSystem, optional
        The equations of the curve; default eq. (40) of the curve's equation
        (required for an N-mode curve).
    options : ContinuationOptions
        Newton tolerance and iteration cap.
    stability_tolerance : float
        Unstable when ``max |mu| > 1 + stability_tolerance``.

    Returns
    -------
    list of dict
        Per requested frequency ``{"frequency", "solutions": [{"amplitude", "stable",
        "branch"}, ...]}``, solutions by increasing amplitude.
    """
    sys_ = system
    if sys_ is None:
        if curve.equation is None:
            raise InputError("system: required for an N-mode curve")
        sys_ = from_equation(curve.equation, force=curve.force, damping=curve.damping)
    basis = harmonic_basis(curve.harmonics, odd_only=curve.odd_only)
    fun = _HBSystem(sys_, basis)
    n = sys_.n_dof
    out = []
    for W in np.atleast_1d(np.asarray(frequencies, dtype=float)):
        W = _validate.real("frequencies", W, minimum=0.0)
        found: list[tuple[np.ndarray, int]] = []
        for idx in curve.branches():
            for a, b in zip(idx[:-1], idx[1:]):
                fa, fb = curve.frequency[a], curve.frequency[b]
                if (fa - W) * (fb - W) > 0 or fa == fb:
                    continue
                t = (W - fa) / (fb - fa)
                guess = (1 - t) * curve.coefficients[a] + t * curve.coefficients[b]
                c = fun.correct_fixed(
                    np.append(guess, W),
                    tolerance=options.tolerance,
                    max_iterations=4 * options.max_iterations,
                )
                if c.converged and not any(np.max(np.abs(c.y[:-1] - x)) < 1e-8 for x, _ in found):
                    found.append((c.y[:-1], int(curve.branch[a])))
        sols = []
        if found:
            X = np.array([x for x, _ in found])
            tip = X.reshape(-1, n, basis.size).sum(axis=1)
            amp = np.atleast_1d(amplitude(basis, tip))
            _, stable = _stability(sys_, basis, X, np.full(len(found), W), FLOQUET_STEPS,
                                   stability_tolerance)  # fmt: skip
            for k in np.argsort(amp):
                sols.append(
                    {"amplitude": float(amp[k]), "stable": bool(stable[k]),
                     "branch": found[k][1]}
                )  # fmt: skip
        out.append({"frequency": float(W), "solutions": sols})
    return out
