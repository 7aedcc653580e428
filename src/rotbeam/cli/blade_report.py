"""``rotbeam blade``: one report for a blade."""

from __future__ import annotations

import time

import click

from ..studies.blade.exact import (
    COMPUTE_MODES,
    COMPUTE_TIP_PERCENT,
    INSTALL_HINT,
    REFERENCE_CHOICES,
)
from ._common import handle_input_errors


@click.command("blade", short_help="Report for a blade: Campbell, shapes, nonlinear frequencies.")
@click.argument("blade_file", type=click.Path(dir_okay=False))
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    required=True,
    help="Output folder for report.html, summary.json, figures and data.",
)
@click.option(
    "--rpm",
    type=click.FloatRange(min=0.0),
    default=None,
    help="Held rotor speed of the nonlinear frequencies (rpm); default the file's.",
)
@click.option(
    "--max-tip",
    type=click.FloatRange(min=0.0, max=50.0, min_open=True),
    default=None,
    help="Largest tip deflection of the backbones (% of the blade length); default 10.",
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
    help="Exact-beam points of the adjudication. shipped: the table rotbeam ships, when it "
    "was computed for this blade (same content, any file name); compute: an exact-beam grid "
    f"for this blade ({', '.join(COMPUTE_MODES)} at the held speed, tip deflections "
    f"{', '.join(f'{x:g}' for x in COMPUTE_TIP_PERCENT)} % of L; minutes per point; needs "
    f"{INSTALL_HINT}), written to DIR point by point and resumed by a rerun; auto: shipped, "
    "else compute when Exudyn is installed and not --quick, else none; none: no adjudication.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="Fewer speeds, modes and points (under 10 s); never computes exact-beam points.",
)
@handle_input_errors
def blade_cmd(blade_file, out_dir, rpm, max_tip, nmode, exact_file, reference, quick):
    """Report for a blade: Campbell diagram, mode shapes, each model's nonlinear frequency.

    BLADE_FILE is the blade (BModes .bmi, ElastoDyn main file or TOML).

    Example: rotbeam blade blade.bmi --out report/
    """
    from ..blade import load_blade
    from ..studies.blade import (
        BladeStudyOptions,
        ExactSource,
        exact_points_for,
        load_exact_points,
        run_blade_study,
        write_blade_report,
    )

    t0 = time.perf_counter()
    blade = load_blade(blade_file)
    blade.warn_ignored()
    changes = {"rpm": rpm, "n_modes_nmode": nmode}
    if max_tip is not None:
        changes["max_tip_percent"] = max_tip
    options = BladeStudyOptions.quick(**changes) if quick else BladeStudyOptions(**changes)
    if exact_file:
        exact = ExactSource(load_exact_points(exact_file), "file", provenance={"path": exact_file})
    else:
        held = options.rpm if options.rpm is not None else blade.rotor_speed
        exact = exact_points_for(blade, reference, out_dir=out_dir, quick=quick, rpm=held)
    from ..response.hbcore import serial_blas

    # The modal solutions are small dense problems: BLAS threads only spin on a shared
    # machine (a 268-dof eigensolution took 1.7 s on two threads, 7 ms on one).
    with serial_blas():
        study = run_blade_study(blade, options, exact=exact)
        paths = write_blade_report(study, out_dir, formats=("png",) if quick else ("png", "svg"))
    for p in paths:
        click.echo(f"wrote {p}")
    click.echo(f"{blade.name}: done in {time.perf_counter() - t0:.1f} s")
    if study.adjudication is None:
        click.echo(f"no adjudication: {study.adjudication_reason}")
