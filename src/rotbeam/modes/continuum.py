r"""Linear frequencies of the rotating cantilever continuum by Chebyshev collocation.

Independent of the assumed-mode machinery (no cantilever modes, no Galerkin
integrals): the rotating Euler-Bernoulli beam equation is discretised directly.
For a beam clamped at radius ``R`` on a hub turning at ``Omega`` (rad/s), the
small in-plane (chordwise, lead-lag) vibration ``v(x) e^{i omega t}`` obeys

.. math::
    EI v'''' - (T v')' - \sigma \rho\Omega^2 v = \rho\omega^2 v,\qquad
    T(x) = \rho\Omega^2\Big[R(l - x) + \frac{l^2 - x^2}{2}\Big],

with ``v = v' = 0`` at the clamp and ``v'' = v''' = 0`` at the tip (``T(l) = 0``).
``sigma = 1`` in the plane of rotation (the ``-rho Omega^2 v`` softening of the
in-plane problem), ``sigma = 0`` out of plane (flapwise). In ``zeta = x/l`` with
``lambda = Omega/beta``, ``mu = omega/beta``, ``beta^2 = EI/(rho l^4)``:

.. math::
    v'''' - \lambda^2 (F v')' - \sigma\lambda^2 v = \mu^2 v,\qquad
    F = \delta(1-\zeta) + (1-\zeta^2)/2,

so the in-plane eigenvalues are the flapwise ones minus ``lambda^2`` exactly.
Published flapwise values (Wright, Smith, Thresher & Wang 1982, *J. Appl. Mech.*
49:197-202; Hodges & Rutkowski 1981, *AIAA J.* 19:1459-1466) therefore check the
in-plane solver too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import eig

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from .cantilever import eigenvalue

__all__ = [
    "ContinuumFrequencies",
    "rotating_cantilever_eigenvalues",
    "continuum_inplane_frequency_ratios",
    "continuum_frequency_ratio",
]


@dataclass(frozen=True)
class ContinuumFrequencies:
    """Lowest eigenvalues of the rotating cantilever.

    Parameters
    ----------
    lam : float
        ``lambda = Omega / beta`` (-).
    delta : float
        ``R / l`` (-).
    inplane : bool
        True: in-plane (``sigma = 1``); False: flapwise.
    mu_squared : ndarray
        ``(omega / beta)^2`` (-), ascending; negative means statically unstable.
    points : int
        Chebyshev collocation points used.
    """

    lam: float
    delta: float
    inplane: bool
    mu_squared: np.ndarray
    points: int

    @property
    def stable(self) -> np.ndarray:
        """True where the straight configuration is stable."""
        return self.mu_squared > 0.0

    @property
    def mu(self) -> np.ndarray:
        """``omega / beta`` (-); 0 where unstable (see :attr:`stable`)."""
        return np.sqrt(np.maximum(self.mu_squared, 0.0))


@lru_cache(maxsize=16)
def _cheb(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points on [0, 1] and the first-derivative matrix (Trefethen, ch. 6)."""
    k = np.arange(n + 1)
    x = np.cos(np.pi * k / n)
    c = np.where((k == 0) | (k == n), 2.0, 1.0) * (-1.0) ** k
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    # map [-1, 1] -> [0, 1]: zeta = (1 - x)/2 (so zeta ascends with k), d/dzeta = -2 d/dx
    return (1.0 - x) / 2.0, -2.0 * d


