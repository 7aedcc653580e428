r"""Prescribed hub motion: the beam equation alone (the q row of eq. 36).

With :math:`\dot\theta(t)`, :math:`\ddot\theta(t)` given,

.. math:: 2 m(q) \ddot q + m'(q)\dot q^2 - a'(q)\dot\theta^2 + V'(q) = -b(q)\ddot\theta .

Two motions: constant speed :math:`\dot\theta = \Omega_s`, or the classic smooth
spin-up

.. math:: \theta = \frac{\Omega_s}{T_s}\Big[\frac{t^2}{2} + \Big(\frac{T_s}{2\pi}\Big)^2
          \Big(\cos\frac{2\pi t}{T_s} - 1\Big)\Big] \quad (t < T_s),

then constant speed :math:`\Omega_s`. After :math:`T_s` the hub speed is held, the
Jacobi integral :math:`m\dot q^2 + V - a\dot\theta^2` is invariant, and small
vibrations have the constant-speed frequency of eq. (37)
(:func:`rotbeam.linear_frequencies` with ``hub="held"``).

N-mode models (:func:`rotbeam.models.nmode.multimode_model`) solve the N q rows
(:mod:`._nmode`) and also integrate the work ``W`` of the hub torque the motion
needs, so the energy balance ``E - W`` is checked over the ramp too.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate as v
from .._typing import FloatOrArray
from ..errors import InputError
from . import _kernel as k
from .options import SimulationOptions
from .results import SimulationResult
from .spinup import integrate_system, sample_count, simulation_result
from .system import system

if TYPE_CHECKING:
    from ..models.nmode import MultiModeModel
    from ..models.single import HubBeamModel

__all__ = ["prescribed_motion", "smooth_spin_up_angle"]


def smooth_spin_up_angle(t: ArrayLike, final_speed: float, ramp_time: float) -> FloatOrArray:
    """Hub angle (rad) of the smooth spin-up at time ``t`` (s), arrays broadcast.

    ``theta = (W/T_s)[t^2/2 + (T_s/2 pi)^2 (cos(2 pi t/T_s) - 1)]`` for ``t < T_s``,
    then ``W T_s / 2 + W (t - T_s)``; ``T_s = 0``: ``W t``. The compiled kernel
    integrates the same motion from its speed and acceleration.

    Parameters
    ----------
    t : float or array_like
        Time (s).
    final_speed : float
        Hub speed ``W`` reached at the end of the ramp (rad/s).
    ramp_time : float
        Ramp duration ``T_s`` (s).

    Returns
    -------
    float or ndarray
        The hub angle (rad), shaped like ``t``.
    """
    t = np.asarray(t, dtype=float)
    w, ts = float(final_speed), float(ramp_time)
    if ts <= 0.0:
        out = w * t
    else:
        c = ts / (2.0 * np.pi)
        ramp = (w / ts) * (0.5 * t**2 + c**2 * (np.cos(t / c) - 1.0))
        out = np.where(t < ts, ramp, 0.5 * w * ts + w * (t - ts))
    return float(out) if out.ndim == 0 else out


def prescribed_motion(
    model: HubBeamModel | MultiModeModel,
    speed_ratio: float | None = None,
    *,
    final_speed: float | None = None,
    mode: int | None = None,
    duration: float = 10.0,
    ramp_time: float = 0.0,
    initial_deflection: float = 0.0,
    initial_velocity: float = 0.0,
    options: SimulationOptions = SimulationOptions(),
) -> SimulationResult:
    """Beam response to a prescribed hub motion (held speed after ``ramp_time``).

    Parameters
    ----------
    model : HubBeamModel or MultiModeModel
        From :func:`rotbeam.hub_beam_model` or :func:`rotbeam.models.nmode.multimode_model`.
    speed_ratio : float
        Final hub speed ``Omega_s / omega_n`` (-), in [0, 20].
    final_speed : float, keyword-only
        The final hub speed in rad/s instead (give one of the two).
    mode : int, keyword-only
        N-mode models: the mode whose ``omega_n`` measures speeds (default 1).
    duration : float
        Simulated time (s).
    ramp_time : float
        ``T_s`` of the smooth spin-up (s); 0 for constant speed from ``t = 0``.
    initial_deflection, initial_velocity : float
        ``q(0)`` (tip / l) and ``q_dot(0)`` (1/s), in mode ``mode`` of an N-mode
        basis. With ``ramp_time = 0`` one of them must be nonzero (the straight
        beam at constant speed does not move).
    options : SimulationOptions
        Tolerances and sampling (``speed_rtol`` is unused).

    Returns
    -------
    SimulationResult
        ``hub = "prescribed"``, ``pulse_end = ramp_time``; ``energy_drift`` is that of
        the Jacobi integral after the ramp; ``angular_momentum_drift`` is None (the
        hub is driven).
    """
    sys_ = system(model, mode)
    if (speed_ratio is None) == (final_speed is None):
        raise InputError("speed_ratio: give either speed_ratio or final_speed (rad/s)")
    if final_speed is not None:
        w = v.real("final_speed", final_speed, minimum=0.0, strict=False)
        speed_ratio = w / sys_.omega_n
        if speed_ratio > 20.0:
            raise InputError(
                f"final_speed: must be <= {20.0 * sys_.omega_n:.6g} rad/s (20 omega_n), got {w:g}"
            )
    omega = v.real("speed_ratio", speed_ratio, minimum=0.0, strict=False, maximum=20.0)
    ramp = v.real("ramp_time", ramp_time, minimum=0.0, strict=False)
    duration = v.real("duration", duration, minimum=0.0)
    q0 = v.real("initial_deflection", initial_deflection, minimum=-0.5, strict=False, maximum=0.5)
    qd0 = v.real("initial_velocity", initial_velocity)
    if duration <= ramp:
        raise InputError(f"duration: must exceed ramp_time {ramp:g} s, got {duration:g} s")
    if ramp == 0.0 and q0 == 0.0 and qd0 == 0.0:
        raise InputError(
            "initial_deflection: must be nonzero (or initial_velocity) when "
            "ramp_time = 0; the straight beam at constant speed does not move"
        )
    if ramp > 0.0 and omega == 0.0:
        raise InputError("speed_ratio: must be > 0 with a ramp")
    wn = sys_.omega_n
    w = omega * wn
    dt = options.sample_interval(sys_.expected_frequency(omega, hub="held"))
    ns = sample_count(duration, dt, sys_.state_size)
    y0 = np.zeros(sys_.state_size)
    n = sys_.n_modes
    if sys_.state_size == k.NY:
        y0[:] = (0.0, q0, w if ramp == 0.0 else 0.0, qd0)
    else:
        y0[sys_.mode] = q0
        y0[1 + n] = w if ramp == 0.0 else 0.0
        y0[1 + n + sys_.mode] = qd0
    stats, samples = integrate_system(
        sys_, sys_.prescribed, y0, duration, ramp, np.array([w, ramp]), dt, ns, options
    )
    return simulation_result(
        sys_,
        stats,
        samples,
        dt,
        duration=duration,
        pulse_end=ramp,
        target=omega,
        options=options,
        amplitude=None,
        runs=1,
        nfev=int(stats[2]),
        hub="prescribed",
    )
