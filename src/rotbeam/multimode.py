r"""N assumed modes: tensor coefficients, the held-speed equations and their linear modes.

With :math:`v = l\sum_i \phi_i(\zeta) q_i` and the shortening
:math:`u/l = \tfrac12 q_iq_jG_{ij} + \tfrac18 q_iq_jq_kq_lH_{ijkl}`,
:math:`G_{ij}(\zeta) = \int_0^\zeta\phi_i'\phi_j'`,
:math:`H_{ijkl}(\zeta) = \int_0^\zeta\phi_i'\phi_j'\phi_k'\phi_l'`, the single-mode
Lagrangian of :mod:`rotbeam.models` becomes (units ``m_b l^2/2``, summation)

.. math::
    L = a(q)\dot\theta^2 + \dot\theta\, b_i(q)\dot q_i + \dot q_i M_{ik}(q)\dot q_k - V(q),

    a = \beta_1 + C^{(2)}_{ij}q_iq_j + C^{(4)}_{ijkl}q_iq_jq_kq_l,\quad
    C^{(2)} = \beta_2 - \beta_7 - \beta_9,\quad C^{(4)} = \beta_{10} - \beta_8 - \beta_{11},

    b_i = \beta_{3,i} + \beta_{12,ijk}q_jq_k,\quad
    M_{ik} = \beta_{4,ik} + \beta_{13,ijkl}q_jq_l,\quad
    V = \beta^2(\beta_{5,ij}q_iq_j + \beta_{6,ijkl}q_iq_jq_kq_l),

each tensor named after the beta it generalises (``TENSOR_INTEGRANDS``), so a
variant of Table 1 zeroes the same names here as in the single-mode model:

==========  ==============================================
beta2_ij    int phi_i phi_j
beta3_i     2 int phi_i (zeta + delta)
beta4_ij    int phi_i phi_j
beta5_ij    int phi_i'' phi_j''
beta6_ijkl  int phi_i' phi_j' phi_k'' phi_l''   (symmetrised)
beta7_ij    int phi_i' phi_j' F
beta8_ijkl  1/4 int phi_i' phi_j' phi_k' phi_l' F
beta9_ij    int (zeta + delta) G_ij
beta10_ijkl 1/4 int G_ij G_kl                   (symmetrised)
beta11_ijkl 1/4 int (zeta + delta) H_ijkl
beta12_ijk  2 int G_ij phi_k - int phi_i G_jk   (symmetrised in j, k)
beta13_ijkl int G_ij G_kl                       (velocity indices i, k)
==========  ==============================================

``beta12`` comes from ``2 theta_dot (u_dot v - v_dot u)``; for N = 1 every tensor
equals its beta (``tests/test_multimode.py``). At held speed
``theta_dot = lambda beta`` and time ``tau = beta t`` Lagrange's equations are

.. math::
    2M\ddot q + \lambda(J - J^T)\dot q + (2\partial_jM_{ik} - \partial_iM_{jk})
    \dot q_j\dot q_k - \lambda^2\nabla a + \nabla V/\beta^2 = 0,\quad
    J_{ij} = \partial b_i/\partial q_j,

linearised: :math:`\beta_4\ddot q + (\beta_5 - \lambda^2 C^{(2)})q = 0`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numba import njit
from scipy.linalg import eigh

from . import _validate as v
from .coefficients import _sym, axial_force, beta1_of
from .errors import InputError
from .models import Variant, variant
from .modes import cantilever_mode
from .properties import TABLE2, BeamHub
from .quadrature import gauss_rule, nodes_for_wavenumber

__all__ = [
    "MultiModeCoefficients",
    "MultiModeLinear",
    "MultiModeModel",
    "linear_mode_shape",
    "multimode_coefficients",
    "multimode_linear_frequencies",
    "multimode_model",
    "speed_lambda",
]

log = logging.getLogger(__name__)


class LazyTensors(Mapping):
    """Tensors by name, the expensive group computed on first use, then kept.

    The quartic tensors (``beta6, beta8, beta10, beta11, beta12, beta13``) cost
    ``O(N^4)`` memory and ``O(N^4 n^2)`` work in ``n`` quadrature nodes (about 7 s for
    40 modes); a linear analysis never reads them. ``eager`` holds the cheap ones,
    ``lazy()`` returns the rest.
    """

    def __init__(self, eager: Mapping[str, np.ndarray], lazy: Callable[[], Mapping], names):
        self._eager = dict(eager)
        self._lazy = lazy
        self._names = tuple(names)
        self._rest: dict[str, np.ndarray] | None = None

    def _load(self) -> dict[str, np.ndarray]:
        if self._rest is None:
            self._rest = dict(self._lazy())
        return self._rest

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self._names:
            return self._load()[name]
        return self._eager[name]  # an unknown name: KeyError, as a Mapping must

    def __iter__(self) -> Iterator[str]:
        yield from self._eager
        yield from self._names

    def __len__(self) -> int:
        return len(self._eager) + len(self._names)

    def map(self, fn: Callable[[str, np.ndarray], np.ndarray]) -> LazyTensors:
        """``fn(name, tensor)`` of every tensor, the lazy group still computed on use."""
        return LazyTensors(
            {k: fn(k, t) for k, t in self._eager.items()},
            lambda: {k: fn(k, t) for k, t in self._load().items()},
            self._names,
        )


def _map_tensors(tensors: Mapping, fn: Callable[[str, np.ndarray], np.ndarray]) -> Mapping:
    if isinstance(tensors, LazyTensors):
        return tensors.map(fn)
    return {name: fn(name, t) for name, t in tensors.items()}


@dataclass(frozen=True)
class MultiModeCoefficients:
    """Tensor coefficients of ``n_modes`` cantilever modes (module docstring).

    Parameters
    ----------
    n_modes : int
        Cantilever modes in the basis.
    k : ndarray
        Clamped-free eigenvalues ``k_i`` (-).
    delta, beta_squared, beta1 : float
        ``R_H/l`` (-), ``EI/(rho l^4)`` (s^-2), rigid inertia (-).
    tensors : Mapping
        ``"beta2" ... "beta13"`` -> ndarray (a :class:`LazyTensors` for the uniform beam).
    """

    n_modes: int
    k: np.ndarray
    delta: float
    beta_squared: float
    beta1: float
    tensors: Mapping[str, np.ndarray] = field(repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.tensors[name]


@lru_cache(maxsize=32)
def multimode_coefficients(
    n_modes: int, beam: BeamHub = TABLE2, *, nodes: int | None = None
) -> MultiModeCoefficients:
    """Tensor coefficients of modes ``1..n_modes`` by nested Gauss-Legendre quadrature.

    The nested integrals ``G`` and ``H`` use an inner rule on ``[0, zeta_j]``
    exactly as :func:`rotbeam.coefficients` does, so for ``n_modes = 1`` the
    tensors reproduce beta_2 ... beta_13 to round-off.
    """
    n_modes = v.integer("n_modes", n_modes, minimum=1, maximum=40)
    shapes = [cantilever_mode(i) for i in range(1, n_modes + 1)]
    n = nodes if nodes is not None else nodes_for_wavenumber(shapes[-1].k)
    rule = gauss_rule(n)
    z, w, d = rule.x, rule.w, beam.delta
    phi = np.array([s(z) for s in shapes])
    d1 = np.array([s(z, 1) for s in shapes])
    d2 = np.array([s(z, 2) for s in shapes])
    inner = np.multiply.outer(z, z)
    d1in = np.array([s(inner, 1) for s in shapes])  # (mode, outer node, inner node)
    # G_ij(zeta_a) = zeta_a sum_b w_b phi_i'(zeta_a z_b) phi_j'(zeta_a z_b): one batched
    # product over the outer nodes
    by_node = np.ascontiguousarray(d1in.transpose(1, 0, 2))  # (a, mode, b)
    G = np.einsum("aib,ajb->ija", by_node * w, by_node, optimize=True) * z
    F = axial_force(z, d)
    r = z + d
    t: dict[str, np.ndarray] = {}
    t["beta2"] = np.einsum("ia,ja,a->ij", phi, phi, w)
    t["beta3"] = 2.0 * np.einsum("ia,a,a->i", phi, r, w)
    t["beta4"] = t["beta2"].copy()
    t["beta5"] = np.einsum("ia,ja,a->ij", d2, d2, w)
    t["beta7"] = np.einsum("ia,ja,a,a->ij", d1, d1, F, w)
    t["beta9"] = np.einsum("ija,a,a->ij", G, r, w)

    def quartic() -> dict[str, np.ndarray]:
        q: dict[str, np.ndarray] = {}
        q["beta6"] = _sym(
            np.einsum("ia,ja,ka,la,a->ijkl", d1, d1, d2, d2, w, optimize=True), (0, 1, 2, 3)
        )
        q["beta8"] = 0.25 * np.einsum("ia,ja,ka,la,a,a->ijkl", d1, d1, d1, d1, F, w, optimize=True)
        q["beta10"] = _sym(0.25 * np.einsum("ija,kla,a->ijkl", G, G, w), (0, 1, 2, 3))
        # int (zeta + delta) H_ijkl = sum_a w_a r_a z_a sum_b w_b P_ij(a,b) P_kl(a,b),
        # P_ij = phi_i' phi_j' at the inner nodes: one GEMM (the weights are positive)
        wa = w * r * z
        pair_in = np.einsum("iab,jab->ijab", d1in, d1in)
        y = (pair_in * np.sqrt(wa)[:, None] * np.sqrt(w)[None, :]).reshape(n_modes**2, -1)
        q["beta11"] = _sym(0.25 * (y @ y.T).reshape((n_modes,) * 4), (0, 1, 2, 3))
        b12 = 2.0 * np.einsum("ija,ka,a->ijk", G, phi, w) - np.einsum("ia,jka,a->ijk", phi, G, w)
        q["beta12"] = 0.5 * (b12 + b12.transpose(0, 2, 1))
        q["beta13"] = np.einsum("ija,kla,a->ijkl", G, G, w)
        for arr in q.values():
            arr.flags.writeable = False
        return q

    for arr in t.values():
        arr.flags.writeable = False
    tensors = LazyTensors(t, quartic, ("beta6", "beta8", "beta10", "beta11", "beta12", "beta13"))
    return MultiModeCoefficients(
        n_modes, np.array([s.k for s in shapes]), d, beam.beta_squared, beta1_of(beam), tensors
    )


@dataclass(frozen=True)
class MultiModeModel:
    """One variant of Table 1 with ``n_modes`` modes: the tensors it keeps.

    Parameters
    ----------
    variant : Variant
        The axial-shortening model.
    coefficients : MultiModeCoefficients
        The effective tensors: those the variant drops are zero.
    beam : BeamHub
        Beam and hub.
    """

    variant: Variant
    coefficients: MultiModeCoefficients
    beam: BeamHub

    @property
    def n_modes(self) -> int:
        return self.coefficients.n_modes

    @property
    def c2(self) -> np.ndarray:
        """``beta2 - beta7 - beta9``: the theta_dot^2 q q coefficient of L."""
        c = self.coefficients
        return c["beta2"] - c["beta7"] - c["beta9"]

    @property
    def c4(self) -> np.ndarray:
        """``beta10 - beta8 - beta11`` (fully symmetrised)."""
        c = self.coefficients
        return _sym(c["beta10"] - c["beta8"] - c["beta11"], (0, 1, 2, 3))

    def linear_matrices(self, lam: float, *, hub: str = "held") -> tuple[np.ndarray, np.ndarray]:
        """Mass and stiffness ``beta5 - lambda^2 C2`` about steady spin.

        Held hub speed: mass ``beta4``. Free hub (angular momentum conserved,
        ``2 beta1 dtheta_dot + beta3 . q_dot = 0`` eliminates the hub): mass
        ``beta4 - beta3 beta3^T / (4 beta1)``, the N-mode form of
        :func:`rotbeam.linear_frequencies` with ``hub="free"``.

        Parameters
        ----------
        lam : float
            ``lambda = theta_dot / beta`` (-).
        hub : {"held", "free"}
            Hub speed held or hub free.

        Returns
        -------
        mass : ndarray
            Shape ``(n, n)``.
        stiffness : ndarray
            ``beta5 - lambda^2 C2``, shape ``(n, n)``.
        """
        c = self.coefficients
        stiff = c["beta5"] - lam**2 * self.c2
        if hub == "held":
            return c["beta4"], stiff
        if hub == "free":
            b3 = np.asarray(c["beta3"])
            return c["beta4"] - np.outer(b3, b3) / (4.0 * c.beta1), stiff
        raise InputError(f"hub: must be 'held' or 'free', got {hub!r}")

    def held_speed_rhs(self, lam: float) -> Callable[[float, np.ndarray], np.ndarray]:
        """The right-hand side of the held-speed equations (module docstring; Numba kernel).

        Parameters
        ----------
        lam : float
            ``lambda = theta_dot / beta`` (-).

        Returns
        -------
        callable
            ``f(tau, y)`` with ``y = [q, q']`` (time ``tau = beta t``), for
            :func:`scipy.integrate.solve_ivp`.
        """
        c = self.coefficients
        args = tuple(
            np.ascontiguousarray(a, dtype=float)
            for a in (
                c["beta4"],
                c["beta13"],
                c["beta12"],
                c["beta5"],
                c["beta6"],
                self.c2,
                self.c4,
            )
        )
        lam = float(lam)

        def rhs(_t: float, y: np.ndarray) -> np.ndarray:
            return _held_speed_kernel(y, lam, *args)

        return rhs


@njit(cache=True)
def _held_speed_kernel(y, lam, m4, m13, b12, k5, k6, c2, c4):  # pragma: no cover - compiled
    n = m4.shape[0]
    q = y[:n]
    p = y[n:]
    mass = 2.0 * m4.copy()
    force = np.zeros(n)
    # M_ik(q) = m4 + m13_ijkl q_j q_l ; dM_ik/dq_j = m13_ijkl q_l + m13_ilkj q_l
    dm = np.zeros((n, n, n))  # dm[i, k, j]
    for i in range(n):
        for j in range(n):
            for k in range(n):
                acc = 0.0
                for l in range(n):
                    acc += m13[i, j, k, l] * q[l]
                    dm[i, k, j] += m13[i, l, k, j] * q[l]
                dm[i, k, j] += acc
                mass[i, k] += 2.0 * acc * q[j]
    lam2 = lam * lam
    for i in range(n):
        quad = 0.0
        for j in range(n):
            for k in range(n):
                quad += (2.0 * dm[i, k, j] - dm[j, k, i]) * p[j] * p[k]
        gyro = 0.0
        for j in range(n):
            jij = 0.0
            jji = 0.0
            for k in range(n):
                jij += b12[i, j, k] * q[k]
                jji += b12[j, i, k] * q[k]
            gyro += 2.0 * (jij - jji) * p[j]
        cub_a = 0.0
        cub_v = 0.0
        lin_a = 0.0
        lin_v = 0.0
        for j in range(n):
            lin_a += c2[i, j] * q[j]
            lin_v += k5[i, j] * q[j]
            for k in range(n):
                qjk = q[j] * q[k]
                for l in range(n):
                    cub_a += c4[i, j, k, l] * qjk * q[l]
                    cub_v += k6[i, j, k, l] * qjk * q[l]
        force[i] = (
            -lam * gyro - quad + lam2 * (2.0 * lin_a + 4.0 * cub_a) - 2.0 * lin_v - 4.0 * cub_v
        )
    out = np.empty(2 * n)
    out[:n] = p
    out[n:] = np.linalg.solve(mass, force)
    return out


def multimode_model(
    model: str | Variant = "PM", n_modes: int = 4, beam: BeamHub | Any = TABLE2
) -> MultiModeModel:
    """The ``n_modes`` model of variant ``model``, Table 1 applied to the tensors.

    ``beam`` is the uniform beam (cantilever modes) or a coefficient source
    (:class:`rotbeam.models.CoefficientSource`, e.g. a blade's modal basis) whose
    ``tensors(n_modes)`` are the tensors by name and ``coefficients(i)`` mode ``i``'s
    betas (for ``k_i`` and ``beta_1``).

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    n_modes : int
        Modes in the basis.
    beam : BeamHub or CoefficientSource
        The uniform beam and hub (default the paper's Table 2), or a coefficient source.

    Returns
    -------
    MultiModeModel
        The model with its effective tensors.

    Examples
    --------
    >>> m = multimode_model("PM", 1)
    >>> round(float(m.c2[0, 0]), 5)   # beta_2 - beta_7 = 0.25 - 0.34742
    -0.09742
    """
    var = variant(model)
    if isinstance(beam, BeamHub):
        c = multimode_coefficients(n_modes, beam)
    else:
        single = [beam.coefficients(i) for i in range(1, n_modes + 1)]
        scales = beam.scales
        c = MultiModeCoefficients(
            n_modes,
            np.array([x.k for x in single]),
            scales.delta,
            scales.beta_squared,
            single[0].beta1,
            beam.tensors(n_modes),
        )
        beam = scales
    tensors = _map_tensors(
        c.tensors, lambda name, t: np.zeros_like(t) if name in var.vanishing else t
    )
    eff = MultiModeCoefficients(c.n_modes, c.k, c.delta, c.beta_squared, c.beta1, tensors)
    return MultiModeModel(var, eff, beam)


@dataclass(frozen=True)
class MultiModeLinear:
    """Linear frequencies of an N-mode model about steady spin (held hub speed).

    Parameters
    ----------
    model : str
        Variant name.
    n_modes, mode : int
        Modes in the basis; the mode whose ``omega_n`` measures the speed.
    speed_ratio : ndarray
        ``Omega = theta_dot / omega_{n,mode}`` (-), shape ``(n_speeds,)``.
    frequency_squared_ratio : ndarray
        ``(omega_j / omega_{n,j})^2``, shape ``(n_speeds, n_modes)``: eigenvalue
        ``j`` (ascending) over the *j-th* nonrotating frequency squared;
        ``<= 0`` where that eigenvalue is statically unstable.
    hub : {"held", "free"}
        Hub speed held, or hub free with its angular momentum conserved.
    """

    model: str
    n_modes: int
    mode: int
    speed_ratio: np.ndarray
    frequency_squared_ratio: np.ndarray
    hub: str = "held"

    @property
    def stable(self) -> np.ndarray:
        """Boolean ``(n_speeds, n_modes)``: eigenvalue positive."""
        return self.frequency_squared_ratio > 0.0

    @property
    def frequency_ratio(self) -> np.ndarray:
        """``omega_j / omega_{n,j}``; 0 where unstable (check :attr:`stable`)."""
        return np.sqrt(np.maximum(self.frequency_squared_ratio, 0.0))

    def points(self, mode: int | None = None) -> list[dict]:
        """JSON-ready per-speed records of one mode.

        Parameters
        ----------
        mode : int, optional
            Which eigenvalue (1-based); default :attr:`mode`.

        Returns
        -------
        list of dict
            ``{"speed_ratio", "frequency_ratio", "stable"}`` per speed; the ratio is
            ``None`` where unstable.
        """
        j = (self.mode if mode is None else mode) - 1
        return [
            {
                "speed_ratio": float(s),
                "frequency_ratio": (float(math.sqrt(r)) if r > 0 else None),
                "stable": bool(r > 0),
            }
            for s, r in zip(self.speed_ratio, self.frequency_squared_ratio[:, j])
        ]


def speed_lambda(mode: int, speed_ratio: float) -> float:
    """``lambda = theta_dot / beta = Omega k_mode^2``, with ``Omega`` in ``omega_{n,mode}``.

    Parameters
    ----------
    mode : int
        The mode whose nonrotating frequency measures the speed.
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,mode}`` (-).

    Returns
    -------
    float
        ``lambda`` (-).
    """
    return float(speed_ratio) * cantilever_mode(mode).k ** 2


_lam = speed_lambda  # the short name this module's own formulas use


def multimode_linear_frequencies(
    model: str | Variant,
    n_modes: int,
    speed_ratios: Sequence[float] | np.ndarray,
    *,
    mode: int = 1,
    beam: BeamHub = TABLE2,
    hub: str = "held",
) -> MultiModeLinear:
    r"""Eigenfrequencies of the linearised N-mode system about steady spin.

    Solves :math:`(\beta_5 - \lambda^2 C^{(2)})x = \mu^2 M x`,
    ``lambda = Omega k_mode^2``, and returns ``mu_j^2 / k_j^4``; ``M = beta4``
    with the hub speed held (eq. 37 with N modes), ``M = beta4 - beta3 beta3^T /
    (4 beta1)`` with the hub free after a spin-up (eq. 36 linearised, the hub
    angle eliminated through the angular momentum).

    Parameters
    ----------
    model : {"CM", "PM", "KM", "KPM"}
        The axial-shortening model.
    n_modes : int
        Cantilever modes in the basis.
    speed_ratios : array_like
        ``Omega = theta_dot / omega_{n,mode}`` (-).
    mode : int, keyword-only
        Mode whose nonrotating frequency measures the speed (the CLI's ``--mode``).
    beam : BeamHub
        Beam and hub; default the paper's Table 2.
    hub : {"held", "free"}, keyword-only
        Hub speed held, or hub free (angular momentum conserved).

    Returns
    -------
    MultiModeLinear
        ``(omega_j / omega_{n,j})^2`` per speed and eigenvalue.

    Examples
    --------
    >>> r = multimode_linear_frequencies("PM", 8, [1.0], mode=2)
    >>> r.points()[0]["stable"], round(r.points()[0]["frequency_ratio"], 4)
    (True, 2.7189)
    """
    mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
    m = multimode_model(model, n_modes, beam)
    speeds = np.atleast_1d(np.asarray(speed_ratios, dtype=float))
    k4 = m.coefficients.k**4
    out = np.empty((speeds.size, m.n_modes))
    for s, om in enumerate(speeds):
        mass, stiff = m.linear_matrices(_lam(mode, om), hub=hub)
        out[s] = eigh(stiff, mass, eigvals_only=True) / k4
    return MultiModeLinear(m.variant.name, m.n_modes, mode, speeds, out, hub)


def linear_mode_shape(
    model: str | Variant, n_modes: int, mode: int, speed_ratio: float, beam: BeamHub = TABLE2
) -> np.ndarray:
    """Modal coordinates of linear mode ``mode`` about steady spin, tip value 1.

    Since every ``phi_i(1) = 1``, the tip deflection is ``sum(x)``; the vector is
    scaled so that it is 1.

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    n_modes : int
        Cantilever modes in the basis.
    mode : int
        Which linear mode (1-based, ascending frequency).
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_{n,mode}`` (-).
    beam : BeamHub
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    ndarray, shape (n_modes,)
        Modal coordinates, summing to 1.
    """
    mode = v.integer("mode", mode, minimum=1, maximum=n_modes)
    m = multimode_model(model, n_modes, beam)
    mass, stiff = m.linear_matrices(_lam(mode, speed_ratio))
    _, vec = eigh(stiff, mass)
    x = vec[:, mode - 1]
    return x / x.sum()