def rotating_cantilever_eigenvalues(
    lam: float,
    delta: float = TABLE2.delta,
    *,
    inplane: bool = True,
    count: int = 6,
    points: int | None = None,
) -> ContinuumFrequencies:
    r"""Lowest ``count`` eigenvalues ``mu^2 = (omega/beta)^2`` of the rotating cantilever.

    Parameters
    ----------
    lam : float
        ``lambda = Omega / beta``, hub speed over ``sqrt(EI/(rho l^4))`` (-).
    delta : float
        Clamp radius over length ``R / l`` (-).
    inplane : bool, keyword-only
        Include the in-plane ``-rho Omega^2 v`` term (default) or not (flapwise).
    count : int
        Number of eigenvalues returned.
    points : int, optional
        Chebyshev points. Convergence is spectral but ``D^4`` amplifies round-off
        in the fundamental (relative error 1e-9 at 24 points, 1e-8 at 32, 3e-7 at
        48 for the nonrotating beam); the default ``max(24, 16 + 0.35 lambda +
        2 count)`` (capped at 96) keeps the first modes near 1e-8 and adds points
        for the boundary layer of the tension term at high speed.

    Returns
    -------
    ExactFrequencies
        ``mu^2`` ascending, with the inputs and the points used.

    Examples
    --------
    >>> r = rotating_cantilever_eigenvalues(0.0, 0.0)
    >>> round(float(r.mu[0]), 6)   # k_1^2 = 3.516015
    3.516015
    """
    lam = v.real("lam", lam, minimum=0.0, strict=False)
    delta = v.real("delta", delta, minimum=0.0, strict=False)
    if points is None:
        points = min(96, max(24, int(16 + 0.35 * lam + 2 * count)))
    n = v.integer("points", points, minimum=12) - 1
    z, d1 = _cheb(n)
    eye = np.eye(n + 1)
    d2 = d1 @ d1
    d3 = d2 @ d1
    d4 = d3 @ d1
    f = delta * (1.0 - z) + 0.5 * (1.0 - z**2)
    df = -delta - z
    sigma = 1.0 if inplane else 0.0
    a = d4 - lam**2 * (np.diag(f) @ d2 + np.diag(df) @ d1) - sigma * lam**2 * eye
    b = eye.copy()
    # boundary rows: v(0) = v'(0) = 0, v''(1) = v'''(1) = 0 (index 0 is zeta = 0)
    rows = [(0, eye[0]), (1, d1[0]), (n - 1, d2[n]), (n, d3[n])]
    for r, row in rows:
        a[r] = row
        b[r] = 0.0
    w = eig(a, b, right=False)
    w = w[np.isfinite(w)]
    w = w[np.abs(w.imag) < 1e-6 * (1.0 + np.abs(w.real))].real
    w = np.sort(w)[: int(count)]
    return ContinuumFrequencies(lam, delta, bool(inplane), w, n + 1)


def continuum_inplane_frequency_ratios(
    mode: int,
    speed_ratio: ArrayLike,
    beam: Blade = TABLE2,
    *,
    count: int | None = None,
    points: int | None = None,
) -> np.ndarray:
    r"""In-plane frequency ratios ``(omega_j / omega_{n,j})^2`` at
    ``Omega = speed_ratio omega_{n,mode}``.

    The hub speed is measured in the nonrotating frequency of ``mode``
    (``lambda = speed_ratio k_mode^2``); each frequency ``j`` is divided by its
    own nonrotating value ``k_j^2 beta``.

    Parameters
    ----------
    mode : int
        Mode whose nonrotating frequency scales the hub speed, >= 1.
    speed_ratio : float or array_like
        ``Omega / omega_{n,mode}`` (-).
    beam : Blade
        Beam and hub (only ``delta = R_H / l`` enters).
    count : int, optional
        Frequencies per speed; default ``mode + 3``.
    points : int, optional
        Chebyshev points (:func:`rotating_cantilever_eigenvalues`).

    Returns
    -------
    ndarray, shape (n_speeds, count)
        ``(omega_j / omega_{n,j})^2``, **squared**: negative means statically unstable.
    """
    mode = v.integer("mode", mode, minimum=1)
    count = mode + 3 if count is None else count
    speeds = np.atleast_1d(np.asarray(speed_ratio, dtype=float))
    k4 = np.array([eigenvalue(j) ** 4 for j in range(1, count + 1)])
    out = np.empty((speeds.size, count))
    for s, om in enumerate(speeds):
        lam = om * eigenvalue(mode) ** 2
        out[s] = (
            rotating_cantilever_eigenvalues(lam, beam.delta, count=count, points=points).mu_squared
            / k4
        )
    return out


def continuum_frequency_ratio(mode: int, speed_ratio: float, beam: Blade = TABLE2) -> float:
    """In-plane ``omega_mode / omega_{n,mode}`` at ``Omega = speed_ratio omega_{n,mode}``.

    Parameters
    ----------
    mode : int
        Mode index, >= 1.
    speed_ratio : float
        ``Omega / omega_{n,mode}`` (-).
    beam : Blade
        Beam and hub (only ``delta = R_H / l`` enters).

    Returns
    -------
    float
        The frequency ratio (-); NaN where the straight beam is statically unstable.
    """
    r2 = continuum_inplane_frequency_ratios(mode, [speed_ratio], beam)[0, mode - 1]
    return math.sqrt(r2) if r2 > 0 else float("nan")
