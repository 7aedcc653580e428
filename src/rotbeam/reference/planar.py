r"""The independent check of the exact rod on untwisted blades: Exudyn's planar ANCF cable.

On a blade with no twist, pitch or precone the edgewise (in-plane) vibration stays in
the plane of rotation, so Exudyn's ``ObjectANCFCable2D`` -- a geometrically exact
planar Euler-Bernoulli element written independently of rotbeam
(:mod:`rotbeam.reference.blade_model`) -- computes the same motion as the spatial rod.
It has one mass and one stiffness per element: element ``j`` carries the mean mass per
length (exact mass) and the harmonic mean of the edgewise stiffness, ``h / int ds/EI``
(the series compliance), which converges as ``h^2``. :func:`planar_reference_frequency`
therefore runs two meshes -- nodes on every station, then every element halved -- and
extrapolates, ``f = f_2 + (f_2 - f_1)/3``, each at two time steps extrapolated the same
way (Exudyn's generalized-alpha is second order).

Both references are released from the same state: the rod's release deflection ``v(s)``
and rates (:func:`rotbeam.reference.rod.release.release_state`) on the same nodes, the
deflection placed on the cable's own steady stretch (``epsilon = T/EA``, ``T`` the
centrifugal tension) without further stretching,
``x(s) = R_H + int_0^s sqrt((1 + epsilon)^2 - v'^2)``, the rates added to the rigid
rotation's velocity ``Omega e_z x r``; so what is compared is the two formulations.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from .. import status as STATUS
from ..blade.description import Blade
from ..errors import InputError
from ..modes.rotating import RPM
from .blade import resolve_blade_mode
from .blade_options import BladeReferenceOptions, default_axial_stiffness
from .blade_point import linear_rod
from .rod.kernels import NDOF
from .rod.release import release_state
from .signal import measure_frequency

__all__ = ["PlanarOptions", "PlanarResult", "planar_reference_frequency", "element_sections"]

log = logging.getLogger(__name__)


@dataclass(frozen=True, kw_only=True)
class PlanarOptions:
    """Meshes and steps of the planar check (one source of defaults).

    Parameters
    ----------
    elements : int
        Fewest elements of the first mesh (as :class:`BladeReferenceOptions`).
    steps_per_period : int
        Steps per linear period of the finer step.
    periods : float
        Record length in linear periods.
    spectral_radius : float
        Exudyn's generalized-alpha ``rho_infinity``.
    axial_stiffness : float or None
        ``EA`` (N) of both the cable and the rod it is compared with; default nearly
        inextensible but soft enough for the cable's pointwise axial strain, whose
        constraint stiffens a bent cable in proportion to ``EA`` (membrane locking):
        ``max(1e4 EI_mean / L^2, T_root / 1e-5)``.
    """

    elements: int = 20
    steps_per_period: int = 400
    periods: float = 8.0
    spectral_radius: float = 0.9
    axial_stiffness: float | None = None

    def __post_init__(self) -> None:
        v.integer("elements", self.elements, minimum=2, maximum=2000)
        v.integer("steps_per_period", self.steps_per_period, minimum=16, maximum=100_000)
        v.real("periods", self.periods, minimum=2.0, strict=False)
        v.real("spectral_radius", self.spectral_radius, minimum=0.0, maximum=1.0, strict=False)


@dataclass(frozen=True)
class PlanarResult:
    """Edgewise frequency of the planar Exudyn blade (module docstring).

    Attributes
    ----------
    frequency_hz : float
        Extrapolated in mesh and step (Hz); NaN on failure.
    frequency_hz_table : tuple of tuple of float
        ``[mesh][step]``: first mesh and halved mesh, coarse and fine step (Hz).
    rod_linear_hz : float
        The rod's linear limit on the first mesh at the same ``EA`` (Hz).
    axial_stiffness : float
        ``EA`` (N).
    elements : tuple of int
        Elements of the two meshes.
    cpu_time : float
        Process seconds.
    status, message : str
        A name of :mod:`rotbeam.status` and what happened.
    """

    frequency_hz: float
    frequency_hz_table: tuple[tuple[float, ...], ...]
    rod_linear_hz: float
    axial_stiffness: float
    elements: tuple[int, ...]
    cpu_time: float
    status: str
    message: str


def element_sections(
    blade: Blade, nodes: np.ndarray, direction: str = "edge"
) -> tuple[np.ndarray, np.ndarray]:
    """Per-element mass per length (kg/m, mean) and stiffness (N m^2, harmonic mean).

    Parameters
    ----------
    blade : Blade
        The blade (properties linear between stations).
    nodes : ndarray
        Element ends ``r/L`` (-).
    direction : {"flap", "edge"}
        Which bending stiffness.

    Returns
    -------
    tuple of ndarray
        Mass and stiffness per element, integrated exactly per station interval
        (8-point Gauss on each piece of an element between stations).
    """
    stiff = blade.flap_stiffness if direction == "flap" else blade.edge_stiffness
    xg, wg = np.polynomial.legendre.leggauss(8)
    n = nodes.size - 1
    mass, ei = np.empty(n), np.empty(n)
    for j in range(n):
        a, b = nodes[j], nodes[j + 1]
        cuts = np.concatenate([[a], blade.span[(blade.span > a) & (blade.span < b)], [b]])
        m_int = c_int = 0.0
        for lo, hi in zip(cuts[:-1], cuts[1:]):
            z = 0.5 * (lo + hi) + 0.5 * (hi - lo) * xg
            w = 0.5 * (hi - lo) * wg
            m_int += float(np.interp(z, blade.span, blade.mass_per_length) @ w)
            c_int += float((1.0 / np.interp(z, blade.span, stiff)) @ w)
        mass[j] = m_int / (b - a)
        ei[j] = (b - a) / c_int
    return mass, ei


def _cable_state(
    blade: Blade, nodes: np.ndarray, v: np.ndarray, vp: np.ndarray, speed: float, ea: float
) -> np.ndarray:
    """Nodal ``(x, y, x', y')`` of the deflection ``v`` (node values and slopes, cubic
    Hermite between nodes) on the cable's steady stretch (module docstring)."""
    from scipy.integrate import cumulative_trapezoid

    length, per = blade.length, 64
    s = (
        np.concatenate(
            [np.linspace(a, b, per, endpoint=False) for a, b in zip(nodes[:-1], nodes[1:])]
            + [np.array([1.0])]
        )
        * length
    )
    m = np.interp(s / length, blade.span, blade.mass_per_length)
    f = m * (blade.hub_radius + s)
    from_root = cumulative_trapezoid(f, s, initial=0.0)
    tension = speed**2 * (from_root[-1] - from_root + blade.tip_mass * (blade.hub_radius + length))
    eps = tension / ea
    el = np.clip(np.searchsorted(nodes * length, s, side="right") - 1, 0, nodes.size - 2)
    le = np.diff(nodes)[el] * length
    xi = (s - nodes[el] * length) / le
    d1 = np.stack(
        [
            (-6 * xi + 6 * xi**2) / le,
            1 - 4 * xi + 3 * xi**2,
            (6 * xi - 6 * xi**2) / le,
            3 * xi**2 - 2 * xi,
        ],
        axis=-1,
    )
    slope = d1[:, 0] * v[el] + d1[:, 1] * vp[el] + d1[:, 2] * v[el + 1] + d1[:, 3] * vp[el + 1]
    dx = np.sqrt((1.0 + eps) ** 2 - slope**2)
    x = blade.hub_radius + cumulative_trapezoid(dx, s, initial=0.0)
    at = slice(None, None, per)
    # Exudyn turns counter-clockwise: its +y leads (the rod's +v lags)
    return np.column_stack([x[at], -v, dx[at], -vp])


