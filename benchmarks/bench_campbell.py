"""Campbell diagrams, rotbeam against ``pybmodes.campbell.campbell_sweep``, in one run.

1. The NREL 5MW blade (bending; no offsets), 31 speeds x 8 modes, pyBmodes on the deck
   as shipped (20 elements).
2. NREL's certification blade (BModes' Test01: mass- and shear-centre offsets, twist and
   stretch coupled to bending), 31 speeds from 0 to 60 rpm x 10 modes, at <= 1e-5
   discretisation error; pyBmodes on station-aligned meshes of 8, 16 and 32 elements
   per station interval (its element converges as k^-2).

Run: python benchmarks/bench_campbell.py [--repeat 3] [--skip-fine]

Discretisation errors are each tool's against its own converged solution: rotbeam's on a
mesh 8x (16x) finer; pyBmodes' Richardson-extrapolated from station-aligned meshes (the
NREL 5MW: 4 and 8 elements per interval, tests/data/make_pybmodes_reference.py; Test01:
16 and 32, tests/data/bmodes_reference.json, at 0 and 60 rpm).

The coupled case times rotbeam.modes.campbell itself, and beside it the solver with the
reduced sweep alone (full solves at the ends of the range and at the check speed farthest
in Omega^2, Rayleigh-Ritz on their modes, MAC tracking in the M-orthonormal reduced
coordinates; no crossings, margins or shares): the share of the diagram's own work.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import time
import warnings
from pathlib import Path

import numpy as np
from _timing import median_time

from rotbeam.blade import load_blade
from rotbeam.modes.campbell import campbell
from rotbeam.modes.fem import Discretisation
from rotbeam.modes.mac import track
from rotbeam.modes.rotating import RPM, BladeSolver

ROOT = Path(__file__).resolve().parents[1]
CHECK = (0, 15, 30)  # indices of 0, 6.05 and 12.1 rpm in the sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--skip-fine", action="store_true", help="leave out pyBmodes at 32 per interval (~1 min)"
    )
    args = parser.parse_args()
    bending(args)
    coupled(args)


def bending(args: argparse.Namespace) -> None:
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


def coupled_sweep(solver: BladeSolver, rpm: np.ndarray, n: int, tolerance: float = 1e-9):
    """Frequencies (mode, speed) in Hz and the number of full solves."""
    mat = solver.matrices
    count = min(n + 8, mat.size)
    vectors, speeds = [], []
    # the matrices are banded: project with their sparse forms
    m_s, k_s = mat.sparse("mass"), mat.sparse("stiffness")
    c_s = mat.sparse("geometric") - mat.sparse("softening")

    def add(r: float):
        lam, x = solver.eigen(r, count)
        vectors.append(x)
        speeds.append(r)
        b = np.concatenate(vectors).T
        g, u = np.linalg.eigh(b.T @ (m_s @ b))
        keep = g > 1e-12 * g.max()
        basis = b @ (u[:, keep] / np.sqrt(g[keep]))
        return lam, basis.T @ (k_s @ basis), basis.T @ (c_s @ basis)

    add(float(rpm[0]))
    _, k0, k2 = add(float(rpm[-1]))
    while len(speeds) < 8:
        gap = np.min(np.abs(rpm[:, None] ** 2 - np.array(speeds) ** 2), axis=1)
        check = float(rpm[int(np.argmax(gap))])
        approx = np.linalg.eigvalsh(k0 + (check * RPM) ** 2 * k2)[: n + 4]
        exact, k0, k2 = add(check)
        if np.max(np.abs(np.sqrt(approx / exact[: n + 4]) - 1.0)) <= tolerance:
            break
    lam, y = np.linalg.eigh(k0[None] + ((rpm * RPM) ** 2)[:, None, None] * k2[None])
    y = np.swapaxes(y[:, :, : n + 4], 1, 2)  # (speed, mode, reduced): M-orthonormal
    order = np.arange(n)
    freq = np.empty((n, rpm.size))
    for j in range(rpm.size):
        if j:
            order, _ = track(y[j - 1][order], y[j])  # identity weight: reduced coordinates
        freq[:, j] = np.sqrt(np.maximum(lam[j, order], 0.0)) / (2 * np.pi)
    return freq, len(speeds)


def _pybmodes_test01(deck: Path, rpm: np.ndarray, split: int) -> tuple[float, np.ndarray]:
    from pybmodes.campbell import campbell_sweep
    from pybmodes.io.sec_props import read_sec_props
    from pybmodes.models.blade import RotatingBlade

    model = RotatingBlade(deck)
    bmi = model._bmi
    span = np.unique(np.asarray(read_sec_props(bmi.resolve_sec_props_path()).span_loc, float))
    nodes = np.concatenate(
        [np.linspace(a, b, split, endpoint=False) for a, b in zip(span[:-1], span[1:])] + [[1.0]]
    )
    bmi.el_loc, bmi.n_elements = nodes, nodes.size - 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        result = campbell_sweep(model, rpm, n_blade_modes=10)
        elapsed = time.perf_counter() - t0
    return elapsed, np.asarray(result.frequencies)[:, :10]


def coupled(args: argparse.Namespace) -> None:
    deck = ROOT / "tests" / "data" / "bmodes" / "Test01_nonunif_blade.bmi"
    blade = load_blade(deck, warn=False)
    rpm = np.linspace(0.0, 60.0, 31)
    mesh = Discretisation(grading=1.5)
    n = 10

    def run():
        solver = BladeSolver(blade, mesh)
        return solver, *coupled_sweep(solver, rpm, n)

    t_sweep, (solver, freq, solves) = median_time(run, args.repeat)
    t_rb, result = median_time(
        lambda: campbell(blade, rpm, n_modes=n, discretisation=mesh), args.repeat
    )
    check = (0, 15, 30)
    fine = BladeSolver(blade, Discretisation(max_element=1.0, refine=16))
    exact = {j: fine.modes(float(rpm[j]), n).frequencies_hz for j in check}

    def error(f: np.ndarray) -> float:
        return max(float(np.max(np.abs(np.sort(f[:, j]) / exact[j] - 1))) for j in check)

    err_sweep, err_rb = error(freq), error(result.frequencies_hz)
    reference = json.loads(
        (ROOT / "tests" / "data" / "bmodes_reference.json").read_text(encoding="utf-8")
    )["cases"]
    converged = {
        0: np.array(reference["test01_0rpm"]["frequencies_hz"][:n]),
        30: np.array(reference["test01_60rpm"]["frequencies_hz"][:n]),
    }
    print(
        f"NREL certification blade (Test01, offsets, twist and stretch coupled), {rpm.size} "
        f"speeds x {n} modes"
    )
    print(f"  families (rotbeam): {', '.join(solver.families)}")
    print(f"  labels (rotbeam): {', '.join(result.labels)}")
    print(
        f"  rotbeam.modes.campbell ({result.options['elements']} elements, "
        f"{solver.matrices.size} unknowns, {result.full_solves} full solves, status "
        f"{result.status}): {t_rb * 1e3:8.1f} ms, max discretisation error {err_rb:.1e}"
    )
    print(
        f"  rotbeam solver + reduced sweep alone ({solves} full solves, no crossings or "
        f"margins): {t_sweep * 1e3:8.1f} ms, max discretisation error {err_sweep:.1e}"
    )
    splits = (8, 16) if args.skip_fine else (8, 16, 32)
    for k in splits:
        t_pb, f_pb = _pybmodes_test01(deck, rpm, k)
        err = max(np.max(np.abs(f_pb[j] / converged[j] - 1)) for j in converged)
        print(
            f"  pyBmodes ({k} per interval): {t_pb * 1e3:9.1f} ms, max discretisation error "
            f"{err:.1e}, {t_pb / t_rb:7.0f}x rotbeam's time"
        )


if __name__ == "__main__":
    main()
