"""Campbell diagram of a blade: frequencies (Hz) against rotor speed (rpm), modes tracked,
with the operating range, the margins at the rated speed and optional exclusion bands.

Each speed's modes come from the blade's finite-element model
(:mod:`rotbeam.modes.rotating`), through a reduced basis checked against full solves
(:mod:`rotbeam.modes.tracked`). Modes are followed from speed to speed by the
mass-weighted MAC (:mod:`rotbeam.modes.mac`), so a label ("1st edge") follows one
physical mode through veerings; labels are those at the first speed, modes in
ascending frequency there.

What a design review reads off it:

* **Crossings** of each tracked mode with the excitation lines ``h P``
  (``f = h rpm / 60``), found by root-finding on the tracked modes between the samples
  (:mod:`rotbeam.modes.crossings`), so they do not depend on the sampling.
* **Margins at the rated speed**: per mode and harmonic,
  ``margin = (f_mode - f_excitation) / f_excitation`` (%), positive when the mode lies
  above the line.
* **Exclusion bands** (optional, ``exclusion_percent = x``): every stretch of the
  operating range (cut-in to rated) where a mode lies within ``+-x %`` of an ``h P``
  line, its ends found by root-finding on the band's edges.
* **Validity**: the modes whose estimated shear correction, absent from the beam model,
  exceeds 1 % (:mod:`rotbeam.modes.validity`).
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
from .operating import (
    OperatingRange,
    exclusion_check,
    file_speed_name,
    mode_crossings,
    rated_margins,
)
from .rotating import (
    DEFAULT_MODES,
    FAMILIES,
    BladeModes,
    BladeSolver,
    label_modes,
    unused_inputs,
)
from .tracked import ReducedModel, TrackedModes
from .validity import check_speed, mode_validity

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = [
    "HARMONICS",
    "CampbellOptions",
    "CampbellResult",
    "OperatingRange",
    "campbell",
    "file_speed_name",
]

HARMONICS = (1, 2, 3, 4, 5, 6)
"""Excitation harmonics ``h P`` drawn and checked by default."""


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
        ``(mode, speed, family)`` energy shares (:data:`~rotbeam.modes.rotating.FAMILIES`),
        summing to 1.
    mac : ndarray
        ``(mode, speed)``: MAC with the same mode at the previous speed (1 at the first).
    crossings : list of dict
        ``{"mode", "harmonic", "rpm", "frequency_hz", "in_operating_range"}`` where a
        mode meets ``h P`` (found by root-finding; ``in_operating_range`` is ``None``
        without an operating range).
    ignored : tuple of IgnoredInput
        Inputs the model does not use.
    status, message : str
        ``"ok"``, ``"tracking_lost"`` (a match below ``min_mac``) or
        ``"statically_unstable"`` (:mod:`rotbeam.status`).
    reduction_error : float
        Relative frequency difference, reduced against full, at the last check speed
        (0 for ``method="full"``).
    full_solves : int
        Full eigen-solves done to build the basis (every speed with ``"full"``).
    options : dict
        How it was solved: ``method``, ``n_modes``, ``elements``, ``evaluations``
        (eigen-solves between the samples).
    harmonics : tuple of int
        The ``h`` of the excitation lines.
    operating : OperatingRange or None
        Cut-in and rated speed.
    margins : list of dict
        At the rated speed, per mode and harmonic: ``{"mode", "harmonic", "rpm",
        "frequency_hz", "excitation_hz", "margin_percent"}``.
    exclusion : dict or None
        ``{"percent", "rpm_range", "violations": [{"mode", "harmonic", "rpm_from",
        "rpm_to", "closest_margin_percent", "crosses_line"}]}``.
    validity : list of dict
        Per mode: :meth:`~rotbeam.modes.validity.ModeValidity.to_dict`.
    title : str
        The blade's name for figures (e.g. the deck's title line).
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
    harmonics: tuple[int, ...] = HARMONICS
    operating: OperatingRange | None = None
    margins: list[dict[str, Any]] = field(default_factory=list)
    exclusion: dict[str, Any] | None = None
    validity: list[dict[str, Any]] = field(default_factory=list)
    title: str = ""

    @property
    def families(self) -> tuple[str, ...]:
        """The participation's families, in its last axis's order."""
        return tuple(FAMILIES[: self.participation.shape[-1]])

    def outside_model(self) -> list[dict[str, Any]]:
        """The modes whose estimated shear correction exceeds the model's limit.

        Returns
        -------
        list of dict
            Their :attr:`validity` records.
        """
        return [x for x in self.validity if x["within_model"] is False]

    def to_dict(self) -> dict[str, Any]:
        """The JSON payload of ``rotbeam campbell --json``.

        Returns
        -------
        dict
            Speeds, per mode its label, frequencies (Hz) and participation, the
            crossings, the operating range, margins, exclusion check, validity, status
            and ignored inputs.
        """
        return {
            "rpm": self.rpm.tolist(),
            "modes": [
                {
                    "label": label,
                    "frequencies_hz": self.frequencies_hz[i].tolist(),
                    "participation": {
                        name: self.participation[i, :, k].tolist()
                        for k, name in enumerate(self.families)
                    },
                }
                for i, label in enumerate(self.labels)
            ],
            "crossings": self.crossings,
            "harmonics": list(self.harmonics),
            "operating_range": None if self.operating is None else self.operating.to_dict(),
            "margins": self.margins,
            "exclusion": self.exclusion,
            "validity": self.validity,
            "ignored": [item.to_dict() for item in self.ignored],
            "status": self.status,
            "message": self.message,
        }

    def to_dataset(self) -> xr.Dataset:
        """The diagram as labelled arrays.

        Returns
        -------
        xarray.Dataset
            Dims ``(mode, rpm, family)``: frequencies (Hz), participation, MAC; the
            crossings, margins, operating range and exclusion check as JSON attributes.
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
                "family": list(self.families),
            },
            attrs={
                "blade": self.blade,
                "title": self.title,
                "status": self.status,
                "message": self.message,
                "reduction_error": self.reduction_error,
                "crossings": json.dumps(self.crossings),
                "harmonics": json.dumps(list(self.harmonics)),
                "operating_range": json.dumps(
                    None if self.operating is None else self.operating.to_dict()
                ),
                "margins": json.dumps(self.margins),
                "exclusion": json.dumps(self.exclusion),
                "validity": json.dumps(self.validity),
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
            operating = json.loads(attrs.get("operating_range", "null"))
            if operating is not None:
                operating = OperatingRange(**operating)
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
                harmonics=tuple(json.loads(attrs.get("harmonics", "[1, 2, 3, 4, 5, 6]"))),
                operating=operating,
                margins=json.loads(attrs.get("margins", "[]")),
                exclusion=json.loads(attrs.get("exclusion", "null")),
                validity=json.loads(attrs.get("validity", "[]")),
                title=str(attrs.get("title", "")),
            )

    def plot(self, *, title: str | None = None) -> Figure:
        """Hz against rpm: excitation lines, operating range, margins at rated, crossings.

        Parameters
        ----------
        title : str, optional
            Axes title; default ``"Campbell diagram: <title or blade>"``.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from ..plots.campbell import plot_campbell

        return plot_campbell(self, title=title)

    def save(self, out_dir: str | Path, *, stem: str = "campbell") -> list[Path]:
        """Write ``stem.json``, ``.csv``, ``_crossings.csv``, ``_margins.csv``, ``.nc``,
        ``.png``, ``.svg`` (and ``_exclusion.csv`` with an exclusion check).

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
        paths = [io.write_json(out / f"{stem}.json", self.to_dict())]
        header = ["rpm"] + [f"{label} (Hz)" for label in self.labels]
        rows = [
            [float(r)] + [float(f) for f in self.frequencies_hz[:, j]]
            for j, r in enumerate(self.rpm)
        ]
        paths.append(io.write_csv(out / f"{stem}.csv", header, rows))
        keys = ["mode", "harmonic", "rpm", "frequency_hz", "in_operating_range"]
        paths.append(
            io.write_csv(
                out / f"{stem}_crossings.csv",
                keys,
                [["" if c[k] is None else c[k] for k in keys] for c in self.crossings],
            )
        )
        keys = ["mode", "harmonic", "rpm", "frequency_hz", "excitation_hz", "margin_percent"]
        paths.append(
            io.write_csv(
                out / f"{stem}_margins.csv", keys, [[m[k] for k in keys] for m in self.margins]
            )
        )
        stale = out / f"{stem}_exclusion.csv"
        if self.exclusion is None and stale.is_file():
            stale.unlink()  # an earlier run's check, which this result does not hold
        if self.exclusion is not None:
            keys = ["mode", "harmonic", "rpm_from", "rpm_to", "closest_margin_percent"]
            keys.append("crosses_line")
            paths.append(
                io.write_csv(
                    out / f"{stem}_exclusion.csv",
                    keys,
                    [[x[k] for k in keys] for x in self.exclusion["violations"]],
                )
            )
        paths.append(io.write_netcdf(out / f"{stem}.nc", self.to_dataset()))
        paths += io.save_figure(self.plot(), out / stem)
        return paths


