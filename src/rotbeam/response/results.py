"""Result objects of the forced-response and backbone analyses: data, status, save/load.

Failure is data: every result carries ``status`` and a human-readable ``message`` and
keeps every converged point. Results save to NetCDF (``save``/``load``) and CSV.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..io import write_csv, write_netcdf
from ..models.single import ConstantSpeedEquation
from ..results import Result
from ..status import check as check_status

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["BackboneResult", "Fold", "ResponseCurve"]


@dataclass(frozen=True)
class Fold:
    """A fold (saddle-node turning point) of a response branch.

    Parameters
    ----------
    frequency : float
        Excitation frequency of the fold over omega_n (-), from a parabola through the
        three points around the sign change of ``dw/ds``.
    amplitude : float
        ``max|q|`` at the fold (tip deflection / l).
    branch : int
        Branch number.
    index : int
        Index of the curve point just before the fold.
    """

    frequency: float
    amplitude: float
    branch: int
    index: int

    def as_dict(self) -> dict[str, Any]:
        """The fold as a plain dict.

        Returns
        -------
        dict
            ``frequency``, ``amplitude``, ``branch``, ``index``.
        """
        return asdict(self)


@dataclass(frozen=True, eq=False)
class ResponseCurve(Result):
    """Forced periodic response of eq. (40) along one or more continued branches.

    Parameters
    ----------
    equation : ConstantSpeedEquation or None
        The reduced equation solved (eq. 38-40); ``None`` for an N-mode system.
    force, damping : float
        Forcing amplitude ``F`` (largest generalised force for N modes) and damping
        ratio ``zeta`` (time ``t* = omega_n t``).
    harmonics : int
        Highest harmonic ``H``.
    odd_only : bool
        Whether the even harmonics were dropped.
    frequency : numpy.ndarray
        Excitation frequency over omega_n, per point, in continuation order.
    amplitude : numpy.ndarray
        Tip amplitude ``max |sum_i q_i|`` over a period (tip deflection / l).
    stable : numpy.ndarray
        Floquet-stable (all multipliers in the unit disc).
    multipliers : numpy.ndarray
        ``(P, 2 n_dof)`` complex Floquet multipliers.
    coefficients : numpy.ndarray
        ``(P, n_dof n)`` Fourier coefficients ``[a0, a1, b1, ...]`` of each ``q_i(tau)``,
        DOF-major.
    residual : numpy.ndarray
        Max-norm of the HB residual at each point (force units).
    branch : numpy.ndarray
        Branch number of each point (0, 1, ...).
    folds : tuple of Fold
        The turning points found along the branches.
    status : str
        ``"ok"``, ``"failed"`` or ``"max_points"``.
    message : str
        Why each branch stopped.
    newton_calls : int
        Corrector solves used.
    freq_range : tuple of float
        The excitation range requested (over omega_n).
    n_dof : int
        Modal coordinates (1 for eq. 40).
    label : str
        What was solved.
    """

    equation: ConstantSpeedEquation | None
    force: float
    damping: float
    harmonics: int
    odd_only: bool
    frequency: np.ndarray
    amplitude: np.ndarray
    stable: np.ndarray
    multipliers: np.ndarray
    coefficients: np.ndarray
    residual: np.ndarray
    branch: np.ndarray
    folds: tuple[Fold, ...]
    status: str
    message: str
    newton_calls: int = 0
    freq_range: tuple[float, float] = field(default=(np.nan, np.nan))
    n_dof: int = 1
    label: str = ""

    def __post_init__(self) -> None:
        check_status(self.status)

    def __len__(self) -> int:
        return int(self.frequency.size)

    def branches(self) -> list[np.ndarray]:
        """The points of each branch.

        Returns
        -------
        list of ndarray
            Per branch, the indices of its points, in continuation order.
        """
        return [np.flatnonzero(self.branch == b) for b in np.unique(self.branch)]

    def points(self) -> list[dict]:
        """One JSON-ready record per point.

        Returns
        -------
        list of dict
            ``frequency`` (over omega_n), ``amplitude`` (max|q|), ``stable``, ``branch``.
        """
        return [
            {"frequency": float(f), "amplitude": float(a), "stable": bool(s), "branch": int(b)}
            for f, a, s, b in zip(self.frequency, self.amplitude, self.stable, self.branch)
        ]

    # --- persistence ------------------------------------------------------------------
    def to_dataset(self) -> xr.Dataset:
        """The curve as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Per point and per fold; complex multipliers stored as real and imaginary
            parts, the equation and options as attributes.
        """
        import xarray as xr

        mu = np.asarray(self.multipliers)
        ds = xr.Dataset(
            {
                "frequency": ("point", self.frequency, {"units": "1 (w / omega_n)"}),
                "amplitude": ("point", self.amplitude, {"units": "1 (max|q|, tip/l)"}),
                "stable": ("point", self.stable.astype(np.int8)),
                "multiplier_real": (("point", "multiplier"), mu.real),
                "multiplier_imag": (("point", "multiplier"), mu.imag),
                "coefficients": (("point", "coefficient"), self.coefficients),
                "residual": ("point", self.residual),
                "branch": ("point", self.branch.astype(np.int32)),
                "fold_frequency": ("fold", np.array([f.frequency for f in self.folds])),
                "fold_amplitude": ("fold", np.array([f.amplitude for f in self.folds])),
                "fold_branch": ("fold", np.array([f.branch for f in self.folds], np.int32)),
                "fold_index": ("fold", np.array([f.index for f in self.folds], np.int32)),
            },
            attrs={
                "force": self.force,
                "damping": self.damping,
                "harmonics": self.harmonics,
                "odd_only": int(self.odd_only),
                "status": self.status,
                "message": self.message,
                "newton_calls": self.newton_calls,
                "freq_range": list(self.freq_range),
                "n_dof": self.n_dof,
                "label": self.label,
                **(
                    {}
                    if self.equation is None
                    else {f"eq_{k}": v for k, v in asdict(self.equation).items()}
                ),
            },
        )
        return ds

    def save(self, path: str | Path) -> Path:
        """Write NetCDF-4 (atomically).

        Parameters
        ----------
        path : str or Path
            Target file (``.nc``).

        Returns
        -------
        Path
            The file written.
        """
        return write_netcdf(path, self.to_dataset())

    @classmethod
    def load(cls, path: str | Path) -> ResponseCurve:
        """Read a file written by :meth:`save`.

        Parameters
        ----------
        path : str or Path
            The NetCDF file.

        Returns
        -------
        ResponseCurve
            The curve as saved.
        """
        import xarray as xr

        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        a = ds.attrs
        eqk = {k[3:]: float(v) for k, v in a.items() if k.startswith("eq_")}
        eq = ConstantSpeedEquation(**eqk) if eqk else None
        folds = tuple(
            Fold(float(f), float(am), int(b), int(i))
            for f, am, b, i in zip(
                ds.fold_frequency.values,
                ds.fold_amplitude.values,
                ds.fold_branch.values,
                ds.fold_index.values,
            )
        )
        fr = np.atleast_1d(a["freq_range"])
        return cls(
            eq,
            float(a["force"]),
            float(a["damping"]),
            int(a["harmonics"]),
            bool(a["odd_only"]),
            ds.frequency.values,
            ds.amplitude.values,
            ds.stable.values.astype(bool),
            ds.multiplier_real.values + 1j * ds.multiplier_imag.values,
            ds.coefficients.values,
            ds.residual.values,
            ds.branch.values.astype(int),
            folds,
            str(a["status"]),
            str(a["message"]),
            int(a["newton_calls"]),
            (float(fr[0]), float(fr[1])),
            int(a.get("n_dof", 1)),
            str(a.get("label", "")),
        )

    def to_csv(self, path: str | Path) -> Path:
        """Write one CSV row per point: frequency, amplitude, stable, branch, residual.

        Parameters
        ----------
        path : str or Path
            Target CSV file.

        Returns
        -------
        Path
            The file written.
        """
        rows = [
            (float(f), float(a), int(s), int(b), float(r))
            for f, a, s, b, r in zip(
                self.frequency, self.amplitude, self.stable, self.branch, self.residual
            )
        ]
        return write_csv(
            path, ["frequency_ratio", "amplitude", "stable", "branch", "residual"], rows
        )


@dataclass(frozen=True, eq=False)
class BackboneResult(Result):
    """Free-vibration frequency versus amplitude by harmonic balance.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        The reduced equation (eq. 38).
    harmonics : int
        Highest harmonic ``H`` of the cosine series.
    odd_only : bool
        Whether only odd harmonics were kept.
    amplitude : numpy.ndarray
        Requested amplitudes ``A`` (tip deflection / l), in the caller's order;
        ``q`` oscillates between ``-A`` and ``A`` (``A = q(0)``, the turning point).
    frequency : numpy.ndarray
        Nonlinear frequency over omega_n (NaN where not converged).
    point_status : tuple of str
        ``"ok"``, ``"failed"`` (Newton did not converge) or ``"skipped"`` (after a
        failure further along the amplitude continuation), per amplitude.
    coefficients : numpy.ndarray
        ``(P, n)`` cosine coefficients ``[a0, a1, a2, ...]`` (NaN rows where failed).
    residual : numpy.ndarray
        Max-norm HB residual per point.
    status, message : str
        ``"ok"`` when every point converged, else ``"failed"``.
    """

    equation: ConstantSpeedEquation
    harmonics: int
    odd_only: bool
    amplitude: np.ndarray
    frequency: np.ndarray
    point_status: tuple[str, ...]
    coefficients: np.ndarray
    residual: np.ndarray
    status: str
    message: str

    def __post_init__(self) -> None:
        check_status(self.status)
        for s in self.point_status:
            check_status(s)

    def to_csv(self, path: str | Path) -> Path:
        """Write one CSV row per amplitude: amplitude, frequency ratio, status, residual.

        Parameters
        ----------
        path : str or Path
            Target CSV file.

        Returns
        -------
        Path
            The file written.
        """
        rows = [
            (float(a), float(f), s, float(r))
            for a, f, s, r in zip(self.amplitude, self.frequency, self.point_status, self.residual)
        ]
        return write_csv(path, ["amplitude", "frequency_ratio", "status", "residual"], rows)
