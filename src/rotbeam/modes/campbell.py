"""Campbell diagram of a blade: frequencies (Hz) against rotor speed (rpm), modes tracked.

Each speed's modes come from the blade's finite-element model
(:mod:`rotbeam.modes.rotating`). Modes are followed from speed to speed by the
mass-weighted MAC (:mod:`rotbeam.modes.mac`), so a label ("1st edge") follows one
physical mode through veerings; labels are those at the first speed, modes in
ascending frequency there.

**Reduced basis.** The stiffness is affine in ``Omega^2``, so the modes over a
speed range live close to the span of the modes at a few speeds. The sweep solves
the full model at the range's ends, projects onto those modes (Rayleigh-Ritz), and
checks the projection against a full solve at the sweep speed farthest (in
``Omega^2``) from the basis speeds, whose modes then join the basis; it repeats
until the check's largest relative frequency difference is below ``tolerance`` (at
most ``max_basis_speeds`` full solves). The last check is ``reduction_error``.
(A residual bound at every speed would avoid the check solve, but on these stiff
blades its round-off floor, ~1e-6, lies far above the true error, ~1e-10.)
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from .. import _validate as v
from ..blade.description import Blade, IgnoredInput
from ..errors import InputError
from ..limits import BLADE_RANGES
from ..status import STATICALLY_UNSTABLE, TRACKING_LOST
from .fem import Discretisation
from .mac import track
from .rotating import DEFAULT_MODES, FAMILIES, RPM, BladeSolver, label_modes

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = ["CampbellOptions", "CampbellResult", "campbell"]

HARMONICS = (1, 2, 3, 4, 5, 6)


@dataclass(frozen=True)
class CampbellOptions:
    """How a Campbell sweep is solved (defaults for the API and the CLI).

    Parameters
    ----------
    method : {"reduced", "full"}
        ``"reduced"``: Rayleigh-Ritz on modes at a few speeds, checked against a full
        solve; ``"full"``: the full model at every speed.
    extra_modes : int
        Modes computed beyond those asked for, so a tracked mode can move past others.
    tolerance : float
        Largest relative frequency difference between the reduced and the full
        solution at the check speed (-), > 0.
    max_basis_speeds : int
        Cap on full solves that build the reduced basis (>= 2).
    min_mac : float
        A match below this MAC between consecutive speeds is reported as a tracking
        failure (-), in (0, 1).
    """

    method: Literal["reduced", "full"] = "reduced"
    extra_modes: int = 4
    tolerance: float = 1e-9
    max_basis_speeds: int = 8
    min_mac: float = 0.5

    def __post_init__(self) -> None:
        if self.method not in ("reduced", "full"):
            raise InputError(f"method: must be 'reduced' or 'full', got {self.method!r}")
        v.integer("extra_modes", self.extra_modes, minimum=0, maximum=100)
        v.real("tolerance", self.tolerance, minimum=0.0)
        v.integer("max_basis_speeds", self.max_basis_speeds, minimum=2, maximum=100)
        v.real("min_mac", self.min_mac, minimum=0.0, maximum=1.0)


@dataclass(frozen=True, eq=False)
class CampbellResult:
    """A Campbell diagram: tracked modes of one blade over rotor speeds.

    Parameters
    ----------
    blade : str
        The blade's name.
    rpm : ndarray
        Rotor speeds (rpm), ``(speed,)``.
    labels : tuple of str
        One per tracked mode, from the first speed.
    frequencies_hz : ndarray
        ``(mode, speed)`` (Hz); 0 where the mode is statically unstable.
    participation : ndarray
        ``(mode, speed, 2)`` energy shares (flap, edge), summing to 1.
    mac : ndarray
        ``(mode, speed)``: MAC with the same mode at the previous speed (1 at the first).
    crossings : list of dict
        ``{"mode", "harmonic", "rpm", "frequency_hz"}`` where a mode meets ``h P``.
    ignored : tuple of IgnoredInput
        Inputs the model does not use.
    status, message : str
        ``"ok"``, ``"tracking_lost"`` (a match below ``min_mac``) or
        ``"statically_unstable"`` (:mod:`rotbeam.status`).
    reduction_error : float
        Relative frequency difference, reduced against full, at the last check speed
        (0 for ``method="full"``).
    full_solves : int
        Full eigen-solves done.
    options : dict
        How it was solved: ``method``, ``n_modes``, ``elements``.
    """

    blade: str
    rpm: np.ndarray
    labels: tuple[str, ...]
    frequencies_hz: np.ndarray
    participation: np.ndarray
    mac: np.ndarray
    crossings: list[dict[str, Any]]
    ignored: tuple[IgnoredInput, ...]
    status: str = "ok"
    message: str = ""
    reduction_error: float = 0.0
    full_solves: int = 0
    options: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The JSON payload of ``rotbeam campbell --json``.

        Returns
        -------
        dict
            Speeds, per mode its label, frequencies (Hz) and participation, the
            crossings, status and ignored inputs.
        """
        return {
            "rpm": self.rpm.tolist(),
            "modes": [
                {
                    "label": label,
                    "frequencies_hz": self.frequencies_hz[i].tolist(),
                    "participation": {
                        name: self.participation[i, :, k].tolist()
                        for k, name in enumerate(FAMILIES)
                    },
                }
                for i, label in enumerate(self.labels)
            ],
            "crossings": self.crossings,
            "ignored": [item.to_dict() for item in self.ignored],
            "status": self.status,
            "message": self.message,
        }

    def to_dataset(self) -> xr.Dataset:
        """The diagram as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Dims ``(mode, rpm, family)``: frequencies (Hz), participation, MAC.
        """
        import xarray as xr

        return xr.Dataset(
            {
                "frequency_hz": (("mode", "rpm"), self.frequencies_hz, {"units": "Hz"}),
                "participation": (("mode", "rpm", "family"), self.participation),
                "mac": (("mode", "rpm"), self.mac),
            },
            coords={
                "mode": np.arange(len(self.labels)),
                "label": ("mode", list(self.labels)),
                "rpm": ("rpm", self.rpm, {"units": "rpm"}),
                "family": list(FAMILIES),
            },
            attrs={
                "blade": self.blade,
                "status": self.status,
                "message": self.message,
                "reduction_error": self.reduction_error,
                "crossings": json.dumps(self.crossings),
                "ignored": json.dumps([dataclasses.asdict(i) for i in self.ignored]),
            },
        )

    @classmethod
    def load(cls, path: str | Path) -> CampbellResult:
        """Read a result back from the NetCDF file :meth:`save` wrote.

        Parameters
        ----------
        path : str or Path
            The ``.nc`` file.

        Returns
        -------
        CampbellResult
            The result as saved.
        """
        import xarray as xr

        with xr.open_dataset(path, engine="h5netcdf") as ds:
            attrs = dict(ds.attrs)
            return cls(
                blade=str(attrs["blade"]),
                rpm=ds["rpm"].values.copy(),
                labels=tuple(str(x) for x in ds["label"].values),
                frequencies_hz=ds["frequency_hz"].values.copy(),
                participation=ds["participation"].values.copy(),
                mac=ds["mac"].values.copy(),
                crossings=json.loads(attrs["crossings"]),
                ignored=tuple(IgnoredInput(**d) for d in json.loads(attrs["ignored"])),
                status=str(attrs["status"]),
                message=str(attrs["message"]),
                reduction_error=float(attrs["reduction_error"]),
            )

    def plot(self, *, title: str | None = None) -> Figure:
        """Hz against rpm with 1P..6P lines and crossings marked.

        Parameters
        ----------
        title : str, optional
            Axes title; default ``"Campbell diagram: <blade>"``.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from ..plots.campbell import plot_campbell

        return plot_campbell(self, title=title)

    def save(self, out_dir: str | Path, *, stem: str = "campbell") -> list[Path]:
        """Write ``stem.json``, ``.csv``, ``_crossings.csv``, ``.nc``, ``.png``, ``.svg``.

        Parameters
        ----------
        out_dir : str or Path
            Output folder.
        stem : str
            File stem.

        Returns
        -------
        list of Path
            The files written.
        """
        from .. import io

        out = Path(out_dir)
        paths = [io.write_json(out / f"{stem}.json", _finite(self.to_dict()))]
        header = ["rpm"] + [f"{label} (Hz)" for label in self.labels]
        rows = [
            [float(r)] + [float(f) for f in self.frequencies_hz[:, j]]
            for j, r in enumerate(self.rpm)
        ]
        paths.append(io.write_csv(out / f"{stem}.csv", header, rows))
        paths.append(
            io.write_csv(
                out / f"{stem}_crossings.csv",
                ["mode", "harmonic", "rpm", "frequency_hz"],
                [[c["mode"], c["harmonic"], c["rpm"], c["frequency_hz"]] for c in self.crossings],
            )
        )
        paths.append(io.write_netcdf(out / f"{stem}.nc", self.to_dataset()))
        paths += io.save_figure(self.plot(), out / stem)
        return paths


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(x) for k, x in value.items()}
    if isinstance(value, list):
        return [_finite(x) for x in value]
    return value


def crossings(
    rpm: np.ndarray, frequencies_hz: np.ndarray, labels: tuple[str, ...], harmonics=HARMONICS
) -> list[dict[str, Any]]:
    """Speeds where a mode's frequency equals ``h`` times the rotor frequency.

    Found as sign changes of ``f(rpm) - h rpm / 60`` between sampled speeds, placed by
    linear interpolation (exact where ``f`` is linear between samples).
    """
    out = []
    for i, label in enumerate(labels):
        for h in harmonics:
            g = frequencies_hz[i] - h * rpm / 60.0
            for j in range(rpm.size - 1):
                a, b = g[j], g[j + 1]
                if a == 0.0 and j > 0:
                    continue  # counted as the end of the previous interval
                if a * b < 0.0 or b == 0.0:
                    t = a / (a - b)
                    r = rpm[j] + t * (rpm[j + 1] - rpm[j])
                    out.append(
                        {
                            "mode": label,
                            "harmonic": h,
                            "rpm": float(r),
                            "frequency_hz": h * float(r) / 60.0,
                        }
                    )
    out.sort(key=lambda c: (c["rpm"], c["harmonic"]))
    return out


class _Reduced:
    """Rayleigh-Ritz on the span of full modes at a few speeds."""

    def __init__(self, solver: BladeSolver, count: int) -> None:
        self.solver, self.count = solver, count
        self.vectors: list[np.ndarray] = []
        self.speeds: list[float] = []

    def add(self, rpm: float) -> np.ndarray:
        """Full modes at ``rpm`` join the basis; returns their ``omega^2``."""
        lam, x = self.solver.eigen(rpm, self.count)
        self.vectors.append(x)
        self.speeds.append(rpm)
        mat = self.solver.matrices
        basis = np.concatenate(self.vectors).T  # (dof, r)
        # M-orthonormal basis, dropping directions the speeds share (tiny eigenvalues)
        gram = basis.T @ mat.mass @ basis
        g, u = np.linalg.eigh(gram)
        keep = g > 1e-12 * g.max()
        self.basis = basis @ (u[:, keep] / np.sqrt(g[keep]))
        self.k0 = self.basis.T @ mat.stiffness @ self.basis
        self.k2 = self.basis.T @ (mat.geometric - mat.softening) @ self.basis
        return lam

    def solve(self, rpm: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Ritz values ``(speed, n)`` and vectors ``(speed, n, dof)`` at all speeds at once."""
        w2 = (np.asarray(rpm, dtype=float) * RPM) ** 2
        lam, y = np.linalg.eigh(self.k0[None] + w2[:, None, None] * self.k2[None])
        return lam[:, :n], np.swapaxes(np.matmul(self.basis, y[:, :, :n]), 1, 2)


