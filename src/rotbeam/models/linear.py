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
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..limits import MAX_SPEED_RATIO
from .nmode import multimode_model, speed_lambda
from .single import HubBeamModel
from .variants import Variant

__all__ = [
    "LinearFrequencies",
    "MultiModeLinear",
    "critical_speed_ratio",
    "linear_frequencies",
    "linear_mode_shape",
    "multimode_linear_frequencies",
]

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


@dataclass(frozen=True)
class MultiModeLinear:
    """Linear frequencies of an N-mode model about steady spin (held hub speed).

    Parameters
    ----------
    model : str
        Variant name.
    n_modes, mode : int
        Modes in the basis; the mode whose ``omega_n`` measures the speed.
    speed_ratio : ndarray
        ``Omega = theta_dot / omega_{n,mode}`` (-), shape ``(n_speeds,)``.
    frequency_squared_ratio : ndarray
        ``(omega_j / omega_{n,j})^2``, shape ``(n_speeds, n_modes)``: eigenvalue
        ``j`` (ascending) over the *j-th* nonrotating frequency squared;
        ``<= 0`` where that eigenvalue is statically unstable.
    hub : {"held", "free"}
        Hub speed held, or hub free with its angular momentum conserved.
    """

    model: str
    n_modes: int
    mode: int
    speed_ratio: np.ndarray
    frequency_squared_ratio: np.ndarray
    hub: str = "held"

    @property
    def stable(self) -> np.ndarray:
        """Boolean ``(n_speeds, n_modes)``: eigenvalue positive."""
        return self.frequency_squared_ratio > 0.0

    @property
    def frequency_ratio(self) -> np.ndarray:
        """``omega_j / omega_{n,j}``; 0 where unstable (check :attr:`stable`)."""
        return np.sqrt(np.maximum(self.frequency_squared_ratio, 0.0))

    def points(self, mode: int | None = None) -> list[dict]:
        """JSON-ready per-speed records of one mode.

        Parameters
        ----------
        mode : int, optional
            Which eigenvalue (1-based); default :attr:`mode`.

        Returns
        -------
        list of dict
            ``{"speed_ratio", "frequency_ratio", "stable"}`` per speed; the ratio is
            ``None`` where unstable.
        """
        j = (self.mode if mode is None else mode) - 1
        return [
            {
                "speed_ratio": float(s),
                "frequency_ratio": (float(math.sqrt(r)) if r > 0 else None),
                "stable": bool(r > 0),
            }
            for s, r in zip(self.speed_ratio, self.frequency_squared_ratio[:, j])
        ]


def multimode_linear_frequencies(
    model: str | Variant,
    n_modes: int,
    speed_ratios: Sequence[float] | np.ndarray,
    *,
    mode: int = 1,
    beam: Blade = TABLE2,
    hub: str = "held",
) -> MultiModeLinear:
    r"""Eigenfrequencies of the linearised N-mode system about steady spin.

    Solves :math:`(\beta_5 - \lambda^2 C^{(2)})x = \mu^2 M x`,
    ``lambda = Omega k_mode^2``, and returns ``mu_j^2 / k_j^4``; ``M = beta4``
    with the hub speed held (eq. 37 with N modes), ``M = beta4 - beta3 beta3^T /
    (4 beta1)`` with the hub free after a spin-up (eq. 36 linearised, the hub
    angle eliminated through the angular momentum).

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"}
        The axial-shortening model.
    n_modes : int
        Cantilever modes in the basis.
    speed_ratios : array_like
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    mode : int, keyword-only
        Mode whose nonrotating frequency measures the speed (the CLI's ``--mode``).
    beam : Blade
        Beam and hub; default the paper's Table 2.
    hub : {"held", "free"}, keyword-only
        Hub speed held, or hub free (angular momentum conserved).

    Returns
    -------
    MultiModeLinear
        ``(omega_j / omega_{n,j})^2`` per speed and eigenvalue.

    Examples
    --------
    >>> r = multimode_linear_frequencies("PM", 8, [1.0], mode=2)
    >>> r.points()[0]["stable"], round(r.points()[0]["frequency_ratio"], 4)
    (True, 2.7189)
    """
    mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
    m = multimode_model(model, n_modes, beam)
    speeds = np.atleast_1d(np.asarray(speed_ratios, dtype=float))
    k4 = m.coefficients.k**4
    out = np.empty((speeds.size, m.n_modes))
    for s, om in enumerate(speeds):
        mass, stiff = m.linear_matrices(speed_lambda(mode, om), hub=hub)
        out[s] = scipy.linalg.eigh(stiff, mass, eigvals_only=True) / k4
    return MultiModeLinear(m.variant.name, m.n_modes, mode, speeds, out, hub)


def linear_mode_shape(
    model: str | Variant, n_modes: int, mode: int, speed_ratio: float, beam: Blade = TABLE2
) -> np.ndarray:
    """Modal coordinates of linear mode ``mode`` about steady spin, tip value 1.

    Since every ``phi_i(1) = 1``, the tip deflection is ``sum(x)``; the vector is
    scaled so that it is 1.

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    n_modes : int
        Cantilever modes in the basis.
    mode : int
        Which linear mode (1-based, ascending frequency).
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_{n,mode}`` (-).
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    ndarray, shape (n_modes,)
        Modal coordinates, summing to 1.
    """
    mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
    m = multimode_model(model, n_modes, beam)
    mass, stiff = m.linear_matrices(speed_lambda(mode, speed_ratio))
    _, vec = scipy.linalg.eigh(stiff, mass)
    x = vec[:, mode - 1]
    return x / x.sum()
