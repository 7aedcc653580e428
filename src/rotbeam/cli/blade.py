"""``rotbeam campbell`` and ``rotbeam modes``: a blade file in, frequencies in Hz out."""

from __future__ import annotations

import click

from ..errors import InputError
from ..modes.campbell import CampbellOptions
from ..modes.rotating import DEFAULT_MODES
from ._common import echo_json, handle_input_errors, json_option, parse_range

_FILE = click.Path(dir_okay=False)
_DEFAULT_COUNT = 11  # speeds from 0 to the file's rotor speed when --rpm is not given


def _discretisation(max_element: float | None):
    from ..modes.fem import Discretisation

    return Discretisation() if max_element is None else Discretisation(max_element=max_element)


def _load(blade_file: str, pitch: float | None, stiffness: float, mass: float):
    from ..blade import load_blade

    blade = load_blade(blade_file)
    if pitch is not None:
        blade = blade.replace(pitch=pitch)
    if stiffness != 1.0 or mass != 1.0:
        blade = blade.scaled(stiffness=stiffness, mass=mass)
    return blade


def parse_speeds(values: tuple[str, ...], default: float | None) -> list[float]:
    if not values:
        if not default:
            raise InputError("rpm: the blade file names no rotor speed; give --rpm")
        return parse_range(f"0:{default!r}:{_DEFAULT_COUNT}", "rpm")
    out: list[float] = []
    for text in values:
        out += parse_range(text, "rpm")
    return out


def _blade_options(func):
    for option in reversed(
        [
            click.option(
                "--pitch",
                type=float,
                default=None,
                help="Pitch setting (deg), replaces the file's.",
            ),
            click.option(
                "--stiffness-scale",
                type=click.FloatRange(min=0.0, min_open=True),
                default=1.0,
                show_default=True,
                help="Factor on flap and edge bending stiffness.",
            ),
            click.option(
                "--mass-scale",
                type=click.FloatRange(min=0.0, min_open=True),
                default=1.0,
                show_default=True,
                help="Factor on mass per length and tip mass.",
            ),
            click.option(
                "--max-element",
                type=click.FloatRange(min=0.0, max=1.0, min_open=True),
                default=None,
                help="Largest element, fraction of the blade length (default: the library's).",
            ),
        ]
    ):
        func = option(func)
    return func


@click.command(
    "campbell", short_help="Campbell diagram of a blade: tracked modes over rotor speed."
)
@click.argument("blade_file", type=_FILE)
@click.option(
    "--rpm",
    "rpm_first",
    default=None,
    help="Rotor speeds (rpm): values (--rpm 0 6.05 12.1) or START:STOP:COUNT; "
    "default 0 to the file's rotor speed in 11 steps.",
)
@click.argument("rpm_more", nargs=-1)
@click.option(
    "--modes",
    "n_modes",
    type=click.IntRange(min=1, max=60),
    default=DEFAULT_MODES,
    show_default=True,
    help="Modes computed and tracked, lowest first.",
)
@click.option(
    "--method",
    type=click.Choice(["reduced", "full"]),
    default=CampbellOptions().method,
    show_default=True,
    help="Reduced basis checked against a full solve, or the full model at every speed.",
)
@_blade_options
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Write PNG/SVG, CSV, NetCDF and JSON here.",
)
@json_option
@handle_input_errors
def campbell_cmd(
    blade_file: str,
    rpm_first: str | None,
    rpm_more: tuple[str, ...],
    n_modes: int,
    method: str,
    pitch: float | None,
    stiffness_scale: float,
    mass_scale: float,
    max_element: float | None,
    out_dir: str | None,
    as_json: bool,
) -> None:
    """Campbell diagram of a blade (BModes .bmi, ElastoDyn main file or TOML).

    BLADE_FILE is the blade; the rotor speeds are --rpm and the RPM_MORE after it.

    Example: rotbeam campbell blade.bmi --rpm 0 6.05 12.1 --modes 6 --json
    """
    from ..modes.campbell import campbell
    from ..response.hbcore import serial_blas

    blade = _load(blade_file, pitch, stiffness_scale, mass_scale)
    values = (() if rpm_first is None else (rpm_first,)) + rpm_more
    speeds = sorted(parse_speeds(values, blade.rotor_speed))
    with serial_blas():  # small dense eigenproblems; as rotbeam blade (same numbers)
        result = campbell(
            blade,
            speeds,
            n_modes=n_modes,
            discretisation=_discretisation(max_element),
            options=CampbellOptions(method="full" if method == "full" else "reduced"),
        )
    written = result.save(out_dir) if out_dir else []
    if as_json:
        echo_json(result.to_dict())
    else:
        click.echo(f"{blade.name}: {len(result.labels)} modes, status {result.status}")
        if result.message:
            click.echo(f"  {result.message}")
        head = "  rpm     " + "".join(f"{label:>12s}" for label in result.labels)
        click.echo(head)
        for j, r in enumerate(result.rpm):
            row = "".join(f"{f:12.5f}" for f in result.frequencies_hz[:, j])
            click.echo(f"  {r:<8.4g}{row}")
        for c in result.crossings:
            click.echo(f"  crossing: {c['mode']} meets {c['harmonic']}P at {c['rpm']:.4g} rpm")
        for path in written:
            click.echo(f"wrote {path}")
    if result.status != "ok":
        click.echo(f"rotbeam: warning: {result.status}: {result.message}", err=True)


@click.command("modes", short_help="Modes of a blade at one rotor speed: frequencies, shapes.")
@click.argument("blade_file", type=_FILE)
@click.option(
    "--rpm",
    type=click.FloatRange(min=0.0),
    default=None,
    help="Rotor speed (rpm); default the file's rotor speed (0 if none).",
)
@click.option(
    "--modes",
    "n_modes",
    type=click.IntRange(min=1, max=60),
    default=DEFAULT_MODES,
    show_default=True,
    help="Modes computed and tracked, lowest first.",
)
@_blade_options
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Write the shapes (JSON, CSV) and their figure (PNG/SVG) here.",
)
@json_option
@handle_input_errors
def modes_cmd(
    blade_file: str,
    rpm: float | None,
    n_modes: int,
    pitch: float | None,
    stiffness_scale: float,
    mass_scale: float,
    max_element: float | None,
    out_dir: str | None,
    as_json: bool,
) -> None:
    """Modes of a blade at one rotor speed: frequencies (Hz), labels, shapes.

    BLADE_FILE is the blade (BModes .bmi, ElastoDyn main file or TOML).

    Example: rotbeam modes blade.bmi --rpm 12.1 --json
    """
    from ..modes.rotating import blade_modes

    blade = _load(blade_file, pitch, stiffness_scale, mass_scale)
    result = blade_modes(blade, rpm, n_modes=n_modes, discretisation=_discretisation(max_element))
    written = result.save(out_dir) if out_dir else []
    if as_json:
        echo_json(result.to_dict(shapes=True))
    else:
        click.echo(f"{blade.name} at {result.rpm:g} rpm: status {result.status}")
        for mode in result.summary():
            p = mode["participation"]
            click.echo(
                f"  {mode['label']:<10s} {mode['frequency_hz']:10.5f} Hz   "
                f"flap {p['flap']:.3f}  edge {p['edge']:.3f}"
            )
        for path in written:
            click.echo(f"wrote {path}")
    if result.status != "ok":
        click.echo(f"rotbeam: warning: {result.status}: {result.message}", err=True)
