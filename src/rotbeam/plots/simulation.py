"""Figure of one spin-up (or prescribed-motion) simulation: motion, hub speed, spectrum."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure
from .style import line_kw

__all__ = ["plot_run"]


def plot_run(result: Any, *, periods: float = 10.0) -> Any:
    """Four panels of a :class:`~rotbeam.simulation.SimulationResult`.

    1. ``q(t)`` over the whole run, the end of the torque pulse marked;
    2. ``q(t)`` over the first ``periods`` vibration periods after the pulse, with its
       own scale: the pulse transient is often much larger than the free vibration
       that follows (which the FFT analyses), and a whole run is too dense to read;
    3. the hub speed ``theta_dot / omega_n`` (held, or free after the pulse);
    4. the amplitude spectrum of ``q`` after the pulse, its peak marked.

    One model per figure: its colour, with solid lines (a dash pattern is unreadable
    on an oscillation).
    """
    fig = new_figure(figsize=(7.5, 8.5))
    ax1, ax2, ax3, ax4 = fig.subplots(4, 1)
    t, q = np.asarray(result.time), np.asarray(result.q)
    style = line_kw(result.model, lw=0.8, linestyle="-")
    spec = result.spectrum()
    ax1.plot(t, q, **style)
    ax1.axvline(result.pulse_end, color="0.3", ls=":", lw=0.8, label="end of the torque pulse")
    ax1.set_ylabel("q = tip / l")
    ax1.legend(fontsize=7, loc="upper right")
    ax1.set_title(
        f"{result.model} mode {result.mode}, {result.hub} hub: {result.status}", fontsize=10
    )
    peak = spec.peak_frequency_ratio if spec is not None else 0.0
    omega = (peak if peak and peak > 0 else 1.0) * result.omega_n
    window = (t >= result.pulse_end) & (t <= result.pulse_end + periods * 2 * np.pi / omega)
    if window.sum() > 1:
        ax2.plot(t[window], q[window], marker=".", ms=2, **style)
        ax2.set_xlim(float(t[window][0]), float(t[window][-1]))
    ax2.set_ylabel("q after the pulse")
    ax2.set_title(f"the first {periods:g} periods after the pulse", fontsize=9)
    ax3.plot(t, np.asarray(result.theta_dot) / result.omega_n, **style)
    ax3.axvline(result.pulse_end, color="0.3", ls=":", lw=0.8)
    ax3.axhline(result.target_speed_ratio, color="0.5", lw=0.6, label="target speed")
    ax3.set_ylabel(r"hub speed $\dot\theta/\omega_n$")
    ax3.set_xlabel("t (s)")
    ax3.legend(fontsize=7, loc="lower right")
    for ax in (ax1, ax2, ax3):
        ax.grid(alpha=0.3)
    if spec is not None:
        ax4.semilogy(spec.frequency_ratio, spec.amplitude + 1e-16, **style)
        ax4.axvline(spec.peak_frequency_ratio, color="0.3", ls=":", lw=0.8)
        ax4.set_xlim(0, 2.5 * spec.peak_frequency_ratio)
        ax4.set_title(
            f"spectrum after the pulse: peak at {spec.peak_frequency_ratio:.4g} omega_n",
            fontsize=9,
        )
    else:
        ax4.text(0.5, 0.5, "no spectrum (run did not finish)", ha="center", transform=ax4.transAxes)
    ax4.set_xlabel(r"$\omega/\omega_n$")
    ax4.set_ylabel("amplitude of q")
    fig.tight_layout()
    return fig
