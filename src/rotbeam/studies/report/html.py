"""One HTML writer for every report: cells, tables, figures, notes, the page and its style.

A report is one self-contained page: figures embedded as PNG data URIs (their SVG, PNG
and data files linked beside the page with relative paths, only those that exist), the
style sheet inline, no script and no network access. Wide tables scroll inside their box,
so no table makes the page wider than the window.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["REPORT_CSS", "cell", "esc", "figure", "note", "page", "sentences", "table"]

REPORT_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:.85em}
td,th{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}figure{margin:1.5em 0;padding:1em;border:1px solid #ddd;
border-radius:6px}figure img{max-width:100%;height:auto;display:block;margin:auto}
figcaption{margin-top:.6em}
.cmp{background:#f6f8fa;border-left:4px solid #4a7;padding:.4em .8em}
.note{background:#fff6e0;border-left:4px solid #e0a000;padding:.4em .8em}
.fail{background:#fdecea;border-left:4px solid #c33;padding:.4em .8em}
.warn{color:#a30}.agree{color:#176}.differ{color:#a30}
.paper{font-weight:600}.hub{color:#555;font-style:italic}.src{color:#555;font-size:.9em}
.scroll{overflow-x:auto;max-width:100%}.tall{max-height:28em;overflow:auto}
nav ul{columns:2}code{background:#f3f3f3;padding:0 .2em}small{color:#666}
"""
"""The one style sheet of the reports."""


def esc(x: Any) -> str:
    """``x`` as HTML text (escaped).

    Parameters
    ----------
    x : Any
        The value (``str`` of it is escaped).

    Returns
    -------
    str
        Safe HTML text.
    """
    return html.escape(str(x))


def cell(x: Any) -> str:
    """One table cell: the one formatter of every report's tables.

    Parameters
    ----------
    x : Any
        ``None`` (no value), a bool, a number or text.

    Returns
    -------
    str
        ``"&ndash;"`` for ``None`` or a non-finite number, ``yes``/``no`` for a bool, a
        float with 6 significant digits (never ``-0``), anything else escaped.

    Examples
    --------
    >>> cell(None), cell(True), cell(-0.0), cell(1.23456789), cell("a<b")
    ('&ndash;', 'yes', '0', '1.23457', 'a&lt;b')
    """
    if x is None:
        return "&ndash;"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "&ndash;"
        text = f"{x + 0.0:.6g}"  # + 0.0: no "-0"
        return esc("0" if text in ("-0", "0") else text)
    return esc(x)


def table(
    header: Sequence[str],
    rows: Sequence[Sequence[Any]],
    *,
    ident: str,
    title: str,
    tall: bool = False,
) -> str:
    """A captioned table in a box that scrolls when it is wider than the page.

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : sequence of sequence
        Cells (formatted by :func:`cell`).
    ident : str
        The table's ``id``.
    title : str
        Its caption.
    tall : bool
        Also cap its height (a long table scrolls vertically).

    Returns
    -------
    str
        The HTML.
    """
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{cell(c)}</td>" for c in r) + "</tr>" for r in rows)
    box = "scroll tall" if tall else "scroll"
    return (
        f'<div class="{box}"><table id="{esc(ident)}"><caption>{esc(title)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"
    )


def figure(
    out: Path,
    stem: str,
    caption: str,
    *,
    data: Sequence[str] = (),
    key: str | None = None,
    label: str | None = None,
    shows: str | None = None,
    comparison: str | None = None,
) -> str:
    """A figure: the PNG embedded, its caption, and links to its files beside the page.

    Parameters
    ----------
    out : Path
        The report's folder.
    stem : str
        Path of the image relative to ``out``, without ``.png``/``.svg``.
    caption : str
        What it shows.
    data : sequence of str
        Data files behind it (relative paths).
    key : str, optional
        The figure's ``id``; default ``stem``.
    label : str, optional
        A bold label before the caption (e.g. ``"Paper Fig. 10."``).
    shows : str, optional
        Which reduction or case it shows (italic line).
    comparison : str, optional
        The finding sentence, built from the numbers.

    Returns
    -------
    str
        The HTML; links only to files that exist.
    """
    png = out / f"{stem}.png"
    src = "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode("ascii")
    files = [(f"{stem}.svg", "SVG"), (f"{stem}.png", "PNG"), *((d, Path(d).name) for d in data)]
    links = [f'<a href="{esc(f)}">{esc(t)}</a>' for f, t in files if (out / f).is_file()]
    alt = f"{label} {caption}" if label else caption
    parts = [f'<figure id="{esc(key or stem)}"><img src="{src}" alt="{esc(alt)}"><figcaption>']
    if label:
        parts.append(f'<span class="paper">{esc(label)}</span> ')
    parts.append(esc(caption))
    if shows:
        parts.append(f'<br><span class="hub">Shows: {esc(shows)}.</span>')
    if comparison:
        parts.append(f'<p class="cmp">{esc(comparison)}</p>')
    else:
        parts.append("<br>")
    parts.append(f"<small>Files: {' | '.join(links)}</small></figcaption></figure>")
    return "".join(parts)


def sentences(items: Sequence[str], *, css: str = "cmp") -> str:
    """Finding sentences, one paragraph each.

    Parameters
    ----------
    items : sequence of str
        The sentences.
    css : str
        Their class (``"cmp"`` a finding, ``"note"`` a caveat).

    Returns
    -------
    str
        The HTML.
    """
    return "".join(f'<p class="{esc(css)}">{esc(s)}</p>' for s in items)


def note(text: str, *, ident: str | None = None, bold: str | None = None) -> str:
    """A caveat paragraph.

    Parameters
    ----------
    text : str
        The note.
    ident : str, optional
        Its ``id``.
    bold : str, optional
        A bold lead-in.

    Returns
    -------
    str
        The HTML.
    """
    at = f' id="{esc(ident)}"' if ident else ""
    lead = f"<b>{esc(bold)}</b> " if bold else ""
    return f'<p class="note"{at}>{lead}{esc(text)}</p>'


def page(title: str, body: str) -> str:
    """The whole document: head with the style sheet, then ``body``.

    Parameters
    ----------
    title : str
        The page title.
    body : str
        The body's HTML.

    Returns
    -------
    str
        The HTML document.
    """
    return (
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{esc(title)}</title><style>{REPORT_CSS}</style></head><body>"
        f"{body}</body></html>\n"
    )
