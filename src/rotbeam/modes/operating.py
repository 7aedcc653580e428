"""The operating range of a rotor and what a design review checks against it.

A Campbell diagram (:mod:`rotbeam.modes.campbell`) is read for the operating range, cut-in
to rated speed: :class:`OperatingRange` says where each end came from (given, or the blade
file's rotor speed); :func:`rated_margins` gives every mode's margin to every excitation
line at rated, ``(f_mode - f_line) / f_line``; :func:`exclusion_check` every stretch of the
range where a mode lies within ``+-x %`` of a line, its ends root-found on the band's
edges (lines of slope ``(1 +- x) h / 60``); :func:`mode_crossings` the speeds where a
tracked mode meets a line through the origin (:mod:`rotbeam.modes.crossings`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from ..limits import BLADE_RANGES
from .crossings import line_crossings
from .tracked import TrackedModes

__all__ = [
    "OperatingRange",
    "exclusion_check",
    "file_speed_name",
    "frequency_at",
    "mode_crossings",
    "rated_margins",
]


def file_speed_name(blade: Blade) -> str:
    """Which entry of the blade's file gave its rotor speed, in words.

    Parameters
    ----------
    blade : Blade
        A blade read from a file (or built in code).

    Returns
    -------
    str
        E.g. ``"the BModes deck's rot_rpm"``.
    """
    suffix = Path(blade.source).suffix.lower()
    if suffix == ".bmi":
        return "the BModes deck's rot_rpm"
    if suffix == ".toml":
        return "the blade file's rotor_speed"
    if blade.source:
        return "the ElastoDyn main file's RotSpeed"
    return "the blade's rotor_speed"


@dataclass(frozen=True, kw_only=True)
class OperatingRange:
    """The rotor's operating range (rpm) and where each end came from.

    Parameters
    ----------
    rated_rpm : float
        Rated rotor speed (rpm), > 0: the margins are taken there.
    cut_in_rpm : float or None
        Cut-in rotor speed (rpm), in [0, rated]; ``None``: not known (the range
        starts at 0).
    rated_source, cut_in_source : str
        Where each came from, in words ("given", "the BModes deck's rot_rpm", ...).
    """

    rated_rpm: float
    cut_in_rpm: float | None = None
    rated_source: str = "given"
    cut_in_source: str = "given"

    def __post_init__(self) -> None:
        rated = v.in_range("rated_rpm", self.rated_rpm, BLADE_RANGES["rotor_speed"])
        if rated <= 0.0:
            raise InputError(f"rated_rpm: must be > 0 rpm, got {rated:g}")
        object.__setattr__(self, "rated_rpm", rated)
        if self.cut_in_rpm is not None:
            cut = v.real("cut_in_rpm", self.cut_in_rpm, minimum=0.0, strict=False, maximum=rated)
            object.__setattr__(self, "cut_in_rpm", cut)

    @property
    def low(self) -> float:
        """The range's lower end (rpm): the cut-in speed, 0 when it is not known."""
        return 0.0 if self.cut_in_rpm is None else self.cut_in_rpm

    @classmethod
    def of_blade(
        cls, blade: Blade, *, rated_rpm: float | None = None, cut_in_rpm: float | None = None
    ) -> OperatingRange | None:
        """The range from given speeds, else from the blade file's rotor speed.

        Parameters
        ----------
        blade : Blade
            The blade (its ``rotor_speed`` is the file's).
        rated_rpm, cut_in_rpm : float, optional
            Given speeds (rpm); ``rated_rpm`` defaults to the file's rotor speed.

        Returns
        -------
        OperatingRange or None
            ``None`` when no rated speed is given and the file names none.
        """
        if rated_rpm is not None:
            source = "given"
        elif blade.rotor_speed:
            rated_rpm, source = blade.rotor_speed, file_speed_name(blade)
        else:
            return None
        return cls(
            rated_rpm=rated_rpm,
            cut_in_rpm=cut_in_rpm,
            rated_source=source,
            cut_in_source="given" if cut_in_rpm is not None else "not known",
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record.

        Returns
        -------
        dict
            ``cut_in_rpm``, ``rated_rpm`` and their sources.
        """
        return {
            "cut_in_rpm": self.cut_in_rpm,
            "rated_rpm": self.rated_rpm,
            "cut_in_source": self.cut_in_source,
            "rated_source": self.rated_source,
        }


def mode_crossings(
    modes: TrackedModes,
    labels: tuple[str, ...],
    f: np.ndarray,
    df: np.ndarray,
    slopes: dict[Any, float],
) -> tuple[dict[Any, list[list[float]]], bool]:
    """Per line and per tracked mode: the speeds where the mode meets the line.

    Parameters
    ----------
    modes : TrackedModes
        The sweep's tracked modes (one eigen-solve per evaluation).
    labels : tuple of str
        Their labels.
    f, df : ndarray
        ``(mode, speed)`` frequencies (Hz) and slopes (Hz/rpm) at the samples.
    slopes : dict
        Key -> slope of the line ``f = slope * rpm`` (Hz/rpm): ``h / 60`` for ``h P``.

    Returns
    -------
    crossings : dict
        Key -> per mode, the crossing speeds (rpm), increasing.
    converged : bool
        ``False`` when a search stopped at its iteration cap.
    """
    rpm = modes.rpm
    out: dict[Any, list[list[float]]] = {}
    converged = True
    for key, s in slopes.items():
        out[key] = []
        for i in range(len(labels)):

            def g(x: float, i: int = i, s: float = s) -> tuple[float, float]:
                fx, dfx, _ = modes.at(i, x)
                return fx - s * x, dfx - s

            found = line_crossings(g, rpm, f[i] - s * rpm, df[i] - s)
            converged &= all(c.converged for c in found)
            out[key].append([c.rpm for c in found])
    return out, converged


def frequency_at(modes: TrackedModes, f: np.ndarray, i: int, rpm: float) -> float:
    """Frequency of tracked mode ``i`` at ``rpm`` (a sample's value when it is one).

    Parameters
    ----------
    modes : TrackedModes
        The tracked modes.
    f : ndarray
        ``(mode, speed)`` frequencies at the samples (Hz).
    i : int
        Index of the mode.
    rpm : float
        Rotor speed (rpm) in the sampled range.

    Returns
    -------
    float
        The frequency (Hz).
    """
    hit = np.flatnonzero(modes.rpm == rpm)
    return float(f[i, hit[0]]) if hit.size else modes.at(i, rpm)[0]


def rated_margins(
    modes: TrackedModes,
    labels: tuple[str, ...],
    f: np.ndarray,
    rated: float,
    harmonics: tuple[int, ...],
) -> list[dict[str, Any]]:
    """Every mode's margin to every excitation line at the rated speed.

    Parameters
    ----------
    modes : TrackedModes
        The tracked modes.
    labels : tuple of str
        Their labels.
    f : ndarray
        ``(mode, speed)`` frequencies at the samples (Hz).
    rated : float
        Rated speed (rpm) in the sampled range.
    harmonics : tuple of int
        The ``h`` of the lines ``h P``.

    Returns
    -------
    list of dict
        ``mode``, ``harmonic``, ``rpm``, ``frequency_hz``, ``excitation_hz`` and
        ``margin_percent = (f_mode - f_line) / f_line * 100`` (+: above the line).
    """
    out = []
    for i, label in enumerate(labels):
        fi = frequency_at(modes, f, i, rated)
        for h in harmonics:
            exc = h * rated / 60.0
            out.append(
                {
                    "mode": label,
                    "harmonic": h,
                    "rpm": rated,
                    "frequency_hz": fi,
                    "excitation_hz": exc,
                    "margin_percent": 100.0 * (fi - exc) / exc,
                }
            )
    return out


def exclusion_check(
    modes: TrackedModes,
    labels: tuple[str, ...],
    f: np.ndarray,
    df: np.ndarray,
    operating: OperatingRange,
    harmonics: tuple[int, ...],
    percent: float,
    crossing_speeds: dict[Any, list[list[float]]],
) -> tuple[dict[str, Any], bool]:
    """Stretches of the operating range where a mode lies within ``percent`` of ``h P``.

    Parameters
    ----------
    modes : TrackedModes
        The tracked modes.
    labels : tuple of str
        Their labels.
    f, df : ndarray
        ``(mode, speed)`` frequencies (Hz) and slopes (Hz/rpm) at the samples.
    operating : OperatingRange
        Cut-in and rated speed.
    harmonics : tuple of int
        The ``h`` of the lines.
    percent : float
        Half-width of the band (% of the line's frequency).
    crossing_speeds : dict
        ``h`` -> per mode, the speeds where it meets ``h P`` (:func:`mode_crossings`).

    Returns
    -------
    check : dict
        ``percent``, ``rpm_range`` (the operating range, from the first sampled speed
        when it starts below it) and ``violations``: per stretch ``mode``,
        ``harmonic``, ``rpm_from``, ``rpm_to``, ``closest_margin_percent`` (0 where it
        crosses the line, else the smaller at its ends) and ``crosses_line``.
    converged : bool
        ``False`` when a search for a band edge stopped at its iteration cap.
    """
    x = percent / 100.0
    lo, hi = max(operating.low, float(modes.rpm[0])), operating.rated_rpm
    edges = {(h, k): (1.0 + k * x) * h / 60.0 for h in harmonics for k in (-1, 1)}
    bounds, converged = mode_crossings(modes, labels, f, df, edges)
    violations = []
    for i, label in enumerate(labels):
        for h in harmonics:
            points = [r for k in (-1, 1) for r in bounds[(h, k)][i] if lo < r < hi]
            cuts = sorted({lo, hi, *points})
            inside: list[list[float]] = []  # contiguous stretches inside the band
            for a, b in zip(cuts, cuts[1:]):
                mid = 0.5 * (a + b)
                if abs(frequency_at(modes, f, i, mid) / (h * mid / 60.0) - 1.0) > x:
                    continue
                if inside and inside[-1][1] == a:
                    inside[-1][1] = b
                else:
                    inside.append([a, b])
            for a, b in inside:
                crosses = any(a <= r <= b for r in crossing_speeds[h][i])
                ends = [
                    abs(frequency_at(modes, f, i, r) / (h * r / 60.0) - 1.0)
                    for r in (a, b)
                    if r > 0
                ]
                violations.append(
                    {
                        "mode": label,
                        "harmonic": h,
                        "rpm_from": float(a),
                        "rpm_to": float(b),
                        "closest_margin_percent": 0.0 if crosses else 100.0 * min(ends),
                        "crosses_line": crosses,
                    }
                )
    return {"percent": percent, "rpm_range": [lo, hi], "violations": violations}, converged
