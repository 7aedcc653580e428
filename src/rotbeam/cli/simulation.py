"""``rotbeam simulate`` and ``rotbeam cascade``: spin-up simulations of eq. (36), Figs. 3-6."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from .. import _validate
from ..errors import InputError
from ..models.single import hub_beam_model
from ..models.variants import VARIANTS
from ..simulation import spin_up
from ..simulation.cascade import cascade

if TYPE_CHECKING:
    from ..simulation import SimulationOptions
from ._common import (
    ModelChoice,
    ProgressReporter,
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    library_default,
    mode_option,
    model_option,
    out_dir_option,
    parse_range,
    resolve_beam,
)

DEFAULT_TARGET_SPEED_RATIO = 0.5
"""``simulate``'s hub speed when neither a ratio nor a physical speed is given."""


def _options(
    rtol: float | None, atol: float | None, sample_interval: float | None = None
) -> SimulationOptions:
    from ..simulation import SimulationOptions

    kw: dict[str, Any] = {}
    if rtol is not None:
        kw["rtol"] = rtol
    if atol is not None:
        kw["atol"] = atol
    if sample_interval is not None:
        kw["sample_rate"] = 1.0 / _validate.real("sample-interval", sample_interval, minimum=0.0)
    return SimulationOptions(**kw)


def _model(name: str, mode: int, n_modes: int, beam):
    """The single-mode model of ``mode`` (``n_modes = 1``) or the N-mode model."""
    if n_modes == 1:
        return hub_beam_model(name, mode, beam)
    from ..models.nmode import multimode_model

    if mode > n_modes:
        raise InputError(f"mode: must be <= --n-modes {n_modes}, got {mode}")
    return multimode_model(name, n_modes, beam)


def _speed(target: float | None, final_speed: float | None, rpm: float | None) -> tuple:
    """``(speed_ratio, final_speed_rad_s)``: exactly one is set (ratio by default)."""
    given = [x is not None for x in (target, final_speed, rpm)]
    if sum(given) > 1:
        raise InputError("rpm: give one of --target-speed-ratio, --final-speed (rad/s) and --rpm")
    if final_speed is not None:
        return None, _validate.real("final-speed", final_speed, minimum=0.0)
    if rpm is not None:
        return None, _validate.real("rpm", rpm, minimum=0.0) * 2.0 * math.pi / 60.0
    return (DEFAULT_TARGET_SPEED_RATIO if target is None else target), None


def _n_modes_option(func):
    return click.option(
        "--n-modes",
        type=click.IntRange(min=1, max=40),
        default=1,
        show_default=True,
        help="Cantilever modes in the basis; 1 = the paper's single-mode model of --mode. "
        "With more, --mode is the mode whose omega_n measures speeds and frequencies.",
    )(func)


def _tolerance_options(func):
    func = click.option(
        "--atol", type=float, default=None, help="Absolute tolerance (default: SimulationOptions)."
    )(func)
    return click.option(
        "--rtol", type=float, default=None, help="Relative tolerance (default: SimulationOptions)."
    )(func)


def _duration_options(target: Callable, text: str) -> Callable[[Callable], Callable]:
    """``--duration`` (``target``'s default, help ``text``) and ``--pulse-duration``."""

    def apply(func: Callable) -> Callable:
        func = click.option(
            "--pulse-duration",
            type=float,
            default=None,
            help="Torque pulse tau (s); default 2 nonrotating periods of the mode.",
        )(func)
        return click.option(
            "--duration",
            type=float,
            default=library_default(target, "duration"),
            show_default=True,
            help=text,
        )(func)

    return apply


def _plot_run(result, stem: Path) -> list[Path]:
    from ..io import save_figure
    from ..plots.simulation import plot_run

    return save_figure(plot_run(result), stem)