def _solve_samples(
    solver: BladeSolver, speeds: np.ndarray, n: int, options: CampbellOptions
) -> tuple[ReducedModel | None, np.ndarray, np.ndarray, float, int]:
    """Eigenvalues and coordinates at every sampled speed, reduced or full."""
    size = solver.matrices.size
    count = min(n + options.extra_modes, size)
    if options.method == "full" or speeds.size <= 2:
        lam = np.empty((speeds.size, count))
        vec = np.empty((speeds.size, count, size))
        for j, r in enumerate(speeds):
            lam[j], vec[j] = solver.eigen(float(r), count)
        return None, lam, vec, 0.0, int(speeds.size)
    reduced = ReducedModel(solver, min(count + 4, size))
    error = reduced.build(speeds, count, options.tolerance, options.max_basis_speeds)
    lam, coords = reduced.solve(speeds, count)
    return reduced, lam, coords, error, len(reduced.speeds)


def _first_rest_hz(solver: BladeSolver, reduced: ReducedModel | None, lam0: float, r0: float):
    """The first nonrotating frequency (Hz): from the sweep when it starts at rest."""
    if r0 == 0.0:
        w2 = lam0
    elif reduced is not None:
        w2 = float(reduced.solve(np.array([0.0]), 1)[0][0, 0])
    else:
        w2 = float(solver.eigen(0.0, 1)[0][0])
    return math.sqrt(max(w2, 0.0)) / (2.0 * math.pi)


