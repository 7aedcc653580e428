"""Campbell diagram of the NREL 5MW blade, 31 speeds x 8 modes: rotbeam against
``pybmodes.campbell.campbell_sweep`` (the deck as shipped, 20 elements), in one run.

Run: python benchmarks/bench_campbell.py [--repeat 3]

Discretisation errors are each tool's against its own converged solution at 0, 6.05
and 12.1 rpm: rotbeam's on a mesh 8x finer; pyBmodes' Richardson-extrapolated from
station-aligned meshes (4 and 8 elements per station interval, see
tests/data/make_pybmodes_reference.py).
"""

from __future__ import annotations

import argparse
import importlib.util
import warnings
from pathlib import Path

import numpy as np
from _timing import median_time

from rotbeam.blade import load_blade
from rotbeam.modes.campbell import campbell
from rotbeam.modes.fem import Discretisation
from rotbeam.modes.rotating import BladeSolver

ROOT = Path(__file__).resolve().parents[1]
CHECK = (0, 15, 30)  # indices of 0, 6.05 and 12.1 rpm in the sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    from pybmodes.campbell import campbell_sweep

    spec = importlib.util.spec_from_file_location(
        "make_ref", ROOT / "tests" / "data" / "make_pybmodes_reference.py"
    )
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    deck = make.deck_path("nrel5mw")
    blade = load_blade(deck, warn=False)
    rpm = np.linspace(0.0, 12.1, 31)
    mesh = Discretisation(max_element=1.0)  # a node on every station, one element between

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t_pb, pb = median_time(lambda: campbell_sweep(deck, rpm, n_blade_modes=8), args.repeat)
    t_rb, rb = median_time(
        lambda: campbell(blade, rpm, n_modes=8, discretisation=mesh), args.repeat
    )
    t_rb_default, _ = median_time(lambda: campbell(blade, rpm, n_modes=8), args.repeat)

    fine = BladeSolver(blade, Discretisation(max_element=1.0, refine=8))
    make.N_MODES = 8
    err_rb, err_pb = [], []
    for j in CHECK:
        ref_rb = fine.modes(float(rpm[j]), 8).frequencies_hz
        err_rb.append(np.abs(rb.frequencies_hz[:, j] / ref_rb - 1.0))
        f4 = make.run("nrel5mw", float(rpm[j]), 4)[0]
        f8 = make.run("nrel5mw", float(rpm[j]), 8)[0]
        ref_pb = (4.0 * f8 - f4) / 3.0
        err_pb.append(np.abs(np.asarray(pb.frequencies)[j, :8] / ref_pb - 1.0))
    err_rb, err_pb = np.max(err_rb), np.max(err_pb)

    print(f"NREL 5MW blade, {rpm.size} speeds x 8 modes")
    print(f"  labels (rotbeam):  {', '.join(rb.labels)}")
    print(f"  labels (pyBmodes): {', '.join(pb.labels[:8])}")
    print(
        f"  pybmodes.campbell_sweep (20 elements): {t_pb * 1e3:8.1f} ms, "
        f"max discretisation error {err_pb:.2e}"
    )
    print(
        f"  rotbeam.modes.campbell ({rb.options['elements']} elements, "
        f"{rb.full_solves} full solves): "
        f"{t_rb * 1e3:8.1f} ms, max discretisation error {err_rb:.2e} "
        f"(reduced basis check {rb.reduction_error:.1e})"
    )
    print(f"  rotbeam.modes.campbell (default mesh): {t_rb_default * 1e3:8.1f} ms")
    print(f"  speed-up: {t_pb / t_rb:.1f}x with {err_pb / err_rb:.0f}x smaller error")


if __name__ == "__main__":
    main()
