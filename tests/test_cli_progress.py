"""What long runs show: progress with counts and time left on a terminal, one clean line
per stage elsewhere, a note when the numerical kernels first compile, and Ctrl-C that
ends in one line ("rotbeam: aborted"), not in worker tracebacks."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rotbeam.cli._common import ProgressReporter, compile_note, format_seconds

NREL5MW = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)


class _Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _run(reporter: ProgressReporter, clock: _Clock) -> None:
    reporter("cascades", 0, 1, "Spin-up simulations")
    for done in range(0, 5):
        clock.t += 2.0
        reporter("cascades", done, 4, "mode 1 spin-ups")
    reporter("cascades", 1, 1, "ok")
    reporter("report", 0, 1, "report.html")
    clock.t += 0.5
    reporter("report", 1, 1, "done")


def test_not_a_terminal_one_line_per_stage():
    out, clock = io.StringIO(), _Clock()
    _run(ProgressReporter(out, tty=False, clock=clock), clock)
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert lines == [
        "[  10.0 s] cascades     Spin-up simulations: ok (10 s)",
        "[  10.5 s] report       report.html: done (0.5 s)",
    ]


def test_terminal_counts_and_time_left_on_one_line():
    out, clock = io.StringIO(), _Clock()
    _run(ProgressReporter(out, tty=True, clock=clock), clock)
    text = out.getvalue()
    # 1 of 4 runs done after 2 s (the step started at 0 of 4): 3 more at that rate
    assert "mode 1 spin-ups 1/4, about 6.0 s left" in text
    assert "mode 1 spin-ups 3/4, about 2.0 s left" in text
    finished = [line.split("\r")[-1].rstrip() for line in text.split("\n") if line]
    assert finished == [
        "[  10.0 s] cascades     Spin-up simulations: ok (10 s)",
        "[  10.5 s] report       report.html: done (0.5 s)",
    ]


def test_format_seconds():
    assert [format_seconds(x) for x in (0.44, 42.4, 185.0)] == ["0.4 s", "42 s", "3 min 05 s"]


def test_first_compilation_is_announced_once():
    numba = pytest.importorskip("numba")
    from numba.core import event

    out = io.StringIO()
    listener = compile_note(out)
    try:

        @numba.njit(cache=False)
        def twice(x):
            return 2 * x

        @numba.njit(cache=False)
        def thrice(x):
            return 3 * x

        assert twice(2) == 4 and thrice(2) == 6 and twice(3) == 6
    finally:
        event.unregister("numba:compile", listener)
    assert out.getvalue().count("compiling the numerical kernels on first use") == 1


def test_a_blade_report_in_a_log_has_one_line_per_stage(tmp_path):
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "rotbeam", "blade", str(NREL5MW), "--out", str(tmp_path / "r"),
         "--quick", "--reference", "none"],
        capture_output=True, text=True, timeout=300, env=env,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr
    stages = [line.split()[3] for line in proc.stderr.splitlines() if line.startswith("[")]
    assert stages == ["campbell", "backbones", "adjudication", "report"]


def _interrupt(args: list[str], after: str) -> subprocess.CompletedProcess:
    """Run ``rotbeam ARGS`` in its own process group and send it Ctrl-C (SIGINT to the
    whole group, as a terminal does) once ``after`` appears on its stderr."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "rotbeam", *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    err = []
    deadline = time.monotonic() + 240
    assert proc.stderr is not None
    for line in proc.stderr:  # the first stage's line: the run is past start-up
        err.append(line)
        if after in line or time.monotonic() > deadline:
            break
    os.killpg(proc.pid, signal.SIGINT)
    out, rest = proc.communicate(timeout=240)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, "".join(err) + rest)


def test_ctrl_c_in_paper_is_one_line_without_worker_tracebacks(tmp_path):
    """The figure workers (forked processes) get the terminal's SIGINT too: they ignore
    it, the parent shuts them down; spin-up threads drop the runs not started."""
    out = tmp_path / "paper"
    proc = _interrupt(["paper", "--quick", "--out", str(out)], after="tables")
    assert proc.returncode == 130, proc.stderr
    assert "Traceback" not in proc.stderr and "KeyboardInterrupt" not in proc.stderr
    assert proc.stderr.rstrip().endswith("rotbeam: aborted")
    assert not out.exists()  # nothing installed, and no staging folder left beside it
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".paper.partial-")]


def test_the_note_never_disturbs_a_compilation(monkeypatch):
    """``main()`` registers the note once per process with the stderr of the moment; a
    later compilation with that stream closed (a finished test's capture) still works."""
    numba = pytest.importorskip("numba")
    import rotbeam.cli._common as common

    closed = io.StringIO()
    closed.close()
    monkeypatch.setattr(sys, "stderr", closed)
    monkeypatch.setattr(common, "_COMPILE_NOTE", [])
    listener = compile_note()
    assert compile_note() is listener  # one listener per process
    try:

        @numba.njit(cache=False)
        def square(x):
            return x * x

        assert square(3) == 9
    finally:
        from numba.core import event

        event.unregister("numba:compile", listener)
