r"""Where the blade's beam model stops describing the blade: short modes and fast rotors.

**Shear and rotary inertia.** The finite-element model (:mod:`rotbeam.modes.fem`) is an
Euler-Bernoulli beam: no shear deformation, and rotary inertia only as far as the blade
file's section inertias go (the pyBmodes decks carry placeholders of a few millimetres'
radius of gyration). For a mode of wavenumber :math:`k` on a section of radius of
gyration :math:`r`, Timoshenko's beam lies below Euler-Bernoulli's by about
:math:`\tfrac12 (1 + E/\kappa G)\,(k r)^2`, i.e. :math:`2 (k r)^2` with
:math:`E/\kappa G = 3` (an isotropic section: :math:`E/G = 2.6`, :math:`\kappa = 0.85`;
the rule :data:`~rotbeam.limits.MAX_MODE` states for the uniform beam). The radius of
gyration follows from the bending stiffness and the mass,
:math:`r^2 = EI / (m\,c^2)` with the specific modulus :math:`c^2 = E/\rho` =
:data:`SPECIFIC_MODULUS` (steel, aluminium and glass-fibre laminates all lie near it), so
no section dimension is needed. :func:`mode_validity` evaluates, from each mode's shape,

.. math::
    (k r)^2 \approx \frac{\int (EI_f\,u_f'^2 + EI_e\,u_e'^2)\,ds}
    {c^2 \int m\,(w^2 + v^2)\,ds},

the ratio of the section-rotation energy such sections would carry to the translational
one, and flags the modes whose estimated correction :math:`2 (k r)^2` exceeds
:data:`SHEAR_LIMIT`. Composite sections, with lower shear moduli, lie above the estimate.

**Speed.** Beyond :data:`~rotbeam.limits.MAX_SPEED_RATIO` times the first
nonrotating frequency no model here says anything physical (the limit the paper's
uniform beam has, for the same reason): :func:`speed_limit_rpm`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..limits import MAX_SPEED_RATIO
from .rotating import RPM, BladeModes

__all__ = [
    "SHEAR_FACTOR",
    "SHEAR_LIMIT",
    "SPECIFIC_MODULUS",
    "ModeValidity",
    "check_speed",
    "mode_validity",
    "speed_limit_rpm",
]

SHEAR_FACTOR = 2.0
"""Relative frequency correction per unit ``(k r)^2``: ``(1 + E / kappa G) / 2`` with
``E / kappa G = 3`` (module docstring)."""

SPECIFIC_MODULUS = 2.5e7
"""``c^2 = E / rho`` (m^2/s^2) of the sections' material: steel 2.7e7, aluminium 2.6e7,
glass-fibre laminate about 2.3e7 (45 GPa, 1900 kg/m^3)."""

SHEAR_LIMIT = 0.01
"""Estimated shear correction (-) above which a mode is outside the beam model (1 %, the
limit :data:`~rotbeam.limits.MAX_MODE` uses for the uniform beam)."""


@dataclass(frozen=True)
class ModeValidity:
    """Whether one mode lies inside the beam model.

    Parameters
    ----------
    mode : str
        Its label.
    frequency_hz : float
        Its frequency (Hz).
    kr2 : float
        ``(k r)^2`` of the mode (-), module docstring.
    shear_estimate : float
        ``SHEAR_FACTOR * kr2``: the estimated relative frequency drop from shear and
        rotary inertia, which the model leaves out (-).
    within_model : bool
        ``shear_estimate <= SHEAR_LIMIT``.
    """

    mode: str
    frequency_hz: float
    kr2: float
    shear_estimate: float
    within_model: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record (the shear estimate in %).

        Returns
        -------
        dict
            ``mode``, ``frequency_hz``, ``kr2``, ``shear_estimate_percent``,
            ``within_model``.
        """
        return {
            "mode": self.mode,
            "frequency_hz": self.frequency_hz,
            "kr2": self.kr2,
            "shear_estimate_percent": 100.0 * self.shear_estimate,
            "within_model": self.within_model,
        }


def mode_validity(modes: BladeModes) -> list[ModeValidity]:
    """The estimated shear and rotary-inertia correction of each mode (module docstring).

    Parameters
    ----------
    modes : BladeModes
        Modes of a blade (any scaling of the vectors).

    Returns
    -------
    list of ModeValidity
        One per mode.
    """
    blade = modes.blade
    q = modes.quadrature()
    length = blade.length
    u = modes.shape(q.zeta)  # (mode, 2, point): w, v
    du = modes.shape(q.zeta, derivative=1) / length  # per metre of span
    theta = np.radians(blade.at(q.zeta, "twist") + blade.pitch)
    c, s = np.cos(theta), np.sin(theta)
    slope_f = du[:, 0] * c + du[:, 1] * s
    slope_e = du[:, 1] * c - du[:, 0] * s
    ef, ee = blade.at(q.zeta, "flap_stiffness"), blade.at(q.zeta, "edge_stiffness")
    m = blade.at(q.zeta, "mass_per_length")
    rotation = (ef * slope_f**2 + ee * slope_e**2) @ q.weights / SPECIFIC_MODULUS
    translation = ((u[:, 0] ** 2 + u[:, 1] ** 2) * m) @ q.weights
    out = []
    for label, f, rot, tr in zip(modes.labels, modes.frequencies_hz, rotation, translation):
        kr2 = float(rot / tr) if tr > 0 else 0.0
        shear = SHEAR_FACTOR * kr2
        out.append(ModeValidity(label, float(f), kr2, shear, shear <= SHEAR_LIMIT))
    return out


def speed_limit_rpm(first_rest_hz: float) -> float:
    """The highest rotor speed the models describe (rpm).

    Parameters
    ----------
    first_rest_hz : float
        The blade's first nonrotating frequency (Hz).

    Returns
    -------
    float
        ``MAX_SPEED_RATIO`` times it, in rpm.
    """
    return MAX_SPEED_RATIO * 2.0 * math.pi * first_rest_hz / RPM


def check_speed(rpm: float, first_rest_hz: float) -> float:
    """``rpm`` if it is within :func:`speed_limit_rpm`, else :class:`InputError`.

    Parameters
    ----------
    rpm : float
        Rotor speed (rpm).
    first_rest_hz : float
        The blade's first nonrotating frequency (Hz).

    Returns
    -------
    float
        ``rpm``.

    Raises
    ------
    InputError
        One line naming the range in rpm and why.
    """
    top = speed_limit_rpm(first_rest_hz)
    if rpm > top:
        raise InputError(
            f"rpm: must be in [0, {top:.4g}] rpm for this blade ({MAX_SPEED_RATIO:g} times its "
            f"first nonrotating frequency, {first_rest_hz:.4g} Hz: beyond it centrifugal "
            f"stiffening outweighs bending ~{MAX_SPEED_RATIO**2:.0f} times and the beam "
            f"model describes no real blade), got {rpm:g}"
        )
    return rpm
