r"""The amplitude-frequency relation of eq. (38) by the period (energy) integral.

Exact for eq. (38): no approximation beyond round-off, hence the method label
``"exact"`` beside the approximations of :mod:`.approximate`.

Eq. (38) at a held speed is conservative with mass :math:`m(q) = 1 + \varepsilon_3 q^2`
and potential :math:`V = k_1 q^2/2 + k_3 q^4/4`. With :math:`q = A\cos\tau` on an
orbit between :math:`-A` and :math:`A`, energy conservation
:math:`m(q) q'^2/2 + V(q) = V(A)` gives

.. math:: \tau'^2 = f(\tau) = \frac{k_1 + k_3 A^2 (1 + \cos^2\tau)/2}
                                   {1 + \varepsilon_3 A^2 \cos^2\tau},
          \qquad \frac{\omega}{\omega_n} = \frac{2\pi}{T}
          = \Big\langle f^{-1/2} \Big\rangle_\tau^{-1},

where :math:`\langle\cdot\rangle_\tau` is the mean over a period. The integrand is
smooth and periodic, so the midpoint (periodic trapezoid) rule converges
exponentially; the node count is doubled until two successive rules agree to ``tol``.

A periodic orbit through ``A`` exists iff :math:`k_1 > 0` and the potential still rises
at ``A``, i.e. :math:`k_1 + k_3 A^2 > 0` (for a softening ``k_3 < 0`` the barrier lies
at :math:`A^2 = -k_1/k_3`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as v
from .. import status as vocabulary
from ..errors import InputError
from ..status import STATUS_DTYPE

__all__ = ["STATUS", "FrequencyResult", "period_integral_frequency", "orbit_status"]

log = logging.getLogger(__name__)

STATUS = (
    vocabulary.OK,
    vocabulary.NO_PERIODIC_ORBIT,
    vocabulary.STATICALLY_UNSTABLE,
    vocabulary.NOT_CONVERGED,
)
"""The statuses of a nonlinear frequency (:mod:`rotbeam.status`), in the order the sweep
files code them."""
OK, NO_ORBIT, UNSTABLE, NOT_CONVERGED = STATUS


@dataclass(frozen=True)
class FrequencyResult:
    """Nonlinear frequency ratios ``omega / omega_n`` with a status per point.

    Parameters
    ----------
    frequency_ratio : ndarray
        ``omega / omega_n`` (-); NaN exactly where ``status != 0`` (no value exists).
    status : ndarray of str
        A :data:`STATUS` name per point.
    method : str
        ``"exact"`` (the period integral, :func:`period_integral_frequency`),
        ``"ttm1"``, ``"ttm2"``, ``"hb1"``, ``"time_domain"``, ``"hb"``.
    error_estimate : ndarray
        Estimated relative error (difference of the last two rules for ``exact``).
    nodes : int
        Largest node count used.
    """

    frequency_ratio: np.ndarray
    status: np.ndarray
    method: str
    error_estimate: np.ndarray
    nodes: int = 0

    @property
    def ok(self) -> np.ndarray:
        return self.status == OK

    def scalar(self) -> tuple[float | None, str]:
        """The value and status of a single-point result.

        Returns
        -------
        tuple
            ``(frequency_ratio or None, status name)``; ``None`` unless the status is
            ``"ok"``.
        """
        if self.frequency_ratio.size != 1:
            raise InputError(
                f"scalar(): needs a one-point result, this one has {self.frequency_ratio.size}"
            )
        s = str(self.status.ravel()[0])
        return (float(self.frequency_ratio.ravel()[0]) if s == OK else None), s


def orbit_status(k1, k3, eps3, amplitude) -> np.ndarray:
    """Status per point: statically unstable, no orbit through ``A``, or ok.

    Parameters
    ----------
    k1, k3, eps3, amplitude : array_like
        Eq. (38)'s coefficients and the amplitude ``A`` (broadcast).

    Returns
    -------
    ndarray of str
        :data:`STATUS` names.
    """
    k1, k3, eps3, a = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (k1, k3, eps3, amplitude))
    )
    a2 = a * a
    status = np.full(a.shape, OK, dtype=STATUS_DTYPE)
    no_orbit = (k1 + k3 * a2 <= 0.0) | (1.0 + np.minimum(eps3, 0.0) * a2 <= 0.0)
    status[no_orbit] = NO_ORBIT
    status[k1 <= 0.0] = UNSTABLE
    return status


def _mean_inverse_sqrt(k1, k3e, eps3e, nodes: int) -> np.ndarray:
    """Midpoint rule for <f^-1/2> with ``nodes`` points on a half period (f is pi-periodic)."""
    c2 = np.cos(np.pi * (np.arange(nodes) + 0.5) / nodes) ** 2
    num = 1.0 + eps3e[..., None] * c2
    den = k1[..., None] + k3e[..., None] * (0.5 * (1.0 + c2))
    return np.sqrt(num / den).mean(axis=-1)


def period_integral_frequency(
    k1: ArrayLike,
    k3: ArrayLike,
    eps3: ArrayLike,
    amplitude: ArrayLike,
    *,
    tol: float = 1e-13,
    max_nodes: int = 1 << 16,
) -> FrequencyResult:
    """Exact frequency ratio of eq. (38) for orbits of amplitude ``A`` (vectorised).

    Parameters
    ----------
    k1, k3, eps3 : array_like
        ``1 - eps_1 Omega^2``, ``eps_4 - eps_2 Omega^2`` and ``eps_3`` (see
        :class:`rotbeam.ConstantSpeedEquation`); broadcast with ``amplitude``.
    amplitude : array_like
        ``A`` = max |q| (tip deflection / l), >= 0.
    tol : float
        Relative agreement of two successive (doubled) rules that ends refinement.
    max_nodes : int
        Cap on the nodes per half period; points not converged by then get status
        ``"not_converged"`` (they lie within ~1e-6 of a separatrix).

    Returns
    -------
    FrequencyResult
        ``omega / omega_n`` per point with its status and the difference of the last
        two rules as error estimate.

    Examples
    --------
    >>> from rotbeam import constant_speed_equation
    >>> eq = constant_speed_equation("PM", 1, speed_ratio=1.0)
    >>> r = period_integral_frequency(eq.k1, eq.k3, eq.eps3, 0.0)
    >>> round(float(r.frequency_ratio[()]), 4)
    1.1789
    """
    k1, k3, eps3, a = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (k1, k3, eps3, amplitude))
    )
    if np.any(a < 0) or not np.all(np.isfinite(a)):
        raise InputError("amplitude: must be finite and >= 0 (tip deflection / l)")
    for name, x in (("k1", k1), ("k3", k3), ("eps3", eps3)):
        if not np.all(np.isfinite(x)):
            raise InputError(f"{name}: must be finite")
    tol = v.real("tol", tol, minimum=0.0)
    max_nodes = v.integer("max_nodes", max_nodes, minimum=16)
    status = orbit_status(k1, k3, eps3, a)
    good = status == OK
    freq = np.full(a.shape, np.nan)
    err = np.zeros(a.shape)
    k1g, k3e, e3e = k1[good], k3[good] * a[good] ** 2, eps3[good] * a[good] ** 2
    # Start small: for the paper's amplitudes 16 nodes already give ~1e-15.
    nodes = 8
    prev = _mean_inverse_sqrt(k1g, k3e, e3e, nodes)
    pending = np.arange(prev.size)
    values = prev.copy()
    errors = np.zeros(prev.size)
    while pending.size and nodes < max_nodes:
        nodes *= 2
        cur = _mean_inverse_sqrt(k1g[pending], k3e[pending], e3e[pending], nodes)
        change = np.abs(cur - prev[pending]) / cur
        values[pending], errors[pending] = cur, change
        prev[pending] = cur
        pending = pending[change > tol]
    good_idx = np.flatnonzero(good.ravel())
    if pending.size:
        log.warning(
            "period_integral_frequency: %d point(s) not converged at %d nodes (near a separatrix)",
            pending.size,
            nodes,
        )
        status.ravel()[good_idx[pending]] = NOT_CONVERGED
    freq.ravel()[good_idx] = 1.0 / values
    err.ravel()[good_idx] = errors
    freq[status != OK] = np.nan
    return FrequencyResult(freq, status, "exact", err, nodes)
