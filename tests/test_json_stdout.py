"""With ``--json`` stdout is the JSON object and nothing else, for every command.

Every subcommand of the ``rotbeam`` group that has a ``--json`` option is listed from the
group itself, so a new command is covered as soon as it exists (the test fails until it
has a case here). Each runs in a subprocess -- a solver writing from C++ to file
descriptor 1 would not show in an in-process runner -- and its whole stdout must parse
with ``json.loads``. Blade commands run in both bending directions and at a rotor speed
above zero; the uniform beam at a hub speed above zero.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import click
import pytest

from rotbeam import TABLE2
from rotbeam.cli import COMMANDS, cli
from rotbeam.reference import exudyn_available

ROOT = Path(__file__).resolve().parents[1]


def _json_commands() -> list[str]:
    ctx = click.Context(cli)
    out = []
    for name in sorted(COMMANDS):
        command = cli.get_command(ctx, name)
        assert command is not None, name
        if any("--json" in p.opts for p in command.params if isinstance(p, click.Option)):
            out.append(name)
    return out


@pytest.fixture(scope="module")
def blade_file(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("blade") / "uniform.toml"
    # the paper's uniform beam as a blade, with a rated speed for the commands' defaults
    path.write_text(TABLE2.replace(rotor_speed=200.0).to_toml())
    return str(path)


QUICK_ROD = ["--elements", "4", "--steps-per-period", "32"]
"""A coarse exact rod: the point is the output, not the value."""

# command -> argument lists (``BLADE`` is the blade file, ``OUT`` a fresh folder); each
# list is one run
CASES: dict[str, list[list[str]]] = {
    "coefficients": [["--mode", "1"]],
    "linear": [["--speed-ratio", "0", "1.5"]],
    "frequency": [
        ["--speed-ratio", "1", "--amplitude", "0.1"],
        ["--blade", "BLADE", "--mode", "1st flap", "--rpm", "200", "--tip-deflection", "0.02"],
        ["--blade", "BLADE", "--mode", "1st edge", "--rpm", "200", "--tip-deflection", "0.02"],
    ],
    "simulate": [["--duration", "0.5", "--target-speed-ratio", "0.5"]],
    "cascade": [["--speed-ratios", "0.5,1", "--duration", "0.5", "--out", "OUT"]],
    "nnm": [["--speed-ratio", "1", "--amplitudes", "0.01,0.05", "--n-modes", "2"]],
    "response": [["--speed-ratio", "1", "--force", "0.001", "--freq-range", "1.1", "1.3"]],
    "campbell": [["BLADE", "--rpm", "0", "200", "--modes", "4"]],
    "modes": [["BLADE", "--rpm", "200", "--modes", "4"]],
    "elastodyn": [["BLADE", "--rpm", "200", "--out", "OUT"]],
    "reference": [
        ["--blade", "BLADE", "--mode", "1st flap", "--rpm", "200", "--tip-deflection", "0.02"]
        + QUICK_ROD,
        ["--blade", "BLADE", "--mode", "1st edge", "--rpm", "200", "--tip-percent", "5"]
        + QUICK_ROD,
        ["--mode", "1", "--speed-ratio", "1", "--amplitude", "0.05"] + QUICK_ROD,  # the rod
    ],
}
EXUDYN_CASES: dict[str, list[list[str]]] = {
    # the uniform beam's Exudyn reference at speed, and at rest on 4 elements, where
    # Exudyn's first attempt fails with its C++ "SOLVER FAILED" banner and the retry with a
    # looser Newton tolerance succeeds
    "reference": [
        ["--mode", "1", "--speed-ratio", "1", "--amplitude", "0.05", "--elements", "4"]
        + ["--engine", "exudyn"],
        ["--mode", "1", "--speed-ratio", "0", "--amplitude", "0.2", "--elements", "4"]
        + ["--engine", "exudyn"],
        ["--mode", "1", "--speed-ratio", "0.5", "--amplitude", "0.001", "--elements", "4"]
        + ["--free-hub"],
    ],
}


def test_every_json_command_has_a_case():
    missing = [c for c in _json_commands() if c not in CASES]
    assert not missing, f"add a --json case for: {missing}"
    assert "reference" in _json_commands() and "campbell" in _json_commands()


def _run(args: list[str]) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "OMP_NUM_THREADS": "1"}
    return subprocess.run(
        [sys.executable, "-m", "rotbeam", *args, "--json"],
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
        cwd=ROOT,
    )


def _params(table: dict[str, list[list[str]]]) -> list:
    return [
        pytest.param(name, args, id=f"{name}-{i}")
        for name, runs in table.items()
        for i, args in enumerate(runs)
    ]


@pytest.mark.parametrize("name, args", _params(CASES))
def test_stdout_is_the_json_alone(name, args, blade_file, tmp_path):
    where = {"BLADE": blade_file, "OUT": str(tmp_path / "out")}
    r = _run([name, *(where.get(a, a) for a in args)])
    assert r.returncode == 0, r.stderr
    payload = json.loads(r.stdout)  # the whole stdout, nothing before or after
    assert isinstance(payload, dict) and payload


@pytest.mark.skipif(not exudyn_available(), reason="exudyn not installed")
@pytest.mark.parametrize("name, args", _params(EXUDYN_CASES))
def test_exudyn_runs_keep_stdout_clean(name, args):
    r = _run([name, *args])
    assert r.returncode == 0, r.stderr
    payload = json.loads(r.stdout)
    assert payload["status"] in ("ok", "mixed")
    assert "FAILED" not in r.stderr  # the solver's own text is in the log (-v), not shown


@pytest.mark.skipif(not exudyn_available(), reason="exudyn not installed")
def test_solver_text_is_in_the_log_with_verbose():
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "rotbeam",
            "-v",
            "reference",
            "--mode",
            "1",
            "--speed-ratio",
            "0",
            "--amplitude",
            "0.2",
            "--elements",
            "4",
            "--engine",
            "exudyn",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "PYTHONPATH": str(ROOT / "src"), "OMP_NUM_THREADS": "1"},
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["status"] == "ok"
    assert "implicit second order time integration" in r.stderr  # Exudyn's own warning
    assert "INFO rotbeam.reference.model" in r.stderr


def test_a_superseded_failure_is_reported_as_such(caplog):
    """A solver that prints a failure banner from C level and fails once, then succeeds:
    the banner goes to the debug log as superseded, the success to the info log, nothing
    to stdout."""
    import logging

    from rotbeam.reference.model import solve_with_retries

    calls = []

    def solve() -> bool:
        calls.append(1)
        os.write(1, b"****** DYNAMIC SOLVER FAILED ******\n" if len(calls) == 1 else b"done\n")
        return len(calls) > 1

    logger = logging.getLogger("rotbeam.test.solver")
    with caplog.at_level(logging.DEBUG, logger="rotbeam.test.solver"):
        ok, message, how = solve_with_retries(
            solve, [("a looser tolerance", lambda: None)], logger=logger, what="fake"
        )
    assert ok and how == "a looser tolerance" and message == "" and len(calls) == 2
    levels = {r.levelname for r in caplog.records if "FAILED" in r.getMessage()}
    assert levels == {"DEBUG"}  # the banner only as superseded output
    assert any(
        "the retry with a looser tolerance succeeded" in r.getMessage() and r.levelname == "INFO"
        for r in caplog.records
    )
