"""Nonlinear normal modes of the N-mode held-speed models.

Entry points: :func:`nnm_backbone` (harmonic balance, Floquet stability, internal
resonances) and :func:`shoot_orbit` (shooting, the independent check).
"""

from __future__ import annotations

from .arclength import nnm_branch
from .backbone import DEFAULT_HARMONICS, nnm_backbone, solve_orbit
from .resonance import BranchPoint
from .results import NNMResult

__all__ = [
    "DEFAULT_HARMONICS",
    "BranchPoint",
    "NNMResult",
    "nnm_backbone",
    "nnm_branch",
    "solve_orbit",
]
