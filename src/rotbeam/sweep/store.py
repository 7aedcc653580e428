"""Chunk-by-chunk commit, resume and deterministic assembly of a sweep's results.

Beside the output ``results.nc`` lives the folder ``results.nc.parts/``:

* ``manifest.json`` - the specification hash, the canonical specification, the chunk
  count and the rotbeam version that started the sweep;
* ``<quantity>-<start>.npz`` - one file per finished chunk (its arrays plus a
  ``__meta__`` record: run id, pid, host, backend, seconds, finish time), written
  atomically by the main process (:func:`rotbeam.io.atomic_path`), so a chunk is
  either committed whole or not at all -- also under SIGKILL.

A chunk is done iff its part file exists. The final file is assembled from the parts
in plan order with a fixed encoding and no time stamps (they live in the parts), so
an interrupted-and-resumed sweep writes the same bytes as an uninterrupted one. It
is written atomically; then the parts folder is removed (unless kept).
"""

from __future__ import annotations

import glob
import json
import logging
import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..io import atomic_path, write_json
from ..status import describe
from .chunks import Chunk, variable_names
from .quantities import QUANTITIES
from .spec import SweepSpec

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "PartStore",
    "assemble",
    "open_results",
    "parts_dir",
    "read_spec_hash",
    "write_dataset",
]

log = logging.getLogger(__name__)

MANIFEST = "manifest.json"


def parts_dir(out: str | Path) -> Path:
    """Folder of the per-chunk parts of a results file.

    Parameters
    ----------
    out : str or Path
        The results file.

    Returns
    -------
    Path
        ``results.nc`` -> ``results.nc.parts``.
    """
    out = Path(out)
    return out.with_name(out.name + ".parts")


def _version() -> str:
    from .. import __version__

    return __version__


