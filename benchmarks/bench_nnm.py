"""NNM backbone speed: a 100-point backbone of the 6-mode KM model (target < 1 s).

Baseline, measured in the same run: the time-integration measurement of the same
backbone points (:func:`rotbeam.reference.free_vibration.multimode_free_vibration`: release from the
linear mode shape, DOP853, harmonic fit), per point, on a few amplitudes. The NNM
computation includes the Floquet stability of every point and the internal-resonance
search. Times are warm (after compilation), best of ``--repeat``; wall clock and CPU
time of this process (the fair figure on a shared machine).

Run: python benchmarks/bench_nnm.py [--repeat 5] [--points 100]
"""

from __future__ import annotations

import argparse
import logging
import time

import numpy as np

from rotbeam.nnm import nnm_backbone
from rotbeam.reference.free_vibration import multimode_free_vibration

MODEL, MODE, N_MODES, SPEED = "KM", 2, 6, 1.0


def best(fn, repeat):
    out, wall, cpu = None, [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return out, min(wall), min(cpu)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--points", type=int, default=100)
    args = ap.parse_args()
    logging.disable(logging.WARNING)
    amps = np.linspace(0.0, 0.2, args.points)
    nnm_backbone(MODEL, MODE, N_MODES, SPEED, amps[:5])  # compile / load the cache
    r, wall, cpu = best(lambda: nnm_backbone(MODEL, MODE, N_MODES, SPEED, amps), args.repeat)
    print(
        f"NNM backbone: {MODEL}, mode {MODE}, {N_MODES} modes, Omega = {SPEED}, "
        f"{len(r.points())} points (0..0.2), H = {r.harmonics}, with Floquet stability: "
        f"{wall * 1e3:.0f} ms wall, {cpu * 1e3:.0f} ms CPU (target < 1000 ms); status {r.status}"
    )
    probe = [0.05, 0.1, 0.15]
    multimode_free_vibration(MODEL, N_MODES, mode=MODE, speed_ratio=SPEED, amplitude=0.05)
    t, c = time.perf_counter(), time.process_time()
    fv = [
        multimode_free_vibration(MODEL, N_MODES, mode=MODE, speed_ratio=SPEED, amplitude=a)
        for a in probe
    ]
    t_fv, c_fv = (time.perf_counter() - t) / len(probe), (time.process_time() - c) / len(probe)
    per_point = cpu / len(r.points())
    print(
        f"time integration (release + fit): {t_fv * 1e3:.0f} ms wall, {c_fv * 1e3:.0f} ms CPU "
        f"per point; ratio per point (CPU) {c_fv / per_point:.0f}x"
    )
    for a, f in zip(probe, fv):
        print(
            f"  A = {a}: NNM {np.interp(a, r.amplitude, r.frequency_ratio):.6f}, released "
            f"from the linear shape {f.frequency_ratio:.6f} (status {f.status})"
        )


if __name__ == "__main__":
    main()
