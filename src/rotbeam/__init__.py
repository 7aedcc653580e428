"""rotbeam: nonlinear dynamics of rotating flexible beams on a rigid hub.

The public surface, layer by layer: properties -> modes -> coefficients ->
models (one generalized form; CM/PM/KM/KPM are data) -> analyses.
Heavy or optional parts (plots, simulation kernels, the Exudyn reference, Dask)
are imported from their own modules on use.
"""

from __future__ import annotations

from .coefficients import BETA_NAMES, Coefficients, coefficients
from .errors import InputError
from .linear import LinearFrequencies, critical_speed_ratio, linear_frequencies
from .models import (VARIANTS, ConstantSpeedEquation, HubBeamModel, Variant,
                     constant_speed_equation, effective, hub_beam_model)
from .modes import CantileverMode, cantilever_mode
from .properties import TABLE2, BeamHub, load_beam

__version__ = "0.1.0"

__all__ = [
    "BETA_NAMES",
    "TABLE2",
    "VARIANTS",
    "BeamHub",
    "CantileverMode",
    "Coefficients",
    "ConstantSpeedEquation",
    "HubBeamModel",
    "InputError",
    "LinearFrequencies",
    "Variant",
    "cantilever_mode",
    "coefficients",
    "constant_speed_equation",
    "critical_speed_ratio",
    "effective",
    "hub_beam_model",
    "linear_frequencies",
    "load_beam",
]
