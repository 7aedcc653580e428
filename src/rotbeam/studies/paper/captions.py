"""The paper's figure captions and its qualitative claims, as data.

Captions are quoted from the paper's text, without its line-style keys. ``PAPER_TRENDS``
records what the paper's text says each model does with amplitude at Omega = 1
(Figs. 10-12); the report compares rotbeam's computed trends with it, it never
assumes them.
"""

from __future__ import annotations

__all__ = [
    "PAPER_CAPTIONS",
    "PAPER_KPM_RATIO",
    "PAPER_PM_KM_CROSSING",
    "PAPER_RESPONSE_TRENDS",
    "PAPER_TRENDS",
]

PAPER_CAPTIONS: dict[int, str] = {
    1: "A schematic of the rotating beam-hub system.",
    2: "The deformed inextensible beam.",
    3: "Cascaded frequency spectrum for the (CM).",
    4: "Cascaded frequency spectrum for the (PM).",
    5: "Cascaded frequency spectrum for the (KM).",
    6: "Cascaded frequency spectrum for the KPM.",
    7: "Nonlinear natural frequency versus rotational speed of the first mode.",
    8: "Nonlinear natural frequency versus rotational speed of the second mode.",
    9: "Nonlinear natural frequency versus rotational speed of the third mode.",
    10: "Dimensionless nonlinear natural frequency versus the amplitude of the first mode, "
    "\u03a9 = 1.",
    11: "Dimensionless nonlinear natural frequency versus the amplitude of the second mode, "
    "\u03a9 = 1.",
    12: "Dimensionless nonlinear natural frequency versus the amplitude of the third mode, "
    "\u03a9 = 1.",
    13: "Frequency response versus the excitation frequency for the first mode, \u03a9 = 1.",
    14: "Frequency response versus the excitation frequency for the second mode, \u03a9 = 1.",
    15: "Frequency response versus the excitation frequency for the third mode, \u03a9 = 1.",
}
"""Figure number -> the paper's caption without its line-style key: the report gives the
key of the lines actually drawn (:func:`rotbeam.plots.style.line_key`), since the
paper's keys differ from figure to figure (and Fig. 12's omits KM's symbol)."""

PAPER_TRENDS: dict[tuple[str, int], str] = {
    ("PM", 1): "hardening",
    ("KM", 1): "hardening",
    ("KPM", 1): "hardening",
    ("PM", 2): "hardening",
    ("KM", 2): "softening",
    ("KPM", 2): "hardening",
    ("PM", 3): "hardening",
    ("KM", 3): "softening",
    ("KPM", 3): "softening",
}
"""(model, mode) -> the amplitude trend the paper's text reports for Figs. 10-12."""

PAPER_RESPONSE_TRENDS: dict[tuple[str, int], str] = {
    ("PM", 1): "hardening",
    ("KM", 1): "hardening",
    ("KPM", 1): "hardening",
    ("PM", 2): "hardening",
    ("KM", 2): "softening",
    ("KPM", 2): "softening",
    ("PM", 3): "hardening",
    ("KM", 3): "softening",
    ("KPM", 3): "softening",
}
"""(model, mode) -> the bending of the response curves the paper reports (Figs. 13-15)."""

PAPER_KPM_RATIO = 1.65
"""The paper: the KPM backbone "starts at 1.65 times the linear resonance frequency"."""

PAPER_PM_KM_CROSSING = 0.07
"""The paper: PM and KM mode-1 backbones intersect at amplitude 0.07 (Fig. 10)."""
