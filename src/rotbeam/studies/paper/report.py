"""``report.html``: one self-contained page of the whole study.

Figures are embedded as PNG data URIs (the SVG and the data files are linked with
relative paths beside the report), styles are inline, and there is no script and no
network access. Each figure stands beside the paper's figure number and caption, the
reduction it shows (held or free hub) and a comparison sentence computed by its stage.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...blade.beam import TABLE2
from ..report import esc, figure, page
from ..report import table as html_table
from .stage import COMPUTED, Figure, StageResult
from .tables import Table

__all__ = ["render_report"]


def _table(t: Table) -> str:
    return html_table(t.header, t.rows, ident=t.name, title=t.title)


def _figure(out: Path, f: Figure) -> str:
    label = f"Paper Fig. {f.paper_figure}." if f.paper_figure is not None else "rotbeam addition."
    return figure(
        out, f.stem, f.caption, data=f.data, key=f.key, label=label, shows=f.hub,
        comparison=f.comparison,
    )  # fmt: skip


def _trend_table(summary: dict) -> str:
    h = summary.get("headline", {})
    trend, paper = h.get("amplitude_trend"), h.get("amplitude_trend_paper", {})
    if not trend:
        return ""
    resp = h.get("forced_response", {})
    rows = []
    for model, per in trend.items():
        for mode, kind in per.items():
            p = paper.get(model, {}).get(mode)
            r = resp.get(model, {}).get(mode, {}).get("bending", "n/a")
            rows.append([model, mode, kind, p, None if p is None else kind == p, r])
    return html_table(
        ["model", "mode", "rotbeam (exact backbone)", "paper", "same as the paper",
         "rotbeam response curve"],
        rows,
        ident="amplitude-trend",
        title="Amplitude dependence at the held speed: rotbeam's exact backbones, the "
        "paper's text (Figs. 10-12) and the bending of rotbeam's response curves "
        "(Figs. 13-15)",
    )  # fmt: skip


def _stage(out: Path, s: StageResult) -> str:
    parts = [f'<section id="stage-{esc(s.name)}"><h2>{esc(s.title)}</h2>']
    if s.status == "missing":
        parts.append(f'<p class="note"><b>Not included:</b> {esc(s.message)}</p>')
    elif s.status == "failed":
        parts.append(f'<p class="fail"><b>This stage failed:</b> {esc(s.message)}</p>')
    elif s.message:
        parts.append(f'<p class="note">{esc(s.message)}</p>')
    if s.status == "ok":
        parts.append(f'<p class="src">Numbers: {esc(s.source)}.</p>')
    parts += [_table(t) for t in s.tables]
    if s.notes:
        parts.append("<ul>" + "".join(f"<li>{esc(n)}</li>" for n in s.notes) + "</ul>")
    parts += [_figure(out, f) for f in s.figures]
    status = s.status
    if s.status == "ok" and s.source != COMPUTED:
        status += " (its numbers come from the source named above)"
    parts.append(f"<p><small>Stage time {s.seconds:.2f} s, status {esc(status)}.</small></p>")
    parts.append("</section>")
    return "".join(parts)


def render_report(out: Path, stages: Sequence[StageResult], summary: dict) -> str:
    """The HTML text of ``report.html`` for the stages written into ``out``.

    Parameters
    ----------
    out : Path
        The folder the stages wrote their figures and data into.
    stages : sequence of StageResult
        The stages, in order.
    summary : dict
        The ``summary.json`` payload (inputs, headline numbers).

    Returns
    -------
    str
        The page, through the one report writer (:mod:`rotbeam.studies.report`).
    """
    missing = [s for s in stages if s.status != "ok"]
    nav = "".join(
        f'<li><a href="#stage-{esc(s.name)}">{esc(s.title)}</a>'
        f"{'' if s.status == 'ok' else ' (' + esc(s.status) + ')'}</li>"
        for s in stages
    )
    inputs = summary.get("inputs", {})
    head = (
        f"<p>rotbeam {esc(summary.get('rotbeam_version'))}, "
        f"{'quick (coarse) run' if inputs.get('quick') else 'full run'}, "
        f"{esc(summary.get('created_utc'))}, wall time "
        f"{summary.get('wall_time_s', 0):.1f} s. Inputs digest "
        f"<code>{esc(str(summary.get('inputs_digest'))[:16])}</code> (all inputs in "
        '<a href="summary.json">summary.json</a>).</p>'
    )
    beam = inputs.get("beam", {})
    if beam == TABLE2.beam_record():
        beam_words = "for the paper's beam (Table 2)"
    else:
        beam_words = "for a beam other than the paper's: " + esc(
            ", ".join(f"{k} = {v}" for k, v in beam.items())
        )
    intro = (
        "<p>Al-Qaisia &amp; Al-Bedoor, <i>Evaluation of different methods for the "
        "consideration of the effect of rotation on the stiffening of rotating beams</i>, "
        f"redone {beam_words} with the corrected equations (see the errata section). "
        "Figs. 3-6 come from spin-up simulations with the hub free after the torque "
        "pulse (coupled frequency); Figs. 7-15 use the held-speed reduction (eqs. 37-40)."
        "</p>"
    )
    warn = ""
    failed = [s for s in missing if s.status == "failed"]
    if failed:
        warn += (
            '<div class="fail"><b>Stages that failed in this run</b> (their figures are '
            "missing; the command exits with status 1):<ul>"
            + "".join(
                f'<li><a href="#stage-{esc(s.name)}">{esc(s.name)}</a> ({esc(s.title)}): '
                f"{esc(s.message)}</li>"
                for s in failed
            )
            + "</ul></div>"
        )
    absent = [s for s in missing if s.status != "failed"]
    if absent:
        warn += (
            '<p class="note"><b>Parts not included in this run:</b></p><ul>'
            + "".join(f"<li>{esc(s.title)}: {esc(s.message)}</li>" for s in absent)
            + "</ul>"
        )
    shipped = [s for s in stages if s.status == "ok" and s.source != COMPUTED]
    sources = (
        "<p>Every number in this report was computed in this run"
        + (
            ", except: " + "; ".join(f"{esc(s.title)}: {esc(s.source)}" for s in shipped)
            if shipped
            else ""
        )
        + ".</p>"
    )
    body = "".join(_stage(out, s) for s in stages)
    return page(
        "rotbeam: paper reproduction",
        f"<h1>rotbeam: the paper's study redone, checked and extended</h1>{head}{intro}"
        f"{warn}{sources}<nav><ul>{nav}</ul></nav>{_trend_table(summary)}{body}",
    )
