"""``rotbeam elastodyn``: an ElastoDyn blade or tower file whose mode shapes are checked."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import click

from ..errors import InputError
from ..modes.elastodyn_modes import ElastoDynOptions
from ..modes.polynomial import DEFAULT_NODES
from ._common import echo_json, handle_input_errors, json_option

if TYPE_CHECKING:
    from ..blade.elastodyn_files import ElastoDynTemplate
    from ..modes.elastodyn_modes import ElastoDynShapes
    from ..modes.polynomial import Kind

_FIT = {"least-squares": "least_squares", "ritz": "ritz"}


@click.command(
    "elastodyn",
    short_help="ElastoDyn blade or tower file, its mode shapes checked against the modes.",
)
@click.argument("blade_file", type=click.Path(dir_okay=False))
@click.option(
    "--rpm",
    type=click.FloatRange(min=0.0),
    default=None,
    help="Rotor speed of the modes (rpm); default the file's (0 if none; a tower: 0).",
)
@click.option(
    "--out",
    "out_file",
    type=click.Path(dir_okay=False),
    required=True,
    help="The ElastoDyn blade or tower file to write (never replaced without --force).",
)
@click.option(
    "--template",
    type=click.Path(dir_okay=False),
    default=None,
    help="ElastoDyn blade or tower file whose mode-shape lines are replaced, every other "
    "byte kept; default the blade file an ElastoDyn main file names, else a fresh file "
    "from the description.",
)
@click.option(
    "--nodes",
    type=click.IntRange(1, 10_000),
    default=None,
    help="ElastoDyn's BldNodes/TwrNodes for its frequency of each shape; default the main "
    f"file's, else {DEFAULT_NODES['blade']} for a blade and {DEFAULT_NODES['tower']} for a "
    "tower.",
)
@click.option(
    "--fit",
    type=click.Choice(list(_FIT)),
    default=next(k for k, v in _FIT.items() if v == ElastoDynOptions().fit),
    show_default=True,
    help="least-squares: the polynomial closest to the mode's shape; ritz: the polynomial "
    "at which ElastoDyn's frequency sums are stationary (closest frequency).",
)
@click.option(
    "--as-given",
    is_flag=True,
    help="Modes of the blade as described (twist, pitch, rotary inertia) instead of the "
    "uncoupled blade ElastoDyn's authors recommend.",
)
@click.option(
    "--max-element",
    type=click.FloatRange(min=0.0, max=1.0, min_open=True),
    default=None,
    help="Largest finite element, fraction of the length (default: the library's).",
)
@click.option("--force", is_flag=True, help="Replace an existing --out file.")
@json_option
@handle_input_errors
def elastodyn_cmd(
    blade_file: str,
    rpm: float | None,
    out_file: str,
    template: str | None,
    nodes: int | None,
    fit: str,
    as_given: bool,
    max_element: float | None,
    force: bool,
    as_json: bool,
) -> None:
    """Write an ElastoDyn blade (or tower) file with mode shapes fitted and checked.

    BLADE_FILE is the blade (BModes .bmi, ElastoDyn main file or TOML). The shapes
    BldFl1Sh, BldFl2Sh and BldEdgSh (a tower: TwFAM1Sh, TwFAM2Sh, TwSSM1Sh, TwSSM2Sh)
    are x^2..x^6 polynomials with unit tip deflection, fitted to the modes picked by
    energy share and MAC, never by order. Each polynomial's own frequency is computed
    as ElastoDyn computes it; a fit that moves it by more than 1 % from the same sums
    over the finite-element shape is a warning (stderr, one line per mode).

    Example: rotbeam elastodyn NRELOffshrBsline5MW_Onshore_ElastoDyn.dat --out blade.dat
    """
    from ..blade import load_blade
    from ..blade.elastodyn_files import (
        ElastoDynTemplate,
        blade_file_text,
        main_file_entries,
        tower_file_text,
        write_file,
    )
    from ..modes.elastodyn_modes import elastodyn_shapes
    from ..modes.fem import Discretisation
    from ..modes.polynomial import TARGETS

    out = Path(out_file)
    if out.exists() and not force:
        raise InputError(f"out: {out} exists; give --force to replace it")
    blade = load_blade(blade_file)
    entries: dict[str, str] = {}
    if Path(blade_file).suffix.lower() not in (".toml", ".bmi"):
        entries = main_file_entries(blade_file)  # an ElastoDyn main file
        template = template or entries.get("BldFile(1)")
    source = ElastoDynTemplate.read(template) if template else None
    described = source.kind if source else getattr(blade, "kind", "blade")  # towers: a kind
    kind: Kind = "tower" if described == "tower" else "blade"
    if nodes is None and f"{'Bld' if kind == 'blade' else 'Twr'}Nodes" in entries:
        nodes = int(entries[f"{'Bld' if kind == 'blade' else 'Twr'}Nodes"])
    tuners: dict[str, float] = {}
    for t in TARGETS[kind]:
        value = source.value(t.tuner) if source and t.tuner else None
        if t.tuner and value is not None:
            tuners[t.tuner] = value
    options = ElastoDynOptions(
        practice="as_given" if as_given else "elastodyn",
        fit="ritz" if _FIT[fit] == "ritz" else "least_squares",
        nodes=nodes,
        discretisation=Discretisation() if max_element is None else Discretisation(max_element),
    )
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):  # small dense eigenproblems
        result = elastodyn_shapes(blade, rpm, kind=kind, options=options, tuners=tuners)
    written = None
    if result.status == "ok":
        if source is not None:
            content = source.with_shapes(result.coefficients())
        else:
            title = (
                f"{blade.name}: mode shapes at {result.rpm:g} rpm from {blade.source or 'rotbeam'}"
                f" ({'as given' if as_given else 'uncoupled'}, {fit} fit)"
            )
            write = blade_file_text if kind == "blade" else tower_file_text
            content = write(blade, result.coefficients(), title=title).encode("latin-1")
        written = write_file(out, content, overwrite=force)
    if as_json:
        echo_json({**result.to_dict(), "file": None if written is None else str(written)})
    else:
        _print_table(result, source, written)
    for line in result.warnings:
        click.echo(f"rotbeam: warning: {line}", err=True)
    if result.status != "ok":
        click.echo(f"rotbeam: error: {result.status}: {result.message}", err=True)
        sys.exit(1)


def _print_table(
    result: ElastoDynShapes, source: ElastoDynTemplate | None, written: Path | None
) -> None:
    practice = "as given" if result.options.practice == "as_given" else "uncoupled"
    click.echo(
        f"{result.fe.blade.name}: ElastoDyn {result.kind} shapes at {result.rpm:g} rpm "
        f"({practice}, {result.options.fit.replace('_', '-')} fit, {result.nodes} nodes): "
        f"status {result.status}"
    )
    if result.modes:
        click.echo(
            f"  {'name':<9}{'mode':<14}{'FE Hz':>10}{'ElastoDyn Hz':>14}{'of FE shape':>13}"
            f"{'shift':>9}{'fit rms':>10}"
        )
    for m in result.modes:
        click.echo(
            f"  {m.target.name:<9}{m.target.label:<14}{m.frequency_hz:10.5f}"
            f"{m.rayleigh_frequency_hz:14.5f}{m.shape_rayleigh_frequency_hz:13.5f}"
            f"{100 * m.shift:+8.2f}%{m.fit_rms:10.1e}"
        )
    dropped = ", ".join(f"{i.name} (max {i.max_abs:.4g})" for i in result.dropped if i.warn)
    if dropped:
        click.echo(f"  left out of the modes: {dropped}")
    if written is not None:
        how = f"mode shapes replaced in {source.path}" if source else "fresh file"
        click.echo(f"wrote {written} ({how})")
