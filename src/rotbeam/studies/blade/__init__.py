"""The blade report: ``rotbeam blade FILE --out DIR`` (presentation layer).

:mod:`.study` computes everything (Campbell diagram, modes, backbones of every
shortening model, the adjudication against exact-beam points (:mod:`.exact`: the shipped table, a
computed grid or a file), the ignored inputs);
:mod:`.html` writes the self-contained ``report.html`` and ``summary.json``.
"""

from __future__ import annotations

from .exact import ExactSource, exact_points_for
from .html import write_blade_report
from .study import BladeStudy, BladeStudyOptions, load_exact_points, run_blade_study

__all__ = [
    "BladeStudy",
    "ExactSource",
    "exact_points_for",
    "BladeStudyOptions",
    "load_exact_points",
    "run_blade_study",
    "write_blade_report",
]
