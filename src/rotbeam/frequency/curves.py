"""Backbones (frequency versus amplitude, Figs. 10-12) and frequency versus speed
(Figs. 7-9) for any model and mode, by any method, as labelled data."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..models.single import ConstantSpeedEquation, hub_beam_model
from ..models.variants import variant
from ..status import STATUS_DTYPE
from .approximate import APPROXIMATIONS, approximate_frequency
from .period import (
    NOT_CONVERGED,
    OK,
    FrequencyResult,
    orbit_status,
    period_integral_frequency,
)
from .timedomain import time_domain_frequency

__all__ = [
    "METHODS",
    "Backbone",
    "SpeedCurves",
    "approximation_errors",
    "backbone",
    "backbone_errors",
    "frequency_ratio",
    "frequency_vs_speed",
]

METHODS = ("exact", *APPROXIMATIONS, "hb", "time_domain")
DEFAULT_AMPLITUDES = tuple(np.linspace(0.0, 0.3, 61))
"""Tip amplitudes of Figs. 10-12: 0 to 0.3."""
DEFAULT_SPEEDS = tuple(np.linspace(0.0, 2.0, 41))
"""Speed ratios of Figs. 7-9: 0 to 2."""
"""Every way rotbeam computes a nonlinear natural frequency."""


def frequency_ratio(
    equation: ConstantSpeedEquation,
    amplitude: ArrayLike,
    *,
    method: str = "exact",
    harmonics: int = 7,
) -> FrequencyResult:
    """``omega / omega_n`` of eq. (38) at ``equation``'s speed for amplitude(s) ``A``.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) at its held speed (:func:`rotbeam.constant_speed_equation`).
    amplitude : float or array_like
        Tip amplitude ``A = max|q|`` = tip deflection / l (-).
    method : str
        ``"exact"`` (period integral), ``"ttm1"``/``"ttm2"`` (time transformation,
        first/second order), ``"hb1"`` (one-term harmonic balance), ``"hb"``
        (``harmonics``-term harmonic balance, numerical) or ``"time_domain"``
        (integration of eq. 38).
    harmonics : int
        Highest harmonic of ``method="hb"``.

    Returns
    -------
    FrequencyResult
        ``omega / omega_n`` per amplitude with a status per point.
    """
    k = (equation.k1, equation.k3, equation.eps3)
    if method == "exact":
        return period_integral_frequency(*k, amplitude)
    if method in APPROXIMATIONS:
        return approximate_frequency(method, *k, amplitude)
    if method == "hb":
        return _harmonic_balance(equation, amplitude, harmonics)
    if method == "time_domain":
        amps = np.atleast_1d(np.asarray(amplitude, dtype=float))
        parts = [time_domain_frequency(equation, float(a)) for a in amps]
        shape = np.shape(amplitude)
        return FrequencyResult(
            np.array([p.frequency_ratio for p in parts]).reshape(shape),
            np.array([p.status for p in parts], dtype=STATUS_DTYPE).reshape(shape),
            "time_domain",
            np.array([p.error_estimate for p in parts]).reshape(shape),
        )
    raise InputError(f"method: must be one of {', '.join(METHODS)}, got {method!r}")


def _harmonic_balance(
    equation: ConstantSpeedEquation, amplitude, harmonics: int
) -> FrequencyResult:
    """The H-term free-vibration harmonic balance of :mod:`rotbeam.response`, as a
    :class:`FrequencyResult` (orbit statuses as for the exact relation)."""
    from ..response import backbone_hb

    shape = np.shape(amplitude)
    amps = np.atleast_1d(np.asarray(amplitude, dtype=float))
    status = orbit_status(equation.k1, equation.k3, equation.eps3, amps)
    freq = np.full(amps.shape, np.nan)
    good = status == OK
    if good.any():
        hb = backbone_hb(equation, amps[good], harmonics=harmonics)
        ok = np.array([s == "ok" for s in hb.point_status])
        idx = np.flatnonzero(good)
        freq[idx[ok]] = hb.frequency[ok]
        status[idx[~ok]] = NOT_CONVERGED
    return FrequencyResult(freq.reshape(shape), status.reshape(shape), "hb", np.zeros(shape))


@dataclass(frozen=True)
class Backbone:
    """Frequency ratio versus amplitude at one held speed, for one model and mode.

    Parameters
    ----------
    model : str
        Variant name.
    mode : int
        Mode index.
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_n`` (-).
    amplitude : ndarray
        Tip amplitudes ``A`` (-).
    results : dict of str to FrequencyResult
        Method name -> frequency ratios over ``amplitude``.
    """

    model: str
    mode: int
    speed_ratio: float
    amplitude: np.ndarray
    results: dict[str, FrequencyResult] = field(default_factory=dict)

    def rows(self) -> list[list]:
        """CSV rows matching :meth:`header`.

        Returns
        -------
        list of list
            Per amplitude: the amplitude, then per method the frequency ratio
            (empty where no value exists) and the status name.
        """
        out = []
        for i, a in enumerate(self.amplitude):
            row: list = [float(a)]
            for r in self.results.values():
                f = r.frequency_ratio[i]
                row += [float(f) if np.isfinite(f) else "", str(r.status[i])]
            out.append(row)
        return out

    def header(self) -> list[str]:
        h = ["amplitude"]
        for name in self.results:
            h += [f"frequency_ratio_{name}", f"status_{name}"]
        return h


def backbone(
    model: str = "PM",
    mode: int = 1,
    speed_ratio: float = 1.0,
    amplitudes: Sequence[float] | np.ndarray | None = None,
    *,
    methods: Sequence[str] = ("exact", "ttm1", "ttm2", "hb1"),
    beam: Blade = TABLE2,
) -> Backbone:
    """Frequency versus amplitude (Figs. 10-12) by each of ``methods``.

    Parameters
    ----------
    model : str
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    mode : int
        Cantilever mode index, >= 1.
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_n`` (-).
    amplitudes : sequence of float, optional
        Tip amplitudes ``A`` (-); default 61 points on [0, 0.3], the paper's range.
    methods : sequence of str
        Methods of :func:`frequency_ratio`.
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    Backbone
        The frequency ratio of every method at every amplitude.
    """
    eq = hub_beam_model(model, mode, beam).constant_speed(speed_ratio)
    amps = np.asarray(DEFAULT_AMPLITUDES if amplitudes is None else amplitudes, dtype=float)
    results = {m: frequency_ratio(eq, amps, method=m) for m in methods}
    return Backbone(variant(model).name, mode, float(speed_ratio), amps, results)


@dataclass(frozen=True)
class SpeedCurves:
    """Frequency ratio versus speed ratio for several models (Figs. 7-9).

    Parameters
    ----------
    mode : int
        Mode index.
    speed_ratio : ndarray
        ``Omega = theta_dot / omega_n`` (-).
    amplitude : dict of str to ndarray
        Per model, the tip amplitude at each speed (-).
    results : dict of str to FrequencyResult
        Per model, the frequency ratio at each speed.
    method : str
        ``"exact"`` or an approximation name.
    """

    mode: int
    speed_ratio: np.ndarray
    amplitude: dict[str, np.ndarray]
    results: dict[str, FrequencyResult]
    method: str


def frequency_vs_speed(
    models: Sequence[str] = ("CM", "PM", "KM", "KPM"),
    mode: int = 1,
    speed_ratios: Sequence[float] | np.ndarray | None = None,
    amplitude: float | Mapping[str, ArrayLike] = 0.0,
    *,
    method: str = "exact",
    beam: Blade = TABLE2,
) -> SpeedCurves:
    """Nonlinear frequency ratio versus ``Omega`` at a given amplitude per model.

    ``amplitude`` is one number for all, or per model an array over ``speed_ratios``
    (e.g. the tip amplitudes that spin-up simulations produced, as the paper does).
    CM's curve ends at its critical speed (status ``statically_unstable`` beyond).

    Parameters
    ----------
    models : sequence of str
        Variant names.
    mode : int
        Cantilever mode index, >= 1.
    speed_ratios : sequence of float, optional
        ``Omega = theta_dot / omega_n`` (-); default 41 points on [0, 2].
    amplitude : float or mapping of str to array_like
        Tip amplitude ``A`` (-): one for all, or per model one per speed.
    method : str
        ``"exact"`` or one of the approximations ``"ttm1"``, ``"ttm2"``, ``"hb1"``.
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    SpeedCurves
        Per model, the frequency ratio at each speed.
    """
    omega = np.asarray(DEFAULT_SPEEDS if speed_ratios is None else speed_ratios, dtype=float)
    results, amps = {}, {}
    for name in models:
        eq = hub_beam_model(name, mode, beam).constant_speed(0.0)
        given = amplitude[name] if isinstance(amplitude, Mapping) else amplitude
        a = np.broadcast_to(np.asarray(given, dtype=float), omega.shape)
        k1 = 1.0 - eq.eps1 * omega**2
        k3 = eq.eps4 - eq.eps2 * omega**2
        if method == "exact":
            results[name] = period_integral_frequency(k1, k3, eq.eps3, a)
        elif method in APPROXIMATIONS:
            results[name] = approximate_frequency(method, k1, k3, eq.eps3, a)
        else:
            raise InputError(f"method: must be exact or one of {', '.join(APPROXIMATIONS)}")
        amps[variant(name).name] = np.array(a)
    return SpeedCurves(
        mode, omega, amps, {variant(n).name: r for n, r in zip(models, results.values())}, method
    )


def approximation_errors(
    models: Sequence[str] = ("PM", "KM", "KPM"),
    modes: Sequence[int] = (1, 2, 3),
    speed_ratio: float = 1.0,
    amplitudes: Sequence[float] | np.ndarray | None = None,
    *,
    methods: Sequence[str] = ("ttm1", "ttm2", "hb1"),
    beam: Blade = TABLE2,
) -> list[dict]:
    """Max relative error of each approximation against the exact relation.

    Only amplitudes where the exact orbit exists count; ``n_points`` says how many.

    Parameters
    ----------
    models : sequence of str
        Variant names.
    modes : sequence of int
        Cantilever mode indices.
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_n`` (-).
    amplitudes : sequence of float, optional
        Tip amplitudes ``A`` (-); default that of :func:`backbone`.
    methods : sequence of str
        Approximations to assess.
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    list of dict
        One record per model, mode and method (see :func:`backbone_errors`).
    """
    amplitudes = np.asarray(DEFAULT_AMPLITUDES if amplitudes is None else amplitudes)
    out = []
    for name in models:
        for mode in modes:
            bb = backbone(
                name, mode, speed_ratio, amplitudes, methods=("exact", *methods), beam=beam
            )
            out += backbone_errors(bb, methods)
    return out


def backbone_errors(bb: Backbone, methods: Sequence[str]) -> list[dict]:
    """Max relative error of ``methods`` in ``bb`` against its ``"exact"`` result.

    Parameters
    ----------
    bb : Backbone
        A backbone computed with ``"exact"`` among its methods.
    methods : sequence of str
        The methods to compare with it.

    Returns
    -------
    list of dict
        Per method: ``model``, ``mode``, ``method``, ``max_relative_error`` (-),
        ``at_amplitude`` (-, where the maximum is) and ``n_points`` (amplitudes
        where both have a value); the error and amplitude are ``None`` if none.
    """
    exact = bb.results["exact"]
    out = []
    for m in methods:
        r = bb.results[m]
        both = exact.ok & r.ok
        rel = np.abs(r.frequency_ratio[both] / exact.frequency_ratio[both] - 1.0)
        out.append(
            {
                "model": bb.model,
                "mode": bb.mode,
                "method": m,
                "max_relative_error": float(rel.max()) if rel.size else None,
                "at_amplitude": float(bb.amplitude[both][rel.argmax()]) if rel.size else None,
                "n_points": int(both.sum()),
            }
        )
    return out