@dataclass
class PartStore:
    """The parts folder of one sweep (see the module docstring)."""

    out: Path
    spec: SweepSpec

    @property
    def folder(self) -> Path:
        return parts_dir(self.out)

    def path(self, chunk: Chunk) -> Path:
        return self.folder / f"{chunk.id}.npz"

    # --- lifecycle ---------------------------------------------------------------------
    def prepare(self, chunks: tuple[Chunk, ...], *, resume: bool, force: bool) -> set[str]:
        """Check the output and the parts folder against the policy; return done ids.

        Policy: ``force`` discards earlier parts and overwrites the output. Otherwise
        an existing output or parts folder is an :class:`InputError` unless ``resume``;
        with ``resume``, parts of the same specification continue the sweep and an
        output of the same specification means it is complete (no chunk to do); a
        different specification is always refused.
        """
        h = self.spec.hash
        if self.out.suffix not in (".nc", ".zarr"):
            raise InputError(f"out: expected a .nc or .zarr file name, got {self.out}")
        if self.out.suffix == ".nc" and self.out.is_dir():
            raise InputError(f"out: {self.out} is a directory, not a results file")
        if force:
            self.discard()
        elif self.out.exists():
            other = read_spec_hash(self.out)
            if other != h:
                raise InputError(
                    f"{self.out}: exists and holds a different sweep (spec hash "
                    f"{other} != {h}); use --force to overwrite it or another "
                    "--out"
                )
            if not resume:
                raise InputError(
                    f"{self.out}: exists (the same sweep, complete); use "
                    "--resume to accept it or --force to recompute it"
                )
            self._remove_stale_outputs()
            return {c.id for c in chunks}
        elif self.folder.exists():
            manifest = self._manifest()
            if manifest.get("spec_hash") != h:
                raise InputError(
                    f"{self.folder}: holds parts of a different sweep (spec hash "
                    f"{manifest.get('spec_hash')} != {h}); use --force to "
                    "discard them or another --out"
                )
            if not resume:
                n = len(self._committed(chunks))
                raise InputError(
                    f"{self.folder}: {n} of {len(chunks)} chunks of this sweep "
                    "are already committed; rerun with --resume to continue or "
                    "--force to start over"
                )
        self.folder.mkdir(parents=True, exist_ok=True)
        if not (self.folder / MANIFEST).exists():
            write_json(
                self.folder / MANIFEST,
                {
                    "spec_hash": h,
                    "spec": json.loads(self.spec.canonical()),
                    "chunks": len(chunks),
                    "rotbeam_version": _version(),
                },
            )
        self._remove_stale_temporaries()
        self._remove_stale_outputs()
        return self._committed(chunks)

    def discard(self) -> None:
        """Remove the parts folder (only if it looks like one: a manifest or empty)."""
        f = self.folder
        if not f.exists():
            return
        if not (f / MANIFEST).exists() and any(f.iterdir()):
            raise InputError(f"{f}: not a rotbeam parts folder (no {MANIFEST}); remove it yourself")
        # the manifest goes last: a kill during the removal leaves a folder that is still
        # recognisably this sweep's, which the next run removes
        for entry in f.iterdir():
            if entry.name == MANIFEST:
                continue
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink(missing_ok=True)
        (f / MANIFEST).unlink(missing_ok=True)
        f.rmdir()

    def _manifest(self) -> dict[str, Any]:
        try:
            return json.loads((self.folder / MANIFEST).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return {}

    def _remove_stale_temporaries(self) -> None:
        for p in self.folder.glob(".*.part"):  # left by a SIGKILL during a write
            p.unlink(missing_ok=True)

    def _remove_stale_outputs(self) -> None:
        """Remove half-written outputs beside ``out`` (``.NAME.nc.XXXX.part`` files of
        :func:`~rotbeam.io.atomic_path`, ``.NAME.zarr.PID.part`` folders) left by a
        kill during the final write. The output is only ever written by the run that
        owns its parts folder, so none of them can belong to a live writer."""
        for p in self.out.parent.glob(f".{glob.escape(self.out.name)}.*.part"):
            log.info("removing stale temporary %s", p)
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
            else:
                p.unlink(missing_ok=True)

    def _committed(self, chunks: tuple[Chunk, ...]) -> set[str]:
        present = {p.stem for p in self.folder.glob("*.npz")} if self.folder.exists() else set()
        return {c.id for c in chunks if c.id in present}

    # --- commit and load ---------------------------------------------------------------
    def commit(self, chunk: Chunk, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        """Write one chunk's arrays atomically."""
        names = variable_names(self.spec, chunk.quantity)
        with atomic_path(self.path(chunk)) as tmp, open(tmp, "wb") as fh:
            # numpy's stub types **kwds like its allow_pickle keyword
            np.savez(
                fh,
                __meta__=np.array(json.dumps(meta)),
                **{n: np.ascontiguousarray(arrays[n]) for n in names},  # type: ignore[arg-type]
            )

    def load(self, chunk: Chunk) -> dict[str, np.ndarray]:
        with np.load(self.path(chunk), allow_pickle=False) as z:
            return {k: z[k] for k in z.files if k != "__meta__"}

    def meta(self, chunk: Chunk) -> dict[str, Any]:
        with np.load(self.path(chunk), allow_pickle=False) as z:
            return json.loads(str(z["__meta__"]))

    def finish(self, chunks: tuple[Chunk, ...], *, keep_parts: bool = False) -> Path:
        """Assemble the parts into the output (atomically), then drop the parts folder."""
        ds = assemble(self.spec, {c: self.load(c) for c in chunks})
        write_dataset(self.out, ds)
        if not keep_parts:
            shutil.rmtree(self.folder, ignore_errors=True)
        return self.out


def assemble(spec: SweepSpec, parts: dict[Chunk, dict[str, np.ndarray]]) -> xr.Dataset:
    """The results ``xarray.Dataset`` from every chunk's arrays (deterministic)."""
    import xarray as xr

    coords = {}
    for axis in spec.axes:
        info = axis.info
        coords[axis.name] = (
            axis.name,
            axis.array(),
            {"units": info.units, "long_name": info.long_name},
        )
    data: dict[str, tuple[Any, ...]] = {}
    for req in spec.quantities:
        q = QUANTITIES[req.name]
        dims, shape = spec.dims(req.name), spec.shape(req.name)
        n = math.prod(shape)
        flat = {var.name: np.full(n, np.nan) for var in q.variables}
        flat[q.status] = np.zeros(n, np.int8)
        filled = np.zeros(n, bool)
        for chunk in sorted(c for c in parts if c.quantity == req.name):
            for name, arr in parts[chunk].items():
                flat[name][chunk.start : chunk.stop] = arr
            filled[chunk.start : chunk.stop] = True
        if not filled.all():
            raise RuntimeError(f"{req.name}: {int((~filled).sum())} point(s) missing")
        for var in q.variables:
            data[var.name] = (
                dims,
                flat[var.name].reshape(shape),
                {
                    "units": var.units,
                    "long_name": var.long_name,
                    "quantity": req.name,
                    "status_variable": q.status,
                },
            )
        data[q.status] = (
            dims,
            flat[q.status].reshape(shape),
            {
                "long_name": f"status of {req.name}",
                "quantity": req.name,
                "flag_values": np.arange(len(q.statuses), dtype=np.int8),
                "flag_meanings": " ".join(q.statuses),
                "valued_flags": " ".join(s for s in q.statuses if s in q.valued),
                "flag_descriptions": "; ".join(f"{s}: {describe(s)}" for s in q.statuses),
            },
        )
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "title": "rotbeam parameter sweep",
            "rotbeam_version": _version(),
            "sweep_spec": spec.canonical(),
            "sweep_spec_hash": spec.hash,
        },
    )


