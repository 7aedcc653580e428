"""Bad input and faults: one line and exit 2, clean JSON on stdout, no orphan workers,
no stale temporaries, and the documented ranges the checks enforce."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

import rotbeam
from rotbeam import InputError, load_beam, mode_coefficients
from rotbeam.cli import cli
from rotbeam.coefficients.betas import MAX_NODES
from rotbeam.limits import BEAM_RANGES, EXCITATION_RANGE, MAX_MODE, MAX_SPEED_RATIO
from rotbeam.quadrature import nodes_for_wavenumber
from rotbeam.sweep import SerialBackend, load_spec, parts_dir, run_sweep

ROOT = Path(__file__).resolve().parents[1]
NOT_UTF8 = b"\x00\xff\xfe not toml"


def _rotbeam(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "rotbeam", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


# --- files that are not UTF-8 ----------------------------------------------------------
@pytest.mark.parametrize(
    "command", [["linear", "--beam"], ["coefficients", "--json", "--beam"], ["sweep"]]
)
def test_not_utf8_is_one_line_naming_the_file(tmp_path, command):
    bad = tmp_path / "binary.toml"
    bad.write_bytes(NOT_UTF8)
    extra = ["--out", str(tmp_path / "o.nc")] if command == ["sweep"] else []
    r = _rotbeam(*command, str(bad), *extra)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and str(bad) in r.stderr and "UTF-8" in r.stderr


def test_not_utf8_library(tmp_path):
    bad = tmp_path / "binary.toml"
    bad.write_bytes(NOT_UTF8)
    with pytest.raises(InputError, match="beam file .*binary.toml: not UTF-8"):
        load_beam(bad)
    with pytest.raises(InputError, match="sweep spec .*binary.toml: not UTF-8"):
        load_spec(bad)


# --- documented physical ranges --------------------------------------------------------
def _beam_toml(**changes: float) -> str:
    data = {
        ("beam", "length"): 0.4,
        ("beam", "flexural_rigidity"): 75.0,
        ("beam", "mass_per_length"): 1.35,
        ("hub", "radius"): 0.05,
        ("hub", "mass"): 3.18,
        ("hub", "inertia"): 0.004,
        ("beam", "axial_stiffness"): 1e7,
    }
    for key, value in changes.items():
        section, name = key.split("__")
        data[(section, name)] = value
    text = ""
    for section in ("beam", "hub"):
        text += f"[{section}]\n"
        text += "".join(f"{k} = {v!r}\n" for (s, k), v in data.items() if s == section)
    return text


TOML_KEYS = {
    "axial_stiffness": "beam__axial_stiffness",
    "length": "beam__length",
    "flexural_rigidity": "beam__flexural_rigidity",
    "mass_per_length": "beam__mass_per_length",
    "hub_radius": "hub__radius",
    "hub_mass": "hub__mass",
    "hub_inertia": "hub__inertia",
}


@pytest.mark.parametrize("field", sorted(BEAM_RANGES))
def test_beam_ranges_enforced_at_both_ends(field, tmp_path):
    bounds = BEAM_RANGES[field]
    key = TOML_KEYS[field]
    path = tmp_path / "beam.toml"
    for ok in (bounds.low, bounds.high):  # the ends are inside
        path.write_text(_beam_toml(**{key: ok}))
        assert load_beam(path).beam_parameters()[field] == ok
    below = -1.0 if bounds.low == 0 else bounds.low / 2
    for bad in (below, bounds.high * 2, 1e200):
        path.write_text(_beam_toml(**{key: bad}))
        name = key.replace("__", ".")
        with pytest.raises(InputError) as info:
            load_beam(path)
        assert str(info.value).startswith(f"{name}: must be in {bounds.text()}")


def test_length_1e200_was_an_overflow(tmp_path):
    path = tmp_path / "long.toml"
    path.write_text(_beam_toml(beam__length=1e200))
    r = _rotbeam("linear", "--beam", str(path))
    assert r.returncode == 2
    assert r.stderr == "rotbeam: error: beam.length: must be in [0.001, 1000] m, got 1e+200\n"


def test_extreme_beams_inside_the_ranges_give_finite_scales():
    """Every corner of the ranges keeps beta^2, omega_n and beta_1 finite and positive."""
    lo = {k: (r.low if r.low > 0 else 0.0) for k, r in BEAM_RANGES.items()}
    hi = {k: r.high for k, r in BEAM_RANGES.items()}
    for length in (lo, hi):
        for stiff in (lo, hi):
            for hub in (lo, hi):
                beam = rotbeam.Blade.uniform(
                    length=length["length"],
                    flexural_rigidity=stiff["flexural_rigidity"],
                    mass_per_length=stiff["mass_per_length"],
                    hub_radius=hub["hub_radius"],
                    hub_mass=hub["hub_mass"],
                    hub_inertia=hub["hub_inertia"],
                )
                c = mode_coefficients(1, beam)
                assert all(math.isfinite(x) and x > 0 for x in (c.beta_squared, c.omega_n))
                assert math.isfinite(c.beta1) and c.beta1 >= 1.0 / 3.0


def test_speed_ratio_range():
    r = CliRunner().invoke(cli, ["linear", "--speed-ratio", "1e308"])
    assert r.exit_code == 2
    assert f"speed-ratio: must be in [0, {MAX_SPEED_RATIO:g}], got 1e+308" in r.output
    ok = CliRunner().invoke(cli, ["linear", "--speed-ratio", f"{MAX_SPEED_RATIO:g}", "--json"])
    assert ok.exit_code == 0 and "inf" not in ok.output


# --- mode range ------------------------------------------------------------------------
def test_mode_limit_is_accurate_at_the_limit():
    """The claim behind MAX_MODE: every beta of the highest mode converged to 2e-9
    (default rule against a 2x finer one; beta_3 and beta_12 lose digits to
    cancellation, the others agree to 1e-12) and the exact identities to 1e-12."""
    c = mode_coefficients(MAX_MODE)
    n = nodes_for_wavenumber(c.k)
    fine = mode_coefficients(MAX_MODE, nodes=2 * n)
    for i in range(2, 14):
        rel = 2e-9 if i in (3, 12) else 1e-12
        assert c.beta(i) == pytest.approx(fine.beta(i), rel=rel), i
    assert c.beta2 == pytest.approx(0.25, rel=1e-12)
    assert c.beta5 == pytest.approx(c.k**4 / 4, rel=1e-12)


def test_mode_beyond_the_limit_refused():
    with pytest.raises(InputError, match=rf"mode: must be in \[1, {MAX_MODE}\]"):
        mode_coefficients(MAX_MODE + 1)
    with pytest.raises(InputError, match=rf"mode: must be in \[1, {MAX_MODE}\]"):
        rotbeam.cantilever_mode(100000)
    with pytest.raises(InputError, match=rf"nodes: must be in \[2, {MAX_NODES}\]"):
        mode_coefficients(1, nodes=10**6)  # would allocate nodes^2 arrays
    for argv in (
        ["coefficients", "--mode", "100000"],
        ["coefficients", "--mode", "3000"],
        ["linear", "--mode", "500"],
    ):
        r = CliRunner().invoke(cli, argv)
        assert r.exit_code == 2 and f"1<=x<={MAX_MODE}" in r.output


def test_mode_limit_documented_from_the_one_constant():
    for command in ("coefficients", "linear", "frequency"):
        text = CliRunner().invoke(cli, [command, "--help"]).output
        assert f"1 to {MAX_MODE}" in " ".join(text.split()), command
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"1 to {MAX_MODE}" in readme
    for key, bounds in BEAM_RANGES.items():
        assert bounds.text() in readme, key
    assert f"[0, {MAX_SPEED_RATIO:g}]" in readme
    assert EXCITATION_RANGE.text() in readme


# --- usage hints -----------------------------------------------------------------------
def test_unknown_command_hint():
    r = _rotbeam("frobnicate")
    assert r.returncode == 2
    assert "(see 'rotbeam --help')" in r.stderr and "rotbeam rotbeam" not in r.stderr
    r = _rotbeam("linear", "--bogus")
    assert "(see 'rotbeam linear --help')" in r.stderr


# --- the solver's C++ output never reaches stdout -------------------------------------
def test_fd_redirect_catches_c_level_output():
    code = (
        "import ctypes, os, sys\n"
        "from rotbeam.reference.model import solver_output_to_stderr\n"
        "with solver_output_to_stderr():\n"
        "    with solver_output_to_stderr():\n"  # nested: one redirection, undone once
        "        os.write(1, b'nested write\\n')\n"
        "    os.write(1, b'raw fd write\\n')\n"
        "    ctypes.CDLL(None).printf(b'C printf %d\\n', 42)\n"
        "    print('python print')\n"
        "print('{\"after\": 1}')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"after": 1}  # stdout holds the JSON alone, restored
    for text in ("nested write", "raw fd write", "C printf 42", "python print"):
        assert text in r.stderr


def test_reference_json_is_the_whole_stdout():
    pytest.importorskip("exudyn")
    # 4 elements at zero speed: Exudyn prints its "SOLVER FAILED" banners from C++.
    r = _rotbeam(
        "reference",
        "--mode",
        "1",
        "--speed-ratio",
        "0",
        "--amplitude",
        "0.2",
        "--elements",
        "4",
        "--steps-per-period",
        "40",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    payload = json.loads(r.stdout)  # the whole stream
    assert payload["elements"] == 4 and payload["status"]
    if payload["status"] != "ok":  # the solver spoke: on stderr, not stdout
        assert "SOLVER" in r.stderr


# --- sweeps: stale temporaries, orphan workers ----------------------------------------
TINY = """
[axes]
model = ["PM", "KM"]
speed_ratio = [0.0, 1.0]
amplitude = [0.01, 0.3]
[quantities.nonlinear_frequency]
chunk_size = 2
"""


def test_resume_removes_stale_temporaries(tmp_path):
    spec_file = tmp_path / "tiny.toml"
    spec_file.write_text(TINY)
    spec = load_spec(spec_file)
    out = tmp_path / "results.nc"
    # what SIGKILL during the final write leaves: an empty atomic-write temporary
    stale = tmp_path / ".results.nc.k3x9q_.part"
    stale.write_bytes(b"")
    other = tmp_path / ".other.nc.abcd.part"  # another output's: not ours to touch
    other.write_bytes(b"")
    outcome = run_sweep(spec, out, backend=SerialBackend(), resume=True)
    assert outcome.complete and not stale.exists() and other.exists()
    stale.write_bytes(b"")  # resume of a complete sweep also cleans up
    run_sweep(spec, out, backend=SerialBackend(), resume=True)
    assert not stale.exists() and out.exists() and not parts_dir(out).exists()


def session_processes(sid: int) -> list[int]:
    """Live (non-zombie) processes of session ``sid`` (Linux /proc)."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if fields[0] != "Z" and int(fields[3]) == sid:
            pids.append(int(entry))
    return pids


