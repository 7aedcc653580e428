"""Linear frequencies with many modes: what a linear analysis computes, against all tensors.

Run: ``python benchmarks/bench_linear.py [--modes 40] [--repeat 3]``. Prints, for the KM
model of Table 2 with ``--modes`` cantilever modes and 21 speeds, the time and peak
traced memory of

1. ``multimode_linear_frequencies`` from scratch (coefficient cache cleared): the
   quadratic tensors only, the quartic ones never read;
2. the same model with every tensor computed (what every N-mode analysis needed before
   the quartic tensors were computed on first use), as the baseline;

and checks that both give the same frequencies.
"""

from __future__ import annotations

import argparse
import tracemalloc

import numpy as np
from _timing import median_time

from rotbeam.coefficients.tensors import multimode_coefficients
from rotbeam.models.linear import multimode_linear_frequencies


def _linear(n: int, speeds: np.ndarray):
    multimode_coefficients.cache_clear()
    return multimode_linear_frequencies("KM", n, speeds)


def _everything(n: int, speeds: np.ndarray):
    multimode_coefficients.cache_clear()
    dict(multimode_coefficients(n).tensors)  # every tensor, quartic ones included
    return multimode_linear_frequencies("KM", n, speeds)


def _peak_mib(func) -> float:
    tracemalloc.start()
    func()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modes", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n, speeds = args.modes, np.linspace(0.0, 2.0, 21)
    t_lin, lin = median_time(lambda: _linear(n, speeds), args.repeat)
    t_all, full = median_time(lambda: _everything(n, speeds), args.repeat)
    m_lin = _peak_mib(lambda: _linear(n, speeds))
    m_all = _peak_mib(lambda: _everything(n, speeds))
    diff = float(np.max(np.abs(lin.frequency_squared_ratio - full.frequency_squared_ratio)))
    print(f"KM, {n} modes, {speeds.size} speeds (median of {args.repeat}):")
    print(f"  linear analysis (quadratic tensors) : {t_lin:7.3f} s  peak {m_lin:8.1f} MiB")
    print(f"  every tensor computed (baseline)    : {t_all:7.3f} s  peak {m_all:8.1f} MiB")
    print(
        f"  ratio baseline / linear: {t_all / t_lin:.1f}x time, {m_all / m_lin:.1f}x memory; "
        f"frequencies agree to {diff:.1e}"
    )


if __name__ == "__main__":
    main()
