r"""Harmonic balance of the reduced equation (38)/(40): residual and exact Jacobian.

The periodic response in the stretched time :math:`\tau = w t^*` is the truncated series

.. math:: q(\tau) = a_0 + \sum_{k=1}^{H} (a_k \cos k\tau + b_k \sin k\tau),

and the equation balanced is eq. (40) with optional viscous damping,

.. math::
    w^2\left[(1 + \varepsilon_3 q^2) q_{\tau\tau} + \varepsilon_3 q q_\tau^2\right]
    + 2\zeta w q_\tau + k_1 q + k_3 q^3 = F \sin\tau .

**Why AFT with** :math:`N \ge 4H+1` **samples is exact.** Every term is a polynomial
of degree at most 3 in :math:`(q, q_\tau, q_{\tau\tau})`, so the time-domain residual
contains harmonics up to :math:`3H`. Sampling it at :math:`N` equispaced points aliases
harmonic :math:`j` onto :math:`j \bmod N`; a harmonic :math:`|j| \le 3H` can land on a
retained one :math:`|k| \le H` only if :math:`N \le 4H`. With :math:`N = 4H+1` samples the
discrete projection equals the Galerkin (continuous) projection to round-off, and the
Jacobian — built by differentiating the sampled residual, itself a degree-3 polynomial
times one basis function — is exact too. AFT is preferred to an analytic convolution
because it is short, works for any harmonic set (all, odd only, cosine only) with the
same code, and costs three small dense products per evaluation: for ``H = 5`` the
matrices are 21 x 11, cheaper than an FFT call.

The unknown vector orders its entries ``[a_0, a_1, b_1, a_2, b_2, ...]`` (entries a
harmonic set leaves out are simply absent); this is also pyHarm's ordering.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from .. import _validate
from ..errors import InputError
from ..models.single import ConstantSpeedEquation

__all__ = [
    "MAX_HARMONICS",
    "HarmonicBasis",
    "amplitude",
    "evaluate",
    "forced_residual",
    "free_residual",
    "harmonic_basis",
    "hb1_frequency",
]

# Highest harmonic a basis accepts (the library and every CLI command use this one cap);
# its AFT matrices grow as H^2 and the cubic eq. (38) converges with far fewer harmonics.
MAX_HARMONICS = 200


@dataclass(frozen=True)
class HarmonicBasis:
    """A set of retained harmonics and its AFT matrices (built by :func:`harmonic_basis`).

    Parameters
    ----------
    harmonics : int
        Highest harmonic ``H``.
    odd_only : bool
        Only odd harmonics (no constant term) are retained.
    cosine_only : bool
        Only the constant and cosine terms (free vibration with the phase fixed).
    orders, kinds : numpy.ndarray
        Harmonic number and kind (0 constant, 1 cosine, 2 sine) of each unknown.
    samples : int
        Number of time samples ``N = 4 H + 1`` per period (exact, see module notes).
    value, d1, d2 : numpy.ndarray
        ``(N, n)`` matrices: ``q``, ``dq/dtau`` and ``d2q/dtau2`` at the samples per
        unit coefficient.
    project : numpy.ndarray
        ``(n, N)`` projection of samples onto the coefficients.
    """

    harmonics: int
    odd_only: bool
    cosine_only: bool
    orders: np.ndarray = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    samples: int
    value: np.ndarray = field(repr=False)
    d1: np.ndarray = field(repr=False)
    d2: np.ndarray = field(repr=False)
    project: np.ndarray = field(repr=False)

    @property
    def size(self) -> int:
        """Number of unknown Fourier coefficients."""
        return int(self.orders.size)

    def index(self, order: int, kind: str) -> int | None:
        """Position of one Fourier term among the unknowns.

        Parameters
        ----------
        order : int
            Harmonic number.
        kind : {"const", "cos", "sin"}
            Kind of term.

        Returns
        -------
        int or None
            Its index in the coefficient vector, ``None`` if not retained.
        """
        code = {"const": 0, "cos": 1, "sin": 2}[kind]
        hit = np.flatnonzero((self.orders == order) & (self.kinds == code))
        return int(hit[0]) if hit.size else None

    @functools.cached_property
    def _dense(self) -> tuple[np.ndarray, np.ndarray]:
        """``32 (H + 1)`` equispaced phases and the basis there (:func:`amplitude`)."""
        m = 32 * (self.harmonics + 1)
        tau = 2.0 * np.pi * np.arange(m) / m
        return tau, self.matrices_at(tau)[0]

    def matrices_at(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The basis and its derivatives at arbitrary phases.

        Parameters
        ----------
        tau : ndarray
            Phases ``tau = w t*`` (rad).

        Returns
        -------
        tuple of ndarray
            ``(value, d/dtau, d2/dtau2)`` matrices of shape ``(len(tau), n)``.
        """
        return _matrices(np.asarray(tau, dtype=float), self.orders, self.kinds)


