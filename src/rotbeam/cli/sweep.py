"""``rotbeam sweep`` and ``rotbeam plot``."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path

import click

from ..errors import InputError
from ._common import ProgressReporter, fail, handle_input_errors

_EXIT = {"SIGINT": 130, "SIGTERM": 143}


@click.command("sweep", short_help="Run a TOML parameter sweep into labelled NetCDF results.")
@click.argument("spec_file", type=click.Path(dir_okay=False))
@click.option(
    "--out",
    required=True,
    type=click.Path(),
    help="Results file: .nc (NetCDF-4) or .zarr (needs zarr). Parts are "
    "committed to OUT.parts/ while running.",
)
@click.option(
    "--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler, e.g. tcp://host:8786."
)
@click.option(
    "--dask-local",
    type=int,
    default=None,
    metavar="N",
    help="Start a Dask LocalCluster with N worker processes.",
)
@click.option(
    "--workers",
    type=int,
    default=None,
    metavar="N",
    help="Local worker processes (default: all cores; 1 = serial, in-process).",
)
@click.option(
    "--resume", is_flag=True, help="Continue an interrupted run of the same spec (or start it)."
)
@click.option("--force", is_flag=True, help="Discard earlier parts and overwrite OUT.")
@click.option(
    "--keep-parts", is_flag=True, help="Keep OUT.parts/ (per-chunk run records) after writing OUT."
)
@click.option(
    "--progress/--no-progress",
    default=True,
    show_default=True,
    help="Progress on stderr: counts and time left on a terminal, one line at the end otherwise.",
)
@handle_input_errors
def sweep_cmd(spec_file, out, scheduler, dask_local, workers, resume, force, keep_parts, progress):
    """Run the parameter sweep SPEC_FILE (TOML) and write labelled results to OUT.

    Killing it (Ctrl-C, SIGTERM, even SIGKILL) loses at most the chunks in flight;
    rerun with --resume to continue. Exit status: 0 done, 2 bad input, 130/143
    interrupted by SIGINT/SIGTERM.
    """
    from ..sweep import graceful_stop, load_spec, make_backend, run_sweep

    if resume and force:
        raise InputError("force: --resume and --force exclude each other")
    spec = load_spec(spec_file)
    backend = make_backend(workers=workers, scheduler=scheduler, dask_local=dask_local)
    report = ProgressReporter() if progress else None
    counted = [0, 0]  # done, total

    def on_plan(todo: int, done: int) -> None:
        total = todo + done
        click.echo(
            f"sweep {spec.hash}: {total} points, "
            + (f"{done} already committed, " if done else "")
            + f"{todo} to compute ({backend.name}, {backend.workers} worker(s))",
            err=True,
        )
        counted[1] = todo
        if report is not None and todo:
            report("sweep", 0, 1, f"{todo} points")

    def step(n: int) -> None:
        counted[0] += n
        if report is not None:
            report("sweep", counted[0], counted[1], "points")

    with contextlib.ExitStack() as stack:
        stop = stack.enter_context(graceful_stop())
        outcome = run_sweep(
            spec,
            out,
            backend=backend,
            resume=resume,
            force=force,
            keep_parts=keep_parts,
            stop=stop,
            on_plan=on_plan,
            progress=step if progress else None,
        )
    if report is not None and counted[1]:
        report("sweep", 1, 1, f"{counted[0]} of {counted[1]} points computed")
    if outcome.interrupted:
        click.echo(
            f"rotbeam: interrupted by {outcome.interrupted}: "
            f"{outcome.committed_chunks} of {outcome.total_chunks} chunks committed "
            f"in {Path(out).name}.parts; rerun with --resume to continue",
            err=True,
        )
        sys.exit(_EXIT.get(outcome.interrupted, 1))
    click.echo(
        f"wrote {outcome.path} ({outcome.total_points} points, "
        f"{outcome.total_chunks} chunks: {len(outcome.computed)} computed, "
        f"{outcome.skipped_chunks} resumed) in {outcome.elapsed:.1f} s"
    )


def _selection(items: tuple[str, ...]) -> dict[str, str]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise InputError(f"sel: expected DIM=VALUE, got {item!r}")
        out[name.strip()] = value.strip()
    return out


@click.command("plot", short_help="Quick look at a sweep's results: variable Y versus axis X.")
@click.argument("results", type=click.Path(dir_okay=True))
@click.option("--x", "x", required=True, help="Axis on the horizontal axis.")
@click.option("--y", "y", required=True, help="Variable to plot.")
@click.option("--hue", default=None, help="Axis with one line per value.")
@click.option(
    "--sel",
    "sel",
    multiple=True,
    metavar="DIM=VALUE",
    help="Fix another axis (nearest value); repeatable. Unselected axes with "
    "several values are shown at their first value.",
)
@click.option(
    "--out",
    default=None,
    type=click.Path(dir_okay=False),
    help="Figure file (.png, .svg or .pdf); default RESULTS_<y>.png.",
)
@handle_input_errors
def plot_cmd(results, x, y, hue, sel, out):
    """Quick look at a sweep's results: variable Y versus axis X, per HUE.

    RESULTS is the .nc or .zarr file written by ``rotbeam sweep``.
    """
    from ..io import save_figure
    from ..plots.sweep import plot_sweep
    from ..sweep import open_results

    ds = open_results(results)
    fig, notes = plot_sweep(ds, x=x, y=y, hue=hue, select=_selection(sel))
    target = Path(out) if out else Path(results).with_name(f"{Path(results).stem}_{y}.png")
    fmt = target.suffix.lstrip(".").lower()
    if fmt not in ("png", "svg", "pdf"):
        fail(f"out: expected a .png, .svg or .pdf file, got {target.name}")
    for note in notes:
        click.echo(f"note: {note}", err=True)
    (path,) = save_figure(fig, target.with_suffix(""), formats=(fmt,))
    click.echo(f"wrote {path}")
