"""Speed of the compiled spin-up against SciPy, and of a full cascade.

Run: ``python benchmarks/bench_simulation.py``. Prints

1. one 10 s mode-1 spin-up run (PM, Omega = 0.5, the default sin^2 pulse, default
   tolerances): the compiled DOP853 kernel versus ``solve_ivp(method="DOP853")``
   with the plain-Python right-hand side of eq. (36), same tolerances, same state,
   same pulse and the same output samples, in the same process; both energy drifts;
2. the cascade 4 models x 20 speeds x 10 s, FFTs included, after a warm JIT;
3. N = 6 modes: a 10 s smooth prescribed spin-up of Kane's 10 m beam
   (``examples/kane.toml``, KM, 0 -> 6 rad/s in 8 s, then held) in the compiled kernel
   against ``solve_ivp(method="DOP853")`` with a NumPy right-hand side of the same
   N-mode equations, same tolerances and samples (target: under 50 ms); then the
   torque spin-up (2 s) of the same 6-mode model on Table 2, whose sixth mode is 85
   times faster than the first, which an explicit integrator must resolve.

Times are the best of a few repeats (the machine may be shared).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import rotbeam
from rotbeam.models.nmode import multimode_model
from rotbeam.simulation import (
    SimulationOptions,
    SineSquaredPulse,
    prescribed_motion,
    simulate,
    smooth_spin_up_angle,
    spin_up,
)
from rotbeam.simulation.cascade import cascade

KANE = Path(__file__).resolve().parents[1] / "examples" / "kane.toml"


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
    nmode(options)
    try:
        load = os.getloadavg()[0]
        print(f"load average at the end: {load:.2f}")
    except OSError:
        pass


def numpy_rhs(model, final_speed: float, ramp_time: float):
    """``f(t, y)`` of the N-mode q rows under the smooth hub spin-up, in plain NumPy.

    ``2M q'' = -b th'' - th'(J - J^T) q' - Q + th'^2 grad a - grad V`` (the
    :mod:`rotbeam.models.nmode` Lagrangian), state ``(q, q')``.
    """
    c = model.coefficients
    n = model.n_modes
    c2, c4, b3, b12 = model.c2, model.c4, c["beta3"], c["beta12"]
    m4, m13 = c["beta4"], c["beta13"]
    k5, k6 = c.beta_squared * c["beta5"], c.beta_squared * c["beta6"]

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        if t < ramp_time:
            x = 2.0 * math.pi * t / ramp_time
            th_d = final_speed / ramp_time * (t - math.sin(x) / (2.0 * math.pi) * ramp_time)
            th_dd = final_speed / ramp_time * (1.0 - math.cos(x))
        else:
            th_d, th_dd = final_speed, 0.0
        u = np.einsum("ijkl,l->ijk", m13, q)
        mass = 2.0 * (m4 + np.einsum("ijk,j->ik", u, q))
        jac = 2.0 * np.einsum("ijk,k->ij", b12, q)
        b = b3 + np.einsum("ijk,j,k->i", b12, q, q)
        quad = 2.0 * np.einsum("kji,j,k->i", u, qd, qd)
        ga = 2.0 * c2 @ q + 4.0 * np.einsum("ijkl,j,k,l->i", c4, q, q, q)
        gv = 2.0 * k5 @ q + 4.0 * np.einsum("ijkl,j,k,l->i", k6, q, q, q)
        force = -b * th_dd - th_d * (jac - jac.T) @ qd - quad + th_d**2 * ga - gv
        return np.concatenate([qd, np.linalg.solve(mass, force)])

    return rhs


def nmode(options: SimulationOptions) -> None:
    """Section 3: N = 6 spin-ups, compiled against SciPy with a NumPy right-hand side."""
    beam = rotbeam.load_beam(KANE)
    model = multimode_model("KM", 6, beam)
    w, ramp, duration, dt = 6.0, 8.0, 10.0, 0.05
    opts = SimulationOptions(sample_rate=1.0 / dt)

    def compiled():
        return prescribed_motion(
            model, final_speed=w, ramp_time=ramp, duration=duration, options=opts
        )

    compiled()  # JIT (or cache load)
    cpu0 = time.process_time()
    t_fast, fast = best(compiled, 9)
    cpu = (time.process_time() - cpu0) / 9
    t_eval = np.arange(int(round(duration / dt)) + 1) * dt

    def baseline():
        return solve_ivp(
            numpy_rhs(model, w, ramp),
            (0.0, duration),
            np.zeros(12),
            method="DOP853",
            t_eval=t_eval,
            rtol=options.rtol,
            atol=options.atol,
        )

    t_slow, slow = best(baseline, 1)
    diff = np.max(np.abs(fast.q - slow.y[:6].sum(axis=0))) * beam.length
    assert np.allclose(fast.theta, smooth_spin_up_angle(fast.time, w, ramp), atol=1e-9)
    print(
        f"N = 6 modes, 10 s prescribed spin-up of Kane's beam (KM, 0 -> {w:g} rad/s over "
        f"{ramp:g} s, {fast.q.size} samples):"
    )
    print(
        f"  compiled DOP853 kernel : {t_fast * 1e3:8.2f} ms  (CPU {cpu * 1e3:.2f} ms)  "
        f"steps={fast.steps:6d}  nfev={fast.nfev:7d}  energy balance drift="
        f"{fast.work_balance_drift:.1e}  target < 50 ms: {'met' if t_fast < 0.05 else 'NOT met'}"
    )
    print(f"  solve_ivp DOP853 (NumPy): {t_slow * 1e3:8.2f} ms  nfev={slow.nfev:7d}")
    print(
        f"  speed-up               : {t_slow / t_fast:8.1f} x   (max tip difference {diff:.1e} m)"
    )
    table2 = multimode_model("KM", 6)
    spin_up(table2, 0.5, duration=1.0)
    t_t2, r = best(lambda: spin_up(table2, 0.5, duration=2.0), 1)  # 10 s: five times this
    k = table2.coefficients.k
    print(
        f"N = 6, 2 s torque spin-up on Table 2 (KM, Omega = 0.5): {t_t2:.2f} s, "
        f"{r.steps} steps (omega_6 / omega_1 = {(k[5] / k[0]) ** 2:.0f}: the step is "
        f"bounded by the sixth mode), energy drift {r.energy_drift:.1e}, angular "
        f"momentum drift {r.angular_momentum_drift:.1e}"
    )


if __name__ == "__main__":
    main()
