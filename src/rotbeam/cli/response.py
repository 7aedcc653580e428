"""``rotbeam response``: forced frequency response of eq. (40) by HB and continuation."""

from __future__ import annotations

from pathlib import Path

import click

from .. import _validate
from ..models import constant_speed_equation
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    mode_option,
    model_option,
    resolve_beam,
)
from ._common import speed_ratio as checked_speed_ratio


@click.command("response")
@model_option
@mode_option
@click.option(
    "--speed-ratio",
    "speed_ratio",
    type=float,
    default=1.0,
    show_default=True,
    help="Hub speed over the mode's nonrotating frequency, Omega.",
)
@click.option(
    "--force",
    type=float,
    default=0.005,
    show_default=True,
    help="Forcing amplitude F of eq. (40) (dimensionless, > 0).",
)
@click.option(
    "--damping",
    type=float,
    default=0.01,
    show_default=True,
    help="Viscous damping ratio zeta (>= 0; the paper uses 0).",
)
@click.option(
    "--harmonics",
    type=int,
    default=5,
    show_default=True,
    help="Highest harmonic H (all harmonics 0..H are balanced).",
)
@click.option("--odd-only", is_flag=True, help="Balance odd harmonics only.")
@click.option(
    "--freq-range",
    "freq_range",
    type=float,
    nargs=2,
    default=(0.8, 2.5),
    show_default=True,
    help="Excitation frequency range, ratio to omega_n.",
)
@click.option(
    "--max-amplitude",
    type=float,
    default=1.0,
    show_default=True,
    help="Stop a branch when max|q| exceeds this.",
)
@click.option(
    "--backbone/--no-backbone",
    default=True,
    show_default=True,
    help="Overlay the HB backbone on the figure.",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Write response.csv, response.nc and response.png/.svg here.",
)
@beam_option
@json_option
@handle_input_errors
def response_cmd(
    model: str,
    mode: int,
    speed_ratio: float,
    force: float,
    damping: float,
    harmonics: int,
    odd_only: bool,
    freq_range: tuple[float, float],
    max_amplitude: float,
    backbone: bool,
    out_dir: str | None,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Frequency-response curve with stability and folds (paper Figs. 13-15).

    Example: rotbeam response --model PM --mode 1 --force 0.005 --damping 0.01 --json
    """
    from ..response import ContinuationOptions, backbone_hb, frequency_response

    speed_ratio = checked_speed_ratio(speed_ratio)
    _validate.integer("harmonics", harmonics, minimum=1, maximum=200)
    _validate.real("max-amplitude", max_amplitude, minimum=0.0)
    eq = constant_speed_equation(model, mode, speed_ratio, resolve_beam(beam_file))
    curve = frequency_response(
        eq,
        force=force,
        damping=damping,
        harmonics=harmonics,
        odd_only=odd_only,
        freq_range=freq_range,
        options=ContinuationOptions(max_amplitude=max_amplitude),
    )
    files: list[str] = []
    if out_dir is not None:
        import numpy as np

        from ..io import save_figure, write_json
        from ..plots.response import plot_response

        out = Path(out_dir)
        bb = (
            backbone_hb(
                eq,
                np.linspace(0.0, float(np.max(curve.amplitude, initial=0.1)), 60),
                harmonics=harmonics,
            )
            if backbone
            else None
        )
        files += [
            str(curve.to_csv(out / "response.csv")),
            str(curve.save(out / "response.nc")),
            str(write_json(out / "folds.json", [f.as_dict() for f in curve.folds])),
        ]
        if bb is not None:
            files.append(str(bb.to_csv(out / "backbone.csv")))
        fig = plot_response(curve, bb, model=model, label=f"{model.upper()} mode {mode}")
        fig.axes[0].set_title(
            f"{model.upper()} mode {mode}, Omega = {speed_ratio:g}, "
            f"F = {force:g}, zeta = {damping:g}, H = {harmonics}",
            fontsize=9,
        )
        files += [str(p) for p in save_figure(fig, out / "response")]
    payload = {
        "model": model.upper(),
        "mode": mode,
        "speed_ratio": speed_ratio,
        "force": curve.force,
        "damping": curve.damping,
        "harmonics": harmonics,
        "points": [{k: p[k] for k in ("frequency", "amplitude", "stable")} for p in curve.points()],
        "folds": [f.as_dict() for f in curve.folds],
        "status": curve.status,
        "message": curve.message,
        "files": files,
    }
    if as_json:
        echo_json(payload)
        return
    click.echo(
        f"{model.upper()} mode {mode}, Omega = {speed_ratio:g}: {len(curve)} points, "
        f"{len(curve.folds)} folds, status {curve.status} ({curve.message})"
    )
    for f in curve.folds:
        click.echo(f"  fold at w = {f.frequency:.6f}, amplitude {f.amplitude:.6f}")
    for p in files:
        click.echo(f"  wrote {p}")
