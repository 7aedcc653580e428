"""Running a sweep: plan, skip what is committed, compute the rest, assemble.

:func:`run_sweep` is the resumable, file-backed entry point (the CLI's);
:func:`compute_sweep` computes in memory and returns the Dataset (no files).
:func:`graceful_stop` turns SIGINT/SIGTERM into a stop request: no new chunk is
started, the chunks in flight finish and are committed, and the outcome says
``interrupted``; a second signal aborts at once (committed chunks are safe anyway).
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import socket
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from .backends import DaskBackend, ProcessBackend, SerialBackend
from .chunks import ChunkTask, compute_chunk, plan
from .spec import SweepSpec
from .store import PartStore, assemble

if TYPE_CHECKING:
    import xarray as xr

Backend = SerialBackend | ProcessBackend | DaskBackend

__all__ = [
    "StopRequest",
    "SweepOutcome",
    "compute_sweep",
    "graceful_stop",
    "run_sweep",
    "timed_chunk",
]

log = logging.getLogger(__name__)

Progress = Callable[[int], None]
"""Called with the number of points just committed."""


@dataclass(frozen=True)
class SweepOutcome:
    """How a :func:`run_sweep` call ended.

    Parameters
    ----------
    path : Path
        The output file (written only when ``complete``).
    spec_hash : str
        Hash of the canonical specification (the identity that resume checks).
    total_chunks, total_points : int
        Of the whole sweep.
    skipped_chunks : int
        Already committed by earlier runs (not recomputed).
    computed : tuple of str
        Chunk ids computed and committed by this call.
    complete : bool
        The output file holds the whole sweep.
    interrupted : str or None
        Name of the signal that stopped this call early (then ``complete`` is False).
    elapsed : float
        Wall time of this call (s).
    backend : str
        Name of the backend that ran it.
    """

    path: Path
    spec_hash: str
    total_chunks: int
    total_points: int
    skipped_chunks: int
    computed: tuple[str, ...]
    complete: bool
    interrupted: str | None
    elapsed: float
    backend: str

    @property
    def committed_chunks(self) -> int:
        return self.skipped_chunks + len(self.computed)


class StopRequest:
    """A stop flag (``event``) and the name of the signal that set it."""

    def __init__(self) -> None:
        self.event = threading.Event()
        self.signal: str | None = None

    def set(self, name: str = "request") -> None:
        """Ask the run to stop; the first caller's name is kept.

        Parameters
        ----------
        name : str
            What asked: a signal name such as ``"SIGTERM"``, or ``"request"``.
        """
        self.signal = self.signal or name
        self.event.set()


@contextlib.contextmanager
def graceful_stop() -> Iterator[StopRequest]:
    """Handle SIGINT and SIGTERM (main thread only) as a :class:`StopRequest`."""
    stop = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def handler(signum, frame):
        if stop.event.is_set():  # second signal: give up now
            raise KeyboardInterrupt
        stop.set(signal.Signals(signum).name)
        log.warning("%s received: finishing the chunks in flight (again to abort)", stop.signal)

    for s in old:
        signal.signal(s, handler)
    try:
        yield stop
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def timed_chunk(task: ChunkTask) -> tuple[dict, float]:
    """:func:`compute_chunk` and its wall time (s): what the backends run."""
    t0 = time.perf_counter()
    out = compute_chunk(task)
    return out, time.perf_counter() - t0


def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    backend: Backend | None = None,
    resume: bool = False,
    force: bool = False,
    keep_parts: bool = False,
    progress: Progress | None = None,
    stop: StopRequest | None = None,
    on_plan: Callable[[int, int], None] | None = None,
) -> SweepOutcome:
    """Run ``spec``, committing chunk by chunk, and write the results to ``out``.

    Parameters
    ----------
    spec : SweepSpec
        The sweep (:func:`~rotbeam.sweep.load_spec`).
    out : str or Path
        ``.nc`` (NetCDF-4) or ``.zarr``; the parts live in ``<out>.parts/``.
    backend : SerialBackend or ProcessBackend or DaskBackend, optional
        A backend of :mod:`~rotbeam.sweep.backends` (default: local processes on all
        cores); entered here if it is not running yet.
    resume : bool
        Continue from committed parts (or accept a complete output) of the same
        specification; with no earlier run it simply starts.
    force : bool
        Discard earlier parts and overwrite ``out``.
    keep_parts : bool
        Keep the parts folder after assembling (it holds per-chunk run records).
    progress : callable, optional
        ``progress(points)`` after each committed chunk.
    stop : StopRequest, optional
        Checked between chunks (see :func:`graceful_stop`).
    on_plan : callable, optional
        ``on_plan(points_to_compute, points_already_committed)`` before computing.

    Returns
    -------
    SweepOutcome
        How the call ended: complete or interrupted, chunks computed and skipped.

    Raises
    ------
    InputError
        When the output or parts belong to another sweep, or exist without
        ``resume``/``force`` (message says which flag to use).
    """
    t0 = time.perf_counter()
    out = Path(out)
    chunks = plan(spec)
    store = PartStore(out, spec)
    done = store.prepare(chunks, resume=resume, force=force)
    todo = [c for c in chunks if c.id not in done]
    total_points = sum(c.size for c in chunks)
    if on_plan is not None:
        on_plan(sum(c.size for c in todo), total_points - sum(c.size for c in todo))
    if backend is None:  # workers are not worth starting for one chunk
        backend = SerialBackend() if len(todo) <= 1 else ProcessBackend()
    stop = stop or StopRequest()
    run_id = uuid.uuid4().hex[:12]
    computed: list[str] = []
    if out.exists() and not force and not todo:  # complete already (resume)
        if not keep_parts:
            store.discard()
        return SweepOutcome(
            out,
            spec.hash,
            len(chunks),
            total_points,
            len(chunks),
            (),
            True,
            None,
            time.perf_counter() - t0,
            backend.name,
        )
    log.info(
        "sweep %s: %d chunks (%d committed), backend %s",
        spec.hash,
        len(chunks),
        len(done),
        backend.name,
    )
    tasks = (ChunkTask(spec, c) for c in todo)
    with backend:
        try:
            for task, (arrays, seconds) in backend.imap_unordered(
                timed_chunk, tasks, stop=stop.event
            ):
                store.commit(
                    task.chunk,
                    arrays,
                    {
                        "run_id": run_id,
                        "pid": os.getpid(),
                        "host": socket.gethostname(),
                        "backend": backend.name,
                        "seconds": seconds,
                        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                    },
                )
                computed.append(task.chunk.id)
                if progress is not None:
                    progress(task.chunk.size)
        except Exception:
            if not stop.event.is_set():
                raise
            # e.g. Ctrl-C also reached Dask's worker processes: what is committed stays
            log.warning(
                "backend failed after %s; %d chunk(s) committed",
                stop.signal,
                len(computed),
                exc_info=True,
            )
    complete = len(computed) == len(todo)
    if complete:
        store.finish(chunks, keep_parts=keep_parts)
    elif stop.signal is None:  # pragma: no cover - backends drain fully
        raise RuntimeError("sweep: backend stopped early without a stop request")
    return SweepOutcome(
        out,
        spec.hash,
        len(chunks),
        total_points,
        len(done),
        tuple(computed),
        complete,
        None if complete else stop.signal,
        time.perf_counter() - t0,
        backend.name,
    )


def compute_sweep(
    spec: SweepSpec, *, backend: Backend | None = None, progress: Progress | None = None
) -> xr.Dataset:
    """Compute ``spec`` in memory.

    Same chunks and kernels as :func:`run_sweep` (so the same numbers), no files and
    no resume.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    backend : SerialBackend or ProcessBackend or DaskBackend, optional
        Where the chunks run; default serial, in this process.
    progress : callable, optional
        ``progress(points)`` after each chunk.

    Returns
    -------
    xarray.Dataset
        The results, as :func:`~rotbeam.sweep.open_results` reads them from a file.
    """
    backend = backend if backend is not None else SerialBackend()
    parts = {}
    tasks = (ChunkTask(spec, c) for c in plan(spec))
    with backend:
        for task, (arrays, _) in backend.imap_unordered(timed_chunk, tasks):
            parts[task.chunk] = arrays
            if progress is not None:
                progress(task.chunk.size)
    return assemble(spec, parts)
