r"""N assumed modes: the generalized Lagrangian with tensor coefficients, at any hub speed.

With :math:`v = l\sum_i \phi_i(\zeta) q_i` and the shortening
:math:`u/l = \tfrac12 q_iq_jG_{ij} + \tfrac18 q_iq_jq_kq_lH_{ijkl}`,
:math:`G_{ij}(\zeta) = \int_0^\zeta\phi_i'\phi_j'`,
:math:`H_{ijkl}(\zeta) = \int_0^\zeta\phi_i'\phi_j'\phi_k'\phi_l'`, the single-mode
Lagrangian of :mod:`rotbeam.models.single` becomes (units ``m_b l^2/2``, summation)

.. math::
    L = a(q)\dot\theta^2 + \dot\theta\, b_i(q)\dot q_i + \dot q_i M_{ik}(q)\dot q_k - V(q),

    a = \beta_1 + C^{(2)}_{ij}q_iq_j + C^{(4)}_{ijkl}q_iq_jq_kq_l,\quad
    C^{(2)} = \beta_2 - \beta_7 - \beta_9,\quad C^{(4)} = \beta_{10} - \beta_8 - \beta_{11},

    b_i = \beta_{3,i} + \beta_{12,ijk}q_jq_k,\quad
    M_{ik} = \beta_{4,ik} + \beta_{13,ijkl}q_jq_l,\quad
    V = \beta^2(\beta_{5,ij}q_iq_j + \beta_{6,ijkl}q_iq_jq_kq_l),

each tensor named after the beta it generalises (:mod:`rotbeam.coefficients.tensors`), so a
variant of Table 1 zeroes the same names here as in the single-mode model. At held speed
``theta_dot = lambda beta`` and time ``tau = beta t`` Lagrange's equations are

.. math::
    2M\ddot q + \lambda(J - J^T)\dot q + (2\partial_jM_{ik} - \partial_iM_{jk})
    \dot q_j\dot q_k - \lambda^2\nabla a + \nabla V/\beta^2 = 0,\quad
    J_{ij} = \partial b_i/\partial q_j,

linearised: :math:`\beta_4\ddot q + (\beta_5 - \lambda^2 C^{(2)})q = 0`.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..coefficients.tensors import (
    MultiModeCoefficients,
    map_tensors,
    multimode_coefficients,
    symmetric_part,
)
from ..errors import InputError
from ..modes.cantilever import cantilever_mode
from .equations import PolynomialSystem, held_speed_system
from .scales import Scales
from .single import rest_basis
from .variants import Variant, variant

__all__ = ["MultiModeModel", "multimode_model", "speed_lambda"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MultiModeModel:
    """One variant of Table 1 with ``n_modes`` modes: the tensors it keeps.

    Parameters
    ----------
    variant : Variant
        The axial-shortening model.
    coefficients : MultiModeCoefficients
        The effective tensors: those the variant drops are zero.
    beam : Blade
        Beam and hub.
    """

    variant: Variant
    coefficients: MultiModeCoefficients
    beam: Blade

    @property
    def n_modes(self) -> int:
        return self.coefficients.n_modes

    def scales(self, mode: int = 1) -> Scales:
        """Mode ``mode``'s ``omega_n`` and the beam's length: ratios to rpm, Hz and metres.

        Parameters
        ----------
        mode : int
            The basis mode whose nonrotating frequency measures speeds and frequencies.

        Returns
        -------
        Scales
            ``omega_n = k_mode^2 beta`` (rad/s) and ``L`` (m).
        """
        c = self.coefficients
        return Scales(float(c.k[mode - 1]) ** 2 * math.sqrt(c.beta_squared), self.beam.length)

    @property
    def c2(self) -> np.ndarray:
        """``beta2 - beta7 - beta9``: the theta_dot^2 q q coefficient of L."""
        c = self.coefficients
        return c["beta2"] - c["beta7"] - c["beta9"]

    @property
    def c4(self) -> np.ndarray:
        """``beta10 - beta8 - beta11`` (fully symmetrised)."""
        c = self.coefficients
        return symmetric_part(c["beta10"] - c["beta8"] - c["beta11"], (0, 1, 2, 3))

    def linear_matrices(self, lam: float, *, hub: str = "held") -> tuple[np.ndarray, np.ndarray]:
        """Mass and stiffness ``beta5 - lambda^2 C2`` about steady spin.

        Held hub speed: mass ``beta4``. Free hub (angular momentum conserved,
        ``2 beta1 dtheta_dot + beta3 . q_dot = 0`` eliminates the hub): mass
        ``beta4 - beta3 beta3^T / (4 beta1)``, the N-mode form of
        :func:`rotbeam.linear_frequencies` with ``hub="free"``.

        Parameters
        ----------
        lam : float
            ``lambda = theta_dot / beta`` (-).
        hub : {"held", "free"}
            Hub speed held or hub free.

        Returns
        -------
        mass : ndarray
            Shape ``(n, n)``.
        stiffness : ndarray
            ``beta5 - lambda^2 C2``, shape ``(n, n)``.
        """
        c = self.coefficients
        stiff = c["beta5"] - lam**2 * self.c2
        if hub == "held":
            return c["beta4"], stiff
        if hub == "free":
            b3 = np.asarray(c["beta3"])
            return c["beta4"] - np.outer(b3, b3) / (4.0 * c.beta1), stiff
        raise InputError(f"hub: must be 'held' or 'free', got {hub!r}")

    def held_speed(
        self,
        speed_ratio: float,
        *,
        mode: int = 1,
        force: np.ndarray | float = 0.0,
        damping: float = 0.0,
    ) -> PolynomialSystem:
        """The model at a held hub speed: the polynomial oscillator every analysis solves.

        Parameters
        ----------
        speed_ratio : float
            ``Omega = theta_dot / omega_{n,mode}`` (-).
        mode : int
            The mode whose nonrotating frequency measures speed, time and frequency.
        force : array_like or float
            Generalised force amplitudes (eq. 40 units; a scalar is put on ``mode``).
        damping : float
            Modal viscous damping ratio.

        Returns
        -------
        PolynomialSystem
            See :func:`rotbeam.models.equations.held_speed_system`.
        """
        return held_speed_system(self, speed_ratio, mode=mode, force=force, damping=damping)


def multimode_model(
    model: str | Variant = "PM", n_modes: int = 4, beam: Blade | Any = TABLE2
) -> MultiModeModel:
    """The ``n_modes`` model of variant ``model``, Table 1 applied to the tensors.

    ``beam`` is the uniform beam (cantilever modes) or a coefficient source
    (:class:`rotbeam.models.single.CoefficientSource`, e.g. a blade's modal basis) whose
    ``tensors(n_modes)`` are the tensors by name and ``coefficients(i)`` mode ``i``'s
    betas (for ``k_i`` and ``beta_1``).

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    n_modes : int
        Modes in the basis.
    beam : Blade or CoefficientSource
        The uniform beam and hub (default the paper's Table 2), or a coefficient source.

    Returns
    -------
    MultiModeModel
        The model with its effective tensors.

    Examples
    --------
    >>> m = multimode_model("PM", 1)
    >>> round(float(m.c2[0, 0]), 5)   # beta_2 - beta_7 = 0.25 - 0.34742
    -0.09742
    """
    var = variant(model)
    if isinstance(beam, Blade) and not beam.is_uniform:
        beam = rest_basis(beam, n_modes)
    if isinstance(beam, Blade):
        c = multimode_coefficients(n_modes, beam)
    else:
        single = [beam.coefficients(i) for i in range(1, n_modes + 1)]
        scales = beam.reference_beam
        c = MultiModeCoefficients(
            n_modes,
            np.array([x.k for x in single]),
            scales.delta,
            scales.beta_squared,
            single[0].beta1,
            beam.tensors(n_modes),
        )
        beam = scales
    tensors = map_tensors(
        c.tensors, lambda name, t: np.zeros_like(t) if name in var.vanishing else t
    )
    eff = MultiModeCoefficients(c.n_modes, c.k, c.delta, c.beta_squared, c.beta1, tensors)
    return MultiModeModel(var, eff, beam)


def speed_lambda(mode: int, speed_ratio: float) -> float:
    """``lambda = theta_dot / beta = Omega k_mode^2``, with ``Omega`` in ``omega_{n,mode}``.

    Parameters
    ----------
    mode : int
        The mode whose nonrotating frequency measures the speed.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).

    Returns
    -------
    float
        ``lambda`` (-).
    """
    return float(speed_ratio) * cantilever_mode(mode).k ** 2
