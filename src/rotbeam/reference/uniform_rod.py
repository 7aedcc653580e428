r"""The uniform beam's reference on the exact rod: the paper's units around the blade path.

The paper's beam and hub, a blade (:meth:`rotbeam.blade.Blade.uniform`: two stations,
equal flap and edge stiffness, no twist or precone), vibrates in the plane of rotation in
mode ``k`` (the blade's ``k``-th edgewise mode) at the held speed ``theta_dot = Omega
omega_n`` (``omega_n = k_mode^2 sqrt(EI / (rho l^4))``) with tip deflection ``A l``; the
result is the blade reference's (:func:`rotbeam.reference.blade.blade_reference_frequency`:
converged in mesh and step, with both uncertainties) in the paper's ratios
``omega / omega_n``.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict
from typing import Any

from ..blade.description import Blade
from ..modes.cantilever import cantilever_mode
from ..modes.continuum import continuum_inplane_frequency_ratios
from ..modes.rotating import RPM, ordinal

__all__ = ["rod_reference_frequency"]


def rod_reference_frequency(
    mode: int, speed_ratio: float, amplitude: float, *, options: Any, beam: Blade
) -> dict[str, Any]:
    """The fields of :func:`rotbeam.reference.reference_frequency`'s result with
    ``engine="rod"`` (module docstring).

    Parameters
    ----------
    mode : int
        Mode index (the ``mode``-th in-plane mode).
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).
    amplitude : float
        Initial tip deflection / l (-), > 0.
    options : ReferenceOptions
        ``elements``, ``steps_per_period``, ``periods``, ``richardson`` and
        ``spectral_radius`` are the rod's; ``axial_stiffness_ratio`` sets ``EA``.
    beam : Blade
        Beam and hub.

    Returns
    -------
    dict
        :class:`~rotbeam.reference.ReferenceResult` fields: the frequency ratio with
        ``shift_rel``, ``uncertainty_rel`` and ``shift_uncertainty_rel``.
    """
    from .blade import blade_reference_frequency
    from .blade_options import BladeReferenceOptions

    start = time.perf_counter()
    omega_n = cantilever_mode(mode).k ** 2 * math.sqrt(beam.beta_squared)
    rpm = speed_ratio * omega_n / RPM
    blade = beam
    ea = None
    if options.axial_stiffness_ratio is not None:
        ea = options.axial_stiffness_ratio * beam.flexural_rigidity / beam.length**2
    rod_options = BladeReferenceOptions(
        elements=options.elements,
        steps_per_period=options.steps_per_period,
        periods=options.periods,
        richardson=options.richardson,
        refine_elements=options.richardson,
        axial_stiffness=ea,
        spectral_radius=options.spectral_radius,
    )
    r = blade_reference_frequency(
        blade, f"{ordinal(mode)} edge", rpm, amplitude * beam.length, options=rod_options
    )
    r2 = continuum_inplane_frequency_ratios(mode, [speed_ratio], beam)[0, mode - 1]
    hz = 2.0 * math.pi / omega_n
    return dict(
        mode=mode,
        speed_ratio=speed_ratio,
        amplitude=amplitude,
        frequency_ratio=r.frequency_hz * hz,
        frequency_ratio_coarse=r.frequency_hz_coarse * hz,
        tip_amplitude=r.measured_tip_m / beam.length,
        linear_estimate=math.sqrt(max(r2, 1e-6)),
        elements=r.elements,
        steps=r.steps,
        time_step=r.time_step,
        axial_stiffness_ratio=r.axial_stiffness * beam.length**2 / beam.flexural_rigidity,
        hub="held",
        wall_time=time.perf_counter() - start,
        spread=r.spread,
        status=r.status,
        message=f"exact rod, {r.message}",
        mixing=r.mixing,
        options=asdict(options),
        shift_rel=r.shift_rel,
        uncertainty_rel=r.uncertainty_rel,
        shift_uncertainty_rel=r.shift_uncertainty_rel,
        engine="rod",
        cpu_time=r.cpu_time,
    )
