r"""NNM backbones of the N-mode held-speed models by harmonic balance.

A nonlinear normal mode (Peeters et al. 2009, MSSP 23:195-216) is a family of periodic
orbits of the undamped, unforced system continuing a linear mode. Each orbit is the
HB series of :mod:`rotbeam.response.hbcore` with every harmonic ``0..H`` (cosine and
sine: the gyroscopic and velocity-quadratic terms of the rotating beam break the
time-reversal symmetry that would allow a cosine-only series), fixed by

* the phase condition: the tip velocity is zero at ``theta = 0`` (a turning point), and
* the amplitude condition: the tip deflection there, :math:`\sum_i q_i(0)`, equals ``A``.

An autonomous conservative system has a one-parameter family of orbits per energy, so
the HB equations alone are singular; as in NLvib, an artificial damping term
:math:`\gamma M^0\dot q` is added with ``gamma`` as an unknown. Multiplying by
:math:`\dot q` and integrating over a period shows :math:`\gamma = 0` on every solution,
and the extended system is regular. The amplitudes are reached by natural continuation
in ``A`` (secant predictor, step halving on failure, capped).
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..errors import InputError
from ..models.equations import PolynomialSystem
from ..models.nmode import multimode_model
from ..response import hbcore
from ..response.harmonic import HarmonicBasis, harmonic_basis
from ..status import STATICALLY_UNSTABLE
from .resonance import branch_points, partner_frequencies
from .results import NNMResult

__all__ = ["DEFAULT_HARMONICS", "STABILITY_TOLERANCE", "nnm_backbone", "solve_orbit"]

log = logging.getLogger(__name__)

DEFAULT_HARMONICS = 9
"""Highest harmonic of the NNM series (the frequency converges geometrically in H)."""
STABILITY_TOLERANCE = 1e-6
"""An orbit is unstable when a Floquet multiplier's modulus exceeds ``1 + this``."""
NEWTON_TOLERANCE = 1e-12
_MAX_ITERATIONS = 30
_MAX_HALVINGS = 12


def extended_system(system: PolynomialSystem, basis, amplitude: float):
    """``y = [x, w, gamma] -> (F, dF/dy)``: HB + phase + amplitude conditions."""
    n, nb = system.n_dof, basis.size
    phase_row = np.tile(basis.d1[0], n)
    amp_row = np.tile(basis.value[0], n)

    def fun(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R, J = hbcore.residual(system, basis, y[: n * nb], y[n * nb], gamma=y[n * nb + 1])
        F = np.concatenate([R, [phase_row @ y[: n * nb], amp_row @ y[: n * nb] - amplitude]])
        Jf = np.zeros((F.size, y.size))
        Jf[: R.size] = J
        Jf[R.size, : n * nb] = phase_row
        Jf[R.size + 1, : n * nb] = amp_row
        return F, Jf

    return fun


def solve_orbit(
    system: PolynomialSystem,
    basis: HarmonicBasis,
    amplitude: float,
    guess: np.ndarray,
    *,
    tolerance: float = NEWTON_TOLERANCE,
    max_iterations: int = _MAX_ITERATIONS,
) -> tuple[np.ndarray, float, bool]:
    """One NNM orbit of tip amplitude ``A`` by Newton from ``guess = [x, w, gamma]``.

    Parameters
    ----------
    system : PolynomialSystem
        The N-DOF held-speed equations.
    basis : HarmonicBasis
        Retained harmonics.
    amplitude : float
        Tip deflection / l at the turning point (-).
    guess : ndarray
        Start ``[x, w, gamma]``: Fourier coefficients, frequency over omega_{n,mode}
        and the phase-condition multiplier.
    tolerance : float
        Newton tolerance on the residual and the update.
    max_iterations : int
        Newton cap.

    Returns
    -------
    y : ndarray
        The solution ``[x, w, gamma]``.
    residual : float
        Max-norm of the HB residual.
    converged : bool
        Whether Newton met the tolerance.
    """
    y, _, res, _, ok = hbcore.newton(
        extended_system(system, basis, amplitude),
        guess,
        tolerance=tolerance,
        max_iterations=max_iterations,
    )
    return y, res, ok


def nnm_system(
    model: str,
    mode: int,
    n_modes: int,
    speed_ratio: float,
    *,
    beam: Blade | None = None,
    system: PolynomialSystem | None = None,
) -> tuple[PolynomialSystem, dict[str, Any]]:
    """The held-speed system an NNM is solved on, and the labels of its result.

    Parameters
    ----------
    model : str
        Variant name; only a label when ``system`` is given.
    mode : int
        Linear mode the NNM continues; its nonrotating frequency measures the speed.
    n_modes : int
        Cantilever modes in the basis.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    beam : Blade, optional
        Beam and hub; default the paper's Table 2.
    system : PolynomialSystem, optional
        Solve this system instead of the model.

    Returns
    -------
    system : PolynomialSystem
        The N-DOF held-speed equations.
    meta : dict
        ``model``, ``mode``, ``n_modes`` (the system's DOFs) and ``speed_ratio``: the
        fields of :class:`NNMResult` that name what was solved.
    """
    sys_ = (
        system
        if system is not None
        else multimode_model(model, n_modes, TABLE2 if beam is None else beam).held_speed(
            speed_ratio, mode=mode
        )
    )
    meta: dict[str, Any] = dict(
        model=str(model).upper(), mode=mode, n_modes=sys_.n_dof, speed_ratio=float(speed_ratio)
    )
    return sys_, meta


def no_nnm(system: PolynomialSystem, basis: HarmonicBasis, meta: dict) -> NNMResult | None:
    """The empty result when no NNM exists (straight beam statically unstable), else None.

    Parameters
    ----------
    system : PolynomialSystem
        The held-speed equations.
    basis : HarmonicBasis
        Retained harmonics.
    meta : dict
        The result's labels (:func:`nnm_system`).

    Returns
    -------
    NNMResult or None
        A result without points, status ``"statically_unstable"``, when an eigenvalue of
        the linearised system is not positive; ``None`` when the NNM can be computed.
    """
    if np.min(system.linear_eigenvalues()) <= 1e-10:
        w_lin, _ = system.linear_modes()
        return NNMResult.empty(
            **meta,
            harmonics=basis.harmonics,
            linear=w_lin,
            status=STATICALLY_UNSTABLE,
            message="straight configuration statically unstable at this speed: no NNM",
        )
    return None


def _parse_amplitudes(amplitudes) -> np.ndarray:
    a = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a < 0):
        raise InputError("amplitudes: need finite values >= 0 (tip deflection / l)")
    if np.any(a > 1.0):
        raise InputError(f"amplitudes: must be <= 1 (tip deflection / l), got {a.max():g}")
    return a


