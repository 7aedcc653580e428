r"""Initial state of the reference beam: spinning, stretched, deflected, at rest in the hub frame.

In the hub frame (clamp at ``(R, 0)``, beam along ``x``) the material point at
reference arc length ``s`` is placed at

.. math::
    y(s) = A\, l\, \psi(s/l),\qquad
    x(s) = R + \int_0^s \sqrt{(1+\varepsilon)^2 - y'^2}\,ds,\qquad
    \varepsilon(s) = T(s)/EA,

``psi`` the mode shape with ``psi(1) = 1`` (so the tip deflection is ``A l``),
and ``T`` the centrifugal tension of the straight stretched beam,
``T(s) = rho Omega^2 int_s^l x(sigma) d sigma`` (fixed-point iterated, so the
steady stretched state is an equilibrium of the discretised continuum up to
O(epsilon^3)). The deflection keeps the stretch of the steady state and does
not stretch the beam further, so no axial vibration is started. Released from
rest in the hub frame: the inertial velocity is the rigid rotation
``Omega e_z x r`` for positions and slopes.

**Starting on a nonlinear normal mode** (:func:`nnm_start`): the shape is the KM
N-mode NNM's modal coordinates at the orbit's turning point and the hub-frame
velocity its modal velocities there, ``dy/dt = l sum_i qdot_i phi_i``,
``d y'/dt = sum_i qdot_i phi_i'``, with ``d x'/dt = -y' (d y'/dt) / x'`` (no
stretching) integrated for ``dx/dt``. At a turning point of the tip the tip
velocity is zero, but the other stations need not be at rest: the gyroscopic and
velocity-quadratic terms of the rotating beam make the NNM's coordinates reach
their extremes at slightly different times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from ..blade.description import Blade
from ..errors import InputError
from ..modes.cantilever import cantilever_mode

__all__ = ["InitialState", "NNMStart", "initial_state", "nnm_start"]


@dataclass(frozen=True)
class InitialState:
    """ANCF nodal coordinates at ``t = 0`` (hub frame = inertial frame at ``theta = 0``).

    ``coordinates`` and ``velocities`` have shape ``(n_nodes, 4)``:
    ``(x, y, x', y')`` and their time derivatives; ``root_strain`` is
    ``epsilon(0)`` (-).
    """

    s: np.ndarray
    coordinates: np.ndarray
    velocities: np.ndarray
    root_strain: float


def shape_function(coeffs: np.ndarray):
    """``psi(zeta, derivative)`` = sum_j coeffs_j phi_j(zeta, derivative)."""
    modes = [cantilever_mode(j + 1) for j in range(len(coeffs))]

    def psi(zeta, derivative=0):
        return sum(c * m(zeta, derivative) for c, m in zip(coeffs, modes))

    return psi


def initial_state(
    beam: Blade,
    *,
    elements: int,
    amplitude: float,
    shape_coeffs: np.ndarray,
    hub_speed: float,
    axial_stiffness: float,
    prestretch: bool = True,
    gauss: int = 8,
    velocity_coeffs: np.ndarray | None = None,
) -> InitialState:
    """Nodal coordinates and velocities of the initial state (module docstring).

    Parameters
    ----------
    beam : Blade
    elements : int
        Equal ANCF elements.
    amplitude : float
        Tip deflection / l (-).
    shape_coeffs : ndarray
        Cantilever-mode coefficients of the shape ``psi`` (sum 1).
    hub_speed : float
        ``Omega`` (rad/s).
    axial_stiffness : float
        ``EA`` (N).
    prestretch : bool
        Include the steady centrifugal stretch.
    velocity_coeffs : ndarray, optional
        Modal velocities ``qdot_i`` (1/s) of the hub-frame deflection (default: at rest).
    """
    l, rho, r_h = beam.length, beam.mean_mass_per_length, beam.hub_radius
    psi = shape_function(np.asarray(shape_coeffs, dtype=float))
    strain = _steady_strain(l, rho, r_h, hub_speed, axial_stiffness, prestretch)
    xg, wg = np.polynomial.legendre.leggauss(gauss)
    h = l / elements
    nodes = np.linspace(0.0, l, elements + 1)
    sg = nodes[:-1, None] + 0.5 * h * (xg[None, :] + 1.0)  # (element, point)
    dx_g = np.sqrt((1.0 + strain(sg)) ** 2 - (amplitude * psi(sg / l, 1)) ** 2)
    dy_n = amplitude * psi(nodes / l, 1)
    dx_n = np.sqrt((1.0 + strain(nodes)) ** 2 - dy_n**2)
    x_n = r_h + np.concatenate([[0.0], np.cumsum(dx_g @ (0.5 * h * wg))])
    y_n = amplitude * l * psi(nodes / l)
    coords = np.column_stack([x_n, y_n, dx_n, dy_n])
    vel = hub_speed * np.column_stack([-y_n, x_n, -dy_n, dx_n])
    if velocity_coeffs is not None:
        rate = shape_function(np.asarray(velocity_coeffs, dtype=float))
        dyr_g = rate(sg / l, 1)
        dy_g = amplitude * psi(sg / l, 1)
        dxr_g = -dy_g * dyr_g / dx_g  # x'^2 + y'^2 fixed: no stretching
        xr_n = np.concatenate([[0.0], np.cumsum(dxr_g @ (0.5 * h * wg))])
        dyr_n = rate(nodes / l, 1)
        vel = vel + np.column_stack([xr_n, l * rate(nodes / l), -dy_n * dyr_n / dx_n, dyr_n])
    return InitialState(nodes, coords, vel, float(strain(0.0)))


@dataclass(frozen=True)
class NNMStart:
    """Shape and velocity of a KM NNM at its turning point (for :func:`initial_state`).

    ``shape_coeffs`` sum to 1 (tip deflection ``A l``); ``velocity_coeffs`` are
    ``qdot_i`` in 1/s; ``frequency_ratio`` is the NNM's; ``status`` the NNM
    computation's.
    """

    shape_coeffs: np.ndarray
    velocity_coeffs: np.ndarray
    frequency_ratio: float
    status: str
    message: str


def nnm_start(
    beam: Blade, mode: int, speed_ratio: float, amplitude: float, *, n_modes: int = 8
) -> NNMStart:
    """The KM ``n_modes`` NNM of ``mode`` at tip amplitude ``amplitude`` (module docstring).

    Parameters
    ----------
    beam : Blade
    mode : int
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    amplitude : float
        Tip deflection / l at the turning point (-), > 0.
    n_modes : int
        Cantilever modes of the NNM.
    """
    from ..nnm import nnm_backbone
    from ..response.harmonic import harmonic_basis

    amps = np.linspace(0.0, amplitude, max(3, int(np.ceil(amplitude / 0.01)) + 1))
    r = nnm_backbone("KM", mode, n_modes, speed_ratio, amps, stability=False, beam=beam)
    if not r.converged[-1]:
        raise InputError(f"amplitude: the KM NNM backbone does not reach it ({r.message})")
    b = harmonic_basis(r.harmonics)
    X = r.coefficients[-1].reshape(n_modes, b.size)
    omega_n = cantilever_mode(mode).k ** 2 * np.sqrt(beam.beta_squared)
    q0 = X @ b.value[0]
    qdot = omega_n * r.frequency_ratio[-1] * (X @ b.d1[0])
    return NNMStart(q0 / q0.sum(), qdot, float(r.frequency_ratio[-1]), r.status, r.message)


def _steady_strain(
    l: float, rho: float, r_h: float, speed: float, ea: float, prestretch: bool
) -> Polynomial:
    """``epsilon(s) = T(s)/EA`` of the straight spinning beam, as a polynomial in ``s``.

    ``T(s) = rho Omega^2 int_s^l (R + sigma + U(sigma)) d sigma``,
    ``U = int_0^s epsilon``; three fixed-point sweeps (error O(epsilon^4)).
    """
    if not prestretch or speed == 0.0:
        return Polynomial([0.0])
    c = rho * speed**2 / ea
    u = Polynomial([0.0])
    for _ in range(3):
        x = Polynomial([r_h, 1.0]) + u
        xi = x.integ()
        eps = c * (xi(l) - xi)
        u = eps.integ()
    return eps
