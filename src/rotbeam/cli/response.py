"""``rotbeam response``: forced frequency response by HB and continuation (1 or N modes)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .. import _validate
from ..models.single import constant_speed_equation
from ..response.continuation import ContinuationOptions
from ..response.forced import frequency_response, modal_frequency_response
from ..response.harmonic import MAX_HARMONICS
from ..response.polynomial import LOADS
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    library_default,
    mode_option,
    model_option,
    out_dir_option,
    resolve_beam,
    speed_ratio_option,
)
from ._common import speed_ratio as checked_speed_ratio


@click.command("response", short_help="Forced response with stability and folds (Figs. 13-15).")
@model_option
@mode_option
@speed_ratio_option("Hub speed over the mode's nonrotating frequency, Omega.")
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
    default=library_default(modal_frequency_response, "damping"),
    show_default=True,
    help="Viscous damping ratio zeta (>= 0; the paper uses 0).",
)
@click.option(
    "--harmonics",
    type=int,
    default=library_default(frequency_response, "harmonics"),
    show_default=True,
    help=f"Highest harmonic H, 1 to {MAX_HARMONICS} (all harmonics 0..H are balanced).",
)
@click.option("--odd-only", is_flag=True, help="Balance odd harmonics only.")
@click.option(
    "--freq-range",
    "freq_range",
    type=float,
    nargs=2,
    default=library_default(frequency_response, "freq_range"),
    show_default=True,
    help="Excitation frequency range, ratio to omega_n.",
)
@click.option(
    "--n-modes",
    "n_modes",
    type=int,
    default=1,
    show_default=True,
    help="Cantilever modes 1..N in the basis (1: the paper's eq. 40 of --mode alone).",
)
@click.option(
    "--load",
    default="mode",
    show_default=True,
    help="With --n-modes > 1: the force on mode --mode alone ('mode'), a spanwise load "
    f"({', '.join(LOADS[1:])}) projected on the modes, or a mode number.",
)
@click.option(
    "--max-step",
    "max_step",
    type=float,
    default=ContinuationOptions.max_step,
    show_default=True,
    help="Largest arc-length step of the continuation (smaller: denser points).",
)
@click.option(
    "--frequencies",
    "frequencies",
    multiple=True,
    help="Report every coexisting solution, with stability, at these excitation "
    "frequencies (repeat or comma list, ratio to omega_n).",
)
@click.option(
    "--max-amplitude",
    type=float,
    default=library_default(ContinuationOptions, "max_amplitude"),
    show_default=True,
    help="Stop a branch when max|q| exceeds this.",
)
@click.option(
    "--backbone/--no-backbone",
    default=True,
    show_default=True,
    help="Overlay the HB backbone on the figure.",
)
@out_dir_option("Write response.csv, response.nc and response.png/.svg here.")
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
    n_modes: int,
    load: str,
    max_step: float,
    frequencies: tuple[str, ...],
    max_amplitude: float,
    backbone: bool,
    out_dir: str | None,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Frequency-response curve with stability and folds (paper Figs. 13-15).

    With --n-modes N > 1 the N-mode held-speed model is balanced (all modes coupled,
    modal damping --damping on each); the amplitude is the tip deflection / l.

    Example: rotbeam response --model PM --mode 1 --force 0.005 --damping 0.01 --json
    (the default damping is the library's, 0: the paper's undamped eq. 40)
    """
    from ..response import backbone_hb, frequency_response, modal_frequency_response, solutions_at

    speed_ratio = checked_speed_ratio(speed_ratio)
    _validate.integer("harmonics", harmonics, minimum=1, maximum=MAX_HARMONICS)
    _validate.real("max-amplitude", max_amplitude, minimum=0.0)
    n_modes = _validate.integer("n-modes", n_modes, minimum=1, maximum=40)
    _validate.real("max-step", max_step, minimum=0.0, maximum=1.0)
    load_spec: str | int = int(load) if load.isdigit() else load
    if n_modes == 1 and load != "mode":
        _validate.integer("n-modes", 1, minimum=2)  # a load shape needs N > 1
    probe = []
    for text in frequencies:
        for item in text.replace(",", " ").split():
            try:
                value = float(item)
            except ValueError:
                value = float("nan")
            probe.append(_validate.real("frequencies", value, minimum=0.0))
    opts = ContinuationOptions(
        max_amplitude=max_amplitude,
        max_step=max_step,
        initial_step=min(ContinuationOptions.initial_step, max_step),
        min_step=min(ContinuationOptions.min_step, max_step),
    )
    beam = resolve_beam(beam_file)
    system = None
    if n_modes == 1:
        eq = constant_speed_equation(model, mode, speed_ratio, beam)
        curve = frequency_response(
            eq,
            force=force,
            damping=damping,
            harmonics=harmonics,
            odd_only=odd_only,
            freq_range=freq_range,
            options=opts,
        )
    else:
        from ..models.nmode import multimode_model
        from ..response.polynomial import load_vector

        _validate.integer("mode", mode, minimum=1, maximum=n_modes)
        curve = modal_frequency_response(
            model,
            mode,
            n_modes,
            speed_ratio,
            force=force,
            damping=damping,
            load=load_spec,
            beam=beam,
            harmonics=harmonics,
            odd_only=odd_only,
            freq_range=freq_range,
            options=opts,
        )
        system = multimode_model(model, n_modes, beam).held_speed(
            speed_ratio,
            mode=mode,
            force=force * load_vector(n_modes, load_spec, mode=mode),
            damping=damping,
        )
    at = solutions_at(curve, probe, system=system, options=opts) if probe else []
    files: list[str] = []
    if out_dir is not None:
        import numpy as np

        from ..io import save_figure, write_json
        from ..plots.response import plot_response

        out = Path(out_dir)
        top = min(float(np.max(curve.amplitude, initial=0.1)), 1.0)
        bb: Any = None  # a BackboneResult, or the NNM backbone's two arrays
        if backbone and n_modes == 1:
            bb = backbone_hb(eq, np.linspace(0.0, top, 60), harmonics=harmonics)
        elif backbone:
            from types import SimpleNamespace

            from ..nnm import nnm_backbone

            nb = nnm_backbone(
                model, mode, n_modes, speed_ratio, np.linspace(0.0, top, 60),
                harmonics=harmonics, stability=False, beam=beam,
            )  # fmt: skip
            bb = SimpleNamespace(frequency=nb.frequency_ratio, amplitude=nb.amplitude)
        files += [
            str(curve.to_csv(out / "response.csv")),
            str(curve.save(out / "response.nc")),
            str(write_json(out / "folds.json", [f.as_dict() for f in curve.folds])),
        ]
        if bb is not None and hasattr(bb, "to_csv"):
            files.append(str(bb.to_csv(out / "backbone.csv")))
        fig = plot_response(curve, bb, model=model, label=f"{model.upper()} mode {mode}")
        fig.axes[0].set_title(
            f"{model.upper()} mode {mode} ({n_modes} modes), Omega = {speed_ratio:g}, "
            f"F = {force:g}, zeta = {damping:g}, H = {harmonics}",
            fontsize=9,
        )
        files += [str(p) for p in save_figure(fig, out / "response")]
    payload = {
        "model": model.upper(),
        "mode": mode,
        "speed_ratio": speed_ratio,
        "force": force,  # the inputs as given; derived values under their own names
        "damping": damping,
        "largest_modal_force": curve.force,
        "harmonics": harmonics,
        "n_modes": n_modes,
        "load": load if n_modes > 1 else "mode",
        "points": [{k: p[k] for k in ("frequency", "amplitude", "stable")} for p in curve.points()],
        "folds": [f.as_dict() for f in curve.folds],
        "solutions_at": at,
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
    for entry in at:
        sols = ", ".join(
            f"{s['amplitude']:.6f} ({'stable' if s['stable'] else 'unstable'})"
            for s in entry["solutions"]
        )
        click.echo(f"  at w = {entry['frequency']:g}: {sols or 'no solution on the curve'}")
    for p in files:
        click.echo(f"  wrote {p}")
