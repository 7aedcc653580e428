r"""Clamped-free Euler-Bernoulli mode shapes, stable for any mode index.

The textbook form

.. math:: \phi = \cosh k\zeta - \cos k\zeta - \sigma(\sinh k\zeta - \sin k\zeta),
          \quad \sigma = \frac{\cosh k + \cos k}{\sinh k + \sin k}

cancels two numbers of size :math:`e^{k\zeta}` and loses every digit beyond mode
~10. We write the hyperbolic part with decaying exponentials only,

.. math:: \cosh x - \sigma\sinh x = A e^{x-k} + (1 - A e^{-k}) e^{-x},
          \qquad A = \frac{(1-\sigma) e^{k}}{2}
          = \frac{\sin k - \cos k - e^{-k}}{1 - e^{-2k} + 2 e^{-k}\sin k},

in which every term is O(1), so the shapes keep full precision for any index.
Shapes are normalised to :math:`\phi(1) = 1`, so the modal coordinate is the
dimensionless tip deflection, the paper's single assumed mode ``v = l phi(zeta) q(t)``
with which its headline frequencies are reproduced (docs/theory.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..limits import MAX_MODE

__all__ = ["CantileverMode", "cantilever_mode", "check_mode", "eigenvalue"]


def check_mode(index: object, name: str = "mode") -> int:
    """``index`` as an int in ``[1, MAX_MODE]``, or an :class:`InputError` saying why.

    Parameters
    ----------
    index : object
        The mode number as given (int, or a string from a file or the command line).
    name : str
        The field name the error message quotes.

    Returns
    -------
    int
        The validated mode number.
    """
    index = v.integer(name, index, minimum=1)
    if index > MAX_MODE:
        raise InputError(
            f"{name}: must be in [1, {MAX_MODE}], got {index} (higher cantilever modes "
            "are outside the Euler-Bernoulli model's validity and the coefficients' "
            "accuracy)"
        )
    return index


@cache
def eigenvalue(index: int) -> float:
    """Root ``k_i`` of the clamped-free frequency equation ``1 + cos k cosh k = 0``.

    Solved as ``cos k + 1/cosh k = 0``, which is well scaled for every index;
    the root lies within pi/4 of ``(i - 1/2) pi``. ``index`` is at most
    :data:`rotbeam.limits.MAX_MODE` (why: see there).
    """
    index = check_mode(index)
    centre = (index - 0.5) * math.pi
    lo, hi = (1.5, 2.2) if index == 1 else (centre - 0.25 * math.pi, centre + 0.25 * math.pi)

    def f(k: float) -> tuple[float, float]:
        sech = 1.0 / math.cosh(k) if k < 700 else 0.0
        return math.cos(k) + sech, -math.sin(k) - sech * math.tanh(k)

    # Safeguarded Newton on the bracket (f changes sign on it); SciPy's brentq would do,
    # but importing scipy.optimize costs most of a CLI call's start-up.
    k = 0.5 * (lo + hi)
    for _ in range(100):
        value, slope = f(k)
        if value == 0.0:
            return k
        if (value > 0) == (f(lo)[0] > 0):
            lo = k
        else:
            hi = k
        step = k - value / slope if slope != 0.0 else 0.5 * (lo + hi)
        new = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(new - k) <= 4 * np.finfo(float).eps * new:
            return new
        k = new
    raise RuntimeError(f"eigenvalue: no convergence for mode {index}")  # pragma: no cover


@dataclass(frozen=True)
class CantileverMode:
    """Mode ``index`` of a clamped-free beam on ``zeta in [0, 1]``, ``phi(1) = 1``.

    Use :func:`cantilever_mode` to build one. Derivatives are with respect to the
    dimensionless arc length ``zeta = s / l``.

    Parameters
    ----------
    index : int
        Mode index, >= 1.
    k : float
        Eigenvalue ``k_i``, root of ``1 + cos k cosh k = 0`` (-).
    _a : float
        Coefficient ``A`` of the growing exponential (module docstring).
    _sigma : float
        ``sigma = (sinh k - sin k) / (cosh k + cos k)`` (-).
    _scale : float
        Factor that makes ``phi(1) = 1``.
    """

    index: int
    k: float
    _a: float
    _sigma: float
    _scale: float

    def __call__(self, zeta: np.ndarray | float, derivative: int = 0) -> np.ndarray:
        """The mode shape or one of its derivatives.

        Parameters
        ----------
        zeta : float or ndarray
            Dimensionless arc length ``s / l`` in [0, 1].
        derivative : int
            Order ``n`` in 0..3 of ``d^n phi / d zeta^n``.

        Returns
        -------
        ndarray
            The values, shaped like ``zeta`` (-).
        """
        x = self.k * np.asarray(zeta, dtype=float)
        grow = self._a * np.exp(x - self.k)
        decay = (1.0 - self._a * math.exp(-self.k)) * np.exp(-x)
        even, odd = grow + decay, grow - decay  # cosh - s sinh, sinh - s cosh
        s, c = np.sin(x), np.cos(x)
        sg = self._sigma
        if derivative == 0:
            raw = even - c + sg * s
        elif derivative == 1:
            raw = odd + s + sg * c
        elif derivative == 2:
            raw = even + c - sg * s
        elif derivative == 3:
            raw = odd - s - sg * c
        else:
            raise InputError(f"derivative: must be 0, 1, 2 or 3, got {derivative!r}")
        return raw * (self._scale * self.k**derivative)

    @property
    def omega_over_beta(self) -> float:
        """``omega_n / beta = k^2`` (-), with ``beta^2 = EI/(rho l^4)``."""
        return self.k**2


@lru_cache(maxsize=256)
def cantilever_mode(index: int) -> CantileverMode:
    """The clamped-free mode ``index`` (1-based), normalised to ``phi(1) = 1``.

    Parameters
    ----------
    index : int
        Mode index, >= 1.

    Returns
    -------
    CantileverMode
        The shape, evaluated by calling it (module docstring: full precision for any
        index).

    Examples
    --------
    >>> m = cantilever_mode(1)
    >>> round(m.k, 5), float(m(1.0)), float(m(0.0))
    (1.8751, 1.0, 0.0)
    """
    k = eigenvalue(index)
    ek = math.exp(-k)
    a = (math.sin(k) - math.cos(k) - ek) / (1.0 - ek * ek + 2.0 * ek * math.sin(k))
    sigma = 1.0 - 2.0 * a * ek
    raw = CantileverMode(index, k, a, sigma, 1.0)
    tip = float(raw(1.0))
    return CantileverMode(index, k, a, sigma, 1.0 / tip)
