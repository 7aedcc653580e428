"""Frequency-response figures: stable lines, unstable parts thin and faded, folds marked."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure
from .style import line_kw

__all__ = ["UNSTABLE", "plot_response"]

UNSTABLE = {"lw": 0.8, "alpha": 0.4}
"""Floquet-unstable parts: the curve's own colour and dash, thin and faded."""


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
    model: str | None = None,
    label: str | None = None,
) -> Any:
    """Draw one :class:`~rotbeam.response.ResponseCurve` (and optionally its backbone).

    Colour and dash are those of ``model`` (:mod:`rotbeam.plots.style`; default the
    curve's own model); stable parts are drawn at full weight, Floquet-unstable parts
    thin and faded (:data:`UNSTABLE`); folds are open circles; the backbone (a
    :class:`~rotbeam.response.BackboneResult`) is a thin grey line. Returns the figure.
    """
    if ax is None:
        fig = new_figure(figsize=(6.0, 4.2))
        ax = fig.subplots()
    else:
        fig = ax.figure
    name = model or getattr(curve, "model", None) or ""
    style = line_kw(name)
    first = True
    for idx in curve.branches():
        w, a, st = curve.frequency[idx], curve.amplitude[idx], curve.stable[idx]
        for sl in _runs(st):
            stable = bool(st[sl.stop - 1]) if sl.stop - sl.start > 1 else bool(st[sl.start])
            extra = {"lw": 1.5} if stable else UNSTABLE
            ax.plot(w[sl], a[sl], label=label if first and stable else None, **style, **extra)
            if stable:
                first = False
    if curve.folds:
        ax.plot(
            [f.frequency for f in curve.folds],
            [f.amplitude for f in curve.folds],
            "o",
            mfc="none",
            color=style["color"],
            ms=5,
        )
    if backbone is not None:
        ok = np.isfinite(backbone.frequency)
        ax.plot(backbone.frequency[ok], backbone.amplitude[ok], color="0.55", lw=0.8, zorder=0)
    ax.set_xlabel(r"excitation frequency $w/\omega_n$")
    ax.set_ylabel(r"amplitude $\max|q|$ (tip deflection / $l$)")
    lo, hi = curve.freq_range
    if np.isfinite(lo) and np.isfinite(hi):
        ax.set_xlim(lo, hi)
    return fig
