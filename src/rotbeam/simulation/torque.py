r"""Hub torque profiles for the spin-up.

The default is the smooth pulse

.. math:: T(t) = T_0 \sin^2(\pi t / \tau) \quad (0 \le t < \tau), \qquad T = 0 \text{ after},

whose angular impulse is :math:`T_0 \tau / 2`. It starts and ends with zero torque
and zero torque rate, so the hub acceleration (which drives the beam through
:math:`\beta_3`) is continuous. It runs inside the compiled integrator.

Any Python callable ``torque(t) -> N m`` is accepted too (zero from ``torque_end``
on); it cannot run inside the Numba kernel, so such runs use the slower SciPy
path (:mod:`rotbeam.simulation._python`), about a hundred times slower.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from .options import DEFAULT_PULSE_PERIODS

__all__ = ["SineSquaredPulse", "TorqueFunction", "default_pulse_duration"]

TorqueFunction = Callable[[float], float]
"""A user torque: time (s) -> hub torque (N m)."""


@dataclass(frozen=True)
class SineSquaredPulse:
    """``T(t) = amplitude * sin^2(pi t / duration)`` on ``[0, duration)``, zero after.

    Parameters
    ----------
    amplitude : float
        Peak torque ``T_0`` (N m).
    duration : float
        Pulse duration ``tau`` (s), > 0.
    """

    amplitude: float
    duration: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", v.real("amplitude", self.amplitude))
        object.__setattr__(self, "duration", v.real("pulse_duration", self.duration, minimum=0.0))

    @property
    def impulse(self) -> float:
        """Angular impulse ``T_0 tau / 2`` (N m s)."""
        return 0.5 * self.amplitude * self.duration

    def __call__(self, t):
        """Torque (N m) at time ``t`` (s); arrays broadcast."""
        t = np.asarray(t, dtype=float)
        on = (t >= 0.0) & (t < self.duration)
        out = np.where(on, self.amplitude * np.sin(math.pi * t / self.duration) ** 2, 0.0)
        return float(out) if out.ndim == 0 else out


def default_pulse_duration(omega_n: float, periods: float = DEFAULT_PULSE_PERIODS) -> float:
    """The default spin-up pulse duration.

    Parameters
    ----------
    omega_n : float
        Nonrotating natural frequency of the mode (rad/s).
    periods : float
        Nonrotating periods the pulse lasts.

    Returns
    -------
    float
        ``periods * 2 pi / omega_n`` (s).
    """
    return periods * 2.0 * math.pi / omega_n
