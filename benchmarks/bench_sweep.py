"""Sweep throughput: ``python benchmarks/bench_sweep.py``.

1. A sweep of 10^6 exact nonlinear frequencies (eq. 38) on two cores, end to end:
   plan, compute (local processes), commit every chunk, assemble, write NetCDF.
   Target: under 30 s. Also the serial time, for the speed-up.
2. The overhead of the Dask backend (a LocalCluster of 2 single-threaded worker
   processes) over the local process backend (2 workers) on a spin-up sweep, both
   end to end through the same commit path and measured in the same run, after a
   warm-up that loads the compiled kernels in every worker. Target: under 20 %.
   The issue asks for 10^5 spin-up points; the default here is 10^4 (about 2 x 15 s
   on two cores with 0.5 s simulations) -- pass ``--spinup-points 100000`` for the
   full count (about 10 x longer). The count used is printed.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from rotbeam.sweep import DaskBackend, ProcessBackend, SerialBackend, SweepSpec, run_sweep


def exact_spec(points: int) -> SweepSpec:
    """models x modes x speeds x amplitudes ~ ``points``."""
    n_amp = 250
    n_speed = max(1, round(points / (4 * 2 * n_amp)))
    return SweepSpec.from_mapping(
        {
            "axes": {
                "model": ["PM", "KM", "KPM", "CM"],
                "mode": [1, 2],
                "speed_ratio": {"start": 0.0, "stop": 2.0, "num": n_speed},
                "amplitude": {"start": 0.0, "stop": 0.3, "num": n_amp},
            },
            "quantities": {"nonlinear_frequency": {}},
        }
    )


def spinup_spec(points: int, duration: float, chunk_size: int | None = None) -> SweepSpec:
    """2 models x 10 hub masses x speeds ~ ``points`` spin-ups of ``duration`` s."""
    n_speed = max(1, round(points / 20))
    options = {"duration": duration} | ({"chunk_size": chunk_size} if chunk_size else {})
    return SweepSpec.from_mapping(
        {
            "axes": {
                "model": ["PM", "KM"],
                "hub_mass": [1.0 + 1.0 * i for i in range(10)],
                "speed_ratio": {"start": 0.05, "stop": 1.0, "num": n_speed},
            },
            "quantities": {"spin_up": options},
        }
    )


def timed(spec: SweepSpec, backend, folder: Path, name: str) -> float:
    out = folder / f"{name}.nc"
    t0 = time.perf_counter()
    outcome = run_sweep(spec, out, backend=backend, force=True)
    elapsed = time.perf_counter() - t0
    assert outcome.complete
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--exact-points", type=int, default=10**6)
    parser.add_argument("--spinup-points", type=int, default=10**4)
    parser.add_argument(
        "--duration", type=float, default=0.5, help="simulated time per spin-up (s)"
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument(
        "--spinup-chunk",
        type=int,
        default=128,
        help="spin-up points per task (about 0.5 s of work at 0.5 s runs)",
    )
    parser.add_argument("--skip-serial", action="store_true")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        spec = exact_spec(args.exact_points)
        n = spec.n_points()
        chunks = math.ceil(n / spec.quantity("nonlinear_frequency").chunk_size)
        print(f"exact frequency sweep: {n} points, {chunks} chunks")
        with ProcessBackend(args.workers) as backend:
            timed(exact_spec(8000), backend, folder, "warm")
            t_proc = timed(spec, backend, folder, "exact_proc")
        print(
            f"  local processes ({args.workers}): {t_proc:7.2f} s "
            f"({n / t_proc:,.0f} points/s; target < 30 s: "
            f"{'met' if t_proc < 30 else 'NOT met'})"
        )
        if not args.skip_serial:
            t_ser = timed(spec, SerialBackend(), folder, "exact_serial")
            print(f"  serial:              {t_ser:7.2f} s (speed-up {t_ser / t_proc:.2f}x)")

        spec = spinup_spec(args.spinup_points, args.duration, chunk_size=args.spinup_chunk)
        n = spec.n_points()
        warm = spinup_spec(40, args.duration, chunk_size=1)  # loads the kernels everywhere
        print(
            f"spin-up sweep: {n} points in chunks of {args.spinup_chunk} "
            f"({args.duration:g} s simulations; issue target "
            f"count 100000{', scaled down' if n < 100000 else ''})"
        )
        t_local = t_dask = math.inf
        for _ in range(args.repeats):  # alternate, best of each: less load noise
            # One backend alive at a time (a live Dask cluster slows forked workers).
            with ProcessBackend(args.workers) as local:
                timed(warm, local, folder, "warm_proc")
                t_local = min(t_local, timed(spec, local, folder, "spin_proc"))
            with DaskBackend(local_workers=args.workers) as dask:
                timed(warm, dask, folder, "warm_dask")
                t_dask = min(t_dask, timed(spec, dask, folder, "spin_dask"))
        print(
            f"  local processes ({args.workers}): {t_local:7.2f} s ({n / t_local:,.0f} points/s)"
            f", best of {args.repeats}"
        )
        overhead = t_dask / t_local - 1.0
        print(f"  dask LocalCluster ({args.workers}): {t_dask:7.2f} s ({n / t_dask:,.0f} points/s)")
        print(
            f"  dask / local = {t_dask / t_local:.3f} (overhead {100 * overhead:+.1f} %; "
            f"target < 20 %: {'met' if overhead < 0.2 else 'NOT met'})"
        )


if __name__ == "__main__":
    main()
