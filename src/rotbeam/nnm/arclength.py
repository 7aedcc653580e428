r"""NNM branches by pseudo-arclength continuation: through folds in amplitude.

Natural continuation in the amplitude ``A`` (:func:`.backbone.nnm_backbone`) stops where
the branch turns back in ``A``, as it does inside an internal-resonance tongue (the
NNM meets a ``k:1`` combination with another mode and the coupled orbits first grow,
then shrink in tip amplitude). Here ``A`` becomes an unknown: the branch is the curve
:math:`y(s) = (x, w, \gamma, A)` of solutions of the same extended HB system (HB +
phase + amplitude conditions, :func:`.backbone.solve_orbit`), and
:func:`rotbeam.response.continuation.continue_branch` follows it with its tangent
predictor, Keller's bordered corrector and step control, with ``A`` in the role the
frequency plays for a forced response. The points are in arc-length order, so ``A``
may repeat; the result is an :class:`.NNMResult` like the backbone's.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..blade.description import Blade
from ..errors import InputError
from ..models.equations import PolynomialSystem
from ..response import hbcore
from ..response.continuation import ContinuationOptions, Correction, continue_branch
from ..response.harmonic import HarmonicBasis, harmonic_basis
from .backbone import (
    DEFAULT_HARMONICS,
    NEWTON_TOLERANCE,
    STABILITY_TOLERANCE,
    assemble,
    extended_system,
    nnm_system,
    no_nnm,
    solve_orbit,
)
from .results import NNMResult

__all__ = ["ARC_OPTIONS", "nnm_branch"]

log = logging.getLogger(__name__)

ARC_OPTIONS = ContinuationOptions(
    initial_step=1e-3, min_step=1e-9, max_step=0.01, tolerance=NEWTON_TOLERANCE, max_points=2000
)
"""Step control of NNM branches (arc length in the ``(x, w, gamma, A)`` space)."""


@dataclass(frozen=True)
class _Arc:
    """The extended NNM system with the amplitude as last unknown (continuation System)."""

    system: PolynomialSystem
    basis: HarmonicBasis

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        F, J = extended_system(self.system, self.basis, float(y[-1]))(y[:-1])
        dA = np.zeros((F.size, 1))
        dA[-1, 0] = -1.0  # amplitude row: tip(0) - A
        return F, np.hstack([J, dA])

    def correct(self, y_pred, t, *, tolerance, max_iterations) -> Correction:
        """Newton on ``F(y) = 0, t . (y - y_pred) = 0`` (passes folds in ``A``)."""

        def fun(y):
            F, J = self(y)
            return np.append(F, t @ (y - y_pred)), np.vstack([J, t])

        y, J, res, it, ok = hbcore.newton(
            fun, y_pred, tolerance=tolerance, max_iterations=max_iterations
        )
        return Correction(y, J[:-1], res, it, ok)

    def correct_fixed(self, y_pred, *, tolerance, max_iterations) -> Correction:
        """Newton at the amplitude ``y_pred[-1]``."""
        y, res, ok = solve_orbit(
            self.system,
            self.basis,
            float(y_pred[-1]),
            y_pred[:-1],
            tolerance=tolerance,
            max_iterations=max_iterations,
        )
        full = np.append(y, y_pred[-1])
        return Correction(full, self(full)[1], res, max_iterations, ok)


@hbcore.with_serial_blas
def nnm_branch(
    model: str,
    mode: int,
    n_modes: int,
    speed_ratio: float,
    max_amplitude: float,
    *,
    harmonics: int = DEFAULT_HARMONICS,
    options: ContinuationOptions = ARC_OPTIONS,
    stability: bool = True,
    stability_tolerance: float = STABILITY_TOLERANCE,
    beam: Blade | None = None,
    system: PolynomialSystem | None = None,
) -> NNMResult:
    """NNM ``mode`` from the linear limit until the tip amplitude leaves ``[0, max_amplitude]``.

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"}
    mode : int
        Linear mode the NNM continues (``1..n_modes``); its nonrotating frequency
        ``omega_{n,mode}`` measures the speed and the frequency.
    n_modes : int
        Cantilever modes in the basis.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    max_amplitude : float
        The branch ends where ``A`` reaches this value (tip deflection / l, ``0 < A <= 1``)
        or comes back to 0.
    harmonics : int, keyword-only
        Highest harmonic ``H``.
    options : ContinuationOptions
        Step control (:data:`ARC_OPTIONS`); ``max_points`` caps the branch.
    stability : bool
        Compute Floquet multipliers (needed for ``stable`` and the branch points).
    stability_tolerance : float
        Unstable when ``max |mu| > 1 + stability_tolerance``.
    beam : Blade, optional
        Beam and hub properties (default: the paper's Table 2).
    system : PolynomialSystem, optional
        Solve this system instead of the model (``model`` etc. then only label it).

    Returns
    -------
    NNMResult
        Points in arc-length order (``A`` may repeat past a fold). Status ``"ok"``
        (reached ``max_amplitude`` or returned to ``A = 0``), ``"max_points"``,
        ``"statically_unstable"`` (no NNM at this speed) or ``"failed"`` (corrector failed at the
        minimum step; every converged point is kept).
    """
    n_modes = _validate.integer("n_modes", n_modes, minimum=1, maximum=40)
    mode = _validate.integer("mode", mode, minimum=1, maximum=n_modes)
    a_max = _validate.real("max_amplitude", max_amplitude, minimum=0.0)
    if not 0.0 < a_max <= 1.0:
        raise InputError(f"max_amplitude: must be in (0, 1] (tip deflection / l), got {a_max:g}")
    basis = harmonic_basis(harmonics)
    sys_, meta = nnm_system(model, mode, n_modes, speed_ratio, beam=beam, system=system)
    unstable = no_nnm(sys_, basis, meta)
    if unstable is not None:
        return unstable
    n, nb = sys_.n_dof, basis.size
    w_lin, shapes = sys_.linear_modes()
    # start on the linear mode at a small amplitude (A = 0 itself is singular: w and
    # gamma do not enter the residual of the trivial orbit)
    a0 = min(options.initial_step, 0.01 * a_max)
    x_lin = np.zeros((n, nb))
    x_lin[:, basis.index(1, "cos")] = shapes[:, mode - 1] * a0
    start = np.concatenate([x_lin.ravel(), [w_lin[mode - 1], 0.0, a0]])
    arc = _Arc(sys_, basis)
    branch = continue_branch(
        arc,
        start,
        +1.0,
        freq_range=(0.0, a_max),
        amplitude=lambda y: float(y[-1]),
        options=options,
    )
    pts = branch.points
    if branch.reason == "range":
        end = "returned to A = 0" if pts[-1, -1] < 0.5 * a_max else f"reached A = {a_max:g}"
        message = f"{len(pts)} points; {end}; {len(branch.folds)} folds in amplitude"
    else:
        message = branch.message.replace("at w = ", "at A = ")
    status = branch.status
    if status == "failed":
        log.warning("NNM branch: %s", message)
    # the A = 0 limit first, then the branch in arc-length order
    y0 = np.concatenate([np.zeros(n * nb), [w_lin[mode - 1], 0.0]])
    y_sol = np.vstack([y0[None, :], pts[:, :-1]]) if len(pts) else y0[None, :]
    amps = np.concatenate([[0.0], pts[:, -1]]) if len(pts) else np.zeros(1)
    residuals = np.concatenate([[0.0], branch.residuals])
    done = np.isfinite(residuals)
    gamma = np.abs(y_sol[:, n * nb + 1])
    if gamma.max() > 1e-8:
        log.warning("NNM branch: artificial damping %.3g (should vanish)", gamma.max())
    return assemble(
        sys_, basis, meta, amps, y_sol, residuals, done, stability, stability_tolerance,
        status, message, order=np.arange(amps.size),
    )  # fmt: skip
