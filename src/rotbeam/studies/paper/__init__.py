"""The paper reproduction: ``rotbeam paper`` as a library.

* :func:`run_paper` - the whole study into an output folder (figures as PNG + SVG,
  data as CSV/NetCDF, ``summary.json``, ``report.html``).
* :class:`PaperConfig` - every grid and option (full and ``quick`` presets).
* :func:`run_study` - the stages alone, into any folder.
* :mod:`~rotbeam.studies.paper.tables` - Tables 1-2 as data.

Stages and the paper figures they reproduce: ``tables`` (Tables 1-2, coefficients,
linear held/free frequencies), ``cascades`` (Figs. 3-6, free hub), ``speed``
(Figs. 7-9), ``backbones`` (Figs. 10-12, exact and approximate), ``response``
(Figs. 13-15, with Floquet stability), ``reference`` (adjudication, optional),
``errata``.

Layout, dependencies one way: :mod:`~rotbeam.studies.paper.stage` (context, figure, result)
and :mod:`~rotbeam.studies.paper.findings` (every sentence that states a finding, built from
its numbers) <- :mod:`~rotbeam.studies.paper.stages_free`, :mod:`~rotbeam.studies.paper.stages_sim`
(with :mod:`~rotbeam.studies.paper.forced_figures`, the curves of Figs. 13-15, and
:mod:`~rotbeam.studies.paper.plots`) <- :mod:`~rotbeam.studies.paper.study` <-
:mod:`~rotbeam.studies.paper.output` (with :mod:`~rotbeam.studies.paper.report`,
:mod:`~rotbeam.studies.paper.summary`).
"""

from __future__ import annotations

from .config import PaperConfig
from .output import PaperRun, check_output_folder, run_paper
from .stage import Context, Figure, StageResult
from .study import run_study, stage_names
from .tables import Table, coefficient_table, linear_table, table1, table2

__all__ = [
    "Context",
    "Figure",
    "PaperConfig",
    "PaperRun",
    "StageResult",
    "Table",
    "check_output_folder",
    "coefficient_table",
    "linear_table",
    "run_paper",
    "run_study",
    "stage_names",
    "table1",
    "table2",
]
