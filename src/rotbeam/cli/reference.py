"""``rotbeam reference`` and ``rotbeam adjudicate`` (Exudyn reference, optional extra)."""

from __future__ import annotations

import math
from pathlib import Path

import click
import numpy as np

from ..errors import InputError
from ..limits import MAX_REFERENCE_MODE
from ..reference import ENGINES, ReferenceOptions
from ..reference.adjudicate import AdjudicationOptions
from ..reference.blade_options import DEFAULT_TIP_FRACTION, BladeReferenceOptions
from ..reference.blade_table import (
    TABLE_MODES,
    TABLE_SPEED_FRACTIONS,
    TABLE_TIP_FRACTIONS,
)
from ._common import (
    beam_option,
    echo_json,
    fail,
    handle_input_errors,
    json_option,
    library_default,
    resolve_beam,
)
from .reference_blade import blade_reference_point, floats

_REF = BladeReferenceOptions()


def _need_exudyn() -> None:
    from ..reference import exudyn_available

    if not exudyn_available():
        fail("exudyn is not installed: pip install 'rotbeam[reference]'")


@click.command("reference", short_help="Free-vibration frequency of the geometrically exact beam.")
@click.option(
    "--mode",
    "mode_text",
    default="1",
    show_default=True,
    help=f"Cantilever mode index, 1 to {MAX_REFERENCE_MODE}; with --blade a label of "
    "'rotbeam campbell' "
    "('1st flap', '2nd edge') or a number (1 = lowest mode at --rpm).",
)
@click.option(
    "--speed-ratio",
    type=click.FloatRange(min=0.0),
    default=1.0,
    show_default=True,
    help="Omega = theta_dot / omega_n of the mode.",
)
@click.option(
    "--amplitude",
    type=click.FloatRange(min=0.0, min_open=True),
    default=0.1,
    show_default=True,
    help="Initial tip deflection / l.",
)
@click.option(
    "--elements",
    type=click.IntRange(min=1),
    default=library_default(ReferenceOptions, "elements"),
    show_default=True,
    help="ANCF cable elements along the beam (equal length). With --blade: the fewest "
    f"elements of the exact rod [default: {_REF.elements}; a node on every station].",
)
@click.option(
    "--steps-per-period",
    type=click.IntRange(min=8),
    default=library_default(ReferenceOptions, "steps_per_period"),
    show_default=True,
    help="Time steps per linear period of the mode (the coarse run; a second run at "
    "half the step is Richardson-extrapolated). With --blade: of the main run [default: "
    f"{_REF.steps_per_period}; a second run at half as many measures the step's error].",
)
@click.option(
    "--axial-stiffness-ratio",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="EA l^2 / EI [default: nearly inextensible at this speed, "
    "root strain <= 1e-3, at least 1e6].",
)
@click.option("--free-hub", is_flag=True, help="Hub free (coupled case) instead of held speed.")
@click.option(
    "--engine",
    type=click.Choice(ENGINES),
    default=library_default(ReferenceOptions, "engine"),
    show_default=True,
    help="Without --blade: the exact beam, rotbeam's rod (held hub; converged, with the "
    "uncertainty of the frequency and its shift) or Exudyn's ANCF cable (the free hub "
    "always uses it).",
)
@click.option(
    "--blade",
    "blade_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Blade file (TOML, BModes .bmi or ElastoDyn): the real blade's geometrically exact "
    "rod (twist, pitch, precone, flap-edge coupling, Coriolis forces), in rpm, m and Hz.",
)
@click.option(
    "--tip-deflection",
    "tip_text",
    default=None,
    help="With --blade: initial tip deflection (m) [default: "
    f"{100 * DEFAULT_TIP_FRACTION:g} % of the blade length]; a comma list with --table.",
)
@click.option(
    "--tip-percent",
    "tip_percent_text",
    default=None,
    help="With --blade: the initial tip deflection in % of the blade length instead of "
    "--tip-deflection; a comma list with --table.",
)
@click.option(
    "--axial-stiffness",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="With --blade: EA (N) [default: nearly inextensible, EA L^2/EI >= "
    f"{_REF.axial_ratio:g} and centrifugal root strain <= {_REF.root_strain:g}]; blade decks' "
    "stand-ins such as 1e16 cannot be integrated.",
)
@click.option(
    "--table",
    "table_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="With --blade: run the grid of --mode/--rpm/--tip-deflection lists [default: "
    f"{', '.join(TABLE_MODES)}; {', '.join(f'{x:g}' for x in TABLE_SPEED_FRACTIONS)} times "
    f"the blade's rated speed; {', '.join(f'{100 * x:g}' for x in TABLE_TIP_FRACTIONS)} % of "
    "the blade length] and write the exact-beam table (JSON) point by point; a rerun "
    "resumes it.",
)
@click.option(
    "--prescribed-spin-up",
    is_flag=True,
    help="Instead of a free vibration: spin the straight beam up from rest along "
    "theta = (W/T_s)[t^2/2 + (T_s/2pi)^2 (cos(2 pi t/T_s) - 1)], then hold W; "
    "prints the hub-frame tip deflection (Kane, Ryan & Banerjee 1987).",
)
@click.option("--ramp-time", type=float, default=None, help="Spin-up: T_s (s).")
@click.option("--final-speed", type=float, default=None, help="Spin-up: W (rad/s).")
@click.option(
    "--rpm",
    "rpm_text",
    default=None,
    help="With --blade: held rotor speed (rpm) [default: the blade file's], a comma list "
    "with --table. Spin-up: W in rev/min (instead of --final-speed).",
)
@click.option("--duration", type=float, default=None, help="Spin-up: simulated time (s).")
@click.option("--sample-interval", type=float, default=None, help="Spin-up: output interval (s).")
@click.option(
    "--time-step",
    type=float,
    default=None,
    help="Spin-up: largest time step (s) [default: SpinUpOptions].",
)
@beam_option
@json_option
@handle_input_errors
def reference_cmd(
    mode_text: str,
    speed_ratio: float,
    amplitude: float,
    elements: int,
    steps_per_period: int,
    axial_stiffness_ratio: float | None,
    free_hub: bool,
    engine: str,
    blade_file: str | None,
    tip_text: str | None,
    tip_percent_text: str | None,
    axial_stiffness: float | None,
    table_file: str | None,
    prescribed_spin_up: bool,
    ramp_time: float | None,
    final_speed: float | None,
    rpm_text: str | None,
    duration: float | None,
    sample_interval: float | None,
    time_step: float | None,
    beam_file: str | None,
    as_json: bool,
) -> None:
    """Free vibration (frequency) or prescribed spin-up of the exact (Exudyn ANCF) beam.

    Example: rotbeam reference --beam kane.toml --prescribed-spin-up --ramp-time 15
    --final-speed 6 --duration 20 --sample-interval 0.05 --json

    With --blade: a real blade as a geometrically exact rod at a held rotor speed,
    released in one mode; frequency in Hz, its amplitude shift and both uncertainties,
    tip deflection in m. Example: rotbeam reference --blade examples/nrel5mw_blade.toml
    --mode "1st flap" --rpm 12.1 --tip-deflection 3 --json
    """
    if blade_file is not None:  # the blade's exact rod is rotbeam's own (no Exudyn)
        if prescribed_spin_up:
            fail("--prescribed-spin-up: not used with --blade")
        blade_reference_point(
            click.get_current_context(),
            blade_file,
            mode_text,
            rpm_text,
            tip_text,
            tip_percent_text,
            axial_stiffness,
            table_file,
            elements,
            steps_per_period,
            as_json,
        )
        return
    needs_blade = (
        ("--tip-deflection", tip_text),
        ("--tip-percent", tip_percent_text),
        ("--table", table_file),
    )
    for name, value in needs_blade:
        if value is not None:
            fail(f"{name}: needs --blade")
    if axial_stiffness is not None:
        fail("--axial-stiffness: needs --blade (use --axial-stiffness-ratio)")
    if engine == "exudyn" or free_hub or prescribed_spin_up:
        _need_exudyn()
    rpm_list = None if rpm_text is None else floats("--rpm", rpm_text)
    if rpm_list is not None and len(rpm_list) != 1:
        fail("--rpm: one speed")
    rpm = None if rpm_list is None else rpm_list[0]
    if prescribed_spin_up:
        _spin_up(
            elements,
            axial_stiffness_ratio,
            free_hub,
            ramp_time,
            final_speed,
            rpm,
            duration,
            sample_interval,
            time_step,
            resolve_beam(beam_file),
            as_json,
        )
        return
    spin_only: dict[str, float | None] = dict(
        ramp_time=ramp_time,
        final_speed=final_speed,
        rpm=rpm,
        duration=duration,
        sample_interval=sample_interval,
        time_step=time_step,
    )
    for key, number in spin_only.items():
        if number is not None:
            raise InputError(
                f"{key.replace('_', '-')}: only with --prescribed-spin-up"
                f"{' or --blade' if key == 'rpm' else ''} (the free "
                f"vibration is sized in periods: --steps-per-period)"
            )
    try:
        mode = int(mode_text)
    except ValueError:
        fail(f"--mode: a mode index >= 1 without --blade, got {mode_text!r}")
    if mode < 1:
        fail(f"--mode: must be >= 1, got {mode}")
    from ..reference import ReferenceOptions, reference_frequency

    opts = ReferenceOptions(
        elements=elements,
        steps_per_period=steps_per_period,
        axial_stiffness_ratio=axial_stiffness_ratio,
        free_hub=free_hub,
        engine="exudyn" if free_hub else engine,
    )
    r = reference_frequency(
        mode, speed_ratio, amplitude, options=opts, beam=resolve_beam(beam_file)
    )
    payload = {
        "frequency_ratio": r.frequency_ratio,
        "tip_amplitude": r.tip_amplitude,
        "elements": r.elements,
        "status": r.status,
        "mode": r.mode,
        "speed_ratio": r.speed_ratio,
        "hub": r.hub,
        "steps": r.steps,
        "axial_stiffness_ratio": r.axial_stiffness_ratio,
        "mixing": r.mixing,
        "engine": r.engine,
        "shift_rel": r.shift_rel,
        "uncertainty_rel": r.uncertainty_rel,
        "shift_uncertainty_rel": r.shift_uncertainty_rel,
        "cpu_time": r.cpu_time,
        "wall_time": r.wall_time,
        "message": r.message,
    }
    if as_json:
        echo_json(payload)
        return
    unc = "" if r.uncertainty_rel is None else f" +- {r.uncertainty_rel:.1e} (relative)"
    shift = (
        ""
        if r.shift_rel is None
        else f", amplitude shift {1e6 * r.shift_rel:+.1f} ppm"
        + ("" if r.shift_uncertainty_rel is None else f" +- {1e6 * r.shift_uncertainty_rel:.1f}")
    )
    click.echo(
        f"mode {r.mode}, Omega = {r.speed_ratio:g}, hub {r.hub}: omega/omega_n = "
        f"{r.frequency_ratio:.7f}{unc}{shift} (tip amplitude {r.tip_amplitude:.4g} l, "
        f"{r.engine}, {r.status}: {r.message}; {r.cpu_time:.1f} s CPU)"
    )


def _spin_up(
    elements,
    axial_stiffness_ratio,
    free_hub,
    ramp_time,
    final_speed,
    rpm,
    duration,
    sample_interval,
    time_step,
    beam,
    as_json,
) -> None:
    """``reference --prescribed-spin-up``: the exact beam under the smooth hub spin-up."""
    from ..reference.prescribed import SpinUpOptions, prescribed_spin_up

    if free_hub:
        raise InputError("free-hub: the spin-up prescribes the hub motion; drop --free-hub")
    for name, value in (("ramp-time", ramp_time), ("duration", duration)):
        if value is None:
            raise InputError(f"{name}: required with --prescribed-spin-up")
    if (final_speed is None) == (rpm is None):
        raise InputError("final-speed: give one of --final-speed (rad/s) and --rpm")
    speed = final_speed if rpm is None else rpm * 2.0 * math.pi / 60.0
    kw: dict = {"elements": elements}
    if time_step is not None:
        kw["time_step"] = time_step
    if axial_stiffness_ratio is not None:
        kw["axial_stiffness"] = axial_stiffness_ratio * beam.flexural_rigidity / beam.length**2
    extra = {} if sample_interval is None else {"sample_interval": sample_interval}
    r = prescribed_spin_up(
        beam,
        final_speed=speed,
        ramp_time=ramp_time,
        duration=duration,
        options=SpinUpOptions(**kw),
        **extra,
    )
    payload = r.summary()
    if as_json:
        echo_json(payload)
        return
    click.echo(
        f"exact beam, spin-up to {r.final_speed:g} rad/s over {r.ramp_time:g} s: {r.status} "
        f"({r.message})"
    )
    if r.success:
        for t in np.linspace(0.0, r.duration, 9):
            click.echo(f"  t = {t:7.3f} s  tip deflection = {float(r.at(t)):+.5f} m")


@click.command(
    "adjudicate", short_help="Error of each model against the exact beam: table and figure."
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    required=True,
    help="Output folder for adjudication.csv, adjudication.md and adjudication_error.png/.svg.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="Modes 1 and 2, speeds 0 and 1, amplitudes 0.01 and 0.2 (mode-1 slopes), 8 elements.",
)
@click.option(
    "--n-modes",
    type=click.IntRange(min=1, max=20),
    default=library_default(AdjudicationOptions, "n_modes"),
    show_default=True,
    help="Cantilever modes N of the N-mode models compared beside the single-mode ones.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=library_default(AdjudicationOptions, "workers"),
    show_default=True,
    help="Parallel processes, one reference run (grid point) each.",
)
@click.option(
    "--start",
    type=click.Choice(["mode", "nnm"]),
    default="mode",
    show_default=True,
    help="mode: the exact beam is released from the single-mode shape and the N-mode "
    "models are timed from it; nnm: the exact beam starts on the KM NNM (12 modes) and "
    "each N-mode model's value is its own NNM frequency at that amplitude.",
)
@beam_option
@handle_input_errors
def adjudicate_cmd(
    out_dir: str, quick: bool, n_modes: int, workers: int, start: str, beam_file: str | None
) -> None:
    """Error of CM/PM/KM/KPM (1 and N modes) against the reference: table and figure."""
    _need_exudyn()
    from .. import io
    from ..plots.adjudicate import error_figure
    from ..reference.adjudicate import AdjudicationOptions, adjudicate

    kw: dict = dict(n_modes=n_modes, workers=workers)
    if quick:
        kw.update(modes=(1, 2), speed_ratios=(0.0, 1.0), amplitudes=(0.01, 0.2), elements=8)
    if start == "nnm":
        from ..reference.nnm_adjudication import adjudicate_nnm, nnm_table

        result = adjudicate_nnm(AdjudicationOptions(**kw), beam=resolve_beam(beam_file))
        head, rows = nnm_table(result)
    else:
        result = adjudicate(AdjudicationOptions(**kw), beam=resolve_beam(beam_file))
        head, rows = result.table()
    out = Path(out_dir)
    io.write_csv(out / "adjudication.csv", head, rows)
    started = (
        "the exact beam and the N-mode models on the KM NNM (12 modes) / their own NNMs"
        if start == "nnm"
        else "released from the single-mode shape"
    )
    note = (
        f"Held hub speed, {started}. "
        f"Reference: Exudyn ANCF, {result.options.elements} elements, "
        f"{result.options.steps_per_period} steps/period + Richardson; N = "
        f"{result.options.n_modes}. Modes 2-3: tip amplitude with the maximum slope of "
        "mode 1 at mode1_amplitude. Errors = f_model/f_reference - 1; '-' = no value "
        f"(unstable). Wall time {result.wall_time:.0f} s.\n\n"
    )
    io.write_text(out / "adjudication.md", note + markdown_table(head, rows))
    io.write_json(out / "adjudication.json", provenance(result, quick, beam_file, out, start))
    io.save_figure(error_figure(result), out / "adjudication_error")
    click.echo(
        f"wrote {out / 'adjudication.csv'}, adjudication.json, adjudication.md, "
        f"adjudication_error.png/svg ({result.wall_time:.0f} s)"
    )


def provenance(result, quick: bool, beam_file: str | None, out: Path, start: str = "mode") -> dict:
    """What produced ``adjudication.csv``: version, command, options, beam, digest.

    Written beside the CSV as ``adjudication.json``; ``rotbeam paper`` reports it with
    the table it ships (``rotbeam/data/adjudication_table2.json``).
    """
    import datetime
    import hashlib
    from dataclasses import asdict

    from .. import __version__
    from ..blade.beam import TABLE2

    opts = result.options
    command = ["rotbeam", "adjudicate", "--out", "DIR"]
    if quick:
        command.append("--quick")
    if opts.n_modes != 6:
        command += ["--n-modes", str(opts.n_modes)]
    if start != "mode":
        command += ["--start", start]
    if beam_file is not None:
        command += ["--beam", str(beam_file)]
    beam = TABLE2 if beam_file is None else resolve_beam(beam_file)
    csv = (out / "adjudication.csv").read_bytes()
    return {
        "generator": "rotbeam adjudicate",
        "rotbeam_version": __version__,
        "command": " ".join(command),
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "wall_time_s": result.wall_time,
        "options": {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(opts).items()},
        "beam": beam.beam_record(),
        "csv_sha256": hashlib.sha256(csv).hexdigest(),
    }


def markdown_table(head: list[str], rows: list[list]) -> str:
    """Markdown table of the adjudication (frequencies 5 decimals, errors in %)."""

    def cell(name: str, x) -> str:
        if isinstance(x, float):
            if x != x:
                return "-"
            if name.endswith("_error"):
                pct = round(100 * x, 2) + 0.0  # + 0.0: no "-0.00%"
                return f"{pct:+.2f}%" if pct else "0.00%"
            return f"{x:.3g}" if name in ("reference_mixing", "axial_ratio") else f"{x:.6g}"
        return str(x)

    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cell(h, x) for h, x in zip(head, r)) + " |" for r in rows]
    return "\n".join(lines) + "\n"
