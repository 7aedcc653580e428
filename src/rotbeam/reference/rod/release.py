r"""Free vibration of the exact rod released from rest in a mode shape, and its frequency.

At a held rotor speed the rod is put in its steady state ``u_s`` (:meth:`Rod.static`:
centrifugally stretched and, with precone, bent by the steady load). The release
shape is the static deflection under a load distributed as the inertia force of the
undamped linear mode ``phi`` about ``u_s``, scaled to the tip deflection
(:func:`release_state`): at small deflections the mode itself, and at finite ones the
shape in which every other mode, and the axial and torsional coordinates, start in
equilibrium, so the release excites the one mode (no high-frequency transient, and the
shortening the deflection implies is in the initial state). It is released from
rest in the rotating frame and integrated (:mod:`.integrate`); the record is the tip's
displacement from ``u_s`` along the mode's tip direction, and its frequency is the
harmonic fit shared with the other references
(:func:`rotbeam.reference.signal.measure_frequency`, Blackman-Harris weights), mapped
back through the scheme's exact linear dispersion (:func:`.integrate.continuous_frequency`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ... import status as STATUS
from ..signal import measure_frequency
from .integrate import continuous_frequency, integrate
from .kernels import NDOF
from .model import Rod

__all__ = ["RodVibration", "free_vibration", "transverse", "tip_direction", "FIT_WINDOW"]

MAX_RELEASE_ITERATIONS = 60
"""Newton cap of the release solve (it converges in 3-6 from ``u_s + A phi``)."""
FIT_WINDOW = "blackman-harris"
"""Weights of the harmonic fit that gives the frequency (:mod:`rotbeam.reference.signal`)."""
CHECK_WINDOW = "hann"
"""Weights of the check fit whose difference bounds the first's error."""


def transverse(rod: Rod) -> np.ndarray:
    """Mask of the transverse coordinates (both bending directions, values and slopes).

    Parameters
    ----------
    rod : Rod
        The assembled rod.

    Returns
    -------
    ndarray of bool
        True on ``u_v, u_w, u_v', u_w'`` of every node.
    """
    mask = np.zeros(rod.size, dtype=bool)
    for k in (1, 2, 4, 5):
        mask[k::NDOF] = True
    return mask & ~rod.fixed


def tip_direction(rod: Rod, vector: np.ndarray) -> tuple[np.ndarray, float]:
    """Unit tip direction ``(v, w)`` of a mode and its tip deflection (m per unit).

    Parameters
    ----------
    rod : Rod
        The assembled rod.
    vector : ndarray
        Coordinates of the mode, real or complex (a complex one is first turned so
        that its larger tip component is real).

    Returns
    -------
    tuple
        ``(direction, size)``: the in-plane and out-of-plane components of the tip's
        deflection over its size, and the size.
    """
    tip = np.asarray(vector[rod.tip + 1 : rod.tip + 3])
    if np.iscomplexobj(tip):
        k = int(np.argmax(np.abs(tip)))
        tip = np.real(tip * np.conj(tip[k]) / abs(tip[k]))
    size = float(np.hypot(*tip))
    return tip / size, size


@dataclass(frozen=True)
class RodVibration:
    """One integrated free vibration of the rod and its frequency.

    Attributes
    ----------
    frequency : float
        Angular frequency of the dominant line, dispersion removed (rad/s); NaN unless
        the status is usable.
    measured : float
        The same before the dispersion correction (rad/s).
    dt : float
        Step (s).
    steps : int
        Steps integrated.
    amplitude : float
        ``max |y - mean|`` of the tip record (m).
    mixing, spread : float
        The fit's measure of other lines and the half-period spread (-).
    fit_difference : float
        How far the record defines the frequency (-): the larger relative difference of
        the Blackman-Harris fit that gives ``frequency`` from the Hann-weighted fit of the
        same record (the weak lines it leaves out, :mod:`rotbeam.reference.signal`) and
        from the Blackman-Harris fit of the record's first three quarters (energy
        exchange with other modes makes the dominant line drift).
    cross_ratio : float
        RMS tip motion across the mode's tip direction over that along it (-).
    newton, matrices : int
        Newton iterations and iteration matrices built.
    cpu_time : float
        Process time of the integration (s).
    status, message : str
        A name of :mod:`rotbeam.status` and what happened.
    """

    frequency: float
    measured: float
    dt: float
    steps: int
    amplitude: float
    mixing: float
    spread: float
    fit_difference: float
    cross_ratio: float
    newton: int
    matrices: int
    cpu_time: float
    status: str
    message: str

    @property
    def success(self) -> bool:
        """A usable value (``ok`` or ``mixed``)."""
        return self.status in (STATUS.OK, STATUS.MIXED)


