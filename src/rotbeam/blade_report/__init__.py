"""The blade report: ``rotbeam blade FILE --out DIR`` (presentation layer).

:mod:`.study` computes everything (Campbell diagram, modes, backbones of every
shortening model, the adjudication when exact-beam points are given, the ignored inputs);
:mod:`.html` writes the self-contained ``report.html`` and ``summary.json``.
"""

from __future__ import annotations

from .html import write_blade_report
from .study import BladeStudy, BladeStudyOptions, load_exact_points, run_blade_study

__all__ = [
    "BladeStudy",
    "BladeStudyOptions",
    "load_exact_points",
    "run_blade_study",
    "write_blade_report",
]
