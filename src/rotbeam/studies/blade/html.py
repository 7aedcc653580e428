"""``report.html`` of a blade: one self-contained page (images embedded, no script, no
network) written by the one report engine (:mod:`rotbeam.studies.report`), and the files
beside it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ... import io
from ...plots.style import line_key
from ..report import esc, figure, note, page, sentences, table
from .study import BladeStudy, Progress
from .verdicts import KINDS_TEXT, evidence, summary, verdicts

__all__ = ["campbell_sentences", "write_blade_report", "write_report_files"]


def _files(
    study: BladeStudy, out: Path, formats: tuple[str, ...], progress: Progress | None = None
) -> list[str]:
    """Write figures (``formats``) and data; return the backbone figure stems."""
    from ...plots.blade import plot_adjudication_errors, plot_blade_backbones, plot_mode_shapes

    step = progress or (lambda *a: None)
    backbone_modes = list(dict.fromkeys(b.mode for b in study.backbones))
    total = 2 + len(backbone_modes) + (study.adjudication is not None)
    names = []
    step("report", 0, total, "figures")
    if "svg" in formats:  # everything rotbeam campbell --out writes
        study.campbell.save(out, stem="campbell")
    else:
        camp = study.campbell
        io.write_json(out / "campbell.json", camp.to_dict())
        io.save_figure(camp.plot(), out / "campbell", formats)
    step("report", 1, total, "figures")
    io.save_figure(plot_mode_shapes(study.modes), out / "mode_shapes", formats)
    io.write_json(out / "modes.json", study.modes.to_dict(shapes=True))
    step("report", 2, total, "figures")
    for k, mode in enumerate(backbone_modes):
        sel = [b for b in study.backbones if b.mode == mode]
        stem = f"backbone_{mode.replace(' ', '_')}"
        io.save_figure(plot_blade_backbones(sel), out / stem, formats)
        step("report", 3 + k, total, "figures")
        header = ["model", "n_modes", *sel[0].header()]
        rows = [[b.model, b.n_modes, *r] for b in sel for r in b.rows()]
        io.write_csv(out / f"{stem}.csv", header, rows)
        names.append(stem)
    if study.adjudication is not None:
        adj = study.adjudication
        io.save_figure(plot_adjudication_errors(adj), out / "adjudication", formats)
        io.write_csv(out / "adjudication.csv", adj.header(), adj.table_rows())
    return names


def campbell_sentences(study: BladeStudy) -> list[str]:
    """What the Campbell diagram shows, from its numbers: crossings in the operating range
    and the smallest margin of each mode at rated.

    Parameters
    ----------
    study : BladeStudy
        The study.

    Returns
    -------
    list of str
        The sentences.
    """
    camp = study.campbell
    op = camp.operating
    inside = [c for c in camp.crossings if c["in_operating_range"]]
    hs = camp.harmonics
    lines = (
        f"{hs[0]}P..{hs[-1]}P"
        if list(hs) == list(range(hs[0], hs[-1] + 1)) and len(hs) > 2
        else ", ".join(f"{h}P" for h in hs)
    )
    text = (
        f"{len(camp.crossings)} crossing(s) of a mode with a {lines} line between "
        f"{camp.rpm[0]:g} and {camp.rpm[-1]:g} rpm (found by root-finding between the speeds)"
    )
    if op is None:
        return [text + "; no rated speed, so no margins."]
    where = (
        f"{op.cut_in_rpm:g} to {op.rated_rpm:g} rpm"
        if op.cut_in_rpm is not None
        else f"0 (cut-in not known) to {op.rated_rpm:g} rpm"
    )
    text += f", {len(inside)} of them in the operating range ({where})"
    if inside:
        text += ": " + ", ".join(
            f"{c['mode']} with {c['harmonic']}P at {c['rpm']:.4g} rpm" for c in inside
        )
    out = [text + "."]
    closest: dict[str, dict[str, Any]] = {}
    for m in camp.margins:
        best = closest.get(m["mode"])
        if best is None or abs(m["margin_percent"]) < abs(best["margin_percent"]):
            closest[m["mode"]] = m
    if closest:
        out.append(
            f"At rated {op.rated_rpm:g} rpm ({op.rated_source}) each mode's nearest line: "
            + "; ".join(
                f"{m['mode']} {m['frequency_hz']:.4g} Hz, {m['margin_percent']:+.3g} % from "
                f"{m['harmonic']}P ({m['excitation_hz']:.4g} Hz)"
                for m in closest.values()
            )
            + "."
        )
    ex = camp.exclusion
    if ex is not None:
        out.append(
            f"Exclusion bands of +-{ex['percent']:g} % around each line: "
            + (
                "; ".join(
                    f"{v['mode']} inside the {v['harmonic']}P band from {v['rpm_from']:.4g} "
                    f"to {v['rpm_to']:.4g} rpm"
                    for v in ex["violations"]
                )
                if ex["violations"]
                else "no mode inside a band in the operating range"
            )
            + "."
        )
    return out


def _campbell_html(study: BladeStudy, out: Path) -> list[str]:
    camp = study.campbell
    crossings = [
        [c["mode"], c["harmonic"], c["rpm"], c["frequency_hz"], c["in_operating_range"]]
        for c in camp.crossings
    ]
    parts = [
        "<h2 id='campbell'>Campbell diagram</h2>",
        sentences(campbell_sentences(study)),
        figure(
            out,
            "campbell",
            "Frequencies (Hz) against rotor speed (rpm): excitation lines, operating range "
            "shaded, rated speed dashed, crossings circled (filled in the operating range), "
            "margins at rated beside the chart.",
            data=["campbell.csv", "campbell.nc", "campbell_crossings.csv", "campbell_margins.csv"],
        ),
    ]
    op = camp.operating
    if camp.margins and op is not None:
        hs = camp.harmonics
        rows = []
        for label in camp.labels:
            by = {m["harmonic"]: m for m in camp.margins if m["mode"] == label}
            rows.append(
                [label, by[hs[0]]["frequency_hz"], *(round(by[h]["margin_percent"], 2) for h in hs)]
            )
        parts.append(
            table(
                ["mode", "frequency (Hz)", *(f"{h}P (%)" for h in hs)],
                rows,
                ident="margins",
                title=f"Margin of each mode to each excitation line at rated {op.rated_rpm:g} "
                f"rpm, (f_mode - f_line) / f_line in %, + above the line "
                f"(rated speed: {op.rated_source})",
            )
        )
    parts.append(
        table(
            ["mode", "harmonic", "rpm", "frequency (Hz)", "in the operating range"],
            crossings,
            ident="crossings",
            title="Crossings",
        )
    )
    if camp.exclusion is not None and camp.exclusion["violations"]:
        keys = ["mode", "harmonic", "rpm_from", "rpm_to", "closest_margin_percent", "crosses_line"]
        parts.append(
            table(
                keys,
                [[v[k] for k in keys] for v in camp.exclusion["violations"]],
                ident="exclusion",
                title=f"Modes inside a +-{camp.exclusion['percent']:g} % band in the "
                "operating range",
            )
        )
    flagged = camp.outside_model()
    if flagged:
        parts.append(
            note(
                f"{len(flagged)} of {len(camp.validity)} modes lie outside the "
                "Euler-Bernoulli beam model (estimated shear and rotary-inertia correction "
                "above 1 %): " + ", ".join(x["mode"] for x in flagged) + ".",
                ident="validity",
            )
        )
    parts.append(f"<p><small>Campbell status: {esc(camp.status)} {esc(camp.message)}</small></p>")
    return parts


def _adjudication_html(study: BladeStudy, out: Path) -> str:
    adj = study.adjudication
    if adj is None:
        return note(f"{study.adjudication_reason}.", ident="adjudication-missing",
                    bold="No adjudication:")  # fmt: skip
    length = study.blade.length
    rows = []
    for s in summary(adj, length):
        sel = [r for r in adj.rows if (r["direction"], r["model"]) == (s["direction"], s["model"])]
        rows.append(
            [
                s["direction"],
                s["model"],
                KINDS_TEXT[s["kind"]] if s["kind"] == "single" else f"{adj.n_modes}-mode",
                s["n_points"],
                None if s["max_abs_error"] is None else 100.0 * s["max_abs_error"],
                None if s["max_abs_shift_error"] is None else 100.0 * s["max_abs_shift_error"],
                f"{s['trend_agreement']} of {s['trend_cases']}",
                evidence(sel, length, key=f"{s['kind']}_hz"),
            ]
        )
    summary_table = table(
        ["direction", "model", "kind", "points", "largest error (%)",
         "largest amplitude-dependence error (%)", "same trend as the exact beam", "evidence"],
        rows,
        ident="adjudication-summary",
        title="Each model against the exact beam (errors in %)",
    )  # fmt: skip
    point_keys = ["direction", "mode", "rpm", "tip_deflection_m", "model", "exact_hz",
                  "single_hz", "nmode_hz"]  # fmt: skip
    points = table(
        [*point_keys, "error_single (%)", "error_nmode (%)"],
        [
            [r[k] for k in point_keys]
            + [None if r[k] is None else 100.0 * r[k] for k in ("error_single", "error_nmode")]
            for r in adj.rows
        ],
        ident="adjudication-points",
        title="Every point",
        tall=True,
    )
    fig = figure(
        out,
        "adjudication",
        f"Frequency error of each model against the exact beam ({line_key(adj.models)}; "
        f"single-mode thick, {adj.n_modes}-mode thin).",
        data=["adjudication.csv"],
    )
    skipped = ""
    if adj.skipped:
        skipped = table(
            ["label", "rpm", "tip_deflection_m", "status"],
            [[p["label"], p["rpm"], p["tip_deflection_m"], p["status"]] for p in adj.skipped],
            ident="adjudication-skipped",
            title="Exact points without a value",
        )
    source = ""
    if study.exact_source is not None:
        source = note(study.exact_source.sentence(), ident="adjudication-source")
    said = sentences(verdicts(adj, length))
    return source + said + summary_table + fig + points + skipped


def write_report_files(
    study: BladeStudy,
    out_dir: str | Path,
    *,
    formats: tuple[str, ...] = ("png", "svg"),
    progress: Progress | None = None,
) -> Path:
    """Write ``report.html``, the figures and the data into ``out_dir`` (not
    ``summary.json``: :func:`write_blade_report` adds it with the list of the files).

    Parameters
    ----------
    study : BladeStudy
        What to report.
    out_dir : str or Path
        Folder (created).
    formats : tuple of str
        Figure files; PNG is always written (and embedded in the page).
    progress : callable, optional
        ``progress("report", done, total, "figures")`` as each figure is written.

    Returns
    -------
    Path
        ``report.html``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    formats = tuple(dict.fromkeys(("png", *formats)))
    stems = _files(study, out, formats, progress)
    b = study.blade
    inputs: list[Any] = [
        ["name", b.name], ["title in the file", study.campbell.title],
        ["source", b.source or "-"], ["length (m)", b.length],
        ["hub radius (m)", b.hub_radius], ["precone (deg)", b.precone],
        ["pitch (deg)", b.pitch], ["tip mass (kg)", b.tip_mass], ["mass (kg)", b.mass],
        ["stations", b.n_stations], ["held rotor speed (rpm)", study.rpm],
    ]  # fmt: skip
    modes = [
        [m["label"], m["frequency_hz"], *m["participation"].values()] for m in study.modes.summary()
    ]
    families = list(study.modes.summary()[0]["participation"]) if modes else []
    coeff_keys = ["label", "omega_n", "beta3", "beta5", "beta6", "beta7", "beta9", "beta13"]
    coeffs = [[row[k] for k in coeff_keys] for row in study.basis.table]
    ignored = [[i["name"], i["max_abs"], i["reason"], i["effect"]] for i in study.ignored]
    parts = [
        f"<h1>Blade report: {esc(study.campbell.title or b.name)}</h1>",
        "<p>Linear modes, Campbell diagram with the operating range and the margins at the "
        "rated speed, and the nonlinear natural frequency of each axial-shortening model "
        "(CM, PM, KM, KPM) at a held rotor speed, computed by rotbeam from the blade's own "
        "modes. Data: <a href='summary.json'>summary.json</a>.</p>",
        "<h2 id='inputs'>Blade</h2>",
        table(["input", "value"], inputs, ident="inputs", title="Description"),
        *_campbell_html(study, out),
        "<h2 id='modes'>Mode shapes</h2>",
        figure(out, "mode_shapes", f"Mode shapes at {study.rpm:g} rpm, tip deflection 1: w out "
               "of the plane of rotation, v in it.", data=["modes.json"]),
        table(["mode", "frequency (Hz)", *(f"{f} share" for f in families)], modes,
              ident="mode-table", title=f"Modes at {study.rpm:g} rpm"),
        table(coeff_keys, coeffs, ident="coefficients",
              title="Shortening-model coefficients of each mode (omega_n in rad/s)"),
        "<h2 id='backbones'>Nonlinear frequency against tip deflection</h2>",
        sentences(study.sentences),
    ]  # fmt: skip
    for stem in stems:
        label = stem.removeprefix("backbone_").replace("_", " ")
        parts.append(
            figure(
                out,
                stem,
                f"{label}: frequency (Hz) of each model against tip deflection (m) at "
                f"{study.rpm:g} rpm (held speed), and each model's change from zero "
                f"deflection ({line_key(study.options.models)}; thin with markers: "
                "N-mode); grey: the blade's linear frequency.",
                data=[f"{stem}.csv"],
            )
        )
    parts += [
        "<h2 id='adjudication'>Adjudication against the exact beam</h2>",
        _adjudication_html(study, out),
        "<h2 id='ignored'>Inputs not used</h2>",
        table(["input", "max |value|", "assumed instead", "effect on the answer"], ignored,
              ident="ignored-table", title="Ignored inputs, and what leaving each out does"),
    ]  # fmt: skip
    name = study.campbell.title or b.name
    return io.write_text(out / "report.html", page(f"rotbeam blade report: {name}", "".join(parts)))


