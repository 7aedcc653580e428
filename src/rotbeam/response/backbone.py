r"""Free-vibration backbone of eq. (38) by H-harmonic balance.

The free, undamped reduced equation (38),

.. math:: (1+\varepsilon_3 q^2) q'' + \varepsilon_3 q q'^2 + k_1 q + k_3 q^3 = 0,

is conservative and time-reversible, so with the phase fixed by :math:`q'(0) = 0` its
periodic solutions are even in time: :math:`q(\tau) = a_0 + \sum_{k=1}^H a_k \cos k\tau`,
:math:`\tau = w t^*`. The amplitude is the turning point :math:`A = q(0) = \sum_k a_k`,
so ``q`` oscillates between ``-A`` and ``A`` — the definition of the exact
(energy-integral) backbone. The ``H+1`` cosine balances of eq. (38) plus
:math:`\sum_k a_k = A` determine the coefficients and the frequency ratio ``w``; the
residual and its exact Jacobian are those of :mod:`.harmonic` (AFT with ``4H+1``
samples, exact for the cubic terms).

With ``H = 1`` this reproduces the single-term closed form
:math:`w^2 = (k_1 + \tfrac34 k_3 A^2)/(1 + \tfrac12\varepsilon_3 A^2)`; as ``H`` grows it
converges to the exact frequency (geometrically, since the solution is analytic).

Many amplitudes are solved by natural continuation in ``A`` (sorted internally,
secant predictor, interval halving on failure), so a whole curve costs little more than
one Newton solve per amplitude.
"""

from __future__ import annotations

import logging

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate
from ..errors import InputError
from ..models.equations import PolynomialSystem, from_equation
from ..models.single import ConstantSpeedEquation
from .harmonic import HarmonicBasis, harmonic_basis, hb1_frequency
from .hbcore import residual
from .results import BackboneResult

__all__ = ["backbone_hb", "single_term_frequency"]

log = logging.getLogger(__name__)

_MAX_HALVINGS = 30
_MAX_ITERATIONS = 40
_TOLERANCE = 1e-12


def single_term_frequency(equation: ConstantSpeedEquation, amplitude: ArrayLike) -> np.ndarray:
    """One-harmonic backbone ``sqrt((k1 + 3 k3 A^2/4) / (1 + eps3 A^2/2))``.

    The closed form of :mod:`rotbeam.frequency` (``hb1``).

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) at its held speed.
    amplitude : float or array_like
        Tip amplitude ``A`` (-).

    Returns
    -------
    ndarray
        Frequency over omega_n; NaN where the numerator is not positive.
    """
    a = np.asarray(amplitude, dtype=float)
    num = equation.k1 + 0.75 * equation.k3 * a * a
    with np.errstate(invalid="ignore"):
        return np.where(num > 0, hb1_frequency(equation.k1, equation.k3, equation.eps3, a), np.nan)


def _newton(
    basis: HarmonicBasis, system: PolynomialSystem, x: np.ndarray, w: float, A: float
) -> tuple[np.ndarray, float, float, bool]:
    """Solve ``R(x, w) = 0, sum(x) = A`` from ``(x, w)`` (the N-DOF core with N = 1)."""

    n = basis.size
    y = np.append(x, w)
    M = np.empty((n + 1, n + 1))
    M[n, :n] = 1.0
    M[n, n] = 0.0
    res = np.inf
    for _ in range(_MAX_ITERATIONS):
        R, J = residual(system, basis, y[:n], float(y[n]))
        J = J[:, :-1]
        b = np.append(R, y[:n].sum() - A)
        res = float(np.max(np.abs(b)))
        M[:n, :] = J
        try:
            dy = np.linalg.solve(M, -b)
        except np.linalg.LinAlgError:
            return y[:n], float(y[n]), res, False
        y += dy
        if not np.all(np.isfinite(y)) or y[n] <= 0.0:
            return y[:n], float(y[n]), np.inf, False
        step = float(np.max(np.abs(dy)))
        if step < 1e-12 * max(1.0, A) and res < _TOLERANCE:
            R, _ = residual(system, basis, y[:n], float(y[n]))
            return y[:n], float(y[n]), float(np.max(np.abs(R))), True
    return y[:n], float(y[n]), res, res < 1e-10 * max(1.0, A)


