r"""Pseudo-arclength continuation of ``R(x, w) = 0`` in the frequency ``w``.

The branch is a curve :math:`y(s) = (x(s), w(s))` in :math:`\mathbb{R}^{n+1}`. Each step:

1. **predictor** — tangent :math:`t` from :math:`[R_x\ R_w]\, t = 0`, :math:`\|t\| = 1`,
   oriented like the previous one; :math:`y_p = y + h t`;
2. **corrector** — Newton on the bordered system
   :math:`R(y) = 0,\ t^\top (y - y_p) = 0` (Keller's pseudo-arclength), so the iteration
   passes folds, where :math:`R_x` alone is singular;
3. **step control** — accept if Newton converged within the cap and the tangent turned by
   less than ``max_turn``; grow or shrink ``h`` by the ratio of the target to the actual
   iteration count; halve on rejection; below ``min_step`` the branch *fails*;
4. **stopping** — leaving the frequency range (the last point is placed exactly on the
   bound), exceeding ``max_amplitude``, or ``max_points``;
5. **fold detection** — a sign change of the tangent's frequency component.

Each piece is a small function; :func:`continue_branch` strings them together. Failure
is data: the returned :class:`Branch` keeps every converged point and says why it stopped.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .. import _validate
from ..errors import InputError

__all__ = [
    "Branch",
    "ContinuationOptions",
    "Correction",
    "System",
    "adapt_step",
    "continue_branch",
    "predict",
    "tangent",
]

log = logging.getLogger(__name__)


class System(Protocol):
    """What :func:`continue_branch` needs: the residual and the two correctors.

    The correctors are Newton iterations returning a :class:`Correction`; the HB problem
    supplies them (:mod:`.forced`, on the N-DOF core :mod:`.hbcore`).
    """

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def correct(
        self, y_pred: np.ndarray, t: np.ndarray, *, tolerance: float, max_iterations: int
    ) -> Correction: ...

    def correct_fixed(
        self, y_pred: np.ndarray, *, tolerance: float, max_iterations: int
    ) -> Correction: ...


@dataclass(frozen=True, kw_only=True)
class ContinuationOptions:
    """Step control and stopping rules (the single source of their defaults).

    Arc length is measured in the unscaled ``(coefficients, frequency)`` space, in which
    both are O(1) for this problem (dimensionless tip deflection and frequency ratio).

    Parameters
    ----------
    initial_step : float
        First arc-length step (-).
    min_step : float
        Below this the branch stops with status ``"failed"`` (-).
    max_step : float
        Largest arc-length step (-); sets the resolution of smooth parts.
    max_turn : float
        Largest angle between consecutive tangents (rad); larger steps are rejected.
    target_iterations : int
        Newton iterations aimed at; the step grows when fewer are needed.
    max_iterations : int
        Newton cap per corrector call.
    tolerance : float
        Newton stops when the residual (force units) is below it and the iterate's error
        is below ``max(tolerance, 1e-9)``: the last update, or the next one that
        quadratic convergence predicts (:func:`._nkernels.newton_converged`).
    max_points : int
        Cap on points per branch.
    max_amplitude : float
        Stop a branch when the amplitude max|q| exceeds this (tip deflection / l).
    """

    initial_step: float = 0.01
    min_step: float = 1e-7
    max_step: float = 0.05
    max_turn: float = 0.35
    target_iterations: int = 3
    max_iterations: int = 12
    tolerance: float = 1e-11
    max_points: int = 3000
    max_amplitude: float = 1.0

    def __post_init__(self) -> None:
        for name in (
            "initial_step",
            "min_step",
            "max_step",
            "max_turn",
            "tolerance",
            "max_amplitude",
        ):
            _validate.real(name, getattr(self, name), minimum=0.0)
        _validate.integer("target_iterations", self.target_iterations, minimum=1)
        _validate.integer("max_iterations", self.max_iterations, minimum=1)
        _validate.integer("max_points", self.max_points, minimum=2)
        if not self.min_step <= self.initial_step <= self.max_step:
            raise InputError(
                f"initial_step: must be in [min_step, max_step] = [{self.min_step:g}, "
                f"{self.max_step:g}], got {self.initial_step:g}"
            )


@dataclass(frozen=True)
class Branch:
    """One continued branch: converged points, their tangents and why it stopped.

    ``reason`` is ``"range"`` (left the frequency range), ``"amplitude"``,
    ``"max_points"``, ``"step_too_small"`` or ``"start_failed"``; ``status`` is
    ``"ok"`` for the first two, else ``"failed"`` (``"max_points"`` is its own status).
    """

    points: np.ndarray  # (P, n+1): coefficients then frequency
    tangents: np.ndarray  # (P, n+1)
    residuals: np.ndarray  # (P,): max-norm of R at each point
    iterations: np.ndarray  # (P,): Newton iterations used
    reason: str
    message: str
    newton_calls: int

    @property
    def status(self) -> str:
        if self.reason in ("range", "amplitude"):
            return "ok"
        return "max_points" if self.reason == "max_points" else "failed"

    @property
    def folds(self) -> np.ndarray:
        """Indices ``i`` where ``dw/ds`` changes sign between points ``i`` and ``i+1``."""
        dw = self.tangents[:, -1]
        return np.flatnonzero(np.sign(dw[:-1]) * np.sign(dw[1:]) < 0)


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    x = np.linalg.solve(A, b)
    if not np.all(np.isfinite(x)):
        raise np.linalg.LinAlgError("singular bordered system")
    return x


def tangent(J: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Unit null vector of ``J`` (``n x (n+1)``) with ``t . previous > 0``."""
    A = np.vstack([J, previous[None, :]])
    rhs = np.zeros(A.shape[0])
    rhs[-1] = 1.0
    t = _solve(A, rhs)
    t /= np.linalg.norm(t)
    return t if t @ previous >= 0.0 else -t


