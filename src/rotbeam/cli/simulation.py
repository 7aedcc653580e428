"""``rotbeam simulate`` and ``rotbeam cascade`` (issue 3)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from .. import _validate
from ..errors import InputError
from ..models import VARIANTS, hub_beam_model
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    mode_option,
    model_option,
    parse_range,
    resolve_beam,
)


def _options(rtol: float | None, atol: float | None):
    from ..simulation import SimulationOptions

    kw = {}
    if rtol is not None:
        kw["rtol"] = rtol
    if atol is not None:
        kw["atol"] = atol
    return SimulationOptions(**kw)


def _tolerance_options(func):
    func = click.option(
        "--atol", type=float, default=None, help="Absolute tolerance (default: SimulationOptions)."
    )(func)
    return click.option(
        "--rtol", type=float, default=None, help="Relative tolerance (default: SimulationOptions)."
    )(func)


def _plot_run(result, stem: Path) -> list[Path]:
    from ..io import save_figure
    from ..plots.simulation import plot_run

    return save_figure(plot_run(result), stem)


@click.command("simulate")
@model_option
@mode_option
@click.option(
    "--target-speed-ratio",
    type=float,
    default=0.5,
    show_default=True,
    help="Hub speed to reach, Omega = theta_dot / omega_n.",
)
@click.option("--duration", type=float, default=10.0, show_default=True, help="Simulated time (s).")
@click.option(
    "--pulse-duration",
    type=float,
    default=None,
    help="Torque pulse tau (s); default 2 nonrotating periods of the mode.",
)
@click.option(
    "--hub",
    type=click.Choice(["free", "prescribed"]),
    default="free",
    show_default=True,
    help="free: torque spin-up, hub free after it (eq. 36); prescribed: the "
    "smooth spin-up theta(t) of issue 3 over --ramp-time, then held speed.",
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
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Write summary JSON, time series NetCDF and a figure here.",
)
@beam_option
@json_option
@handle_input_errors
def simulate_cmd(
    model: str,
    mode: int,
    target_speed_ratio: float,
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
    """Spin-up (or prescribed-motion) simulation of one model and mode; FFT of q(t).

    Example: rotbeam simulate --model PM --mode 1 --target-speed-ratio 0.5 --duration 10 --json
    """
    from ..simulation import default_pulse_duration, prescribed_motion, spin_up

    m = hub_beam_model(model, mode, resolve_beam(beam_file))
    options = _options(rtol, atol)
    if hub == "free":
        result = spin_up(
            m, target_speed_ratio, duration=duration, pulse_duration=pulse_duration, options=options
        )
    else:
        ramp = (
            default_pulse_duration(m.coefficients.omega_n)
            if ramp_time is None
            else _validate.real("ramp-time", ramp_time, minimum=0.0, strict=False)
        )
        result = prescribed_motion(
            m,
            target_speed_ratio,
            duration=duration,
            ramp_time=ramp,
            initial_deflection=initial_deflection,
            options=options,
        )
    payload = result.summary()
    if out_dir is not None:
        from ..io import write_json, write_netcdf

        out = Path(out_dir)
        stem = f"simulate_{result.model}_mode{result.mode}_{result.hub}"
        write_json(out / f"{stem}.json", _jsonable(payload))
        write_netcdf(out / f"{stem}.nc", result.to_dataset())
        _plot_run(result, out / stem)
        payload["out"] = str(out)
    if as_json:
        echo_json(payload)
        return
    f = payload["vibration_frequency_ratio"]
    click.echo(
        f"{result.model} mode {result.mode}, {result.hub} hub: {result.status} ({result.message})"
    )
    click.echo(
        f"  final speed ratio     {result.final_speed_ratio:.8g} "
        f"(target {result.target_speed_ratio:g})"
    )
    if f is not None:
        click.echo(f"  vibration freq ratio  {f:.6f}  (omega / omega_n)")
        click.echo(f"  tip amplitude         {payload['tip_amplitude']:.6g}  (q = tip / l)")
    click.echo(f"  energy drift          {result.energy_drift:.3g}")


def _jsonable(payload: dict) -> dict:
    import math

    return {
        k: (None if isinstance(v, float) and not math.isfinite(v) else v)
        for k, v in payload.items()
    }


@click.command("cascade")
@click.option(
    "--model",
    "models",
    multiple=True,
    type=click.Choice(list(VARIANTS) + ["all"], case_sensitive=False),
    default=("PM",),
    show_default=True,
    help="Axial-shortening model; repeat it, or 'all'.",
)
@mode_option
@click.option(
    "--speed-ratios",
    default="0.1:1.5:15",
    show_default=True,
    help="START:STOP:COUNT or a comma list of Omega = theta_dot / omega_n.",
)
@click.option(
    "--duration", type=float, default=10.0, show_default=True, help="Simulated time per run (s)."
)
@click.option(
    "--pulse-duration",
    type=float,
    default=None,
    help="Torque pulse tau (s); default 2 nonrotating periods of the mode.",
)
@click.option(
    "--max-frequency-ratio",
    type=float,
    default=None,
    help="Upper end of the stored spectrum (omega / omega_n).",
)
@_tolerance_options
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    required=True,
    help="Output folder (NetCDF data, peaks CSV, waterfall PNG+SVG).",
)
@beam_option
@json_option
@handle_input_errors
def cascade_cmd(
    models: tuple[str, ...],
    mode: int,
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
    from ..cascade import cascade
    from ..io import save_figure, write_csv, write_netcdf
    from ..plots.cascade import waterfall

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
    with click.progressbar(length=total, label="spin-up runs", file=sys.stderr) as bar:
        state = {"done": 0}

        def progress(done: int, _total: int) -> None:
            bar.update(done - state["done"])
            state["done"] = done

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
        )
    out = Path(out_dir)
    stem = f"cascade_mode{result.mode}"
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
