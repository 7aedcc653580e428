"""The building blocks of a stage of ``rotbeam paper``: its context, figures and result.

A stage is a function ``stage(ctx: Context) -> StageResult``. It writes its files under
``ctx.out`` (always through :mod:`rotbeam.io`, so every file appears atomically),
reports progress through ``ctx.progress`` and leaves numbers for later stages and for
``summary.json`` in its result. The stage modules (``stages_free``, ``stages_sim``)
import this module; :mod:`rotbeam.studies.paper.study` imports them: dependencies run one way.
"""

from __future__ import annotations

import logging
import multiprocessing
import pickle
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...io import save_figure, write_csv
from .config import PaperConfig
from .tables import Table

__all__ = ["Context", "Figure", "FigureWriter", "Progress", "StageResult"]

log = logging.getLogger(__name__)

COMPUTED = "computed in this run"
"""``StageResult.source`` of a stage whose numbers were all computed by this run."""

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
        ``"ok"``, ``"missing"`` (analysis not available in this installation or not
        applicable to this beam; ``message`` says what and how to get it) or
        ``"failed"``.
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
    source : str
        Where the numbers come from: computed in this run (:data:`COMPUTED`), or a
        shipped table with its provenance.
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
    source: str = COMPUTED


def _quiet_worker() -> None:
    """Start-up of a figure worker: Ctrl-C is the parent's to handle.

    A terminal's Ctrl-C goes to the whole process group; a worker that took it would die
    with a traceback of its own before the parent's one-line "aborted". The parent
    shuts the pool down on an interrupt instead (:meth:`FigureWriter.close`)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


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
            self.pool = ProcessPoolExecutor(
                workers, mp_context=multiprocessing.get_context("fork"), initializer=_quiet_worker
            )
            self.pool.submit(int).result()  # fork now, before any compiled-kernel threads

    def save(self, stage: str, fig: Any, stem: Path) -> None:
        if self.pool is None:
            save_figure(fig, stem, dpi=self.dpi)
            return
        data = pickle.dumps(fig)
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
        """Stop the workers (pending figures are dropped)."""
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

    def write_table(self, table: Table) -> str:
        """Write a table as ``data/<table.name>.csv``.

        Parameters
        ----------
        table : Table
            The table (header and rows).

        Returns
        -------
        str
            The file relative to the output folder.
        """
        path = self.path("data", f"{table.name}.csv")
        write_csv(path, table.header, table.rows)
        return self.rel(path)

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
