"""Forced response (HB + continuation + Floquet) and free-vibration backbone by HB.

Entry points: :func:`frequency_response` (paper eq. 40, Figs. 13-15; any number of
modes through :func:`modal_frequency_response`), :func:`solutions_at` (all coexisting
solutions at given frequencies), :func:`backbone_hb` (free vibration, eq. 38). The
curves of the paper's Figs. 13-15 are :func:`rotbeam.studies.paper.forced_figures.paper_figure`.
"""

from __future__ import annotations

from .backbone import backbone_hb, single_term_frequency
from .continuation import ContinuationOptions
from .forced import frequency_response, modal_frequency_response, solutions_at, solve_at_frequency
from .harmonic import HarmonicBasis, harmonic_basis
from .results import BackboneResult, Fold, ResponseCurve
from .stability import floquet_multipliers
from .timeint import SteadyState, steady_state, sweep

__all__ = [
    "BackboneResult",
    "ContinuationOptions",
    "Fold",
    "HarmonicBasis",
    "ResponseCurve",
    "SteadyState",
    "backbone_hb",
    "floquet_multipliers",
    "frequency_response",
    "harmonic_basis",
    "modal_frequency_response",
    "single_term_frequency",
    "solutions_at",
    "solve_at_frequency",
    "steady_state",
    "sweep",
]
