r"""Closed-form approximations of the amplitude-frequency relation of eq. (38).

All start from the same substitution as the exact relation
(:mod:`rotbeam.frequency.period`): :math:`q = A\cos\tau`, :math:`\tau'^2 = f(\tau)`,
:math:`\omega/\omega_n = \langle f^{-1/2}\rangle^{-1}`.

* **Time transformation, first order** (``ttm1``): replace :math:`\tau'` by its
  mean-square value, :math:`\omega^2 = \langle f\rangle`. This is our reading of the
  paper's method (its ref. 14), which expands the transformed time rate in a Fourier
  series and keeps its mean term. With :math:`f_0 = \langle f\rangle`:
* **Time transformation, second order** (``ttm2``): expand
  :math:`f^{-1/2} = f_0^{-1/2}(1 + g)^{-1/2}`, :math:`g = f/f_0 - 1`, to second order,
  :math:`\omega = f_0^{1/2} / (1 + \tfrac38\langle g^2\rangle)`.
* **Single-term harmonic balance** (``hb1``): :math:`q = A\cos\omega t` projected on
  :math:`\cos\omega t`,
  :math:`\omega^2 = (k_1 + \tfrac34 k_3 A^2) / (1 + \tfrac12\varepsilon_3 A^2)`.

The means over :math:`\tau` are of rational functions of :math:`\cos^2\tau`; they are
computed in closed form (``_mean_f``) so no quadrature is involved.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .period import NO_ORBIT, OK, FrequencyResult, orbit_status

__all__ = ["APPROXIMATIONS", "approximate_frequency", "hb1_frequency"]


def _means(k1, k3, eps3, a):
    """Closed-form <f> and <f^2> with f = (p + r c^2)/(1 + e c^2), c = cos(tau).

    Uses <1/(1 + e c^2)> = (1 + e)^-1/2 and <1/(1 + e c^2)^2> = (1 + e/2)(1 + e)^-3/2.
    """
    p = k1 + 0.5 * k3 * a * a
    r = 0.5 * k3 * a * a
    e = eps3 * a * a
    s = np.sqrt(1.0 + e)
    i1 = 1.0 / s
    i2 = (1.0 + 0.5 * e) / s**3
    small = np.abs(e) < 1e-8  # series limits avoid 0/0 as e -> 0
    e_safe = np.where(small, 1.0, e)
    # f = r/e + (p - r/e)/(1 + e c^2)
    mean_f = np.where(
        small, p + 0.5 * r - e * (0.5 * p + 0.375 * r), r / e_safe + (p - r / e_safe) * i1
    )
    w = p - r / e_safe
    mean_f2 = np.where(
        small,
        p * p + p * r + 0.375 * r * r - e * (p * p + 1.5 * p * r + 0.625 * r * r),
        (r / e_safe) ** 2 + 2 * (r / e_safe) * w * i1 + w * w * i2,
    )
    return mean_f, mean_f2


def _ttm1(k1, k3, eps3, a):
    mean_f, _ = _means(k1, k3, eps3, a)
    return np.sqrt(mean_f)


def _ttm2(k1, k3, eps3, a):
    mean_f, mean_f2 = _means(k1, k3, eps3, a)
    var = mean_f2 / mean_f**2 - 1.0  # <g^2>
    return np.sqrt(mean_f) / (1.0 + 0.375 * var)


def hb1_frequency(k1, k3, eps3, a):
    """Single-term harmonic balance, the closed form of
    :func:`rotbeam.response.harmonic.hb1_frequency` (imported on use: the harmonic
    balance package is heavier than these formulas)."""
    from ..response.harmonic import hb1_frequency as closed_form

    return closed_form(k1, k3, eps3, a)


APPROXIMATIONS = {"ttm1": _ttm1, "ttm2": _ttm2, "hb1": hb1_frequency}
"""Closed-form approximations by name."""


def approximate_frequency(
    method: str, k1: ArrayLike, k3: ArrayLike, eps3: ArrayLike, amplitude: ArrayLike
) -> FrequencyResult:
    """Frequency ratio by ``method`` in :data:`APPROXIMATIONS` (vectorised).

    Points without a periodic orbit get the same statuses as the exact relation.

    Parameters
    ----------
    method : {"ttm1", "ttm2", "hb1"}
        First- or second-order time transformation, or one-term harmonic balance
        (module docstring; docs/theory.md, "The approximations").
    k1 : float or array_like
        Linear stiffness ``1 - eps_1 Omega^2`` of eq. (39) (-).
    k3 : float or array_like
        Cubic stiffness ``eps_4 - eps_2 Omega^2`` of eq. (39) (-).
    eps3 : float or array_like
        Nonlinear inertia ``beta_13 / beta_4`` (-).
    amplitude : float or array_like
        Tip amplitude ``A = max|q|`` = tip deflection / l (-). All four broadcast.

    Returns
    -------
    FrequencyResult
        ``omega / omega_n`` per point with its status; ``error_estimate`` is zero
        (an approximation has no internal error estimate; compare with
        :func:`rotbeam.exact_frequency`).
    """
    try:
        formula = APPROXIMATIONS[method]
    except KeyError:
        raise InputError(
            f"method: must be one of {', '.join(APPROXIMATIONS)}, got {method!r}"
        ) from None
    k1, k3, eps3, a = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (k1, k3, eps3, amplitude))
    )
    status = orbit_status(k1, k3, eps3, a)
    good = status == OK
    freq = np.full(a.shape, np.nan)
    with np.errstate(invalid="ignore"):
        freq[good] = formula(k1[good], k3[good], eps3[good], a[good])
    bad = good & ~np.isfinite(freq)  # e.g. hb1 of a strongly softening orbit
    status[bad] = NO_ORBIT
    freq[bad] = np.nan
    return FrequencyResult(freq, status, method, np.zeros(a.shape))
