r"""Linear natural frequencies versus hub speed, held and free hub.

Held hub speed (eq. 37 linearised): :math:`(\omega/\omega_n)^2 = 1 - \varepsilon_1\Omega^2`.

Free hub (eq. 36 linearised about steady spin :math:`\dot\theta = \Omega\omega_n`,
:math:`q = 0`, with :math:`\ddot\theta` eliminated through angular momentum):

.. math:: \Big(2\beta_4 - \frac{\beta_3^2}{2\beta_1}\Big)\ddot q
          + 2(\beta^2\beta_5 - c_2\dot\theta^2) q = 0.

Both are returned as the *squared* frequency ratio, which stays finite and
meaningful beyond the critical speed (negative: static divergence), so an
unstable point is a result, never a NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .limits import MAX_SPEED_RATIO
from .models import HubBeamModel

__all__ = ["LinearFrequencies", "linear_frequencies", "critical_speed_ratio"]

Hub = Literal["held", "free"]


@dataclass(frozen=True)
class LinearFrequencies:
    """Linear frequencies of one mode over speed ratios.

    Parameters
    ----------
    model : str
        Variant name.
    mode : int
        Mode index.
    hub : {"held", "free"}
        Held hub speed (eq. 37) or free hub after the torque (coupled eq. 36).
    speed_ratio : ndarray
        ``Omega = theta_dot / omega_n`` (-).
    frequency_squared_ratio : ndarray
        ``(omega / omega_n)^2`` (-); <= 0 where the straight beam is statically unstable.
    critical_speed_ratio : float or None
        Speed ratio where the linear stiffness vanishes; ``None`` if it never does.
    """

    model: str
    mode: int
    hub: Hub
    speed_ratio: np.ndarray
    frequency_squared_ratio: np.ndarray
    critical_speed_ratio: float | None

    @property
    def stable(self) -> np.ndarray:
        """True where the straight configuration is stable (positive stiffness)."""
        return self.frequency_squared_ratio > 0.0

    @property
    def frequency_ratio(self) -> list[float | None]:
        """``omega / omega_n`` per speed, ``None`` where statically unstable."""
        return [math.sqrt(x) if x > 0 else None for x in self.frequency_squared_ratio]

    def points(self) -> list[dict]:
        """One JSON-ready record per speed.

        Returns
        -------
        list of dict
            ``{"speed_ratio", "frequency_ratio", "stable"}`` per speed; the frequency
            ratio is ``None`` where the beam is statically unstable.
        """
        return [
            {"speed_ratio": float(s), "frequency_ratio": f, "stable": bool(st)}
            for s, f, st in zip(self.speed_ratio, self.frequency_ratio, self.stable)
        ]


def critical_speed_ratio(model: HubBeamModel) -> float | None:
    """``Omega`` at which ``k_1 = 1 - eps_1 Omega^2`` vanishes (eq. 39).

    The same for the held and the free hub: the free hub only changes the mass.

    Parameters
    ----------
    model : HubBeamModel
        From :func:`rotbeam.hub_beam_model`.

    Returns
    -------
    float or None
        The critical speed ratio (-); ``None`` if centrifugal stiffening never
        cancels the bending stiffness (``eps_1 <= 0``). CM has exactly 1.
    """
    eps1 = model.constant_speed().eps1
    return 1.0 / math.sqrt(eps1) if eps1 > 0 else None


def linear_frequencies(
    model: HubBeamModel, speed_ratio: ArrayLike, *, hub: Hub = "held"
) -> LinearFrequencies:
    """Linear frequency ratio ``omega/omega_n`` of ``model`` at each speed ratio.

    Parameters
    ----------
    model : HubBeamModel
        From :func:`rotbeam.hub_beam_model`.
    speed_ratio : array_like
        ``Omega = theta_dot / omega_n`` (-), in ``[0, MAX_SPEED_RATIO]``
        (:data:`rotbeam.limits.MAX_SPEED_RATIO`).
    hub : {"held", "free"}
        ``"held"``: hub speed prescribed (eq. 37); ``"free"``: hub free after the
        spin-up, angular momentum conserved (eq. 36 linearised with
        theta_ddot eliminated; docs/theory.md, "Free hub versus held speed").

    Returns
    -------
    LinearFrequencies
        ``(omega / omega_n)^2`` per speed and the critical speed ratio.
    """
    omega = np.atleast_1d(np.asarray(speed_ratio, dtype=float))
    bad = ~((omega >= 0.0) & (omega <= MAX_SPEED_RATIO))  # also catches NaN
    if bad.any():
        raise InputError(f"speed_ratio: must be in [0, {MAX_SPEED_RATIO:g}], got {omega[bad][0]:g}")
    k1 = 1.0 - model.constant_speed().eps1 * omega**2
    if hub == "held":
        ratio2 = k1
    elif hub == "free":
        c = model.coefficients
        reduced_mass = 2.0 * c.beta4 - c.beta3**2 / (2.0 * c.beta1)
        ratio2 = k1 * (2.0 * c.beta4 / reduced_mass)
    else:
        raise InputError(f"hub: must be 'held' or 'free', got {hub!r}")
    return LinearFrequencies(
        model.variant.name, model.coefficients.mode, hub, omega, ratio2, critical_speed_ratio(model)
    )