def backbone_hb(
    equation: ConstantSpeedEquation,
    amplitudes: ArrayLike,
    *,
    harmonics: int = 7,
    odd_only: bool = False,
) -> BackboneResult:
    """Nonlinear free-vibration frequency ratio versus amplitude by harmonic balance.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Reduced equation (38) of one model, mode and speed ratio.
    amplitudes : array_like
        Amplitudes ``A >= 0`` (tip deflection / l): ``q`` oscillates between ``-A`` and
        ``A``. Any order; the result keeps it.
    harmonics : int
        Highest harmonic ``H`` of the cosine series (``H = 1``: single-term HB).
    odd_only : bool
        Drop the constant and even cosines (exact for this odd system; halves the size).

    Returns
    -------
    BackboneResult
        ``frequency`` (over omega_n) per amplitude with a per-point status; a point that
        fails stops the amplitude continuation, and larger amplitudes are ``"skipped"``.

    Examples
    --------
    >>> from rotbeam import constant_speed_equation
    >>> r = backbone_hb(constant_speed_equation("PM", 1, 1.0), [0.0, 0.1], harmonics=5)
    >>> [round(float(f), 6) for f in r.frequency]
    [1.178854, 1.184406]
    """
    A = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    if A.ndim != 1 or A.size == 0 or not np.all(np.isfinite(A)):
        raise InputError(
            f"amplitudes: expected a non-empty 1-D array of finite numbers, got {amplitudes!r}"
        )
    if np.any(A < 0):
        raise InputError(f"amplitudes: must be >= 0, got {A.min():g}")
    basis = harmonic_basis(
        _validate.integer("harmonics", harmonics, minimum=1), odd_only=odd_only, cosine_only=True
    )
    n = basis.size
    freq = np.full(A.size, np.nan)
    coef = np.full((A.size, n), np.nan)
    resid = np.full(A.size, np.nan)
    status = ["skipped"] * A.size
    k1 = equation.k1
    if not k1 > 0.0:
        msg = f"statically unstable: k1 = {k1:.6g} <= 0, no oscillation about q = 0"
        return BackboneResult(
            equation,
            basis.harmonics,
            basis.odd_only,
            A,
            freq,
            ("failed",) * A.size,
            coef,
            resid,
            "failed",
            msg,
        )
    system = from_equation(equation)
    i1 = basis.index(1, "cos")
    assert i1 is not None  # a cosine basis always holds cos(tau)
    order = np.argsort(A, kind="stable")
    hist: list[tuple[float, np.ndarray]] = [(0.0, np.zeros(n + 1))]
    hist[0][1][n] = np.sqrt(k1)
    message = f"all {A.size} amplitudes converged"
    for j in order:
        target = A[j]
        if target == 0.0:
            freq[j], coef[j], resid[j], status[j] = np.sqrt(k1), 0.0, 0.0, "ok"
            continue
        a_done = hist[-1][0]
        a_try, halvings, ok = target, 0, False
        while True:
            y_guess = _predict(hist, a_try, i1, equation)
            x, w, res, ok = _newton(basis, system, y_guess[:n], y_guess[n], a_try)
            if ok:
                hist = (hist + [(a_try, np.append(x, w))])[-2:]
                if a_try == target:
                    break
                a_done, a_try = a_try, target
                continue
            halvings += 1
            if halvings > _MAX_HALVINGS:
                break
            a_try = 0.5 * (a_done + a_try)
        if not ok:
            status[j] = "failed"
            message = (
                f"Newton failed near A = {a_try:.6g} (last converged A = "
                f"{a_done:.6g}); larger amplitudes skipped"
            )
            log.info("backbone_hb: %s", message)
            break
        freq[j], coef[j], resid[j], status[j] = w, x, res, "ok"
    overall = "ok" if all(s == "ok" for s in status) else "failed"
    return BackboneResult(
        equation,
        basis.harmonics,
        basis.odd_only,
        A,
        freq,
        tuple(status),
        coef,
        resid,
        overall,
        message,
    )


def _predict(
    hist: list[tuple[float, np.ndarray]], a: float, i1: int, equation: ConstantSpeedEquation
) -> np.ndarray:
    """Secant extrapolation in ``A`` from the last two solutions (single-term at start)."""
    if len(hist) < 2 or hist[-1][0] == 0.0:
        y = np.zeros_like(hist[-1][1])
        y[i1] = a
        f = float(single_term_frequency(equation, a))
        y[-1] = f if np.isfinite(f) else hist[-1][1][-1]
        return y
    (a0, y0), (a1, y1) = hist
    return y1 + (a - a1) / (a1 - a0) * (y1 - y0)
