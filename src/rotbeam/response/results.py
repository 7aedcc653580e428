"""Result objects of the forced-response and backbone analyses: data, status, save/load.

Failure is data: every result carries ``status`` and a human-readable ``message`` and
keeps every converged point. Results save to NetCDF (``save``/``load``) and CSV.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..io import write_csv, write_netcdf
from ..models import ConstantSpeedEquation

__all__ = ["BackboneResult", "Fold", "ResponseCurve"]


@dataclass(frozen=True)
class Fold:
    """A fold (saddle-node turning point) of a response branch.

    ``frequency`` and ``amplitude`` come from a parabola through the three points
    around the sign change of ``dw/ds``; ``index`` is the point just before it.
    """

    frequency: float
    amplitude: float
    branch: int
    index: int

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class ResponseCurve:
    """Forced periodic response of eq. (40) along one or more continued branches.

    Attributes
    ----------
    equation : ConstantSpeedEquation or None
        The reduced equation solved (eq. 38-40); ``None`` for an N-mode system.
    force, damping : float
        Forcing amplitude ``F`` (largest generalised force for N modes) and damping
        ratio ``zeta`` (time ``t* = omega_n t``).
    harmonics : int
        Highest harmonic ``H``; ``odd_only`` says whether even ones were dropped.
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
    status : str
        ``"ok"``, ``"failed"`` or ``"max_points"``.
    message : str
        Why each branch stopped.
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

    @property
    def success(self) -> bool:
        return self.status == "ok"

    def __len__(self) -> int:
        return int(self.frequency.size)

    def branches(self) -> list[np.ndarray]:
        """Index arrays of the points of each branch, in order."""
        return [np.flatnonzero(self.branch == b) for b in np.unique(self.branch)]

    def points(self) -> list[dict]:
        """One dict per point: frequency, amplitude, stable, branch."""
        return [
            {"frequency": float(f), "amplitude": float(a), "stable": bool(s), "branch": int(b)}
            for f, a, s, b in zip(self.frequency, self.amplitude, self.stable, self.branch)
        ]

    # --- persistence ------------------------------------------------------------------
    def to_dataset(self):
        """An ``xarray.Dataset`` (complex multipliers stored as real and imaginary parts)."""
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
        """Write NetCDF-4 (atomically)."""
        return write_netcdf(path, self.to_dataset())

    @classmethod
    def load(cls, path: str | Path) -> ResponseCurve:
        """Read a file written by :meth:`save`."""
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
        """Write one row per point: frequency, amplitude, stable, branch, residual."""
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
class BackboneResult:
    """Free-vibration frequency versus amplitude by harmonic balance.

    Attributes
    ----------
    equation : ConstantSpeedEquation
    harmonics : int
        Highest harmonic ``H`` of the cosine series.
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

    @property
    def success(self) -> bool:
        return self.status == "ok"

    def to_csv(self, path: str | Path) -> Path:
        rows = [
            (float(a), float(f), s, float(r))
            for a, f, s, r in zip(self.amplitude, self.frequency, self.point_status, self.residual)
        ]
        return write_csv(path, ["amplitude", "frequency_ratio", "status", "residual"], rows)
