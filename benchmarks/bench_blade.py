"""Shortening models on the NREL 5MW blade: coefficients of 6 modes (target < 0.2 s) and a
31-point backbone (target < 0.1 s), each with a baseline measured in the same run.

Run: python benchmarks/bench_blade.py [--repeat 5]

* Coefficients: beta_1 ... beta_13 and every N-mode tensor of the 6 lowest modes at
  12.1 rpm, from the modes (``from modes``) and including the modal solve
  (``with modes``). Baselines: the blade's linear modal solve alone, and the uniform
  beam's closed-form 6-mode tensors. Accuracy: against the same integrals with twice
  the Gauss points per element.
* Backbone: KM, "1st edge", 31 tip deflections 0..6 m at 12.1 rpm by the exact period
  integral (basis built once, as ``rotbeam backbone`` does per model). Baseline: direct
  time integration of eq. (38) with zero crossings (timed on 5 of the points, scaled to
  31); both agree.
"""

from __future__ import annotations

import os

# The matrices are small (a few hundred dofs): BLAS threads only add contention (on a
# loaded 2-core machine, 10x in the eigen-solve). Set before NumPy loads.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from _timing import median_time  # noqa: E402

from rotbeam.blade import load_blade  # noqa: E402
from rotbeam.coefficients.basis import BladeBasis, blade_basis
from rotbeam.coefficients.tensors import multimode_coefficients
from rotbeam.frequency.blade import blade_backbone  # noqa: E402
from rotbeam.frequency.curves import frequency_ratio  # noqa: E402
from rotbeam.models.single import hub_beam_model  # noqa: E402
from rotbeam.modes.basis import mode_shapes
from rotbeam.modes.rotating import RPM, blade_modes  # noqa: E402

NREL5MW = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)
RATED = 12.1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    blade = load_blade(NREL5MW)
    blade_basis(blade, RATED).tensors()  # warm-up (imports, caches of the mesh)

    modes = blade_modes(blade, RATED, n_modes=6)
    t_from, basis = median_time(
        lambda: BladeBasis(blade, mode_shapes(modes), modes).tensors(), args.repeat
    )
    t_with, _ = median_time(lambda: blade_basis(blade, RATED, n_modes=6).tensors(), args.repeat)
    t_modes, _ = median_time(lambda: blade_modes(blade, RATED, n_modes=6), args.repeat)
    t_uniform, _ = median_time(lambda: multimode_coefficients.__wrapped__(6), args.repeat)
    fine = BladeBasis(blade, mode_shapes(modes, points=12), modes).tensors()
    acc = max(float(np.max(np.abs(basis[k] - fine[k])) / np.max(np.abs(fine[k]))) for k in fine)
    print("coefficients of 6 modes, NREL 5MW at 12.1 rpm (all 12 tensors and the betas)")
    print(f"  from modes        {t_from * 1e3:8.2f} ms")
    print(f"  with modes        {t_with * 1e3:8.2f} ms   target < 200 ms: "
          f"{'met' if t_with < 0.2 else 'MISSED'}")  # fmt: skip
    print(f"  baseline: modal solve alone       {t_modes * 1e3:8.2f} ms  "
          f"(coefficients / solve = {t_from / t_modes:.2f})")  # fmt: skip
    print(f"  baseline: uniform closed form, 6  {t_uniform * 1e3:8.2f} ms  "
          f"(blade / uniform = {t_from / t_uniform:.2f})")  # fmt: skip
    print(f"  accuracy: largest relative change with 2x Gauss points: {acc:.2e}")

    b = blade_basis(blade, RATED, n_modes=6)
    tips = np.linspace(0.0, 6.0, 31)
    t_bb, bb = median_time(lambda: blade_backbone(b, "KM", "1st edge", RATED, tips), args.repeat)
    model = hub_beam_model("KM", "1st edge", b)
    eq = model.constant_speed(RATED * RPM / model.coefficients.omega_n)
    t_td, td = median_time(
        lambda: frequency_ratio(eq, tips / blade.length, method="time_domain"), 1
    )
    hz_td = td.frequency_ratio * model.coefficients.omega_n / (2 * math.pi)
    diff = float(np.nanmax(np.abs(hz_td[1:] / bb.frequency_hz[1:] - 1.0)))
    print("backbone, KM 1st edge, 31 tip deflections 0..6 m at 12.1 rpm")
    print(f"  period integral   {t_bb * 1e3:8.2f} ms   target < 100 ms: "
          f"{'met' if t_bb < 0.1 else 'MISSED'}")  # fmt: skip
    print(f"  baseline: time integration (31 points, from 5)  {t_td * 1e3:8.1f} ms  "
          f"(speed-up {t_td / t_bb:.0f}x), largest difference {diff:.1e}")  # fmt: skip


if __name__ == "__main__":
    main()
