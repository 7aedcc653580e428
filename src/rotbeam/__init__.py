"""rotbeam: nonlinear dynamics of rotating flexible beams on a rigid hub.

The public surface, layer by layer: description (:mod:`rotbeam.blade`) -> modes
(:mod:`rotbeam.modes`) -> coefficients (:mod:`rotbeam.coefficients`) -> models
(:mod:`rotbeam.models`: one generalized form, CM/PM/KM/KPM are data) -> analyses
(:mod:`~rotbeam.frequency`, :mod:`~rotbeam.simulation`, :mod:`~rotbeam.response`,
:mod:`~rotbeam.nnm`, :mod:`~rotbeam.reference`, :mod:`~rotbeam.sweep`) -> studies
(:mod:`rotbeam.studies`) -> plots and the command line.

Every name below is an entry point; the analyses with heavy imports (Numba, SciPy's
integrators, Matplotlib, Exudyn, xarray) load on first use, so ``import rotbeam`` stays
light. Submodules keep their names: ``rotbeam.coefficients`` is the package, the
single-mode betas are :func:`mode_coefficients`.
"""

# No ``from __future__ import annotations`` here: it would bind ``annotations`` in the
# package namespace (``dir(rotbeam)``, ``rotbeam.annotations``).
from typing import Any as _Any

from .blade import TABLE2, Blade, IgnoredInput, beam_toml, load_beam, load_blade
from .coefficients import (
    BETA_NAMES,
    BladeBasis,
    Coefficients,
    blade_basis,
    mode_coefficients,
    multimode_coefficients,
)
from .errors import InputError
from .models import (
    VARIANTS,
    ConstantSpeedEquation,
    HubBeamModel,
    MultiModeModel,
    Variant,
    constant_speed_equation,
    effective,
    hub_beam_model,
    multimode_model,
)
from .models.linear import (
    LinearFrequencies,
    critical_speed_ratio,
    linear_frequencies,
    multimode_linear_frequencies,
)
from .modes import (
    BladeModes,
    CampbellResult,
    CantileverMode,
    Discretisation,
    blade_modes,
    cantilever_mode,
)
from .modes.campbell import campbell

__version__ = "0.1.0"

# Entry points with heavy imports, loaded on first use: name -> module (under rotbeam).
_LAZY = {
    # nonlinear natural frequencies of eq. (38), and of a blade in Hz
    "FrequencyResult": "frequency.period",
    "period_integral_frequency": "frequency.period",
    "approximate_frequency": "frequency.approximate",
    "time_domain_frequency": "frequency.timedomain",
    "backbone": "frequency.curves",
    "frequency_vs_speed": "frequency.curves",
    "frequency_ratio": "frequency.curves",
    "approximation_errors": "frequency.curves",
    "blade_backbone": "frequency.blade",
    # time simulation of eq. (36), spectra and cascades (Figs. 3-6)
    "SimulationOptions": "simulation.options",
    "SimulationResult": "simulation.results",
    "SineSquaredPulse": "simulation.torque",
    "spin_up": "simulation.spinup",
    "spin_up_many": "simulation.spinup",
    "simulate": "simulation.spinup",
    "prescribed_motion": "simulation.prescribed",
    "Spectrum": "simulation.spectra",
    "spectrum": "simulation.spectra",
    "Cascade": "simulation.cascade",
    "cascade": "simulation.cascade",
    # forced response by harmonic balance (Figs. 13-15) and NNMs
    "ResponseCurve": "response.results",
    "frequency_response": "response.forced",
    "modal_frequency_response": "response.forced",
    "solutions_at": "response.forced",
    "backbone_hb": "response.backbone",
    "NNMResult": "nnm.results",
    "nnm_backbone": "nnm.backbone",
    # the geometrically exact reference (the extra rotbeam[reference]) and adjudication
    "ReferenceOptions": "reference",
    "ReferenceResult": "reference",
    "reference_frequency": "reference",
    "adjudicate": "reference.adjudicate",
    "blade_reference_frequency": "reference.blade",
    # sweeps and studies
    "SweepSpec": "sweep.spec",
    "load_spec": "sweep.spec",
    "run_sweep": "sweep.run",
    "PaperConfig": "studies.paper.config",
    "run_paper": "studies.paper.output",
    "BladeStudyOptions": "studies.blade.study",
    "run_blade_study": "studies.blade.study",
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
    # description
    "TABLE2",
    "Blade",
    "IgnoredInput",
    "beam_toml",
    "load_beam",
    "load_blade",
    # modes
    "BladeModes",
    "CampbellResult",
    "CantileverMode",
    "Discretisation",
    "blade_modes",
    "campbell",
    "cantilever_mode",
    # coefficients
    "BETA_NAMES",
    "BladeBasis",
    "Coefficients",
    "blade_basis",
    "mode_coefficients",
    "multimode_coefficients",
    # models
    "VARIANTS",
    "ConstantSpeedEquation",
    "HubBeamModel",
    "MultiModeModel",
    "Variant",
    "constant_speed_equation",
    "effective",
    "hub_beam_model",
    "multimode_model",
    # linear frequencies
    "LinearFrequencies",
    "critical_speed_ratio",
    "linear_frequencies",
    "multimode_linear_frequencies",
    # errors
    "InputError",
    *_LAZY,
]
