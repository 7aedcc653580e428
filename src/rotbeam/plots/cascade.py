"""Waterfall figure of a spin-up cascade, one per model (like the paper's Figs. 3-6)."""

from __future__ import annotations

import math

import numpy as np

from . import pyplot

__all__ = ["waterfall"]


def waterfall(cascade, model: str, *, log_amplitude: bool = False):
    """3-D waterfall: amplitude of q versus omega/omega_n, one line per preset speed.

    The free-hub (coupled) and held-hub (eq. 37) linear frequencies are drawn on the
    floor, dashed and dotted; speeds whose run diverged are marked with a cross.
    Returns the ``matplotlib.figure.Figure``.
    """
    plt = pyplot()
    i = cascade.index(model)
    fig = plt.figure(figsize=(7.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    x = cascade.frequency_ratio
    speeds = cascade.speed_ratio
    amp = cascade.amplitude[i]
    if log_amplitude:
        amp = np.log10(np.maximum(amp, 1e-12))
    cmap = plt.get_cmap("viridis")
    for j, s in enumerate(speeds):
        color = cmap(j / max(len(speeds) - 1, 1))
        if cascade.status[i, j] == "ok":
            ax.plot(x, np.full_like(x, s), amp[j], color=color, lw=0.9)
        else:
            ax.scatter([0.0], [s], [0.0], marker="x", color="red")
    floor = float(amp.min()) if log_amplitude else 0.0
    for sq, style, label in (
        (cascade.free_frequency_squared_ratio[i], "--", "free hub, linear"),
        (cascade.held_frequency_squared_ratio[i], ":", "held hub, eq. 37"),
    ):
        stable = sq > 0
        ax.plot(
            np.sqrt(sq[stable]),
            speeds[stable],
            np.full(stable.sum(), floor),
            style,
            color="k",
            lw=1.0,
            label=label,
        )
    ax.set_xlim(0.0, float(x[-1]) if x.size else 1.0)
    ax.set_xlabel(r"$\omega/\omega_n$")
    ax.set_ylabel(r"$\Omega = \dot\theta/\omega_n$")
    ax.set_zlabel("log10 amplitude of q" if log_amplitude else "amplitude of q = tip/l")
    fn_hz = cascade.omega_n / (2 * math.pi)
    ax.set_title(
        f"{cascade.models[i]}, mode {cascade.mode}: spin-up cascade ($\\omega_n$ = {fn_hz:.4g} Hz)"
    )
    ax.view_init(elev=28, azim=-62)
    ax.legend(loc="upper left", fontsize=8)
    return fig
