r"""Cascades: spin-up spectra stacked over preset speeds (paper Figs. 3-6).

For each model and each preset speed ratio the hub is spun up
(:func:`rotbeam.simulation.spin_up_many`, all runs batched and parallel), the
spectrum of ``q(t)`` after the pulse is taken (:mod:`rotbeam.simulation.spectra`) and the
rows are stacked on a common frequency-ratio grid. The frequency is that of the
free hub (coupled eq. 36); both linearisations are stored beside it.

Runs that diverge (CM above its critical speed) keep their status; their
spectrum rows are zero and their peaks 0, flagged by ``status``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..models.linear import Hub, linear_frequencies, multimode_linear_frequencies
from ..models.nmode import MultiModeModel, multimode_model
from ..models.single import HubBeamModel, hub_beam_model
from ..models.variants import variant
from . import SimulationOptions, spin_up_many
from .spectra import amplitude_spectrum, refine_peaks
from .system import system

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["Cascade", "cascade"]


@dataclass(frozen=True)
class Cascade:
    """Spectra of spin-up runs over models and preset speeds.

    Parameters
    ----------
    models : tuple of str
        Variant names (first axis).
    mode : int
        Mode index.
    speed_ratio : ndarray, shape (S,)
        Preset ``Omega = theta_dot / omega_n`` (-).
    frequency_ratio : ndarray, shape (F,)
        Spectral grid ``omega / omega_n`` (-).
    amplitude : ndarray, shape (M, S, F)
        Amplitude spectrum of ``q`` (tip / l) per model and speed.
    status : ndarray of str, shape (M, S)
        Each run's status (``ok`` / ``statically_unstable`` / ``failed``).
    peak_frequency_ratio, peak_amplitude : ndarray, shape (M, S)
        Refined dominant peak (0 where status is not ok).
    final_speed_ratio, energy_drift, angular_momentum_drift : ndarray, shape (M, S)
        Achieved mean speed ratio after the pulse and invariant drifts.
    time_reached : ndarray, shape (M, S)
        Where each run stopped (s): the detection time for a divergence.
    free_frequency_squared_ratio, held_frequency_squared_ratio : ndarray, shape (M, S)
        The two linearisations at the preset speeds, ``(omega / omega_n)^2``.
    omega_n : float
        Nonrotating natural frequency of the mode (rad/s).
    duration, pulse_duration, sample_interval : float
        Run length, torque pulse length and output sampling (s).
    messages : tuple of str
        Each run's message, model-major.
    n_modes : int
        Modes in the basis (1: the paper's single-mode model of ``mode``; more:
        N-mode models, ``mode`` measures speeds and frequencies).
    """

    models: tuple[str, ...]
    mode: int
    speed_ratio: np.ndarray
    frequency_ratio: np.ndarray
    amplitude: np.ndarray = field(repr=False)
    status: np.ndarray
    peak_frequency_ratio: np.ndarray
    peak_amplitude: np.ndarray
    final_speed_ratio: np.ndarray
    energy_drift: np.ndarray
    angular_momentum_drift: np.ndarray
    time_reached: np.ndarray
    free_frequency_squared_ratio: np.ndarray
    held_frequency_squared_ratio: np.ndarray
    omega_n: float
    duration: float
    pulse_duration: float
    sample_interval: float
    messages: tuple[str, ...] = field(repr=False, default=())
    n_modes: int = 1

    def index(self, model: str) -> int:
        """Position of ``model`` on the first axis.

        Parameters
        ----------
        model : str
            Variant name (case-insensitive).

        Returns
        -------
        int
            Index along the ``model`` axis of the arrays.
        """
        name = variant(model).name
        if name not in self.models:
            raise InputError(f"model: {name} is not in this cascade ({', '.join(self.models)})")
        return self.models.index(name)

    def to_dataset(self) -> xr.Dataset:
        """The cascade as labelled arrays (units in each variable's attrs).

        Returns
        -------
        xarray.Dataset
            Dims ``model`` x ``speed_ratio`` x ``frequency``: the spectra, and per run
            the status, peak, final speed, invariant drifts and linear frequencies.
        """
        import xarray as xr

        ms = ("model", "speed_ratio")
        one = {"units": "1"}
        return xr.Dataset(
            {
                "amplitude": (
                    ms + ("frequency",),
                    self.amplitude,
                    {"units": "1", "long_name": "amplitude spectrum of q = tip/l"},
                ),
                "status": (ms, self.status.astype(str)),
                "peak_frequency_ratio": (
                    ms,
                    self.peak_frequency_ratio,
                    {"units": "1", "long_name": "omega_peak / omega_n"},
                ),
                "peak_amplitude": (ms, self.peak_amplitude, one),
                "final_speed_ratio": (ms, self.final_speed_ratio, one),
                "energy_drift": (ms, self.energy_drift, one),
                "angular_momentum_drift": (ms, self.angular_momentum_drift, one),
                "time_reached": (ms, self.time_reached, {"units": "s"}),
                "free_frequency_squared_ratio": (
                    ms,
                    self.free_frequency_squared_ratio,
                    {"units": "1", "hub": "free (coupled eq. 36)"},
                ),
                "held_frequency_squared_ratio": (
                    ms,
                    self.held_frequency_squared_ratio,
                    {"units": "1", "hub": "held (eq. 37)"},
                ),
            },
            coords={
                "model": ("model", list(self.models)),
                "speed_ratio": (
                    "speed_ratio",
                    self.speed_ratio,
                    {"units": "1", "long_name": "theta_dot / omega_n"},
                ),
                "frequency": (
                    "frequency",
                    self.frequency_ratio,
                    {"units": "1", "long_name": "omega / omega_n"},
                ),
                "frequency_hz": (
                    "frequency",
                    self.frequency_ratio * self.omega_n / (2 * math.pi),
                    {"units": "Hz"},
                ),
            },
            attrs={
                "mode": self.mode,
                "omega_n": self.omega_n,
                "omega_n_units": "rad/s",
                "duration_s": self.duration,
                "pulse_duration_s": self.pulse_duration,
                "sample_interval_s": self.sample_interval,
                "hub": "free after the pulse",
                "n_modes": self.n_modes,
                "title": "rotbeam spin-up cascade (paper Figs. 3-6)",
            },
        )


def cascade(
    models: Sequence[str] | str,
    mode: int,
    speed_ratios: Sequence[float],
    *,
    beam: Blade = TABLE2,
    duration: float = 10.0,
    pulse_duration: float | None = None,
    options: SimulationOptions = SimulationOptions(),
    window: str = "hann",
    zero_padding: int = 2,
    max_frequency_ratio: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    n_modes: int = 1,
) -> Cascade:
    """Spin-up spectra for every model and preset speed (Figs. 3-6).

    Parameters
    ----------
    models : str or sequence of str
        Variant names (CM, PM, KM, KPM).
    mode : int
        Mode index.
    speed_ratios : sequence of float
        Preset speeds ``Omega`` (-), each in (0, 20].
    beam : Blade
        Default the paper's Table 2.
    duration, pulse_duration : float
        Run length and torque pulse (s); see :func:`rotbeam.simulation.spin_up`.
    options : SimulationOptions
        Tolerances and sampling (one sample interval serves all runs).
    window, zero_padding : str, int
        Spectrum settings (:func:`rotbeam.simulation.spectra.amplitude_spectrum`).
    max_frequency_ratio : float, optional
        Upper end of the stored grid (``omega / omega_n``); default 1.5 times the
        highest peak found (at least 2).
    progress : callable, optional
        ``progress(done, total)`` after each batch of runs.
    n_modes : int
        1: the single-mode model of ``mode`` (eq. 36); more: the N-mode models
        (:func:`rotbeam.models.nmode.multimode_model`), speeds and frequencies in
        ``omega_n`` of ``mode``.

    Returns
    -------
    Cascade
        Spectra, peaks, final speeds and invariants' drifts per model and speed; a run
        that failed or diverged keeps its status and no spectrum.
    """
    names = [models] if isinstance(models, str) else list(models)
    if not names:
        raise InputError("models: give at least one of CM, PM, KM, KPM")
    names = [variant(n).name for n in names]
    speeds = np.array(
        [v.real("speed_ratios", s, minimum=0.0, maximum=20.0) for s in speed_ratios], dtype=float
    )
    if speeds.size == 0:
        raise InputError("speed_ratios: give at least one speed ratio")
    n_modes = v.integer("n_modes", n_modes, minimum=1, maximum=40)
    hbm: list[HubBeamModel | MultiModeModel]
    if n_modes == 1:
        hbm = [hub_beam_model(n, mode, beam) for n in names]
        ref_mode = None
    else:
        mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
        hbm = [multimode_model(n, n_modes, beam) for n in names]
        ref_mode = mode
    runs_models = [m for m in hbm for _ in speeds]
    runs_speeds = [float(s) for _ in hbm for s in speeds]
    results = spin_up_many(
        runs_models,
        runs_speeds,
        duration=duration,
        pulse_duration=pulse_duration,
        options=options,
        progress=progress,
        mode=ref_mode,
    )
    M, S = len(names), speeds.size
    wn = system(hbm[0], ref_mode).omega_n
    dt = results[0].sample_interval
    tau = results[0].pulse_end
    shape = (M, S)
    status = np.array([r.status for r in results], dtype=object).reshape(shape)
    ok = np.array([r.status == "ok" for r in results])
    peak_f = np.zeros(M * S)
    peak_a = np.zeros(M * S)
    if ok.any():
        signals = np.stack([r.q[r.after_pulse] for r, good in zip(results, ok) if good])
        freq, amp_ok, res = amplitude_spectrum(
            signals, dt, window=window, zero_padding=zero_padding
        )
        df = freq[1] - freq[0]
        min_bin = max(int(math.ceil(2.0 * res / df)), 1)
        f, a = refine_peaks(amp_ok, df, min_bin=min_bin)
        peak_f[ok] = 2 * math.pi * f / wn
        peak_a[ok] = a
    else:
        freq = np.fft.rfftfreq(16, dt)  # no run to analyse: a placeholder axis
        amp_ok = np.zeros((0, freq.size))
    ratio = 2 * math.pi * freq / wn
    fmax = (
        max_frequency_ratio
        if max_frequency_ratio is not None
        else max(2.0, 1.5 * float(peak_f.max(initial=0.0)))
    )
    fmax = v.real("max_frequency_ratio", fmax, minimum=0.0)
    keep = ratio <= fmax
    amp = np.zeros((M * S, int(keep.sum())))
    amp[ok] = amp_ok[:, keep]

    def linear(m, hub: Hub) -> np.ndarray:
        if n_modes == 1:
            return linear_frequencies(m, speeds, hub=hub).frequency_squared_ratio
        lin = multimode_linear_frequencies(
            m.variant, n_modes, speeds, mode=mode, beam=beam, hub=hub
        )
        return lin.frequency_squared_ratio[:, mode - 1]

    free = np.stack([linear(m, "free") for m in hbm])
    held = np.stack([linear(m, "held") for m in hbm])

    def grid(attr: str) -> np.ndarray:
        return np.array([float(getattr(r, attr) or 0.0) for r in results]).reshape(shape)

    return Cascade(
        models=tuple(names),
        mode=results[0].mode,
        speed_ratio=speeds,
        frequency_ratio=ratio[keep],
        amplitude=amp.reshape(M, S, -1),
        status=status,
        peak_frequency_ratio=peak_f.reshape(shape),
        peak_amplitude=peak_a.reshape(shape),
        final_speed_ratio=grid("final_speed_ratio"),
        energy_drift=grid("energy_drift"),
        angular_momentum_drift=grid("angular_momentum_drift"),
        time_reached=grid("time_reached"),
        free_frequency_squared_ratio=free,
        held_frequency_squared_ratio=held,
        omega_n=wn,
        duration=float(duration),
        pulse_duration=tau,
        sample_interval=dt,
        messages=tuple(r.message for r in results),
        n_modes=n_modes,
    )
