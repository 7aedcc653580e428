r"""Geometrically exact reference for a real blade: free vibration at a held rotor speed.

One entry point, :func:`blade_reference_frequency`. The blade (per-element mass and
bending stiffness, hub radius, tip mass) is an Exudyn ANCF cable clamped to the hub
at a held speed (:mod:`rotbeam.reference.blade_model`): planar in the rotor plane for
edgewise modes, spatial for flapwise ones. It is put in its steady centrifugally
stretched state, deflected in the linear mode shape with the requested tip
deflection, released from rest in the rotating frame, and the frequency of the tip's
deflection is measured by the harmonic fit shared with the uniform reference
(:func:`rotbeam.reference.signal.measure_frequency`; status ``"mixed"`` with its
measure when the record is not one clean line).

**The rotor-plane blade.** An ANCF cable has one bending stiffness per element and no
section axes, so it cannot carry the twist coupling of flap and edge. The reference
therefore bends a *rotor-plane* blade (:func:`rotor_plane_blade`): the twisted
stiffness tensor ``R_theta diag(EI_f, EI_e) R_theta^T`` (``theta`` = twist + pitch)
is kept only on its diagonal, ``EI_ww = EI_f cos^2 + EI_e sin^2`` for bending out of
the rotor plane and ``EI_vv = EI_f sin^2 + EI_e cos^2`` in it (the stiffness of the
direction with the other one held straight), at each station, linear between
stations; no twist, pitch, precone or section rotary inertia. Its linear modes
(:func:`rotbeam.modes.rotating.blade_modes`) are the reference's exact small-amplitude
limit and give the release shape, so the release excites one clean mode. The
spatial (flapwise) cable uses ``EI_ww`` in both bending directions (isotropic): its
in-plane motion is only what the nonlinear Coriolis and shortening terms drive.

Sections: element ``j`` carries the mean mass ``int m ds / h`` (exact mass) and the
harmonic mean of the stiffness, ``h / int ds/EI`` (the series compliance, so a
stiffness jump inside an element is not smeared into the stiff side); both converge
to the station data as ``h -> 0``, the frequency as ``h^2`` (tables in the
blade-reference docs); ``refine_elements=True`` repeats the run on twice the elements
and extrapolates, ``f = f_{2n} + (f_{2n} - f_n)/3``.

Time-step error: ``O(h^2)`` in the period; ``richardson=True`` repeats the run with
half the step and extrapolates, ``f = f_{h/2} + (f_{h/2} - f_h)/3``.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from .. import status as STATUS
from ..blade.description import Blade
from ..errors import InputError
from ..modes.fem import Discretisation
from ..modes.rotating import RPM, BladeModes, blade_modes, ordinal
from .signal import MeasuredFrequency, measure_frequency

__all__ = [
    "BladeReferenceOptions",
    "BladeReferenceResult",
    "blade_reference_frequency",
    "resolve_blade_mode",
    "rotor_plane_blade",
    "element_sections",
    "default_axial_stiffness",
]

log = logging.getLogger(__name__)

DIRECTIONS = ("flap", "edge")
DEFAULT_TIP_DEFLECTION = 1.0
"""Initial tip deflection of a run when none is given (% of L)."""


@dataclass(frozen=True, kw_only=True)
class BladeReferenceOptions:
    """Discretisation and run options of the blade reference (one source of defaults).

    Parameters
    ----------
    elements : int
        Equal ANCF cable elements.
    steps_per_period : int
        Time steps per linear period (coarse run when ``richardson``).
    periods : float
        Record length in linear periods.
    richardson : bool
        Repeat with half the step and extrapolate in ``h^2``.
    refine_elements : bool
        Repeat on ``2 elements`` and extrapolate in the element length squared
        (piecewise-constant sections converge as ``h^2``).
    axial_stiffness : float or None
        ``EA`` (N). ``None``: nearly inextensible (:func:`default_axial_stiffness`).
        Blade decks often give a stand-in such as 1e16 N for "inextensible"; an
        implicit integrator needs a finite value, and the results do not depend on it
        once the centrifugal strain is small (docs).
    axial_ratio : float
        Lower bound of ``EA L^2 / EI_mean`` of the default axial stiffness (-).
    root_strain : float
        Upper bound of the centrifugal root strain of the default axial stiffness (-).
    spectral_radius : float
        Generalized-alpha ``rho_infinity`` (damps the stiff axial modes only).
    newton_tolerance : float
        Newton relative tolerance.
    modes_mesh : Discretisation
        Mesh of the linear modes (release shape, linear frequency, labels).
    """

    elements: int = 16
    steps_per_period: int = 400
    periods: float = 8.0
    richardson: bool = True
    refine_elements: bool = False
    axial_stiffness: float | None = None
    axial_ratio: float = 1e4
    root_strain: float = 1e-5
    spectral_radius: float = 0.9
    newton_tolerance: float = 1e-5
    modes_mesh: Discretisation = Discretisation()

    def __post_init__(self) -> None:
        v.integer("elements", self.elements, minimum=2, maximum=512)
        v.integer("steps_per_period", self.steps_per_period, minimum=8)
        v.real("periods", self.periods, minimum=2.0, strict=False)
        if self.axial_stiffness is not None:
            v.real("axial_stiffness", self.axial_stiffness, minimum=0.0)
        v.real("axial_ratio", self.axial_ratio, minimum=0.0)
        v.real("root_strain", self.root_strain, minimum=0.0)
        v.real("spectral_radius", self.spectral_radius, minimum=0.0, maximum=1.0, strict=False)
        v.real("newton_tolerance", self.newton_tolerance, minimum=0.0)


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
    tip_deflection_percent : float
        Requested initial tip deflection (% of L).
    tip_deflection_m : float
        The same in m.
    frequency_hz : float
        Measured frequency (Richardson-extrapolated when asked); NaN on failure.
    frequency_hz_coarse : float
        From the single coarse-step run.
    linear_frequency_hz : float
        The rotor-plane blade's linear frequency (the reference's small-amplitude limit).
    campbell_frequency_hz : float
        The real (twisted) blade's linear frequency of the same label.
    measured_tip_m : float
        ``max |tip - mean|`` of the record (m).
    elements, steps : int
        Finest mesh and its step count.
    time_step : float
        Finest step (s).
    axial_stiffness : float
        ``EA`` used (N).
    root_strain : float
        Steady centrifugal strain at the root (-).
    mixing : float
        RMS of the other spectral lines over the record's RMS (-).
    spread : float
        Half-period spread of the record (-).
    inplane_ratio : float
        Flapwise runs: RMS in-plane tip motion over the flapwise RMS (-); 0 for edgewise.
    wall_time : float
        Seconds for the whole point (all runs).
    frequency_hz_meshes : tuple of float
        The frequency on each mesh (``elements`` and, when refined, ``2 elements``), Hz.
    status, message : str
        A name of :mod:`rotbeam.status`: ``ok``, ``mixed`` (value from the harmonic
        fit, flagged), ``solver_failed``, ``too_few_crossings``, ``fit_failed``,
        ``statically_unstable``, ``mode_not_found``.
    """

    blade: str
    label: str
    direction: str
    mode: int
    rpm: float
    tip_deflection_percent: float
    tip_deflection_m: float
    frequency_hz: float
    frequency_hz_coarse: float
    linear_frequency_hz: float
    campbell_frequency_hz: float
    measured_tip_m: float
    elements: int
    steps: int
    time_step: float
    axial_stiffness: float
    root_strain: float
    mixing: float
    spread: float
    inplane_ratio: float
    wall_time: float
    status: str
    message: str
    options: dict[str, Any] = field(default_factory=dict, repr=False)
    frequency_hz_meshes: tuple[float, ...] = ()

    @property
    def success(self) -> bool:
        """A usable value: ``"ok"`` or ``"mixed"`` (flagged)."""
        return self.status in ("ok", "mixed")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (NaN left for the caller's cleaner)."""
        out = asdict(self)
        out["options"] = {k: (str(x) if k == "modes_mesh" else x) for k, x in self.options.items()}
        return out

    def exact_point(self) -> dict[str, Any]:
        """The record the models' adjudication reads (``ExactBeamPoint`` fields).

        Only an ``"ok"`` point carries a frequency; a mixed record keeps its status
        and mixing measure, and its harmonic-fit value stays in :meth:`to_dict`.
        """
        ok = self.status == "ok" and math.isfinite(self.frequency_hz)
        return {
            "direction": self.direction,
            "mode": self.mode,
            "rpm": self.rpm,
            "tip_deflection_m": self.tip_deflection_m,
            "frequency_hz": self.frequency_hz if ok else None,
            "status": self.status,
            "mixing": self.mixing if math.isfinite(self.mixing) else None,
        }


def rotor_plane_blade(blade: Blade) -> Blade:
    """The blade the reference bends: rotor-plane stiffness diagonal, untwisted (module doc).

    Station values ``EI_ww = EI_f cos^2 theta + EI_e sin^2 theta`` (out of the rotor
    plane) and ``EI_vv = EI_f sin^2 theta + EI_e cos^2 theta`` (in it), ``theta`` = twist
    + pitch; same mass, length, hub radius and tip mass; no twist, pitch, precone or
    rotary inertia (an ANCF cable has none).
    """
    theta = np.radians(blade.twist + blade.pitch)
    c2, s2 = np.cos(theta) ** 2, np.sin(theta) ** 2
    return Blade(
        span=blade.span,
        mass_per_length=blade.mass_per_length,
        flap_stiffness=blade.flap_stiffness * c2 + blade.edge_stiffness * s2,
        edge_stiffness=blade.flap_stiffness * s2 + blade.edge_stiffness * c2,
        twist=np.zeros_like(blade.span),
        length=blade.length,
        hub_radius=blade.hub_radius,
        tip_mass=blade.tip_mass,
        rotor_speed=blade.rotor_speed,
        name=f"{blade.name} (rotor-plane)",
        source=blade.source,
    )


def resolve_blade_mode(
    blade: Blade, mode: str | int, rpm: float, *, n_modes: int = 10
) -> tuple[str, int, BladeModes]:
    """``(direction, number, modes)`` of a label ("1st flap") or a number (1 = lowest).

    Labels and numbers are those of ``rotbeam campbell`` at ``rpm`` (the real blade).
    """
    modes = blade_modes(blade, rpm, n_modes=n_modes)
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


def element_sections(blade: Blade, direction: str, elements: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-element mass per length (kg/m, mean) and stiffness (N m^2, harmonic mean).

    ``blade`` is the rotor-plane blade; ``direction`` picks ``EI_ww`` ("flap") or
    ``EI_vv`` ("edge"). Integrated exactly per station interval (8-point Gauss on each
    piece of an element between stations).
    """
    stiff = blade.flap_stiffness if direction == "flap" else blade.edge_stiffness
    edges = np.linspace(0.0, 1.0, elements + 1)
    xg, wg = np.polynomial.legendre.leggauss(8)
    mass = np.empty(elements)
    ei = np.empty(elements)
    for j in range(elements):
        a, b = edges[j], edges[j + 1]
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


def default_axial_stiffness(
    blade: Blade, direction: str, rpm: float, options: BladeReferenceOptions
) -> float:
    """``EA`` (N): the option, or ``max(axial_ratio EI_mean / L^2, T_root / root_strain)``.

    ``EI_mean`` is the span mean of the direction's rotor-plane stiffness and
    ``T_root`` the centrifugal root tension at ``rpm``: stiff enough to be inextensible
    for bending (the axial modes far above the bending ones), soft enough for Newton.
    """
    if options.axial_stiffness is not None:
        return float(options.axial_stiffness)
    rp = rotor_plane_blade(blade)
    stiff = rp.flap_stiffness if direction == "flap" else rp.edge_stiffness
    ei_mean = float(np.trapezoid(stiff, rp.span))
    s = np.linspace(0.0, blade.length, 2001)
    from .blade_initial import tension

    t_root = float(tension(blade, rpm * RPM, s, np.zeros_like(s))[0])
    return max(options.axial_ratio * ei_mean / blade.length**2, t_root / options.root_strain)


def blade_reference_frequency(
    blade: Blade,
    mode: str | int = "1st flap",
    rpm: float | None = None,
    tip_deflection: float = DEFAULT_TIP_DEFLECTION,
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
    tip_deflection : float
        Initial tip deflection in % of the blade length ``L``, in (0, 30].
    options : BladeReferenceOptions
        Mesh, time step, record length and axial stiffness of the exact beam.

    Returns
    -------
    BladeReferenceResult
        With a status (never an exception for a numerical failure).
    """
    from .blade_initial import initial_state
    from .blade_model import simulate_blade

    start = time.perf_counter()
    if rpm is None:
        rpm = blade.rotor_speed or 0.0
    rpm = v.real("rpm", rpm, minimum=0.0, strict=False)
    pct = v.real("tip_deflection", tip_deflection, minimum=0.0, maximum=30.0)
    direction, number, real_modes = resolve_blade_mode(blade, mode, rpm)
    label = f"{ordinal(number)} {direction}"
    campbell_hz = float(real_modes.frequencies_hz[real_modes.labels.index(label)])
    rp = rotor_plane_blade(blade)
    rp_modes = blade_modes(rp, rpm, n_modes=2 * number + 4, discretisation=options.modes_mesh)
    tip_m = pct / 100.0 * blade.length

    def result(status: str, message: str, **kw: Any) -> BladeReferenceResult:
        base: dict[str, Any] = dict(
            frequency_hz=math.nan,
            frequency_hz_coarse=math.nan,
            linear_frequency_hz=math.nan,
            measured_tip_m=math.nan,
            steps=0,
            time_step=math.nan,
            axial_stiffness=math.nan,
            root_strain=math.nan,
            mixing=math.nan,
            spread=math.nan,
            inplane_ratio=math.nan,
            elements=options.elements,
        )
        base.update(kw)
        return BladeReferenceResult(
            blade=blade.name,
            label=label,
            direction=direction,
            mode=number,
            rpm=float(rpm),
            tip_deflection_percent=pct,
            tip_deflection_m=tip_m,
            wall_time=time.perf_counter() - start,
            status=status,
            message=message,
            options=asdict(options),
            campbell_frequency_hz=campbell_hz,
            **base,
        )

    if label not in rp_modes.labels:
        return result(
            STATUS.MODE_NOT_FOUND, f"the rotor-plane blade has no {label} among its modes"
        )
    index = rp_modes.labels.index(label)
    lin2 = float(rp_modes.frequency_squared[index])
    if lin2 <= 0.0:
        return result(STATUS.STATICALLY_UNSTABLE, f"{label} has omega^2 = {lin2:.4g} <= 0")
    omega_lin = math.sqrt(lin2)
    speed = rpm * RPM
    ea = default_axial_stiffness(blade, direction, rpm, options)
    period = 2.0 * math.pi / omega_lin
    t_end = options.periods * period
    base = int(math.ceil(options.periods * options.steps_per_period))
    runs = [base, 2 * base] if options.richardson else [base]
    meshes = (
        [options.elements, 2 * options.elements] if options.refine_elements else [options.elements]
    )
    per_mesh: list[float] = []
    coarse = math.nan
    retried = ""
    meas: MeasuredFrequency | None = None
    inplane = root_strain = 0.0
    status, message = "ok", ""
    for elements in meshes:
        mass, ei = element_sections(rp, direction, elements)
        coords, vel, root_strain = initial_state(
            rp,
            rp_modes,
            index,
            direction,
            elements=elements,
            tip_deflection=tip_m,
            speed=speed,
            axial_stiffness=ea,
        )
        freqs: list[float] = []
        for steps in runs:
            run = simulate_blade(
                dimension=2 if direction == "edge" else 3,
                coordinates=coords,
                velocities=vel,
                element_mass=mass,
                element_stiffness=ei,
                axial_stiffness=ea,
                length=blade.length,
                hub_radius=blade.hub_radius,
                hub_speed=speed,
                tip_mass=blade.tip_mass,
                end_time=t_end,
                steps=steps,
                spectral_radius=options.spectral_radius,
                newton_tolerance=options.newton_tolerance,
            )
            if run.status != "ok":
                status, message = run.status, f"{elements} elements: {run.message}"
                break
            if "(retry" in run.message:
                retried = run.message[run.message.find("(retry") :]
            meas = measure_frequency(run.t, run.tip, expected=omega_lin)
            if direction == "flap":
                rms = float(np.sqrt(np.mean((run.tip - run.tip.mean()) ** 2)))
                inplane = float(np.sqrt(np.mean((run.tip_inplane - run.tip_inplane.mean()) ** 2)))
                inplane /= max(rms, 1e-300)
            if not meas.success:
                status, message = meas.status, meas.message
                break
            freqs.append(meas.omega / (2.0 * math.pi))
            if meas.status == "mixed":
                status, message = meas.status, meas.message
        if status not in ("ok", "mixed"):
            break
        if math.isnan(coarse):
            coarse = freqs[0]
        per_mesh.append(freqs[-1] + (freqs[-1] - freqs[0]) / 3.0 if len(freqs) == 2 else freqs[0])
    kw: dict[str, Any] = dict(
        linear_frequency_hz=omega_lin / (2.0 * math.pi),
        steps=runs[-1],
        time_step=t_end / runs[-1],
        axial_stiffness=ea,
        root_strain=root_strain,
        inplane_ratio=inplane,
        elements=meshes[-1],
        frequency_hz_meshes=tuple(per_mesh),
    )
    if meas is not None:
        kw.update(measured_tip_m=meas.amplitude, mixing=meas.mixing, spread=meas.spread)
    if status in ("ok", "mixed") and len(per_mesh) == len(meshes):
        # O(h^2) in the element length (piecewise-constant sections): Richardson on (n, 2n)
        best = (
            per_mesh[-1] + (per_mesh[-1] - per_mesh[0]) / 3.0 if len(meshes) == 2 else per_mesh[0]
        )
        kw.update(frequency_hz=best, frequency_hz_coarse=coarse)
        message = message or (
            f"{' and '.join(map(str, meshes))} elements, {runs[-1]} steps"
            f"{' + Richardson in time' if len(runs) == 2 else ''}"
            f"{' + Richardson in elements' if len(meshes) == 2 else ''}"
        )
        message += f" {retried}" if retried else ""
    out = result(status, message, **kw)
    log.info(
        "blade reference %s %g rpm %g %%L: %.6g Hz, %s (%.1f s)",
        label,
        rpm,
        pct,
        out.frequency_hz,
        out.status,
        out.wall_time,
    )
    return out
