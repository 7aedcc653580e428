"""The one report engine of rotbeam's studies (presentation layer).

The paper reproduction (:mod:`rotbeam.studies.paper`) and the blade report
(:mod:`rotbeam.studies.blade`) are two studies that feed it:

* :mod:`.html` - one HTML writer: one cell formatter, tables, figures (PNG embedded, the
  files beside the page linked), notes, and one style sheet;
* :mod:`.trend` - one classifier of how a frequency moves with amplitude (its backbone
  coefficient), with one documented threshold (:data:`~.trend.TREND_TOLERANCE`) and one
  encoding (``"hardening"``, ``"softening"``, ``"nearly constant"``, ``"undetermined"``);
* :mod:`.words` - the numbers of a sentence: how a value, a percentage, a count of cases
  is written, and "agrees"/"differs" chosen from the numbers.

Every finding sentence of both reports is built by its study from the numbers it cites
with these pieces; no verdict is typed in.
"""

from __future__ import annotations

from .html import REPORT_CSS, cell, esc, figure, note, page, sentences, table
from .trend import KINDS, TREND_TOLERANCE, Trend, amplitude_trend, classify, coefficient, moves
from .words import cases, fmt, pct, ppm, signed_pct, verdict

__all__ = [
    "KINDS",
    "REPORT_CSS",
    "TREND_TOLERANCE",
    "Trend",
    "amplitude_trend",
    "cases",
    "cell",
    "classify",
    "coefficient",
    "esc",
    "figure",
    "fmt",
    "moves",
    "note",
    "page",
    "pct",
    "ppm",
    "sentences",
    "signed_pct",
    "table",
    "verdict",
]
