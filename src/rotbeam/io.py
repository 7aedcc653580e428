"""Safe output: an interrupted run never leaves a half-written file or a mixed folder.

Every writer goes through :func:`atomic_path`: write to a temporary file in the
target's folder, flush it to disk, then ``os.replace`` it onto the target.

A study that writes a whole folder (``rotbeam paper``, ``rotbeam blade``) goes through
:func:`check_output_folder` (refuse a non-empty folder unless forced, before any work)
and :func:`staged_folder` (write into a hidden staging folder beside the target, then
swap it in), so a finished run's folder holds exactly the files its ``summary.json``
lists (:func:`manifest`) and an interrupted one leaves the earlier content untouched.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import json
import logging
import math
import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "atomic_path",
    "check_output_folder",
    "is_rotbeam_output",
    "json_text",
    "jsonable",
    "manifest",
    "save_figure",
    "staged_folder",
    "write_csv",
    "write_json",
    "write_netcdf",
    "write_text",
]

log = logging.getLogger(__name__)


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


def manifest(root: Path) -> list[dict[str, Any]]:
    """``[{"path", "bytes", "sha256"}]`` of every file under ``root`` (sorted, hidden
    files left out).

    Parameters
    ----------
    root : Path
        The folder.

    Returns
    -------
    list of dict
        One record per file, its path relative to ``root`` with forward slashes.
    """
    out = []
    for p in sorted(Path(root).rglob("*")):
        if p.is_file() and not p.name.startswith("."):
            out.append(
                {
                    "path": p.relative_to(root).as_posix(),
                    "bytes": p.stat().st_size,
                    "sha256": hashlib.sha256(p.read_bytes()).hexdigest(),
                }
            )
    return out


def is_rotbeam_output(folder: Path) -> bool:
    """Whether ``folder`` holds a study rotbeam wrote (its ``summary.json`` says so).

    Parameters
    ----------
    folder : Path
        The folder.

    Returns
    -------
    bool
        ``summary.json``'s ``generator`` starts with ``"rotbeam "``.
    """
    try:
        data = json.loads((Path(folder) / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    generator = data.get("generator") if isinstance(data, dict) else None
    return isinstance(generator, str) and generator.startswith("rotbeam ")


def check_output_folder(out: Path, *, force: bool, resumable: Sequence[str] = ()) -> None:
    """Refuse an output folder that would lose data, before any work is done.

    Parameters
    ----------
    out : Path
        The output folder.
    force : bool
        Accept a non-empty folder (``--force``).
    resumable : sequence of str
        File names an interrupted run of the same study leaves for its rerun to resume
        (a folder holding only these is accepted without ``force``).

    Raises
    ------
    InputError
        If ``out`` is a file, or a non-empty folder and not ``force``.
    """
    from .errors import InputError

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"out: {out} exists and is not a folder")
    if out.is_dir() and not force:
        content = {p.name for p in out.iterdir()}
        if content and not content <= set(resumable):
            what = "an earlier rotbeam output" if is_rotbeam_output(out) else "files"
            raise InputError(
                f"out: {out} is not empty (it holds {what}); pass --force to replace it"
            )


def _publish_modes(root: Path) -> None:
    """Give ``root`` and its content the usual modes (temporary files are created 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    for p in [root, *root.rglob("*")]:
        os.chmod(p, (0o777 if p.is_dir() else 0o666) & ~umask)


def _install(staging: Path, out: Path, keep: Sequence[str]) -> None:
    """Move the finished ``staging`` folder onto ``out``."""
    _publish_modes(staging)
    if not out.exists():
        os.replace(staging, out)
        return
    names = {p.name for p in out.iterdir()}
    if not names or names <= set(keep) or is_rotbeam_output(out):
        trash = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
        os.replace(out, trash / out.name)
        os.replace(staging, out)
        shutil.rmtree(trash, ignore_errors=True)
        return
    # A folder of the user's own files, replaced on request (--force): ours only.
    log.warning("%s holds files rotbeam did not write; they are kept", out)
    for src in sorted(staging.rglob("*")):
        if src.is_file():
            dst = out / src.relative_to(staging)
            dst.parent.mkdir(parents=True, exist_ok=True)
            os.replace(src, dst)
    shutil.rmtree(staging, ignore_errors=True)


@contextlib.contextmanager
def staged_folder(out: str | Path, *, keep: Sequence[str] = ()) -> Iterator[Path]:
    """Yield a staging folder beside ``out``; on success it replaces ``out``.

    ``out`` is replaced whole when it is absent, empty, holds only ``keep`` files or is
    an earlier rotbeam output; a folder of other files (accepted by
    :func:`check_output_folder` with ``force``) keeps them and gets rotbeam's files
    added. If the block raises, the staging folder is removed and ``out`` is untouched.

    Parameters
    ----------
    out : str or Path
        The output folder.
    keep : sequence of str
        Names of files a rerun resumes from (see :func:`check_output_folder`).

    Yields
    ------
    Path
        The staging folder (``.NAME.partial-XXXX`` beside ``out``).
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-", dir=out.parent))
    try:
        yield staging
        _install(staging, out, keep)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
