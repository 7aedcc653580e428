"""Free vibration of the reduced models at held hub speed, timed like the reference.

The adjudication (:mod:`.adjudicate`) compares these with the geometrically exact
beam: the N-mode models are integrated and timed by the same harmonic fit as the
reference (:func:`.signal.measure_frequency`); the paper's single-mode model is
eq. (38), whose frequency is the period integral.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..frequency.period import period_integral_frequency
from ..models.linear import linear_mode_shape, multimode_linear_frequencies
from ..models.nmode import multimode_model
from ..models.single import hub_beam_model
from ..models.variants import Variant, variant
from ..modes.cantilever import cantilever_mode
from ..response.timeint import polynomial_rhs
from ..results import Result
from ..status import OK, SOLVER_FAILED, STATICALLY_UNSTABLE, check
from .signal import measure_frequency

__all__ = ["FreeVibration", "multimode_free_vibration", "single_mode_free_vibration"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FreeVibration(Result):
    """Free vibration of a reduced model at held hub speed.

    Attributes
    ----------
    model : str
    n_modes, mode : int
    speed_ratio, amplitude : float
        ``Omega`` (-) and initial tip deflection / l (-).
    frequency_ratio : float
        Measured ``omega / omega_{n,mode}`` (NaN unless ``status == "ok"``).
    linear_frequency_ratio : float
        Linear value of the same model (0 if unstable).
    tip_amplitude : float
        Measured ``max |tip| / l``.
    status, message : str
    """

    model: str
    n_modes: int
    mode: int
    speed_ratio: float
    amplitude: float
    frequency_ratio: float
    linear_frequency_ratio: float
    tip_amplitude: float
    status: str
    message: str

    def __post_init__(self) -> None:
        check(self.status)


def _statically_unstable(args: tuple[str, int, int, float, float]) -> FreeVibration:
    """The result at a speed where the straight beam diverges: nothing to measure."""
    return FreeVibration(
        *args,
        float("nan"),
        0.0,
        float("nan"),
        STATICALLY_UNSTABLE,
        "straight configuration statically unstable at this speed",
    )


def multimode_free_vibration(
    model: str | Variant = "PM",
    n_modes: int = 1,
    *,
    mode: int = 1,
    speed_ratio: float = 1.0,
    amplitude: float = 0.1,
    periods: float = 8.0,
    samples_per_period: int = 100,
    shape: str = "rotating",
    rtol: float = 1e-8,
    beam: Blade = TABLE2,
) -> FreeVibration:
    """Release the held-speed N-mode model from rest with tip ``amplitude`` and time it.

    The frequency is measured like the reference's (harmonic fit near the linear
    frequency, :func:`rotbeam.reference.signal.measure_frequency`).

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"} or Variant
        Axial-shortening model.
    n_modes : int
        Cantilever modes ``N`` in the basis.
    mode : int, keyword-only
        Mode released (1..N); its nonrotating frequency measures the speed.
    speed_ratio : float, keyword-only
        Held hub speed ``Omega = theta_dot / omega_{n,mode}`` (-).
    amplitude : float, keyword-only
        Initial tip deflection / l (-), >= 0.
    periods : float, keyword-only
        Record length in linear periods.
    samples_per_period : int, keyword-only
        Output samples per linear period.
    shape : {"rotating", "cantilever"}, keyword-only
        Initial shape: linear mode ``mode`` of this basis about steady spin
        (PM's, which equals KM's) or cantilever mode ``mode`` alone. For one
        mode they coincide.
    rtol : float, keyword-only
        DOP853 relative tolerance (the frequency changes by < 1e-7 from 1e-8 to 1e-10).
    beam : Blade, keyword-only
        Beam and hub (default Table 2).

    Returns
    -------
    FreeVibration
        Status ``"statically_unstable"`` when the straight beam is statically
        unstable, ``"solver_failed"`` when the integration stops, else the
        frequency measurement's status (:mod:`rotbeam.status`).
    """
    mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
    amplitude = v.real("amplitude", amplitude, minimum=0.0)
    m = multimode_model(model, n_modes, beam)
    lin = multimode_linear_frequencies(m.variant, n_modes, [speed_ratio], mode=mode, beam=beam)
    r2 = float(lin.frequency_squared_ratio[0, mode - 1])
    args = (m.variant.name, n_modes, mode, float(speed_ratio), amplitude)
    if not lin.stable[0].all() or r2 < 1e-4:  # any divergent (or ~critical) mode
        return _statically_unstable(args)
    if shape == "rotating":
        x0 = linear_mode_shape("PM", n_modes, mode, speed_ratio, beam)
    elif shape == "cantilever":
        x0 = np.eye(n_modes)[mode - 1]
    else:
        raise InputError(f"shape: must be 'rotating' or 'cantilever', got {shape!r}")
    k2 = cantilever_mode(mode).k ** 2
    mu = math.sqrt(r2) * m.coefficients.k[mode - 1] ** 2  # omega / beta
    t_end = periods * 2.0 * math.pi / mu
    t_eval = np.linspace(0.0, t_end, int(periods * samples_per_period) + 1)
    sol = solve_ivp(
        polynomial_rhs(m.held_speed(speed_ratio, mode=mode), time_scale=k2),
        (0.0, t_end),
        np.concatenate([amplitude * x0, np.zeros(n_modes)]),
        method="DOP853",
        t_eval=t_eval,
        rtol=rtol,
        atol=1e-12 * max(amplitude, 1e-6),
    )
    if sol.status != 0:
        return FreeVibration(
            *args, float("nan"), math.sqrt(r2), float("nan"), SOLVER_FAILED, sol.message
        )
    tip = sol.y[:n_modes].sum(axis=0)
    meas = measure_frequency(sol.t, tip, expected=mu)
    log.debug("%s N=%d mode %d Omega=%g A=%g: %s", *args, meas.message)
    return FreeVibration(
        *args,
        meas.omega / k2 if meas.success else float("nan"),
        math.sqrt(r2),
        meas.amplitude,
        meas.status,
        meas.message,
    )


def single_mode_free_vibration(
    model: str | Variant = "PM",
    *,
    mode: int = 1,
    speed_ratio: float = 1.0,
    amplitude: float = 0.1,
    beam: Blade = TABLE2,
) -> FreeVibration:
    """The paper's single-mode model (basis ``{phi_mode}``), eq. (38), exactly.

    Eq. (38) at held speed is a conservative one-degree-of-freedom oscillator, so
    its frequency for the orbit released from ``q = amplitude``, ``q' = 0`` (``A =
    max|q|`` = tip deflection / l, the reference's initial tip deflection) is the
    energy-integral value :func:`rotbeam.frequency.period_integral_frequency`; no
    integration, no measurement error.
    """
    eq = hub_beam_model(model, mode, beam).constant_speed(speed_ratio)
    args = (variant(model).name, 1, int(mode), float(speed_ratio), float(amplitude))
    if eq.k1 <= 0:
        return _statically_unstable(args)
    value, status = period_integral_frequency(eq.k1, eq.k3, eq.eps3, float(amplitude)).scalar()
    if value is None:
        return FreeVibration(
            *args,
            float("nan"),
            math.sqrt(eq.k1),
            float("nan"),
            status,
            f"eq. (38) has no orbit of this amplitude ({status})",
        )
    return FreeVibration(
        *args, value, math.sqrt(eq.k1), float(amplitude), OK, "energy integral of eq. (38)"
    )
