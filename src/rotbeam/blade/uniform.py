"""The uniform beam every blade has: the scalars the models are made dimensionless with.

The paper's model (Fig. 1) is a uniform beam of length ``l``, flexural rigidity ``EI`` and
mass per length ``rho`` on a hub of radius ``R_H``, mass ``M_H`` and inertia ``I_H``. A
real blade has the same scalars as a *reference beam*: its length, the span mean of its
edgewise stiffness ``EI_ref`` (only ``beta^2 beta_5`` is physical, so the choice cancels),
its mean mass per length ``m_b / L``, its hub. For the uniform beam they are the beam's
own values, exactly. :class:`ReferenceBeam` gives every :class:`~rotbeam.blade.Blade`
these scalars and the paper's derived scales (``delta``, ``beta^2``, ``m_b l^2``), so an
analysis reads them from any blade alike.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ReferenceBeam"]


class ReferenceBeam:
    """Mixin of :class:`~rotbeam.blade.Blade`: the reference uniform beam's scalars.

    Reads the blade's fields ``span``, ``length``, ``mass_per_length``,
    ``edge_stiffness``, ``axial_stiffness``, ``hub_radius``, ``hub_mass``, ``hub_inertia``.
    """

    span: np.ndarray
    length: float
    mass_per_length: np.ndarray
    edge_stiffness: np.ndarray
    axial_stiffness: np.ndarray | None
    hub_radius: float
    hub_mass: float
    hub_inertia: float | None

    @property
    def mass(self) -> float:
        """Blade mass ``m_b = int m ds`` (kg), exact for linear variation (trapezoid)."""
        return self.mean_mass_per_length * self.length

    @property
    def beam_mass(self) -> float:
        """``m_b`` (kg): the paper's name for :attr:`mass`."""
        return self.mass

    @property
    def flexural_rigidity(self) -> float:
        """``EI_ref`` (N m^2): the span mean of the edgewise stiffness; the uniform beam's
        ``EI`` itself."""
        return float(np.trapezoid(self.edge_stiffness, self.span))

    @property
    def mean_mass_per_length(self) -> float:
        """``m_b / L`` (kg/m), the span mean of the mass per length: the uniform beam's
        ``rho`` itself."""
        return float(np.trapezoid(self.mass_per_length, self.span))

    @property
    def axial_rigidity(self) -> float | None:
        """Span mean of ``EA`` (N), or ``None`` when the blade gives none."""
        if self.axial_stiffness is None:
            return None
        return float(np.trapezoid(self.axial_stiffness, self.span))

    @property
    def hub_inertia_value(self) -> float:
        """``I_H`` (kg m^2): the given value, or a uniform disc's ``M_H R_H^2 / 2``."""
        if self.hub_inertia is not None:
            return self.hub_inertia
        return 0.5 * self.hub_mass * self.hub_radius**2

    @property
    def delta(self) -> float:
        """Hub radius ratio ``R_H / L`` (-)."""
        return self.hub_radius / self.length

    @property
    def beta_squared(self) -> float:
        """``beta^2 = EI_ref / (m_b/L L^4)`` (s^-2), paper eq. (11)."""
        return self.flexural_rigidity / (self.mean_mass_per_length * self.length**4)

    @property
    def inertia_scale(self) -> float:
        """``m_b L^2`` (kg m^2): the Lagrangians are written in units of half this."""
        return self.mass * self.length**2

    def beam_parameters(self) -> dict[str, Any]:
        """The reference beam as the beam file's scalars (SI units).

        Returns
        -------
        dict
            ``length, flexural_rigidity, mass_per_length, hub_radius, hub_mass,
            hub_inertia`` and, when given, ``axial_stiffness``: what
            :meth:`~rotbeam.blade.Blade.uniform` takes to build the same beam.
        """
        out: dict[str, Any] = {
            "length": self.length,
            "flexural_rigidity": self.flexural_rigidity,
            "mass_per_length": self.mean_mass_per_length,
            "hub_radius": self.hub_radius,
            "hub_mass": self.hub_mass,
            "hub_inertia": self.hub_inertia,
        }
        if self.axial_rigidity is not None:
            out["axial_stiffness"] = self.axial_rigidity
        return out

    def beam_record(self) -> dict[str, Any]:
        """:meth:`beam_parameters` with every key, ``axial_stiffness`` ``None`` when not
        given: the beam as the summaries of the paper run and the reference record it.

        Returns
        -------
        dict
            The seven scalars of the beam file.
        """
        return {**self.beam_parameters(), "axial_stiffness": self.axial_rigidity}