def predict(y: np.ndarray, t: np.ndarray, h: float) -> np.ndarray:
    """Euler (tangent) predictor ``y + h t``."""
    return y + h * t


@dataclass(frozen=True)
class Correction:
    """Outcome of one corrector call; ``tangent``: the unit tangent at ``y`` oriented
    like the predictor's, when the corrector computed it (else :func:`tangent` does)."""

    y: np.ndarray
    J: np.ndarray
    residual: float
    iterations: int
    converged: bool
    tangent: np.ndarray | None = None


def adapt_step(h: float, iterations: int, options: ContinuationOptions) -> float:
    """Next step after an accepted one: ``h * target/iterations`` clipped to [0.5, 2]."""
    factor = min(2.0, max(0.5, options.target_iterations / max(iterations, 1)))
    return min(options.max_step, max(options.min_step, h * factor))


def _turn(t0: np.ndarray, t1: np.ndarray) -> float:
    return math.acos(min(1.0, max(-1.0, float(t0 @ t1))))


def continue_branch(
    system: System,
    y_start: np.ndarray,
    direction: float,
    *,
    freq_range: tuple[float, float],
    amplitude: Callable[[np.ndarray], float],
    options: ContinuationOptions,
) -> Branch:
    """Continue from an approximate solution ``y_start`` at its frequency.

    Parameters
    ----------
    system : System
        Residual ``y -> (R, [R_x R_w])`` and its correctors (e.g. :class:`.forced._HBSystem`).
    y_start : numpy.ndarray
        Initial guess; its frequency ``y_start[-1]`` is held while it is corrected.
    direction : float
        ``+1`` to start towards higher frequencies, ``-1`` towards lower.
    freq_range : (float, float)
        The branch stops when it leaves this interval; its last point lies on the bound.
    amplitude : callable
        ``y -> max|q|`` (used for the ``max_amplitude`` stop).
    options : ContinuationOptions
        Step control and caps.
    """
    lo, hi = freq_range
    opts = options
    calls = 0
    first = system.correct_fixed(
        y_start, tolerance=opts.tolerance, max_iterations=4 * opts.max_iterations
    )
    calls += 1
    if not first.converged:
        msg = f"Newton did not converge at the start frequency {y_start[-1]:.6g}"
        empty = np.empty((0, y_start.size))
        return Branch(empty, empty, np.empty(0), np.empty(0, int), "start_failed", msg, calls)
    seed = np.zeros(y_start.size)
    seed[-1] = direction
    t = tangent(first.J, seed)
    pts, tans, res, its = [first.y], [t], [first.residual], [first.iterations]
    h = opts.initial_step
    reason, message = "max_points", f"stopped after max_points = {opts.max_points} points"
    while len(pts) < opts.max_points:
        y, t = pts[-1], tans[-1]
        y_pred = predict(y, t, h)
        crossing = not lo <= y_pred[-1] <= hi
        if crossing:
            bound = hi if y_pred[-1] > hi else lo
            frac = (bound - y[-1]) / (y_pred[-1] - y[-1])
            y_pred = y + frac * (y_pred - y)
            y_pred[-1] = bound
            c = system.correct_fixed(
                y_pred, tolerance=opts.tolerance, max_iterations=opts.max_iterations
            )
        else:
            c = system.correct(
                y_pred, t, tolerance=opts.tolerance, max_iterations=opts.max_iterations
            )
        calls += 1
        if not c.converged:
            t_new = t
        else:
            t_new = c.tangent if c.tangent is not None else tangent(c.J, t)
        if not c.converged or _turn(t, t_new) > opts.max_turn:
            if h <= opts.min_step * (1.0 + 1e-12):
                reason = "step_too_small"
                message = (
                    f"corrector failed at w = {y[-1]:.8g} with the minimum step "
                    f"{opts.min_step:g} (residual {c.residual:.3g}); "
                    f"{len(pts)} converged points kept"
                )
                break
            h = max(opts.min_step, 0.5 * h)
            continue
        pts.append(c.y)
        tans.append(t_new)
        res.append(c.residual)
        its.append(c.iterations)
        if crossing:
            reason, message = "range", f"reached the frequency bound {c.y[-1]:.6g}"
            break
        amp = amplitude(c.y)
        if amp > opts.max_amplitude:
            reason = "amplitude"
            message = (
                f"amplitude {amp:.4g} exceeded max_amplitude = {opts.max_amplitude:g} "
                f"at w = {c.y[-1]:.6g}"
            )
            break
        h = adapt_step(h, c.iterations, opts)
    log.debug("branch from w=%.6g: %d points, %s", y_start[-1], len(pts), message)
    return Branch(
        np.array(pts),
        np.array(tans),
        np.array(res),
        np.array(its, dtype=int),
        reason,
        message,
        calls,
    )
