"""``rotbeam blade``: one report for a blade."""

from __future__ import annotations

import time

import click

from .. import _validate
from ..errors import InputError
from ..studies.blade.exact import (
    COMPUTE_MODES,
    COMPUTE_TIP_PERCENT,
    REFERENCE_CHOICES,
)
from ._common import ProgressReporter, echo_notes, echo_written, handle_input_errors, out_dir_option


@click.command("blade", short_help="Report for a blade: Campbell, shapes, nonlinear frequencies.")
@click.argument("blade_file", type=click.Path(dir_okay=False))
@out_dir_option("Output folder for report.html, summary.json, figures and data.", required=True)
@click.option(
    "--rpm",
    type=float,
    default=None,
    help="Held rotor speed of the nonlinear frequencies (rpm); default the rated speed.",
)
@click.option(
    "--rated-rpm",
    type=float,
    default=None,
    help="Rated rotor speed (rpm), where the Campbell margins are taken; default the file's "
    "rotor speed.",
)
@click.option(
    "--cut-in-rpm",
    type=float,
    default=None,
    help="Cut-in rotor speed (rpm): the operating range is cut-in to rated (default 0 to rated).",
)
@click.option(
    "--exclusion-percent",
    type=float,
    default=None,
    help="Flag every mode within +-X % of an excitation line in the operating range.",
)
@click.option(
    "--max-tip-deflection",
    "max_tip_m",
    type=float,
    default=None,
    help="Largest tip deflection of the backbones (m); default 10 % of the blade length.",
)
@click.option(
    "--max-tip-deflection-percent",
    "max_tip",
    type=float,
    default=None,
    help="The same in % of the blade length, instead of --max-tip-deflection.",
)
@click.option(
    "--n-modes",
    "nmode",
    type=click.IntRange(1, 40),
    default=1,
    show_default=True,
    help="N > 1 adds N-mode backbones (nonlinear normal modes) beside the single-mode ones.",
)
@click.option(
    "--exact",
    "exact_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="JSON list of exact-beam points (direction, mode, rpm, tip_deflection_m, "
    "frequency_hz, status) to adjudicate the models against (instead of --reference).",
)
@click.option(
    "--reference",
    type=click.Choice(REFERENCE_CHOICES),
    default="auto",
    show_default=True,
    help="Exact-beam points of the adjudication. shipped: a table rotbeam ships (NREL 5MW, "
    "IEA 15 MW), when it was computed for this blade (same content, any file name); compute: "
    f"an exact-beam grid for this blade ({', '.join(COMPUTE_MODES)} at the held speed, tip "
    f"deflections {', '.join(f'{x:g}' for x in COMPUTE_TIP_PERCENT)} % of L; under a minute "
    "of CPU per point), written to DIR point by point and resumed by a rerun; auto: shipped, "
    "else compute unless --quick, else none; none: no adjudication.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="Fewer speeds, modes and points (seconds); never computes exact-beam points.",
)
@click.option(
    "--force",
    is_flag=True,
    help="Replace a non-empty output folder (its earlier files are all removed).",
)
@handle_input_errors
def blade_cmd(
    blade_file,
    out_dir,
    rpm,
    rated_rpm,
    cut_in_rpm,
    exclusion_percent,
    max_tip_m,
    max_tip,
    nmode,
    exact_file,
    reference,
    quick,
    force,
):
    """Report for a blade: Campbell diagram, mode shapes, each model's nonlinear frequency.

    BLADE_FILE is the blade (BModes .bmi, ElastoDyn main file or TOML).

    Example: rotbeam blade blade.bmi --out report/
    """
    from pathlib import Path

    from .. import io
    from ..blade import load_blade
    from ..studies.blade import (
        BladeStudyOptions,
        ExactSource,
        exact_points_for,
        load_exact_points,
        run_blade_study,
        write_blade_report,
    )
    from ..studies.blade.exact import EXACT_POINTS_FILE
    from .blade import blade_notes, rotor_speed

    t0 = time.perf_counter()
    io.check_output_folder(Path(out_dir), force=force, resumable=(EXACT_POINTS_FILE,))
    blade = load_blade(blade_file)
    blade.warn_ignored()
    changes = {
        "rpm": rotor_speed(rpm),
        "rated_rpm": rotor_speed(rated_rpm, "rated_rpm"),
        "cut_in_rpm": rotor_speed(cut_in_rpm, "cut_in_rpm"),
        "exclusion_percent": exclusion_percent,
        "n_modes_nmode": nmode,
    }
    if max_tip_m is not None and max_tip is not None:
        raise InputError("max-tip-deflection: give it in m or in percent of L, not both")
    if max_tip_m is not None:
        top = 0.5 * blade.length  # the models' expansions hold to tip/L = 0.5
        m = _validate.real("max_tip_deflection", max_tip_m, minimum=0.0, maximum=top, unit="m")
        changes["max_tip_percent"] = 100.0 * m / blade.length
    elif max_tip is not None:
        changes["max_tip_percent"] = _validate.real(
            "max_tip_deflection_percent", max_tip, minimum=0.0, maximum=50.0, unit="%"
        )
    options = BladeStudyOptions.quick(**changes) if quick else BladeStudyOptions(**changes)
    if exact_file:
        exact = ExactSource(load_exact_points(exact_file), "file", provenance={"path": exact_file})
    else:
        held = next(
            (x for x in (options.rpm, options.rated_rpm, blade.rotor_speed) if x is not None),
            None,
        )
        exact = exact_points_for(blade, reference, out_dir=out_dir, quick=quick, rpm=held)
    from ..response.hbcore import serial_blas

    # The modal solutions are small dense problems: BLAS threads only spin on a shared
    # machine (a 268-dof eigensolution took 1.7 s on two threads, 7 ms on one).
    progress = ProgressReporter()
    with serial_blas():
        study = run_blade_study(blade, options, exact=exact, progress=progress)
        progress("report", 0, 1, "figures, report.html, summary.json")
        formats = ("png",) if quick else ("png", "svg")
        paths = write_blade_report(study, out_dir, formats=formats, force=force, progress=progress)
        progress("report", 1, 1, "done")
    echo_written(paths)
    echo_notes(blade_notes(blade, study.campbell.validity))
    click.echo(f"{blade.name}: done in {time.perf_counter() - t0:.1f} s")
    if study.adjudication is None:
        click.echo(f"no adjudication: {study.adjudication_reason}")
