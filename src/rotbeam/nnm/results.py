"""The result of an NNM backbone computation: data, status, shapes, save/load."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..io import write_csv, write_netcdf
from ..results import Result
from .resonance import BranchPoint

if TYPE_CHECKING:
    import xarray as xr
    from numpy.typing import ArrayLike

__all__ = ["NNMResult"]


@dataclass(frozen=True, eq=False)
class NNMResult(Result):
    """NNM ``mode`` of an N-mode model at held speed, per requested amplitude.

    Parameters
    ----------
    model : str
        Variant name.
    mode, n_modes : int
        The NNM's linear mode and the modes in the basis.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}``.
    harmonics : int
        Highest harmonic of the HB series.
    amplitude : numpy.ndarray
        Tip deflection / l at the turning point of the orbit (the caller's order).
    frequency_ratio : numpy.ndarray
        NNM frequency over ``omega_{n,mode}`` (NaN where not converged).
    energy : numpy.ndarray
        Conserved energy of the orbit, units ``m_b l^2 omega_{n,mode}^2 / 4``
        (:mod:`rotbeam.response.polynomial`).
    stable : numpy.ndarray or None
        Floquet-stable orbit (``None`` if stability was not computed).
    multipliers : numpy.ndarray
        ``(P, 2N)`` complex Floquet multipliers.
    partner_frequency : numpy.ndarray or None
        ``(P, N)`` Floquet frequencies of all modes (:mod:`.resonance`).
    coefficients : numpy.ndarray
        ``(P, N nb)`` Fourier coefficients of the modal coordinates (DOF-major).
    turning_shape : numpy.ndarray
        ``(P, N)`` modal coordinates at the turning point (sum = amplitude): the NNM shape.
    residual : numpy.ndarray
        Max-norm of the HB residual per point.
    converged : numpy.ndarray
        Whether each point converged.
    linear : numpy.ndarray
        Linear frequencies of all modes of the model (over omega_{n,mode}).
    branch_points : tuple of BranchPoint
        Internal resonances met along the backbone (:mod:`.resonance`).
    status, message : str
        Outcome and what happened.
    """

    model: str
    mode: int
    n_modes: int
    speed_ratio: float
    harmonics: int
    amplitude: np.ndarray
    frequency_ratio: np.ndarray
    energy: np.ndarray
    stable: np.ndarray | None
    multipliers: np.ndarray
    partner_frequency: np.ndarray | None
    coefficients: np.ndarray
    turning_shape: np.ndarray
    residual: np.ndarray
    converged: np.ndarray
    linear: np.ndarray
    branch_points: tuple[BranchPoint, ...]
    status: str
    message: str

    @classmethod
    def empty(
        cls,
        *,
        model: str,
        mode: int,
        n_modes: int,
        speed_ratio: float,
        harmonics: int,
        linear: ArrayLike,
        status: str,
        message: str,
    ) -> NNMResult:
        """A result without points (no NNM exists or none converged).

        Parameters
        ----------
        model : str
            Variant name.
        mode, n_modes : int
            The NNM's linear mode and the modes in the basis.
        speed_ratio : float
            ``Omega = theta_dot / omega_{n,mode}`` (-).
        harmonics : int
            Highest harmonic.
        linear : array_like
            Linear frequencies of all modes (over omega_{n,mode}).
        status, message : str
            Why it is empty.

        Returns
        -------
        NNMResult
            With zero points.
        """
        e = np.empty(0)
        return cls(
            model,
            mode,
            n_modes,
            speed_ratio,
            harmonics,
            e,
            e,
            e,
            np.empty(0, bool),
            np.empty((0, 2 * n_modes), complex),
            np.empty((0, n_modes)),
            np.empty((0, 0)),
            np.empty((0, n_modes)),
            e,
            np.empty(0, bool),
            np.asarray(linear),
            (),
            status,
            message,
        )

    def __len__(self) -> int:
        return int(self.amplitude.size)

    def points(self) -> list[dict]:
        """One JSON-ready record per converged point.

        Returns
        -------
        list of dict
            ``amplitude``, ``frequency_ratio``, ``energy``, ``stable`` (``None`` if not
            computed).
        """
        out = []
        for i in np.flatnonzero(self.converged):
            out.append(
                {
                    "amplitude": float(self.amplitude[i]),
                    "frequency_ratio": float(self.frequency_ratio[i]),
                    "energy": float(self.energy[i]),
                    "stable": None if self.stable is None else bool(self.stable[i]),
                }
            )
        return out

    def deflection(self, zeta: ArrayLike) -> np.ndarray:
        """Spanwise NNM shape at each turning point.

        Parameters
        ----------
        zeta : float or array_like
            Span fraction ``s / l`` in [0, 1].

        Returns
        -------
        ndarray, shape (P, len(zeta))
            ``v(zeta) / l``.
        """
        from ..modes.cantilever import cantilever_mode

        z = np.atleast_1d(np.asarray(zeta, dtype=float))
        phi = np.array([cantilever_mode(i)(z) for i in range(1, self.n_modes + 1)])
        return self.turning_shape @ phi

    # --- persistence ------------------------------------------------------------------
    def to_dataset(self) -> xr.Dataset:
        """The backbone as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Per point; complex multipliers as real and imaginary parts.
        """
        import xarray as xr

        mu = np.asarray(self.multipliers)
        stable = (
            np.full(len(self), -1, np.int8) if self.stable is None else self.stable.astype(np.int8)
        )
        bp = self.branch_points
        data = {
            "amplitude": ("point", self.amplitude, {"units": "1 (tip deflection / l)"}),
            "frequency_ratio": ("point", self.frequency_ratio, {"units": "1 (w / omega_n)"}),
            "energy": ("point", self.energy),
            "stable": ("point", stable),
            "converged": ("point", self.converged.astype(np.int8)),
            "residual": ("point", self.residual),
            "multiplier_real": (("point", "multiplier"), mu.real),
            "multiplier_imag": (("point", "multiplier"), mu.imag),
            "turning_shape": (("point", "modal_coordinate"), self.turning_shape),
            "coefficients": (("point", "coefficient"), self.coefficients),
            "linear_frequency_ratio": ("modal_coordinate", self.linear),
            "branch_amplitude": ("branch_point", np.array([b.amplitude for b in bp])),
            "branch_frequency_ratio": (
                "branch_point",
                np.array([b.frequency_ratio for b in bp]),
            ),
            "branch_partner_mode": (
                "branch_point",
                np.array([b.partner_mode for b in bp], np.int32),
            ),
            "branch_ratio": ("branch_point", np.array([b.ratio for b in bp], dtype=str)),
        }
        if self.partner_frequency is not None:
            data["partner_frequency"] = (("point", "modal_coordinate"), self.partner_frequency)
        return xr.Dataset(
            data,
            attrs={
                "model": self.model,
                "mode": self.mode,
                "n_modes": self.n_modes,
                "speed_ratio": self.speed_ratio,
                "harmonics": self.harmonics,
                "status": self.status,
                "message": self.message,
            },
        )

    def save(self, path: str | Path) -> Path:
        """Write NetCDF-4 atomically.

        Parameters
        ----------
        path : str or Path
            Target ``.nc`` file.

        Returns
        -------
        Path
            The file written.
        """
        return write_netcdf(path, self.to_dataset())

    def to_csv(self, path: str | Path) -> Path:
        """One CSV row per amplitude: frequency, energy, stability and the turning shape.

        Parameters
        ----------
        path : str or Path
            Target CSV file.

        Returns
        -------
        Path
            The file written.
        """
        header = ["amplitude", "frequency_ratio", "energy", "stable", "converged", "residual"]
        header += [f"q{i + 1}" for i in range(self.n_modes)]
        rows = []
        for i in range(len(self)):
            st = "" if self.stable is None else int(self.stable[i])
            rows.append(
                [
                    float(self.amplitude[i]),
                    float(self.frequency_ratio[i]),
                    float(self.energy[i]),
                    st,
                    int(self.converged[i]),
                    float(self.residual[i]),
                    *(float(v) for v in self.turning_shape[i]),
                ]
            )
        return write_csv(path, header, rows)
