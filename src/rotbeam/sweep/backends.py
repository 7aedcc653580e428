"""Execution backends: serial, local processes and Dask distributed.

Contract (the only extension point): a backend is a context manager with
``imap_unordered(fn, tasks, *, stop=None)`` that yields ``(task, fn(task))`` pairs in
completion order. It keeps at most ``max_in_flight`` tasks submitted (memory stays
bounded and an interrupt loses little), stops submitting once ``stop`` (a
``threading.Event``) is set and then drains -- yields -- the tasks already in flight.
``fn`` and the tasks must be picklable (module-level function, frozen dataclasses).

Tasks are whole chunks (:mod:`~rotbeam.sweep.chunks`), sized for throughput, never one
point; the plan is the same for every backend, so their results are identical.
Dask is imported only by :class:`DaskBackend`.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from .. import _validate as v
from ..errors import InputError
from . import _watchdog

__all__ = ["DaskBackend", "ProcessBackend", "SerialBackend", "cpu_count", "make_backend"]

log = logging.getLogger(__name__)

MAX_LOCAL_WORKERS = 256
"""Most worker processes a local pool or LocalCluster may start: each holds its own
copy of NumPy, SciPy and the compiled kernels (~100 MB), and beyond the core count
more workers only add memory; the cap stops a typo (``--workers 100000``) from
exhausting the machine."""

IN_FLIGHT_PER_WORKER = 2
"""Tasks kept submitted per worker: one running, one queued."""


def cpu_count() -> int:
    """Cores this process may use (affinity-aware)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class SerialBackend:
    """Everything in this process, in plan order (the reference for the others)."""

    name = "serial"
    workers = 1

    def __enter__(self) -> SerialBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def imap_unordered(
        self, fn: Callable, tasks: Iterable, *, stop: threading.Event | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run ``fn`` on every task; yield ``(task, result)`` as they complete.

        Parameters
        ----------
        fn : callable
            ``fn(task) -> result``; picklable for the process and Dask backends.
        tasks : iterable
            The tasks (chunks of the plan).
        stop : threading.Event, optional
            Once set, no further task is submitted; those in flight are still yielded.

        Returns
        -------
        iterator of tuple
            ``(task, fn(task))`` pairs, in plan order.
        """
        for task in tasks:
            if stop is not None and stop.is_set():
                return
            yield task, fn(task)


def _worker_init(parent: int, kernel_signal: bool) -> None:
    # The parent handles interrupts and drains; a forked worker must neither die on the
    # terminal's Ctrl-C nor inherit the parent's graceful SIGTERM handler.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _watchdog.start(parent, kernel_signal=kernel_signal)  # exit if the parent is killed


class ProcessBackend:
    """A :class:`concurrent.futures.ProcessPoolExecutor` on this machine.

    Parameters
    ----------
    workers : int, optional
        Worker processes; default all usable cores.
    """

    name = "processes"

    def __init__(self, workers: int | None = None) -> None:
        self.workers = (
            cpu_count()
            if workers is None
            else v.integer("workers", workers, maximum=MAX_LOCAL_WORKERS)
        )
        self._pool: ProcessPoolExecutor | None = None
        self._depth = 0

    def __enter__(self) -> ProcessBackend:
        # Re-entrant: an outer ``with`` keeps the warm workers across several sweeps.
        if self._pool is None:
            # Linux's parent-death signal fires when the spawning *thread* exits: only
            # safe when workers are spawned from the main thread (submit() spawns them).
            main = threading.current_thread() is threading.main_thread()
            self._pool = ProcessPoolExecutor(
                self.workers, initializer=_worker_init, initargs=(os.getpid(), main)
            )
        self._depth += 1
        return self

    def __exit__(self, *exc: object) -> None:
        self._depth -= 1
        if self._depth == 0 and self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def imap_unordered(
        self, fn: Callable, tasks: Iterable, *, stop: threading.Event | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run ``fn`` on every task; yield ``(task, result)`` as they complete.

        Parameters
        ----------
        fn : callable
            ``fn(task) -> result``; picklable for the process and Dask backends.
        tasks : iterable
            The tasks (chunks of the plan).
        stop : threading.Event, optional
            Once set, no further task is submitted; those in flight are still yielded.

        Returns
        -------
        iterator of tuple
            ``(task, fn(task))`` pairs, in completion order.
        """
        if self._pool is None:
            raise RuntimeError("ProcessBackend: use it as a context manager")
        pool = self._pool
        it = iter(tasks)
        pending: dict = {}
        limit = IN_FLIGHT_PER_WORKER * self.workers

        def fill() -> None:
            while len(pending) < limit and not (stop is not None and stop.is_set()):
                task = next(it, None)
                if task is None:
                    return
                pending[pool.submit(fn, task)] = task

        fill()
        while pending:
            done, _ = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            for fut in done:
                yield pending.pop(fut), fut.result()
            fill()


class DaskBackend:
    """Dask distributed: an existing scheduler, a client, or a new LocalCluster.

    Exactly one of ``scheduler``, ``local_workers`` and ``client`` is given.

    Parameters
    ----------
    scheduler : str, optional
        Scheduler address, e.g. ``"tcp://host:8786"``.
    local_workers : int, optional
        Start a ``LocalCluster`` with this many single-threaded worker processes
        (closed on exit).
    client : distributed.Client, optional
        Use this client (not closed on exit).
    processes : bool
        For ``local_workers``: worker processes (True) or threads in this process.
    """

    name = "dask"

    def __init__(
        self,
        *,
        scheduler: str | None = None,
        local_workers: int | None = None,
        client: Any = None,
        processes: bool = True,
    ) -> None:
        given = sum(x is not None for x in (scheduler, local_workers, client))
        if given != 1:
            raise InputError("dask: give exactly one of scheduler, local_workers, client")
        self.scheduler = scheduler
        self.local_workers = (
            None
            if local_workers is None
            else v.integer("dask-local", local_workers, maximum=MAX_LOCAL_WORKERS)
        )
        self.processes = processes
        self._client = client
        self._owned: list = []
        self._depth = 0

    @property
    def workers(self) -> int:
        if self._client is None:
            return self.local_workers or 1
        return max(
            1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values())
        )

    def __enter__(self) -> DaskBackend:
        self._depth += 1  # re-entrant, like ProcessBackend
        if self._client is not None:
            return self
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError(
                "dask: the Dask backend needs dask[distributed] (pip install 'rotbeam[dask]')"
            ) from None
        if self.local_workers is not None:
            import dask

            # The sampling profiler takes the GIL every 10 ms: measurable on Python-heavy
            # kernels (spin-up), useless for a cluster we start and stop ourselves.
            with dask.config.set({"distributed.worker.profile.enabled": False}):
                # No watchdog needed here: distributed's nannies start each worker with
                # a "parent alive" pipe and the worker exits at once when it closes, so
                # the workers also go when this process is SIGKILLed (tested).
                cluster = LocalCluster(
                    n_workers=self.local_workers,
                    threads_per_worker=1,
                    processes=self.processes,
                    dashboard_address=None,
                )
            self._owned.append(cluster)
            self._client = Client(cluster)
        else:
            try:
                self._client = Client(self.scheduler, timeout="20s")
            except (OSError, TimeoutError) as exc:
                raise InputError(f"scheduler: cannot connect to {self.scheduler} ({exc})") from None
        self._owned.insert(0, self._client)
        return self

    def __exit__(self, *exc: object) -> None:
        self._depth -= 1
        if self._depth > 0:
            return
        for obj in self._owned:
            obj.close()
        if self._owned:
            self._client = None
        self._owned = []

    def imap_unordered(
        self, fn: Callable, tasks: Iterable, *, stop: threading.Event | None = None
    ) -> Iterator[tuple[Any, Any]]:
        """Run ``fn`` on every task; yield ``(task, result)`` as they complete.

        Parameters
        ----------
        fn : callable
            ``fn(task) -> result``; picklable for the process and Dask backends.
        tasks : iterable
            The tasks (chunks of the plan).
        stop : threading.Event, optional
            Once set, no further task is submitted; those in flight are still yielded.

        Returns
        -------
        iterator of tuple
            ``(task, fn(task))`` pairs, in completion order.
        """
        from distributed import as_completed

        client = self._client
        if client is None:
            raise RuntimeError("DaskBackend: use it as a context manager")
        it = iter(tasks)
        limit = IN_FLIGHT_PER_WORKER * self.workers
        owner: dict[str, Any] = {}

        def submit() -> Any:
            if stop is not None and stop.is_set():
                return None
            task = next(it, None)
            if task is None:
                return None
            fut = client.submit(fn, task, pure=False)
            owner[fut.key] = task
            return fut

        first = [f for f in (submit() for _ in range(limit)) if f is not None]
        if not first:
            return
        queue = as_completed(first)
        for fut in queue:
            result = fut.result()
            task = owner.pop(fut.key)
            fut.release()
            yield task, result
            nxt = submit()
            if nxt is not None:
                queue.add(nxt)


def make_backend(
    *, workers: int | None = None, scheduler: str | None = None, dask_local: int | None = None
) -> SerialBackend | ProcessBackend | DaskBackend:
    """The backend the CLI options ask for.

    Parameters
    ----------
    workers : int, optional
        Local worker processes; 1 is serial, in this process; default all cores.
    scheduler : str, optional
        Dask scheduler address (a Dask client).
    dask_local : int, optional
        Workers of a new Dask ``LocalCluster``.

    Returns
    -------
    SerialBackend or ProcessBackend or DaskBackend
        ``scheduler`` -> Dask client; ``dask_local`` -> Dask LocalCluster;
        ``workers == 1`` -> serial; otherwise local processes.
    """
    if scheduler is not None and dask_local is not None:
        raise InputError("scheduler: give --scheduler or --dask-local, not both")
    if scheduler is not None:
        return DaskBackend(scheduler=scheduler)
    if dask_local is not None:
        return DaskBackend(local_workers=dask_local)
    if workers is not None and v.integer("workers", workers, maximum=MAX_LOCAL_WORKERS) == 1:
        return SerialBackend()
    return ProcessBackend(workers)
