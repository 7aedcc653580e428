"""The house style is ruff's: lint rules and formatter as configured in pyproject.toml.

Checked here so that CI (which runs this suite) enforces it; Markdown is excluded from
formatting (prose with snippet directives, see ``[tool.ruff.format]``).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RUFF = shutil.which("ruff")

pytestmark = pytest.mark.skipif(RUFF is None, reason="ruff not installed (test extra)")


def _ruff(*args: str) -> subprocess.CompletedProcess[str]:
    assert RUFF is not None
    return subprocess.run(
        [RUFF, *args], cwd=ROOT, capture_output=True, text=True, timeout=120, check=False
    )


def test_ruff_lint_is_clean() -> None:
    proc = _ruff("check", "--no-cache", ".")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_ruff_format_is_clean() -> None:
    proc = _ruff("format", "--check", "--no-cache", ".")
    assert proc.returncode == 0, "files ruff would reformat:\n" + proc.stdout + proc.stderr


def test_the_check_sees_a_misformatted_file(tmp_path: Path) -> None:
    """The format check fails on a badly formatted file (so a pass means something)."""
    bad = tmp_path / "bad.py"
    bad.write_text("x = {  'a':1 }\n")
    proc = subprocess.run(
        [RUFF, "format", "--check", "--no-cache", "--isolated", str(bad)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 1