def write_blade_report(
    study: BladeStudy,
    out_dir: str | Path,
    *,
    formats: tuple[str, ...] = ("png", "svg"),
    force: bool = False,
    progress: Progress | None = None,
) -> list[Path]:
    """Write the report into ``out_dir`` safely: ``report.html``, ``summary.json`` (with
    the list of every file) and the figures and data beside them.

    The folder must be absent or empty unless ``force``; the files are written into a
    staging folder that then replaces ``out_dir`` (:func:`rotbeam.io.replace_folder`), so
    the folder holds exactly the files ``summary.json`` lists, and an interrupted run leaves
    the earlier content as it was. An exact-beam point file computed into ``out_dir``
    (:data:`~rotbeam.studies.blade.exact.EXACT_POINTS_FILE`) is carried over.

    Parameters
    ----------
    study : BladeStudy
        What to report.
    out_dir : str or Path
        Output folder.
    formats : tuple of str
        Figure files; PNG is always written (and embedded in the page), ``("png",)``
        skips the SVG copies and the Campbell NetCDF (``--quick``).
    force : bool
        Replace a non-empty folder.
    progress : callable, optional
        ``progress(stage, done, total, message)`` as the figures are written.

    Returns
    -------
    list of Path
        ``report.html`` and ``summary.json`` in ``out_dir``.
    """
    from .exact import EXACT_POINTS_FILE

    out = Path(out_dir)
    io.check_output_folder(out, force=force, resumable=(EXACT_POINTS_FILE,))
    with io.staged_folder(out) as staging:
        write_report_files(study, staging, formats=formats, progress=progress)
        kept = out / EXACT_POINTS_FILE
        if kept.is_file():
            io.write_text(staging / EXACT_POINTS_FILE, kept.read_text(encoding="utf-8"))
        summary = {"generator": GENERATOR, **study.summary(), "files": io.manifest(staging)}
        io.write_json(staging / "summary.json", summary)
    return [out / "report.html", out / "summary.json"]


GENERATOR = "rotbeam blade"
"""Value of ``summary.json["generator"]``: marks a folder as a blade report."""
