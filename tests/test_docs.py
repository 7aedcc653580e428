"""The documentation builds (MkDocs, strict: any warning fails) - the CI docs step.

Needs the ``docs`` extra (``mkdocs``, ``mkdocstrings[python]``); skipped with the
reason when it is not installed.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_docs_build_strict(tmp_path):
    pytest.importorskip("mkdocs", reason="docs extra not installed (pip install '.[docs]')")
    pytest.importorskip("mkdocstrings", reason="docs extra not installed (pip install '.[docs]')")
    site = tmp_path / "site"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mkdocs",
            "build",
            "--strict",
            "-q",
            "-f",
            str(ROOT / "mkdocs.yml"),
            "-d",
            str(site),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for page in (
        "index.html",
        "theory/index.html",
        "errata/index.html",
        "api/index.html",
        "examples/index.html",
    ):
        assert (site / page).is_file(), page
    api = (site / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("hub_beam_model", "run_paper", "period_integral_frequency", "frequency_response"):
        assert name in api, f"{name} missing from the API reference"
    examples = (site / "examples" / "index.html").read_text(encoding="utf-8")
    assert "PM_LINEAR_RATIO" in examples  # the example sources are included, not copied
    assert "cdnjs" not in (site / "index.html").read_text(encoding="utf-8")
