"""Figures 7-12: nonlinear frequency versus speed and versus amplitude."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import new_figure
from .style import APPROX_MARKERS, line_kw

__all__ = ["plot_backbones", "plot_frequency_vs_speed", "split_panels"]


def plot_frequency_vs_speed(curves, *, title: str | None = None) -> Any:
    """Figs. 7-9: ``omega/omega_n`` versus ``Omega`` per model (CM ends at its critical speed).

    Models are drawn in Table 1's order with the styles of :mod:`rotbeam.plots.style`;
    a dotted line over a dashed one stays visible where two models coincide (PM, KM).
    """
    fig = new_figure(figsize=(6, 4.2))
    ax = fig.subplots()
    for z, (name, res) in enumerate(curves.results.items()):
        ax.plot(
            curves.speed_ratio,
            res.frequency_ratio,
            lw=1.8,
            label=name,
            zorder=2 + z,
            **line_kw(name),
        )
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


def split_panels(ranges: dict[str, tuple[float, float]], ratio: float = 3.0) -> list[list[str]]:
    """Group curves whose value ranges are far apart, for panels with their own y axes.

    ``ranges[name] = (low, high)``. The curves are ordered by their middle; where the
    largest gap between neighbouring groups exceeds ``ratio`` times the larger group's
    own span, the curves are split there (top group first). One group means one panel.
    """
    names = sorted(ranges, key=lambda n: sum(ranges[n]))
    if len(names) < 2:
        return [names[::-1]]
    best, at = 0.0, None
    for k in range(1, len(names)):
        lo, hi = names[:k], names[k:]
        gap = min(ranges[n][0] for n in hi) - max(ranges[n][1] for n in lo)
        span = max(max(ranges[n][1] for n in g) - min(ranges[n][0] for n in g) for g in (lo, hi))
        score = gap / max(span, 1e-12)
        if gap > 0 and score > best:
            best, at = score, k
    if at is None or best < ratio:
        return [names[::-1]]
    return [names[at:][::-1], names[:at][::-1]]


def plot_backbones(backbones: Sequence, *, title: str | None = None) -> Any:
    """Figs. 10-12: ``omega/omega_n`` versus tip amplitude per model.

    Exact period integral thick; approximations thin, same colour and dash, with the
    method's marker. A model whose curve lies far from the others (KPM's linear
    frequency is 1.4 times PM's) gets its own panel above, so that the others are not
    squashed onto one line (:func:`split_panels`).
    """
    ranges = {}
    for bb in backbones:
        f = np.asarray(bb.results["exact"].frequency_ratio, dtype=float)
        f = f[np.isfinite(f)]
        if f.size:
            ranges[bb.model] = (float(f.min()), float(f.max()))
    groups = split_panels(ranges) if ranges else [[bb.model for bb in backbones]]
    fig = new_figure(figsize=(6, 4.2 if len(groups) == 1 else 5.2))
    if len(groups) == 1:
        axes = [fig.subplots()]
    else:
        sizes = [len(g) for g in groups]
        axes = list(
            fig.subplots(
                len(groups), 1, sharex=True, gridspec_kw={"height_ratios": sizes, "hspace": 0.08}
            )
        )
    panel = {name: axes[i] for i, g in enumerate(groups) for name in g}
    for bb in backbones:
        ax = panel.get(bb.model, axes[-1])
        for method, res in bb.results.items():
            if method == "exact":
                ax.plot(
                    bb.amplitude,
                    res.frequency_ratio,
                    lw=2.0,
                    label=f"{bb.model} exact",
                    **line_kw(bb.model),
                )
            else:
                ax.plot(
                    bb.amplitude,
                    res.frequency_ratio,
                    lw=0.8,
                    marker=APPROX_MARKERS.get(method, "."),
                    ms=4,
                    markevery=max(1, bb.amplitude.size // 8),
                    label=f"{bb.model} {method}",
                    **line_kw(bb.model),
                )
    first = backbones[0]
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5, ncol=2)
        ax.set_ylabel(r"$\omega/\omega_n$")
    axes[-1].set_xlabel("tip amplitude $A$ (tip deflection / $l$)")
    if len(axes) > 1:  # a broken y axis: the panels show separate frequency bands
        axes[0].spines["bottom"].set_visible(False)
        axes[-1].spines["top"].set_visible(False)
        axes[0].tick_params(bottom=False)
    axes[0].set_title(
        title
        or f"Backbone, mode {first.mode}, $\\Omega$ = {first.speed_ratio:g} (held speed)"
        + (" - panels with separate frequency axes" if len(axes) > 1 else ""),
        fontsize=9,
    )
    if np.all([np.isfinite(b.results["exact"].frequency_ratio).any() for b in backbones]):
        axes[-1].set_xlim(first.amplitude.min(), first.amplitude.max())
    return fig
