"""The models' coefficients: the single-mode betas and the N-mode tensors.

:mod:`.betas` defines beta_1 ... beta_13 (the corrected definitions of ``docs/errata.md``);
:mod:`.tensors` their N-mode generalisation; :mod:`.basis` the same integrals over a
real blade's own modes, weighted by its properties; :mod:`.symbolic` an independent
SymPy derivation from the Lagrangians.
"""

from __future__ import annotations

from .basis import BladeBasis, blade_basis
from .betas import BETA_NAMES, Coefficients, mode_coefficients
from .tensors import MultiModeCoefficients, multimode_coefficients, symmetric_part

__all__ = [
    "BETA_NAMES",
    "BladeBasis",
    "Coefficients",
    "MultiModeCoefficients",
    "blade_basis",
    "mode_coefficients",
    "multimode_coefficients",
    "symmetric_part",
]
