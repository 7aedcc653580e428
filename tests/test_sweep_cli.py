"""``rotbeam sweep`` / ``rotbeam plot``, including killing a real sweep process and resuming."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam.cli import cli
from rotbeam.sweep import SerialBackend, load_spec, parts_dir, plan, run_sweep

SPEC = """
[axes]
model = ["PM", "KM"]
speed_ratio = { start = 0.0, stop = 2.0, num = 250 }
amplitude = { start = 0.0, stop = 0.3, num = 800 }
[quantities.nonlinear_frequency]
chunk_size = 2000
"""
SMALL = """
[axes]
model = ["PM", "KM", "KPM"]
speed_ratio = { start = 0.0, stop = 2.0, num = 11 }
amplitude = [0.0, 0.1, 0.2]
[quantities.nonlinear_frequency]
chunk_size = 20
[quantities.linear_frequency]
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("small")
    (folder / "small.toml").write_text(SMALL)
    out = folder / "small.nc"
    run_sweep(load_spec(folder / "small.toml"), out, backend=SerialBackend())
    return out


@pytest.fixture(scope="module")
def big(tmp_path_factory):
    """The spec and an uninterrupted run's output (in-process, serial)."""
    folder = tmp_path_factory.mktemp("sweep")
    spec_file = folder / "spec.toml"
    spec_file.write_text(SPEC)
    reference = folder / "reference.nc"
    run_sweep(load_spec(spec_file), reference, backend=SerialBackend())
    return spec_file, reference


def _start(spec_file: Path, out: Path, *args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "rotbeam",
            "sweep",
            str(spec_file),
            "--out",
            str(out),
            "--no-progress",
            *args,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for_parts(proc: subprocess.Popen, out: Path, n: int, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if parts_dir(out).exists() and len(list(parts_dir(out).glob("*.npz"))) >= n:
            return
        if proc.poll() is not None:
            pytest.fail(f"sweep ended before {n} chunks were committed: {proc.stderr.read()}")
        time.sleep(0.005)
    proc.kill()
    pytest.fail("no chunk committed in time")


def _run_ids(out: Path) -> dict[str, str]:
    ids = {}
    for p in parts_dir(out).glob("*.npz"):
        with np.load(p) as z:
            ids[p.stem] = json.loads(str(z["__meta__"]))["run_id"]
    return ids


def test_sigkill_then_resume_gives_the_uninterrupted_file(big, tmp_path):
    spec_file, reference = big
    total = len(plan(load_spec(spec_file)))
    out = tmp_path / "results.nc"
    proc = _start(spec_file, out, "--workers", "1")
    _wait_for_parts(proc, out, 3)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert proc.returncode == -signal.SIGKILL
    before = _run_ids(out)
    assert 3 <= len(before) < total and not out.exists()
    # the same command without --resume refuses, naming the flag
    refused = _start(spec_file, out, "--workers", "1")
    _, err = refused.communicate()
    assert refused.returncode == 2 and "--resume" in err and "--force" in err
    resumed = _start(spec_file, out, "--workers", "1", "--resume", "--keep-parts")
    stdout, err = resumed.communicate()
    assert resumed.returncode == 0, err
    assert f"{len(before)} resumed" in stdout
    after = _run_ids(out)
    assert set(after) == {c.id for c in plan(load_spec(spec_file))}
    assert all(after[k] == v for k, v in before.items())  # no chunk computed twice
    assert len(set(after.values())) == 2
    assert out.read_bytes() == reference.read_bytes()


def test_sigterm_is_graceful_and_resumable(big, tmp_path):
    spec_file, reference = big
    out = tmp_path / "results.nc"
    proc = _start(spec_file, out, "--workers", "2")
    _wait_for_parts(proc, out, 3)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "interrupted by SIGTERM" in err and "--resume" in err
    assert not list(parts_dir(out).glob(".*.part"))  # nothing half-written
    outcome = run_sweep(load_spec(spec_file), out, backend=SerialBackend(), resume=True)
    assert outcome.complete and outcome.skipped_chunks >= 3
    assert out.read_bytes() == reference.read_bytes()


def test_cli_sweep_and_plot(tmp_path):
    spec_file = tmp_path / "small.toml"
    spec_file.write_text(SMALL)
    out = tmp_path / "small.nc"
    runner = CliRunner()
    r = runner.invoke(cli, ["sweep", str(spec_file), "--out", str(out), "--workers", "1"])
    assert r.exit_code == 0, r.output
    assert "wrote" in r.output and out.exists()
    r = runner.invoke(
        cli,
        [
            "plot",
            str(out),
            "--x",
            "speed_ratio",
            "--y",
            "frequency_ratio",
            "--hue",
            "model",
            "--sel",
            "amplitude=0.1",
        ],
    )
    assert r.exit_code == 0, r.output
    assert (tmp_path / "small_frequency_ratio.png").stat().st_size > 1000
    r = runner.invoke(
        cli,
        [
            "plot",
            str(out),
            "--x",
            "speed_ratio",
            "--y",
            "linear_frequency_ratio",
            "--out",
            str(tmp_path / "f.svg"),
        ],
    )
    assert r.exit_code == 0 and (tmp_path / "f.svg").exists()
    assert "model: 3 values, showing the first" in r.output


@pytest.mark.parametrize(
    "args, message",
    [
        (["--x", "speed", "--y", "frequency_ratio"], "x: 'speed' is not a dimension"),
        (["--x", "speed_ratio", "--y", "nope"], "y: 'nope' is not a variable"),
        (["--x", "speed_ratio", "--y", "frequency_ratio", "--sel", "mode"], "sel: expected DIM="),
        (["--x", "speed_ratio", "--y", "frequency_ratio", "--sel", "model=XM"], "sel: model="),
    ],
)
def test_cli_plot_errors_are_one_line(small, args, message):
    r = CliRunner().invoke(cli, ["plot", str(small), *args])
    assert r.exit_code == 2 and message in r.stderr and r.stderr.count("\n") == 1


def test_cli_sweep_bad_spec_exits_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[axes]\nspeed = [1.0]\n[quantities.linear_frequency]\n")
    r = CliRunner().invoke(cli, ["sweep", str(bad), "--out", str(tmp_path / "x.nc")])
    assert r.exit_code == 2 and "axes.speed: unknown key" in r.output
    r = CliRunner().invoke(
        cli, ["sweep", str(bad), "--out", str(tmp_path / "x.nc"), "--resume", "--force"]
    )
    assert r.exit_code == 2