def _matrices(tau: np.ndarray, orders: np.ndarray, kinds: np.ndarray):
    arg = np.outer(tau, orders)
    c, s = np.cos(arg), np.sin(arg)
    k = orders[None, :].astype(float)
    is_c, is_s, is_0 = kinds == 1, kinds == 2, kinds == 0
    value = np.where(is_c, c, np.where(is_s, s, 1.0))
    d1 = np.where(is_c, -k * s, np.where(is_s, k * c, 0.0))
    d2 = np.where(is_0, 0.0, -(k * k) * value)
    return value, d1, d2


def harmonic_basis(
    harmonics: int, *, odd_only: bool = False, cosine_only: bool = False
) -> HarmonicBasis:
    """Build the retained harmonic set and its exact AFT matrices.

    Parameters
    ----------
    harmonics : int
        Highest harmonic ``1 <= H <= MAX_HARMONICS`` (200).
    odd_only : bool
        Keep only odd harmonics. The reduced equation is odd in ``q`` so its symmetric
        solutions have only odd harmonics, but this is an *option*, never assumed:
        the default keeps all harmonics including the constant term, so symmetry
        breaking would show.
    cosine_only : bool
        Keep only the constant and cosine terms (free vibration, ``q'(0) = 0``).

    Returns
    -------
    HarmonicBasis
        The retained terms and their AFT matrices on ``4 H + 1`` samples.
    """
    H = _validate.integer("harmonics", harmonics, minimum=1, maximum=MAX_HARMONICS)
    orders, kinds = [], []
    if not odd_only:
        orders.append(0)
        kinds.append(0)
    for k in range(1, H + 1):
        if odd_only and k % 2 == 0:
            continue
        orders.append(k)
        kinds.append(1)
        if not cosine_only:
            orders.append(k)
            kinds.append(2)
    o, kd = np.array(orders, dtype=int), np.array(kinds, dtype=int)
    n_samples = 4 * H + 1
    tau = 2.0 * np.pi * np.arange(n_samples) / n_samples
    value, d1, d2 = _matrices(tau, o, kd)
    weight = np.where(kd == 0, 1.0, 2.0) / n_samples
    project = weight[:, None] * value.T
    return HarmonicBasis(
        H, bool(odd_only), bool(cosine_only), o, kd, n_samples, value, d1, d2, project
    )