def campbell(
    blade: Blade,
    rpm: np.ndarray | list[float],
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
    options: CampbellOptions = CampbellOptions(),
    operating: OperatingRange | None = None,
    harmonics: tuple[int, ...] = HARMONICS,
    exclusion_percent: float | None = None,
    title: str = "",
) -> CampbellResult:
    """Campbell diagram of ``blade`` over rotor speeds ``rpm``.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : array_like
        Rotor speeds (rpm), >= 0, in increasing order; with an operating range they must
        reach its rated speed.
    n_modes : int
        Modes to track (the lowest ``n_modes`` at the first speed).
    discretisation : Discretisation
        Finite-element mesh.
    options : CampbellOptions
        Solution method, tracking margin and tolerances.
    operating : OperatingRange, optional
        Cut-in and rated speed: margins at rated, crossings marked in or out of range.
    harmonics : tuple of int
        Excitation lines ``h P`` (each ``h`` in [1, 100]).
    exclusion_percent : float, optional
        Half-width of the exclusion band around each ``h P`` line (% of its frequency),
        in (0, 100); needs ``operating``.
    title : str
        The blade's name for figures; default ``blade.name``.

    Returns
    -------
    CampbellResult
        Frequencies, participation and MAC per mode and speed, crossings, margins,
        exclusion check, validity and a status.
    """
    speeds = np.array(
        [v.in_range("rpm", r, BLADE_RANGES["rotor_speed"]) for r in np.atleast_1d(rpm)]
    )
    if speeds.size == 0:
        raise InputError("rpm: give at least one rotor speed")
    if np.any(np.diff(speeds) <= 0.0):
        raise InputError("rpm: speeds must increase strictly")
    harmonics = tuple(v.integer("harmonics", h, minimum=1, maximum=100) for h in harmonics)
    if exclusion_percent is not None:
        v.real("exclusion_percent", exclusion_percent, minimum=0.0, maximum=100.0)
        if operating is None:
            raise InputError("exclusion_percent: needs an operating range (a rated speed)")
    if operating is not None and not speeds[0] <= operating.rated_rpm <= speeds[-1]:
        raise InputError(
            f"rated_rpm: {operating.rated_rpm:g} rpm lies outside the swept speeds "
            f"[{speeds[0]:g}, {speeds[-1]:g}] rpm; sweep up to it"
        )
    solver = BladeSolver(blade, discretisation)
    n = v.integer("modes", n_modes, minimum=1, maximum=solver.matrices.size)
    reduced, lam_all, coords, reduction_error, full_solves = _solve_samples(
        solver, speeds, n, options
    )
    check_speed(float(speeds[-1]), _first_rest_hz(solver, reduced, lam_all[0, 0], speeds[0]))
    modes = TrackedModes(solver, reduced, speeds, lam_all, coords, n)
    ignored = unused_inputs(blade)
    vectors = modes.vectors  # (speed, mode, dof)
    part = solver.participation(vectors.reshape(-1, vectors.shape[-1]))
    families = part.shape[-1]
    part = part.reshape(speeds.size, n, families).transpose(1, 0, 2)
    labels = label_modes(part[:, 0])
    macs = modes.mac
    status, message = "ok", ""
    worst = np.unravel_index(np.argmin(macs), macs.shape)
    if macs[worst] < options.min_mac:
        status = TRACKING_LOST
        message = (
            f"{labels[worst[0]]}: MAC {macs[worst]:.3f} between {speeds[worst[1] - 1]:g} and "
            f"{speeds[worst[1]]:g} rpm (below {options.min_mac:g}); sample speeds more finely"
        )
    lam = modes.omega2
    if np.any(lam <= 0.0):
        i, j = np.argwhere(lam <= 0.0)[0]
        status = STATICALLY_UNSTABLE
        message = f"{labels[i]} has omega^2 <= 0 at {speeds[j]:g} rpm"
    freq, dfreq = modes.frequencies()
    lines = {h: h / 60.0 for h in harmonics}
    found, converged = mode_crossings(modes, labels, freq, dfreq, lines)
    crossing_list = []
    for h in harmonics:
        for i, label in enumerate(labels):
            for r in found[h][i]:
                inside = None
                if operating is not None:
                    inside = bool(operating.low <= r <= operating.rated_rpm)
                crossing_list.append(
                    {
                        "mode": label,
                        "harmonic": h,
                        "rpm": float(r),
                        "frequency_hz": h * float(r) / 60.0,
                        "in_operating_range": inside,
                    }
                )
    crossing_list.sort(key=lambda c: (c["rpm"], c["harmonic"]))
    margins: list[dict[str, Any]] = []
    exclusion = None
    if operating is not None:
        margins = rated_margins(modes, labels, freq, operating.rated_rpm, harmonics)
        if exclusion_percent is not None:
            exclusion, ok = exclusion_check(
                modes, labels, freq, dfreq, operating, harmonics, exclusion_percent, found
            )
            converged &= ok
    if not converged and status == "ok":
        message = "a crossing search stopped at its iteration cap (estimate kept)"
    first = BladeModes(
        float(speeds[0]),
        lam[:, 0],
        vectors[0],
        part[:, 0],
        labels,
        solver.matrices,
        ignored,
    )
    return CampbellResult(
        blade=blade.name,
        rpm=speeds,
        labels=labels,
        frequencies_hz=freq,
        participation=part,
        mac=macs,
        crossings=crossing_list,
        ignored=ignored,
        status=status,
        message=message,
        reduction_error=reduction_error,
        full_solves=full_solves,
        options={
            "method": options.method,
            "n_modes": n,
            "elements": int(solver.matrices.nodes.size - 1),
            "evaluations": modes.evaluations,
        },
        harmonics=harmonics,
        operating=operating,
        margins=margins,
        exclusion=exclusion,
        validity=[x.to_dict() for x in mode_validity(first)],
        title=title or blade.name,
    )
