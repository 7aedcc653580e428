"""The result of one time simulation: data, status and invariants, never NaN."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..models.scales import Scales
from ..results import Result
from ..status import check as check_status
from .spectra import Spectrum, spectrum

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["Hub", "SimulationResult", "Status"]

Status = Literal["ok", "statically_unstable", "failed"]
Hub = Literal["free", "prescribed"]


@dataclass(frozen=True)
class SimulationResult(Result):
    """One run of eq. (36) (free hub) or of its q row (prescribed hub motion).

    Parameters
    ----------
    model, mode : str, int
        Variant and mode.
    hub : {"free", "prescribed"}
        Hub free after the torque pulse, or hub motion prescribed.
    status : {"ok", "statically_unstable", "failed"}
        ``statically_unstable``: ``|q|`` exceeded the deflection limit at
        :attr:`time_reached`; ``failed``: the integrator stopped (message says why).
    message : str
        Human-readable account of how the run ended.
    time_reached : float
        Last time integrated (s).
    nfev, steps, rejected : int
        Right-hand-side evaluations, accepted and rejected steps (all runs of a
        spin-up's amplitude search included in ``nfev``; steps of the last run).
    time : ndarray
        Sample times (s), uniform from 0, up to :attr:`time_reached`.
    theta, q, theta_dot, q_dot : ndarray
        Hub angle (rad), tip deflection / l (-), hub speed (rad/s), dq/dt (1/s).
    pulse_end : float
        End of the torque pulse (free hub) or of the prescribed ramp (s); the
        invariants are referred to this instant and the spectrum uses later samples.
    omega_n : float
        The mode's nonrotating natural frequency (rad/s).
    target_speed_ratio : float
        Requested ``Omega = theta_dot / omega_n``.
    final_speed_ratio : float
        Mean hub speed after the pulse over ``omega_n``: ``(theta(t_end) -
        theta(tau)) / ((t_end - tau) omega_n)``. 0 if the run did not finish.
    energy_drift : float
        Largest ``|E - E(tau)| / |E(tau)|`` over accepted steps after the pulse
        (free hub: the Jacobi integral of eq. 36; prescribed constant speed: that of
        the q equation).
    angular_momentum_drift : float or None
        Same for ``p_theta`` (free hub only).
    torque_amplitude : float or None
        Peak torque of the sin^2 pulse (N m), if one was used.
    speed_iterations : int
        Runs made by the amplitude search (1 if none).
    n_modes : int
        Modes in the model (1: eq. 36; ``mode`` then is the reference mode whose
        ``omega_n`` measures speeds and frequencies).
    modal : ndarray or None
        Modal coordinates ``q_i`` (tip / l each), shape ``(samples, n_modes)``, for
        N-mode runs; :attr:`q` is their sum, the tip deflection.
    work_balance_drift : float or None
        N-mode runs: largest ``|E - W - E(0)|`` over the whole run (torque pulse or
        ramp included), ``W`` the work done on the hub, over the largest ``|E|``.
    length : float or None
        Beam length (m): :attr:`tip_deflection_m` is ``q * length``.
    """

    model: str
    mode: int
    hub: Hub
    status: Status
    message: str
    time_reached: float
    nfev: int
    steps: int
    rejected: int
    time: np.ndarray = field(repr=False)
    theta: np.ndarray = field(repr=False)
    q: np.ndarray = field(repr=False)
    theta_dot: np.ndarray = field(repr=False)
    q_dot: np.ndarray = field(repr=False)
    pulse_end: float
    omega_n: float
    target_speed_ratio: float
    final_speed_ratio: float
    energy_drift: float
    angular_momentum_drift: float | None
    torque_amplitude: float | None = None
    speed_iterations: int = 1
    n_modes: int = 1
    modal: np.ndarray | None = field(default=None, repr=False)
    work_balance_drift: float | None = None
    length: float | None = None

    def __post_init__(self) -> None:
        check_status(self.status)

    @property
    def sample_interval(self) -> float:
        """Output sample interval (s)."""
        return float(self.time[1] - self.time[0]) if self.time.size > 1 else 0.0

    @property
    def after_pulse(self) -> np.ndarray:
        """Boolean mask of the samples at or after :attr:`pulse_end`."""
        return self.time >= self.pulse_end

    @property
    def speed_error(self) -> float:
        """``final_speed_ratio / target_speed_ratio - 1`` (0 target: the difference)."""
        if self.target_speed_ratio == 0.0:
            return self.final_speed_ratio
        return self.final_speed_ratio / self.target_speed_ratio - 1.0

    @property
    def tip_deflection_m(self) -> np.ndarray:
        """Tip deflection in the hub frame (m), ``q * length``."""
        if self.length is None:
            raise AttributeError("tip_deflection_m: this result has no beam length")
        return self.q * self.length

    def series(self) -> dict[str, list[float]]:
        """JSON-ready time series.

        Returns
        -------
        dict
            ``t`` (s), ``tip_deflection_m`` (m) and ``theta_dot`` (rad/s), as lists.
        """
        out = {"t": self.time.tolist(), "tip_deflection_m": self.tip_deflection_m.tolist()}
        out["theta_dot"] = self.theta_dot.tolist()
        return out

    @property
    def peak_deflection(self) -> float:
        """``max |q|`` after the pulse (-)."""
        q = self.q[self.after_pulse]
        return float(np.max(np.abs(q))) if q.size else 0.0

    def spectrum(self, *, window: str = "hann", zero_padding: int = 4) -> Spectrum | None:
        """Amplitude spectrum of ``q(t)`` after the pulse.

        Parameters
        ----------
        window : str
            Window name (:func:`rotbeam.simulation.spectra.amplitude_spectrum`).
        zero_padding : int
            Zero-padding factor of the FFT.

        Returns
        -------
        Spectrum or None
            The spectrum and its refined peak; ``None`` unless ``status`` is ``"ok"``.
        """
        if self.status != "ok":
            return None
        if (window, zero_padding) == ("hann", 4):  # summary, dataset and plot share it
            return self._default_spectrum
        return self._spectrum(window, zero_padding)

    @cached_property
    def _default_spectrum(self) -> Spectrum:
        return self._spectrum("hann", 4)

    def _spectrum(self, window: str, zero_padding: int) -> Spectrum:
        return spectrum(
            self.q[self.after_pulse],
            self.sample_interval,
            window=window,
            zero_padding=zero_padding,
            omega_n=self.omega_n,
        )

    UNITS = {
        "time_reached": "time_reached_s",
        "pulse_end": "pulse_end_s",
        "omega_n": "omega_n_rad_s",
        "torque_amplitude": "torque_amplitude_n_m",
        "length": "length_m",
    }
    SERIES = ("time", "theta", "q", "theta_dot", "q_dot", "modal")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the ``rotbeam simulate --json`` payload).

        Returns
        -------
        dict
            Model, mode, hub, status and message, target and final speed ratios (and
            rpm), the vibration frequency ratio (and Hz) and tip amplitude of the
            spectrum's peak (``None`` unless ok), the invariants' drifts and the
            solver's counters; keys carry their units (``_s``, ``_rad_s``, ``_hz``,
            ``_rpm``, ``_m``).
        """
        spec = self.spectrum()
        scales = Scales(self.omega_n, self.length or float("nan"))
        ratio = None if spec is None else spec.peak_frequency_ratio
        out = {
            "model": self.model,
            "mode": self.mode,
            "hub": self.hub,
            "status": self.status,
            "message": self.message,
            "target_speed_ratio": self.target_speed_ratio,
            "final_speed_ratio": self.final_speed_ratio,
            "final_speed_rpm": scales.rpm(self.final_speed_ratio),
            "vibration_frequency_ratio": ratio,
            "vibration_frequency_hz": None if ratio is None else scales.hz(ratio),
            "tip_amplitude": None if spec is None else spec.peak_amplitude,
            "peak_deflection": self.peak_deflection,
            "energy_drift": self.energy_drift,
            "angular_momentum_drift": self.angular_momentum_drift,
            "time_reached_s": self.time_reached,
            "pulse_end_s": self.pulse_end,
            "torque_amplitude_n_m": self.torque_amplitude,
            "omega_n_rad_s": self.omega_n,
            "nfev": self.nfev,
            "steps": self.steps,
            "rejected": self.rejected,
            "speed_iterations": self.speed_iterations,
            "n_modes": self.n_modes,
            "work_balance_drift": self.work_balance_drift,
        }
        if self.length is not None:
            out["length_m"] = self.length
            out["peak_deflection_m"] = scales.tip_deflection_m(self.peak_deflection)
        return out

    def to_dataset(self) -> xr.Dataset:
        """The time series as labelled arrays.

        Returns
        -------
        xarray.Dataset
            ``theta`` (rad), ``q`` (-), their rates (rad/s, 1/s) over ``time`` (s); the
            :meth:`to_dict` as global attributes.
        """
        import xarray as xr

        attrs = {
            k: ("" if val is None else val)
            for k, val in self.to_dict().items()
            if not (isinstance(val, float) and not math.isfinite(val))
        }
        data: dict[str, Any] = {
            "theta": ("time", self.theta, {"units": "rad", "long_name": "hub angle"}),
            "q": ("time", self.q, {"units": "1", "long_name": "tip deflection / l"}),
            "theta_dot": ("time", self.theta_dot, {"units": "rad/s", "long_name": "hub speed"}),
            "q_dot": ("time", self.q_dot, {"units": "1/s"}),
        }
        coords: dict[str, Any] = {"time": ("time", self.time, {"units": "s"})}
        if self.modal is not None:
            data["modal_q"] = (
                ("time", "basis_mode"),
                self.modal,
                {"units": "1", "long_name": "modal coordinate q_i (tip / l)"},
            )
            coords["basis_mode"] = ("basis_mode", np.arange(1, self.n_modes + 1))
        return xr.Dataset(data, coords=coords, attrs=attrs)
