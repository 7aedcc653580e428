r"""One point of the blade reference: the runs, their extrapolation and their uncertainty.

:func:`run_point` builds the exact rod (:mod:`rotbeam.reference.rod`) of a blade at a
held rotor speed on the main mesh and, for the mesh check, on the mesh with every
element halved; finds on each the rod's linear mode that matches the blade's labelled
mode; releases it with the tip deflection and times it at the main and the coarse step.
What :mod:`rotbeam.reference.blade` documents (extrapolation, the parts of the
uncertainty) is computed here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import status as STATUS
from ..blade.description import Blade
from ..modes.rotating import RPM, BladeModes
from .blade_options import (
    MIN_MAC,
    BladeReferenceOptions,
    default_axial_stiffness,
    record_periods,
    rod_mesh,
)
from .rod.kernels import NDOF
from .rod.model import Rod
from .rod.release import RodVibration, free_vibration
from .rod.sections import rod_sections

__all__ = ["LinearRod", "linear_rod", "run_point", "AXIAL_CHECK_FACTOR"]

AXIAL_CHECK_FACTOR = 10.0
"""The axial stiffness of the check of the linear limit is this multiple of ``EA``."""


@dataclass(frozen=True, eq=False)
class LinearRod:
    """A rod at its steady state with the mode matching a labelled blade mode.

    Attributes
    ----------
    rod : Rod
        The assembled rod.
    static : ndarray
        Steady-state coordinates.
    mode : ndarray
        The matching undamped linear mode (coordinates).
    omega : float
        Its linear frequency with the Coriolis forces (rad/s).
    complex_mode : ndarray
        The mode with the Coriolis forces (complex coordinates; the release shape and
        rates).
    mac : float
        Its modal assurance criterion against the blade's mode (-).
    status, message : str
        ``ok`` or why there is no mode.
    """

    rod: Rod
    static: np.ndarray
    mode: np.ndarray
    omega: float
    mac: float
    status: str
    message: str
    complex_mode: np.ndarray | None = None


def _mac(rod: Rod, vector: np.ndarray, fe: BladeModes, index: int) -> float:
    """MAC of the rod's mode against the blade's mode ``index`` on the latter's nodes."""
    nodes = fe.matrices.nodes
    w = np.interp(nodes, rod.nodes, vector[2::NDOF])
    v = np.interp(nodes, rod.nodes, vector[1::NDOF])
    ref = fe.nodal[index]
    a, b = np.concatenate([w, v]), np.concatenate([ref[:, 0], ref[:, 2]])
    return float((a @ b) ** 2 / max((a @ a) * (b @ b), 1e-300))


def linear_rod(
    blade: Blade,
    fe: BladeModes,
    index: int,
    rpm: float,
    axial_stiffness: float,
    options: BladeReferenceOptions,
    refine: int = 1,
) -> LinearRod:
    """The rod on the main mesh (``refine`` 1) or a refined one, at its steady state, with
    the mode matching the blade's mode ``index`` (module docstring).

    Parameters
    ----------
    blade : Blade
        The blade.
    fe : BladeModes
        The blade's labelled linear modes at ``rpm``.
    index : int
        Index of the wanted mode among them.
    rpm : float
        Held rotor speed (rpm).
    axial_stiffness : float
        ``EA`` (N).
    options : BladeReferenceOptions
        Mesh and the Coriolis and coning switches.
    refine : int
        Parts per main-mesh element.

    Returns
    -------
    LinearRod
        With a status: ``failed``/``not_converged`` (static state),
        ``statically_unstable``, ``mode_not_found`` (no mode with MAC >= 0.9).
    """
    sec = rod_sections(blade, axial_stiffness=axial_stiffness)
    rod = Rod(
        sec,
        rod_mesh(blade, options.elements, refine),
        rpm * RPM,
        coriolis=options.coriolis,
        coning_load=options.coning_load,
    )
    static, status, message = rod.static()
    empty = np.zeros(0)
    if status != STATUS.OK:
        return LinearRod(rod, static, empty, math.nan, math.nan, status, message)
    omega_fe2 = float(fe.frequency_squared[index])
    lam, vector, status = rod.mode_near(static, math.sqrt(abs(omega_fe2)), _guess(rod, fe, index))
    mac = _mac(rod, vector, fe, index)
    if status != STATUS.OK or not mac >= MIN_MAC:  # not found near the blade's value: all
        lams, vectors = rod.linear_modes(static, index + 6)
        macs = [_mac(rod, x, fe, index) for x in vectors]
        k = int(np.argmax(macs))
        lam, vector, mac = float(lams[k]), vectors[k], macs[k]
    if mac < MIN_MAC:
        return LinearRod(
            rod,
            static,
            empty,
            math.nan,
            mac,
            STATUS.MODE_NOT_FOUND,
            f"no mode of the rod matches {fe.labels[index]} (best MAC {mac:.3f})",
        )
    if lam <= 0.0:
        return LinearRod(
            rod,
            static,
            vector,
            math.nan,
            mac,
            STATUS.STATICALLY_UNSTABLE,
            f"{fe.labels[index]} has omega^2 = {lam:.4g} rad^2/s^2 <= 0",
        )
    omega, complex_mode, status = rod.gyroscopic_frequency(static, math.sqrt(lam), vector)
    if status != STATUS.OK:
        return LinearRod(
            rod,
            static,
            vector,
            omega,
            mac,
            status,
            "the linear frequency with Coriolis forces did not converge",
        )
    return LinearRod(rod, static, vector, omega, mac, STATUS.OK, message, complex_mode)