def _check_planar(blade: Blade) -> None:
    if np.any(blade.twist != 0.0) or blade.pitch != 0.0 or blade.precone != 0.0:
        raise InputError(
            "blade: the planar check needs a blade without twist, pitch or precone (deg); "
            "its edgewise motion then stays in the plane of rotation"
        )


def planar_reference_frequency(
    blade: Blade,
    mode: str | int = "1st edge",
    rpm: float | None = None,
    tip_deflection: float | None = None,
    *,
    options: PlanarOptions = PlanarOptions(),
) -> PlanarResult:
    """Edgewise free-vibration frequency of the planar Exudyn blade (module docstring).

    Parameters
    ----------
    blade : Blade
        An untwisted blade without pitch or precone.
    mode : str or int
        An edgewise label ("1st edge") or number.
    rpm : float or None
        Held rotor speed (rpm); ``None``: the blade's own.
    tip_deflection : float or None
        Initial tip deflection (m); ``None``: 5 % of L.
    options : PlanarOptions
        Meshes and steps.

    Returns
    -------
    PlanarResult
        The extrapolated frequency with its table, and a status.
    """
    from .blade_model import simulate_blade

    _check_planar(blade)
    cpu0 = time.process_time()
    rpm = v.real("rpm", blade.rotor_speed or 0.0 if rpm is None else rpm, minimum=0.0, strict=False)
    tip = 0.05 * blade.length if tip_deflection is None else float(tip_deflection)
    direction, number, fe = resolve_blade_mode(blade, mode, rpm, n_modes=12)
    if direction != "edge":
        raise InputError(f"mode: the planar check is edgewise only, got {fe.labels}")
    label = [x for x in fe.labels if x.endswith("edge")][number - 1]
    index = fe.labels.index(label)
    rod_options = BladeReferenceOptions(elements=options.elements)
    ea = options.axial_stiffness or default_axial_stiffness(
        blade, rpm, BladeReferenceOptions(axial_ratio=1e4, root_strain=1e-5)
    )
    speed = rpm * RPM
    table: list[tuple[float, ...]] = []
    elements: list[int] = []
    rod_linear = math.nan
    for refine in (1, 2):
        lin = linear_rod(blade, fe, index, rpm, ea, rod_options, refine=refine)
        if lin.status != STATUS.OK:
            return PlanarResult(
                math.nan,
                tuple(table),
                rod_linear,
                ea,
                tuple(elements),
                time.process_time() - cpu0,
                lin.status,
                lin.message,
            )
        if refine == 1:
            rod_linear = lin.omega / (2.0 * math.pi)
        shape = lin.mode if lin.complex_mode is None else lin.complex_mode
        u0, v0, status, message = release_state(lin.rod, lin.static, shape, tip, omega=lin.omega)
        if status != STATUS.OK:
            return PlanarResult(
                math.nan,
                tuple(table),
                rod_linear,
                ea,
                tuple(elements),
                time.process_time() - cpu0,
                status,
                message,
            )
        rod = lin.rod
        s = rod.nodes * blade.length
        coords = _cable_state(blade, rod.nodes, u0[1::NDOF], u0[4::NDOF], speed, ea)
        x, y, xp, yp = coords.T
        # the rigid rotation, plus the rates of the rod's release (its Coriolis-coupled mode:
        # the rod's +v is Exudyn's -y)
        rates = np.column_stack([v0[0::NDOF], -v0[1::NDOF], v0[3::NDOF], -v0[4::NDOF]])
        vel = speed * np.column_stack([-y, x, -yp, xp]) + rates
        mass, ei = element_sections(blade, rod.nodes, "edge")
        period = 2.0 * math.pi / lin.omega
        freqs = []
        for spp in (options.steps_per_period // 2, options.steps_per_period):
            steps = int(math.ceil(options.periods * spp))
            run = simulate_blade(
                coordinates=coords,
                velocities=vel,
                element_mass=mass,
                element_stiffness=ei,
                axial_stiffness=ea,
                nodes=s,
                hub_radius=blade.hub_radius,
                hub_speed=speed,
                tip_mass=blade.tip_mass,
                end_time=options.periods * period,
                steps=steps,
                spectral_radius=options.spectral_radius,
            )
            if run.status != STATUS.OK:
                return PlanarResult(
                    math.nan,
                    tuple(table),
                    rod_linear,
                    ea,
                    tuple(elements),
                    time.process_time() - cpu0,
                    run.status,
                    run.message,
                )
            meas = measure_frequency(run.t, run.tip, expected=lin.omega, window="blackman-harris")
            if not meas.success:
                return PlanarResult(
                    math.nan,
                    tuple(table),
                    rod_linear,
                    ea,
                    tuple(elements),
                    time.process_time() - cpu0,
                    meas.status,
                    meas.message,
                )
            freqs.append(meas.omega / (2.0 * math.pi))
        table.append(tuple(freqs))
        elements.append(rod.n_elements)
    step = [f[1] + (f[1] - f[0]) / 3.0 for f in table]
    best = step[1] + (step[1] - step[0]) / 3.0
    cpu = time.process_time() - cpu0
    log.info("planar check %s %g rpm %.4g m: %.7g Hz (%.0f s CPU)", label, rpm, tip, best, cpu)
    return PlanarResult(
        best,
        tuple(table),
        rod_linear,
        ea,
        tuple(elements),
        cpu,
        STATUS.OK,
        f"{elements[0]} and {elements[1]} elements, {options.steps_per_period // 2} and "
        f"{options.steps_per_period} steps per period, extrapolated in both",
    )
