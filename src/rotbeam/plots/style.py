"""One colour, one line style and one marker per model, for every figure and the report.

The line styles are the paper's (Figs. 7-15: CM solid, PM dashed, KM dotted, KPM
dash-dot); every plotting function of rotbeam takes its model styles from
:data:`MODEL_STYLES`, and the report's captions describe the lines with
:func:`line_key`, so a caption always names the styles that are drawn. Other
distinctions (approximation method, hub held or free, stability) use markers and line
widths, and a model's growing bases shades of its own colour (:func:`shaded_line_kw`),
never another model's colour or dash. The reports' page style is the report engine's
(:mod:`rotbeam.studies.report.html`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "APPROX_MARKERS",
    "DIVERGED",
    "MARKER_WORDS",
    "MODEL_STYLES",
    "ModelStyle",
    "line_key",
    "line_kw",
    "marker_key",
    "shaded_line_kw",
    "model_style",
]


@dataclass(frozen=True)
class ModelStyle:
    """How one model is drawn: Matplotlib colour, dash pattern and marker, in words too."""

    color: str
    linestyle: str
    marker: str
    words: str


MODEL_STYLES: dict[str, ModelStyle] = {
    "CM": ModelStyle("black", "-", "o", "solid black"),
    "PM": ModelStyle("tab:blue", "--", "s", "dashed blue"),
    "KM": ModelStyle("tab:green", ":", "^", "dotted green"),
    "KPM": ModelStyle("tab:red", "-.", "D", "dash-dot red"),
}
"""Model name -> style (the paper's dash patterns; the colours are rotbeam's)."""

_OTHER = ModelStyle("tab:gray", "-", "v", "solid grey")

APPROX_MARKERS: dict[str, str] = {"ttm1": "x", "ttm2": "+", "hb1": "*", "hb": "."}
"""Approximate backbone method -> marker (drawn thin, in the model's colour and dash)."""

MARKER_WORDS: dict[str, str] = {"x": "crosses", "+": "pluses", "*": "stars", ".": "dots"}
"""Approximation markers in words, for captions (:func:`marker_key`)."""

DIVERGED: dict[str, Any] = {"marker": "x", "color": "tab:red", "ms": 6, "mew": 1.5, "ls": "none"}
"""Marker of a run that diverged (statically unstable or failed), in every figure."""


def model_style(name: str) -> ModelStyle:
    """The style of model ``name`` (grey solid for a name outside Table 1)."""
    return MODEL_STYLES.get(str(name).upper(), _OTHER)


def line_kw(name: str, **overrides: Any) -> dict[str, Any]:
    """``color`` and ``linestyle`` keyword arguments of model ``name`` for ``ax.plot``."""
    s = model_style(name)
    return {"color": s.color, "linestyle": s.linestyle, **overrides}


def shaded_line_kw(name: str, index: int, count: int, **overrides: Any) -> dict[str, Any]:
    """:func:`line_kw` for line ``index`` of ``count`` of one model (e.g. growing bases):
    the model's dash, its colour from light (first) to full (last)."""
    from matplotlib.colors import to_rgb

    rgb = np.array(to_rgb(model_style(name).color))
    weight = 1.0 if count <= 1 else 0.3 + 0.7 * index / (count - 1)
    return line_kw(name, color=tuple(1.0 - weight * (1.0 - rgb)), **overrides)


def line_key(models: Iterable[str]) -> str:
    """``"dashed blue: PM; dotted green: KM"``: the line key of a caption."""
    return "; ".join(f"{model_style(m).words}: {m}" for m in models)


def marker_key(methods: Iterable[str]) -> str:
    """``"crosses: ttm1; pluses: ttm2"``: the marker key of a caption."""
    return "; ".join(
        f"{MARKER_WORDS.get(APPROX_MARKERS.get(m, '.'), 'dots')}: {m}" for m in methods
    )
