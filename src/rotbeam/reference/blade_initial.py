r"""Initial state of the blade reference: spinning, stretched, deflected, at rest in the
rotating frame (the blade counterpart of :mod:`rotbeam.reference.initial`).

Deflection ``d(s) = A phi(s/L)`` along the run's direction (``phi`` the rotor-plane
blade's linear mode component, tip value 1); positions along the blade
``x(s) = R_H + int_0^s sqrt((1 + eps)^2 - d'^2)``, ``eps = T/EA`` the steady strain of the
straight spinning blade, so the deflection adds no stretch; velocities the rigid
rotation ``Omega e_z x r`` of positions and slopes.
"""

from __future__ import annotations

import numpy as np

from ..blade.description import Blade
from ..errors import InputError
from ..modes.rotating import BladeModes

__all__ = ["initial_state", "tension"]


def tension(blade: Blade, speed: float, s: np.ndarray, stretch: np.ndarray) -> np.ndarray:
    """Centrifugal tension ``T(s)`` (N) on the grid ``s`` (m) of the stretched blade."""
    from scipy.integrate import cumulative_trapezoid

    m = np.interp(s / blade.length, blade.span, blade.mass_per_length)
    f = m * (blade.hub_radius + s + stretch)
    from_root = cumulative_trapezoid(f, s, initial=0.0)
    tip = blade.tip_mass * (blade.hub_radius + blade.length + stretch[-1])
    return speed**2 * (from_root[-1] - from_root + tip)


def initial_state(
    blade: Blade,
    modes: BladeModes,
    index: int,
    direction: str,
    *,
    elements: int,
    tip_deflection: float,
    speed: float,
    axial_stiffness: float,
) -> tuple[np.ndarray, np.ndarray, float]:
    r"""Nodal coordinates and velocities at release (stretched, deflected, at rest in
    the rotating frame), and the root strain.

    Deflection ``d(s) = A phi(s/L)`` (``phi`` the mode's component along the direction,
    tip value 1); ``x(s) = R_H + int_0^s sqrt((1 + eps)^2 - d'^2)`` with the steady strain
    ``eps = T/EA`` of the straight spinning blade (three fixed-point sweeps), so the
    deflection adds no stretch and starts no axial vibration.
    """
    from scipy.integrate import cumulative_trapezoid

    length = blade.length
    comp = 0 if direction == "flap" else 1
    per = 64  # grid points per element for the arc-length integral
    s = np.linspace(0.0, length, elements * per + 1)
    stretch = np.zeros_like(s)
    eps = np.zeros_like(s)
    if speed > 0.0:
        for _ in range(3):
            eps = tension(blade, speed, s, stretch) / axial_stiffness
            stretch = cumulative_trapezoid(eps, s, initial=0.0)
    shape = modes.shape(s / length, 0)[index, comp]
    slope = modes.shape(s / length, 1)[index, comp] / length
    scale = tip_deflection / shape[-1]
    d, dp = scale * shape, scale * slope
    if np.any(np.abs(dp) >= 1.0 + eps):
        raise InputError(
            "tip_deflection: the mode shape's slope would exceed 1 at "
            f"{tip_deflection:g} m; use a smaller deflection"
        )
    dx = np.sqrt((1.0 + eps) ** 2 - dp**2)
    # trapezoid arc length on 64 points per element: far below the elements' error
    x = blade.hub_radius + cumulative_trapezoid(dx, s, initial=0.0)
    nodes = slice(None, None, per)
    xn, dn, dxn, dpn = x[nodes], d[nodes], dx[nodes], dp[nodes]
    zero = np.zeros_like(xn)
    if direction == "edge":
        coords = np.column_stack([xn, dn, dxn, dpn])
        vel = speed * np.column_stack([-dn, xn, -dpn, dxn])
    else:
        coords = np.column_stack([xn, zero, dn, dxn, zero, dpn])
        vel = speed * np.column_stack([zero, xn, zero, zero, dxn, zero])
    return coords, vel, float(eps[0])