def forced_residual(
    equation: ConstantSpeedEquation,
    basis: HarmonicBasis,
    x: np.ndarray,
    w: float,
    *,
    force: float,
    damping: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""HB residual of eq. (40) with damping, and its exact derivatives.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Supplies ``eps3``, ``k1``, ``k3`` (eqs. 38-39).
    basis : HarmonicBasis
        Retained harmonics (must include the ``sin tau`` term).
    x : numpy.ndarray
        Fourier coefficients of ``q`` (dimensionless tip deflection / l).
    w : float
        Excitation frequency over the mode's nonrotating frequency omega_n.
    force, damping : float
        ``F`` and ``zeta`` (dimensionless, time ``t* = omega_n t``).

    Returns
    -------
    R, R_x, R_w : numpy.ndarray
        Residual ``(n,)``, its Jacobian ``(n, n)`` and its frequency derivative ``(n,)``.
    """
    e3, k1, k3 = equation.eps3, equation.k1, equation.k3
    q, q1, q2 = basis.value @ x, basis.d1 @ x, basis.d2 @ x
    mass = 1.0 + e3 * q * q
    inertia = mass * q2 + e3 * q * q1 * q1
    w2 = w * w
    r = w2 * inertia + 2.0 * damping * w * q1 + k1 * q + k3 * q**3
    P = basis.project
    R = P @ r
    if force != 0.0:
        i_sin = basis.index(1, "sin")
        if i_sin is None:
            raise InputError("harmonics: the forced balance needs sin(tau) in the harmonic set")
        R[i_sin] -= force
    g0 = w2 * e3 * (2.0 * q * q2 + q1 * q1) + k1 + 3.0 * k3 * q * q
    g1 = 2.0 * w2 * e3 * q * q1 + 2.0 * damping * w
    g2 = w2 * mass
    R_x = P @ (g0[:, None] * basis.value + g1[:, None] * basis.d1 + g2[:, None] * basis.d2)
    R_w = P @ (2.0 * w * inertia + 2.0 * damping * q1)
    return R, R_x, R_w


def free_residual(
    equation: ConstantSpeedEquation, basis: HarmonicBasis, x: np.ndarray, w: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """HB residual of the free, undamped eq. (38) and its exact derivatives (see above)."""
    return forced_residual(equation, basis, x, w, force=0.0, damping=0.0)


def evaluate(
    basis: HarmonicBasis, coefficients: np.ndarray, tau: np.ndarray, derivative: int = 0
) -> np.ndarray:
    """``q`` (or its ``derivative``-th tau-derivative) at phases ``tau``.

    ``coefficients`` is ``(n,)`` or ``(P, n)``; the result is ``(len(tau),)`` or
    ``(P, len(tau))``.
    """
    mats = basis.matrices_at(np.atleast_1d(tau))
    return np.asarray(coefficients) @ mats[derivative].T


def amplitude(basis: HarmonicBasis, coefficients: np.ndarray) -> np.ndarray:
    """``max |q(tau)|`` over a period, to round-off, for one or many coefficient vectors.

    A dense sample locates the maximum; four Newton steps on ``q'(tau) = 0`` refine it.
    """
    X = np.atleast_2d(np.asarray(coefficients, dtype=float))
    tau, V = basis._dense
    samples = X @ V.T
    i = np.argmax(np.abs(samples), axis=1)
    t = tau[i]
    for _ in range(4):
        v, d1, d2 = basis.matrices_at(t)
        g1 = np.einsum("pn,pn->p", X, d1)
        g2 = np.einsum("pn,pn->p", X, d2)
        safe = np.where(np.abs(g2) > 0.0, g2, 1.0)
        t = t - np.where(np.abs(g2) > 0.0, g1 / safe, 0.0)
    v, _, _ = basis.matrices_at(t)
    refined = np.abs(np.einsum("pn,pn->p", X, v))
    out = np.maximum(refined, np.abs(samples[np.arange(X.shape[0]), i]))
    return out if np.ndim(coefficients) > 1 else out[0]


def hb1_frequency(k1, k3, eps3, a):
    """Single-term harmonic balance of eq. (38): ``sqrt((k1 + 3 k3 A^2/4) / (1 + eps3 A^2/2))``.

    The balance of ``q = A cos(w t)`` projected on ``cos(w t)``; ``omega / omega_n``
    (-) for ``k1, k3, eps3`` of :class:`rotbeam.ConstantSpeedEquation` and amplitude
    ``a`` (-). The one closed form both the backbone's start
    (:func:`rotbeam.response.backbone_hb`) and the ``hb1`` approximation of
    :mod:`rotbeam.frequency` use.
    """
    return np.sqrt((k1 + 0.75 * k3 * a * a) / (1.0 + 0.5 * eps3 * a * a))
