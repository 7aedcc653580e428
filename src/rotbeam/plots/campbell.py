"""Blade figures: the Campbell diagram (Hz against rpm, excitation lines, operating range,
margins at rated) and mode shapes."""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import new_figure

FAMILY_STYLE = {"flap": "-", "edge": "--", "torsion": "-.", "axial": ":"}
"""Line style of a mode by its family (the last word of its label); others solid."""

CHART_HEADROOM = 1.12
"""The chart's top, relative to the highest excitation line's frequency at the fastest
speed: modes above it cannot meet a line and are listed beside the chart instead of
compressing the band that matters."""

_LABEL_GAP_PT = 10.0  # smallest distance between two excitation-line labels (points)


def family_style(label: str) -> str:
    """The line style of a mode labelled ``label`` ("1st flap" -> ``"-"``).

    Parameters
    ----------
    label : str
        A mode label ending in its family.

    Returns
    -------
    str
        A Matplotlib line style.
    """
    return FAMILY_STYLE.get(label.split()[-1], "-")


def _spread(values: Sequence[float], gap: float, low: float, high: float) -> list[float]:
    """Move sorted positions apart to at least ``gap``, inside ``[low, high]`` if they fit."""
    order = np.argsort(values)
    pos = np.asarray(values, dtype=float)[order].copy()
    for k in range(1, pos.size):
        pos[k] = max(pos[k], pos[k - 1] + gap)
    if pos.size and pos[-1] > high:
        pos[-1] = high
        for k in range(pos.size - 2, -1, -1):
            pos[k] = min(pos[k], pos[k + 1] - gap)
    out = np.empty_like(pos)
    out[order] = np.maximum(pos, low) if pos.size else pos
    return list(out)


def _speed_mark(ax: Any, rpm: float, name: str, top: float, *, lw: float, ls: str, ha: str) -> None:
    """A green vertical line at an operating speed with ``"NAME RPM rpm"`` written along
    it from the top: on its left (``ha="right"``) or on its right (``ha="left"``)."""
    ax.axvline(rpm, color="tab:green", lw=lw, ls=ls, zorder=2)
    ax.annotate(
        f"{name} {rpm:g} rpm",
        (rpm, top),
        xytext=(-3 if ha == "right" else 3, -4),
        textcoords="offset points",
        rotation=90,
        ha=ha,
        va="top",
        fontsize=8,
        color="tab:green",
    )


def _nearest_lines(result: Any, label: str) -> tuple[dict | None, dict | None]:
    """The margins of ``label`` to the nearest line below and above it at rated."""
    rows = [m for m in result.margins if m["mode"] == label]
    below = [m for m in rows if m["margin_percent"] >= 0]
    above = [m for m in rows if m["margin_percent"] < 0]
    return (
        min(below, key=lambda m: m["margin_percent"]) if below else None,
        max(above, key=lambda m: m["margin_percent"]) if above else None,
    )


def margin_lines(result: Any) -> list[str]:
    """One line per mode: its frequency at rated and its margins to the nearest lines.

    Parameters
    ----------
    result : CampbellResult
        A diagram with an operating range.

    Returns
    -------
    list of str
        E.g. ``"1st flap 0.7434 Hz: 3P +22.9 %, 4P -7.84 %"``; empty without margins.
    """
    out = []
    for label in result.labels:
        below, above = _nearest_lines(result, label)
        parts = [f"{m['harmonic']}P {m['margin_percent']:+.3g} %" for m in (below, above) if m]
        f = (below or above or {}).get("frequency_hz")
        if f is not None:
            out.append(f"{label} {f:.4g} Hz: " + ", ".join(parts))
    return out


