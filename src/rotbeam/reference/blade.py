r"""Geometrically exact reference for a real blade: free vibration at a held rotor speed.

One entry point, :func:`blade_reference_frequency`. The blade is the spatial exact rod
of :mod:`rotbeam.reference.rod` -- twist of the principal axes along the span, pitch,
precone, flap-edge coupling through the twisted stiffness, Coriolis and centrifugal
forces, a stiff but finite torsion and axial stiffness -- held at a rotor speed, put in
its steady state, released from rest in the rotating frame in its linear mode with the
requested tip deflection (m), and timed (:mod:`rotbeam.reference.rod.release`).

**Converged by construction, and measured.** Nodes sit on every station, so the
element integrates the sections exactly; Hermite cubics converge as ``h^4``. Every
point runs

1. the main mesh at ``steps_per_period`` steps per linear period;
2. the same mesh at half that (``richardson``): the two are extrapolated in the
   time step, ``f = f_2 + (f_2 - f_1)/3``, and the size of that correction is the time
   step's share of the uncertainty;
3. a mesh with every element halved at the coarse step (``refine_elements``): its
   difference from the main mesh at the same step is the mesh's share.

The linear limit is the rod's own eigenvalue (with its Coriolis forces) on the main
mesh; the amplitude shift is ``f / f_linear - 1`` of the same mesh, so their errors are
separated: ``uncertainty_rel`` bounds the frequency (time step, mesh, axial stiffness
-- the change of the linear limit from ``EA`` to ``10 EA`` --, and the difference
between the record's two halves), ``shift_uncertainty_rel`` the shift (time step, mesh
and record halves; the linear errors cancel in the ratio). A failure is a status.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from .. import _validate as v
from .. import status as STATUS
from ..blade.description import Blade
from ..errors import InputError
from ..limits import REFERENCE_TIP_FRACTION
from ..modes.fem import Discretisation
from ..modes.rotating import BladeModes, blade_modes, ordinal
from .blade_options import (
    DEFAULT_TIP_FRACTION,
    BladeReferenceOptions,
    default_axial_stiffness,
    rod_mesh,
)

__all__ = [
    "BladeReferenceOptions",
    "BladeReferenceResult",
    "blade_reference_frequency",
    "resolve_blade_mode",
    "default_axial_stiffness",
    "rod_mesh",
    "DEFAULT_TIP_FRACTION",
]

log = logging.getLogger(__name__)

DIRECTIONS = ("flap", "edge")


@dataclass(frozen=True)
class BladeReferenceResult:
    """Frequency of the exact blade's free vibration in one mode at a held rotor speed.

    Attributes
    ----------
    blade : str
    label : str
        "1st flap", "2nd edge", ... (the labels of ``rotbeam campbell``).
    direction : {"flap", "edge"}
    mode : int
        Mode number within its direction.
    rpm : float
        Held rotor speed (rpm).
    tip_deflection_m : float
        Requested initial tip deflection (m).
    tip_deflection_percent : float
        The same in % of L.
    frequency_hz : float
        The frequency (Hz), extrapolated in the time step; NaN on failure.
    frequency_hz_coarse : float
        The single run at ``steps_per_period`` (dispersion removed), Hz.
    linear_frequency_hz : float
        The rod's linear limit on the main mesh, Coriolis forces included (Hz).
    campbell_frequency_hz : float
        The blade's linear frequency of the same label (finite-element modes; Hz).
    shift_rel : float
        ``frequency_hz / linear_frequency_hz - 1`` (-): the amplitude effect.
    uncertainty_rel, shift_uncertainty_rel : float or None
        Bounds of the relative error of the frequency and of the shift (module
        docstring); ``None`` when a check was switched off.
    uncertainty : dict
        Their parts (relative): ``time_step``, ``mesh``, ``mesh_linear``,
        ``axial_stiffness``, ``record``.
    measured_tip_m : float
        ``max |tip - mean|`` of the record along the mode's tip direction (m).
    cross_ratio : float
        RMS tip motion across the mode's tip direction over the RMS along it (-).
    elements : int
        Elements of the main mesh.
    steps : int
        Steps of the main run.
    time_step : float
        Its step (s).
    axial_stiffness : float
        ``EA`` (N).
    root_strain : float
        Steady axial strain at the root (-).
    mixing, spread : float
        The fit's RMS of other lines over the record's and the half-period spread (-).
    mac : float
        Modal assurance criterion of the released mode against the labelled one (-).
    cpu_time, wall_time : float
        Process and elapsed seconds for the whole point.
    status, message : str
        A name of :mod:`rotbeam.status` (``ok``, ``mixed``, ``failed``,
        ``not_converged``, ``fit_failed``, ``too_few_crossings``,
        ``statically_unstable``, ``mode_not_found``) and what happened.
    options : dict
        The :class:`BladeReferenceOptions` used.
    frequency_hz_meshes : tuple of float
        The frequency at the coarse step on the main and the refined mesh (Hz).
    """

    blade: str
    label: str
    direction: str
    mode: int
    rpm: float
    tip_deflection_m: float
    tip_deflection_percent: float
    frequency_hz: float
    frequency_hz_coarse: float
    linear_frequency_hz: float
    campbell_frequency_hz: float
    shift_rel: float
    uncertainty_rel: float | None
    shift_uncertainty_rel: float | None
    uncertainty: dict[str, float | None]
    measured_tip_m: float
    cross_ratio: float
    elements: int
    steps: int
    time_step: float
    axial_stiffness: float
    root_strain: float
    mixing: float
    spread: float
    mac: float
    cpu_time: float
    wall_time: float
    status: str
    message: str
    options: dict[str, Any] = field(default_factory=dict, repr=False)
    frequency_hz_meshes: tuple[float, ...] = ()

    @property
    def success(self) -> bool:
        """A usable value: ``"ok"`` or ``"mixed"`` (flagged)."""
        return self.status in (STATUS.OK, STATUS.MIXED)

    def to_dict(self) -> dict[str, Any]:
        """All fields, JSON-ready apart from NaN (left for the caller's cleaner).

        Returns
        -------
        dict
            Field name -> value; the options' mesh as text.
        """
        out = asdict(self)
        out["options"] = options_dict(self.options)
        out["frequency_hz_meshes"] = list(self.frequency_hz_meshes)
        return out

    def exact_point(self) -> dict[str, Any]:
        """The record the models' adjudication reads (``ExactBeamPoint`` fields).

        Returns
        -------
        dict
            Only an ``"ok"`` point carries a frequency; a mixed record keeps its status
            and mixing measure (its fitted value stays in :meth:`to_dict`).
        """
        ok = self.status == STATUS.OK and math.isfinite(self.frequency_hz)

        def finite(x: float | None) -> float | None:
            return float(x) if x is not None and math.isfinite(x) else None

        return {
            "direction": self.direction,
            "mode": self.mode,
            "rpm": self.rpm,
            "tip_deflection_m": self.tip_deflection_m,
            "frequency_hz": self.frequency_hz if ok else None,
            "status": self.status,
            "mixing": finite(self.mixing),
            "linear_frequency_hz": finite(self.linear_frequency_hz),
            "shift_rel": finite(self.shift_rel) if ok else None,
            "uncertainty_rel": finite(self.uncertainty_rel) if ok else None,
            "shift_uncertainty_rel": finite(self.shift_uncertainty_rel) if ok else None,
        }


def options_dict(options: dict[str, Any]) -> dict[str, Any]:
    """Options as JSON-ready data (the modes' mesh as text).

    Parameters
    ----------
    options : dict
        ``asdict`` of a :class:`BladeReferenceOptions`.

    Returns
    -------
    dict
        The same with the mesh as text.
    """
    return {k: (str(x) if k == "modes_mesh" else x) for k, x in options.items()}


def resolve_blade_mode(
    blade: Blade,
    mode: str | int,
    rpm: float,
    *,
    n_modes: int = 10,
    discretisation: Discretisation = Discretisation(),
) -> tuple[str, int, BladeModes]:
    """``(direction, number, modes)`` of a label ("1st flap") or a number (1 = lowest).

    Parameters
    ----------
    blade : Blade
        The blade.
    mode : str or int
        A label of ``rotbeam campbell`` or a mode number at ``rpm``.
    rpm : float
        Rotor speed (rpm).
    n_modes : int
        Modes searched.
    discretisation : Discretisation
        Mesh of the linear modes.

    Returns
    -------
    tuple
        Bending direction, number within it, and the blade's linear modes.
    """
    modes = blade_modes(blade, rpm, n_modes=n_modes, discretisation=discretisation)
    if isinstance(mode, (int, np.integer)) or (isinstance(mode, str) and mode.strip().isdigit()):
        k = int(mode)
        if not 1 <= k <= modes.n_modes:
            raise InputError(f"mode: must be 1..{modes.n_modes} or a label, got {k}")
        label = modes.labels[k - 1]
    else:
        label = " ".join(str(mode).split()).lower()
        if label not in modes.labels:
            raise InputError(
                f"mode: {mode!r} is not among the blade's modes at {rpm:g} rpm "
                f"({', '.join(modes.labels)})"
            )
    number, direction = label.split(" ")
    return direction, int("".join(ch for ch in number if ch.isdigit())), modes


def _validate_tip(blade: Blade, tip_deflection: float) -> float:
    high = REFERENCE_TIP_FRACTION * blade.length
    tip = v.real("tip_deflection", tip_deflection)
    if not 0.0 < tip <= high:
        raise InputError(
            f"tip_deflection: must be in (0, {high:.4g}] m ({100 * REFERENCE_TIP_FRACTION:g} % "
            f"of the blade length), got {tip:g} m"
        )
    return tip


def blade_reference_frequency(
    blade: Blade,
    mode: str | int = "1st flap",
    rpm: float | None = None,
    tip_deflection: float | None = None,
    *,
    options: BladeReferenceOptions = BladeReferenceOptions(),
) -> BladeReferenceResult:
    """Free-vibration frequency of the geometrically exact blade (module docstring).

    Parameters
    ----------
    blade : Blade
        The description.
    mode : str or int
        A label of ``rotbeam campbell`` ("1st flap", "2nd edge") or a number
        (1 = the lowest mode at ``rpm``).
    rpm : float or None
        Held rotor speed (rpm), >= 0; ``None``: the blade file's speed (0 if none).
    tip_deflection : float or None
        Initial tip deflection (m), in (0, 0.3 L]; ``None``: :data:`DEFAULT_TIP_FRACTION`
        of L.
    options : BladeReferenceOptions
        Mesh, time step, checks and axial stiffness of the exact rod.

    Returns
    -------
    BladeReferenceResult
        With a status (never an exception for a numerical failure).
    """
    from .blade_point import run_point  # the rod and Numba load on first use

    start, cpu0 = time.perf_counter(), time.process_time()
    if rpm is None:
        rpm = blade.rotor_speed or 0.0
    rpm = v.real("rpm", rpm, minimum=0.0, strict=False)
    tip = _validate_tip(
        blade, DEFAULT_TIP_FRACTION * blade.length if tip_deflection is None else tip_deflection
    )
    direction, number, fe = resolve_blade_mode(
        blade, mode, rpm, n_modes=12, discretisation=options.modes_mesh
    )
    label = f"{ordinal(number)} {direction}"
    index = fe.labels.index(label)
    out = run_point(blade, fe, index, rpm, tip, options)
    result = BladeReferenceResult(
        blade=blade.name,
        label=label,
        direction=direction,
        mode=number,
        rpm=float(rpm),
        tip_deflection_m=tip,
        tip_deflection_percent=100.0 * tip / blade.length,
        campbell_frequency_hz=float(fe.frequencies_hz[index]),
        cpu_time=time.process_time() - cpu0,
        wall_time=time.perf_counter() - start,
        options=asdict(options),
        **out,
    )
    log.info(
        "blade reference %s %g rpm %.4g m: %.7g Hz (shift %.3g ppm +- %.2g), %s (%.1f s CPU)",
        label,
        rpm,
        tip,
        result.frequency_hz,
        1e6 * result.shift_rel,
        1e6 * (result.shift_uncertainty_rel or math.nan),
        result.status,
        result.cpu_time,
    )
    return result


def with_options(options: BladeReferenceOptions, **changes: Any) -> BladeReferenceOptions:
    """A copy of ``options`` with fields changed (validated again).

    Parameters
    ----------
    options : BladeReferenceOptions
        The base options.
    **changes
        Field name -> value.

    Returns
    -------
    BladeReferenceOptions
        The new options.
    """
    return replace(options, **changes)
