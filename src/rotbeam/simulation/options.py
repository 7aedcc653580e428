"""Integration and spin-up options: the one source of truth for every default."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .. import _validate as v

__all__ = ["DEFAULT_PULSE_PERIODS", "SimulationOptions"]

DEFAULT_PULSE_PERIODS = 2.0
"""Default torque-pulse duration in nonrotating periods ``2 pi / omega_n`` of the mode.

Two periods (77 ms for mode 1 of Table 2) are short against 10 s runs, yet the
pulse is gentle enough that the beam stays in the models' range of validity during
it: with one period, KPM above Omega ~ 1.1 deflects so far during the pulse that
the mass matrix of eq. (36) turns singular, and the residual vibration reaches
tip/l ~ 0.2 (PM, Omega = 0.5). With two periods the residual amplitude is
tip/l ~ 5e-4 to 6e-3 over Omega = 0.1-1.5 for PM, KM and KPM (mode 1), the
vibration is nearly linear, the impulse estimate of the amplitude already meets
the speed tolerance (one run per spin-up), and the energy drift stays < 1e-9.
The residual amplitude is not monotonic in speed: the spectrum of a sin^2 pulse
has zeros at 2, 3, ... times ``1 / tau``, which the rising vibration frequency
sweeps through.
"""


@dataclass(frozen=True, kw_only=True)
class SimulationOptions:
    """Options of the compiled DOP853 integration (keyword-only, validated).

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerances of the error control (as in
        :func:`scipy.integrate.solve_ivp`). The defaults keep the relative drift of
        the invariants below ~1e-9 over 10 s for mode 1.
    max_step : float
        Largest step (s); ``inf`` for none.
    samples_per_period : int
        Output samples per period of the highest expected vibration frequency (the
        linearised one at the run's speed, at least ``omega_n``).
    sample_rate : float or None
        Output sample rate (Hz); overrides ``samples_per_period``.
    deflection_limit : float
        ``|q|`` (tip / l) beyond which the run stops as statically unstable. 1 means a
        tip deflection equal to the beam length, far outside the validity of every
        model (their shortening series assume ``|q| << 1``).
    max_steps : int
        Cap on accepted plus rejected steps per run; reaching it is a failure.
    speed_rtol : float
        Relative tolerance on the mean hub speed after the pulse (spin-up).
    max_speed_iterations : int
        Cap on the sampled spin-up runs of the amplitude secant.
    """

    rtol: float = 1e-9
    atol: float = 1e-12
    max_step: float = math.inf
    samples_per_period: int = 16
    sample_rate: float | None = None
    deflection_limit: float = 1.0
    max_steps: int = 10_000_000
    speed_rtol: float = 1e-5
    max_speed_iterations: int = 8

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "rtol", v.real("rtol", self.rtol, minimum=1e-15, strict=False, maximum=1e-2))
        # q is tip / l (order 1) and rates are order omega q: an absolute tolerance above
        # 1e-3 would let the error control accept steps that are wrong in the 3rd digit.
        set_(self, "atol", v.real("atol", self.atol, minimum=0.0, maximum=1e-3))
        if not (isinstance(self.max_step, (int, float)) and self.max_step == math.inf):
            set_(self, "max_step", v.real("max_step", self.max_step, minimum=0.0))
        set_(
            self,
            "samples_per_period",
            v.integer("samples_per_period", self.samples_per_period, minimum=4),
        )
        if self.sample_rate is not None:
            set_(self, "sample_rate", v.real("sample_rate", self.sample_rate, minimum=0.0))
        set_(
            self, "deflection_limit", v.real("deflection_limit", self.deflection_limit, minimum=0.0)
        )
        set_(self, "max_steps", v.integer("max_steps", self.max_steps, minimum=10))
        set_(
            self,
            "speed_rtol",
            v.real("speed_rtol", self.speed_rtol, minimum=1e-13, strict=False, maximum=1e-2),
        )
        set_(
            self,
            "max_speed_iterations",
            v.integer("max_speed_iterations", self.max_speed_iterations, minimum=1, maximum=100),
        )

    @classmethod
    def from_mapping(cls, data: dict) -> SimulationOptions:
        """Build from a TOML/JSON table; unknown keys are an error.

        Parameters
        ----------
        data : dict
            Field name -> value (the fields above).

        Returns
        -------
        SimulationOptions
            The validated options.
        """
        v.no_unknown_keys("simulation", data, (f.name for f in fields(cls)))
        return cls(**data)

    def sample_interval(self, highest_frequency: float) -> float:
        """Output sample interval for a highest expected frequency.

        Parameters
        ----------
        highest_frequency : float
            Highest expected vibration frequency (rad/s).

        Returns
        -------
        float
            ``1 / sample_rate`` if set, else ``2 pi / (samples_per_period * omega)`` (s).
        """
        if self.sample_rate is not None:
            return 1.0 / self.sample_rate
        return 2.0 * math.pi / (self.samples_per_period * highest_frequency)
