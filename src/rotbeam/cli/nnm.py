"""``rotbeam nnm``: nonlinear normal modes of the N-mode held-speed models."""

from __future__ import annotations

from pathlib import Path

import click

from .. import _validate
from ..response.harmonic import MAX_HARMONICS
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    mode_option,
    model_option,
    out_dir_option,
    parse_amplitudes,
    resolve_beam,
    speed_ratio_option,
)

_DEFAULT_AMPLITUDES = "0:0.2:41"


@click.command("nnm", short_help="Nonlinear normal modes of the N-mode held-speed models.")
@model_option
@mode_option
@click.option(
    "--n-modes",
    "n_modes",
    type=int,
    default=6,
    show_default=True,
    help="Cantilever modes in the basis (1-40).",
)
@speed_ratio_option("Held hub speed over the mode's nonrotating frequency, Omega.")
@click.option(
    "--amplitudes",
    default=_DEFAULT_AMPLITUDES,
    show_default=True,
    help="START:STOP:COUNT or a comma list of tip amplitudes at the turning point (tip/l).",
)
@click.option(
    "--harmonics",
    type=int,
    default=None,
    help=f"Highest harmonic H of the HB series, 1 to {MAX_HARMONICS} (default: the library's).",
)
@click.option(
    "--arclength",
    is_flag=True,
    help="Pseudo-arclength continuation from the linear mode to the largest of "
    "--amplitudes, past folds in amplitude (internal-resonance tongues); the points are "
    "where the step control puts them.",
)
@out_dir_option("Write nnm.csv, nnm.nc, nnm.json and the frequency-amplitude/-energy figures here.")
@beam_option
@json_option
@handle_input_errors
def nnm_cmd(
    model: str,
    mode: int,
    n_modes: int,
    speed_ratio: float,
    amplitudes: str,
    harmonics: int | None,
    arclength: bool,
    out_dir: str | None,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Nonlinear normal mode backbone by harmonic balance, with Floquet stability.

    Frequency against tip amplitude and energy of the periodic orbits continuing a
    linear mode of the N-mode model at held hub speed; internal resonances (the NNM
    meeting a k:1 ratio with another mode) are reported as branch points.

    Example: rotbeam nnm --model KM --mode 2 --n-modes 6 --speed-ratio 1 --json
    """
    from ..nnm import DEFAULT_HARMONICS, nnm_backbone, nnm_branch

    n_modes = _validate.integer("n-modes", n_modes, minimum=1, maximum=40)
    _validate.integer("mode", mode, minimum=1, maximum=n_modes)
    speed_ratio = _validate.real("speed-ratio", speed_ratio, minimum=0.0, strict=False, maximum=1e3)
    H = DEFAULT_HARMONICS if harmonics is None else harmonics
    _validate.integer("harmonics", H, minimum=1, maximum=MAX_HARMONICS)
    amps = parse_amplitudes(amplitudes)
    beam = resolve_beam(beam_file)
    if arclength:
        _validate.real("amplitudes", max(amps), minimum=0.0)  # the branch's end, > 0
        result = nnm_branch(model, mode, n_modes, speed_ratio, max(amps), harmonics=H, beam=beam)
    else:
        result = nnm_backbone(model, mode, n_modes, speed_ratio, amps, harmonics=H, beam=beam)
    payload = {
        "model": result.model,
        "mode": mode,
        "n_modes": n_modes,
        "speed_ratio": speed_ratio,
        "harmonics": H,
        "points": result.points(),
        "branch_points": [b.as_dict() for b in result.branch_points],
        "status": result.status,
        "message": result.message,
    }
    files: list[str] = []
    if out_dir is not None:
        from ..io import save_figure, write_json
        from ..plots.nnm import plot_nnm

        out = Path(out_dir)
        files += [str(result.to_csv(out / "nnm.csv")), str(result.save(out / "nnm.nc"))]
        for axis in ("amplitude", "energy"):
            files += [str(p) for p in save_figure(plot_nnm(result, x=axis), out / f"nnm_{axis}")]
        files.append(str(out / "nnm.json"))
        write_json(out / "nnm.json", {**payload, "files": files})
    payload["files"] = files
    if as_json:
        echo_json(payload)
        return
    click.echo(
        f"{result.model} NNM {mode} ({n_modes} modes, Omega = {speed_ratio:g}, H = {H}): "
        f"{len(result.points())} points, status {result.status} ({result.message})"
    )
    for p in result.points():
        st = "stable" if p["stable"] else "unstable"
        click.echo(
            f"  A = {p['amplitude']:.4f}  w/omega_n = {p['frequency_ratio']:.8f}  "
            f"E = {p['energy']:.6g}  {st}"
        )
    for b in result.branch_points:
        click.echo(
            f"  branch point: {b.ratio} with mode {b.partner_mode} at A = {b.amplitude:.4f}, "
            f"w/omega_n = {b.frequency_ratio:.6f}"
        )
    for f in files:
        click.echo(f"  wrote {f}")