@hbcore.with_serial_blas
def nnm_backbone(
    model: str,
    mode: int,
    n_modes: int,
    speed_ratio: float,
    amplitudes: ArrayLike,
    *,
    harmonics: int = DEFAULT_HARMONICS,
    stability: bool = True,
    stability_tolerance: float = STABILITY_TOLERANCE,
    beam: Blade | None = None,
    system: PolynomialSystem | None = None,
) -> NNMResult:
    """Backbone of NNM ``mode`` of the ``n_modes`` model at held speed, by HB.

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"}
    mode : int
        Linear mode the NNM continues (``1..n_modes``); its nonrotating frequency
        ``omega_{n,mode}`` measures the speed and the frequency.
    n_modes : int
        Cantilever modes in the basis.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    amplitudes : array_like
        Tip deflection / l at the orbit's turning point (``0 <= A <= 1``); any order.
    harmonics : int, keyword-only
        Highest harmonic ``H``.
    stability : bool
        Compute Floquet multipliers (needed for ``stable`` and the branch points).
    stability_tolerance : float
        Unstable when ``max |mu| > 1 + stability_tolerance``.
    beam : Blade, optional
        Beam and hub; default the paper's Table 2.
    system : PolynomialSystem, optional
        Solve this system instead of the model (``model`` etc. then only label it).

    Returns
    -------
    NNMResult
        Status ``"ok"``, ``"statically_unstable"`` (straight beam statically unstable: no NNM),
        or ``"failed"`` (continuation stopped; every converged point is kept).
    """
    n_modes = _validate.integer("n_modes", n_modes, minimum=1, maximum=40)
    mode = _validate.integer("mode", mode, minimum=1, maximum=n_modes)
    amps = _parse_amplitudes(amplitudes)
    basis = harmonic_basis(harmonics)
    sys_, meta = nnm_system(model, mode, n_modes, speed_ratio, beam=beam, system=system)
    unstable = no_nnm(sys_, basis, meta)
    if unstable is not None:
        return unstable
    n, nb = sys_.n_dof, basis.size
    w_lin, shapes = sys_.linear_modes()
    order = np.argsort(amps, kind="stable")
    y_sol = np.full((amps.size, n * nb + 2), np.nan)
    residuals = np.full(amps.size, np.nan)
    i_cos = basis.index(1, "cos")
    x_lin = np.zeros((n, nb))
    x_lin[:, i_cos] = shapes[:, mode - 1]
    w0 = float(w_lin[mode - 1])
    history: list[tuple[float, np.ndarray]] = [
        (0.0, np.concatenate([0 * x_lin.ravel(), [w0, 0.0]]))
    ]
    lin_dir = np.concatenate([x_lin.ravel(), [0.0, 0.0]])
    status, message = "ok", f"{amps.size} amplitudes converged"
    for idx in order:
        A = float(amps[idx])
        if A == 0.0:
            y_sol[idx] = history[-1][1]
            residuals[idx] = 0.0
            continue
        ok = _march(sys_, basis, A, history, lin_dir)
        if not ok:
            status = "failed"
            message = (
                f"continuation failed between A = {history[-1][0]:.6g} and A = {A:.6g} "
                f"(Newton did not converge after {_MAX_HALVINGS} step halvings); "
                f"{int(np.sum(np.isfinite(residuals)))} points kept"
            )
            log.warning(message)
            break
        y_sol[idx] = history[-1][1]
        residuals[idx] = float(np.max(np.abs(extended_system(sys_, basis, A)(history[-1][1])[0])))
        del history[:-2]
    done = np.isfinite(residuals)
    return assemble(
        sys_, basis, meta, amps, y_sol, residuals, done, stability, stability_tolerance,
        status, message,
    )  # fmt: skip


