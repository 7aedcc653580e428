"""``rotbeam coefficients`` and ``rotbeam linear``."""

from __future__ import annotations

import math

import click

from ..coefficients.betas import BETA_NAMES, mode_coefficients
from ..limits import MAX_SPEED_RATIO
from ..models.linear import Hub, linear_frequencies
from ..models.single import hub_beam_model
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    library_default,
    mode_option,
    model_option,
    resolve_beam,
    speed_ratio,
)


@click.command("coefficients", short_help="Corrected beta_1 to beta_13, k and omega_n of one mode.")
@mode_option
@beam_option
@json_option
@handle_input_errors
def coefficients_cmd(mode: int, beam_file: str | None, as_json: bool) -> None:
    """beta_1 ... beta_13, k and omega_n of one mode (corrected definitions)."""
    c = mode_coefficients(mode, resolve_beam(beam_file))
    payload = {name: getattr(c, name) for name in BETA_NAMES}
    payload.update(
        k=c.k,
        omega_n_rad_s=c.omega_n,
        natural_frequency_hz=c.omega_n / (2.0 * math.pi),
        mode=c.mode,
        delta=c.delta,
        beta_squared_per_s2=c.beta_squared,
    )
    if as_json:
        echo_json(payload)
        return
    click.echo(
        f"mode {c.mode}: k = {c.k:.10g}, omega_n = {c.omega_n:.8g} rad/s, "
        f"beta^2 = {c.beta_squared:.8g} s^-2, R_H/l = {c.delta:.6g}"
    )
    for i in range(1, len(BETA_NAMES) + 1):
        click.echo(f"  beta_{i:<3d} {c.beta(i): .12g}")


@click.command("linear", short_help="Linear frequency ratio versus hub speed, hub held or free.")
@model_option
@mode_option
@click.option(
    "--speed-ratio",
    "speed_ratio_",
    type=float,
    multiple=False,
    default=None,
    help=f"Hub speed ratio Omega = theta_dot / omega_n in [0, {MAX_SPEED_RATIO:g}]; more "
    "speeds may follow as MORE_SPEEDS: --speed-ratio 0 0.5 1 [default: 0].",
)
@click.argument("more_speeds", nargs=-1, type=float)
@click.option(
    "--hub",
    type=click.Choice(["held", "free"]),
    default=library_default(linear_frequencies, "hub"),
    show_default=True,
    help="Hub speed held (eq. 37) or hub free after spin-up (coupled eq. 36).",
)
@click.option(
    "--n-modes",
    type=click.IntRange(min=1, max=40),
    default=1,
    show_default=True,
    help="Cantilever modes in the basis (held or free hub); --mode picks the eigenvalue.",
)
@beam_option
@json_option
@handle_input_errors
def linear_cmd(
    model: str,
    mode: int,
    speed_ratio_: float | None,
    more_speeds: tuple[float, ...],
    hub: Hub,
    n_modes: int,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Linear frequency ratio omega/omega_n versus speed ratio Omega = theta_dot/omega_n.

    The speeds are --speed-ratio and the MORE_SPEEDS after it.

    Example: rotbeam linear --model PM --mode 1 --speed-ratio 0 0.5 1 1.5 --json
    """
    speeds = ([] if speed_ratio_ is None else [speed_ratio_]) + list(more_speeds)
    if not speeds:
        speeds = [0.0]
    speeds = [speed_ratio(s) for s in speeds]
    beam = resolve_beam(beam_file)
    m = hub_beam_model(model, mode, beam)
    if n_modes > 1:
        from ..models.linear import multimode_linear_frequencies

        points = multimode_linear_frequencies(
            model, n_modes, speeds, mode=mode, beam=beam, hub=hub
        ).points()
        crit = None
    else:
        result = linear_frequencies(m, speeds, hub=hub)
        points, crit = result.points(), result.critical_speed_ratio
    scales = m.scales  # Omega and omega/omega_n of the measuring mode in rpm and Hz
    for p in points:
        p["speed_rpm"] = scales.rpm(p["speed_ratio"])
        f = p["frequency_ratio"]
        p["frequency_hz"] = None if f is None else scales.hz(f)
    payload = {
        "model": m.variant.name,
        "mode": mode,
        "n_modes": n_modes,
        "hub": hub,
        "natural_frequency_hz": scales.natural_frequency_hz,
        "critical_speed_ratio": crit,
        "critical_speed_rpm": None if crit is None else scales.rpm(crit),
        "points": points,
    }
    if as_json:
        echo_json(payload)
        return
    crit_text = "n/a" if n_modes > 1 else ("none" if crit is None else f"{crit:.6g}")
    click.echo(
        f"{m.variant.name} mode {mode} ({n_modes}-mode basis), hub {hub}; critical "
        f"speed ratio: {crit_text}"
    )
    for p in points:
        f = p["frequency_ratio"]
        text = f"{f:.6f}" if f is not None else "statically unstable"
        click.echo(f"  Omega = {p['speed_ratio']:<8.4g} omega/omega_n = {text}")
