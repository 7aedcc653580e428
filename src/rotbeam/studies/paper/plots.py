"""Figures of the paper reproduction beyond the generic ones of :mod:`rotbeam.plots`.

Figs. 13-15 (:func:`plot_paper_figure`) and rotbeam's additions. Model colours, dashes
and markers come from :mod:`rotbeam.plots.style`; the hub (held or free) is told by the
line width, a diverged run by the :data:`~rotbeam.plots.style.DIVERGED` marker.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ...plots import new_figure
from ...plots.response import UNSTABLE, plot_response
from ...plots.style import APPROX_MARKERS, DIVERGED, line_kw, model_style

__all__ = [
    "plot_approximation_errors",
    "plot_cascade_peaks",
    "plot_linear_held_free",
    "plot_paper_figure",
]

HELD_LW, FREE_LW = 0.9, 2.0
"""Line widths of the held-hub (eq. 37) and free-hub (coupled eq. 36) linear curves."""


def _proxy(ax: Any, **kw: Any) -> Any:
    """An invisible line that only gives the legend an entry."""
    (line,) = ax.plot([], [], **kw)
    return line


def _row(n: int, height: float = 3.6) -> tuple[Any, Sequence[Any]]:
    fig = new_figure(figsize=(4.0 * n, height))
    return fig, fig.subplots(1, n, squeeze=False)[0]


def _ratio(squared: np.ndarray) -> np.ndarray:
    """A frequency ratio from its square, NaN where the square is not positive (unstable)."""
    return np.where(squared > 0, np.sqrt(np.abs(squared)), np.nan)


def _speed_panel(ax: Any, mode: int) -> None:
    """Title, speed-ratio axis, grid and zero floor of one mode's panel."""
    ax.set_title(f"mode {mode}", fontsize=9)
    ax.set_xlabel(r"$\Omega = \dot\theta/\omega_n$")
    ax.grid(alpha=0.3)
    ax.set_ylim(bottom=0)


def plot_linear_held_free(
    speed: np.ndarray, curves: Mapping[tuple[str, int, str], np.ndarray], modes: Sequence[int]
) -> Any:
    """Linear ``omega/omega_n`` versus ``Omega`` per mode: free hub thick, held hub thin.

    ``curves[(model, mode, hub)]`` is the squared frequency ratio over ``speed``.
    """
    fig, axes = _row(len(modes))
    for ax, mode in zip(axes, modes):
        for (model, m, hub), r2 in curves.items():
            if m != mode:
                continue
            lw = HELD_LW if hub == "held" else FREE_LW
            ax.plot(speed, _ratio(r2), lw=lw, label=f"{model} {hub}", **line_kw(model))
        _speed_panel(ax, mode)
    axes[0].set_ylabel(r"linear $\omega/\omega_n$")
    axes[-1].legend(fontsize=6, ncol=2)
    fig.suptitle(
        "Linear frequency: free hub (coupled eq. 36, thick) and held hub speed (eq. 37, thin)",
        fontsize=9,
    )
    return fig


def plot_approximation_errors(
    amplitude: np.ndarray, errors: Mapping[tuple[str, int, str], np.ndarray], modes: Sequence[int]
) -> Any:
    """Relative error of each approximation against the exact period integral, per mode.

    Model = colour and dash, method = marker.
    """
    fig, axes = _row(len(modes))
    every = max(1, len(amplitude) // 8)
    for ax, mode in zip(axes, modes):
        for (model, m, method), err in errors.items():
            if m != mode:
                continue
            ax.semilogy(
                amplitude,
                np.abs(err) + 1e-17,
                lw=1.0,
                marker=APPROX_MARKERS.get(method, "."),
                ms=4,
                markevery=every,
                label=f"{model} {method}",
                **line_kw(model),
            )
        ax.set_title(f"mode {mode}", fontsize=9)
        ax.set_xlabel("tip amplitude $A$")
        ax.set_ylim(1e-8, 1.0)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("|approximate / exact - 1|")
    axes[-1].legend(fontsize=6, ncol=3)
    fig.suptitle(
        r"Error of the approximations (ttm1, ttm2, hb1) against the exact period "
        r"integral, $\Omega$ held",
        fontsize=9,
    )
    return fig


def plot_cascade_peaks(cascades: Mapping[int, Any]) -> Any:
    """Spin-up peak frequencies per mode and model against the free/held linear curves."""
    modes = sorted(cascades)
    fig, axes = _row(len(modes), 3.9)
    for ax, mode in zip(axes, modes):
        cas = cascades[mode]
        diverged = False
        for i, name in enumerate(cas.models):
            st = model_style(name)
            ok = cas.status[i] == "ok"
            ax.plot(
                cas.speed_ratio[ok],
                cas.peak_frequency_ratio[i][ok],
                st.marker,
                ms=3.5,
                color=st.color,
                label=name,
            )
            if (~ok).any():
                diverged = True
                ax.plot(cas.speed_ratio[~ok], np.zeros((~ok).sum()), clip_on=False, **DIVERGED)
            for sq, lw in (
                (cas.free_frequency_squared_ratio[i], FREE_LW),
                (cas.held_frequency_squared_ratio[i], HELD_LW),
            ):
                ax.plot(cas.speed_ratio, _ratio(sq), lw=lw, alpha=0.8, **line_kw(name))
        _proxy(ax, color="0.3", lw=FREE_LW, label="free hub, linear")
        _proxy(ax, color="0.3", lw=HELD_LW, label="held hub, eq. 37")
        if diverged:
            _proxy(ax, label="diverged run", **DIVERGED)
        _speed_panel(ax, mode)
        ax.legend(fontsize=6)
    axes[0].set_ylabel(r"peak $\omega/\omega_n$")
    fig.suptitle(
        "Spin-up peaks (markers); linear frequency, free hub (thick) and held hub (thin)",
        fontsize=9,
    )
    return fig


def plot_paper_figure(data: Any) -> Any:
    """Draw one of Figs. 13-15 from :func:`rotbeam.studies.paper.forced_figures.paper_figure`."""
    fig = new_figure(figsize=(6.4, 4.4))
    ax = fig.subplots()
    for model, curve in data.curves.items():
        plot_response(curve, data.backbones.get(model), ax=ax, model=model, label=model)
    _proxy(ax, color="0.3", label="Floquet-unstable (thin, faded)", **UNSTABLE)
    _proxy(ax, color="0.3", marker="o", mfc="none", ls="none", label="fold")
    _proxy(ax, color="0.55", lw=0.8, label="HB backbone")
    top = max((float(np.max(c.amplitude)) for c in data.curves.values() if len(c)), default=1.0)
    ax.set_ylim(0.0, 1.05 * top)
    ax.set_title(
        f"Fig. {data.figure_number}: mode {data.mode}, "
        rf"$\Omega$ = {data.speed_ratio:g}, F = {data.force:.3g}, $\zeta$ = {data.damping:g}",
        fontsize=9,
    )
    ax.legend(fontsize=7)
    return fig
