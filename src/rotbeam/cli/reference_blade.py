"""``rotbeam reference --blade``: one point of a blade's exact rod, or its table."""

from __future__ import annotations

import click

from ..reference.blade_options import BladeReferenceOptions
from ..reference.blade_table import TABLE_MODES, TABLE_OPTIONS
from ._common import echo_json, fail

__all__ = ["blade_reference_point", "floats"]


def floats(name: str, text: str) -> list[float]:
    """A comma list of numbers from an option's text (one line on stderr if not)."""
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        fail(f"{name}: expected a number or a comma list of numbers, got {text!r}")
    if not values:
        fail(f"{name}: expected at least one value")
    return values


def blade_reference_point(
    ctx: click.Context,
    blade_file: str,
    mode_text: str,
    rpm_text: str | None,
    tip_text: str | None,
    tip_percent_text: str | None,
    axial_stiffness: float | None,
    table_file: str | None,
    elements: int,
    steps_per_period: int,
    as_json: bool,
) -> None:
    """``rotbeam reference --blade FILE ...``: one point, or the table with --table."""
    import dataclasses
    import shlex
    import sys

    from click.core import ParameterSource

    from ..blade import load_blade
    from ..reference.blade import blade_reference_frequency

    unused = ("speed_ratio", "amplitude", "axial_stiffness_ratio", "free_hub", "engine") + (
        "beam_file",
        "ramp_time",
        "final_speed",
        "duration",
        "sample_interval",
        "time_step",
    )
    for name in unused:
        if ctx.get_parameter_source(name) == ParameterSource.COMMANDLINE:
            fail(f"--{name.replace('_', '-')}: not used with --blade")
    if tip_text is not None and tip_percent_text is not None:
        fail("--tip-percent: give the tip deflection in m (--tip-deflection) or in % of L")
    blade = load_blade(blade_file)
    changes: dict = {}
    if ctx.get_parameter_source("elements") == ParameterSource.COMMANDLINE:
        changes["elements"] = elements
    if ctx.get_parameter_source("steps_per_period") == ParameterSource.COMMANDLINE:
        changes["steps_per_period"] = steps_per_period
    if axial_stiffness is not None:
        changes["axial_stiffness"] = axial_stiffness
    tips_m = None if tip_text is None else floats("--tip-deflection", tip_text)
    tips_pct = None if tip_percent_text is None else floats("--tip-percent", tip_percent_text)
    if table_file is not None:
        from ..reference.blade_table import exact_beam_table

        modes = (
            tuple(m.strip() for m in mode_text.split(",") if m.strip())
            if ctx.get_parameter_source("mode_text") == ParameterSource.COMMANDLINE
            else TABLE_MODES
        )
        table = exact_beam_table(
            blade,
            modes=modes,
            rpm=floats("--rpm", rpm_text) if rpm_text else None,
            tip_deflections_m=tips_m,
            tip_percent=tips_pct,
            options=dataclasses.replace(TABLE_OPTIONS, **changes),
            out=table_file,
            # the command that computes the table (the log's verbosity changes nothing)
            command="rotbeam "
            + shlex.join(a for a in sys.argv[1:] if a.strip("-v") != "" and a != "--verbose"),
        )
        if as_json:
            echo_json(table)
            return
        bad = [r for r in table["runs"] if r["status"] != "ok"]
        click.echo(
            f"wrote {table_file}: {len(table['runs'])} points ({len(bad)} not ok), "
            f"{sum(r.get('cpu_time', 0.0) for r in table['runs']):.0f} s of CPU"
        )
        return
    opts = dataclasses.replace(BladeReferenceOptions(), **changes)
    rpm = None
    if rpm_text is not None:
        values = floats("--rpm", rpm_text)
        if len(values) != 1:
            fail("--rpm: one speed without --table")
        rpm = values[0]
    tip = None
    for name, given in (("--tip-deflection", tips_m), ("--tip-percent", tips_pct)):
        if given is not None:
            if len(given) != 1:
                fail(f"{name}: one value without --table")
            tip = given[0] if name == "--tip-deflection" else given[0] / 100 * blade.length
    r = blade_reference_frequency(blade, mode_text, rpm, tip, options=opts)
    payload = r.to_dict()
    payload.pop("options")
    if as_json:
        echo_json(payload)
        return
    unc = r.uncertainty_rel
    shift_unc = r.shift_uncertainty_rel
    click.echo(
        f"{r.label} at {r.rpm:g} rpm, tip deflection {r.tip_deflection_m:.4g} m "
        f"({r.tip_deflection_percent:.3g} % of L): {r.frequency_hz:.7g} Hz"
        + (f" +- {unc:.1e} (relative)" if unc is not None else "")
        + f"; amplitude shift {1e6 * r.shift_rel:+.1f} ppm"
        + (f" +- {1e6 * shift_unc:.1f}" if shift_unc is not None else "")
        + f" from the exact linear limit {r.linear_frequency_hz:.7g} Hz (linear modes: "
        f"{r.campbell_frequency_hz:.7g} Hz); {r.status}: {r.message}; {r.cpu_time:.1f} s CPU"
    )
