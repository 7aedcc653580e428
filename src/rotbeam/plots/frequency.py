"""Figures 7-12: nonlinear frequency versus speed and versus amplitude."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import pyplot

MODEL_STYLE = {
    "CM": ("k", "-"),
    "PM": ("tab:blue", "--"),
    "KM": ("tab:green", ":"),
    "KPM": ("tab:red", "-."),
}
"""The paper's line styles per model (Figs. 7-15): CM solid, PM dashed, KM dotted, KPM dash-dot."""
APPROX_STYLE = {
    "ttm1": (0, (5, 2)),
    "ttm2": (0, (1, 1.5)),
    "hb1": (0, (3, 1, 1, 1)),
    "hb": (0, (6, 2, 1, 2)),
}


def plot_frequency_vs_speed(curves, *, title: str | None = None):
    """Figs. 7-9: ``omega/omega_n`` versus ``Omega`` per model (CM ends at its critical speed)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for name, res in curves.results.items():
        color, ls = MODEL_STYLE.get(name, ("gray", "-"))
        ax.plot(curves.speed_ratio, res.frequency_ratio, color=color, ls=ls, lw=1.8, label=name)
    ax.set_xlabel(r"speed ratio $\Omega = \dot\theta/\omega_n$")
    ax.set_ylabel(r"frequency ratio $\omega/\omega_n$")
    ax.set_xlim(curves.speed_ratio.min(), curves.speed_ratio.max())
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(
        title
        or f"Nonlinear natural frequency versus speed, mode {curves.mode} "
        f"({curves.method}, held speed)",
        fontsize=9,
    )
    return fig


def plot_backbones(backbones: Sequence, *, title: str | None = None):
    """Figs. 10-12: ``omega/omega_n`` versus tip amplitude; exact solid, approximations thin."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for bb in backbones:
        color, _ = MODEL_STYLE.get(bb.model, ("gray", "-"))
        for method, res in bb.results.items():
            if method == "exact":
                ax.plot(
                    bb.amplitude,
                    res.frequency_ratio,
                    color=color,
                    lw=2.0,
                    label=f"{bb.model} exact",
                )
            else:
                ax.plot(
                    bb.amplitude,
                    res.frequency_ratio,
                    color=color,
                    lw=1.0,
                    ls=APPROX_STYLE.get(method, "--"),
                    label=f"{bb.model} {method}",
                )
    first = backbones[0]
    ax.set_xlabel("tip amplitude $A$ (tip deflection / $l$)")
    ax.set_ylabel(r"frequency ratio $\omega/\omega_n$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(
        title or f"Backbone, mode {first.mode}, $\\Omega$ = {first.speed_ratio:g} (held speed)",
        fontsize=9,
    )
    if np.all([np.isfinite(b.results["exact"].frequency_ratio).any() for b in backbones]):
        ax.set_xlim(first.amplitude.min(), first.amplitude.max())
    return fig
