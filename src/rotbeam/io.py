"""Atomic file output: an interrupted run never leaves a half-written file.

Every writer goes through :func:`atomic_path`: write to a temporary file in the
target's folder, flush it to disk, then ``os.replace`` it onto the target.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["atomic_path", "write_text", "write_json", "write_csv", "save_figure", "write_netcdf"]


@contextlib.contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success move it onto ``target``."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    os.chmod(tmp_path, 0o644)  # mkstemp makes 0600; a result file should be readable
    try:
        yield tmp_path
        with open(tmp_path, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_text(target: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) atomically."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(target)


def write_json(target: str | Path, payload: Any) -> Path:
    """Write strict JSON (no NaN) atomically, indented."""
    return write_text(target, json.dumps(payload, indent=2, allow_nan=False) + "\n")


CSV_FLOAT = "{:.15g}"
"""Float format of the CSV files: 15 significant digits, the most a double carries for
any decimal number, so a grid value such as ``0.1 * 4`` reads ``0.4``, not
``0.4000000000000001`` (a value is off by at most 5e-15 relative, far below every
tolerance in rotbeam); ``-0`` is written as ``0``."""


def _csv_cell(x: Any) -> Any:
    if isinstance(x, (float, np.floating)):
        return CSV_FLOAT.format(float(x) + 0.0)  # + 0.0: -0.0 -> 0.0
    return x


def write_csv(target: str | Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Write a CSV table atomically; floats with :data:`CSV_FLOAT` (15 significant digits)."""
    with atomic_path(target) as tmp, open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        for row in rows:
            writer.writerow([_csv_cell(x) for x in row])
    return Path(target)


def save_figure(
    fig: Any, stem: str | Path, formats: Sequence[str] = ("png", "svg"), *, dpi: int = 150
) -> list[Path]:
    """Save a Matplotlib figure as ``stem.png`` and ``stem.svg`` (atomically) and close it.

    Works on a plain ``matplotlib.figure.Figure`` (what :mod:`rotbeam.plots` returns)
    without touching pyplot or the user's backend; a pyplot figure is closed afterwards.
    The tight bounding box is computed once for all formats: ``bbox_inches="tight"``
    would cost a full extra draw per format.
    """
    import sys

    paths = []
    try:
        box = fig.get_tightbbox().padded(0.1)
        for fmt in formats:
            target = Path(f"{stem}.{fmt}")
            with atomic_path(target) as tmp:
                fig.savefig(
                    tmp,
                    format=fmt,
                    dpi=dpi,
                    bbox_inches=box,
                    metadata={"Date": None} if fmt == "svg" else None,
                )
            paths.append(target)
    finally:
        plt = sys.modules.get("matplotlib.pyplot")
        if plt is not None:  # only a figure pyplot manages needs closing
            plt.close(fig)
    return paths


def write_netcdf(target: str | Path, dataset: Any) -> Path:
    """Write an ``xarray.Dataset`` to NetCDF-4 (h5netcdf engine) atomically."""
    with atomic_path(target) as tmp:
        dataset.to_netcdf(tmp, engine="h5netcdf")
    return Path(target)
