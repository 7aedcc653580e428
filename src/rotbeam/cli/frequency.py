"""``rotbeam frequency`` and ``rotbeam backbone``."""

from __future__ import annotations

from pathlib import Path

import click

from .. import _validate
from ..errors import InputError
from ..frequency.curves import DEFAULT_AMPLITUDES, METHODS, backbone, frequency_ratio
from ..io import save_figure, write_csv, write_json
from ..limits import MAX_MODE
from ..models.single import hub_beam_model
from ..models.variants import VARIANTS
from ..modes.cantilever import check_mode
from ..response.harmonic import MAX_HARMONICS
from ._common import (
    beam_option,
    echo_json,
    handle_input_errors,
    json_option,
    library_default,
    model_option,
    out_dir_option,
    parse_amplitudes,
    parse_range,
    range_text,
    resolve_beam,
    speed_ratio_option,
)
from ._common import speed_ratio as checked_speed_ratio

_CLI_METHODS = ("exact", "ttm", "ttm1", "ttm2", "hb1", "hb", "time_domain")


def _method(name: str) -> str:
    return "ttm1" if name == "ttm" else name  # the paper's method is first order


def _blade_mode_option(func):
    return click.option(
        "--mode",
        default="1",
        show_default=True,
        help=f"Mode: a number, 1 to {MAX_MODE}, or with --blade a label of 'rotbeam "
        "campbell' ('1st edge').",
    )(func)


def _blade_options(func):
    for option in reversed(
        [
            click.option(
                "--blade",
                "blade_file",
                type=click.Path(dir_okay=False),
                default=None,
                help="Blade file (BModes .bmi, ElastoDyn main file or TOML): frequencies in "
                "Hz of the blade's own modes; replaces --beam, --speed-ratio, --amplitude.",
            ),
            click.option(
                "--rpm",
                type=float,
                default=None,
                help="With --blade: held rotor speed (rpm, >= 0); default the file's.",
            ),
            click.option(
                "--tip-deflection",
                default=None,
                help="With --blade: tip deflections (m), START:STOP:COUNT or a comma list; "
                "default 0 to 10 % of L in 11 steps.",
            ),
            click.option(
                "--tip-deflection-percent",
                "tip_percent",
                default=None,
                help="With --blade: the tip deflections in % of the blade length instead "
                "of --tip-deflection.",
            ),
            click.option(
                "--n-modes",
                type=click.IntRange(1, 40),
                default=1,
                show_default=True,
                help="With --blade: 1 = single-mode model (exact period integral); N > 1 = "
                "the first N blade modes (nonlinear normal mode by harmonic balance).",
            ),
        ]
    ):
        func = option(func)
    return func


def _int_mode(mode: str) -> int:
    try:
        value = int(mode)
    except ValueError:
        raise InputError(f"mode: must be an integer >= 1 without --blade, got {mode!r}") from None
    return check_mode(value)  # 1 to MAX_MODE


def _blade_backbone(blade_file, model, mode, rpm, tips, percent, n_modes, beam_file=None):
    """The blade path of ``frequency`` and ``backbone``: load, resolve, compute."""
    from ..blade import load_blade
    from ..frequency.blade import blade_backbone
    from ..modes.rotating import DEFAULT_MODES

    if beam_file is not None:
        raise InputError("beam: give either --beam (a uniform beam) or --blade, not both")
    blade = load_blade(blade_file)
    blade.warn_ignored()
    if rpm is None:
        rpm = blade.rotor_speed or 0.0
    rpm = _validate.real("rpm", rpm, minimum=0.0, strict=False)
    if tips is not None and percent is not None:
        raise InputError("tip-deflection: give it in m or in percent of L, not both")
    if percent is not None:
        values = [x * blade.length / 100.0 for x in parse_range(percent, "tip-deflection-percent")]
    else:
        text = tips if tips is not None else f"0:{0.1 * blade.length!r}:11"
        values = parse_range(text, "tip-deflection")
    return blade_backbone(
        blade, model, mode, rpm, values, n_modes=n_modes, basis_modes=max(DEFAULT_MODES, n_modes)
    )


