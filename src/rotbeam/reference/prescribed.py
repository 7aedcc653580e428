r"""The geometrically exact beam under a prescribed hub spin-up (Kane, Ryan & Banerjee 1987).

The hub angle follows the smooth spin-up
:math:`\theta = (W/T_s)[t^2/2 + (T_s/2\pi)^2(\cos(2\pi t/T_s) - 1)]` for
:math:`t < T_s`, then the held speed :math:`W`
(:func:`rotbeam.simulation.smooth_spin_up_angle`, the motion the reduced models
get from ``prescribed_motion``). The beam starts straight and at rest; the
Exudyn model of :mod:`rotbeam.reference.model` (ANCF cable elements, extensible,
exact strains) is integrated with a fixed generalized-alpha step, and the tip
deflection is read in the hub frame, ``y_tip`` along the rotating normal.

The step is a whole fraction of the sample interval, so every sample is a
time-step node (no interpolation). Exudyn is imported on use only.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from ..status import SOLVER_FAILED

__all__ = ["SpinUpOptions", "SpinUpReference", "prescribed_spin_up"]

log = logging.getLogger(__name__)


@dataclass(frozen=True, kw_only=True)
class SpinUpOptions:
    """Discretisation of the exact-beam spin-up (one source of defaults).

    Parameters
    ----------
    elements : int
        ANCF cable elements (equal length).
    time_step : float
        Largest time step (s); the step used is the sample interval over the
        smallest whole number of steps not longer than this.
    axial_stiffness : float or None
        ``EA`` (N). ``None``: the beam's ``axial_stiffness``; if that is unset too,
        ``1e6 EI / l^2`` (nearly inextensible).
    spectral_radius : float
        Generalized-alpha ``rho_infinity`` (0.9 damps the stiff axial modes'
        round-off; the bending response is O(h^2) accurate).
    newton_tolerance : float
        Newton relative tolerance. 1e-6 moves the tip by 3e-4 m against 1e-8; from
        1e-8 on it changes by < 1e-10 m.
    newton_absolute_tolerance : float
        Newton absolute residual tolerance (Exudyn's residual norm over the number
        of coordinates, N): the beam starts at rest, where only an absolute test
        can pass (1e-8 N does not: the first step then fails on round-off).
    """

    elements: int = 16
    time_step: float = 2.5e-3
    axial_stiffness: float | None = None
    spectral_radius: float = 0.9
    newton_tolerance: float = 1e-8
    newton_absolute_tolerance: float = 1e-6

    def __post_init__(self) -> None:
        v.integer("elements", self.elements, minimum=1, maximum=512)
        v.real("time_step", self.time_step, minimum=0.0)
        if self.axial_stiffness is not None:
            v.real("axial_stiffness", self.axial_stiffness, minimum=0.0)
        v.real("spectral_radius", self.spectral_radius, minimum=0.0, maximum=1.0, strict=False)
        v.real("newton_tolerance", self.newton_tolerance, minimum=0.0)
        v.real("newton_absolute_tolerance", self.newton_absolute_tolerance, minimum=0.0)


@dataclass(frozen=True)
class SpinUpReference:
    """Hub-frame tip deflection of the exact beam under the prescribed spin-up.

    Attributes
    ----------
    t : ndarray
        Sample times (s), ``0, dt, ..., duration``.
    tip_deflection_m : ndarray
        Tip deflection in the hub frame (m).
    theta_dot : ndarray
        Hub speed (rad/s).
    final_speed, ramp_time, duration, sample_interval : float
        ``W`` (rad/s), ``T_s``, run length and output interval (s).
    elements, steps : int
    time_step : float
        Step used (s).
    axial_stiffness : float
        ``EA`` used (N).
    wall_time : float
        Seconds.
    status, message : str
        ``"ok"`` or ``"solver_failed"`` (then the arrays are empty).
    """

    t: np.ndarray = field(repr=False)
    tip_deflection_m: np.ndarray = field(repr=False)
    theta_dot: np.ndarray = field(repr=False)
    final_speed: float
    ramp_time: float
    duration: float
    sample_interval: float
    elements: int
    steps: int
    time_step: float
    axial_stiffness: float
    wall_time: float
    status: str
    message: str
    options: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def success(self) -> bool:
        return self.status == "ok"

    def at(self, times) -> np.ndarray:
        """Tip deflection (m) at ``times`` (s), linear between samples."""
        return np.interp(np.asarray(times, dtype=float), self.t, self.tip_deflection_m)

    def summary(self) -> dict[str, Any]:
        """JSON-ready payload (the ``rotbeam reference --prescribed-spin-up --json`` one)."""
        out = {k: val for k, val in asdict(self).items() if not isinstance(val, np.ndarray)}
        out.update(
            t=self.t.tolist(),
            tip_deflection_m=self.tip_deflection_m.tolist(),
            theta_dot=self.theta_dot.tolist(),
        )
        return out


def prescribed_spin_up(
    beam: Blade,
    *,
    final_speed: float,
    ramp_time: float,
    duration: float,
    sample_interval: float = 0.05,
    options: SpinUpOptions = SpinUpOptions(),
) -> SpinUpReference:
    """Spin the exact beam up along the smooth profile and record its tip (module docstring).

    Parameters
    ----------
    beam : Blade
        Beam and hub (``axial_stiffness`` used if set).
    final_speed : float
        ``W`` (rad/s), > 0.
    ramp_time : float
        ``T_s`` (s), >= 0 (0: the speed ``W`` is imposed at once, from rest in
        the hub frame).
    duration : float
        Simulated time (s), > 0.
    sample_interval : float
        Output interval (s), > 0, at most ``duration``.
    options : SpinUpOptions

    Returns
    -------
    SpinUpReference
        ``status`` ``"ok"`` or ``"solver_failed"`` (Newton failed twice), never NaN.
    """
    from ..simulation.prescribed import smooth_spin_up_angle
    from .initial import initial_state
    from .model import simulate

    w = v.real("final_speed", final_speed, minimum=0.0)
    ts = v.real("ramp_time", ramp_time, minimum=0.0, strict=False)
    duration = v.real("duration", duration, minimum=0.0)
    dt_out = v.real("sample_interval", sample_interval, minimum=0.0)
    if dt_out > duration:
        raise InputError(
            f"sample_interval: must be <= the duration {duration:g} s, got {dt_out:g} s"
        )
    n_out = int(math.floor(duration / dt_out + 1e-9))
    per_sample = max(1, math.ceil(dt_out / options.time_step - 1e-9))
    steps = n_out * per_sample
    end = n_out * dt_out
    h = end / steps
    ea = (
        options.axial_stiffness
        or beam.axial_rigidity
        or 1e6 * beam.flexural_rigidity / beam.length**2
    )
    start = time.perf_counter()
    state = initial_state(
        beam,
        elements=options.elements,
        amplitude=0.0,
        shape_coeffs=np.array([1.0]),
        hub_speed=0.0,
        axial_stiffness=ea,
        prestretch=False,
    )
    run = simulate(
        beam,
        state,
        hub_speed=w if ts == 0.0 else 0.0,
        axial_stiffness=ea,
        end_time=end,
        steps=steps,
        spectral_radius=options.spectral_radius,
        newton_tolerance=options.newton_tolerance,
        hub_angle=lambda t: smooth_spin_up_angle(t, w, ts),
        newton_settings={"absoluteTolerance": options.newton_absolute_tolerance},
    )
    wall = time.perf_counter() - start
    args: dict[str, Any] = dict(
        final_speed=w,
        ramp_time=ts,
        duration=duration,
        sample_interval=dt_out,
        elements=options.elements,
        steps=steps,
        time_step=h,
        axial_stiffness=float(ea),
        wall_time=wall,
        options=asdict(options),
    )
    empty = np.zeros(0)
    if run.status != "ok":
        return SpinUpReference(empty, empty, empty, status=run.status, message=run.message, **args)
    t_out = np.arange(n_out + 1) * dt_out
    idx = np.clip(np.searchsorted(run.t, t_out - 0.5 * h), 0, run.t.size - 1)
    if run.t.size < steps or np.max(np.abs(run.t[idx] - t_out)) > 0.5 * h:
        return SpinUpReference(
            empty,
            empty,
            empty,
            status=SOLVER_FAILED,
            message=f"the record has {run.t.size} of {steps + 1} steps",
            **args,
        )
    log.info("exact-beam spin-up W=%g rad/s T_s=%g s: %s", w, ts, run.message)
    return SpinUpReference(
        t_out,
        run.tip_y[idx].copy(),
        run.hub_speed[idx].copy(),
        status="ok",
        message=run.message,
        **args,
    )