def kill_and_count(spec_file: Path, out: Path, delay: float, *backend: str) -> list[int]:
    """Start a sweep in its own session, SIGKILL it ``delay`` s after it planned, and
    return the session's processes still alive 5 s later (after the pipes closed)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rotbeam", "sweep", str(spec_file), "--out", str(out)]
        + ["--resume", "--no-progress", *backend],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    proc.stderr.readline()  # "sweep HASH: N points ..." : the backend starts now
    time.sleep(delay)
    os.kill(proc.pid, signal.SIGKILL)
    try:  # an orphan worker holding the pipes would block this
        proc.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        pass
    proc.wait()
    deadline = time.monotonic() + 5.0
    while session_processes(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = session_processes(proc.pid)
    for pid in left:  # do not leave them behind even when the test fails
        os.kill(pid, signal.SIGKILL)
    return left


KILL_SPEC = """
[axes]
model = ["PM", "KM", "KPM"]
speed_ratio = { start = 0.0, stop = 1.5, num = 20 }
amplitude = { start = 0.01, stop = 0.3, num = 20 }
[quantities.nonlinear_frequency]
chunk_size = 8
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("kills", [3, pytest.param(10, marks=pytest.mark.slow)])
def test_sigkill_leaves_no_workers_and_resume_is_exact(tmp_path, kills):
    """SIGKILLs of a 2-worker process-pool sweep, at delays from pool start-up to
    mid-run: no process survives, and the resumed file equals the uninterrupted one.
    (Each kill costs an interpreter start-up: 3 in the default run, 10 in the slow set.)"""
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(KILL_SPEC)
    reference = tmp_path / "reference.nc"
    run_sweep(load_spec(spec_file), reference, backend=SerialBackend())
    out = tmp_path / "killed.nc"
    for i in range(kills):
        left = kill_and_count(spec_file, out, 0.05 + 0.9 * i / (kills - 1), "--workers", "2")
        assert left == [], f"kill {i + 1}: processes {left} survived their parent"
    r = _rotbeam("sweep", str(spec_file), "--out", str(out), "--resume", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert out.read_bytes() == reference.read_bytes()
    assert not list(tmp_path.glob(".killed.nc.*.part")) and not parts_dir(out).exists()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_dask_local_cluster_leaves_no_workers(tmp_path):
    pytest.importorskip("distributed")
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(KILL_SPEC)
    out = tmp_path / "killed.nc"
    for delay in (1.0, 6.0):  # while the cluster starts, and once it computes
        left = kill_and_count(spec_file, out, delay, "--dask-local", "2")
        assert left == [], f"processes {left} survived their parent"


def test_watchdog_exits_an_orphan():
    """The portable fallback alone (no kernel signal): an orphaned child exits."""
    code = (
        "import os, sys, time\n"
        "from rotbeam.sweep import _watchdog\n"
        "parent = os.getpid()\n"
        "pid = os.fork()\n"
        "if pid == 0:\n"
        "    _watchdog.start(parent, kernel_signal=False)\n"
        "    time.sleep(60)\n"
        "    os._exit(0)\n"
        "print(pid, flush=True)\n"
        "os._exit(0)\n"  # the parent dies, the child sleeps on
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, start_new_session=True
    )
    child = int(proc.stdout.readline())
    proc.wait()
    # the child exits within seconds of the parent's death
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and child in session_processes(proc.pid):
        time.sleep(0.05)
    alive = child in session_processes(proc.pid)
    if alive:
        os.kill(child, signal.SIGKILL)
    assert not alive


def test_bad_outputs_and_results_are_one_line(tmp_path):
    spec_file = tmp_path / "tiny.toml"
    spec_file.write_text(TINY)
    runner = CliRunner()
    for out in (tmp_path, tmp_path / "results.txt"):  # a folder; not .nc / .zarr
        r = runner.invoke(cli, ["sweep", str(spec_file), "--out", str(out), "--force"])
        assert r.exit_code == 2 and "out: expected a .nc or .zarr" in r.output
    (tmp_path / "folder.nc").mkdir()
    r = runner.invoke(cli, ["sweep", str(spec_file), "--out", str(tmp_path / "folder.nc")])
    assert r.exit_code == 2 and "is a directory" in r.output
    # HDF5 explains a folder over several lines: the error stays one line
    r = _rotbeam("plot", str(tmp_path), "--x", "speed_ratio", "--y", "frequency_ratio")
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "not a readable results file" in r.stderr


def test_library_speed_ratio_range():
    model = rotbeam.hub_beam_model("PM", 1)
    for bad in (1e308, -0.1, math.nan, math.inf):
        with pytest.raises(
            InputError, match=rf"speed_ratio: must be in \[0, {MAX_SPEED_RATIO:g}\]"
        ):
            rotbeam.linear_frequencies(model, [0.5, bad])
    top = rotbeam.linear_frequencies(model, [MAX_SPEED_RATIO])
    assert math.isfinite(top.frequency_squared_ratio[0])


def test_blade_ranges_documented():
    from rotbeam.limits import BLADE_RANGES

    text = " ".join((ROOT / "docs" / "blade.md").read_text(encoding="utf-8").split())
    for name, bounds in BLADE_RANGES.items():
        assert bounds.text() in text, name
