"""NNM figures: frequency against amplitude and energy, unstable parts dashed, branch points."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure
from .response import UNSTABLE
from .style import line_kw

__all__ = ["plot_nnm"]


def plot_nnm(result, *, x: str = "amplitude") -> Any:
    """Frequency ratio of an :class:`~rotbeam.nnm.NNMResult` against ``x``.

    ``x`` is ``"amplitude"`` (tip deflection / l, linear axis) or ``"energy"``
    (log axis). The model's colour and dash (:mod:`rotbeam.plots.style`); stable
    orbits at full weight, Floquet-unstable ones thin and faded, as in the response
    figures; branch points (internal resonances) are open circles labelled with the
    partner mode and the ratio.
    """
    fig = new_figure(figsize=(6.0, 4.0))
    ax = fig.subplots()
    style = line_kw(result.model)
    ok = np.flatnonzero(result.converged)
    order = ok[np.argsort(result.amplitude[ok], kind="stable")]
    xs = (result.amplitude if x == "amplitude" else result.energy)[order]
    ws = result.frequency_ratio[order]
    stable = (
        np.ones(order.size, bool) if result.stable is None else result.stable[order].astype(bool)
    )
    if x == "energy":
        keep = xs > 0
        xs, ws, stable = xs[keep], ws[keep], stable[keep]
    for flag, extra, name in ((True, {"lw": 1.5}, "stable"), (False, UNSTABLE, "unstable")):
        y = np.where(stable == flag, ws, np.nan)
        if flag is False:  # join the unstable stretches to their neighbours
            edge = np.convolve((stable == flag).astype(int), [1, 1, 1], "same") > 0
            y = np.where(edge, ws, np.nan)
        if np.any(np.isfinite(y)):
            ax.plot(xs, y, label=f"{result.model} NNM {result.mode}, {name}", **style, **extra)
    for bp in result.branch_points:
        bx = bp.amplitude
        if x == "energy":
            bx = float(np.interp(bp.amplitude, result.amplitude[order], result.energy[order]))
        ax.plot([bx], [bp.frequency_ratio], "o", mfc="none", color="k")
        ax.annotate(
            f"{bp.ratio} with mode {bp.partner_mode}",
            (bx, bp.frequency_ratio),
            textcoords="offset points",
            xytext=(4, 4),
            fontsize=8,
        )
    if x == "energy":
        ax.set_xscale("log")
        ax.set_xlabel("energy E / (m_b l^2 omega_n^2 / 4)")
    else:
        ax.set_xlabel("tip amplitude at the turning point, A = v(l)/l")
    ax.set_ylabel(f"frequency / omega_n,{result.mode}")
    ax.set_title(
        f"{result.model}, {result.n_modes} modes, NNM {result.mode}, "
        f"Omega = {result.speed_ratio:g}, H = {result.harmonics}",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.set_layout_engine("tight")
    return fig
