"""Scales: the models' ratios in physical units and back, converted in one place.

Every model works in ratios: speed ``Omega = theta_dot / omega_n``, frequency
``omega / omega_n``, amplitude ``A`` = tip deflection / ``L`` (the paper's). A blade
engineer thinks in rpm, Hz and metres. :class:`Scales` holds the two numbers that relate
them, the reference mode's nonrotating frequency ``omega_n`` (rad/s) and the beam length
``L`` (m), and is the one place that converts; results that carry both forms get the
physical one from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from ..modes.rotating import RPM

__all__ = ["Scales"]

X = TypeVar("X", float, np.ndarray)
"""A float, or an array of floats, returned as it came."""


@dataclass(frozen=True)
class Scales:
    """The physical scales of a model: reference frequency and length.

    Parameters
    ----------
    omega_n : float
        Nonrotating natural frequency of the reference mode (rad/s), > 0: speeds and
        frequencies are ratios to it.
    length : float
        Beam length ``L`` (m), > 0: amplitudes are tip deflections over it.

    Examples
    --------
    >>> s = Scales(omega_n=2.0 * math.pi, length=10.0)   # a 1 Hz mode of a 10 m beam
    >>> s.rpm(0.5), s.hz(1.2), s.tip_deflection_m(0.05)
    (30.0, 1.2, 0.5)
    """

    omega_n: float
    length: float

    @property
    def natural_frequency_hz(self) -> float:
        """``omega_n / 2 pi`` (Hz)."""
        return self.omega_n / (2.0 * math.pi)

    def speed_ratio(self, rpm: X) -> X:
        """``Omega = theta_dot / omega_n`` of a rotor speed.

        Parameters
        ----------
        rpm : float or array_like
            Rotor speed (rpm).

        Returns
        -------
        float or ndarray
            ``Omega`` (-).
        """
        return _same(rpm, np.asarray(rpm, dtype=float) * RPM / self.omega_n)

    def rpm(self, speed_ratio: X) -> X:
        """Rotor speed of a speed ratio.

        Parameters
        ----------
        speed_ratio : float or array_like
            ``Omega = theta_dot / omega_n`` (-).

        Returns
        -------
        float or ndarray
            Rotor speed (rpm).
        """
        return _same(speed_ratio, np.asarray(speed_ratio, dtype=float) * self.omega_n / RPM)

    def theta_dot(self, speed_ratio: X) -> X:
        """Hub speed of a speed ratio.

        Parameters
        ----------
        speed_ratio : float or array_like
            ``Omega`` (-).

        Returns
        -------
        float or ndarray
            ``theta_dot`` (rad/s).
        """
        return _same(speed_ratio, np.asarray(speed_ratio, dtype=float) * self.omega_n)

    def hz(self, frequency_ratio: X) -> X:
        """Frequency of a frequency ratio.

        Parameters
        ----------
        frequency_ratio : float or array_like
            ``omega / omega_n`` (-); NaN stays NaN.

        Returns
        -------
        float or ndarray
            Frequency (Hz).
        """
        r = np.asarray(frequency_ratio, dtype=float)
        return _same(frequency_ratio, r * self.natural_frequency_hz)

    def frequency_ratio(self, hz: X) -> X:
        """Frequency ratio of a frequency.

        Parameters
        ----------
        hz : float or array_like
            Frequency (Hz).

        Returns
        -------
        float or ndarray
            ``omega / omega_n`` (-).
        """
        return _same(hz, np.asarray(hz, dtype=float) / self.natural_frequency_hz)

    def amplitude(self, tip_deflection_m: X) -> X:
        """The models' amplitude of a tip deflection.

        Parameters
        ----------
        tip_deflection_m : float or array_like
            Tip deflection (m).

        Returns
        -------
        float or ndarray
            ``A`` = tip deflection / ``L`` (-).
        """
        return _same(tip_deflection_m, np.asarray(tip_deflection_m, dtype=float) / self.length)

    def tip_deflection_m(self, amplitude: X) -> X:
        """Tip deflection of an amplitude.

        Parameters
        ----------
        amplitude : float or array_like
            ``A`` = tip deflection / ``L`` (-).

        Returns
        -------
        float or ndarray
            Tip deflection (m).
        """
        return _same(amplitude, np.asarray(amplitude, dtype=float) * self.length)


def _same(like: Any, value: np.ndarray) -> Any:
    """A float for a scalar input, an array otherwise."""
    return float(value) if np.ndim(like) == 0 else value
