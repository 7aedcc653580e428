"""``report.html`` of a blade: one self-contained page (images embedded, no script, no
network), and the files beside it."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ... import io
from ...plots.style import REPORT_CSS, line_key
from .study import BladeStudy

__all__ = ["write_blade_report"]

_CSS = (
    REPORT_CSS
    + """
.warn{color:#a30}.scroll{max-height:28em;overflow:auto}
"""
)


def _esc(x: Any) -> str:
    return html.escape(str(x))


def _cell(x: Any) -> str:
    if x is None:
        return "&ndash;"
    if isinstance(x, float):
        return _esc(f"{x:.6g}")
    return _esc(x)


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]], *, ident: str, title: str) -> str:
    head = "".join(f"<th>{_esc(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_cell(c)}</td>" for c in r) + "</tr>" for r in rows)
    return (
        f'<div class="scroll"><table id="{_esc(ident)}"><caption>{_esc(title)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"
    )


def _figure(out: Path, stem: str, caption: str, data: Sequence[str] = ()) -> str:
    png = out / f"{stem}.png"
    src = "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode("ascii")
    files = [(f"{stem}.svg", "SVG"), (f"{stem}.png", "PNG"), *((d, d) for d in data)]
    links = [f'<a href="{_esc(f)}">{_esc(t)}</a>' for f, t in files if (out / f).is_file()]
    return (
        f'<figure id="{_esc(stem)}"><img src="{src}" alt="{_esc(caption)}">'
        f"<figcaption>{_esc(caption)}<br><small>Files: {' | '.join(links)}</small>"
        "</figcaption></figure>"
    )


def _sentences(items: Sequence[str]) -> str:
    return "".join(f'<p class="cmp">{_esc(s)}</p>' for s in items)


def _files(study: BladeStudy, out: Path, formats: tuple[str, ...]) -> list[str]:
    """Write figures (``formats``) and data; return the backbone figure stems."""
    from ...plots.blade import plot_adjudication_errors, plot_blade_backbones, plot_mode_shapes

    names = []
    if "svg" in formats:  # everything rotbeam campbell --out writes
        study.campbell.save(out, stem="campbell")
    else:
        camp = study.campbell
        io.write_json(out / "campbell.json", _jsonable(camp.to_dict()))
        io.save_figure(camp.plot(), out / "campbell", formats)
    io.save_figure(plot_mode_shapes(study.modes), out / "mode_shapes", formats)
    io.write_json(out / "modes.json", study.modes.to_dict(shapes=True))
    for mode in dict.fromkeys(b.mode for b in study.backbones):
        sel = [b for b in study.backbones if b.mode == mode]
        stem = f"backbone_{mode.replace(' ', '_')}"
        io.save_figure(plot_blade_backbones(sel), out / stem, formats)
        header = ["model", "n_modes", *sel[0].header()]
        rows = [[b.model, b.n_modes, *r] for b in sel for r in b.rows()]
        io.write_csv(out / f"{stem}.csv", header, rows)
        names.append(stem)
    if study.adjudication is not None:
        adj = study.adjudication
        io.save_figure(plot_adjudication_errors(adj), out / "adjudication", formats)
        io.write_csv(out / "adjudication.csv", adj.header(), adj.table_rows())
    return names


def _adjudication_html(study: BladeStudy, out: Path) -> str:
    adj = study.adjudication
    if adj is None:
        return (
            '<p class="note" id="adjudication-missing">No adjudication: '
            f"{_esc(study.adjudication_reason)}.</p>"
        )
    keys = ["direction", "model", "kind", "n_points", "max_abs_error", "max_abs_shift_error"]
    rows = [[s[k] for k in keys] + [f"{s['trend_agreement']}/{s['trend_cases']}"]
            for s in adj.summary]  # fmt: skip
    table = _table(
        [*keys, "same trend as exact"],
        rows,
        ident="adjudication-summary",
        title="Errors (fractions)",
    )
    point_keys = ["direction", "mode", "rpm", "tip_deflection_m", "model", "exact_hz",
                  "single_hz", "nmode_hz", "error_single", "error_nmode"]  # fmt: skip
    points = _table(
        point_keys,
        [[r[k] for k in point_keys] for r in adj.rows],
        ident="adjudication-points",
        title="Every point",
    )
    fig = _figure(
        out,
        "adjudication",
        f"Frequency error of each model against the exact beam ({line_key(adj.models)}; "
        f"single-mode thick, {adj.n_modes}-mode thin).",
        ["adjudication.csv"],
    )
    skipped = ""
    if adj.skipped:
        skipped = _table(
            ["label", "rpm", "tip_deflection_m", "status"],
            [[p["label"], p["rpm"], p["tip_deflection_m"], p["status"]] for p in adj.skipped],
            ident="adjudication-skipped",
            title="Exact points without a value",
        )
    source = ""
    if study.exact_source is not None:
        source = (
            f'<p class="note" id="adjudication-source">{_esc(study.exact_source.sentence())}</p>'
        )
    return source + _sentences(adj.verdicts) + table + fig + points + skipped


def write_blade_report(
    study: BladeStudy, out_dir: str | Path, *, formats: tuple[str, ...] = ("png", "svg")
) -> list[Path]:
    """Write ``report.html``, ``summary.json`` and the figures and data beside them.

    Parameters
    ----------
    study : BladeStudy
        What to report.
    out_dir : str or Path
        Output folder (created).
    formats : tuple of str
        Figure files; PNG is always written (and embedded in the page), ``("png",)``
        skips the SVG copies and the Campbell NetCDF (``--quick``).

    Returns
    -------
    list of Path
        ``report.html`` and ``summary.json``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    formats = tuple(dict.fromkeys(("png", *formats)))
    stems = _files(study, out, formats)
    b, camp = study.blade, study.campbell
    summary = study.summary()
    io.write_json(out / "summary.json", _jsonable(summary))
    inputs: list[Any] = [
        ["name", b.name], ["source", b.source or "-"], ["length (m)", b.length],
        ["hub radius (m)", b.hub_radius], ["precone (deg)", b.precone],
        ["pitch (deg)", b.pitch], ["tip mass (kg)", b.tip_mass], ["mass (kg)", b.mass],
        ["stations", b.n_stations], ["held rotor speed (rpm)", study.rpm],
    ]  # fmt: skip
    crossings = [[c["mode"], c["harmonic"], c["rpm"], c["frequency_hz"]] for c in camp.crossings]
    modes = [
        [m["label"], m["frequency_hz"], m["participation"]["flap"], m["participation"]["edge"]]
        for m in study.modes.summary()
    ]
    coeff_keys = ["label", "omega_n", "beta3", "beta5", "beta6", "beta7", "beta9", "beta13"]
    coeffs = [[row[k] for k in coeff_keys] for row in study.basis.table]
    ignored = [
        [i["name"], i["max_abs"], i["reason"], "yes" if i["warning"] else "no"]
        for i in study.ignored
    ]
    crossing_text = (
        f"{len(crossings)} crossing(s) of a mode with a 1P..6P line between "
        f"{camp.rpm[0]:g} and {camp.rpm[-1]:g} rpm."
    )
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>rotbeam blade report: {_esc(b.name)}</title><style>{_CSS}</style></head><body>",
        f"<h1>Blade report: {_esc(b.name)}</h1>",
        "<p>Linear modes, Campbell diagram and the nonlinear natural frequency of each "
        "axial-shortening model (CM, PM, KM, KPM) at a held rotor speed, computed by rotbeam "
        "from the blade's own modes. Data: <a href='summary.json'>summary.json</a>.</p>",
        "<h2 id='inputs'>Blade</h2>",
        _table(["input", "value"], inputs, ident="inputs", title="Description"),
        "<h2 id='campbell'>Campbell diagram</h2>",
        f'<p class="cmp">{_esc(crossing_text)}</p>',
        _figure(out, "campbell", "Frequencies (Hz) against rotor speed (rpm), 1P..6P lines, "
                "crossings marked.", ["campbell.csv", "campbell.nc", "campbell_crossings.csv"]),
        _table(["mode", "harmonic", "rpm", "frequency (Hz)"], crossings, ident="crossings",
               title="Crossings"),
        f"<p><small>Campbell status: {_esc(camp.status)} {_esc(camp.message)}</small></p>",
        "<h2 id='modes'>Mode shapes</h2>",
        _figure(out, "mode_shapes", f"Mode shapes at {study.rpm:g} rpm, tip deflection 1: w out "
                "of the plane of rotation, v in it.", ["modes.json"]),
        _table(["mode", "frequency (Hz)", "flap share", "edge share"], modes, ident="mode-table",
               title=f"Modes at {study.rpm:g} rpm"),
        _table(coeff_keys, coeffs, ident="coefficients",
               title="Shortening-model coefficients of each mode (omega_n in rad/s)"),
        "<h2 id='backbones'>Nonlinear frequency against tip deflection</h2>",
        _sentences(study.sentences),
    ]  # fmt: skip
    for stem in stems:
        label = stem.removeprefix("backbone_").replace("_", " ")
        parts.append(
            _figure(
                out,
                stem,
                f"{label}: frequency (Hz) of each model against tip deflection (m) at "
                f"{study.rpm:g} rpm (held speed), and each model's change from zero "
                f"deflection ({line_key(study.options.models)}; thin with markers: "
                "N-mode); grey: the blade's linear frequency.",
                [f"{stem}.csv"],
            )
        )
    parts += [
        "<h2 id='adjudication'>Adjudication against the exact beam</h2>",
        _adjudication_html(study, out),
        "<h2 id='ignored'>Inputs not used</h2>",
        _table(["input", "max |value|", "assumed instead", "changes the answer"], ignored,
               ident="ignored-table", title="Ignored inputs"),
        "</body></html>",
    ]  # fmt: skip
    report = io.write_text(out / "report.html", "\n".join(parts))
    return [report, out / "summary.json"]


def _jsonable(payload: Any) -> Any:
    """Strict JSON through the one cleaner, :func:`rotbeam.io.jsonable`."""
    return io.jsonable(payload)
