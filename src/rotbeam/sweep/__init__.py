"""Parameter sweeps at scale: TOML specifications, labelled results, resumable runs.

The same specification runs serially, on local processes or on a Dask cluster::

    spec = load_spec("examples/sweep_design.toml")
    outcome = run_sweep(spec, "results.nc", backend=ProcessBackend(), resume=True)
    ds = open_results("results.nc")          # xarray.Dataset, named dims, units

* :mod:`.spec` - :class:`SweepSpec` and its TOML layout (validation names the key);
* :mod:`.quantities` - :data:`QUANTITIES`, the registry of computable quantities;
* :mod:`.chunks` - the backend-independent chunk plan and per-chunk computation;
* :mod:`.store` - chunk-by-chunk commit, resume and deterministic assembly;
* :mod:`.backends` - serial, local processes, Dask distributed;
* :mod:`.run` - :func:`run_sweep` (files, resumable) and :func:`compute_sweep` (memory).
"""

from __future__ import annotations

from .backends import DaskBackend, ProcessBackend, SerialBackend, make_backend
from .chunks import Chunk, plan
from .quantities import QUANTITIES, Quantity, Variable
from .run import StopRequest, SweepOutcome, compute_sweep, graceful_stop, run_sweep
from .spec import AXES, Axis, QuantityRequest, SweepSpec, load_spec
from .store import open_results, parts_dir

__all__ = [
    "AXES",
    "QUANTITIES",
    "Axis",
    "Chunk",
    "DaskBackend",
    "ProcessBackend",
    "Quantity",
    "QuantityRequest",
    "SerialBackend",
    "StopRequest",
    "SweepOutcome",
    "SweepSpec",
    "Variable",
    "compute_sweep",
    "graceful_stop",
    "load_spec",
    "make_backend",
    "open_results",
    "parts_dir",
    "plan",
    "run_sweep",
]
