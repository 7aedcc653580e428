r"""The held-speed equations of motion of every model: one N-DOF polynomial oscillator.

The paper's single-mode eq. (38)/(40) and the N-mode held-speed models of
:mod:`rotbeam.models.nmode` are instances of one form, built here from the model's
Lagrangian tensors (never written again elsewhere): the harmonic balance, the NNMs and
the held-speed time integration all evaluate this form (:mod:`rotbeam.response`)

.. math::
    M(q)\ddot q + T(q,\dot q,\dot q) + G(q)\dot q + D\dot q + Kq + K_3(q,q,q) = f\sin wt^*,

    M_{ik}(q) = M^0_{ik} + M^2_{ikjl}q_jq_l,\quad
    T_i = T_{iljk}q_l\dot q_j\dot q_k,\quad (G(q)\dot q)_i = G_{ijk}q_k\dot q_j,

in the time :math:`t^* = \omega_{n,m} t` of a reference mode ``m`` (so frequencies are
ratios to :math:`\omega_{n,m}`), with ``q`` the modal coordinates (tip deflection / l of
each cantilever mode, so the tip deflection is :math:`\sum_i q_i`). ``T`` is symmetric in
its last two indices, ``K_3`` in its last three and ``M^2`` in ``(j, l)``.

For the N-mode model (held speed ``theta_dot = lambda beta``, module docstring of
:mod:`rotbeam.models.nmode`) the equations are divided by :math:`2\beta_{4,11}k_m^4`
(:math:`\beta_{4,ii} = 1/4` for tip-normalised cantilever modes, so :math:`M^0 = I`):
:math:`M^2 = \beta_{13}/\beta_{4,11}`, :math:`T_{iljk}` from
:math:`2\partial_jM_{ik} - \partial_iM_{jk}`, :math:`G_{ijk} = 2(\beta_{12,ijk} -
\beta_{12,jik})\lambda/k_m^2`, :math:`K = (\beta_5 - \lambda^2C^{(2)})/(\beta_{4,11}k_m^4)`,
:math:`K_3 = 2(\beta_6 - \lambda^2C^{(4)})/(\beta_{4,11}k_m^4)` (:func:`held_speed_system`).
With one mode this is eq. (38)/(40) exactly (:func:`from_equation`; ``tests/test_nnm.py``
checks the coefficients).

The conserved energy of the undamped, unforced system (the Jacobi integral, in units of
:math:`m_b l^2\omega_{n,m}^2\beta_{4,11}`) is
:math:`E = \tfrac12\dot q^\top M(q)\dot q + \tfrac12 q^\top Kq + \tfrac14 K_3(q,q,q,q)`;
``G`` is skew (:math:`G_{ijk} = -G_{jik}`) and does no work.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from .. import _validate
from ..coefficients.tensors import symmetric_part
from .single import ConstantSpeedEquation
from .variants import Variant

__all__ = ["PolynomialSystem", "TensorModel", "from_equation", "held_speed_system"]


@dataclass(frozen=True, eq=False)
class PolynomialSystem:
    """Coefficient tensors of the N-DOF oscillator (module docstring); all dimensionless.

    Attributes
    ----------
    M0, M2, T, G, D, K, K3 : numpy.ndarray
        Shapes ``(N,N)``, ``(N,N,N,N)``, ``(N,N,N,N)``, ``(N,N,N)``, ``(N,N)``, ``(N,N)``,
        ``(N,N,N,N)``.
    force : numpy.ndarray
        ``(N,)`` amplitude ``f`` of the harmonic generalised force ``f sin(w t*)``.
    label : str
        What the system is (for messages and files).
    zeta : float
        The modal damping ratio ``D`` was built from (for records).
    """

    M0: np.ndarray
    M2: np.ndarray
    T: np.ndarray
    G: np.ndarray
    D: np.ndarray
    K: np.ndarray
    K3: np.ndarray
    force: np.ndarray
    label: str = ""
    zeta: float = 0.0
    _arrays: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        arrays = tuple(
            np.ascontiguousarray(a, dtype=float)
            for a in (self.M0, self.M2, self.T, self.G, self.D, self.K, self.K3)
        )
        object.__setattr__(self, "_arrays", arrays)

    @property
    def n_dof(self) -> int:
        return int(self.K.shape[0])

    @property
    def arrays(self) -> tuple[np.ndarray, ...]:
        """``(M0, M2, T, G, D, K, K3)`` as contiguous float arrays (kernel arguments)."""
        return self._arrays

    def with_loads(
        self, *, force: np.ndarray | None = None, damping: np.ndarray | None = None
    ) -> PolynomialSystem:
        """A copy with another force vector and/or damping matrix."""
        return PolynomialSystem(
            self.M0,
            self.M2,
            self.T,
            self.G,
            self.D if damping is None else np.asarray(damping, dtype=float),
            self.K,
            self.K3,
            self.force if force is None else np.asarray(force, dtype=float),
            self.label,
            self.zeta,
        )

    def mass(self, q: np.ndarray) -> np.ndarray:
        """``M(q)`` for one state ``(N,)``."""
        return self.M0 + np.einsum("ikjl,j,l->ik", self.M2, q, q)

    def energy(self, q: np.ndarray, p: np.ndarray) -> np.ndarray:
        """Conserved energy ``E(q, q')`` for states ``(..., N)`` (module docstring)."""
        q, p = np.asarray(q, dtype=float), np.asarray(p, dtype=float)
        M = self.M0 + np.einsum("ikjl,...j,...l->...ik", self.M2, q, q)
        kin = 0.5 * np.einsum("...i,...ik,...k->...", p, M, p)
        pot = 0.5 * np.einsum("...i,ij,...j->...", q, self.K, q) + 0.25 * np.einsum(
            "ijkl,...i,...j,...k,...l->...", self.K3, q, q, q, q
        )
        return kin + pot

    def linear_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Linear frequencies ``w_j`` (ascending, over omega_{n,m}; 0 if unstable) and shapes.

        Shapes are columns normalised to unit tip deflection ``sum(x) = 1``.
        """
        from scipy.linalg import eigh

        lam, vec = eigh(self.K, self.M0)
        tip = vec.sum(axis=0)
        vec = vec / np.where(np.abs(tip) > 1e-300, tip, 1.0)
        return np.sqrt(np.maximum(lam, 0.0)), vec

    @functools.cached_property
    def _eigenvalues(self) -> np.ndarray:
        from scipy.linalg import eigh

        return eigh(self.K, self.M0, eigvals_only=True)

    def linear_eigenvalues(self) -> np.ndarray:
        """Eigenvalues ``w_j^2`` of ``K x = w^2 M0 x`` (negative: statically unstable)."""
        return self._eigenvalues.copy()


def from_equation(
    equation: ConstantSpeedEquation, *, force: float = 0.0, damping: float = 0.0
) -> PolynomialSystem:
    """Eq. (40), ``(1+eps3 q^2)q'' + eps3 q q'^2 + 2 zeta q' + k1 q + k3 q^3 = F sin``.

    Parameters
    ----------
    equation : ConstantSpeedEquation
        Eq. (38) of one variant, mode and speed.
    force : float
        Amplitude ``F`` of the harmonic force (eq. 40 units).
    damping : float
        Viscous damping ratio ``zeta``.

    Returns
    -------
    PolynomialSystem
        The one-degree-of-freedom oscillator (time ``t* = omega_n t``).
    """
    e3 = float(equation.eps3)

    def one(x: float, ndim: int) -> np.ndarray:
        return np.full((1,) * ndim, float(x))

    return PolynomialSystem(
        one(1.0, 2),
        one(e3, 4),
        one(e3, 4),
        np.zeros((1, 1, 1)),
        one(2.0 * damping, 2),
        one(equation.k1, 2),
        one(equation.k3, 4),
        np.array([float(force)]),
        "eq. (40)",
        float(damping),
    )


class TensorModel(Protocol):
    """What :func:`held_speed_system` reads of a model (a :class:`~rotbeam.MultiModeModel`)."""

    @property
    def variant(self) -> Variant: ...

    @property
    def coefficients(self) -> Any: ...

    @property
    def n_modes(self) -> int: ...

    @property
    def c2(self) -> np.ndarray: ...

    @property
    def c4(self) -> np.ndarray: ...


def held_speed_system(
    model: TensorModel,
    speed_ratio: float,
    *,
    mode: int = 1,
    force: np.ndarray | float = 0.0,
    damping: float = 0.0,
) -> PolynomialSystem:
    """An N-mode model at a held hub speed as a :class:`PolynomialSystem` (module docstring).

    Parameters
    ----------
    model : MultiModeModel
        The variant's N-mode model (:func:`rotbeam.multimode_model`).
    speed_ratio : float
        ``Omega = theta_dot / omega_{n,m}`` (-), >= 0.
    mode : int
        Reference mode ``m``: time ``t* = omega_{n,m} t``, speed ``Omega =
        theta_dot / omega_{n,m}``, frequencies over ``omega_{n,m}``.
    force : array_like or float
        Generalised force amplitudes ``(N,)`` (eq. 40 units; a scalar is put on ``mode``).
    damping : float
        Modal viscous damping ratio ``zeta`` of every mode: ``D = 2 zeta diag(w_{n,j})``.

    Returns
    -------
    PolynomialSystem
        The dimensionless tensors, labelled with the model, basis size, mode and speed.
    """
    n_modes = model.n_modes
    mode = _validate.integer("mode", mode, minimum=1, maximum=n_modes)
    omega = _validate.real("speed_ratio", speed_ratio, minimum=0.0, strict=False)
    zeta = _validate.real("damping", damping, minimum=0.0, strict=False)
    c = model.coefficients
    k = c.k
    km2 = k[mode - 1] ** 2
    lam = omega * km2
    scale = c["beta4"][0, 0]
    unit = scale * km2**2  # beta_4,11 k_m^4
    m13 = np.asarray(c["beta13"])  # M_ik = m4 + m13[i, j, k, l] q_j q_l
    M2 = np.transpose(m13, (0, 2, 1, 3)) / scale  # [i, k, j, l]
    M2 = 0.5 * (M2 + M2.transpose(0, 1, 3, 2))
    # dM_ik/dq_j = 2 M2[i,k,j,l] q_l and the equation is divided by 2 beta_4,11 k^4, so
    # (2 dM_ik/dq_j - dM_jk/dq_i) p_j p_k / 2 gives T[i,l,j,k] = 2 M2[i,k,j,l] - M2[j,k,i,l].
    T = 2.0 * M2.transpose(0, 3, 2, 1) - M2.transpose(2, 3, 0, 1)
    T = 0.5 * (T + T.transpose(0, 1, 3, 2))
    b12 = np.asarray(c["beta12"])
    G = 2.0 * (b12 - b12.transpose(1, 0, 2)) * lam / (2.0 * scale * km2)
    K = (np.asarray(c["beta5"]) - lam**2 * model.c2) / unit
    K3 = symmetric_part(2.0 * (np.asarray(c["beta6"]) - lam**2 * model.c4) / unit, (1, 2, 3))
    if np.ndim(force) == 0:
        f = float(force) * np.eye(n_modes)[mode - 1]
    else:
        f = np.asarray(force, dtype=float).reshape(n_modes)
    D = 2.0 * zeta * np.diag(k**2 / km2)
    return PolynomialSystem(
        np.asarray(c["beta4"]) / scale,
        M2,
        T,
        G,
        D,
        K,
        K3,
        f,
        f"{model.variant.name} {n_modes} modes, mode {mode}, Omega = {omega:g}",
        zeta,
    )