def assemble(
    sys_: PolynomialSystem,
    basis,
    meta: dict,
    amps: np.ndarray,
    y_sol: np.ndarray,
    residuals: np.ndarray,
    done: np.ndarray,
    stability: bool,
    stability_tolerance: float,
    status: str,
    message: str,
    order: np.ndarray | None = None,
) -> NNMResult:
    """Multipliers, energy, shapes, partners and branch points of solved orbits.

    ``y_sol`` ``(P, N nb + 2)`` holds ``[x, w, gamma]``; ``order`` the points' order
    along the branch (default: by amplitude), used to follow the partner frequencies.
    """
    n, nb = sys_.n_dof, basis.size
    mode = meta["mode"]
    w_lin, _ = sys_.linear_modes()
    w0 = float(w_lin[mode - 1])
    X = y_sol[:, : n * nb]
    w = y_sol[:, n * nb]
    mu = np.full((amps.size, 2 * n), np.nan + 0j)
    if stability and done.any():
        trivial = done & ~np.any(np.nan_to_num(X) != 0.0, axis=1)  # the linear limit
        orbit = done & ~trivial
        if orbit.any():
            mu[orbit] = hbcore.multipliers(sys_, basis, X[orbit], w[orbit])
        mu[trivial] = np.exp(2j * np.pi * np.concatenate([w_lin, -w_lin]) / w0)
    energy = np.full(amps.size, np.nan)
    shape0 = np.full((amps.size, n), np.nan)
    for i in np.flatnonzero(done):
        Xi = X[i].reshape(n, nb)
        q0 = Xi @ basis.value[0]
        p0 = w[i] * (Xi @ basis.d1[0])
        energy[i] = float(sys_.energy(q0, p0))
        shape0[i] = q0
    stable = partners = None
    if stability:
        partners, modulus = partner_frequencies(amps, w, mu, w_lin, mode, done, order=order)
        stable = modulus <= 1.0 + stability_tolerance
    bps = branch_points(amps, w, partners, mode, done, order=order) if partners is not None else ()
    return NNMResult(
        **meta,
        harmonics=basis.harmonics,
        amplitude=amps,
        frequency_ratio=np.where(done, w, np.nan),
        energy=energy,
        stable=stable,
        multipliers=mu,
        partner_frequency=partners,
        coefficients=X,
        turning_shape=shape0,
        residual=residuals,
        converged=done,
        linear=w_lin,
        branch_points=tuple(bps),
        status=status,
        message=message,
    )


def _march(sys_, basis, target: float, history: list, lin_dir: np.ndarray) -> bool:
    """Advance ``history`` (list of ``(A, y)``) to amplitude ``target``; False on failure."""
    a_prev, y_prev = history[-1]
    step = target - a_prev
    reached = a_prev
    halvings = 0
    while reached < target * (1.0 - 1e-14):
        a_next = min(target, reached + step)
        if len(history) >= 2:
            (a1, y1), (a2, y2) = history[-2], history[-1]
            guess = y2 + (y2 - y1) * (a_next - a2) / (a2 - a1)
        else:  # from the linear mode: scale the shape
            guess = history[-1][1] + lin_dir * (a_next - history[-1][0])
        y, _, ok = solve_orbit(sys_, basis, a_next, guess)
        if ok and abs(y[-1]) < 1e-8 * max(1.0, abs(y[-2])) + 1e-10:
            history.append((a_next, y))
            reached = a_next
            continue
        halvings += 1
        if halvings > _MAX_HALVINGS:
            return False
        step *= 0.5
    return True


def linear_limit(system: PolynomialSystem, mode: int) -> float:
    """Linear frequency of ``mode`` (the ``A -> 0`` limit of the backbone)."""
    lam = system.linear_eigenvalues()
    return math.sqrt(lam[mode - 1]) if lam[mode - 1] > 0 else float("nan")
