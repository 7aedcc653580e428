r"""Floquet stability of harmonic-balance solutions from the monodromy matrix.

A perturbation :math:`\delta` of a periodic solution :math:`q(\tau)` of eq. (40) obeys the
variational (Hill-type) equation, in :math:`\tau = w t^*` with :math:`' = d/d\tau`,

.. math::
    w^2 m(q)\,\delta'' + \left(2 w^2\varepsilon_3 q q' + 2\zeta w\right)\delta'
    + \left(w^2\varepsilon_3(2 q q'' + q'^2) + k_1 + 3 k_3 q^2\right)\delta = 0,

with :math:`m = 1 + \varepsilon_3 q^2`. Integrating the 2x2 fundamental matrix over one
period :math:`\tau \in [0, 2\pi]` gives the monodromy matrix :math:`\Phi`; its eigenvalues
are the Floquet multipliers, and the solution is stable when all lie in the unit disc.

The integration is classical RK4 with a fixed number of steps (the N-degree-of-freedom
kernel of :mod:`.hbcore`, here with N = 1). Liouville's formula
gives the determinant exactly,

.. math:: \det\Phi = \exp\!\Big(-\int_0^{2\pi}\frac{2\zeta}{w\,m(q)}\,d\tau\Big)

(the :math:`\varepsilon_3` part of the trace is :math:`-d\ln m/d\tau` and integrates to 0),
evaluated by the spectrally accurate periodic trapezoid rule; :math:`\Phi` is rescaled to
that determinant, which removes RK4's volume error. In the undamped case this keeps the
multipliers of a stable (elliptic) solution exactly on the unit circle, so a tight
stability tolerance can be used.
"""

from __future__ import annotations

import numpy as np

from ..models.equations import from_equation
from ..models.single import ConstantSpeedEquation
from . import hbcore
from .harmonic import HarmonicBasis

__all__ = ["FLOQUET_STEPS", "STABILITY_TOLERANCE", "floquet_multipliers", "is_stable"]

FLOQUET_STEPS = 400
"""RK4 steps per period for the monodromy matrix."""

STABILITY_TOLERANCE = 1e-7
"""A solution is unstable when its largest multiplier modulus exceeds ``1 + this``."""


def floquet_multipliers(
    equation: ConstantSpeedEquation,
    basis: HarmonicBasis,
    coefficients: np.ndarray,
    frequencies: np.ndarray,
    *,
    damping: float = 0.0,
    steps: int = FLOQUET_STEPS,
) -> tuple[np.ndarray, np.ndarray]:
    """Floquet multipliers and monodromy matrices of many periodic solutions of eq. (40).

    The one-degree-of-freedom case of :func:`rotbeam.response.hbcore.monodromy`.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) coefficients.
    basis : HarmonicBasis
        Harmonic set of ``coefficients``.
    coefficients : numpy.ndarray
        ``(P, n)`` Fourier coefficients of ``q``.
    frequencies : numpy.ndarray
        ``(P,)`` excitation frequencies ``w`` (over omega_n).
    damping : float
        Viscous damping ratio ``zeta``.
    steps : int
        RK4 steps per period.

    Returns
    -------
    multipliers : numpy.ndarray
        ``(P, 2)`` complex, sorted by decreasing modulus.
    monodromy : numpy.ndarray
        ``(P, 2, 2)``.
    """
    X = np.atleast_2d(np.asarray(coefficients, dtype=float))
    w = np.atleast_1d(np.asarray(frequencies, dtype=float))
    system = from_equation(equation, damping=damping)
    phi = hbcore.monodromies(system, basis, X, w, steps=int(steps))
    mu = np.linalg.eigvals(phi)
    order = np.argsort(-np.abs(mu), axis=1, kind="stable")
    return np.take_along_axis(mu, order, axis=1), phi


def is_stable(multipliers: np.ndarray, tolerance: float = STABILITY_TOLERANCE) -> np.ndarray:
    """``max |mu| <= 1 + tolerance`` for each row of ``multipliers``."""
    return np.max(np.abs(np.atleast_2d(multipliers)), axis=1) <= 1.0 + tolerance