def _guess(rod: Rod, fe: BladeModes, index: int) -> np.ndarray:
    """The blade's linear mode ``index`` as rod coordinates (transverse values, slopes)."""
    z = rod.nodes
    value = fe.shape(z, 0)[index]  # (w, v) per node
    slope = fe.shape(z, 1)[index] / rod.sections.length
    x = np.zeros(rod.size)
    x[2::NDOF], x[1::NDOF] = value[0], value[1]
    x[5::NDOF], x[4::NDOF] = slope[0], slope[1]
    return x


def _vibrate(
    lin: LinearRod, tip: float, steps_per_period: int, options, periods: float
) -> RodVibration:
    return free_vibration(
        lin.rod,
        lin.static,
        lin.mode if lin.complex_mode is None else lin.complex_mode,
        tip,
        omega_linear=lin.omega,
        periods=periods,
        steps_per_period=steps_per_period,
        rho=options.spectral_radius,
        tol=options.newton_tolerance,
    )


def _worst(runs: list[RodVibration]) -> tuple[str, str]:
    for r in runs:
        if not r.success:
            return r.status, r.message
    for r in runs:
        if r.status == STATUS.MIXED:
            return r.status, r.message
    return STATUS.OK, runs[0].message


def run_point(
    blade: Blade,
    fe: BladeModes,
    index: int,
    rpm: float,
    tip: float,
    options: BladeReferenceOptions,
) -> dict[str, Any]:
    """The result fields of one reference point (:class:`~.blade.BladeReferenceResult`).

    Parameters
    ----------
    blade : Blade
        The blade.
    fe : BladeModes
        Its labelled linear modes at ``rpm``.
    index : int
        The mode's index among them.
    rpm : float
        Held rotor speed (rpm).
    tip : float
        Initial tip deflection (m).
    options : BladeReferenceOptions
        Mesh, steps and checks.

    Returns
    -------
    dict
        Every result field not about the request itself.
    """
    nan = math.nan
    ea = default_axial_stiffness(blade, rpm, options)
    out: dict[str, Any] = dict(
        frequency_hz=nan,
        frequency_hz_coarse=nan,
        linear_frequency_hz=nan,
        shift_rel=nan,
        uncertainty_rel=None,
        shift_uncertainty_rel=None,
        uncertainty={},
        measured_tip_m=nan,
        cross_ratio=nan,
        elements=0,
        steps=0,
        time_step=nan,
        axial_stiffness=ea,
        root_strain=nan,
        mixing=nan,
        spread=nan,
        mac=nan,
    )
    main = linear_rod(blade, fe, index, rpm, ea, options)
    out.update(elements=main.rod.n_elements, mac=main.mac)
    if main.status != STATUS.OK:
        return {**out, "status": main.status, "message": main.message}
    hz = 1.0 / (2.0 * math.pi)
    strain = main.static[NDOF] / (main.rod.lengths[0])  # mean axial strain of element 1
    out.update(linear_frequency_hz=main.omega * hz, root_strain=float(strain))
    others = np.delete(fe.frequencies_hz, index) / fe.frequencies_hz[index]
    periods = record_periods(options, np.concatenate([others, 2.0 * others]))
    steps = options.steps_per_period
    check_steps = max(steps // 2, 8)  # the step check's and the mesh check's
    fine = _vibrate(main, tip, steps, options, periods)
    runs = [fine]
    coarse = refined = None
    refined_rod = None
    if fine.success and (options.richardson or options.refine_elements):
        coarse = _vibrate(main, tip, check_steps, options, periods)
        if not coarse.success:  # too coarse a step for Newton: check against a finer one
            check_steps, coarse = steps, fine
            fine = _vibrate(main, tip, 2 * steps, options, periods)
            runs = [fine]
        runs.append(coarse)
    if fine.success and options.refine_elements:
        refined_rod = linear_rod(blade, fe, index, rpm, ea, options, refine=2)
        if refined_rod.status != STATUS.OK:
            return {
                **out,
                "status": refined_rod.status,
                "message": "refined mesh: " + refined_rod.message,
            }
        refined = _vibrate(refined_rod, tip, check_steps, options, periods)
        runs.append(refined)
    status, message = _worst(runs)
    out.update(
        steps=fine.steps,
        time_step=fine.dt,
        measured_tip_m=fine.amplitude,
        cross_ratio=fine.cross_ratio,
        mixing=fine.mixing,
        spread=fine.spread,
    )
    if status not in (STATUS.OK, STATUS.MIXED):
        return {**out, "status": status, "message": message}
    # the amplitude shift on the main mesh and step(s); the linear limit from the refined
    # mesh and extrapolated to an inextensible blade (EA -> infinity, a 1/EA law)
    w_main = main.omega
    w_amp = fine.frequency
    parts: dict[str, float | None] = {
        "time_step": None,
        "mesh": None,
        "mesh_linear": None,
        "axial_stiffness": None,
        "record": float(fine.fit_difference) if math.isfinite(fine.fit_difference) else None,
    }
    if options.richardson and coarse is not None:
        w_amp = fine.frequency + (fine.frequency - coarse.frequency) / 3.0
        parts["time_step"] = abs(fine.frequency - coarse.frequency) / 3.0 / w_amp
    shift = w_amp / w_main - 1.0
    w_linear = w_main
    meshes: tuple[float, ...] = ()
    if refined is not None and refined_rod is not None and coarse is not None:
        parts["mesh"] = abs(refined.frequency / refined_rod.omega - coarse.frequency / w_main)
        # h^4: the refined mesh's error is about 1/15 of the difference
        parts["mesh_linear"] = abs(refined_rod.omega / w_main - 1.0) / 15.0
        w_linear = refined_rod.omega
        meshes = (coarse.frequency * hz, refined.frequency * hz)
    stiff = linear_rod(blade, fe, index, rpm, AXIAL_CHECK_FACTOR * ea, options)
    if stiff.status == STATUS.OK:
        k = AXIAL_CHECK_FACTOR
        correction = (stiff.omega / w_main - 1.0) * k / (k - 1.0)
        w_linear *= 1.0 + correction
        parts["axial_stiffness"] = abs(correction) / k  # left of the correction (1/EA^2)
    shift_parts = [parts[k] for k in ("time_step", "mesh", "record")]
    total_parts = shift_parts + [parts["mesh_linear"], parts["axial_stiffness"]]
    out.update(
        frequency_hz=w_linear * (1.0 + shift) * hz,
        frequency_hz_coarse=fine.frequency * hz,
        linear_frequency_hz=w_linear * hz,
        shift_rel=shift,
        uncertainty=parts,
        uncertainty_rel=None if None in total_parts else float(sum(total_parts)),  # type: ignore[arg-type]
        shift_uncertainty_rel=None if None in shift_parts else float(sum(shift_parts)),  # type: ignore[arg-type]
        frequency_hz_meshes=meshes,
    )
    done = f"{main.rod.n_elements} elements, {periods:.3g} periods, {fine.steps} steps"
    if options.richardson:
        done += f" and {coarse.steps if coarse else 0} (extrapolated)"
    if refined is not None and refined_rod is not None:
        done += f"; mesh check on {refined_rod.rod.n_elements} elements"
    return {**out, "status": status, "message": f"{done}: {message}"}
