"""``report.html``: one self-contained page of the whole study.

Figures are embedded as PNG data URIs (the SVG and the data files are linked with
relative paths beside the report), styles are inline, and there is no script and no
network access. Each figure stands beside the paper's figure number and caption, the
reduction it shows (held or free hub) and a comparison sentence computed by its stage.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from ...blade.beam import TABLE2
from ...plots.style import REPORT_CSS
from .stage import COMPUTED, Figure, StageResult
from .tables import Table

__all__ = ["render_report"]

_CSS = (
    REPORT_CSS
    + """
figcaption{margin-top:.6em}.paper{font-weight:600}.hub{color:#555;font-style:italic}
.fail{background:#fdecea;border-left:4px solid #c33;padding:.4em .8em}
.agree{color:#176}.differ{color:#a30}nav ul{columns:2}.scroll{overflow-x:auto;max-width:100%}
.src{color:#555;font-size:.9em}
"""
)


def _esc(x: Any) -> str:
    return html.escape(str(x))


def _cell(x: Any) -> str:
    if isinstance(x, float):
        text = f"{x + 0.0:.6g}"  # + 0.0: no "-0"
        return _esc("0" if text in ("-0", "0") else text)
    return _esc(x)


def _table(t: Table) -> str:
    head = "".join(f"<th>{_esc(h)}</th>" for h in t.header)
    body = "".join(
        "<tr>" + "".join(f"<td>{_cell(c)}</td>" for c in row) + "</tr>" for row in t.rows
    )
    return (
        f'<div class="scroll"><table id="{_esc(t.name)}"><caption>{_esc(t.title)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"
    )


def _figure(out: Path, f: Figure) -> str:
    png = out / f"{f.stem}.png"
    src = "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode("ascii")
    label = f"Paper Fig. {f.paper_figure}." if f.paper_figure is not None else "rotbeam addition."
    links = [f'<a href="{_esc(f.stem)}.svg">SVG</a>', f'<a href="{_esc(f.stem)}.png">PNG</a>']
    links += [f'<a href="{_esc(d)}">{_esc(Path(d).name)}</a>' for d in f.data]
    return (
        f'<figure id="{_esc(f.key)}"><img src="{src}" alt="{_esc(label)} '
        f'{_esc(f.caption)}"><figcaption><span class="paper">{_esc(label)}</span> '
        f'{_esc(f.caption)}<br><span class="hub">Shows: {_esc(f.hub)}.</span>'
        f'<p class="cmp">{_esc(f.comparison)}</p><small>Files: {" | ".join(links)}'
        "</small></figcaption></figure>"
    )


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
            cls = "agree" if kind == p else "differ"
            rows.append(
                f"<tr><td>{_esc(model)}</td><td>{_esc(mode)}</td>"
                f'<td class="{cls}">{_esc(kind)}</td><td>{_esc(p)}</td>'
                f"<td>{_esc(r)}</td></tr>"
            )
    return (
        '<div class="scroll"><table><caption>Amplitude dependence at the held speed: '
        "rotbeam's exact "
        "backbones, the paper's text (Figs. 10-12) and the bending of rotbeam's response "
        "curves (Figs. 13-15)</caption><thead><tr><th>model</th><th>mode</th>"
        "<th>rotbeam (exact backbone)</th><th>paper</th><th>rotbeam response curve</th>"
        "</tr></thead><tbody>" + "".join(rows) + "</tbody></table></div>"
    )


def _stage(out: Path, s: StageResult) -> str:
    parts = [f'<section id="stage-{_esc(s.name)}"><h2>{_esc(s.title)}</h2>']
    if s.status == "missing":
        parts.append(f'<p class="note"><b>Not included:</b> {_esc(s.message)}</p>')
    elif s.status == "failed":
        parts.append(f'<p class="fail"><b>This stage failed:</b> {_esc(s.message)}</p>')
    elif s.message:
        parts.append(f'<p class="note">{_esc(s.message)}</p>')
    if s.status == "ok":
        parts.append(f'<p class="src">Numbers: {_esc(s.source)}.</p>')
    parts += [_table(t) for t in s.tables]
    if s.notes:
        parts.append("<ul>" + "".join(f"<li>{_esc(n)}</li>" for n in s.notes) + "</ul>")
    parts += [_figure(out, f) for f in s.figures]
    parts.append(
        f"<p><small>Stage time {s.seconds:.2f} s, status {_esc(s.status)}.</small></p></section>"
    )
    return "".join(parts)


def render_report(out: Path, stages: Sequence[StageResult], summary: dict) -> str:
    """The HTML text of ``report.html`` for the stages written into ``out``."""
    missing = [s for s in stages if s.status != "ok"]
    nav = "".join(
        f'<li><a href="#stage-{_esc(s.name)}">{_esc(s.title)}</a>'
        f"{'' if s.status == 'ok' else ' (' + _esc(s.status) + ')'}</li>"
        for s in stages
    )
    inputs = summary.get("inputs", {})
    head = (
        f"<p>rotbeam {_esc(summary.get('rotbeam_version'))}, "
        f"{'quick (coarse) run' if inputs.get('quick') else 'full run'}, "
        f"{_esc(summary.get('created_utc'))}, wall time "
        f"{summary.get('wall_time_s', 0):.1f} s. Inputs digest "
        f"<code>{_esc(str(summary.get('inputs_digest'))[:16])}</code> (all inputs in "
        '<a href="summary.json">summary.json</a>).</p>'
    )
    beam = inputs.get("beam", {})
    if beam == asdict(TABLE2):
        beam_words = "for the paper's beam (Table 2)"
    else:
        beam_words = "for a beam other than the paper's: " + _esc(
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
                f'<li><a href="#stage-{_esc(s.name)}">{_esc(s.name)}</a> ({_esc(s.title)}): '
                f"{_esc(s.message)}</li>"
                for s in failed
            )
            + "</ul></div>"
        )
    absent = [s for s in missing if s.status != "failed"]
    if absent:
        warn += (
            '<p class="note"><b>Parts not included in this run:</b></p><ul>'
            + "".join(f"<li>{_esc(s.title)}: {_esc(s.message)}</li>" for s in absent)
            + "</ul>"
        )
    shipped = [s for s in stages if s.status == "ok" and s.source != COMPUTED]
    sources = (
        "<p>Every number in this report was computed in this run"
        + (
            ", except: " + "; ".join(f"{_esc(s.title)}: {_esc(s.source)}" for s in shipped)
            if shipped
            else ""
        )
        + ".</p>"
    )
    body = "".join(_stage(out, s) for s in stages)
    return (
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>rotbeam: paper reproduction</title><style>{_CSS}</style></head><body>"
        f"<h1>rotbeam: the paper's study redone, checked and extended</h1>{head}{intro}"
        f"{warn}{sources}<nav><ul>{nav}</ul></nav>{_trend_table(summary)}{body}</body></html>\n"
    )
