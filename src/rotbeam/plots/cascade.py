"""Waterfall figure of a spin-up cascade, one per model (like the paper's Figs. 3-6)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import new_figure
from .style import DIVERGED, line_kw

__all__ = ["waterfall"]


def waterfall(cascade: Any, model: str, *, log_amplitude: bool = False) -> Any:
    """3-D waterfall: amplitude of q versus omega/omega_n, one line per preset speed.

    The free-hub (coupled, thick) and held-hub (eq. 37, thin) linear frequencies are
    drawn on the floor in the model's style; speeds whose run diverged are marked with
    the :data:`~rotbeam.plots.style.DIVERGED` cross, listed in the legend.
    Returns the ``matplotlib.figure.Figure``.
    """
    from matplotlib import colormaps

    i = cascade.index(model)
    fig = new_figure(figsize=(7.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    x = cascade.frequency_ratio
    speeds = cascade.speed_ratio
    amp = cascade.amplitude[i]
    if log_amplitude:
        amp = np.log10(np.maximum(amp, 1e-12))
    cmap = colormaps["viridis"]
    floor = float(amp.min()) if log_amplitude else 0.0
    bad = [s for j, s in enumerate(speeds) if cascade.status[i, j] != "ok"]
    for j, s in enumerate(speeds):
        if cascade.status[i, j] == "ok":
            ax.plot(x, np.full_like(x, s), amp[j], color=cmap(j / max(len(speeds) - 1, 1)), lw=0.9)
    if bad:
        ax.plot(
            np.zeros(len(bad)),
            bad,
            np.full(len(bad), floor),
            label=f"diverged run ({len(bad)} of {len(speeds)})",
            **DIVERGED,
        )
    for sq, lw, label in (
        (cascade.free_frequency_squared_ratio[i], 2.0, "free hub, linear"),
        (cascade.held_frequency_squared_ratio[i], 0.9, "held hub, eq. 37"),
    ):
        stable = sq > 0
        ax.plot(
            np.sqrt(sq[stable]),
            speeds[stable],
            np.full(stable.sum(), floor),
            lw=lw,
            label=label,
            **line_kw(model),
        )
    ax.set_xlim(0.0, float(x[-1]) if x.size else 1.0)
    ax.set_xlabel(r"$\omega/\omega_n$")
    ax.set_ylabel(r"$\Omega = \dot\theta/\omega_n$")
    ax.set_zlabel("log10 amplitude of q" if log_amplitude else "amplitude of q = tip/l")
    fn_hz = cascade.omega_n / (2 * math.pi)
    ax.set_title(
        f"{cascade.models[i]}, mode {cascade.mode}: spin-up cascade "
        f"($f_n$ = {fn_hz:.4g} Hz, $\\omega_n$ = {cascade.omega_n:.4g} rad/s)"
    )
    ax.view_init(elev=28, azim=-62)
    ax.legend(loc="upper left", fontsize=8)
    return fig
