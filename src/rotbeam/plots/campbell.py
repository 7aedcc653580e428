"""Blade figures: the Campbell diagram (Hz against rpm, 1P..6P lines) and mode shapes."""

from __future__ import annotations

import numpy as np

from . import new_figure

FAMILY_STYLE = {"flap": "-", "edge": "--"}


def plot_campbell(result, *, title: str | None = None, harmonics=(1, 2, 3, 4, 5, 6)):
    """Plot a :class:`rotbeam.modes.campbell.CampbellResult`; crossings with ``h P`` are circled."""
    fig = new_figure(figsize=(8, 4.8))
    ax = fig.subplots()
    rpm = result.rpm
    top = float(np.max(result.frequencies_hz)) * 1.08 if result.frequencies_hz.size else 1.0
    span = np.array([0.0, rpm.max() if rpm.max() > 0 else 1.0])
    for h in harmonics:
        ax.plot(span, h * span / 60.0, color="0.6", lw=0.8, zorder=1)
        end = min(span[1], top * 60.0 / h)
        ax.annotate(
            f"{h}P",
            (end, h * end / 60.0),
            color="0.4",
            fontsize=8,
            xytext=(2, 2),
            textcoords="offset points",
        )
    from matplotlib import rcParams

    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    for i, label in enumerate(result.labels):
        family = label.split()[-1]
        ax.plot(
            rpm,
            result.frequencies_hz[i],
            FAMILY_STYLE.get(family, "-"),
            lw=1.8,
            color=colors[i % len(colors)],
            marker="." if rpm.size < 12 else None,
            label=label,
            zorder=3,
        )
    if result.crossings:
        ax.plot(
            [c["rpm"] for c in result.crossings],
            [c["frequency_hz"] for c in result.crossings],
            "o",
            mfc="none",
            mec="k",
            ms=7,
            zorder=4,
            label="crossing",
        )
    ax.set_xlim(span)
    ax.set_ylim(0, top)
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(title if title is not None else f"Campbell diagram: {result.blade}")
    return fig


def plot_mode_shapes(modes, *, title: str | None = None):
    """``w`` (out of the plane of rotation) and ``v`` (in it) of each mode, unit tip."""
    fig = new_figure(figsize=(9, 3.8))
    axes = fig.subplots(1, 2, sharey=True)
    zeta = np.linspace(0.0, 1.0, 201)
    shapes = modes.shape(zeta)
    for i, label in enumerate(modes.labels):
        f = modes.frequencies_hz[i]
        for k, ax in enumerate(axes):
            ax.plot(zeta, shapes[i, k], lw=1.6, label=f"{label} ({f:.3f} Hz)")
    for ax, name in zip(axes, ("w: out of the plane of rotation", "v: in the plane of rotation")):
        ax.set_xlabel("r / L")
        ax.set_title(name, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("deflection / tip deflection")
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(title if title is not None else f"{modes.blade.name} at {modes.rpm:g} rpm")
    return fig