def plot_campbell(result: Any, *, title: str | None = None, harmonics: Sequence[int] | None = None):
    """Plot a :class:`rotbeam.modes.campbell.CampbellResult`.

    Excitation lines ``h P`` (grey, labelled at their ends, labels kept apart), the
    operating range (shaded, cut-in to rated) and the rated speed, the exclusion bands
    (when checked) with the stretches of modes inside them in red, crossings (filled
    inside the operating range, open outside) and, beside the chart, the legend and
    each mode's margins to its nearest lines at rated.

    Parameters
    ----------
    result : CampbellResult
        The diagram.
    title : str, optional
        Title; default ``"Campbell diagram: <result.title>"``.
    harmonics : sequence of int, optional
        Lines drawn; default those the result was checked against.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    hs = tuple(harmonics if harmonics is not None else result.harmonics)
    fig = new_figure(figsize=(10.5, 5.6))
    grid = fig.add_gridspec(1, 2, width_ratios=(3.1, 1.35), wspace=0.04)
    ax, side = fig.add_subplot(grid[0]), fig.add_subplot(grid[1])
    side.axis("off")
    rpm = result.rpm
    f = result.frequencies_hz
    rmax = float(rpm.max()) if rpm.max() > 0 else 1.0
    lines_top = max(hs) * rmax / 60.0 if hs else 0.0
    lowest = float(np.max(f[0])) if f.size else 1.0
    top = max(CHART_HEADROOM * lines_top, 1.1 * lowest) if f.size else 1.0
    ax.set_xlim(0.0, rmax)
    ax.set_ylim(0.0, top)
    op = result.operating
    handles: list[Any] = []
    if op is not None:
        ax.axvspan(op.low, op.rated_rpm, color="tab:green", alpha=0.09, lw=0, zorder=0)
        _speed_mark(ax, op.rated_rpm, "rated", top, lw=1.2, ls="--", ha="right")
        if op.cut_in_rpm is not None:
            _speed_mark(ax, op.cut_in_rpm, "cut-in", top, lw=1.0, ls=":", ha="left")
        where = "cut-in to rated" if op.cut_in_rpm is not None else "0 to rated"
        handles.append(Patch(color="tab:green", alpha=0.2, label=f"operating range ({where})"))
    span = np.array([0.0, rmax])
    exclusion = result.exclusion
    if exclusion is not None:
        x = exclusion["percent"] / 100.0
        for h in hs:
            ax.fill_between(
                span, (1 - x) * h * span / 60, (1 + x) * h * span / 60, color="0.55",
                alpha=0.12, lw=0, zorder=1,
            )  # fmt: skip
        handles.append(Patch(color="0.55", alpha=0.25, label=f"exclusion band +-{x * 100:g} %"))
    # excitation lines and their labels: at the right edge, or at the top where they leave
    right: list[tuple[int, float]] = []
    upper: list[tuple[int, float]] = []
    for h in hs:
        ax.plot(span, h * span / 60.0, color="0.55", lw=0.8, zorder=1)
        end = h * rmax / 60.0
        (right if end <= top else upper).append((h, end if end <= top else top * 60.0 / h))
    height = ax.get_window_extent().height or 300.0
    width = ax.get_window_extent().width or 500.0
    y_pos = _spread([y for _, y in right], _LABEL_GAP_PT / height * top, 0.0, top)
    for (h, _), y in zip(right, y_pos):
        ax.annotate(
            f"{h}P", (rmax, y), xytext=(3, 0), textcoords="offset points",
            va="center", ha="left", fontsize=8, color="0.35", annotation_clip=False,
        )  # fmt: skip
    x_pos = _spread([xx for _, xx in upper], 1.8 * _LABEL_GAP_PT / width * rmax, 0.0, rmax)
    for (h, _), xx in zip(upper, x_pos):
        ax.annotate(
            f"{h}P", (xx, top), xytext=(0, 2), textcoords="offset points",
            va="bottom", ha="center", fontsize=8, color="0.35", annotation_clip=False,
        )  # fmt: skip
    colors = _colors()
    off_chart = []
    for i, label in enumerate(result.labels):
        if np.min(f[i]) > top:
            off_chart.append(label)
            continue
        (line,) = ax.plot(
            rpm, f[i], family_style(label), lw=1.8, color=colors[i % len(colors)],
            marker="." if rpm.size < 12 else None, label=label, zorder=3,
        )  # fmt: skip
        handles.append(line)
    if exclusion is not None:
        for item in exclusion["violations"]:
            i = result.labels.index(item["mode"])
            xs = np.linspace(item["rpm_from"], item["rpm_to"], 40)
            ax.plot(xs, np.interp(xs, rpm, f[i]), color="tab:red", lw=4.0, alpha=0.55, zorder=4)
        if exclusion["violations"]:
            handles.append(Line2D([], [], color="tab:red", lw=4, alpha=0.55,
                                  label="mode inside a band"))  # fmt: skip
    inside = [c for c in result.crossings if c.get("in_operating_range")]
    outside = [c for c in result.crossings if not c.get("in_operating_range")]
    for group, face, name in (
        (inside, "tab:red", "crossing in the operating range"),
        (outside, "none", "crossing" if op is None else "crossing outside it"),
    ):
        if group:
            (mark,) = ax.plot(
                [c["rpm"] for c in group], [c["frequency_hz"] for c in group], "o",
                mfc=face, mec="tab:red" if face != "none" else "k", ms=7, zorder=5, label=name,
            )  # fmt: skip
            handles.append(mark)
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.grid(alpha=0.3)
    name = result.title or result.blade
    text = title if title is not None else "Campbell diagram\n" + "\n".join(textwrap.wrap(name, 90))
    ax.set_title(text, fontsize=10, pad=14)
    side.legend(handles=handles, loc="upper left", fontsize=8, frameon=False,
                bbox_to_anchor=(0.02, 1.0))  # fmt: skip
    drawn = [lab for lab in result.labels if lab not in off_chart]
    notes = []
    if result.margins and op is not None:
        notes.append(f"Margins at rated {op.rated_rpm:g} rpm ({op.rated_source}):")
        notes += _capped([m for m in margin_lines(result) if _label_of(m, result.labels) in drawn])
    if off_chart:
        notes += ["", "Above the chart (no line reaches them):"]
        rows = margin_lines(result) if result.margins else []
        by = {_label_of(m, result.labels): m for m in rows}
        notes += _capped(
            [
                by.get(lab, f"{lab} {np.min(f[result.labels.index(lab)]):.3g} Hz")
                for lab in off_chart
            ]
        )
    outside_model = [x["mode"] for x in result.validity if x.get("within_model") is False]
    if outside_model:
        low = min(
            (x for x in result.validity if x.get("within_model") is False),
            key=lambda x: x["frequency_hz"],
        )
        notes += ["", f"Outside the beam model (shear and rotary inertia > 1 %): "
                  f"{len(outside_model)} modes, the lowest the {low['mode']} at "
                  f"{low['frequency_hz']:.3g} Hz"]  # fmt: skip
    if notes:
        wrapped = [w for line in notes for w in (textwrap.wrap(line, 46) or [""])]
        side.text(0.02, 0.02, "\n".join(wrapped), fontsize=7.5, va="bottom", ha="left",
                  transform=side.transAxes)  # fmt: skip
    return fig


MAX_SIDE_LINES = 8
"""Most modes listed beside the chart per list (the rest are counted)."""


def _capped(lines: list[str]) -> list[str]:
    if len(lines) <= MAX_SIDE_LINES:
        return lines
    return lines[: MAX_SIDE_LINES - 1] + [f"... and {len(lines) - MAX_SIDE_LINES + 1} more"]


def _label_of(line: str, labels: Sequence[str]) -> str:
    """The mode label a :func:`margin_lines` line starts with."""
    return next((lab for lab in labels if line.startswith(lab + " ")), "")


def _colors() -> list[str]:
    from matplotlib import rcParams

    return list(rcParams["axes.prop_cycle"].by_key()["color"])


def plot_mode_shapes(modes, *, title: str | None = None):
    """``w`` (out of the plane of rotation) and ``v`` (in it) of each mode, unit tip.

    Parameters
    ----------
    modes : BladeModes
        The modes.
    title : str, optional
        Title; default the blade and speed.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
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
