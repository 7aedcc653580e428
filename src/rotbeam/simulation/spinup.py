r"""Torque-driven spin-up of the coupled (theta, q) system, eq. (36).

The system starts at rest (``q = q_dot = theta_dot = 0``). A torque pulse
(:mod:`~rotbeam.simulation.torque`) spins the hub up and vanishes at ``tau``; the
hub is then free, energy (Jacobi integral) and angular momentum are invariants,
and the beam keeps vibrating at the coupled free-hub frequency (docs/theory.md,
"Free hub versus held speed"; :func:`rotbeam.linear_frequencies` with ``hub="free"``).

:func:`spin_up` finds the pulse amplitude so that the mean hub speed after the
pulse is ``Omega omega_n``: first from the angular impulse
(``T_0 tau / 2 = m_b l^2 beta_1 Omega omega_n``), then by a ratio update and secant
steps on the achieved mean speed (``SimulationOptions.speed_rtol``).
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import quad

from .. import _validate as v
from ..errors import InputError
from ..models.linear import Hub as LinearHub
from ..models.single import HubBeamModel
from . import _kernel as k
from ._python import integrate_python
from .options import SimulationOptions
from .results import Hub, SimulationResult, Status
from .system import System, system

if TYPE_CHECKING:
    from ..models.nmode import MultiModeModel
from .torque import SineSquaredPulse, TorqueFunction, default_pulse_duration

__all__ = ["MAX_SAMPLES", "expected_frequency", "simulate", "spin_up", "spin_up_many"]

log = logging.getLogger(__name__)

MAX_SAMPLES = 20_000_000
"""Cap on output samples per run of a single-mode model (memory: 4 doubles each);
N-mode runs are capped at the same memory, ``4 * MAX_SAMPLES`` doubles."""

Progress = Callable[[int, int], None]


def expected_frequency(
    model: HubBeamModel | MultiModeModel,
    speed_ratio: float,
    *,
    hub: LinearHub = "free",
    mode: int | None = None,
) -> float:
    """Highest linear vibration frequency expected at a hub speed (sets the sampling).

    Parameters
    ----------
    model : HubBeamModel or MultiModeModel
        The model.
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).
    hub : {"free", "held"}
        Hub free after the spin-up or held (:func:`rotbeam.linear_frequencies`).
    mode : int, optional
        N-mode models: the mode whose ``omega_n`` measures the speed.

    Returns
    -------
    float
        The linear frequency (rad/s), at least ``omega_n`` (of the highest mode of an
        N-mode basis).
    """
    return system(model, mode).expected_frequency(speed_ratio, hub=hub)


def sample_count(duration: float, dt: float, state_size: int = k.NY) -> int:
    ratio = duration / dt  # may overflow to inf: check it before int()
    big = ratio * state_size >= 2 * MAX_SAMPLES * k.NY
    n = 0 if big else int(math.floor(ratio + 1e-9)) + 1
    if big or n * state_size > MAX_SAMPLES * k.NY:
        count = f"{ratio + 1:.3g}" if math.isfinite(ratio) else "over 1e308"
        raise InputError(
            f"duration: {duration:g} s at a sample interval of {dt:.3g} s gives "
            f"{count} samples of {state_size} values, more than {MAX_SAMPLES * k.NY} values; "
            f"shorten it or lower sample_rate"
        )
    return n


def _message(code: int, t: float, options: SimulationOptions) -> tuple[Status, str]:
    if code == k.OK:
        return "ok", f"integrated to t = {t:.6g} s"
    if code == k.UNSTABLE:
        return (
            "statically_unstable",
            f"|q| exceeded the deflection limit {options.deflection_limit:g} at t = "
            f"{t:.6g} s: the straight beam diverges (static instability)",
        )
    if code == k.STEP_TOO_SMALL:
        return "failed", f"step size collapsed at t = {t:.6g} s"
    if code == k.TOO_MANY_STEPS:
        return "failed", f"max_steps ({options.max_steps}) reached at t = {t:.6g} s"
    if code == k.SINGULAR:
        return "failed", (
            f"the mass matrix of eq. (36) became singular at t = {t:.6g} s "
            f"(the deflection is far outside the model's validity)"
        )
    return "failed", f"non-finite state at t = {t:.6g} s"


def simulation_result(
    sys_: System,
    stats: np.ndarray,
    samples: np.ndarray,
    dt: float,
    *,
    duration: float,
    pulse_end: float,
    target: float,
    options: SimulationOptions,
    amplitude: float | None,
    runs: int,
    nfev: int,
    converged: bool = True,
    hub: Hub = "free",
) -> SimulationResult:
    code = int(stats[0])
    t_reached = float(stats[1])
    status, message = _message(code, t_reached, options)
    n = int(stats[5])
    parts = sys_.split(samples[:n])
    wn = sys_.omega_n
    final = 0.0
    if code == k.OK:
        if hub == "free":
            final = k.mean_speed(stats, duration, pulse_end) / wn
        else:
            final = target
    if code == k.OK and not converged:
        status = "failed"
        message = (
            f"target speed ratio {target:g} not reached to {options.speed_rtol:g} "
            f"after {runs} runs (mean speed ratio {final:.8g})"
        )
    balance = float(stats[10]) if stats.size > 10 and stats[10] >= 0.0 else None
    return SimulationResult(
        model=sys_.name,
        mode=sys_.mode,
        hub=hub,
        status=status,
        message=message,
        time_reached=t_reached,
        nfev=nfev,
        steps=int(stats[3]),
        rejected=int(stats[4]),
        time=np.arange(n) * dt,
        theta=parts["theta"],
        q=parts["q"],
        theta_dot=parts["theta_dot"],
        q_dot=parts["q_dot"],
        pulse_end=pulse_end,
        omega_n=wn,
        target_speed_ratio=target,
        final_speed_ratio=final,
        energy_drift=float(stats[6]),
        angular_momentum_drift=float(stats[7]) if hub == "free" else None,
        torque_amplitude=amplitude,
        speed_iterations=runs,
        n_modes=sys_.n_modes,
        modal=parts["modal"],
        work_balance_drift=balance,
        length=sys_.beam.length,
    )


def integrate_system(
    sys_: System,
    kind: int,
    y0: np.ndarray,
    duration: float,
    t_break: float,
    drive: np.ndarray,
    dt: float,
    ns: int,
    options: SimulationOptions,
) -> tuple[np.ndarray, np.ndarray]:
    """One compiled run (:func:`_kernel.integrate`) with the options' tolerances and caps.

    Returns the kernel's ``stats`` and the ``(ns, state)`` samples it filled.
    """
    samples = np.empty((ns, sys_.state_size))
    stats = k.integrate(
        kind,
        y0,
        duration,
        t_break,
        sys_.params,
        drive,
        options.rtol,
        options.atol,
        options.max_step,
        dt,
        ns,
        options.deflection_limit,
        options.max_steps,
        samples,
    )
    return stats, samples


def _validate_run(duration: float, pulse_duration: float) -> tuple[float, float]:
    pulse_duration = v.real("pulse_duration", pulse_duration, minimum=0.0)
    duration = v.real("duration", duration, minimum=0.0)
    if duration <= pulse_duration:
        raise InputError(
            f"duration: must exceed the pulse duration {pulse_duration:.6g} s, got {duration:g} s"
        )
    return duration, pulse_duration


def spin_up(
    model: HubBeamModel | MultiModeModel,
    target_speed_ratio: float,
    *,
    mode: int | None = None,
    duration: float = 10.0,
    pulse_duration: float | None = None,
    torque_shape: TorqueFunction | None = None,
    options: SimulationOptions = SimulationOptions(),
) -> SimulationResult:
    """Spin the hub up to ``target_speed_ratio`` with a torque pulse, then let it run free.

    Parameters
    ----------
    model : HubBeamModel or MultiModeModel
        From :func:`rotbeam.hub_beam_model` (any variant, any mode, eq. 36) or
        :func:`rotbeam.models.nmode.multimode_model` (N modes, any variant).
    target_speed_ratio : float
        ``Omega = theta_dot / omega_n`` to reach as the mean hub speed after the pulse
        (-), in (0, 20].
    mode : int, optional
        N-mode models: the mode whose ``omega_n`` measures speeds, the pulse and the
        spectrum (default 1). Single-mode models: their own mode.
    duration : float
        Simulated time (s), pulse included.
    pulse_duration : float, optional
        ``tau`` (s); default :data:`~rotbeam.simulation.DEFAULT_PULSE_PERIODS`
        nonrotating periods ``2 pi / omega_n`` of the mode.
    torque_shape : callable, optional
        ``f(t)`` (dimensionless shape, zero from ``pulse_duration`` on); the torque is
        ``A f(t)`` with ``A`` (N m) found as for the default sin^2 pulse. Runs on the
        slower SciPy path. Default: ``sin^2(pi t / tau)`` in the compiled kernel.
    options : SimulationOptions
        Tolerances, sampling, limits.

    Returns
    -------
    SimulationResult
        ``status`` ``"ok"``, ``"statically_unstable"`` (e.g. CM above its critical
        speed) or ``"failed"``; never raises for a numerical failure.

    Examples
    --------
    >>> import rotbeam
    >>> r = spin_up(rotbeam.hub_beam_model("PM", 1), 0.5, duration=2.0)
    >>> r.status, abs(r.speed_error) < 1e-4, r.energy_drift < 1e-8
    ('ok', True, True)
    """
    sys_ = system(model, mode)
    target = v.real("target_speed_ratio", target_speed_ratio, minimum=0.0, maximum=20.0)
    wn = sys_.omega_n
    tau = default_pulse_duration(wn) if pulse_duration is None else pulse_duration
    duration, tau = _validate_run(duration, tau)
    dt = options.sample_interval(sys_.expected_frequency(target))
    ns = sample_count(duration, dt, sys_.state_size)
    if torque_shape is not None:
        return _spin_up_python(
            sys_, target, torque_shape, duration=duration, tau=tau, dt=dt, options=options
        )
    return _compiled_spin_up(sys_, tau, target, duration, dt, ns, options)


def _compiled_spin_up(
    sys_: System,
    tau: float,
    target: float,
    duration: float,
    dt: float,
    ns: int,
    options: SimulationOptions,
) -> SimulationResult:
    """One run of the compiled spin-up (pulse amplitude solved in the kernel)."""
    samples = np.empty((ns, sys_.state_size))
    stats, info = k.spin_up(
        sys_.coupled,
        sys_.params,
        tau,
        target * sys_.omega_n,
        duration,
        options.rtol,
        options.atol,
        options.max_step,
        dt,
        ns,
        options.deflection_limit,
        options.max_steps,
        options.speed_rtol,
        options.max_speed_iterations,
        samples,
    )
    runs = int(info[2])
    log.debug(
        "spin-up %s (%d modes) mode %d Omega=%g: %d runs, T0=%g N m",
        sys_.name,
        sys_.n_modes,
        sys_.mode,
        target,
        runs,
        info[0],
    )
    return simulation_result(
        sys_,
        stats,
        samples,
        dt,
        duration=duration,
        pulse_end=tau,
        target=target,
        options=options,
        amplitude=float(info[0]),
        runs=runs,
        nfev=int(info[4]),
        converged=bool(info[3]),
    )


def spin_up_many(
    models: Sequence,
    target_speed_ratios: Sequence[float],
    *,
    duration: float = 10.0,
    pulse_duration: float | None = None,
    sample_interval: float | None = None,
    options: SimulationOptions = SimulationOptions(),
    progress: Progress | None = None,
    workers: int | None = None,
    mode: int | None = None,
) -> list[SimulationResult]:
    """Many spin-ups at once: the batch path (compiled runs on ``workers`` threads).

    ``models[i]`` (single- or N-mode) is spun up to ``target_speed_ratios[i]``, as
    :func:`spin_up` does with the default sin^2 pulse.

    Parameters
    ----------
    models : sequence of HubBeamModel or MultiModeModel
        One model per run.
    target_speed_ratios : sequence of float
        ``Omega = theta_dot / omega_n`` per run (-), in (0, 20].
    duration : float
        Simulated time per run (s), pulse included.
    pulse_duration : float, optional
        ``tau`` (s) for every run; default per run
        :data:`~rotbeam.simulation.DEFAULT_PULSE_PERIODS` nonrotating periods.
    sample_interval : float, optional
        Output interval shared by all runs (s), so equal modes give equal spectral
        grids; default the finest any run needs.
    options : SimulationOptions
        Tolerances, sampling, limits.
    progress : callable, optional
        ``progress(done, total)``, called after each run, in order.
    workers : int, optional
        Threads running the compiled kernel; default the number of CPUs.
    mode : int, optional
        N-mode models: the mode whose ``omega_n`` measures the speed (default 1).

    Returns
    -------
    list of SimulationResult
        One per run, in input order; a numerical failure is a status, never raised.
    """
    if len(models) != len(target_speed_ratios):
        raise InputError(
            f"target_speed_ratios: expected {len(models)} values (one per "
            f"model), got {len(target_speed_ratios)}"
        )
    systems = [system(m, mode if not isinstance(m, HubBeamModel) else None) for m in models]
    targets = np.array(
        [v.real("target_speed_ratio", s, minimum=0.0, maximum=20.0) for s in target_speed_ratios],
        dtype=float,
    )
    if targets.size == 0:
        return []
    taus = np.array(
        [
            default_pulse_duration(s.omega_n) if pulse_duration is None else pulse_duration
            for s in systems
        ]
    )
    for tau in taus:
        duration, _ = _validate_run(duration, tau)
    if sample_interval is None:
        fmax = max(sy.expected_frequency(s) for sy, s in zip(systems, targets))
        sample_interval = options.sample_interval(fmax)
    dt = v.real("sample_interval", sample_interval, minimum=0.0)
    ns = sample_count(duration, dt, max(s.state_size for s in systems))
    total = targets.size

    def run(r: int) -> SimulationResult:
        return _compiled_spin_up(
            systems[r], float(taus[r]), float(targets[r]), duration, dt, ns, options
        )

    workers = max(1, min(workers or os.cpu_count() or 1, total))
    results: list[SimulationResult] = []
    pool = ThreadPoolExecutor(max_workers=workers)  # the kernel releases the GIL
    try:
        for i, res in enumerate(pool.map(run, range(total)), start=1):
            results.append(res)
            if progress is not None:
                progress(i, total)
    except BaseException:
        # Ctrl-C (or any error): drop the runs not started; the ones running finish
        # their compiled loop and are discarded, no worker prints a traceback
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return results


def simulate(
    model: HubBeamModel | MultiModeModel,
    torque: SineSquaredPulse | TorqueFunction,
    *,
    duration: float = 10.0,
    torque_end: float | None = None,
    options: SimulationOptions = SimulationOptions(),
    mode: int | None = None,
) -> SimulationResult:
    """Run eq. (36) (or its N-mode form) from rest under a given torque (no amplitude search).

    Parameters
    ----------
    model : HubBeamModel or MultiModeModel
        From :func:`rotbeam.hub_beam_model` or :func:`rotbeam.models.nmode.multimode_model`.
    torque : SineSquaredPulse or callable
        A :class:`SineSquaredPulse` (compiled kernel) or ``torque(t) -> N m``, zero
        from ``torque_end`` on (SciPy path).
    duration : float
        Simulated time (s).
    torque_end : float
        End of the torque (s); required for a callable, the pulse duration otherwise.
    options : SimulationOptions
        Tolerances, sampling, limits.
    mode : int, optional
        N-mode models: the mode whose ``omega_n`` measures speeds (default 1).

    Returns
    -------
    SimulationResult
        The time series, status and invariants' drifts (free hub after the torque).
    """
    sys_ = system(model, mode)
    if isinstance(torque, SineSquaredPulse):
        tau = torque.duration
    elif callable(torque):
        if torque_end is None:
            raise InputError(
                "torque_end: required with a torque callable (the time after "
                "which the torque is zero, s)"
            )
        tau = torque_end
    else:
        raise InputError(
            f"torque: expected a SineSquaredPulse or a callable, got {type(torque).__name__}"
        )
    duration, tau = _validate_run(duration, tau)
    wn = sys_.omega_n
    # the speed the pulse gives a rigid system: sets the sampling
    impulse = (
        torque.impulse
        if isinstance(torque, SineSquaredPulse)
        else quad(lambda t: float(torque(t)), 0.0, tau, limit=200)[0]
    )
    rigid = abs(impulse) / (sys_.beam.inertia_scale * sys_.beta1 * wn)
    dt = options.sample_interval(sys_.expected_frequency(rigid))
    ns = sample_count(duration, dt, sys_.state_size)
    if isinstance(torque, SineSquaredPulse):
        stats, samples = integrate_system(
            sys_,
            sys_.coupled,
            np.zeros(sys_.state_size),
            duration,
            tau,
            np.array([torque.amplitude, tau]),
            dt,
            ns,
            options,
        )
        return simulation_result(
            sys_,
            stats,
            samples,
            dt,
            duration=duration,
            pulse_end=tau,
            target=rigid,
            options=options,
            amplitude=torque.amplitude,
            runs=1,
            nfev=int(stats[2]),
        )
    out = integrate_python(
        sys_,
        torque,
        duration=duration,
        torque_end=tau,
        sample_interval=dt,
        options=options,
    )
    return simulation_result(
        sys_,
        _stats(out),
        out["samples"],
        dt,
        duration=duration,
        pulse_end=tau,
        target=rigid,
        options=options,
        amplitude=None,
        runs=1,
        nfev=out["nfev"],
    )


def _stats(out: dict) -> np.ndarray:
    """The kernel's stats vector from :func:`integrate_python`'s dict."""
    return np.array(
        [
            out["status"],
            out["t_reached"],
            out["nfev"],
            out["steps"],
            0,
            out["samples"].shape[0],
            out["energy_drift"],
            out["momentum_drift"],
            out["theta_break"],
            out["theta_end"],
            out["work_balance_drift"],
        ],
        dtype=float,
    )


def _spin_up_python(
    sys_: System,
    target: float,
    shape: TorqueFunction,
    *,
    duration: float,
    tau: float,
    dt: float,
    options: SimulationOptions,
) -> SimulationResult:
    """:func:`spin_up` with a user torque shape on the SciPy path (same secant)."""
    if not callable(shape):
        raise InputError(f"torque_shape: expected a callable f(t), got {type(shape).__name__}")
    wn = sys_.omega_n
    w_target = target * wn
    impulse = quad(lambda t: float(shape(t)), 0.0, tau, limit=200)[0]
    if not (math.isfinite(impulse) and impulse > 0.0):
        raise InputError(
            f"torque_shape: its integral over [0, pulse_duration] must be > 0, got {impulse:g}"
        )
    x = sys_.beam.inertia_scale * sys_.beta1 * w_target / impulse
    x_prev = f_prev = None
    nfev = 0
    out: dict = {}
    converged = False
    runs = 0
    # The same iteration as the compiled kernel (_kernel.spin_up): at most
    # max_speed_iterations runs, a ratio update first, then secant steps.
    for runs in range(1, options.max_speed_iterations + 1):  # noqa: B007 (used after)
        amp = x

        def pulse(t: float, a: float = amp) -> float:
            return a * shape(t)

        out = integrate_python(
            sys_,
            pulse,
            duration=duration,
            torque_end=tau,
            sample_interval=dt,
            options=options,
        )
        nfev += out["nfev"]
        if out["status"] != k.OK:
            break
        w = (out["theta_end"] - out["theta_break"]) / (duration - tau)
        fx = w - w_target
        if abs(fx) <= options.speed_rtol * w_target:
            converged = True
            break
        if x_prev is None:
            x_next = x * w_target / w if w > 0 else 2.0 * x
        elif fx == f_prev:
            break
        else:
            x_next = x - fx * (x - x_prev) / (fx - f_prev)
        x_prev, f_prev, x = x, fx, x_next
    return simulation_result(
        sys_,
        _stats(out),
        out["samples"],
        dt,
        duration=duration,
        pulse_end=tau,
        target=target,
        options=options,
        amplitude=None,
        runs=runs,
        nfev=nfev,
        converged=converged,
    )
