"""rotbeam forced response vs pyHarm and vs a brute-force time-integration sweep.

Single mode: same damped equation (PM, mode 1, Omega = 1: eps3 = 0, so eq. 40 is a
Duffing oscillator that pyHarm can express with its CubicSpring), same H, same frequency
range, comparable number of curve points.

Three modes: the linear part of the 3-mode PM model at Omega = 1 (coupled stiffness
matrix, modal damping) with the diagonal of its cubic tensor as grounded cubic springs,
which is what pyHarm's matrix substructure and CubicSpring connectors express; both codes
solve exactly that system (force on mode 1), same H and range. rotbeam also computes the
Floquet stability of every point (fourth-order Magnus monodromy; Hill's method timed
beside it); pyHarm does not.

All times are warm (after JIT compilation of both codes), best of ``--repeat`` runs,
measured in this process, wall clock and CPU time of this process (the CPU time is the
fair figure on a shared machine).

Run: python benchmarks/bench_response.py [--repeat 10] [--sweep-points N] [--modes 1,3]
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time
import warnings

import numpy as np

import rotbeam
from rotbeam.response import (
    ContinuationOptions,
    frequency_response,
    harmonic_basis,
    hbcore,
    solve_at_frequency,
    sweep,
)
from rotbeam.response.harmonic import amplitude
from rotbeam.response.hill import hill_multipliers

FORCE, DAMPING, H, RANGE = 0.005, 0.01, 5, (0.8, 2.5)


def _pyharm_study(nti: int) -> dict:
    """pyHarm's analysis and system blocks, the same for the 1- and 3-mode runs: a
    frequency sweep over RANGE by arc length with H harmonics and nti time samples."""
    return {
        "analysis": {
            "frf": {
                "study": "frf",
                "puls_inf": RANGE[0],
                "puls_sup": RANGE[1],
                "ds0": 1e-2,
                "ds_min": 1e-8,
                "ds_max": 5e-2,
                "sign_ds": 1,
                "verbose": False,
                "stepsizer": "acceptance",
                "predictor": "tangent",
                "corrector": "arc_length",
                "stopper": "bounds",
            }
        },
        "system": {
            "type": "Base",
            "nh": H,
            "nti": nti,
            "adim": {"status": False, "lc": 1.0, "wc": 1.0},
        },
    }


def best(fn, repeat):
    out, times = None, []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return out, min(times)


def best_cpu(fn, repeat):
    """Best wall and best CPU (this process) time of ``repeat`` runs."""
    out, wall, cpu = None, [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return out, min(wall), min(cpu)


def three_mode_system():
    """The 3-DOF system both codes solve (module docstring)."""
    from rotbeam.models.equations import PolynomialSystem
    from rotbeam.models.nmode import multimode_model

    pm = multimode_model("PM", 3).held_speed(1.0, mode=1, damping=DAMPING)
    K3 = np.zeros_like(pm.K3)
    for i in range(3):
        K3[i, i, i, i] = pm.K3[i, i, i, i]
    z4 = np.zeros_like(K3)
    f = np.array([FORCE, 0.0, 0.0])
    return PolynomialSystem(
        np.eye(3), z4, z4, np.zeros((3, 3, 3)), pm.D, pm.K, K3, f, "PM 3-mode, diagonal cubic"
    )


def pyharm_run_n(system, nti=64):
    """pyHarm on ``system`` (linear matrices + grounded cubic springs, force on DOF 0)."""
    from pyHarm.Maestro import Maestro

    n = system.n_dof
    data = {
        **_pyharm_study(nti),
        "substructures": {
            "beam": {
                "matrix": {"M": system.M0, "C": system.D, "K": system.K, "G": np.zeros((n, n))},
                "ndofs": 1,
            }
        },
        "connectors": {
            "load": {
                "type": "SinusForcing",
                "connect": {"beam": [0]},
                "dirs": [0],
                "amp": float(system.force[0]),
            },
            **{
                f"cubic{i}": {
                    "type": "CubicSpring",
                    "connect": {"beam": [i]},
                    "dirs": [0],
                    "k": float(system.K3[i, i, i, i]),
                }
                for i in range(n)
            },
        },
    }
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            m = Maestro(data)
            m.operate()
        finally:
            os.chdir(cwd)
    sols = [s for s in m.nls["frf"].SolList if s.flag_accepted]
    X = np.array([s.x for s in sols])  # harmonic-major: [h0: dofs, c1: dofs, s1: dofs, ...]
    n_h = 2 * H + 1
    coeff = X[:, :-1].reshape(-1, n_h, n).transpose(0, 2, 1).reshape(-1, n * n_h)
    return coeff, X[:, -1]  # DOF-major like rotbeam, and the frequencies


def bench_three_modes(repeat):
    system = three_mode_system()
    print(
        f"\n3 modes: {system.label}; F = {FORCE} on mode 1, zeta = {DAMPING}, H = {H}, "
        f"range = {RANGE}"
    )

    def ours(stability):
        return frequency_response(system, harmonics=H, freq_range=RANGE, stability=stability)

    ours(True)
    curve, t_ours, c_ours = best_cpu(lambda: ours(True), repeat)
    _, t_nostab, c_nostab = best_cpu(lambda: ours(False), repeat)
    print(
        f"rotbeam : {len(curve)} points, {len(curve.folds)} folds, status {curve.status}; "
        f"{t_ours * 1e3:.1f} ms wall / {c_ours * 1e3:.1f} ms CPU with Floquet stability, "
        f"{t_nostab * 1e3:.1f} / {c_nostab * 1e3:.1f} ms without"
    )
    basis = harmonic_basis(H)
    X, w = curve.coefficients, curve.frequency
    with hbcore.serial_blas():
        (mu_m, _, c_m), (mu_h, _, c_h) = (
            best_cpu(lambda: hbcore.multipliers(system, basis, X, w), repeat),
            best_cpu(lambda: hill_multipliers(system, basis, X, w), repeat),
        )
    print(
        f"Floquet : Magnus monodromy (default) {c_m * 1e3:.1f} ms CPU, Hill's method "
        f"{c_h * 1e3:.1f} ms CPU for the {len(w)} points; max |mu| difference "
        f"{np.max(np.abs(np.abs(mu_m) - np.abs(mu_h))):.1e}"
    )
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            pyharm_run_n(system)
            (ph, w_ph), t_ph, c_ph = best_cpu(lambda: pyharm_run_n(system), repeat)
    except Exception as exc:  # pragma: no cover - optional
        print(f"pyHarm  : unavailable ({type(exc).__name__}: {exc}); pip install pyHarm-os")
        return
    basis = harmonic_basis(H)
    rel = []
    for x, w in zip(ph, w_ph):
        y, _, ok = solve_at_frequency(system, float(w), harmonics=H, guess=x)
        a_ph = amplitude(basis, x.reshape(3, -1).sum(axis=0))
        a_us = amplitude(basis, y.reshape(3, -1).sum(axis=0))
        rel.append(abs(a_us / a_ph - 1.0) if ok else np.inf)
    print(f"pyHarm  : {len(ph)} points, {t_ph * 1e3:.1f} ms wall / {c_ph * 1e3:.1f} ms CPU")
    per_point = (c_ph / len(ph)) / (c_ours / len(curve))
    print(
        f"ratio pyHarm / rotbeam (3 modes, CPU): {c_ph / c_ours:.1f}x with stability, "
        f"{c_ph / c_nostab:.1f}x without (wall: {t_ph / t_ours:.1f}x, {t_ph / t_nostab:.1f}x); "
        f"per point with stability: {per_point:.1f}x"
    )
    print(
        f"target >= 10x with stability: per point (the two codes place {len(curve)} and "
        f"{len(ph)} points) {'met' if per_point >= 10 else 'NOT met'}, whole curve "
        f"{'met' if c_ph / c_ours >= 10 else 'NOT met'}"
    )
    print(
        f"tip-amplitude agreement at pyHarm's {len(ph)} points: max relative difference "
        f"{max(rel):.2e}"
    )


def pyharm_run(eq, nti=64):
    from pyHarm.Maestro import Maestro

    data = {
        **_pyharm_study(nti),
        "substructures": {
            "beam": {
                "matrix": {
                    "M": np.array([1.0]),
                    "C": np.array([2.0 * DAMPING]),
                    "K": np.array([eq.k1]),
                    "G": np.array([0.0]),
                },
                "ndofs": 1,
            }
        },
        "connectors": {
            "load": {"type": "SinusForcing", "connect": {"beam": [0]}, "dirs": [0], "amp": FORCE},
            "cubic": {"type": "CubicSpring", "connect": {"beam": [0]}, "dirs": [0], "k": eq.k3},
        },
    }
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:  # pyHarm writes .pyHarm/ into the cwd
        os.chdir(tmp)
        try:
            m = Maestro(data)
            m.operate()
        finally:
            os.chdir(cwd)
    sols = [s for s in m.nls["frf"].SolList if s.flag_accepted]
    return np.array([s.x for s in sols])  # [a0, a1, b1, ..., aH, bH, w]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument(
        "--sweep-points",
        type=int,
        default=None,
        help="frequencies of the brute-force sweep (default: rotbeam's count)",
    )
    ap.add_argument("--modes", default="1,3", help="which benchmarks: 1, 3 or 1,3")
    args = ap.parse_args()
    logging.disable(logging.WARNING)
    which = {int(m) for m in args.modes.split(",")}
    if 3 in which:
        bench_three_modes(args.repeat)
    if 1 not in which:
        return
    eq = rotbeam.constant_speed_equation("PM", 1, 1.0)
    print(
        f"equation: PM mode 1, Omega = 1, k1 = {eq.k1:.6f}, k3 = {eq.k3:.6f}, "
        f"eps3 = {eq.eps3:g}; F = {FORCE}, zeta = {DAMPING}, H = {H}, range = {RANGE}"
    )

    def ours(stability):
        return frequency_response(
            eq, force=FORCE, damping=DAMPING, harmonics=H, freq_range=RANGE, stability=stability
        )

    ours(True)  # JIT compile / load cache
    curve, t_ours, c_ours = best_cpu(lambda: ours(True), args.repeat)
    _, t_ours_nostab, c_ours_nostab = best_cpu(lambda: ours(False), args.repeat)
    print(
        f"rotbeam : {len(curve)} points, {len(curve.folds)} folds, status {curve.status}; "
        f"{t_ours * 1e3:.1f} ms wall / {c_ours * 1e3:.1f} ms CPU with Floquet stability, "
        f"{t_ours_nostab * 1e3:.1f} / {c_ours_nostab * 1e3:.1f} ms without"
    )

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            pyharm_run(eq)  # numba compile inside pyHarm
            ph, t_ph, c_ph = best_cpu(lambda: pyharm_run(eq), args.repeat)
    except Exception as exc:  # pragma: no cover - optional
        print(
            f"pyHarm  : unavailable ({type(exc).__name__}: {exc}); "
            f"install with pip install pyHarm-os"
        )
        ph = None
    if ph is not None:
        basis = harmonic_basis(H)
        a_ph = amplitude(basis, ph[:, :-1])
        rel = []
        for x, w, a in zip(ph[:, :-1], ph[:, -1], a_ph):
            y, res, ok = solve_at_frequency(
                eq,
                float(w),
                force=FORCE,
                damping=DAMPING,
                harmonics=H,
                guess=x,
                options=ContinuationOptions(),
            )
            rel.append(abs(amplitude(basis, y) / a - 1.0) if ok else np.inf)
        rel = np.array(rel)
        print(
            f"pyHarm  : {len(ph)} points, {t_ph * 1e3:.1f} ms wall / {c_ph * 1e3:.1f} ms CPU "
            "(no stability computed)"
        )
        print(
            f"ratio pyHarm / rotbeam (1 mode, CPU): {c_ph / c_ours:.1f}x with stability, "
            f"{c_ph / c_ours_nostab:.1f}x without (wall: {t_ph / t_ours:.1f}x, "
            f"{t_ph / t_ours_nostab:.1f}x); per point with stability: "
            f"{(c_ph / len(ph)) / (c_ours / len(curve)):.1f}x"
        )
        print(
            f"amplitude agreement at pyHarm's {len(ph)} frequencies: max relative "
            f"difference {rel.max():.2e} (target 1e-6)"
        )

    n_sweep = args.sweep_points or len(curve)
    freqs = np.linspace(*RANGE, n_sweep)
    t = time.perf_counter()
    states = sweep(eq, freqs, force=FORCE, damping=DAMPING, decay=1e-6, rtol=1e-9, atol=1e-12)
    t_sweep = time.perf_counter() - t
    ok = [s for s in states if s.status == "ok"]
    # compare the swept amplitudes with HB solutions at the same frequencies
    rel = []
    for s in ok:
        stable = np.flatnonzero(curve.stable)
        j = stable[np.argmin(np.abs(curve.frequency[stable] - s.frequency))]
        y, _, conv = solve_at_frequency(
            eq, s.frequency, force=FORCE, damping=DAMPING, harmonics=H, guess=curve.coefficients[j]
        )
        if conv:
            rel.append(abs(s.amplitude / amplitude(harmonic_basis(H), y) - 1.0))
    print(
        f"sweep   : {n_sweep} frequencies by DOP853 (transient decayed by 1e-6, rtol 1e-9), "
        f"{t_sweep:.2f} s; max relative difference to HB {max(rel):.1e}"
    )
    print(f"ratio time-integration sweep / rotbeam: {t_sweep / t_ours:.0f}x")


if __name__ == "__main__":
    main()