def release_state(
    rod: Rod,
    u_static: np.ndarray,
    mode: np.ndarray,
    tip_deflection: float,
    *,
    omega: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, str, str]:
    """Coordinates and rates at release (module docstring) for a tip deflection (m).

    With the Coriolis forces the linear mode ``X`` is complex: ``u = Re(X e^{i w t})``.
    Scaled so that its tip deflection along the tip direction is real (the tip at a
    turning point at ``t = 0``), it starts at ``u_0 = Re X``, ``v_0 = -w Im X``,
    ``a_0 = -w^2 Re X``, which its equations satisfy as
    ``K u_0 = w^2 M Re X + w G Im X``. The release is the nonlinear counterpart: the blade
    held by a load distributed like that, ``f(u) - C (x_0 + u) - f_ext = lambda
    (M Re X + G Im X / w)``, with the tip deflection from the steady state equal to
    ``tip_deflection`` (Newton on ``(u, lambda)`` from the mode's shape with the axial and
    torsional coordinates in equilibrium), and the rates ``v_0 = -A w Im X``. Released,
    it accelerates as the mode alone: every other mode, and the axial and torsional
    coordinates, start in equilibrium. A real ``mode`` (no Coriolis forces) starts at
    rest; at small deflections the shape is the mode's.

    Parameters
    ----------
    rod : Rod
        The assembled rod.
    u_static : ndarray
        Steady state.
    mode : ndarray
        Mode coordinates (any scaling), real or complex.
    tip_deflection : float
        Tip deflection along the mode's tip direction (m).
    omega : float
        The mode's frequency (rad/s); needed for a complex mode.

    Returns
    -------
    tuple
        ``(u0, v0, status, message)``; status ``ok``, ``not_converged`` or ``failed``.
    """
    from .kernels import band_lu, band_matvec, band_solve

    x = np.asarray(mode)
    direction, size = tip_direction(rod, x)
    tip_value = complex(direction @ x[rod.tip + 1 : rod.tip + 3])
    x = x / tip_value  # tip deflection along the direction: 1, real
    re, im = np.ascontiguousarray(np.real(x)), np.ascontiguousarray(np.imag(x))
    load = np.empty(rod.size)
    band_matvec(rod.mass, re, load)
    rates = np.zeros(rod.size)
    if np.any(im) and omega > 0.0:
        gim = np.empty(rod.size)
        band_matvec(rod.gyro, im, gim)
        load += gim / omega
        rates = -tip_deflection * omega * im
        rates[rod.fixed] = 0.0
    tip = np.zeros(rod.size)
    tip[rod.tip + 1 : rod.tip + 3] = direction
    scale = rod.sections.length
    # start: the mode's transverse shape with the axial and torsional coordinates in
    # equilibrium (a linear mode stretches the blade by the shortening it ignores)
    held = transverse(rod)
    start = u_static.copy()
    start[held] += tip_deflection * re[held]
    u, status, message = rod.static(start, hold=held)
    if status != STATUS.OK:
        return u, rates, status, f"release start: {message}"
    lam = 0.0
    for it in range(MAX_RELEASE_ITERATIONS):
        r = rod.static_residual(u) - lam * load
        band = rod.stiffness_band(u)
        if not band_lu(band):
            return u, rates, STATUS.FAILED, "singular tangent in the release solve"
        y1, y2 = -r, load.copy()
        band_solve(band, y1)
        band_solve(band, y2)
        gap = tip_deflection - float(tip @ (u - u_static))
        dlam = (gap - float(tip @ y1)) / float(tip @ y2)
        du = y1 + dlam * y2
        u += du
        lam += dlam
        if np.max(np.abs(du)) <= 1e-12 * scale:
            return u, rates, STATUS.OK, f"release: {it + 1} Newton iterations"
    return (
        u,
        rates,
        STATUS.NOT_CONVERGED,
        f"release: no convergence in {MAX_RELEASE_ITERATIONS}",
    )


