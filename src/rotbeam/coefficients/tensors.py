r"""Tensor coefficients of N assumed modes: the N-mode generalisation of the betas.

With :math:`v = l\sum_i \phi_i(\zeta) q_i` the Lagrangian of :mod:`rotbeam.models.nmode`
has tensor coefficients, each named after the beta it generalises, so a variant of
Table 1 zeroes the same names here as in the single-mode model:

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
equals its beta (``tests/test_multimode.py``).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2, BeamHub
from ..modes.cantilever import cantilever_mode
from ..quadrature import gauss_rule, nodes_for_wavenumber
from .betas import axial_force, beta1_of

__all__ = [
    "LazyTensors",
    "MultiModeCoefficients",
    "map_tensors",
    "multimode_coefficients",
    "symmetric_part",
]


def symmetric_part(t: np.ndarray, axes: tuple[int, ...]) -> np.ndarray:
    """Average of ``t`` over all permutations of ``axes``: the tensor's symmetric part.

    Parameters
    ----------
    t : ndarray
        The tensor.
    axes : tuple of int
        The axes to symmetrise over.

    Returns
    -------
    ndarray
        The symmetric part, same shape as ``t``.
    """
    perms = list(itertools.permutations(axes))
    out = np.zeros_like(t)
    for p in perms:
        order = list(range(t.ndim))
        for src, dst in zip(axes, p):
            order[src] = dst
        out += np.transpose(t, order)
    return out / len(perms)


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


def map_tensors(tensors: Mapping, fn: Callable[[str, np.ndarray], np.ndarray]) -> Mapping:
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
    exactly as :func:`rotbeam.mode_coefficients` does, so for ``n_modes = 1`` the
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
        q["beta6"] = symmetric_part(
            np.einsum("ia,ja,ka,la,a->ijkl", d1, d1, d2, d2, w, optimize=True), (0, 1, 2, 3)
        )
        q["beta8"] = 0.25 * np.einsum("ia,ja,ka,la,a,a->ijkl", d1, d1, d1, d1, F, w, optimize=True)
        q["beta10"] = symmetric_part(0.25 * np.einsum("ija,kla,a->ijkl", G, G, w), (0, 1, 2, 3))
        # int (zeta + delta) H_ijkl = sum_a w_a r_a z_a sum_b w_b P_ij(a,b) P_kl(a,b),
        # P_ij = phi_i' phi_j' at the inner nodes: one GEMM (the weights are positive)
        wa = w * r * z
        pair_in = np.einsum("iab,jab->ijab", d1in, d1in)
        y = (pair_in * np.sqrt(wa)[:, None] * np.sqrt(w)[None, :]).reshape(n_modes**2, -1)
        q["beta11"] = symmetric_part(0.25 * (y @ y.T).reshape((n_modes,) * 4), (0, 1, 2, 3))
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
