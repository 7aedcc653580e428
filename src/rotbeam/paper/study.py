"""The paper reproduction as a sequence of stages, each producing data and figures.

A stage is a function ``stage(ctx) -> StageResult``. It writes its files under
``ctx.out`` (always through :mod:`rotbeam.io`, so every file appears atomically),
reports progress through ``ctx.progress`` and leaves numbers for later stages and
for ``summary.json`` in its result. A stage whose analysis module is not installed
returns ``status="missing"`` with a message; a stage that raises is recorded as
``status="failed"`` and the study goes on: failure is data, never a half report.

:func:`run_study` runs them in order and times each; :mod:`rotbeam.paper.output`
wraps it with the output-folder handling (``--force``, staging, summary, report).
"""

from __future__ import annotations

import logging
import multiprocessing
import pickle
import time
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..io import save_figure
from .config import PaperConfig
from .tables import Table

__all__ = ["Context", "Figure", "Stage", "StageResult", "run_study", "stage_names"]

log = logging.getLogger(__name__)

Progress = Callable[[str, int, int, str], None]
"""``progress(stage, done, total, message)``."""


@dataclass(frozen=True)
class Figure:
    """One figure of the report: files, the paper's number and caption, a comparison.

    Parameters
    ----------
    key : str
        Unique id (also the HTML anchor), e.g. ``"fig10"`` or ``"extra_linear"``.
    paper_figure : int or None
        The paper's figure number; ``None`` for rotbeam's additions.
    caption : str
        The paper's caption (or rotbeam's, for additions).
    stem : str
        Path of the image relative to the output folder, without ``.png``/``.svg``.
    hub : str
        Which reduction the figure shows: held hub speed or free hub.
    comparison : str
        What agrees or differs from the paper and why, generated from the numbers.
    data : tuple of str
        Relative paths of the data files behind the figure.
    """

    key: str
    paper_figure: int | None
    caption: str
    stem: str
    hub: str
    comparison: str
    data: tuple[str, ...] = ()


@dataclass(frozen=True)
class StageResult:
    """What one stage produced.

    Parameters
    ----------
    name : str
        Stage id.
    title : str
        Heading in the report.
    status : str
        ``"ok"``, ``"missing"`` (analysis not available in this installation;
        ``message`` says what and how to get it) or ``"failed"``.
    message : str
        Why it is not ``"ok"``.
    figures : tuple of Figure
        The figures it drew.
    tables : tuple of Table
        The tables it wrote.
    numbers : dict
        The numbers it computed (they go into ``summary.json``).
    notes : tuple of str
        Sentences for the report, each generated from the numbers it cites.
    seconds : float
        Wall time (s).
    """

    name: str
    title: str
    status: str
    message: str = ""
    figures: tuple[Figure, ...] = ()
    tables: tuple[Table, ...] = ()
    numbers: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    seconds: float = 0.0


def _save_pickled(data: bytes, stem: str, dpi: int) -> str:
    """Worker side of :class:`FigureWriter`: unpickle a figure and save PNG + SVG."""
    save_figure(pickle.loads(data), stem, dpi=dpi)
    return stem


class FigureWriter:
    """Save figures as PNG + SVG, in ``workers`` forked processes while the study goes on.

    Matplotlib rendering is most of the run's CPU time and holds the GIL, so the
    figures (pickled) go to worker processes; with ``workers <= 1``, or where ``fork``
    is not available, they are saved inline.
    """

    def __init__(self, workers: int, dpi: int) -> None:
        self.dpi = dpi
        self.pending: list[tuple[str, str, Future]] = []
        self.pool: ProcessPoolExecutor | None = None
        if workers > 1 and "fork" in multiprocessing.get_all_start_methods():
            self.pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"))
            self.pool.submit(int).result()  # fork now, before any compiled-kernel threads

    def save(self, stage: str, fig: Any, stem: Path) -> None:
        if self.pool is None:
            save_figure(fig, stem, dpi=self.dpi)
            return
        from ..plots import pyplot

        data = pickle.dumps(fig)
        pyplot().close(fig)
        self.pending.append(
            (stage, str(stem), self.pool.submit(_save_pickled, data, str(stem), self.dpi))
        )

    def finish(self) -> dict[str, list[str]]:
        """Wait for every figure; ``{stage: [error, ...]}`` for those that failed."""
        errors: dict[str, list[str]] = {}
        for stage, stem, fut in self.pending:
            try:
                fut.result()
            except Exception as exc:  # noqa: BLE001 - reported as the stage's failure
                errors.setdefault(stage, []).append(f"{Path(stem).name}: {exc}")
        self.pending.clear()
        self.close()
        return errors

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None


@dataclass
class Context:
    """Shared state of one run: output folder, inputs, earlier results, progress.

    Parameters
    ----------
    out : Path
        Output folder (the staging folder while the run goes on).
    config : PaperConfig
        Grids and options.
    progress : callable
        ``progress(stage, done, total, message)``.
    results : dict of str to StageResult
        Results of the stages run so far.
    shared : dict
        Data passed between stages.
    writer : FigureWriter, optional
        Saves figures in worker processes; ``None`` saves inline.
    stage : str
        The stage running.
    """

    out: Path
    config: PaperConfig
    progress: Progress
    results: dict[str, StageResult] = field(default_factory=dict)
    shared: dict[str, Any] = field(default_factory=dict)
    writer: FigureWriter | None = None
    stage: str = ""

    def path(self, kind: str, name: str) -> Path:
        """Path of an output file.

        Parameters
        ----------
        kind : {"figures", "data"}
            Sub-folder.
        name : str
            File name.

        Returns
        -------
        Path
            ``out/kind/name``.
        """
        return self.out / kind / name

    def rel(self, path: Path) -> str:
        """A path relative to the output folder, as the report links it.

        Parameters
        ----------
        path : Path
            A path inside the output folder.

        Returns
        -------
        str
            Relative, with forward slashes.
        """
        return Path(path).relative_to(self.out).as_posix()

    def save_figure(self, fig: Any, name: str) -> str:
        """Save a figure as ``figures/name.png`` and ``.svg``.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure (closed once saved).
        name : str
            File stem.

        Returns
        -------
        str
            The stem relative to the output folder.
        """
        stem = self.path("figures", name)
        if self.writer is None:
            save_figure(fig, stem, dpi=self.config.dpi)
        else:
            self.writer.save(self.stage, fig, stem)
        return self.rel(stem)

    def step(self, stage: str, done: int, total: int, message: str = "") -> None:
        """Report progress of a stage.

        Parameters
        ----------
        stage : str
            Stage id.
        done, total : int
            Steps done and in all.
        message : str
            What is running.
        """
        self.progress(stage, done, total, message)


@dataclass(frozen=True)
class Stage:
    """A named step of the study and the paper figures it reproduces."""

    name: str
    title: str
    run: Callable[[Context], StageResult]


def _stages() -> tuple[Stage, ...]:
    from . import stages_free, stages_sim

    return (
        Stage("tables", "Tables 1-2, coefficients, linear frequencies", stages_free.tables),
        Stage("cascades", "Spin-up simulations and cascades (Figs. 3-6)", stages_sim.cascades),
        Stage("speed", "Nonlinear frequency versus speed (Figs. 7-9)", stages_free.speed_curves),
        Stage("backbones", "Backbones, exact and approximate (Figs. 10-12)", stages_free.backbones),
        Stage(
            "response", "Forced response and stability (Figs. 13-15)", stages_free.forced_response
        ),
        Stage("reference", "Geometrically exact reference (adjudication)", stages_sim.reference),
        Stage("errata", "Errata and model limits", stages_free.errata),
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
