"""Figures of rotbeam's additions to the paper (the paper's own figures use rotbeam.plots)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..plots import pyplot
from ..plots.frequency import APPROX_STYLE, MODEL_STYLE

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..cascade import Cascade

__all__ = ["plot_approximation_errors", "plot_cascade_peaks", "plot_linear_held_free"]


def plot_linear_held_free(
    speed: np.ndarray, curves: Mapping[tuple[str, int, str], np.ndarray], modes: Sequence[int]
):
    """Linear ``omega/omega_n`` versus ``Omega`` per mode: held hub (thick), free hub (thin).

    ``curves[(model, mode, hub)]`` is the squared frequency ratio over ``speed``.
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, len(modes), figsize=(4.0 * len(modes), 3.6), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        for (model, m, hub), r2 in curves.items():
            if m != mode:
                continue
            color, ls = MODEL_STYLE.get(model, ("gray", "-"))
            y = np.where(r2 > 0, np.sqrt(np.abs(r2)), np.nan)
            ax.plot(
                speed,
                y,
                color=color,
                ls=ls,
                lw=2.0 if hub == "held" else 0.9,
                label=f"{model} {hub}",
            )
        ax.set_title(f"mode {mode}", fontsize=9)
        ax.set_xlabel(r"$\Omega = \dot\theta/\omega_n$")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0][0].set_ylabel(r"linear $\omega/\omega_n$")
    axes[0][-1].legend(fontsize=6, ncol=2)
    fig.suptitle(
        "Linear frequency: held hub speed (eq. 37, thick) and free hub (eq. 36, thin)", fontsize=9
    )
    return fig


def plot_approximation_errors(
    amplitude: np.ndarray, errors: Mapping[tuple[str, int, str], np.ndarray], modes: Sequence[int]
):
    """Relative error of each approximation against the exact period integral, per mode."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(modes), figsize=(4.0 * len(modes), 3.6), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        for (model, m, method), err in errors.items():
            if m != mode:
                continue
            color, _ = MODEL_STYLE.get(model, ("gray", "-"))
            ax.semilogy(
                amplitude,
                np.abs(err) + 1e-17,
                color=color,
                ls=APPROX_STYLE.get(method, "-"),
                lw=1.2,
                label=f"{model} {method}",
            )
        ax.set_title(f"mode {mode}", fontsize=9)
        ax.set_xlabel("tip amplitude $A$")
        ax.set_ylim(1e-8, 1.0)
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("|approximate / exact - 1|")
    axes[0][-1].legend(fontsize=6, ncol=3)
    fig.suptitle(
        r"Error of the approximations (ttm1, ttm2, hb1) against the exact period "
        r"integral, $\Omega$ held",
        fontsize=9,
    )
    return fig


def plot_cascade_peaks(cascades: Mapping[int, Cascade]) -> Figure:
    """Spin-up peak frequencies per mode and model against the free/held linear curves."""
    plt = pyplot()
    modes = sorted(cascades)
    fig, axes = plt.subplots(1, len(modes), figsize=(4.0 * len(modes), 3.6), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        cas = cascades[mode]
        for i, name in enumerate(cas.models):
            color, _ = MODEL_STYLE.get(name, ("gray", "-"))
            ok = cas.status[i] == "ok"
            ax.plot(
                cas.speed_ratio[ok],
                cas.peak_frequency_ratio[i][ok],
                "o",
                ms=3,
                color=color,
                label=name,
            )
            for sq, ls in (
                (cas.free_frequency_squared_ratio[i], "--"),
                (cas.held_frequency_squared_ratio[i], ":"),
            ):
                ax.plot(
                    cas.speed_ratio,
                    np.where(sq > 0, np.sqrt(np.abs(sq)), np.nan),
                    ls=ls,
                    color=color,
                    lw=0.9,
                )
        ax.set_title(f"mode {mode}", fontsize=9)
        ax.set_xlabel(r"$\Omega = \dot\theta/\omega_n$")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0][0].set_ylabel(r"peak $\omega/\omega_n$")
    axes[0][-1].legend(fontsize=7)
    fig.suptitle(
        "Spin-up peaks (markers); linear free hub (dashed) and held hub (dotted)", fontsize=9
    )
    return fig
