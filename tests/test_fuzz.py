"""Fuzz: mutated beam files, sweep specs and numeric arguments never give a traceback.

Every case runs the real command line in-process (``rotbeam.cli.main``, stdout and
stderr captured, ``SystemExit`` caught) from a fixed seed, so a failure names a
reproducible command. The contract checked for each case:

* no exception escapes (a traceback), the exit status is 0 or 2;
* exit 2 carries exactly one ``rotbeam: error:`` line;
* a successful command prints no non-finite number (``nan``, ``inf``).
"""

from __future__ import annotations

import contextlib
import io
import logging
import random
import re
from pathlib import Path

import pytest

from rotbeam import TABLE2
from rotbeam.cli import main

SEED = 20261214
NONFINITE = re.compile(r"(?<![\w.])[-+]?(nan|inf|infinity)(?![\w])", re.IGNORECASE)

BEAM = TABLE2.to_toml()
SPEC = """\
[beam]
length = 0.4
flexural_rigidity = 75.0
mass_per_length = 1.35
[hub]
radius = 0.05
mass = 3.18
[axes]
model = ["PM", "KM"]
mode = [1, 2]
speed_ratio = { start = 0.0, stop = 1.0, num = 3 }
amplitude = [0.05, 0.1]
[quantities.linear_frequency]
[quantities.nonlinear_frequency]
chunk_size = 4
"""

# TOML literals that replace a value: wrong types, huge and tiny, non-finite, edge.
TOML_VALUES = [
    "1e200",
    "1e308",
    "-1e308",
    "1e-300",
    "5e-324",
    "0",
    "-0.0",
    "-1",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "0x7fffffff",
    "'text'",
    '"1.0"',
    "true",
    "[1, 2]",
    "[]",
    "{ a = 1 }",
    "2026-12-14",
    "1.5",
    "3",
    "0.25",
    "",
]

# Numeric command-line values: the same families, as text.
NUMBERS = [
    "1e308",
    "-1e308",
    "1e400",
    "1e-300",
    "5e-324",
    "0",
    "-0",
    "-1",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "Infinity",
    "99999999999999999999999",
    "0x10",
    "1,5",
    "abc",
    "",
    " ",
    "1e",
    "--",
]


def _run(argv: list[str]) -> tuple[int, str, str]:
    """``rotbeam ARGV`` in-process: (exit status, stdout, stderr); fails on a traceback."""
    out, err = io.StringIO(), io.StringIO()
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    code: int | str | None = 0
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                main(argv)
            except SystemExit as exc:
                code = exc.code
    except Exception as exc:  # noqa: BLE001 - this is what the fuzz looks for
        pytest.fail(f"rotbeam {' '.join(map(repr, argv))}: traceback {type(exc).__name__}: {exc}")
    finally:
        root.handlers[:] = handlers
        root.setLevel(level)
    return (0 if code is None else code), out.getvalue(), err.getvalue()


def _check(argv: list[str]) -> int:
    code, out, err = _run(argv)
    where = f"rotbeam {' '.join(map(repr, argv))}"
    assert code in (0, 2), f"{where}: exit {code}\n{err}"
    assert "Traceback" not in out + err, where
    if code == 2:
        lines = [ln for ln in err.splitlines() if ln.startswith("rotbeam: error:")]
        assert len(lines) == 1, f"{where}: expected one error line, got {err!r}"
    else:
        bad = NONFINITE.search(out + err)
        assert bad is None, f"{where}: non-finite number {bad.group(0)!r} in output\n{out}"
    return code


