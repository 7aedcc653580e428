r"""Geometrically exact reference of the uniform beam: the exact rod, or Exudyn's ANCF beam.

One entry point, :func:`reference_frequency`. With ``engine="rod"`` (the default for a
held hub) the beam is the paper's uniform beam as a blade
(:meth:`rotbeam.blade.Blade.uniform`) in rotbeam's own geometrically exact rod
(:mod:`rotbeam.reference.rod`, through :func:`rotbeam.reference.blade.blade_reference_frequency`):
converged in mesh and time step, with the uncertainty of the frequency and of its
amplitude shift (:mod:`rotbeam.reference.uniform_rod`). With ``engine="exudyn"`` (and
always for a free hub or an NNM start) it is Exudyn's planar ANCF cable on a rigid hub,
described below; the paper's shipped adjudication tables were computed with it.

The Exudyn engine: the beam spins at
``theta_dot = Omega omega_n`` (``omega_n = k_mode^2 sqrt(EI/(rho l^4))``), is put in
its steady centrifugally stretched state, deflected in a mode shape with tip
deflection ``A l`` and released from rest in the hub frame
(:mod:`rotbeam.reference.initial`); the Exudyn model (:mod:`rotbeam.reference.model`)
integrates the free vibration and the frequency of the hub-frame tip deflection
is measured by a harmonic fit near the linear frequency, which separates
the other modes the nonlinear Coriolis/inertia terms mix into the record
(:mod:`rotbeam.reference.signal`; status ``"mixed"`` flags such records).

Time-step error of the trapezoidal rule is ``O(h^2)`` in the period; with
``richardson=True`` the run is repeated with half the step and the two
frequencies combined, ``f = f_{h/2} + (f_{h/2} - f_h)/3`` (``O(h^4)``).
Exudyn is the optional extra ``rotbeam[reference]`` and is imported on use only.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..limits import MAX_REFERENCE_MODE, MAX_SPEED_RATIO
from ..modes.cantilever import cantilever_mode
from ..status import check as check_status
from .signal import MeasuredFrequency, measure_frequency

__all__ = [
    "ReferenceOptions",
    "ReferenceResult",
    "reference_frequency",
    "exudyn_available",
    "axial_stiffness_ratio",
]

log = logging.getLogger(__name__)

ENGINES = ("auto", "rod", "exudyn")
"""The exact beams :func:`reference_frequency` can run (:class:`ReferenceOptions`)."""


def exudyn_available() -> bool:
    """Whether the optional dependency ``exudyn`` can be imported.

    Returns
    -------
    bool
        True if ``rotbeam[reference]`` is installed.
    """
    import importlib.util

    return importlib.util.find_spec("exudyn") is not None


@dataclass(frozen=True, kw_only=True)
class ReferenceOptions:
    """Discretisation and run options of the reference (one source of defaults).

    Parameters
    ----------
    elements : int
        ANCF cable elements (equal length).
    steps_per_period : int
        Time steps per *linear* period of the mode (coarse run if ``richardson``).
    periods : float
        Record length in linear periods.
    richardson : bool
        Repeat with half the step and extrapolate in ``h^2``.
    axial_stiffness_ratio : float or None
        ``EA l^2 / EI`` (-). ``None`` (default): nearly inextensible at the
        speed of the run, ``max(1e6, lambda^2 (delta + 1/2) / root_strain)``,
        ``lambda = theta_dot / beta``, so the centrifugal root strain is at
        most ``root_strain`` (1e-3; 1e7 and above make Newton fail at large amplitude).
        A fixed 1e5 stretches mode 3 at Omega = 2 by 9.5 %
        and shifts its frequency by percent (docs/reference.md).
    root_strain : float
        Target centrifugal root strain of the default axial stiffness (-).
    prestretch : bool
        Start from the steady centrifugally stretched state.
    shape : {"rotating", "cantilever", "nnm"}
        Initial shape: the linear mode about steady spin (from ``shape_modes``
        cantilever modes, PM = exact linear stiffening), the cantilever mode, or the
        KM ``shape_modes``-mode nonlinear normal mode at this amplitude (shape and
        velocity at its turning point, :func:`rotbeam.reference.initial.nnm_start`),
        which removes most of the other modes' lines from the record.
    shape_modes : int
        Cantilever modes representing the rotating shape.
    free_hub : bool
        Hub speed held (default, eq. 38) or hub free with ``hub_torque``.
    hub_torque : float
        Constant torque on a free hub (N m).
    spectral_radius : float
        Generalized-alpha ``rho_infinity``. 1 (trapezoidal) lets the stiff
        axial modes' round-off grow until Newton fails after a few revolutions;
        0.9 damps them and leaves the bending period O(h^2)-accurate.
    newton_tolerance : float
        Newton relative tolerance (full Newton; see :func:`model.simulate`).
    engine : {"auto", "rod", "exudyn"}
        The exact beam: rotbeam's rod (held hub; converged, with uncertainties) or
        Exudyn's ANCF cable (``free_hub`` and ``shape="nnm"`` need it); ``"auto"``: the rod
        unless the hub is free or the start is an NNM.
    """

    elements: int = 16
    steps_per_period: int = 400
    periods: float = 8.0
    richardson: bool = True
    axial_stiffness_ratio: float | None = None
    root_strain: float = 1e-3
    prestretch: bool = True
    shape: str = "rotating"
    shape_modes: int = 12
    free_hub: bool = False
    hub_torque: float = 0.0
    spectral_radius: float = 0.9
    newton_tolerance: float = 1e-5
    engine: str = "auto"

    def __post_init__(self) -> None:
        if self.engine not in ENGINES:
            raise InputError(f"engine: must be one of {', '.join(ENGINES)}, got {self.engine!r}")
        if self.engine == "auto":
            exudyn = self.free_hub or self.shape == "nnm"
            object.__setattr__(self, "engine", "exudyn" if exudyn else "rod")
        if self.engine == "rod" and (self.free_hub or self.shape == "nnm"):
            raise InputError(
                "engine: a free hub or an NNM start needs engine 'exudyn' (the rod holds the "
                "hub speed and starts from its own release shape)"
            )
        v.integer("elements", self.elements, minimum=1, maximum=512)
        # 1e5 steps per period is already 250x the default: beyond it, hours per run
        v.integer("steps_per_period", self.steps_per_period, minimum=8, maximum=100_000)
        v.real("periods", self.periods, minimum=1.0, strict=False)
        if self.axial_stiffness_ratio is not None:
            v.real("axial_stiffness_ratio", self.axial_stiffness_ratio, minimum=0.0)
        v.real("root_strain", self.root_strain, minimum=0.0)
        v.integer("shape_modes", self.shape_modes, minimum=1, maximum=40)
        v.real("spectral_radius", self.spectral_radius, minimum=0.0, maximum=1.0, strict=False)
        if self.shape not in ("rotating", "cantilever", "nnm"):
            raise InputError(
                f"shape: must be 'rotating', 'cantilever' or 'nnm', got {self.shape!r}"
            )


@dataclass(frozen=True)
class ReferenceResult:
    """Frequency of the reference beam's free vibration.

    Parameters
    ----------
    mode : int
        Mode index.
    speed_ratio : float
        ``Omega = theta_dot(0) / omega_n`` (-).
    amplitude : float
        Requested initial tip deflection / l (-).
    frequency_ratio : float
        ``omega / omega_n`` (Richardson-extrapolated if requested); NaN on failure.
    frequency_ratio_coarse : float
        From the single (coarse-step) run.
    tip_amplitude : float
        Measured ``max |tip deflection| / l`` in the hub frame.
    linear_estimate : float
        Linear in-plane ratio of the continuum (held hub) used to size the run.
    elements, steps : int
        ANCF elements and time steps of the finest run.
    time_step : float
        Finest step used (s).
    axial_stiffness_ratio : float
        ``EA l^2 / EI`` used (-).
    hub : {"held", "free"}
        Hub speed held or hub free.
    wall_time : float
        Seconds (all runs).
    spread : float
        Half-period spread of the record (mode mixing indicator).
    status, message : str
        Outcome (:func:`reference_frequency` lists the statuses) and what happened.
    mixing : float
        RMS of the other modes' lines over the record's RMS (-).
    options : dict
        The :class:`ReferenceOptions` of the run, as a dict.
    shift_rel : float or None
        ``omega / omega_linear - 1`` of the exact beam (-); engine ``"rod"`` only.
    uncertainty_rel, shift_uncertainty_rel : float or None
        Bounds of the relative error of the frequency and of the shift (-); engine
        ``"rod"`` only (:mod:`rotbeam.reference.blade`).
    engine : str
        The exact beam that ran.
    cpu_time : float
        Process seconds of the point.
    """

    mode: int
    speed_ratio: float
    amplitude: float
    frequency_ratio: float
    frequency_ratio_coarse: float
    tip_amplitude: float
    linear_estimate: float
    elements: int
    steps: int
    time_step: float
    axial_stiffness_ratio: float
    hub: str
    wall_time: float
    spread: float
    status: str
    message: str
    mixing: float = 0.0
    options: dict[str, Any] = field(default_factory=dict, repr=False)
    shift_rel: float | None = None
    uncertainty_rel: float | None = None
    shift_uncertainty_rel: float | None = None
    engine: str = "exudyn"
    cpu_time: float = 0.0

    def __post_init__(self) -> None:
        check_status(self.status)

    @property
    def success(self) -> bool:
        """A usable value: ``"ok"`` or ``"mixed"`` (other modes in the record, flagged)."""
        return self.status in ("ok", "mixed")

    def to_dict(self) -> dict[str, Any]:
        """All fields as a dict.

        Returns
        -------
        dict
            JSON-ready apart from NaN (left for the caller's cleaner).
        """
        return asdict(self)


def axial_stiffness_ratio(
    mode: int, speed_ratio: float, options: ReferenceOptions, beam: Blade = TABLE2
) -> float:
    """The axial stiffness ratio of a run.

    Parameters
    ----------
    mode : int
        Mode index.
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).
    options : ReferenceOptions
        Its ``axial_stiffness_ratio`` wins if given, else ``root_strain`` sets it.
    beam : Blade
        Beam and hub.

    Returns
    -------
    float
        ``EA l^2 / EI`` (-): the option, or the nearly inextensible default
        ``max(1e6, lambda^2 (delta + 1/2) / root_strain)``.
    """
    if options.axial_stiffness_ratio is not None:
        return float(options.axial_stiffness_ratio)
    lam = speed_ratio * cantilever_mode(mode).k ** 2
    return max(1e6, lam**2 * (beam.delta + 0.5) / options.root_strain)


def _failed(mode, speed_ratio, amplitude, lin, options, status, message) -> ReferenceResult:
    nan = float("nan")
    return ReferenceResult(
        mode=mode,
        speed_ratio=speed_ratio,
        amplitude=amplitude,
        frequency_ratio=nan,
        frequency_ratio_coarse=nan,
        tip_amplitude=nan,
        linear_estimate=lin,
        elements=options.elements,
        steps=0,
        time_step=nan,
        axial_stiffness_ratio=nan,
        hub="free" if options.free_hub else "held",
        wall_time=0.0,
        spread=nan,
        status=status,
        message=message,
        mixing=nan,
        options=asdict(options),
    )


def _shape_coeffs(mode: int, speed_ratio: float, opts: ReferenceOptions, beam: Blade) -> np.ndarray:
    if opts.shape == "cantilever" or (speed_ratio == 0.0 and opts.shape != "nnm"):
        return np.eye(max(mode, 1))[mode - 1]
    from ..models.linear import linear_mode_shape

    return linear_mode_shape("PM", max(opts.shape_modes, mode), mode, speed_ratio, beam)


def reference_frequency(
    mode: int = 1,
    speed_ratio: float = 1.0,
    amplitude: float = 0.1,
    *,
    options: ReferenceOptions = ReferenceOptions(),
    beam: Blade = TABLE2,
) -> ReferenceResult:
    """Free-vibration frequency of the geometrically exact beam (module docstring).

    Parameters
    ----------
    mode : int
        Mode whose shape starts the motion and whose ``omega_n`` scales speed
        and frequency.
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-), >= 0.
    amplitude : float
        Initial tip deflection / l (-), > 0.
    options : ReferenceOptions
        Discretisation and run options.
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    ReferenceResult
        ``status`` ``"ok"``, ``"mixed"`` (other modes in the record; value from
        the harmonic fit, flagged), ``"solver_failed"``, ``"too_few_crossings"``,
        ``"fit_failed"`` or ``"not_converged"`` (:mod:`rotbeam.status`).
    """
    from ..modes.continuum import continuum_inplane_frequency_ratios
    from .initial import initial_state
    from .model import simulate

    mode = v.integer("mode", mode, minimum=1, maximum=MAX_REFERENCE_MODE)
    speed_ratio = v.real(
        "speed_ratio", speed_ratio, minimum=0.0, strict=False, maximum=MAX_SPEED_RATIO
    )
    amplitude = v.real("amplitude", amplitude, minimum=0.0, maximum=1.0)  # tip / l
    if options.engine == "rod":
        from .uniform_rod import rod_reference_frequency

        fields = rod_reference_frequency(mode, speed_ratio, amplitude, options=options, beam=beam)
        return ReferenceResult(**fields)
    start = time.perf_counter()
    cpu0 = time.process_time()
    k2 = cantilever_mode(mode).k ** 2
    omega_n = k2 * math.sqrt(beam.beta_squared)
    hub_speed = speed_ratio * omega_n
    ea_ratio = axial_stiffness_ratio(mode, speed_ratio, options, beam)
    ea = ea_ratio * beam.flexural_rigidity / beam.length**2
    r2 = continuum_inplane_frequency_ratios(mode, [speed_ratio], beam)[0, mode - 1]
    lin = math.sqrt(max(r2, 1e-6))
    expect = lin
    if options.free_hub:  # the coupled frequency is higher: size the step with eq. (36)
        from ..models.linear import linear_frequencies
        from ..models.single import hub_beam_model

        m = hub_beam_model("PM", mode, beam)
        held = linear_frequencies(m, [speed_ratio]).frequency_squared_ratio[0]
        free = linear_frequencies(m, [speed_ratio], hub="free").frequency_squared_ratio[0]
        expect = lin * math.sqrt(max(free / held, 1.0))
    coeffs, rates = _shape_coeffs(mode, speed_ratio, options, beam), None
    if options.shape == "nnm" and amplitude > 0.0:
        from .initial import nnm_start

        try:
            start_nnm = nnm_start(
                beam, mode, speed_ratio, amplitude, n_modes=max(options.shape_modes, mode)
            )
        except ValueError as exc:
            return _failed(
                mode, speed_ratio, amplitude, lin, options, "failed", f"NNM start: {exc}"
            )
        coeffs, rates = start_nnm.shape_coeffs, start_nnm.velocity_coeffs
    state = initial_state(
        beam,
        elements=options.elements,
        amplitude=amplitude,
        shape_coeffs=coeffs,
        hub_speed=hub_speed,
        axial_stiffness=ea,
        prestretch=options.prestretch,
        velocity_coeffs=rates,
    )
    period = 2.0 * math.pi / (expect * omega_n)
    t_end = options.periods * period
    base = int(math.ceil(options.periods * options.steps_per_period))
    runs = [base, 2 * base] if options.richardson else [base]
    freqs: list[float] = []
    meas: MeasuredFrequency | None = None
    status, message = "ok", ""
    for steps in runs:
        run = simulate(
            beam,
            state,
            hub_speed=hub_speed,
            axial_stiffness=ea,
            end_time=t_end,
            steps=steps,
            free_hub=options.free_hub,
            hub_torque=options.hub_torque,
            spectral_radius=options.spectral_radius,
            newton_tolerance=options.newton_tolerance,
        )
        if run.status != "ok":
            status, message = run.status, run.message
            break
        meas = measure_frequency(run.t, run.tip_y, expected=expect * omega_n)
        freqs.append(meas.omega / omega_n)
        if not meas.success:
            status, message = meas.status, meas.message
            break
        if meas.status == "mixed":
            status, message = meas.status, meas.message
    wall = time.perf_counter() - start
    if status in ("ok", "mixed") and freqs:
        coarse = freqs[0]
        best = freqs[-1] + (freqs[-1] - freqs[0]) / 3.0 if len(freqs) == 2 else freqs[0]
        message = message or (
            f"{options.elements} elements, {runs[-1]} steps"
            f"{' + Richardson' if len(freqs) == 2 else ''}"
        )
    else:
        coarse = best = float("nan")
    log.info(
        "reference mode %d Omega=%g A=%g: %s (%.1f s)", mode, speed_ratio, amplitude, message, wall
    )
    return ReferenceResult(
        mode=mode,
        speed_ratio=speed_ratio,
        amplitude=amplitude,
        frequency_ratio=best,
        frequency_ratio_coarse=coarse,
        tip_amplitude=(meas.amplitude / beam.length) if meas is not None else float("nan"),
        linear_estimate=lin,
        elements=options.elements,
        steps=runs[-1],
        time_step=t_end / runs[-1],
        axial_stiffness_ratio=ea_ratio,
        hub="free" if options.free_hub else "held",
        wall_time=wall,
        spread=meas.spread if meas is not None else float("nan"),
        status=status,
        message=message,
        mixing=meas.mixing if meas is not None else float("nan"),
        options=asdict(options),
        cpu_time=time.process_time() - cpu0,
    )