@click.command(
    "frequency", short_help="Nonlinear natural frequency of eq. (38) at a held hub speed."
)
@model_option
@_blade_mode_option
@speed_ratio_option("Held hub speed Omega = theta_dot / omega_n (>= 0).")
@click.option(
    "--amplitude",
    type=float,
    default=0.1,
    show_default=True,
    help="Tip amplitude A = max|q| = tip deflection / l (>= 0).",
)
@click.option(
    "--method",
    type=click.Choice(_CLI_METHODS),
    default="exact",
    show_default=True,
    help="exact period integral; ttm (= ttm1) / ttm2 time transformation; hb1 "
    "one-term harmonic balance; hb multi-term harmonic balance; time_domain.",
)
@click.option(
    "--harmonics",
    type=click.IntRange(1, MAX_HARMONICS),
    default=library_default(frequency_ratio, "harmonics"),
    show_default=True,
    help="Highest harmonic H of --method hb.",
)
@beam_option
@_blade_options
@json_option
@handle_input_errors
def frequency_cmd(
    model,
    mode,
    speed_ratio,
    amplitude,
    method,
    harmonics,
    beam_file,
    blade_file,
    rpm,
    tip_deflection,
    tip_percent,
    n_modes,
    as_json,
):
    """Nonlinear natural frequency at a held hub speed (relative to omega_n, or in Hz).

    With --blade: the blade's own modes at --rpm, frequency (Hz) against tip deflection
    (m), e.g. rotbeam frequency --blade blade.bmi --model KM --mode "1st edge"
    --rpm 12.1 --tip-deflection 0:6:31 --json
    """
    if blade_file is not None:
        if method != "exact":
            raise InputError("method: with --blade only 'exact' (single mode) is available")
        bb = _blade_backbone(
            blade_file, model, mode, rpm, tip_deflection, tip_percent, n_modes, beam_file
        )
        if as_json:
            echo_json(bb.to_dict())
        else:
            lin = bb.linear_frequency_hz
            click.echo(
                f"{bb.model} {bb.mode} at {bb.rpm:g} rpm: linear "
                f"{f'{lin:.6g} Hz' if lin is not None else 'statically unstable'} "
                f"(blade {bb.blade_frequency_hz:.6g} Hz), {bb.method}, N = {bb.n_modes}"
            )
            for a, f, st in zip(bb.tip_deflection_m, bb.frequency_hz, bb.status):
                value = f"{f:.6g} Hz" if st == "ok" else st.replace("_", " ")
                click.echo(f"  tip {a:9.4g} m ({100 * a / bb.length:6.3g} % L): {value}")
        return
    mode = _int_mode(mode)
    speed_ratio = checked_speed_ratio(speed_ratio)
    amplitude = _validate.real("amplitude", amplitude, minimum=0.0, strict=False, maximum=1.0)
    hub = hub_beam_model(model, mode, resolve_beam(beam_file))
    eq = hub.constant_speed(speed_ratio)
    result = frequency_ratio(eq, amplitude, method=_method(method), harmonics=harmonics)
    value, status = result.scalar()
    scales = hub.scales  # the ratios in rpm, Hz and metres, converted in one place
    payload = {
        "frequency_ratio": value,
        "frequency_hz": None if value is None else scales.hz(value),
        "method": method,
        "status": status,
        "model": model.upper(),
        "mode": mode,
        "speed_ratio": speed_ratio,
        "speed_rpm": scales.rpm(speed_ratio),
        "amplitude": amplitude,
        "tip_deflection_m": scales.tip_deflection_m(amplitude),
        "natural_frequency_hz": scales.natural_frequency_hz,
        "k1": eq.k1,
        "k3": eq.k3,
        "eps3": eq.eps3,
    }
    if as_json:
        echo_json(payload)
    else:
        text = f"{value:.10g}" if value is not None else status.replace("_", " ")
        click.echo(
            f"{model.upper()} mode {mode}, Omega = {speed_ratio:g}, A = {amplitude:g}: "
            f"omega/omega_n = {text} ({method})"
        )


