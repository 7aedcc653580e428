"""rotbeam: nonlinear dynamics of rotating flexible beams on a rigid hub.

The public surface, layer by layer: properties -> modes -> coefficients ->
models (one generalized form; CM/PM/KM/KPM are data) -> analyses.
Heavy or optional parts (plots, simulation kernels, the Exudyn reference, Dask)
are imported from their own modules on use.
"""

# No ``from __future__ import annotations`` here: it would bind ``annotations`` in the
# package namespace (``dir(rotbeam)``, ``rotbeam.annotations``).
from typing import Any as _Any

from .coefficients import BETA_NAMES, Coefficients, coefficients
from .errors import InputError
from .linear import LinearFrequencies, critical_speed_ratio, linear_frequencies
from .models import (
    VARIANTS,
    ConstantSpeedEquation,
    HubBeamModel,
    Variant,
    constant_speed_equation,
    effective,
    hub_beam_model,
)
from .modes import CantileverMode, cantilever_mode
from .properties import TABLE2, BeamHub, load_beam

__version__ = "0.1.0"

# Analyses with heavy imports (Numba, SciPy's integrators, Matplotlib) load on first
# use: ``rotbeam.spin_up`` imports ``rotbeam.simulation`` then. name -> module.
_LAZY = {
    # nonlinear natural frequencies of eq. (38)
    "FrequencyResult": "frequency",
    "period_integral_frequency": "frequency",
    "approximate_frequency": "frequency",
    "time_domain_frequency": "frequency",
    "backbone": "frequency.curves",
    "frequency_vs_speed": "frequency.curves",
    "frequency_ratio": "frequency.curves",
    "approximation_errors": "frequency.curves",
    # time simulation of eq. (36), spectra and cascades (Figs. 3-6)
    "SimulationOptions": "simulation",
    "SimulationResult": "simulation",
    "SineSquaredPulse": "simulation",
    "spin_up": "simulation",
    "spin_up_many": "simulation",
    "simulate": "simulation",
    "prescribed_motion": "simulation",
    "Spectrum": "spectra",
    "spectrum": "spectra",
    "Cascade": "cascade",  # the function is rotbeam.cascade.cascade (module name)
    # real blades (the function is rotbeam.campbell.campbell: module name)
    "Blade": "blade",
    "load_blade": "blade",
    "blade_from_beam": "blade",
    "blade_modes": "blade.modes",
    "CampbellResult": "campbell",
}


def __getattr__(name: str) -> _Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'rotbeam' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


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
    *_LAZY,
]
