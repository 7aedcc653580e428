"""``rotbeam paper``: the whole study, a progress display and the time taken."""

from __future__ import annotations

import sys

import click

from ._common import (
    ProgressReporter,
    beam_option,
    handle_input_errors,
    out_dir_option,
    resolve_beam,
)


@click.command("paper", short_help="Reproduce the paper: Tables 1-2, Figs. 3-15 and a report.")
@out_dir_option(
    "Output folder (figures/, data/, summary.json, report.html).", default="paper-output"
)
@click.option("--quick", is_flag=True, help="Coarse grids and short simulations (seconds).")
@click.option("--force", is_flag=True, help="Overwrite a non-empty output folder.")
@beam_option
@handle_input_errors
def paper_cmd(out_dir: str, quick: bool, force: bool, beam_file: str | None) -> None:
    """Reproduce the paper: Tables 1-2, Figs. 3-15, additions, summary.json, report.html.

    Exit status 0 when every stage ran (a stage not applicable or not installed is
    listed as "not included"), 1 when a stage failed (the report says which and why),
    2 for bad input.
    """
    from pathlib import Path

    from ..studies.paper import check_output_folder, run_paper

    check_output_folder(Path(out_dir), force=force)  # fail before any work
    beam = resolve_beam(beam_file)
    run = run_paper(out_dir, quick=quick, force=force, beam=beam, progress=ProgressReporter())
    click.echo(f"{'stage':<11}{'status':<9}{'time':>8}")
    for s in run.stages:
        click.echo(f"{s.name:<11}{s.status:<9}{s.seconds:7.2f}s")
    n_fig = sum(len(s.figures) for s in run.stages)
    n_files = len(run.summary.get("files", [])) + 1
    click.echo(
        f"wrote {n_fig} figures, {n_files} files to {run.out}/ (report: {run.out / 'report.html'})"
    )
    failed = [s for s in run.stages if s.status == "failed"]
    for s in run.stages:
        if s.status == "missing":
            click.echo(f"not included: {s.title}: {s.message}")
    click.echo(f"time taken: {run.seconds:.1f} s ({'quick' if quick else 'full'} run)")
    if failed:  # the report is written, but the study is incomplete: say so, exit 1
        for s in failed:
            click.echo(f"rotbeam: error: stage {s.name} failed: {s.message}", err=True)
        sys.exit(1)
