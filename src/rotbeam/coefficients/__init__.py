"""The models' coefficients: the single-mode betas and the N-mode tensors.

:mod:`.tensors` is the one quadrature: the N-mode tensors of any beam over any modal
basis (closed-form cantilever modes or a blade's finite-element modes), weighted by its
properties; :mod:`.betas` the single-mode betas beta_1 ... beta_13 (the corrected
definitions of ``docs/errata.md``), their diagonal; :mod:`.basis` a blade's own modes as a
coefficient source; :mod:`.symbolic` an independent SymPy derivation from the Lagrangians.
"""

from __future__ import annotations

from .basis import BladeBasis, blade_basis
from .betas import BETA_NAMES, Coefficients, mode_coefficients
from .tensors import MultiModeCoefficients, modal_tensors, multimode_coefficients, symmetric_part

__all__ = [
    "BETA_NAMES",
    "BladeBasis",
    "Coefficients",
    "MultiModeCoefficients",
    "blade_basis",
    "modal_tensors",
    "mode_coefficients",
    "multimode_coefficients",
    "symmetric_part",
]
