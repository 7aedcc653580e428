"""The paper reproduction as a sequence of stages, each producing data and figures.

The stages (:mod:`~rotbeam.studies.paper.stages_free`, :mod:`~rotbeam.studies.paper.stages_sim`) are
built from :mod:`rotbeam.studies.paper.stage`. A stage whose analysis module is not installed
returns ``status="missing"`` with a message; a stage that raises is recorded as
``status="failed"`` with the reason and the study goes on: failure is data, never a
half report (``rotbeam paper`` then exits with status 1).

:func:`run_study` runs them in order and times each; :mod:`rotbeam.studies.paper.output`
wraps it with the output-folder handling (``--force``, staging, summary, report).
"""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from . import stages_errata, stages_free, stages_sim
from .config import PaperConfig
from .stage import Context, Figure, FigureWriter, Progress, StageResult

__all__ = ["Context", "Figure", "Stage", "StageResult", "run_study", "stage_names"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Stage:
    """A named step of the study and the paper figures it reproduces."""

    name: str
    title: str
    run: Callable[[Context], StageResult]


def _stages() -> tuple[Stage, ...]:
    return (
        Stage("tables", "Tables 1-2, coefficients, linear frequencies", stages_free.tables),
        Stage("cascades", "Spin-up simulations and cascades (Figs. 3-6)", stages_sim.cascades),
        Stage("speed", "Nonlinear frequency versus speed (Figs. 7-9)", stages_free.speed_curves),
        Stage("backbones", "Backbones, exact and approximate (Figs. 10-12)", stages_free.backbones),
        Stage(
            "response", "Forced response and stability (Figs. 13-15)", stages_free.forced_response
        ),
        Stage("reference", "Geometrically exact reference (adjudication)", stages_sim.reference),
        Stage("errata", "Errata and model limits", stages_errata.errata),
    )


def stage_names() -> tuple[str, ...]:
    """Names of the stages, in run order.

    Returns
    -------
    tuple of str
        Stage ids, as ``rotbeam paper`` runs them.
    """
    return tuple(s.name for s in _stages())


def run_study(
    out: Path,
    config: PaperConfig,
    *,
    progress: Progress | None = None,
    only: Sequence[str] | None = None,
) -> list[StageResult]:
    """Run every stage (or those named in ``only``) into ``out``; never raises for a stage.

    Parameters
    ----------
    out : Path
        Folder to write into (``figures/``, ``data/``); created if needed.
    config : PaperConfig
        Grids and options.
    progress : callable, optional
        ``progress(stage, done, total, message)``.
    only : sequence of str, optional
        Stage names to run (default all: tables, cascades, speed, backbones,
        response, reference, errata).

    Returns
    -------
    list of StageResult
        In stage order, each with its wall time in ``seconds``.
    """
    writer = FigureWriter(config.workers, config.dpi)
    errors: dict[str, list[str]] = {}
    ctx = Context(Path(out), config, progress or (lambda *a: None), writer=writer)
    results = []
    try:
        for stage in _stages():
            if only is not None and stage.name not in only:
                continue
            ctx.stage = stage.name
            ctx.step(stage.name, 0, 1, stage.title)
            t0 = time.perf_counter()
            try:
                res = stage.run(ctx)
            except Exception as exc:  # noqa: BLE001 - a broken analysis must not lose the report
                log.error("stage %s failed: %s", stage.name, exc)
                log.debug("%s", traceback.format_exc())
                res = StageResult(stage.name, stage.title, "failed", f"{type(exc).__name__}: {exc}")
            res = replace(res, seconds=time.perf_counter() - t0)
            ctx.results[stage.name] = res
            results.append(res)
            ctx.step(stage.name, 1, 1, f"{res.status} ({res.seconds:.1f} s)")
        ctx.step("figures", 0, 1, "waiting for the figure workers")
        errors = writer.finish()
        ctx.step("figures", 1, 1, "ok" if not errors else f"{len(errors)} stage(s) failed")
    finally:
        writer.close()
    for i, res in enumerate(results):
        if res.name in errors:
            results[i] = replace(
                res,
                status="failed",
                figures=(),
                message=("figure rendering failed: " + "; ".join(errors[res.name])),
            )
    return results
