"""``rotbeam frequency`` and ``rotbeam backbone``."""

from __future__ import annotations

from pathlib import Path

import click

from .. import _validate
from ..frequency.curves import METHODS, backbone, frequency_ratio
from ..io import save_figure, write_csv, write_json
from ..models import hub_beam_model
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
from ._common import speed_ratio as checked_speed_ratio

_CLI_METHODS = ("exact", "ttm", "ttm1", "ttm2", "hb1", "hb", "time_domain")


def _method(name: str) -> str:
    return "ttm1" if name == "ttm" else name  # the paper's method is first order


@click.command("frequency")
@model_option
@mode_option
@click.option(
    "--speed-ratio",
    type=float,
    default=1.0,
    show_default=True,
    help="Held hub speed Omega = theta_dot / omega_n (>= 0).",
)
@click.option(
    "--amplitude",
    type=float,
    default=0.1,
    show_default=True,
    help="Tip amplitude A = max|q| = tip deflection / l (>= 0).",
)
@click.option(
    "--method",
    type=click.Choice(_CLI_METHODS),
    default="exact",
    show_default=True,
    help="exact period integral; ttm (= ttm1) / ttm2 time transformation; hb1 "
    "one-term harmonic balance; hb multi-term harmonic balance; time_domain.",
)
@click.option(
    "--harmonics",
    type=click.IntRange(1, 99),
    default=7,
    show_default=True,
    help="Harmonics for --method hb.",
)
@beam_option
@json_option
@handle_input_errors
def frequency_cmd(model, mode, speed_ratio, amplitude, method, harmonics, beam_file, as_json):
    """Nonlinear natural frequency of eq. (38) at a held hub speed (relative to omega_n)."""
    speed_ratio = checked_speed_ratio(speed_ratio)
    amplitude = _validate.real("amplitude", amplitude, minimum=0.0, strict=False, maximum=1.0)
    eq = hub_beam_model(model, mode, resolve_beam(beam_file)).constant_speed(speed_ratio)
    result = frequency_ratio(eq, amplitude, method=_method(method), harmonics=harmonics)
    value, status = result.scalar()
    payload = {
        "frequency_ratio": value,
        "method": method,
        "status": status,
        "model": model.upper(),
        "mode": mode,
        "speed_ratio": speed_ratio,
        "amplitude": amplitude,
        "k1": eq.k1,
        "k3": eq.k3,
        "eps3": eq.eps3,
    }
    if as_json:
        echo_json(payload)
    else:
        text = f"{value:.10g}" if value is not None else status.replace("_", " ")
        click.echo(
            f"{model.upper()} mode {mode}, Omega = {speed_ratio:g}, A = {amplitude:g}: "
            f"omega/omega_n = {text} ({method})"
        )


@click.command("backbone")
@model_option
@mode_option
@click.option(
    "--speed-ratio", type=float, default=1.0, show_default=True, help="Held hub speed ratio."
)
@click.option(
    "--amplitudes",
    default="0:0.3:61",
    show_default=True,
    help="START:STOP:COUNT or a comma list of tip amplitudes.",
)
@click.option(
    "--methods",
    default="exact,ttm1,ttm2,hb1",
    show_default=True,
    help=f"Comma list from {', '.join(METHODS)}.",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    required=True,
    help="Output folder for backbone_<model>_mode<mode>.csv/.png/.svg.",
)
@beam_option
@handle_input_errors
def backbone_cmd(model, mode, speed_ratio, amplitudes, methods, out_dir, beam_file):
    """Frequency versus tip amplitude (paper Figs. 10-12): data and figure."""
    from ..plots.frequency import plot_backbones

    speed_ratio = checked_speed_ratio(speed_ratio)
    amps = parse_range(amplitudes, "amplitudes")
    for a in amps:
        _validate.real("amplitudes", a, minimum=0.0, strict=False, maximum=1.0)
    names = [m.strip() for m in methods.split(",") if m.strip()]
    for m in names:
        if m not in METHODS:
            from ..errors import InputError

            raise InputError(f"methods: each must be one of {', '.join(METHODS)}, got {m!r}")
    bb = backbone(model, mode, speed_ratio, amps, methods=names, beam=resolve_beam(beam_file))
    out = Path(out_dir)
    stem = out / f"backbone_{bb.model}_mode{mode}"
    write_csv(f"{stem}.csv", bb.header(), bb.rows())
    figs = save_figure(plot_backbones([bb]), stem)
    write_json(
        f"{stem}.json",
        {
            "model": bb.model,
            "mode": mode,
            "speed_ratio": speed_ratio,
            "methods": names,
            "points": len(amps),
        },
    )
    click.echo(f"wrote {stem}.csv, " + ", ".join(str(p) for p in figs))
