"""Frequency-response figures: stable solid, unstable dashed, folds marked, backbone overlaid."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import pyplot

__all__ = ["plot_paper_figure", "plot_response"]

_STYLES = {"PM": ("-", "C0"), "KM": (":", "C1"), "KPM": ("-.", "C2"), "CM": ("--", "C3")}


def _runs(mask: np.ndarray) -> list[slice]:
    """Maximal runs of equal values in ``mask`` as slices, overlapping by one point."""
    if mask.size == 0:
        return []
    cuts = np.flatnonzero(mask[1:] != mask[:-1]) + 1
    starts = np.concatenate([[0], cuts])
    ends = np.concatenate([cuts, [mask.size]])
    return [slice(max(s - 1, 0) if i else s, e) for i, (s, e) in enumerate(zip(starts, ends))]


def plot_response(
    curve,
    backbone=None,
    *,
    ax: Any = None,
    color: str | None = "C0",
    label: str | None = None,
    linestyle: str = "-",
) -> Any:
    """Draw one :class:`~rotbeam.response.ResponseCurve` (and optionally its backbone).

    Stable parts use ``linestyle``, unstable parts are dashed; folds are marked with
    open circles; the backbone (a :class:`~rotbeam.response.BackboneResult`) is a thin
    grey line. Returns the figure.
    """
    plt = pyplot()
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.0, 4.2))
    else:
        fig = ax.figure
    first = True
    for idx in curve.branches():
        w, a, st = curve.frequency[idx], curve.amplitude[idx], curve.stable[idx]
        for sl in _runs(st):
            stable = bool(st[sl.stop - 1]) if sl.stop - sl.start > 1 else bool(st[sl.start])
            ax.plot(
                w[sl],
                a[sl],
                color=color,
                linestyle=linestyle if stable else "--",
                lw=1.4 if stable else 1.0,
                label=label if first and stable else None,
            )
            if stable:
                first = False
    if curve.folds:
        ax.plot(
            [f.frequency for f in curve.folds],
            [f.amplitude for f in curve.folds],
            "o",
            mfc="none",
            color=color,
            ms=5,
        )
    if backbone is not None:
        ok = np.isfinite(backbone.frequency)
        ax.plot(backbone.frequency[ok], backbone.amplitude[ok], color="0.45", lw=0.9, zorder=0)
    ax.set_xlabel(r"excitation frequency $w/\omega_n$")
    ax.set_ylabel(r"amplitude $\max|q|$ (tip deflection / $l$)")
    lo, hi = curve.freq_range
    if np.isfinite(lo) and np.isfinite(hi):
        ax.set_xlim(lo, hi)
    return fig


def plot_paper_figure(data) -> Any:
    """Draw one of Figs. 13-15 from :func:`rotbeam.response.paper_figure` output."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for model, curve in data.curves.items():
        ls, color = _STYLES.get(model, ("-", None))
        plot_response(
            curve, data.backbones.get(model), ax=ax, color=color, label=model, linestyle=ls
        )
    top = max((float(np.max(c.amplitude)) for c in data.curves.values() if len(c)), default=1.0)
    ax.set_ylim(0.0, 1.05 * top)
    ax.set_title(
        f"Fig. {data.figure_number}: mode {data.mode}, "
        rf"$\Omega$ = {data.speed_ratio:g}, F = {data.force:.3g}, "
        rf"$\zeta$ = {data.damping:g} (dashed: unstable, o: folds, grey: backbones)",
        fontsize=8,
    )
    ax.legend()
    return fig