def _mutate_toml(text: str, rng: random.Random) -> bytes:
    """One or two random mutations of a TOML document, as bytes."""
    lines = text.splitlines()
    for _ in range(rng.choice((1, 1, 2))):
        kind = rng.choice(
            ("value", "value", "value", "bytes", "truncate", "drop", "dup", "typo", "extra")
        )
        keyed = [i for i, ln in enumerate(lines) if "=" in ln]
        if kind == "value" and keyed:
            i = rng.choice(keyed)
            key, _, old = lines[i].partition("=")
            if "{" in old and rng.random() < 0.5:  # inside a range table
                sub = rng.choice(("start", "stop", "num"))
                old = re.sub(rf"{sub} = [^,}}]*", f"{sub} = {rng.choice(TOML_VALUES)}", old)
                lines[i] = f"{key}={old}"
            elif "[" in old and rng.random() < 0.5:  # one element of a list
                items = old.strip().strip("[]").split(",")
                items[rng.randrange(len(items))] = f" {rng.choice(TOML_VALUES)}"
                lines[i] = f"{key}= [{','.join(items)} ]"
            else:
                lines[i] = f"{key}= {rng.choice(TOML_VALUES)}"
        elif kind == "drop" and lines:
            del lines[rng.randrange(len(lines))]
        elif kind == "dup" and keyed:
            i = rng.choice(keyed)
            lines.insert(i, lines[i])
        elif kind == "typo" and keyed:
            i = rng.choice(keyed)
            key, _, rest = lines[i].partition("=")
            lines[i] = f"{key.strip()}x ={rest}"
        elif kind == "extra":
            lines.insert(rng.randrange(len(lines) + 1), rng.choice(("[extra]", "z = 1", "[beam")))
        else:
            data = "\n".join(lines).encode()
            if kind == "truncate":
                return data[: rng.randrange(len(data) + 1)]
            pos = rng.randrange(len(data) + 1)
            blob = rng.choice((b"\xff", b"\x00\xff\xfe not toml", b"\xc3", b"\xe9t\xe9", b"\x00"))
            return data[:pos] + blob + data[pos:]
    return ("\n".join(lines) + "\n").encode()


BEAM_COMMANDS = [
    ["coefficients", "--json"],
    ["linear", "--speed-ratio", "0.5", "--json"],
    ["linear", "--hub", "free", "--json", "--speed-ratio", "0.3"],
    ["frequency", "--amplitude", "0.1", "--json"],
    ["frequency", "--method", "ttm2", "--mode", "2", "--speed-ratio", "2", "--json"],
]


def test_fuzz_beam_files(tmp_path):
    rng = random.Random(SEED)
    codes = []
    for i in range(220):
        path = tmp_path / f"beam{i}.toml"
        path.write_bytes(_mutate_toml(BEAM, rng))
        cmd = rng.choice(BEAM_COMMANDS)
        codes.append(_check([cmd[0], "--beam", str(path), *cmd[1:]]))
    # the fuzz exercises both outcomes: refused inputs and valid ones that run
    assert codes.count(2) > 100 and codes.count(0) > 10


def test_fuzz_sweep_specs(tmp_path):
    rng = random.Random(SEED + 1)
    codes = []
    for i in range(150):
        path = tmp_path / f"spec{i}.toml"
        path.write_bytes(_mutate_toml(SPEC, rng))
        out = tmp_path / f"out{i}.nc"
        codes.append(
            _check(["sweep", str(path), "--out", str(out), "--workers", "1", "--no-progress"])
        )
    assert codes.count(2) > 70 and codes.count(0) >= 5


# command, options with a valid value each (one of them gets a fuzzed value per case)
NUMERIC_COMMANDS = [
    ("coefficients", {"--mode": "2"}, ["--json"]),
    ("linear", {"--mode": "1", "--speed-ratio": "0.5", "--n-modes": "2"}, ["--json"]),
    ("linear", {"--speed-ratio": "0.5"}, ["--json", "1.5"]),
    (
        "frequency",
        {"--mode": "1", "--speed-ratio": "1", "--amplitude": "0.1"},
        ["--method", "exact", "--json"],
    ),
    (
        "frequency",
        {"--speed-ratio": "1", "--amplitude": "0.2", "--harmonics": "3"},
        ["--method", "hb", "--json"],
    ),
    ("backbone", {"--speed-ratio": "1", "--amplitudes": "0:0.2:3"}, ["--methods", "exact"]),
    (
        "simulate",
        {"--duration": "0.3", "--target-speed-ratio": "0.5", "--rtol": "1e-6", "--atol": "1e-9"},
        ["--json"],
    ),
    (
        "response",
        {
            "--speed-ratio": "1",
            "--force": "0.005",
            "--damping": "0.01",
            "--harmonics": "1",
            "--max-amplitude": "1",
            "--freq-range": "0.9 1.0",
        },
        ["--no-backbone", "--json"],
    ),
    ("sweep", {"--workers": "1"}, ["--no-progress"]),
    ("sweep", {"--dask-local": "-1"}, ["--no-progress"]),
]


