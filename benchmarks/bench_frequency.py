"""Exact nonlinear frequency of eq. (38): 10^5 (Omega, A) points, vectorised, against a
scalar scipy.integrate.quad loop of the same period integral on the same points.

Run: python benchmarks/bench_frequency.py [--points 100000] [--quad-points 5000]
The quad loop runs on the first --quad-points points (all of them with --quad-points 0)
and its time is scaled per point; both results are compared point by point.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import quad

from rotbeam import constant_speed_equation
from rotbeam.frequency import period_integral_frequency


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--quad-points", type=int, default=5000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    eq = constant_speed_equation("KPM", 2)
    omega = rng.uniform(0.0, 2.0, args.points)
    amp = rng.uniform(0.0, 0.3, args.points)
    k1 = 1.0 - eq.eps1 * omega**2
    k3 = eq.eps4 - eq.eps2 * omega**2

    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = period_integral_frequency(k1, k3, eq.eps3, amp)
        times.append(time.perf_counter() - t0)
    vec = float(np.median(times))

    n_quad = args.points if args.quad_points <= 0 else min(args.quad_points, args.points)

    def period(i: int) -> float:
        a2 = amp[i] ** 2

        def f(t: float) -> float:
            c2 = math.cos(t) ** 2
            return math.sqrt((1 + eq.eps3 * a2 * c2) / (k1[i] + k3[i] * a2 * (1 + c2) / 2))

        return quad(f, 0.0, math.pi, epsabs=0.0, epsrel=1e-12, limit=200)[0] / math.pi

    t0 = time.perf_counter()
    ref = np.array([1.0 / period(i) for i in range(n_quad)])
    quad_time = time.perf_counter() - t0
    quad_per_point = quad_time / n_quad

    err = np.max(np.abs(res.frequency_ratio[:n_quad] / ref - 1.0))
    print(f"points: {args.points}, statuses ok: {int(res.ok.sum())}")
    print(
        f"vectorised exact: {vec:.4f} s median of {args.repeat} "
        f"({vec / args.points * 1e6:.3f} us/point); target < 0.5 s"
    )
    print(
        f"scalar quad loop: {quad_time:.3f} s for {n_quad} points "
        f"({quad_per_point * 1e6:.1f} us/point; {quad_per_point * args.points:.1f} s "
        f"for all {args.points})"
    )
    print(f"ratio quad/vectorised per point: {quad_per_point / (vec / args.points):.0f}x")
    print(f"max relative difference: {err:.2e}")


if __name__ == "__main__":
    main()
