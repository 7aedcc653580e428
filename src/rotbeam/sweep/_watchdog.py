"""Worker processes exit once the sweep that started them is gone, even after SIGKILL.

A killed parent runs no clean-up, so its pool or cluster cannot stop the workers,
which would idle forever holding the parent's pipes (a caller waiting for those
pipes to close would hang). Every worker therefore watches its parent itself:

* on Linux, ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` asks the kernel to kill the worker
  the moment its parent dies (set only when the spawning thread is the parent's
  main thread: the signal fires when that *thread* exits);
* everywhere, a daemon thread polls ``os.getppid()`` every
  :data:`POLL_INTERVAL` seconds and exits the process when the parent's pid is no
  longer its parent (the worker was re-parented to init or a subreaper).

:func:`start` is the process pool's initializer hook. Dask's LocalCluster needs
none: its nannies give each worker a "parent alive" pipe and the worker exits when
it closes.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import signal
import sys
import threading

__all__ = ["POLL_INTERVAL", "start"]

log = logging.getLogger(__name__)

POLL_INTERVAL = 0.25
"""Seconds between two checks of the parent pid (a worker outlives its parent by less)."""

_PR_SET_PDEATHSIG = 1
_started = False


def _parent_death_signal() -> None:
    if not sys.platform.startswith("linux"):
        return
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)


def _watch(parent: int) -> None:
    while True:
        if os.getppid() != parent:
            # The parent is gone: nothing will collect this worker's results.
            os._exit(1)
        threading.Event().wait(POLL_INTERVAL)


def start(parent: int, *, kernel_signal: bool = True) -> None:
    """Make this process exit when process ``parent`` dies (idempotent).

    Parameters
    ----------
    parent : int
        Pid of the process that started this one (passed explicitly: if the parent
        died before this runs, ``os.getppid()`` would already name init).
    kernel_signal : bool
        Also set Linux's parent-death signal (only valid when the spawning thread
        is the parent's main thread, as for the process pool).
    """
    global _started
    if _started:
        return
    _started = True
    if kernel_signal:
        _parent_death_signal()
    if os.getppid() != parent:  # already orphaned
        os._exit(1)
    threading.Thread(
        target=_watch, args=(parent,), name="rotbeam-parent-watch", daemon=True
    ).start()