def campbell(
    blade: Blade,
    rpm: np.ndarray | list[float],
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
    options: CampbellOptions = CampbellOptions(),
) -> CampbellResult:
    """Campbell diagram of ``blade`` over rotor speeds ``rpm``.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : array_like
        Rotor speeds (rpm), >= 0, in increasing order.
    n_modes : int
        Modes to track (the lowest ``n_modes`` at the first speed).
    discretisation : Discretisation
        Finite-element mesh.
    options : CampbellOptions
        Solution method, tracking margin and tolerances.

    Returns
    -------
    CampbellResult
        Frequencies, participation and MAC per mode and speed, crossings with the
        1P..6P lines and a status.
    """
    speeds = np.array(
        [v.in_range("rpm", r, BLADE_RANGES["rotor_speed"]) for r in np.atleast_1d(rpm)]
    )
    if speeds.size == 0:
        raise InputError("rpm: give at least one rotor speed")
    if np.any(np.diff(speeds) <= 0.0):
        raise InputError("rpm: speeds must increase strictly")
    solver = BladeSolver(blade, discretisation)
    n = v.integer("modes", n_modes, minimum=1, maximum=solver.matrices.size)
    count = min(n + options.extra_modes, solver.matrices.size)
    mass = solver.matrices.mass
    reduction_error, full_solves = 0.0, 0
    if options.method == "full" or speeds.size <= 2:
        lam_all = np.empty((speeds.size, count))
        vec_all = np.empty((speeds.size, count, solver.matrices.size))
        for j, r in enumerate(speeds):
            lam_all[j], vec_all[j] = solver.eigen(float(r), count)
        full_solves = speeds.size
    else:
        reduced = _Reduced(solver, min(count + 4, solver.matrices.size))
        for r in (speeds[0], speeds[-1]):
            reduced.add(float(r))
        while True:
            # check at the sweep speed farthest in Omega^2 from every basis speed
            gap = np.min(np.abs(speeds[:, None] ** 2 - np.array(reduced.speeds) ** 2), axis=1)
            check = float(speeds[int(np.argmax(gap))])
            approx = reduced.solve(np.array([check]), count)[0][0]
            exact = reduced.add(check)[:count]
            reduction_error = float(np.max(np.abs(np.sqrt(approx / exact) - 1.0)))
            if (
                reduction_error <= options.tolerance
                or len(reduced.speeds) >= options.max_basis_speeds
            ):
                break
        lam_all, vec_all = reduced.solve(speeds, count)
        full_solves = len(reduced.speeds)
    # tracking: the lowest n at the first speed, then by MAC
    order = np.empty((speeds.size, n), dtype=int)
    macs = np.ones((n, speeds.size))
    order[0] = np.arange(n)
    status, message = "ok", ""
    for j in range(1, speeds.size):
        prev = vec_all[j - 1][order[j - 1]]
        index, mac = track(prev, vec_all[j], mass)
        order[j], macs[:, j] = index, mac
    lam = np.array([lam_all[j, order[j]] for j in range(speeds.size)]).T  # (mode, speed)
    vectors = np.array([vec_all[j][order[j]] for j in range(speeds.size)])  # (speed, mode, dof)
    part = solver.participation(vectors.reshape(-1, vectors.shape[-1]))
    part = part.reshape(speeds.size, n, 2).transpose(1, 0, 2)
    first = solver.participation(vec_all[0])
    labels = label_modes(first)[:n]
    worst = np.unravel_index(np.argmin(macs), macs.shape)
    if macs[worst] < options.min_mac:
        status = TRACKING_LOST
        message = (
            f"{labels[worst[0]]}: MAC {macs[worst]:.3f} between {speeds[worst[1] - 1]:g} and "
            f"{speeds[worst[1]]:g} rpm (below {options.min_mac:g}); sample speeds more finely"
        )
    if np.any(lam <= 0.0):
        i, j = np.argwhere(lam <= 0.0)[0]
        status = STATICALLY_UNSTABLE
        message = f"{labels[i]} has omega^2 <= 0 at {speeds[j]:g} rpm"
    freq = np.sqrt(np.maximum(lam, 0.0)) / (2.0 * math.pi)
    return CampbellResult(
        blade=blade.name,
        rpm=speeds,
        labels=labels,
        frequencies_hz=freq,
        participation=part,
        mac=macs,
        crossings=crossings(speeds, freq, labels),
        ignored=solver._ignored,
        status=status,
        message=message,
        reduction_error=reduction_error,
        full_solves=full_solves,
        options={
            "method": options.method,
            "n_modes": n,
            "elements": int(solver.matrices.nodes.size - 1),
        },
    )
