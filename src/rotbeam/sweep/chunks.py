"""Chunk planning and the per-chunk computation every backend runs.

Each quantity's grid is flattened in C order over its dimensions (beam axes first),
and cut into contiguous ranges of at most ``chunk_size`` flat indices. The plan
depends on the specification only -- never on the backend or the worker count -- so
every backend computes exactly the same chunks and the results agree bit for bit.

Inside a chunk, consecutive points with the same beam-axis indices (model, mode,
hub radius, hub mass) form a group: the model (and its cached coefficients) is
built once per group and the quantity's kernel gets the group's points as arrays.
"""

from __future__ import annotations

import itertools
import logging
import math
from dataclasses import dataclass

import numpy as np

from ..blade.description import Blade
from ..models.single import HubBeamModel, hub_beam_model
from .quantities import QUANTITIES, kernel_of
from .spec import BEAM_AXES, SweepSpec

__all__ = ["Chunk", "ChunkTask", "compute_chunk", "empty_arrays", "plan"]

log = logging.getLogger(__name__)


@dataclass(frozen=True, order=True)
class Chunk:
    """Flat indices ``[start, stop)`` of one quantity's grid.

    Parameters
    ----------
    quantity : str
        Quantity name.
    start : int
        First flat index (C order over the quantity's dims).
    stop : int
        One past the last.
    """

    quantity: str
    start: int
    stop: int

    @property
    def id(self) -> str:
        """Stable name, sortable in plan order within a quantity (part file stem)."""
        return f"{self.quantity}-{self.start:012d}"

    @property
    def size(self) -> int:
        return self.stop - self.start


@dataclass(frozen=True)
class ChunkTask:
    """What a worker needs: the specification and the chunk (small, picklable)."""

    spec: SweepSpec
    chunk: Chunk


def plan(spec: SweepSpec) -> tuple[Chunk, ...]:
    """All chunks of the sweep, quantity by quantity in specification order.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.

    Returns
    -------
    tuple of Chunk
        Contiguous chunks of each quantity's ``chunk_size`` points (the last shorter).
    """
    chunks = []
    for req in spec.quantities:
        n = math.prod(spec.shape(req.name))
        chunks += [
            Chunk(req.name, s, min(s + req.chunk_size, n)) for s in range(0, n, req.chunk_size)
        ]
    return tuple(chunks)


def variable_names(spec: SweepSpec, quantity: str) -> tuple[str, ...]:
    """Value variables and then the status variable of ``quantity``."""
    q = QUANTITIES[quantity]
    return tuple(var.name for var in q.variables) + (q.status,)


def empty_arrays(spec: SweepSpec, quantity: str, n: int) -> dict[str, np.ndarray]:
    """NaN value arrays and zero status arrays of length ``n``."""
    q = QUANTITIES[quantity]
    out = {var.name: np.full(n, np.nan) for var in q.variables}
    out[q.status] = np.zeros(n, np.int8)
    return out


def compute_chunk(task: ChunkTask) -> dict[str, np.ndarray]:
    """Compute one chunk: ``{variable: 1-D array of chunk.size}`` (module-level, so any
    backend can pickle it)."""
    spec, chunk = task.spec, task.chunk
    q = QUANTITIES[chunk.quantity]
    kernel = kernel_of(q)
    options = spec.quantity(chunk.quantity).option_dict()
    dims = spec.dims(chunk.quantity)
    shape = spec.shape(chunk.quantity)
    index = np.unravel_index(np.arange(chunk.start, chunk.stop), shape)
    values = {d: spec.axis(d).array() for d in dims}
    outer = [i for i, d in enumerate(dims) if d in BEAM_AXES]
    inner = [i for i, d in enumerate(dims) if d not in BEAM_AXES]
    if outer:
        key = np.ravel_multi_index(tuple(index[i] for i in outer), tuple(shape[i] for i in outer))
        cuts = np.flatnonzero(np.diff(key)) + 1
    else:  # pragma: no cover - every quantity has beam axes
        cuts = np.array([], int)
    bounds = np.concatenate([[0], cuts, [chunk.size]])
    out = empty_arrays(spec, chunk.quantity, chunk.size)
    for lo, hi in itertools.pairwise(bounds):
        at = {dims[i]: values[dims[i]][index[i][lo]] for i in outer}
        model: Blade | HubBeamModel
        if q.subject == "blade":  # blade quantities: the kernel gets the varied blade
            model = spec.blade_for(at.get("pitch"), at.get("stiffness_scale"), at.get("mass_scale"))
        else:
            beam = spec.beam_for(at.get(spec.radius_axis), at.get("hub_mass"))
            model = hub_beam_model(str(at.get("model", "PM")), int(at.get("mode", 1)), beam)
        points = {dims[i]: values[dims[i]][index[i][lo:hi]] for i in inner}
        result = kernel(model, points, options)
        for name, arr in result.items():
            out[name][lo:hi] = arr
    _enforce_status(q, out)
    return out


def _enforce_status(q, out: dict[str, np.ndarray]) -> None:
    """NaN exactly where the status carries no value (the dataset's contract)."""
    valued = np.isin(out[q.status], [q.statuses.index(s) for s in q.valued])
    for var in q.variables:
        arr = out[var.name]
        bad = ~valued & ~np.isnan(arr)
        if bad.any():
            arr[bad] = np.nan
        missing = valued & np.isnan(arr)
        if missing.any():
            log.warning(
                "%s: %d point(s) with status %s but no %s",
                q.name,
                int(missing.sum()),
                "/".join(sorted(q.valued)),
                var.name,
            )
