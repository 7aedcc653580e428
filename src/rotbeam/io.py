"""Atomic file output: an interrupted run never leaves a half-written file.

Every writer goes through :func:`atomic_path`: write to a temporary file in the
target's folder, flush it to disk, then ``os.replace`` it onto the target.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "atomic_path",
    "json_text",
    "jsonable",
    "save_figure",
    "write_csv",
    "write_json",
    "write_netcdf",
    "write_text",
]


def jsonable(value: Any) -> Any:
    """Strict-JSON copy of ``value``: non-finite floats become ``None`` (``null``).

    The one JSON cleaner of rotbeam (CLI output, result files, ``summary.json``):
    tuples become lists, numpy arrays and scalars Python values, keys strings, and
    any other object (a path, an enum) its ``str``.

    Parameters
    ----------
    value : Any
        Data to clean.

    Returns
    -------
    Any
        The cleaned copy.
    """
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):
        return jsonable(value.tolist())
    if hasattr(value, "item"):
        return jsonable(value.item())
    return str(value)


def json_text(payload: Any, *, indent: int | None = None) -> str:
    """``payload`` as strict JSON text (through :func:`jsonable`; never ``NaN``).

    Parameters
    ----------
    payload : Any
        The data.
    indent : int, optional
        Indentation; default one line.

    Returns
    -------
    str
        The JSON text.
    """
    return json.dumps(jsonable(payload), indent=indent, allow_nan=False)


@contextlib.contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success move it onto ``target``.

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).

    Yields
    ------
    Path
        A temporary file in the same folder; removed if the block raises.
    """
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
    """Write ``text`` (UTF-8) atomically.

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).
    text : str
        The content.

    Returns
    -------
    Path
        ``target``.
    """
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(target)


def write_json(target: str | Path, payload: Any) -> Path:
    """Write strict JSON (non-finite floats as ``null``) atomically, indented.

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).
    payload : Any
        JSON-ready data (:func:`jsonable` cleans it).

    Returns
    -------
    Path
        ``target``.
    """
    return write_text(target, json_text(payload, indent=2) + "\n")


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
    """Write a CSV table atomically; floats with :data:`CSV_FLOAT` (15 significant digits).

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).
    header : sequence of str
        Column names.
    rows : iterable of sequence
        One sequence of cells per row.

    Returns
    -------
    Path
        ``target``.
    """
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

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    stem : str or Path
        Path without extension.
    formats : sequence of str
        File extensions, one file each.
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    list of Path
        The files written.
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
    """Write an ``xarray.Dataset`` to NetCDF-4 (h5netcdf engine) atomically.

    Parameters
    ----------
    target : str or Path
        The file to write (its folder is created).
    dataset : xarray.Dataset
        The data.

    Returns
    -------
    Path
        ``target``.
    """
    with atomic_path(target) as tmp:
        dataset.to_netcdf(tmp, engine="h5netcdf")
    return Path(target)
