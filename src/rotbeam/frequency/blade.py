r"""Nonlinear natural frequencies of a real blade at a held rotor speed, in physical units.

The basis is the blade's own linear modes at the held speed
(:func:`rotbeam.coefficients.basis.blade_basis`), so at zero amplitude PM and KM give the
blade's Campbell frequency; CM leaves out the centrifugal stiffening and KPM counts it
twice. With ``q`` = tip deflection / ``L`` and ``Omega = theta_dot / omega_n``:

* single mode: eq. (38) of the mode's coefficients, frequency by the exact period
  integral (:func:`rotbeam.frequency.curves.frequency_ratio`, ``method="exact"``);
* N modes: the held-speed equations of :mod:`rotbeam.models.nmode` on the first ``N``
  basis modes; the frequency of the nonlinear normal mode that continues the linear
  mode, by harmonic balance (:func:`rotbeam.nnm.nnm_backbone`; the tip deflection at
  the orbit's turning point), or, as an independent check (``nmode_method=
  "time_integration"``), released from rest in the linear mode's shape, integrated
  (DOP853) and timed by the tip's zero crossings (not on the NNM, so it differs from
  it by the other modes' share of the motion).

Frequencies are in Hz, speeds in rpm, tip deflections in m.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..coefficients.basis import BladeBasis, blade_basis
from ..errors import InputError
from ..models.single import hub_beam_model
from ..models.variants import variant
from ..modes.fem import Discretisation
from ..modes.rotating import DEFAULT_MODES
from .curves import frequency_ratio

__all__ = ["BladeBackbone", "blade_backbone", "blade_backbones", "nmode_frequency"]

log = logging.getLogger(__name__)

MAX_TIP_FRACTION = 0.5
"""Largest tip deflection accepted, as a fraction of the blade length (the expansions
behind every model are to fourth order in the slopes)."""


@dataclass(frozen=True, eq=False)
class BladeBackbone:
    """Frequency against tip deflection of one model and mode at one held rotor speed.

    Attributes
    ----------
    model, mode : str
        Variant name and mode label ("1st edge").
    rpm : float
        Held rotor speed (rpm).
    length : float
        Blade length (m), for deflections in % of ``L``.
    n_modes : int
        Modes in the model (1: the paper's single-mode model).
    linear_frequency_hz : float or None
        The model's zero-amplitude frequency (Hz); ``None`` if statically unstable.
    blade_frequency_hz : float
        The blade's linear (Campbell) frequency of this mode at ``rpm`` (Hz).
    tip_deflection_m, frequency_hz : ndarray
        Points (m, Hz); frequency NaN exactly where ``status != "ok"``.
    status : tuple of str
        Per point.
    method : str
        ``"period_integral"`` (single mode) or ``"time_integration"`` (N modes).
    """

    model: str
    mode: str
    rpm: float
    length: float
    n_modes: int
    linear_frequency_hz: float | None
    blade_frequency_hz: float
    tip_deflection_m: np.ndarray
    frequency_hz: np.ndarray
    status: tuple[str, ...]
    method: str
    ignored: tuple = field(default=(), repr=False)

    @property
    def tip_deflection_percent(self) -> np.ndarray:
        return 100.0 * self.tip_deflection_m / self.length

    @property
    def ok(self) -> np.ndarray:
        return np.array([s == "ok" for s in self.status], dtype=bool)

    def to_dict(self) -> dict[str, Any]:
        """The JSON payload of ``rotbeam frequency --blade ... --json``."""
        return {
            "model": self.model,
            "mode": self.mode,
            "rpm": self.rpm,
            "n_modes": self.n_modes,
            "method": self.method,
            "linear_frequency_hz": self.linear_frequency_hz,
            "blade_frequency_hz": self.blade_frequency_hz,
            "length_m": self.length,
            "points": [
                {
                    "tip_deflection_m": float(a),
                    "tip_deflection_percent": float(100.0 * a / self.length),
                    "frequency_hz": float(f) if s == "ok" else None,
                    "status": s,
                }
                for a, f, s in zip(self.tip_deflection_m, self.frequency_hz, self.status)
            ],
            "ignored": [item.to_dict() for item in self.ignored],
        }

    def header(self) -> list[str]:
        return ["tip_deflection_m", "tip_deflection_percent", "frequency_hz", "status"]

    def rows(self) -> list[list]:
        return [
            [float(a), float(100.0 * a / self.length), float(f) if s == "ok" else "", s]
            for a, f, s in zip(self.tip_deflection_m, self.frequency_hz, self.status)
        ]


def _deflections(basis: BladeBasis, tip_deflection_m) -> np.ndarray:
    a = np.atleast_1d(np.asarray(tip_deflection_m, dtype=float))
    top = MAX_TIP_FRACTION * basis.blade.length
    for x in a:
        v.real("tip_deflection", float(x), minimum=0.0, strict=False, maximum=top, unit="m")
    return a


def basis_at(
    blade: Blade | BladeBasis, rpm: float, n_modes: int, discretisation: Discretisation
) -> BladeBasis:
    if isinstance(blade, BladeBasis):
        if abs(blade.rpm - rpm) > 1e-12 * max(1.0, rpm):
            raise InputError(
                f"rpm: the basis holds the modes at {blade.rpm:g} rpm, got {rpm:g} "
                "(build the basis at the held speed)"
            )
        return blade
    return blade_basis(blade, rpm, n_modes=n_modes, discretisation=discretisation)


def blade_backbone(
    blade: Blade | BladeBasis,
    model: str = "KM",
    mode: int | str = 1,
    rpm: float = 0.0,
    tip_deflection_m: Sequence[float] | np.ndarray | float = 0.0,
    *,
    n_modes: int = 1,
    basis_modes: int = DEFAULT_MODES,
    nmode_method: str = "nnm",
    discretisation: Discretisation = Discretisation(),
) -> BladeBackbone:
    """Nonlinear frequency (Hz) of ``model``'s ``mode`` against tip deflection (m).

    Parameters
    ----------
    blade : Blade or BladeBasis
        The blade, or its basis already built at ``rpm``.
    model : {"CM", "PM", "KM", "KPM"}
    mode : int or str
        A label of ``rotbeam campbell`` ("1st edge") or a 1-based number.
    rpm : float
        Held rotor speed (rpm), >= 0.
    tip_deflection_m : array_like
        Tip deflections (m), 0 .. ``MAX_TIP_FRACTION L``.
    n_modes : int
        1: the single-mode model and its exact period integral; > 1: the first
        ``n_modes`` basis modes (the mode must be among them).
    basis_modes : int
        Modes in the basis when ``blade`` is a :class:`Blade`.
    nmode_method : {"nnm", "time_integration"}
        N-mode frequency: the NNM by harmonic balance, or a free vibration timed.
    discretisation : Discretisation
        Finite-element mesh when ``blade`` is a :class:`Blade`.

    Returns
    -------
    BladeBackbone
        Points with a status each; ``method`` says which way they were computed.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> bb = blade_backbone(TABLE2, "PM", "1st edge", 0.0, [0.0], basis_modes=2)
    >>> round(float(bb.frequency_hz[0]), 3)  # 3.51602^2 (75 / (1.35 0.4^4))^0.5 / 2 pi
    26.068
    """
    rpm = v.real("rpm", rpm, minimum=0.0, strict=False)
    var = variant(model)
    basis = basis_at(blade, rpm, max(basis_modes, n_modes), discretisation)
    i = basis.index(mode)
    label = basis.labels[i - 1]
    n_modes = v.integer("n_modes", n_modes, minimum=1, maximum=len(basis.labels))
    if i > n_modes and n_modes > 1:
        raise InputError(f"n_modes: must include mode {label!r} (>= {i}), got {n_modes}")
    amps = _deflections(basis, tip_deflection_m)
    L = basis.blade.length
    hub = hub_beam_model(var, i, basis)
    scales = hub.scales  # rpm, Hz and metres <-> the model's ratios, converted once here
    speed = scales.speed_ratio(rpm)
    eq = hub.constant_speed(speed)
    linear = scales.hz(math.sqrt(eq.k1)) if eq.k1 > 0 else None
    blade_hz = float(basis.modes.frequencies_hz[i - 1]) if basis.modes is not None else float("nan")
    if n_modes == 1:
        res = frequency_ratio(eq, scales.amplitude(amps), method="exact")
        freq = scales.hz(res.frequency_ratio)
        status = tuple(str(s) for s in res.status)
        method = "period_integral"
    elif nmode_method == "nnm":
        freq, status = _nnm(basis, var.name, i, n_modes, speed, scales.amplitude(amps))
        freq = scales.hz(freq)
        method = "nnm_harmonic_balance"
    elif nmode_method == "time_integration":
        pts = [nmode_frequency(basis, var.name, i, rpm, a, n_modes=n_modes) for a in amps]
        freq = np.array([p[0] for p in pts])
        status = tuple(p[1] for p in pts)
        method = "time_integration"
    else:
        raise InputError(f"nmode_method: must be 'nnm' or 'time_integration', got {nmode_method!r}")
    ignored = basis.modes.ignored if basis.modes is not None else ()
    return BladeBackbone(
        var.name, label, rpm, L, n_modes, linear, blade_hz, amps, freq, status, method, ignored
    )


def blade_backbones(
    blade: Blade | BladeBasis,
    models: Sequence[str] = ("CM", "PM", "KM", "KPM"),
    modes: Sequence[int | str] = (1,),
    rpm: float = 0.0,
    tip_deflection_m: Sequence[float] | np.ndarray = (0.0,),
    *,
    n_modes: int = 1,
    basis_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
) -> list[BladeBackbone]:
    """:func:`blade_backbone` for every model and mode on one basis (built once)."""
    basis = basis_at(blade, float(rpm), max(basis_modes, n_modes), discretisation)
    return [
        blade_backbone(basis, m, mode, rpm, tip_deflection_m, n_modes=n_modes)
        for mode in modes
        for m in models
    ]


def _nnm(
    basis: BladeBasis, model: str, mode: int, n_modes: int, speed_ratio: float, amps
) -> tuple[np.ndarray, tuple[str, ...]]:
    """Frequency ratio and status per amplitude of the NNM continuing basis mode ``mode``."""
    from ..nnm import nnm_backbone

    r = nnm_backbone(model, mode, n_modes, speed_ratio, amps, beam=basis, stability=False)
    if r.status == "statically_unstable":
        return np.full(len(amps), np.nan), ("statically_unstable",) * len(amps)
    done = np.asarray(r.converged, dtype=bool)
    # the continuation keeps every converged point; the rest stopped it ("failed")
    status = tuple("ok" if d else "not_converged" for d in done)
    return np.where(done, r.frequency_ratio, np.nan), status


def nmode_frequency(
    basis: BladeBasis,
    model: str,
    mode: int,
    rpm: float,
    tip_deflection_m: float,
    *,
    n_modes: int,
    periods: int = 6,
    rtol: float = 1e-9,
) -> tuple[float, str]:
    """Frequency (Hz) and status of the N-mode held-speed model released from rest.

    The initial shape is the model's own linear mode that is mostly basis mode ``mode``
    (for PM and KM that is the basis mode itself: the basis holds the blade's modes at
    ``rpm``), scaled to the tip deflection; the signal is the tip displacement along
    that shape's tip direction. The frequency is ``(k - 1) / (2 (t_k - t_1))`` over its
    ``k`` zero crossings in ``periods`` linear periods (times from the dense output).
    Statuses: ``"ok"``, ``"statically_unstable"`` (a linear mode with ``omega^2 <= 0``),
    ``"failed"`` (the integrator stopped), ``"not_converged"`` (too few crossings).
    """
    from scipy.integrate import solve_ivp
    from scipy.linalg import eigh

    from ..models.nmode import multimode_model
    from ..response.timeint import polynomial_rhs  # Numba: loaded only for N-mode models

    m = multimode_model(model, n_modes, basis)
    scales = m.scales(1)  # speeds, time t* and frequencies in basis mode 1's omega_n
    system = m.held_speed(scales.speed_ratio(rpm))
    vals, vecs = eigh(system.K, system.M0)
    if vals[0] <= 0.0:
        return float("nan"), "statically_unstable"
    j = mode - 1
    k = int(np.argmax(np.abs(vecs[j, :])))
    mu = math.sqrt(vals[k])  # omega / omega_n of the linear mode
    a = scales.amplitude(tip_deflection_m)
    if a == 0.0:
        return scales.hz(mu), "ok"
    tips = basis.shapes.full(np.array([1.0]), 0)[:n_modes, :, 0]  # (mode, 2): w, v at tip
    shape = vecs[:, k]
    tip = shape @ tips
    shape = shape * (a / float(np.hypot(*tip)))
    direction = tip / float(np.hypot(*tip))
    along = tips @ direction  # tip displacement along the shape's direction per coordinate
    x0 = np.concatenate([shape, np.zeros(n_modes)])
    t_end = periods * 2.0 * math.pi / mu

    def crossing(_t: float, y: np.ndarray) -> float:
        return float(y[:n_modes] @ along)

    sol = solve_ivp(
        polynomial_rhs(system),
        (0.0, t_end),
        x0,
        method="DOP853",
        rtol=rtol,
        atol=1e-12 * a,
        events=crossing,
    )
    if sol.status < 0:
        log.info("N-mode integration failed: %s", sol.message)
        return float("nan"), "failed"
    times = sol.t_events[0]
    if times.size < 3:
        return float("nan"), "not_converged"
    return scales.hz(math.pi * (times.size - 1) / (times[-1] - times[0])), "ok"
