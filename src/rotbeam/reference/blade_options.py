"""Options of the blade reference (one source of defaults), its mesh and axial stiffness."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..modes.fem import Discretisation, mesh
from ..modes.rotating import RPM

__all__ = [
    "RESOLVE_BINS",
    "record_periods",
    "BladeReferenceOptions",
    "DEFAULT_TIP_FRACTION",
    "MIN_MAC",
    "default_axial_stiffness",
    "rod_mesh",
]

DEFAULT_TIP_FRACTION = 0.05
"""Initial tip deflection of a run when none is given, as a fraction of L."""
MIN_MAC = 0.9
"""Smallest modal assurance criterion between the rod's mode and the blade's labelled
linear mode for the two to be called the same mode."""


@dataclass(frozen=True, kw_only=True)
class BladeReferenceOptions:
    """Mesh, time step and checks of the blade reference (one source of defaults).

    Parameters
    ----------
    elements : int
        Fewest elements: no element is longer than ``L / elements``; every station is a
        node (so a deck's stations may give more).
    steps_per_period : int
        Time steps per linear period of the main run.
    periods : float
        Shortest record, in linear periods; lengthened to resolve the nearest other line
        (:func:`record_periods`), at most ``max_periods``.
    max_periods : float
        Longest record, in linear periods.
    richardson : bool
        Also run at half the steps: extrapolate in the step and measure its error.
    refine_elements : bool
        Also run on the mesh with every element halved: measure the mesh error.
    axial_stiffness : float or None
        ``EA`` (N). ``None``: :func:`default_axial_stiffness` (nearly inextensible);
        the decks' stand-ins such as 1e16 N are not integrable.
    axial_ratio : float
        Lower bound of ``EA L^2 / EI_mean`` of the default axial stiffness (-).
    root_strain : float
        Upper bound of the default's centrifugal root strain (-).
    spectral_radius : float
        Generalized-alpha ``rho_infinity`` (damps the stiff axial and torsional modes).
    newton_tolerance : float
        Newton tolerance on the coordinates, relative to the tip deflection (-).
    coriolis : bool
        Keep the Coriolis forces (False: as the linear modes and BModes, for checks).
    coning_load : bool
        Keep the steady centrifugal load normal to a preconed blade (False: the
        straight blade stays in equilibrium, as the linear modes assume; for checks).
    modes_mesh : Discretisation
        Mesh of the blade's linear modes (labels and the Campbell frequency).
    """

    elements: int = 20
    steps_per_period: int = 400
    periods: float = 8.0
    max_periods: float = 24.0
    richardson: bool = True
    refine_elements: bool = True
    axial_stiffness: float | None = None
    axial_ratio: float = 1e6
    root_strain: float = 1e-6
    spectral_radius: float = 0.9
    newton_tolerance: float = 1e-10
    coriolis: bool = True
    coning_load: bool = True
    modes_mesh: Discretisation = Discretisation(refine=4)

    def __post_init__(self) -> None:
        v.integer("elements", self.elements, minimum=2, maximum=2000)
        # 1e5 steps per period is 250x the default: beyond it, hours per point
        v.integer("steps_per_period", self.steps_per_period, minimum=16, maximum=100_000)
        v.real("periods", self.periods, minimum=2.0, strict=False, maximum=1000.0)
        v.real("max_periods", self.max_periods, minimum=2.0, strict=False, maximum=1000.0)
        if self.axial_stiffness is not None:
            v.real("axial_stiffness", self.axial_stiffness, minimum=0.0)
        v.real("axial_ratio", self.axial_ratio, minimum=0.0)
        v.real("root_strain", self.root_strain, minimum=0.0)
        v.real("spectral_radius", self.spectral_radius, minimum=0.0, maximum=1.0, strict=False)
        v.real("newton_tolerance", self.newton_tolerance, minimum=0.0, maximum=1e-3)


def rod_mesh(blade: Blade, elements: int, refine: int = 1) -> np.ndarray:
    """Nodes ``r/L`` of the rod: every station, no element longer than ``L/elements``,
    each element then split into ``refine`` equal parts.

    Parameters
    ----------
    blade : Blade
        The blade (its stations).
    elements : int
        Fewest elements (module docstring of :class:`BladeReferenceOptions`).
    refine : int
        Equal parts per element (2 halves every element).

    Returns
    -------
    ndarray
        Node positions (-), 0 to 1.
    """
    base = mesh(blade, Discretisation(max_element=1.0 / elements))
    if refine == 1:
        return base
    parts = [np.linspace(a, b, refine, endpoint=False) for a, b in zip(base[:-1], base[1:])]
    return np.concatenate(parts + [np.array([1.0])])


def default_axial_stiffness(blade: Blade, rpm: float, options: BladeReferenceOptions) -> float:
    """``EA`` (N): the option, or ``max(axial_ratio EI_mean / L^2, T_root / root_strain)``.

    Parameters
    ----------
    blade : Blade
        The blade.
    rpm : float
        Rotor speed (rpm).
    options : BladeReferenceOptions
        ``axial_stiffness``, ``axial_ratio``, ``root_strain``.

    Returns
    -------
    float
        ``EA`` (N). ``EI_mean`` is the span mean of ``(EI_flap + EI_edge)/2`` and
        ``T_root`` the centrifugal root tension: inextensible for bending to well below
        the reference's resolution (docs), soft enough for double precision.
    """
    if options.axial_stiffness is not None:
        return float(options.axial_stiffness)
    ei = 0.5 * (blade.flap_stiffness + blade.edge_stiffness)
    ei_mean = float(np.trapezoid(ei, blade.span))
    m = blade.mass_per_length
    r = blade.hub_radius + blade.span * blade.length
    cos2 = math.cos(math.radians(blade.precone)) ** 2
    t_root = (
        (rpm * RPM) ** 2
        * cos2
        * (float(np.trapezoid(m * r, blade.span)) * blade.length + blade.tip_mass * r[-1])
    )
    return max(options.axial_ratio * ei_mean / blade.length**2, t_root / options.root_strain)


RESOLVE_BINS = 5.0
"""Spectral bins (of the record) between the mode's line and the nearest other one: the
Blackman-Harris main lobe is 4 bins wide each side, so the fit then separates them."""


def record_periods(options: BladeReferenceOptions, ratios: np.ndarray) -> float:
    """Record length (linear periods) that resolves the nearest other line.

    Parameters
    ----------
    options : BladeReferenceOptions
        ``periods`` (the shortest) and ``max_periods``.
    ratios : ndarray
        Frequencies of the other lines the record may carry over the mode's (-): the
        blade's other linear modes and their doubles (a quadratic coupling's lines).

    Returns
    -------
    float
        ``max(periods, min(max_periods, RESOLVE_BINS / min |ratio - 1|))``: one bin of an
        ``n``-period record is ``1/n`` of the mode's frequency.
    """
    gap = float(np.min(np.abs(np.asarray(ratios, dtype=float) - 1.0))) if len(ratios) else 1.0
    wanted = RESOLVE_BINS / max(gap, 1e-12)
    return max(options.periods, min(options.max_periods, wanted))
