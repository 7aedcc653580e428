"""Time simulation of the hub-beam system: spin-up, prescribed motion, 1 or N modes.

The integration is a Numba-compiled adaptive DOP853 loop (:mod:`._kernel`);
``import rotbeam.simulation`` compiles nothing until a run (the cache makes later
sessions start fast).
"""

from __future__ import annotations

from .options import DEFAULT_PULSE_PERIODS, SimulationOptions
from .prescribed import prescribed_motion, smooth_spin_up_angle
from .results import SimulationResult
from .spinup import expected_frequency, simulate, spin_up, spin_up_many
from .torque import SineSquaredPulse, default_pulse_duration

__all__ = [
    "DEFAULT_PULSE_PERIODS",
    "SimulationOptions",
    "SimulationResult",
    "SineSquaredPulse",
    "default_pulse_duration",
    "expected_frequency",
    "prescribed_motion",
    "simulate",
    "smooth_spin_up_angle",
    "spin_up",
    "spin_up_many",
]
