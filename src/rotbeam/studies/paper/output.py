"""The output folder of ``rotbeam paper``: refuse to clobber, stage, then swap in.

The study is written into a hidden staging folder beside the target
(``.NAME.partial-XXXX``); only when every stage, ``summary.json`` and ``report.html``
are written does the staging folder replace the target. An interrupted run therefore
leaves the previous output untouched and no half-written file anywhere (each file is
also written atomically by :mod:`rotbeam.io`), and a finished run never contains
files left over from an earlier one: nothing is reused.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

from ... import io
from ...blade.beam import TABLE2
from ...blade.description import Blade
from ...io import check_output_folder, write_json, write_text
from .config import PaperConfig
from .report import render_report
from .stage import Progress, StageResult
from .study import run_study
from .summary import build_summary, manifest

__all__ = ["PaperRun", "check_output_folder", "run_paper"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PaperRun:
    """What :func:`run_paper` produced.

    Parameters
    ----------
    out : Path
        The output folder.
    config : PaperConfig
        The inputs.
    stages : tuple of StageResult
        Per stage: status, figures, numbers, wall time.
    summary : dict
        The content of ``summary.json``.
    seconds : float
        Wall time of the whole run (s).
    """

    out: Path
    config: PaperConfig
    stages: tuple[StageResult, ...]
    summary: dict
    seconds: float

    @property
    def missing(self) -> list[str]:
        """Titles and reasons of the stages that are not ``ok``."""
        return [f"{s.title}: {s.message}" for s in self.stages if s.status != "ok"]


def run_paper(
    out: str | Path = "paper-output",
    *,
    quick: bool = False,
    force: bool = False,
    beam: Blade = TABLE2,
    config: PaperConfig | None = None,
    progress: Progress | None = None,
) -> PaperRun:
    """Reproduce the paper's study into ``out``: figures, data, summary.json, report.html.

    Parameters
    ----------
    out : str or Path
        Output folder; must be absent or empty unless ``force``.
    quick : bool
        Coarse grids and short simulations (seconds instead of a minute).
    force : bool
        Replace an existing non-empty folder.
    beam : Blade
        Beam and hub (default: the paper's Table 2).
    config : PaperConfig, optional
        Full control over the grids; overrides ``quick`` and ``beam``.
    progress : callable, optional
        ``progress(stage, done, total, message)``.

    Returns
    -------
    PaperRun
        The stages' results, the summary and the wall time; a failed stage is a status
        (see :attr:`PaperRun.missing`), not an exception.

    Raises
    ------
    InputError
        If ``out`` is a file, or a non-empty folder and ``force`` is false.
    """
    from ... import __version__

    t0 = time.perf_counter()
    out = Path(out)
    check_output_folder(out, force=force)
    cfg = config if config is not None else PaperConfig.preset(quick=quick, beam=beam)
    with io.staged_folder(out) as staging:
        stages = run_study(staging, cfg, progress=progress)
        if progress is not None:
            progress("report", 0, 1, "summary.json, report.html")
        seconds = time.perf_counter() - t0
        summary = build_summary(cfg, __version__, stages, seconds=seconds)
        write_text(staging / "report.html", render_report(staging, stages, summary))
        summary["files"] = manifest(staging)
        write_json(staging / "summary.json", summary)
    if progress is not None:
        progress("report", 1, 1, "done")
    return PaperRun(out, cfg, tuple(stages), summary, time.perf_counter() - t0)
