r"""The coefficients beta_1 ... beta_13 of the single-mode Lagrangians.

All Lagrangians (paper eqs. 8, 23, 29, 33) are written in units of ``m_b l^2 / 2``
with ``v = l phi(zeta) q``. The definitions below are the corrected ones of
``docs/errata.md`` (E1-E4), for the paper's uniform beam; each beta is the diagonal of
its N-mode tensor, and the one quadrature of every beam and basis computes them
(:func:`rotbeam.coefficients.tensors.modal_tensors`, whose table gives the general
weighted definitions of a real blade).

With ``delta = R_H / l``, ``F(zeta) = delta (1 - zeta) + (1 - zeta^2)/2`` the
dimensionless centrifugal axial force (eq. 17), ``G = int_0^zeta phi'^2`` and
``H = int_0^zeta phi'^4`` (the shortening ``u/l = q^2 G/2 + q^4 H/8``, eq. 14):

========  ==========================================  ======================
beta_1    1/3 + delta + delta^2 + I_H / (m_b l^2)      rigid inertia (E1)
beta_2    int phi^2                                    theta_dot^2 v^2
beta_3    2 int phi (zeta + delta)                     theta_dot v_dot
beta_4    int phi^2                                    v_dot^2
beta_5    int phi''^2                                  linear bending
beta_6    int phi'^2 phi''^2                           nonlinear bending (E2)
beta_7    int phi'^2 F                                 PM, q^2 (E3)
beta_8    1/4 int phi'^4 F                             PM, q^4 (E3)
beta_9    int (zeta + delta) G                         KM, q^2
beta_10   1/4 int G^2                                  KM, u^2 theta_dot^2
beta_11   1/4 int (zeta + delta) H                     KM, q^4
beta_12   int phi G                                    KM, theta_dot q^2 q_dot
beta_13   int G^2                                      KM, u_dot^2
========  ==========================================  ======================
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from dataclasses import replace as dataclass_replace
from functools import lru_cache
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..limits import MAX_MODE
from ..modes.basis import cantilever_shapes
from ..modes.cantilever import cantilever_mode
from ..quadrature import nodes_for_wavenumber
from .tensors import modal_tensors, uniform_rigid_inertia

__all__ = ["BETA_NAMES", "MAX_NODES", "Coefficients", "diagonal", "mode_coefficients"]

BETA_NAMES = tuple(f"beta{i}" for i in range(1, 14))

MAX_NODES = 4 * nodes_for_wavenumber((MAX_MODE - 0.5) * math.pi)
"""Cap on ``nodes``: four times the default rule of the highest mode. The nested
integrals cost ``nodes^2`` memory and time, so this bounds the cost of one mode
(about 30 MB per array at the cap)."""


@dataclass(frozen=True)
class Coefficients:
    """beta_1 ... beta_13 of one mode on one beam, with the frequency scales.

    All betas are dimensionless integrals over ``zeta = s / l`` of the tip-normalised
    mode ``phi`` (module docstring; docs/theory.md lists them with their terms).

    Parameters
    ----------
    mode : int
        Mode index (1-based).
    k : float
        Clamped-free eigenvalue ``k_i`` (-).
    delta : float
        ``R_H / l`` (-).
    beta_squared : float
        ``EI / (rho l^4)`` (s^-2).
    omega_n : float
        Nonrotating natural frequency ``k_i^2 beta`` (rad/s).
    beta1 : float
        Rigid inertia ``1/3 + delta + delta^2 + I_H/(m_b l^2)`` (eq. 11, errata E1).
    beta2 : float
        ``int phi^2``: the ``theta_dot^2 v^2`` term.
    beta3 : float
        ``2 int phi (zeta + delta)``: the ``theta_dot v_dot`` coupling.
    beta4 : float
        ``int phi^2``: the beam's kinetic energy ``v_dot^2``.
    beta5 : float
        ``int phi''^2``: linear bending.
    beta6 : float
        ``int phi'^2 phi''^2``: nonlinear bending (eq. 24, errata E2).
    beta7 : float
        ``int phi'^2 F``: PM's centrifugal ``q^2`` term (errata E3).
    beta8 : float
        ``1/4 int phi'^4 F``: PM's centrifugal ``q^4`` term (errata E3).
    beta9 : float
        ``int (zeta + delta) G``: KM's ``q^2`` term (eq. 30).
    beta10 : float
        ``1/4 int G^2``: KM's ``u^2 theta_dot^2`` term.
    beta11 : float
        ``1/4 int (zeta + delta) H``: KM's ``q^4`` term.
    beta12 : float
        ``int phi G``: KM's ``theta_dot q^2 q_dot`` term (errata E4).
    beta13 : float
        ``int G^2``: KM's axial kinetic energy ``u_dot^2``.
    """

    mode: int
    k: float
    delta: float
    beta_squared: float
    omega_n: float
    beta1: float
    beta2: float
    beta3: float
    beta4: float
    beta5: float
    beta6: float
    beta7: float
    beta8: float
    beta9: float
    beta10: float
    beta11: float
    beta12: float
    beta13: float

    def beta(self, i: int) -> float:
        """``beta_i`` by index.

        Parameters
        ----------
        i : int
            Index 1..13.

        Returns
        -------
        float
            The coefficient (-).
        """
        return getattr(self, f"beta{i}")

    def to_dict(self) -> dict[str, Any]:
        """All fields as a plain dict (JSON-ready).

        Returns
        -------
        dict
            Field name -> value.
        """
        return asdict(self)


def diagonal(
    beta1: float,
    tensors: Mapping[str, np.ndarray],
    index: int,
    scales: Blade,
    *,
    k: float | None = None,
) -> Coefficients:
    """The single-mode betas of basis mode ``index``: the diagonal of the N-mode tensors.

    Parameters
    ----------
    beta1 : float
        Rigid inertia over ``m_b l^2``, hub included (-).
    tensors : Mapping
        ``"beta2" ... "beta13"`` over the basis (:func:`~.tensors.modal_tensors`).
    index : int
        The mode's position in the basis (0-based).
    scales : Blade
        The reference beam the betas are made dimensionless with (``delta``, ``beta^2``).
    k : float or None
        The mode's wavenumber; default ``(beta5 / beta4)^(1/4)``, whose square times
        ``beta`` is the mode's nonrotating Rayleigh frequency (for the uniform beam's
        closed-form modes the clamped-free ``k_i`` itself).

    Returns
    -------
    Coefficients
        beta_1 ... beta_13 with ``k``, ``delta``, ``beta^2`` and ``omega_n = k^2 beta``.
    """
    values = {"beta1": float(beta1)}
    for name in BETA_NAMES[1:]:
        a = tensors[name]
        values[name] = float(a[(index,) * a.ndim])
    if k is None:
        k = (values["beta5"] / values["beta4"]) ** 0.25
    return Coefficients(
        mode=index + 1,
        k=float(k),
        delta=scales.delta,
        beta_squared=scales.beta_squared,
        omega_n=k * k * math.sqrt(scales.beta_squared),
        **values,
    )


@lru_cache(maxsize=512)
def mode_coefficients(
    mode: int = 1, beam: Blade = TABLE2, *, nodes: int | None = None
) -> Coefficients:
    """beta_1 ... beta_13 for mode ``mode`` of ``beam`` (errata E1-E4 applied).

    Parameters
    ----------
    mode : int
        Mode index, in ``[1, MAX_MODE]`` (:data:`rotbeam.limits.MAX_MODE`).
    beam : Blade
        Beam and hub; default the paper's Table 2.
    nodes : int, optional
        Gauss-Legendre nodes per level, at most :data:`MAX_NODES`; the default
        converges to ~1e-14 (1e-9 for ``beta_3``, ``beta_12`` of the highest modes).

    Returns
    -------
    Coefficients
        beta_1 ... beta_13 with ``k``, ``delta``, ``beta^2`` and ``omega_n``.

    Examples
    --------
    >>> c = mode_coefficients(1)
    >>> round(c.beta5, 4), round(c.beta7, 5), round(c.omega_n, 2)
    (3.0906, 0.34742, 163.79)
    """
    shape = cantilever_mode(mode)
    n = (
        nodes_for_wavenumber(shape.k)
        if nodes is None
        else v.integer("nodes", nodes, minimum=2, maximum=MAX_NODES)
    )
    basis = cantilever_shapes([shape.index], "edge", points=n)
    _, tensors = modal_tensors(beam, basis, beam.flexural_rigidity)
    out = diagonal(uniform_rigid_inertia(beam), tensors, 0, beam, k=shape.k)
    return dataclass_replace(out, mode=shape.index)