def test_fuzz_numeric_arguments(tmp_path):
    rng = random.Random(SEED + 2)
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    codes = []
    for i in range(220):
        name, options, extra = rng.choice(NUMERIC_COMMANDS)
        opts = dict(options)
        key = rng.choice(sorted(opts))
        value = rng.choice(NUMBERS)
        if key == "--amplitudes" and rng.random() < 0.5:
            value = rng.choice(("0:", "0:1:", f"0:{value}:3", f"{value}:0.1:2", f"0.1,{value}"))
        if key == "--freq-range":  # two values
            value = rng.choice((f"0.9 {value}", f"{value} 1.0", f"{value} {value}"))
        opts[key] = value
        argv = [name]
        if name == "sweep":
            argv += [str(spec), "--out", str(tmp_path / f"n{i}.nc")]
        elif name == "backbone":
            argv += ["--out", str(tmp_path / f"bb{i}")]
        for k, v in opts.items():
            argv += [k, *v.split(" ")] if k == "--freq-range" else [f"{k}={v}"]
        codes.append(_check(argv + extra))
    assert len(codes) == 220 and codes.count(2) > 150


@pytest.mark.parametrize(
    "argv",
    [
        ["linear", "--speed-ratio", "1e308"],
        ["linear", "--speed-ratio", "nan"],
        ["frequency", "--speed-ratio", "1e308"],
        ["frequency", "--amplitude", "inf"],
        ["response", "--speed-ratio", "1e308"],
        ["coefficients", "--mode", "100000"],
        ["coefficients", "--mode", "3000"],
        ["linear", "--mode", "500"],
        ["backbone", "--amplitudes", "0:0.3:100000000", "--out", "bb"],
        ["simulate", "--target-speed-ratio", "1e308"],
        ["response", "--freq-range", "1e-300", "1e-299"],  # was a ZeroDivisionError
    ],
)
def test_out_of_range_is_one_line(argv, tmp_path, monkeypatch):
    """The magnitudes a user reported: refused at once, naming the key and the range."""
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("rotbeam: error:")
    key = argv[1].lstrip("-")
    assert key in err or key.replace("-", "_") in err
    assert re.search(r"[\[(][^\])]+[\])]|at most \d+", err), err  # the allowed range


EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_fuzz_blade_files(tmp_path):
    """Mutated blade TOML files and section tables, and fuzzed blade options."""
    rng = random.Random(SEED + 3)
    blade = (EXAMPLES / "nrel5mw_blade.toml").read_text(encoding="utf-8")
    table = (EXAMPLES / "nrel5mw_blade_sections.csv").read_text(encoding="utf-8")
    codes = []
    for i in range(100):
        folder = tmp_path / f"case{i}"
        folder.mkdir()
        (folder / "nrel5mw_blade_sections.csv").write_text(table)
        path = folder / "blade.toml"
        if i % 3:  # the TOML file
            path.write_bytes(_mutate_toml(blade, rng))
        else:  # one cell of the section table
            path.write_text(blade)
            lines = table.splitlines()
            j = rng.randrange(3, len(lines))
            cells = lines[j].split(",")
            cells[rng.randrange(len(cells))] = rng.choice(NUMBERS + ["1e30", "-5"])
            lines[j] = ",".join(cells)
            (folder / "nrel5mw_blade_sections.csv").write_text("\n".join(lines) + "\n")
        argv = ["modes", str(path), "--modes", "2", "--json"]
        if rng.random() < 0.3:
            option = rng.choice(("--rpm", "--pitch", "--stiffness-scale", "--mass-scale"))
            argv.append(f"{option}={rng.choice(NUMBERS)}")
        codes.append(_check(argv))
    assert codes.count(2) > 40 and codes.count(0) >= 5
