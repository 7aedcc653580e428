"""The generalized hub-beam model: CM, PM, KM and KPM are rows of Table 1.

:mod:`.variants` is Table 1 as data (which coefficients a model drops); :mod:`.single`
the single-mode model of eq. (36) and its held-speed reduction, eq. (38); :mod:`.nmode`
the same Lagrangian with N assumed modes; :mod:`.linear` the linear frequencies of
either about steady spin, hub speed held or hub free.
"""

from __future__ import annotations

from .linear import (
    LinearFrequencies,
    MultiModeLinear,
    critical_speed_ratio,
    linear_frequencies,
    linear_mode_shape,
    multimode_linear_frequencies,
)
from .nmode import MultiModeModel, multimode_model, speed_lambda
from .single import (
    CoefficientSource,
    ConstantSpeedEquation,
    HubBeamModel,
    constant_speed_equation,
    hub_beam_model,
)
from .variants import VARIANTS, Variant, effective, variant

__all__ = [
    "VARIANTS",
    "CoefficientSource",
    "ConstantSpeedEquation",
    "HubBeamModel",
    "LinearFrequencies",
    "MultiModeLinear",
    "MultiModeModel",
    "Variant",
    "constant_speed_equation",
    "critical_speed_ratio",
    "effective",
    "hub_beam_model",
    "linear_frequencies",
    "linear_mode_shape",
    "multimode_linear_frequencies",
    "multimode_model",
    "speed_lambda",
    "variant",
]
