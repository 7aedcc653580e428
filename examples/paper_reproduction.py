"""Example 1: the paper reproduction (quick), as ``rotbeam paper --quick`` does it.

Runs the whole study on coarse grids into a folder and reads back the headline
numbers from ``summary.json``. Run it with ``python examples/paper_reproduction.py
[OUT]``; the test imports it and calls :func:`main`.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from rotbeam.studies.paper import run_paper


def main(out: str | Path | None = None) -> dict:
    """Reproduce the paper (quick) into ``out`` and return ``summary.json``."""
    out = Path(out) if out is not None else Path(tempfile.mkdtemp()) / "paper-output"
    run = run_paper(out, quick=True, force=True)
    summary = json.loads((run.out / "summary.json").read_text())
    h = summary["headline"]
    print(f"report: {run.out / 'report.html'} ({run.seconds:.1f} s)")
    print(
        f"KPM / nonrotating at Omega = 1, mode 1: {h['kpm_over_nonrotating_linear']['1']:.4f}"
        " (the paper: about 1.65)"
    )
    for model, per in h["amplitude_trend"].items():
        print(f"{model}: " + ", ".join(f"mode {m} {kind}" for m, kind in per.items()))
    for line in run.missing:
        print("not included:", line)
    return summary


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