def free_vibration(
    rod: Rod,
    u_static: np.ndarray,
    mode: np.ndarray,
    tip_deflection: float,
    *,
    omega_linear: float,
    periods: float,
    steps_per_period: int,
    rho: float,
    tol: float,
) -> RodVibration:
    """Release the rod in ``mode`` with ``tip_deflection`` (m) and time its vibration.

    Parameters
    ----------
    rod : Rod
        The assembled rod.
    u_static : ndarray
        Steady state.
    mode : ndarray
        The linear mode (coordinates; complex with the Coriolis forces).
    tip_deflection : float
        Initial tip deflection (m), > 0.
    omega_linear : float
        Linear frequency of the mode (rad/s): sizes the step and guides the fit.
    periods : float
        Record length in linear periods.
    steps_per_period : int
        Steps per linear period.
    rho : float
        Spectral radius at infinity of the integrator.
    tol : float
        Newton tolerance relative to the tip deflection (-).

    Returns
    -------
    RodVibration
        Frequency and bookkeeping, with a status (never an exception).
    """
    nan = float("nan")
    u0, v0, status, message = release_state(rod, u_static, mode, tip_deflection, omega=omega_linear)
    if status != STATUS.OK:
        return RodVibration(nan, nan, nan, 0, nan, nan, nan, nan, nan, 0, 0, 0.0, status, message)
    direction, _ = tip_direction(rod, mode)
    across = np.array([-direction[1], direction[0]])
    dt = 2.0 * math.pi / omega_linear / steps_per_period
    steps = int(math.ceil(periods * steps_per_period))
    start = time.process_time()
    record, failed, newton, matrices = integrate(
        rod,
        u0,
        v0,
        dt=dt,
        steps=steps,
        rho=rho,
        tol=tol * tip_deflection,
        output=(np.array([rod.tip + 1, rod.tip + 2]), np.stack([direction, across])),
    )
    cpu = time.process_time() - start
    if failed:
        why = "singular iteration matrix" if failed < 0 else f"Newton failed at step {failed}"
        return RodVibration(
            nan,
            nan,
            dt,
            steps,
            nan,
            nan,
            nan,
            nan,
            nan,
            newton,
            matrices,
            cpu,
            STATUS.FAILED,
            why,
        )
    static_tip = u_static[rod.tip + 1 : rod.tip + 3]
    y = record[:, 0] - float(np.dot(direction, static_tip))
    z = record[:, 1] - float(np.dot(across, static_tip))
    cross = float(np.sqrt(np.mean((z - z.mean()) ** 2) / max(np.mean((y - y.mean()) ** 2), 1e-300)))
    t = dt * np.arange(y.size)
    meas = measure_frequency(t, y, expected=omega_linear, window=FIT_WINDOW)
    if not meas.success:
        return RodVibration(
            nan,
            nan,
            dt,
            steps,
            meas.amplitude,
            meas.mixing,
            meas.spread,
            nan,
            cross,
            newton,
            matrices,
            cpu,
            meas.status,
            meas.message,
        )
    checks = [
        measure_frequency(t, y, expected=meas.omega, window=CHECK_WINDOW),
        measure_frequency(
            t[: 3 * t.size // 4], y[: 3 * t.size // 4], expected=meas.omega, window=FIT_WINDOW
        ),
    ]
    difference = (
        max(abs(c.omega - meas.omega) for c in checks) / meas.omega
        if all(c.success for c in checks)
        else nan
    )
    omega = continuous_frequency(meas.omega, dt, rho)
    return RodVibration(
        omega,
        meas.omega,
        dt,
        steps,
        meas.amplitude,
        meas.mixing,
        meas.spread,
        difference,
        cross,
        newton,
        matrices,
        cpu,
        meas.status,
        f"{steps} steps, {newton} Newton iterations: {meas.message}",
    )
