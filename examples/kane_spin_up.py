"""Kane, Ryan & Banerjee (1987): a 10 m beam spun up to 6 rad/s in 15 s, every model
against the geometrically exact beam.

``python examples/kane_spin_up.py [OUT]`` simulates CM, PM, KM and KPM with 1, 2, 4
and 6 modes under the prescribed hub motion of ``examples/kane.toml``'s beam, the
exact (Exudyn ANCF) beam under the same motion, prints the tip deflection at a few
times and writes the figure ``kane_tip_deflection.png/.svg`` into OUT (default
``kane-output``). The CLI does the same run by run::

    rotbeam simulate --beam examples/kane.toml --model KM --n-modes 4 --hub prescribed \\
        --ramp-time 15 --final-speed 6 --duration 20 --sample-interval 0.05 --json
    rotbeam reference --beam examples/kane.toml --prescribed-spin-up --ramp-time 15 \\
        --final-speed 6 --duration 20 --sample-interval 0.05 --json
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rotbeam
from rotbeam.models.nmode import multimode_model
from rotbeam.simulation import SimulationOptions, prescribed_motion

BEAM = rotbeam.load_beam(Path(__file__).with_name("kane.toml"))
FINAL_SPEED = 6.0  # rad/s
RAMP_TIME = 15.0  # s
DURATION = 20.0  # s
SAMPLE_INTERVAL = 0.05  # s
MODELS = ("CM", "PM", "KM", "KPM")
N_MODES = (1, 2, 4, 6)
TIMES = (5.0, 7.5, 10.0, 15.0, 20.0)  # s, the table's sample times


def reduced(model: str, n_modes: int):
    """The N-mode model under the prescribed spin-up (a SimulationResult)."""
    return prescribed_motion(
        multimode_model(model, n_modes, BEAM),
        final_speed=FINAL_SPEED,
        ramp_time=RAMP_TIME,
        duration=DURATION,
        options=SimulationOptions(sample_rate=1.0 / SAMPLE_INTERVAL),
    )


def exact(elements: int = 16, time_step: float = 5e-3):
    """The exact beam under the same motion (a SpinUpReference); needs Exudyn."""
    from rotbeam.reference.prescribed import SpinUpOptions, prescribed_spin_up

    return prescribed_spin_up(
        BEAM,
        final_speed=FINAL_SPEED,
        ramp_time=RAMP_TIME,
        duration=DURATION,
        sample_interval=SAMPLE_INTERVAL,
        options=SpinUpOptions(elements=elements, time_step=time_step),
    )


def tip_at(result, times=TIMES) -> list[float | None]:
    """Tip deflection (m) at ``times``; None after a divergence stopped the run."""
    t, tip = result.time, result.tip_deflection_m
    return [float(np.interp(x, t, tip)) if x <= t[-1] + 1e-9 else None for x in times]


def run(models=MODELS, n_modes=N_MODES, *, elements: int = 16, time_step: float = 5e-3):
    """All reduced runs and the exact beam: ``{"exact": ..., (model, n): result}``."""
    out: dict = {(m, n): reduced(m, n) for m in models for n in n_modes}
    out["exact"] = exact(elements, time_step)
    return out


def figure(results):
    """Left: tip deflection versus time, every variant with its largest basis and the
    exact beam. Right: difference from the exact beam, KM with each basis and PM."""
    from rotbeam.plots import new_figure
    from rotbeam.plots.style import line_kw, shaded_line_kw

    fig = new_figure(figsize=(11, 4.2))
    ax1, ax2 = fig.subplots(1, 2)
    ref = results["exact"]
    n_max = max(key[1] for key in results if key != "exact")
    ax1.plot(ref.t, ref.tip_deflection_m, color="0.7", lw=4.0, label="exact beam (ANCF)")
    for (name, n), r in ((k, r) for k, r in results.items() if k != "exact"):
        if n == n_max:
            ax1.plot(r.time, r.tip_deflection_m, label=f"{name}, N={n}", **line_kw(name, lw=1.3))
        if name == "KM" or (name == "PM" and n == n_max):
            diff = 1e3 * (r.tip_deflection_m - np.interp(r.time, ref.t, ref.tip_deflection_m))
            sizes = sorted({key[1] for key in results if key != "exact"})
            kw = shaded_line_kw(name, sizes.index(n), len(sizes)) if name == "KM" else line_kw(name)
            ax2.plot(r.time, diff, lw=1.2, label=f"{name}, N={n}", **kw)
    ax1.set_ylim(-1.0, 0.4)
    ax1.set_ylabel("tip deflection in the hub frame (m)")
    ax1.set_title(f"all variants, {n_max} modes (CM diverges)")
    ax2.set_ylabel("model - exact beam (mm)")
    ax2.set_title("convergence in modes")
    for ax in (ax1, ax2):
        ax.axvline(RAMP_TIME, color="0.6", ls=":", lw=0.8)
        ax.set_xlabel("t (s)")
        ax.set_xlim(0, DURATION)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle(
        f"Kane spin-up: L = {BEAM.length:g} m, W = {FINAL_SPEED:g} rad/s, T_s = {RAMP_TIME:g} s"
    )
    fig.tight_layout()
    return fig


def main(out: str | Path = "kane-output", **kwargs) -> dict:
    """Run, print the table, write the figure; return ``{label: [tip at TIMES]}``."""
    from rotbeam.io import save_figure

    results = run(**kwargs)
    table = {"exact": [float(x) for x in results["exact"].at(TIMES)]}
    for key, r in results.items():
        if key != "exact":
            table[f"{key[0]} N={key[1]}"] = tip_at(r)
    print("tip deflection (m) at t = " + ", ".join(f"{t:g}" for t in TIMES) + " s")
    for label, row in table.items():
        cells = " ".join("   diverged" if x is None else f"{x:+11.5f}" for x in row)
        print(f"  {label:10s} {cells}")
    save_figure(figure(results), Path(out) / "kane_tip_deflection")
    return table


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "kane-output")
