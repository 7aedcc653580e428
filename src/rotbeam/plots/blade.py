"""Blade figures: nonlinear frequency against tip deflection, mode shapes, model errors."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import new_figure
from .style import line_kw


def plot_blade_backbones(backbones: Sequence, *, title: str | None = None, percent: bool = False):
    """Frequency (Hz) against tip deflection (m or % of L), one line per model and mode,
    and below it each model's change from zero deflection (%): CM and KPM sit far from the
    others in Hz, so their amplitude dependence is read on the second axis.

    The blade's linear (Campbell) frequency of each mode is the thin grey line.
    """
    modes = list(dict.fromkeys(b.mode for b in backbones))
    fig = new_figure(figsize=(4.6 * len(modes), 6.0))
    axes = fig.subplots(
        2,
        len(modes),
        squeeze=False,
        sharex="col",
        gridspec_kw={"height_ratios": [3, 2]},
    )
    for k, mode in enumerate(modes):
        top, bottom = axes[0][k], axes[1][k]
        for bb in (b for b in backbones if b.mode == mode):
            x = bb.tip_deflection_percent if percent else bb.tip_deflection_m
            tag = "" if bb.n_modes == 1 else f", N={bb.n_modes}"
            lw = 1.8 if bb.n_modes == 1 else 1.0
            marker = None if bb.n_modes == 1 else "o"
            # KM drawn on top: its curve often lies under KPM's in the lower panel
            z = 3 if bb.model == "KM" else 2
            style = line_kw(bb.model, lw=lw, marker=marker, ms=3, zorder=z)
            top.plot(x, bb.frequency_hz, label=f"{bb.model}{tag}", **style)
            if bb.status[0] == "ok":
                bottom.plot(x, 100.0 * (bb.frequency_hz / bb.frequency_hz[0] - 1.0), **style)
            if np.isfinite(bb.blade_frequency_hz):
                top.axhline(bb.blade_frequency_hz, color="0.6", lw=0.6)
        bottom.set_xlabel("tip deflection (% of L)" if percent else "tip deflection (m)")
        top.set_ylabel("frequency (Hz)")
        bottom.set_ylabel("change from zero deflection (%)")
        bottom.axhline(0.0, color="0.6", lw=0.6)
        top.set_title(f"{mode} at {backbones[0].rpm:g} rpm (held speed)", fontsize=9)
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    # one legend for all panels, below them: inside a panel it sat on the curves
    handles, labels = axes[0][0].get_legend_handles_labels()
    rows = -(-len(labels) // 4)
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0.0, 0.03 * rows, 1.0, 1.0))
    return fig


def plot_mode_shapes(modes, *, title: str | None = None):
    """Flapwise ``w`` and edgewise ``v`` of each mode along the span (tip deflection 1)."""
    n = modes.n_modes
    cols = min(n, 3)
    rows = -(-n // cols)
    fig = new_figure(figsize=(3.8 * cols, 2.8 * rows))
    axes = fig.subplots(rows, cols, squeeze=False)
    z = np.linspace(0.0, 1.0, 201)
    shape = modes.shape(z)
    for i in range(rows * cols):
        ax = axes[i // cols][i % cols]
        if i >= n:
            ax.set_visible(False)
            continue
        ax.plot(z, shape[i, 0], color="tab:blue", label="w (out of plane)")
        ax.plot(z, shape[i, 1], color="tab:orange", ls="--", label="v (in plane)")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_title(f"{modes.labels[i]}, {modes.frequencies_hz[i]:.4g} Hz", fontsize=9)
        ax.set_xlabel("r/L")
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(fontsize=7)
    fig.suptitle(title or f"Mode shapes at {modes.rpm:g} rpm", fontsize=10)
    fig.tight_layout()
    return fig


def plot_adjudication_errors(adjudication, *, title: str | None = None):
    """Each model's frequency error (%) against the exact beam, per mode, against tip
    deflection; single-mode solid, N-mode thin, one panel per (mode, rpm)."""
    keys = list(dict.fromkeys((r["mode"], r["rpm"]) for r in adjudication.rows))
    cols = min(len(keys), 3) or 1
    rows = max(1, -(-len(keys) // cols))
    fig = new_figure(figsize=(4.2 * cols, 3.2 * rows))
    axes = fig.subplots(rows, cols, squeeze=False)
    for k, (mode, rpm) in enumerate(keys):
        ax = axes[k // cols][k % cols]
        sel = [r for r in adjudication.rows if r["mode"] == mode and r["rpm"] == rpm]
        for model in adjudication.models:
            for kind, lw in (("single", 1.8), ("nmode", 0.9)):
                pts = [
                    (r["tip_deflection_m"], 100.0 * r[f"error_{kind}"])
                    for r in sel
                    if r["model"] == model and r.get(f"error_{kind}") is not None
                ]
                if pts:
                    x, y = zip(*sorted(pts))
                    tag = "" if kind == "single" else f", N={adjudication.n_modes}"
                    style = line_kw(model, lw=lw, marker="o", ms=3)
                    ax.plot(x, y, label=model + tag, **style)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_title(f"{mode}, {rpm:g} rpm", fontsize=9)
        ax.set_xlabel("tip deflection (m)")
        ax.set_ylabel("error (%)")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=6, ncol=2)
    for k in range(len(keys), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.suptitle(title or "Model frequency error against the exact beam", fontsize=10)
    fig.tight_layout()
    return fig