def _encoding(ds) -> dict[str, dict]:
    enc = {}
    for name, var in ds.variables.items():
        if var.dtype.kind == "f":
            enc[name] = {"_FillValue": np.nan if name in ds.data_vars else None}
        elif var.dtype.kind in "iu":
            enc[name] = {"_FillValue": None}
    return enc


def write_dataset(path: str | Path, ds) -> Path:
    """Write NetCDF-4 (h5netcdf, atomically) or Zarr (``.zarr``, needs ``zarr``)."""
    path = Path(path)
    if path.suffix == ".zarr":
        try:
            import zarr  # noqa: F401
        except ImportError:
            raise InputError(
                f"{path}: writing Zarr needs the zarr package (pip install "
                "zarr); use a .nc output instead"
            ) from None
        tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
        shutil.rmtree(tmp, ignore_errors=True)
        ds.to_zarr(tmp, mode="w", encoding=_encoding(ds))
        if path.exists():
            shutil.rmtree(path)
        os.replace(tmp, path)
        return path
    for var in ds.variables.values():
        var.encoding.clear()
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf", encoding=_encoding(ds))
    return path


def read_spec_hash(path: str | Path) -> str | None:
    """The ``sweep_spec_hash`` attribute of a results file (``None`` if unreadable)."""
    import xarray as xr

    path = Path(path)
    try:
        if path.suffix == ".zarr":
            ds = xr.open_zarr(path)
        else:
            ds = xr.open_dataset(path, engine="h5netcdf")
        with ds:
            return ds.attrs.get("sweep_spec_hash")
    except Exception:  # noqa: BLE001 - any unreadable file is "not ours"
        return None


def open_results(path: str | Path) -> xr.Dataset:
    """Open a results file written by a sweep (loaded into memory, file closed).

    Parameters
    ----------
    path : str or Path
        A ``.nc`` (NetCDF-4) or ``.zarr`` file of :func:`rotbeam.sweep.run_sweep`.

    Returns
    -------
    xarray.Dataset
        The labelled results (one variable per value and status, axes as coordinates).
    """
    import xarray as xr

    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such results file")
    try:
        if path.suffix == ".zarr":
            return xr.open_zarr(path).load()
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        reason = " ".join(str(exc).split())  # HDF5 messages span several lines
        raise InputError(f"{path}: not a readable results file ({reason})") from None
