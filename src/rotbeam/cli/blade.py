"""``rotbeam campbell`` and ``rotbeam modes``: a blade file in, frequencies in Hz out."""

from __future__ import annotations

import math

import click

from .. import _validate
from ..errors import InputError
from ..limits import BLADE_RANGES
from ..modes.campbell import HARMONICS, CampbellOptions
from ..modes.rotating import DEFAULT_MODES
from ._common import (
    echo_json,
    echo_notes,
    echo_written,
    handle_input_errors,
    json_option,
    out_dir_option,
    parse_range,
)

_FILE = click.Path(dir_okay=False)
DEFAULT_COUNT = 25
"""Speeds of the default Campbell range (crossings and margins do not depend on it: they
are found by root-finding between the speeds)."""
DEFAULT_TOP = 1.2
"""The default Campbell range ends at this multiple of the rated speed."""
MAX_MODES = 60
"""Most modes ``campbell`` and ``modes`` compute (the higher ones are flagged when the
beam model no longer describes them)."""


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


def rotor_speed(value: float | None, name: str = "rpm") -> float | None:
    """A rotor speed option checked against the documented range (rpm), or ``None``."""
    if value is None:
        return None
    return _validate.in_range(name, value, BLADE_RANGES["rotor_speed"])


def parse_speeds(
    values: tuple[str, ...], default: float | None, *, top: float = 1.0
) -> list[float]:
    """The speeds of ``--rpm`` (values or ranges), else 0 to ``top`` times ``default``."""
    if not values:
        if not default:
            raise InputError("rpm: the blade file names no rotor speed; give --rpm or --rated-rpm")
        return parse_range(f"0:{top * default!r}:{DEFAULT_COUNT}", "rpm")
    out: list[float] = []
    for text in values:
        out += parse_range(text, "rpm")
    return out


def _harmonics(text: str) -> tuple[int, ...]:
    out = []
    for item in text.replace(" ", "").split(","):
        try:
            value = float(item)
        except ValueError:
            raise InputError(
                f"harmonics: expected a comma list of integers, got {text!r}"
            ) from None
        out.append(_validate.integer("harmonics", value, minimum=1, maximum=100))
    return tuple(sorted(set(out)))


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


def _mesh_note(blade) -> str | None:
    """Why a BModes deck's own answer differs from rotbeam's (its mesh), or ``None``."""
    from ..studies.blade.naming import deck_mesh_elements

    n = deck_mesh_elements(blade)
    if n is None:
        return None
    return (
        f"this BModes deck sets its own mesh (nselt = {n} elements); BModes and pyBmodes solve "
        "on it with the properties sampled at element midpoints, which alone puts their first "
        "six frequencies 0.8-3.5 % below their converged values on the NREL 5MW and IEA-15 "
        "decks; rotbeam's mesh is converged: compare with pyBmodes refined, not as shipped"
    )


def _percent(x: float) -> str:
    """A first-order estimate in %: beyond 50 % it only says "far outside"."""
    return f"{x:.2g} %" if x <= 50.0 else "over 50 %"


def blade_notes(blade, validity: list[dict]) -> list[str]:
    """The notes on a blade's modes: those outside the beam model, then the deck's mesh."""
    notes = _validity_notes(validity)
    note = _mesh_note(blade)
    if note:
        notes.append(note)
    return notes


def _warn_status(result) -> None:
    """``rotbeam: warning: STATUS: MESSAGE`` on stderr when ``result`` is not ok."""
    if result.status != "ok":
        click.echo(f"rotbeam: warning: {result.status}: {result.message}", err=True)


def _validity_notes(records: list[dict]) -> list[str]:
    """Notes on the modes the beam model does not describe (estimated shear > 1 %)."""
    bad = [r for r in records if r["within_model"] is False]
    if not bad:
        return []
    worst = max(bad, key=lambda r: r["shear_estimate_percent"])
    low = min(bad, key=lambda r: r["frequency_hz"])
    return [
        f"{len(bad)} of {len(records)} modes lie outside the Euler-Bernoulli beam model, the "
        f"lowest the {low['mode']} at {low['frequency_hz']:.4g} Hz: shear deformation and "
        "rotary inertia, which it leaves out, would lower them by more than 1 % (estimated "
        f"{low['shear_estimate_percent']:.2g} % there, {_percent(worst['shear_estimate_percent'])} "
        f"for the {worst['mode']} at {worst['frequency_hz']:.4g} Hz; more on composite sections)"
    ]