@click.command(
    "backbone", short_help="Frequency versus tip amplitude (Figs. 10-12): data and figure."
)
@click.option(
    "--model",
    default=None,
    help="Axial-shortening model (default PM; with --blade: a comma list, default all four).",
)
@_blade_mode_option
@speed_ratio_option("Held hub speed ratio.", default=library_default(backbone, "speed_ratio"))
@click.option(
    "--amplitudes",
    default=range_text(DEFAULT_AMPLITUDES),
    show_default=True,
    help="START:STOP:COUNT or a comma list of tip amplitudes.",
)
@click.option(
    "--methods",
    default=",".join(library_default(backbone, "methods")),
    show_default=True,
    help=f"Comma list from {', '.join(METHODS)}.",
)
@out_dir_option(
    "Output folder for backbone_<model>_mode<mode>.csv (data), .json (run "
    "parameters), .png and .svg (figure).",
    required=True,
)
@beam_option
@_blade_options
@handle_input_errors
def backbone_cmd(
    model,
    mode,
    speed_ratio,
    amplitudes,
    methods,
    out_dir,
    beam_file,
    blade_file,
    rpm,
    tip_deflection,
    tip_percent,
    n_modes,
):
    """Frequency versus tip amplitude (paper Figs. 10-12, or a blade in Hz): data and figure.

    With --blade: every model (or --model PM,KM) for --mode at --rpm, frequency (Hz)
    against tip deflection (m); writes blade_backbone_<mode>.csv/.json/.png/.svg.
    """
    from ..plots.frequency import plot_backbones

    if blade_file is not None:
        _blade_backbone_files(
            blade_file, model, mode, rpm, tip_deflection, tip_percent, n_modes, out_dir, beam_file
        )
        return
    model = "PM" if model is None else model
    if model.upper() not in VARIANTS:
        raise InputError(f"model: must be one of {', '.join(VARIANTS)}, got {model!r}")
    mode = _int_mode(mode)

    speed_ratio = checked_speed_ratio(speed_ratio)
    amps = parse_amplitudes(amplitudes)
    names = [m.strip() for m in methods.split(",") if m.strip()]
    for m in names:
        if m not in METHODS:
            raise InputError(f"methods: each must be one of {', '.join(METHODS)}, got {m!r}")
    bb = backbone(model, mode, speed_ratio, amps, methods=names, beam=resolve_beam(beam_file))
    out = Path(out_dir)
    stem = out / f"backbone_{bb.model}_mode{mode}"
    write_csv(f"{stem}.csv", bb.header(), bb.rows())
    figs = save_figure(plot_backbones([bb]), stem)
    write_json(
        f"{stem}.json",
        {
            "model": bb.model,
            "mode": mode,
            "speed_ratio": speed_ratio,
            "methods": names,
            "points": len(amps),
        },
    )
    click.echo(f"wrote {stem}.csv, {stem}.json, " + ", ".join(str(p) for p in figs))


def _blade_backbone_files(blade_file, model, mode, rpm, tips, unit, n_modes, out_dir, beam_file):
    from ..plots.blade import plot_blade_backbones

    names = [m.strip().upper() for m in (model or ",".join(VARIANTS)).split(",") if m.strip()]
    curves = [
        _blade_backbone(blade_file, m, mode, rpm, tips, unit, n_modes, beam_file) for m in names
    ]
    out = Path(out_dir)
    stem = out / f"blade_backbone_{curves[0].mode.replace(' ', '_')}"
    header = ["model", *curves[0].header()]
    write_csv(f"{stem}.csv", header, [[c.model, *row] for c in curves for row in c.rows()])
    write_json(f"{stem}.json", {"backbones": [c.to_dict() for c in curves]})
    figs = save_figure(plot_blade_backbones(curves), stem)
    click.echo(f"wrote {stem}.csv, {stem}.json, " + ", ".join(str(p) for p in figs))
