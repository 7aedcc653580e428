"""Figures of the adjudication: model error against the exact reference."""

from __future__ import annotations

import math

from . import pyplot

_COLORS = {"CM": "tab:blue", "PM": "tab:red", "KM": "tab:green", "KPM": "tab:purple"}


def error_figure(result):
    """Rows = modes, columns = speed ratios: relative frequency error (%) vs amplitude.

    Colour = model, dashed = single mode (eq. 38, exact), solid = N modes;
    missing points have no value (CM beyond its false critical speed).
    """
    plt = pyplot()
    modes, speeds = result.options.modes, result.options.speed_ratios
    fig, axes = plt.subplots(
        len(modes),
        len(speeds),
        figsize=(3.6 * len(speeds), 2.8 * len(modes)),
        squeeze=False,
        sharex=True,
    )
    n = result.options.n_modes
    for i, mode in enumerate(modes):
        for j, speed in enumerate(speeds):
            ax = axes[i][j]
            rows = [r for r in result.rows if r["mode"] == mode and r["speed_ratio"] == speed]
            for name in result.options.models:
                for key, style, tag in ((f"{name}_1", "--", "1"), (f"{name}_N", "-", str(n))):
                    pts = [
                        (r["mode1_amplitude"], 100 * (r[key] / r["reference"] - 1.0))
                        for r in rows
                        if math.isfinite(r[key]) and math.isfinite(r["reference"])
                    ]
                    if pts:
                        x, y = zip(*pts)
                        ax.plot(
                            x,
                            y,
                            style,
                            color=_COLORS.get(name),
                            marker="o",
                            ms=3,
                            label=f"{name} {tag}-mode",
                        )
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_yscale("symlog", linthresh=0.1)
            ax.set_title(f"mode {mode}, Ω = {speed:g}", fontsize=9)
            if i == len(modes) - 1:
                ax.set_xlabel("mode-1 tip amplitude / l (equal slope)", fontsize=8)
            if j == 0:
                ax.set_ylabel("error vs reference (%)", fontsize=8)
    axes[0][0].legend(fontsize=6, ncol=2, loc="best")
    fig.suptitle("Held hub speed: f_model / f_exact - 1 (Exudyn ANCF reference)", fontsize=10)
    fig.tight_layout()
    return fig