def _range_lines(op, count_note: str) -> list[str]:
    if op is None:
        return ["  no rated speed (the file names none): give --rated-rpm for margins"]
    hint = "" if op.rated_source == "given" else " (give --rated-rpm if the rated speed differs)"
    cut = (
        f"cut-in {op.cut_in_rpm:g} rpm: {op.cut_in_source}"
        if op.cut_in_rpm is not None
        else "cut-in not known (give --cut-in-rpm; the range starts at 0)"
    )
    return [f"  rated {op.rated_rpm:g} rpm: {op.rated_source}{hint}; {cut}{count_note}"]


@click.command(
    "campbell", short_help="Campbell diagram of a blade: margins at rated, crossings, bands."
)
@click.argument("blade_file", type=_FILE)
@click.option(
    "--rpm",
    "rpm_first",
    default=None,
    help="Rotor speeds (rpm): values (--rpm 0 6.05 12.1) or START:STOP:COUNT; default 0 to "
    f"{DEFAULT_TOP:g} times the rated speed in {DEFAULT_COUNT} steps (crossings and margins "
    "are found between the speeds, whatever their number).",
)
@click.argument("rpm_more", nargs=-1)
@click.option(
    "--rated-rpm",
    type=float,
    default=None,
    help="Rated rotor speed (rpm), where the margins are taken; default the file's rotor "
    "speed (BModes rot_rpm, ElastoDyn RotSpeed, TOML rotor_speed).",
)
@click.option(
    "--cut-in-rpm",
    type=float,
    default=None,
    help="Cut-in rotor speed (rpm): the operating range is cut-in to rated (default 0 to "
    "rated; no blade file gives it).",
)
@click.option(
    "--exclusion-percent",
    type=float,
    default=None,
    help="Flag every mode within +-X % of an excitation line anywhere in the operating range.",
)
@click.option(
    "--harmonics",
    "harmonics_text",
    default=",".join(str(h) for h in HARMONICS),
    show_default=True,
    help="Excitation lines h P checked and drawn (comma list).",
)
@click.option(
    "--modes",
    "n_modes",
    type=click.IntRange(min=1, max=MAX_MODES),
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
@out_dir_option("Write PNG/SVG, CSV (frequencies, crossings, margins), NetCDF and JSON here.")
@json_option
@handle_input_errors
def campbell_cmd(
    blade_file: str,
    rpm_first: str | None,
    rpm_more: tuple[str, ...],
    rated_rpm: float | None,
    cut_in_rpm: float | None,
    exclusion_percent: float | None,
    harmonics_text: str,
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

    BLADE_FILE is the blade; the rotor speeds are --rpm and the RPM_MORE after it. The
    output gives the operating range and where each end came from, the margin of every
    mode to every excitation line at the rated speed, the crossings (found by
    root-finding between the speeds) and, with --exclusion-percent, every mode inside a
    band in the operating range.

    Example: rotbeam campbell blade.bmi --cut-in-rpm 6.9 --exclusion-percent 10 --out dir
    """
    from ..modes.campbell import OperatingRange, campbell
    from ..response.hbcore import serial_blas
    from ..studies.blade.naming import blade_title

    blade = _load(blade_file, pitch, stiffness_scale, mass_scale)
    harmonics = _harmonics(harmonics_text)
    op = OperatingRange.of_blade(
        blade,
        rated_rpm=rotor_speed(rated_rpm, "rated_rpm"),
        cut_in_rpm=rotor_speed(cut_in_rpm, "cut_in_rpm"),
    )
    values = (() if rpm_first is None else (rpm_first,)) + rpm_more
    speeds = sorted(
        parse_speeds(values, op.rated_rpm if op else None, top=DEFAULT_TOP if not values else 1.0)
    )
    notes = []
    if op is not None and not speeds[0] <= op.rated_rpm <= speeds[-1]:
        notes.append(
            f"no margins: the rated speed {op.rated_rpm:g} rpm lies outside the speeds given "
            f"({speeds[0]:g} to {speeds[-1]:g} rpm); widen --rpm to reach it"
        )
        op = None
    if exclusion_percent is not None and op is None:
        raise InputError(
            "exclusion-percent: needs a rated speed inside the speeds (give --rated-rpm and "
            "an --rpm range that reaches it)"
        )
    with serial_blas():  # small dense eigenproblems; as rotbeam blade (same numbers)
        result = campbell(
            blade,
            speeds,
            n_modes=n_modes,
            discretisation=_discretisation(max_element),
            options=CampbellOptions(method="full" if method == "full" else "reduced"),
            operating=op,
            harmonics=harmonics,
            exclusion_percent=exclusion_percent,
            title=blade_title(blade),
        )
    written = result.save(out_dir) if out_dir else []
    ex = result.exclusion
    if ex is not None and ex["rpm_range"][0] > (op.low if op else 0.0):
        notes.append(
            f"the bands are checked from {ex['rpm_range'][0]:g} rpm, the first speed given, "
            f"not from the cut-in {op.low if op else 0.0:g} rpm"
        )
    notes += blade_notes(blade, result.validity)
    if as_json:  # one JSON object on stdout: the notes are in it
        echo_json({**result.to_dict(), "notes": notes})
    else:
        _print_campbell(result, blade.name)
        echo_written(written)
        echo_notes(notes)
    _warn_status(result)


def _print_campbell(result, name: str) -> None:
    click.echo(f"{result.title or name}: {len(result.labels)} modes, status {result.status}")
    if result.message:
        click.echo(f"  {result.message}")
    click.echo("\n".join(_range_lines(result.operating, "")))
    head = "  rpm     " + "".join(f"{label:>12s}" for label in result.labels)
    click.echo(head)
    for j, r in enumerate(result.rpm):
        row = "".join(f"{f:12.5f}" for f in result.frequencies_hz[:, j])
        click.echo(f"  {r:<8.4g}{row}")
    if result.margins:
        op = result.operating
        click.echo(
            f"  margins at rated {op.rated_rpm:g} rpm, (f_mode - f_line) / f_line "
            "(+: the mode lies above the line):"
        )
        hs = result.harmonics
        click.echo("  " + f"{'mode':<12s}" + "".join(f"{f'{h}P':>9s}" for h in hs))
        for label in result.labels:
            pct = {m["harmonic"]: m["margin_percent"] for m in result.margins if m["mode"] == label}
            click.echo("  " + f"{label:<12s}" + "".join(f"{pct[h]:+8.1f}%" for h in hs))
    click.echo(
        "  crossings (root-found between the speeds):" if result.crossings else "  no crossings"
    )
    for c in result.crossings:
        where = ""
        if c["in_operating_range"] is not None:
            where = " (in the operating range)" if c["in_operating_range"] else ""
        click.echo(f"    {c['mode']} meets {c['harmonic']}P at {c['rpm']:.4f} rpm{where}")
    ex = result.exclusion
    if ex is not None:
        lo, hi = ex["rpm_range"]
        if not ex["violations"]:
            click.echo(
                f"  exclusion +-{ex['percent']:g} %: no mode inside a band in {lo:g}-{hi:g} rpm"
            )
        for x in ex["violations"]:
            what = (
                "crosses"
                if x["crosses_line"]
                else f"comes within {x['closest_margin_percent']:.2g} % of"
            )
            click.echo(
                f"  exclusion +-{ex['percent']:g} %: {x['mode']} {what} {x['harmonic']}P "
                f"from {x['rpm_from']:.4g} to {x['rpm_to']:.4g} rpm"
            )


@click.command("modes", short_help="Modes of a blade at one rotor speed: frequencies, shapes.")
@click.argument("blade_file", type=_FILE)
@click.option(
    "--rpm",
    type=float,
    default=None,
    help="Rotor speed (rpm), in [0, 1e+06] and at most 20 times the blade's first "
    "nonrotating frequency; default the file's rotor speed (0 if none).",
)
@click.option(
    "--modes",
    "n_modes",
    type=click.IntRange(min=1, max=MAX_MODES),
    default=DEFAULT_MODES,
    show_default=True,
    help="Modes computed and tracked, lowest first.",
)
@_blade_options
@out_dir_option("Write the shapes (JSON, CSV) and their figure (PNG/SVG) here.")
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
    from ..modes.rotating import BladeSolver
    from ..modes.validity import check_speed, mode_validity

    speed = rotor_speed(rpm)
    blade = _load(blade_file, pitch, stiffness_scale, mass_scale)
    solver = BladeSolver(blade, _discretisation(max_element))
    if speed is None:
        speed = blade.rotor_speed or 0.0
    first = solver.eigen(0.0, 1)[0][0]
    check_speed(speed, math.sqrt(max(first, 0.0)) / (2.0 * math.pi))
    n = _validate.integer("modes", n_modes, minimum=1, maximum=solver.matrices.size)
    result = solver.modes(speed, n)
    validity = [x.to_dict() for x in mode_validity(result)]
    written = result.save(out_dir) if out_dir else []
    notes = blade_notes(blade, validity)
    if as_json:  # one JSON object on stdout: the notes are in it
        echo_json({**result.to_dict(shapes=True), "validity": validity, "notes": notes})
    else:
        click.echo(f"{blade.name} at {result.rpm:g} rpm: status {result.status}")
        for mode in result.summary():
            p = mode["participation"]
            shares = "  ".join(f"{k} {p[k]:.3f}" for k in p)
            click.echo(f"  {mode['label']:<10s} {mode['frequency_hz']:10.5f} Hz   {shares}")
        echo_written(written)
        echo_notes(notes)
    _warn_status(result)