@click.command("simulate", short_help="Spin-up or prescribed-motion simulation; FFT of q(t).")
@model_option
@mode_option
@_n_modes_option
@click.option(
    "--target-speed-ratio",
    type=float,
    default=None,
    help=f"Hub speed to reach, Omega = theta_dot / omega_n [default: "
    f"{DEFAULT_TARGET_SPEED_RATIO}].",
)
@click.option(
    "--final-speed",
    type=float,
    default=None,
    help="Hub speed to reach in rad/s (instead of --target-speed-ratio).",
)
@click.option("--rpm", type=float, default=None, help="Hub speed to reach in rev/min (instead).")
@click.option(
    "--sample-interval",
    type=float,
    default=None,
    help="Output sample interval (s) [default: 16 samples per period of the highest "
    "linear frequency]. The JSON then also carries the time series t (s), "
    "tip_deflection_m (m, hub frame) and theta_dot (rad/s).",
)
@_duration_options(spin_up, "Simulated time (s).")
@click.option(
    "--hub",
    type=click.Choice(["free", "prescribed"]),
    default="free",
    show_default=True,
    help="free: torque spin-up, hub free after it (eq. 36); prescribed: the "
    "smooth spin-up theta = (W/T_s)[t^2/2 + (T_s/2pi)^2 (cos(2 pi t/T_s) - 1)] over "
    "T_s = --ramp-time, then held speed W.",
)
@click.option(
    "--ramp-time",
    type=float,
    default=None,
    help="Prescribed hub: spin-up time T_s (s); 0 = constant speed (default: the pulse duration).",
)
@click.option(
    "--initial-deflection",
    type=float,
    default=0.0,
    show_default=True,
    help="Prescribed hub: q(0) = tip/l.",
)
@_tolerance_options
@out_dir_option("Write summary JSON, time series NetCDF and a figure here.")
@beam_option
@json_option
@handle_input_errors
def simulate_cmd(
    model: str,
    mode: int,
    n_modes: int,
    target_speed_ratio: float | None,
    final_speed: float | None,
    rpm: float | None,
    sample_interval: float | None,
    duration: float,
    pulse_duration: float | None,
    hub: str,
    ramp_time: float | None,
    initial_deflection: float,
    rtol: float | None,
    atol: float | None,
    out_dir: str | None,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Spin-up (or prescribed-motion) simulation of one model, 1 or N modes; FFT of q(t).

    Example: rotbeam simulate --model PM --mode 1 --target-speed-ratio 0.5 --duration 10 --json

    Kane's spin-up: rotbeam simulate --beam kane.toml --model KM --n-modes 4 --hub
    prescribed --ramp-time 15 --final-speed 6 --duration 20 --sample-interval 0.05 --json
    """
    from ..simulation import default_pulse_duration, prescribed_motion, spin_up
    from ..simulation.system import system

    m = _model(model, mode, n_modes, resolve_beam(beam_file))
    ref_mode = None if n_modes == 1 else mode
    ratio, speed = _speed(target_speed_ratio, final_speed, rpm)
    options = _options(rtol, atol, sample_interval)
    omega_n = system(m, ref_mode).omega_n
    if hub == "free":
        result = spin_up(
            m,
            ratio if speed is None else speed / omega_n,
            mode=ref_mode,
            duration=duration,
            pulse_duration=pulse_duration,
            options=options,
        )
    else:
        ramp = (
            default_pulse_duration(omega_n)
            if ramp_time is None
            else _validate.real("ramp-time", ramp_time, minimum=0.0, strict=False)
        )
        result = prescribed_motion(
            m,
            ratio,
            final_speed=speed,
            mode=ref_mode,
            duration=duration,
            ramp_time=ramp,
            initial_deflection=initial_deflection,
            options=options,
        )
    payload = result.to_dict()
    if sample_interval is not None:
        payload.update(result.series())
    if out_dir is not None:
        from ..io import write_json, write_netcdf

        out = Path(out_dir)
        basis = "" if result.n_modes == 1 else f"_{result.n_modes}modes"
        stem = f"simulate_{result.model}_mode{result.mode}{basis}_{result.hub}"
        write_json(out / f"{stem}.json", payload)  # write_json cleans non-finite values
        write_netcdf(out / f"{stem}.nc", result.to_dataset())
        _plot_run(result, out / stem)
        payload["out"] = str(out)
    if as_json:
        echo_json(payload)
        return
    f = payload["vibration_frequency_ratio"]
    basis = "" if result.n_modes == 1 else f" ({result.n_modes}-mode basis)"
    click.echo(
        f"{result.model} mode {result.mode}{basis}, {result.hub} hub: {result.status} "
        f"({result.message})"
    )
    click.echo(
        f"  final speed ratio     {result.final_speed_ratio:.8g} "
        f"(target {result.target_speed_ratio:g})"
    )
    if f is not None:
        click.echo(f"  vibration freq ratio  {f:.6f}  (omega / omega_n)")
        click.echo(f"  tip amplitude         {payload['tip_amplitude']:.6g}  (q = tip / l)")
    click.echo(f"  energy drift          {result.energy_drift:.3g}")


@click.command(
    "cascade", short_help="Spin-up spectra over preset speeds as a waterfall (Figs. 3-6)."
)
@click.option(
    "--model",
    "models",
    multiple=True,
    type=ModelChoice([*VARIANTS, "all"], case_sensitive=False),
    default=("PM",),
    show_default=True,
    help="Axial-shortening model; repeat it, or 'all'.",
)
@mode_option
@_n_modes_option
@click.option(
    "--speed-ratios",
    default="0.1:1.5:15",
    show_default=True,
    help="START:STOP:COUNT or a comma list of Omega = theta_dot / omega_n.",
)
@_duration_options(cascade, "Simulated time per run (s).")
@click.option(
    "--max-frequency-ratio",
    type=float,
    default=None,
    help="Upper end of the stored spectrum (omega / omega_n).",
)
@_tolerance_options
@out_dir_option("Output folder (NetCDF data, peaks CSV, waterfall PNG+SVG).", required=True)
@beam_option
@json_option
@handle_input_errors
def cascade_cmd(
    models: tuple[str, ...],
    mode: int,
    n_modes: int,
    speed_ratios: str,
    duration: float,
    pulse_duration: float | None,
    max_frequency_ratio: float | None,
    rtol: float | None,
    atol: float | None,
    out_dir: str,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Spin-up spectra over preset speeds, stacked as a waterfall (paper Figs. 3-6).

    Example: rotbeam cascade --model PM --mode 1 --speed-ratios 0.1:1.5:15 --duration 10 --out DIR
    """
    from ..io import save_figure, write_csv, write_netcdf
    from ..plots.cascade import waterfall
    from ..simulation.cascade import cascade

    names = (
        list(VARIANTS)
        if any(m.lower() == "all" for m in models)
        else list(dict.fromkeys(m.upper() for m in models))
    )
    speeds = parse_range(speed_ratios, "speed-ratios")
    if len(speeds) > 10_000:
        raise InputError(f"speed-ratios: at most 10000 speeds, got {len(speeds)}")
    beam = resolve_beam(beam_file)
    total = len(names) * len(speeds)
    report = ProgressReporter()
    report("cascade", 0, 1, f"{total} spin-up runs")

    def progress(done: int, _total: int) -> None:
        report("cascade", done, total, "spin-up runs")

    result = cascade(
        names,
        mode,
        speeds,
        beam=beam,
        duration=duration,
        pulse_duration=pulse_duration,
        options=_options(rtol, atol),
        max_frequency_ratio=max_frequency_ratio,
        progress=progress,
        n_modes=n_modes,
    )
    report("cascade", 1, 1, f"{total} spin-up runs done")
    out = Path(out_dir)
    stem = f"cascade_mode{result.mode}" + ("" if n_modes == 1 else f"_{n_modes}modes")
    files = [write_netcdf(out / f"{stem}.nc", result.to_dataset())]
    rows = []
    for i, name in enumerate(result.models):
        for j, s in enumerate(result.speed_ratio):
            rows.append(
                [
                    name,
                    float(s),
                    str(result.status[i, j]),
                    float(result.final_speed_ratio[i, j]),
                    float(result.peak_frequency_ratio[i, j]),
                    float(result.peak_amplitude[i, j]),
                    float(result.energy_drift[i, j]),
                    float(result.time_reached[i, j]),
                ]
            )
    files.append(
        write_csv(
            out / f"{stem}_peaks.csv",
            [
                "model",
                "speed_ratio",
                "status",
                "final_speed_ratio",
                "peak_frequency_ratio",
                "peak_amplitude",
                "energy_drift",
                "time_reached_s",
            ],
            rows,
        )
    )
    for name in result.models:
        files += save_figure(waterfall(result, name), out / f"{stem}_{name}")
    payload = {
        "mode": result.mode,
        "n_modes": result.n_modes,
        "models": list(result.models),
        "speed_ratios": [float(s) for s in result.speed_ratio],
        "status": {n: [str(s) for s in result.status[i]] for i, n in enumerate(result.models)},
        "peak_frequency_ratio": {
            n: [float(x) for x in result.peak_frequency_ratio[i]]
            for i, n in enumerate(result.models)
        },
        "max_energy_drift": float(result.energy_drift.max()),
        "files": [str(f) for f in files],
    }
    if as_json:
        echo_json(payload)
        return
    click.echo(
        f"cascade mode {result.mode}: {', '.join(result.models)} x {len(speeds)} "
        f"speeds; wrote {len(files)} files to {out}"
    )
