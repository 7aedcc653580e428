"""Speed of the compiled spin-up against SciPy, and of a full cascade.

Run: ``python benchmarks/bench_simulation.py``. Prints

1. one 10 s mode-1 spin-up run (PM, Omega = 0.5, the default sin^2 pulse, default
   tolerances): the compiled DOP853 kernel versus ``solve_ivp(method="DOP853")``
   with the plain-Python right-hand side of eq. (36), same tolerances, same state,
   same pulse and the same output samples, in the same process; both energy drifts;
2. the cascade 4 models x 20 speeds x 10 s, FFTs included, after a warm JIT.

Times are the best of a few repeats (the machine may be shared).
"""

from __future__ import annotations

import os
import time

import numpy as np

import rotbeam
from rotbeam.cascade import cascade
from rotbeam.simulation import SimulationOptions, SineSquaredPulse, simulate, spin_up


def best(fn, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    options = SimulationOptions()
    model = rotbeam.hub_beam_model("PM", 1)
    t0 = time.perf_counter()
    ref = spin_up(model, 0.5, duration=1.0)  # JIT (or cache load)
    print(f"first call (compile or cache load): {time.perf_counter() - t0:.2f} s")
    ref = spin_up(model, 0.5, duration=10.0)
    pulse = SineSquaredPulse(ref.torque_amplitude, ref.pulse_end)

    t_fast, fast = best(lambda: simulate(model, pulse, duration=10.0, options=options), 7)
    t_slow, slow = best(
        lambda: simulate(
            model, lambda t: pulse(t), duration=10.0, torque_end=pulse.duration, options=options
        ),
        1,
    )
    print(
        f"single 10 s mode-1 run (PM, Omega=0.5, rtol={options.rtol:g}, "
        f"atol={options.atol:g}, {fast.q.size} samples):"
    )
    print(
        f"  compiled DOP853 kernel : {t_fast * 1e3:8.2f} ms  nfev={fast.nfev:7d}  "
        f"energy drift={fast.energy_drift:.2e}"
    )
    print(
        f"  solve_ivp DOP853 (py)  : {t_slow * 1e3:8.2f} ms  nfev={slow.nfev:7d}  "
        f"energy drift={slow.energy_drift:.2e}"
    )
    print(
        f"  speed-up               : {t_slow / t_fast:8.1f} x   "
        f"(max |q| difference {np.max(np.abs(fast.q - slow.q[: fast.q.size])):.1e})"
    )

    speeds = np.linspace(0.1, 1.5, 20)
    cascade(rotbeam.VARIANTS, 1, speeds[:2], duration=0.5)  # warm
    cpu0 = time.process_time()
    t_c, c = best(lambda: cascade(list(rotbeam.VARIANTS), 1, speeds, duration=10.0), 3)
    cpu = (time.process_time() - cpu0) / 3
    ok = int(np.count_nonzero(c.status == "ok"))
    print(
        f"cascade 4 models x 20 speeds x 10 s (FFTs included), {os.cpu_count()} CPUs: "
        f"{t_c:.2f} s wall  ({ok} ok, {c.status.size - ok} statically unstable/failed; "
        f"max energy drift {c.energy_drift.max():.1e})"
    )
    print(
        f"  CPU time per cascade (all threads): {cpu:.2f} s, i.e. >= {cpu / 2:.2f} s wall "
        f"on two idle cores"
    )
    try:
        load = os.getloadavg()[0]
        print(f"load average at the end: {load:.2f}")
    except OSError:
        pass


if __name__ == "__main__":
    main()
