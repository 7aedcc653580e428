"""Figures of the adjudication: model error against the exact reference."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from . import new_figure
from .style import line_kw, model_style

__all__ = ["error_figure", "error_figure_from_rows"]

BASIS: dict[str, dict[str, Any]] = {"1": {"lw": 0.9, "mfc": "white"}, "N": {"lw": 2.0}}
"""Single-mode model (eq. 38): thin line, open markers; N-mode model: thick, filled."""


def error_figure(result: Any) -> Any:
    """Figure of a :class:`~rotbeam.reference.adjudicate.Adjudication` (error_figure_from_rows)."""
    o = result.options
    return error_figure_from_rows(
        result.rows, modes=o.modes, speed_ratios=o.speed_ratios, n_modes=o.n_modes, models=o.models
    )


def error_figure_from_rows(
    rows: Sequence[dict],
    *,
    modes: Sequence[int],
    speed_ratios: Sequence[float],
    n_modes: int,
    models: Sequence[str],
) -> Any:
    """Rows = modes, columns = speed ratios: relative frequency error (%) vs tip amplitude.

    ``rows`` hold ``mode``, ``speed_ratio``, ``tip_amplitude``, ``reference`` and, per
    model, ``<model>_1`` and ``<model>_N`` (frequency ratios). Colour and dash = model
    (:mod:`rotbeam.plots.style`); single mode thin with open markers, ``n_modes`` modes
    thick with filled ones. Points without a value are left out (CM beyond its false
    critical speed). Each row's x axis is that mode's own tip amplitude.
    """
    fig = new_figure(figsize=(3.7 * len(speed_ratios), 2.9 * len(modes) + 0.6))
    axes = fig.subplots(len(modes), len(speed_ratios), squeeze=False, sharex="row", sharey=True)
    top, bottom = 0.0, 0.0
    for i, mode in enumerate(modes):
        for j, speed in enumerate(speed_ratios):
            ax = axes[i][j]
            sel = [r for r in rows if r["mode"] == mode and r["speed_ratio"] == speed]
            for name in models:
                for key, basis in ((f"{name}_1", "1"), (f"{name}_N", "N")):
                    pts = [
                        (r["tip_amplitude"], 100 * (r[key] / r["reference"] - 1.0))
                        for r in sel
                        if math.isfinite(r[key]) and math.isfinite(r["reference"])
                    ]
                    if pts:
                        x, y = zip(*pts)
                        top, bottom = max(top, *y), min(bottom, *y)
                        ax.plot(
                            x,
                            y,
                            marker=model_style(name).marker,
                            ms=3.5,
                            **line_kw(name),
                            **BASIS[basis],
                        )
            ax.axhline(0.0, color="0.4", lw=0.6)
            ax.set_yscale("symlog", linthresh=0.1)
            ax.grid(alpha=0.3, which="major")
            ax.set_title(f"mode {mode}, Ω = {speed:g}", fontsize=9)
            ax.set_xlabel(f"mode-{mode} tip amplitude / l", fontsize=8)
            if j == 0:
                ax.set_ylabel("error vs exact beam (%)", fontsize=8)
    # shared y axis; a factor 3 of margin on the symlog scale keeps KPM off the frame
    axes[0][0].set_ylim(min(3.0 * bottom, -1.0), max(3.0 * top, 1.0))
    handles = []
    for name in models:
        for basis, tag in (("1", "1 mode"), ("N", f"{n_modes} modes")):
            (h,) = axes[0][0].plot(
                [], [], marker=model_style(name).marker, ms=4, **line_kw(name), **BASIS[basis]
            )
            h.set_label(f"{name}, {tag}")
            handles.append(h)
    fig.legend(handles=handles, loc="lower center", ncol=len(models), fontsize=7, frameon=False)
    fig.suptitle(
        "Held hub speed: f_model / f_exact - 1 (Exudyn ANCF reference); "
        "thin, open: single mode (eq. 38); thick, filled: N modes",
        fontsize=9,
    )
    fig.tight_layout(rect=(0, 0.07, 1, 0.97))
    return fig
