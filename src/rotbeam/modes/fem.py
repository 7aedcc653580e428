r"""Finite-element matrices of a rotating, twisted, preconed blade (Hermite cubics).

The blade bends out of the plane of rotation (``w``) and in it (``v``); the root is
clamped at the hub radius ``R_H``. About the straight, unloaded blade at a held
rotor speed ``Omega`` the small-vibration energies are (``s`` from the root,
``theta = twist + pitch``, ``beta`` the precone)

.. math::
    U &= \tfrac12\int_0^L \kappa^T R_\theta\,\mathrm{diag}(EI_f, EI_e)\,R_\theta^T \kappa\,ds
       + \tfrac12\int_0^L N\,(w'^2 + v'^2)\,ds
       - \tfrac12\Omega^2\!\int_0^L m\,(v^2 + \sin^2\!\beta\,w^2)\,ds
       - \tfrac12\Omega^2 M_t (v_L^2 + \sin^2\!\beta\,w_L^2),\\
    T &= \tfrac12\int_0^L \big[m(\dot w^2 + \dot v^2)
        + I_f\,\dot u_f'^2 + I_e\,\dot u_e'^2\big]\,ds + \text{tip mass},\\
    N(s) &= \Omega^2\cos^2\!\beta\Big[\int_s^L m(\sigma)(R_H + \sigma)\,d\sigma
        + M_t (R_H + L)\Big],

with curvatures ``kappa = (w'', v'')`` and the principal components
``u_f = w cos(theta) + v sin(theta)``, ``u_e = v cos(theta) - w sin(theta)``. The
``-m Omega^2 v`` term is the in-plane softening of the paper's model (the distance
to the axis changes with ``v``; with precone ``w`` changes it by ``-w sin beta``).
Coriolis coupling and the steady deflection under the centrifugal load are left
out (real modes about the straight blade, as BModes computes them).

Elements are Hermite cubics in ``zeta = s/L`` with nodes on every property station,
so each element sees properties that are linear (no jumps inside an element).
Gauss-Legendre rules of 6 points per element integrate the mass, tension and
softening terms exactly (degree <= 7 polynomials) and the twisted stiffness to
well below the discretisation error. Eigenvalue errors fall as ``h^4``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .. import _validate as v
from ..blade.description import Blade

__all__ = ["Discretisation", "BladeMatrices", "assemble", "mesh"]

DOF_PER_NODE = 4  # w, dw/dzeta, v, dv/dzeta


@dataclass(frozen=True)
class Discretisation:
    """Finite-element mesh of a blade: nodes on every station, then subdivided.

    Parameters
    ----------
    max_element : float
        Largest element length as a fraction of the blade length (-), in (0, 1].
    refine : int
        Elements per station interval at least (>= 1); doubling it halves ``h``
        (the convergence tests do that).
    gauss_points : int
        Gauss-Legendre points per element (>= 4; 4 integrate every polynomial term
        exactly, more help the trigonometric twist terms).
    """

    max_element: float = 0.025
    refine: int = 1
    gauss_points: int = 6

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "max_element", v.real("max_element", self.max_element, minimum=0.0, maximum=1.0)
        )
        object.__setattr__(
            self, "refine", v.integer("refine", self.refine, minimum=1, maximum=1000)
        )
        object.__setattr__(
            self,
            "gauss_points",
            v.integer("gauss_points", self.gauss_points, minimum=4, maximum=20),
        )


def mesh(blade: Blade, discretisation: Discretisation = Discretisation()) -> np.ndarray:
    """Node positions ``zeta`` (-): every station, each interval split into equal parts."""
    s = np.unique(blade.span)  # a repeated station (a step) is one node
    parts = np.maximum(
        discretisation.refine, np.ceil(np.diff(s) / discretisation.max_element - 1e-9).astype(int)
    )
    pieces = [np.linspace(a, b, k, endpoint=False) for a, b, k in zip(s[:-1], s[1:], parts)]
    return np.concatenate(pieces + [np.array([1.0])])


@lru_cache(maxsize=32)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``n``-point Gauss-Legendre rule on [-1, 1] (read-only arrays, cached)."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


def _hermite(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cubic Hermite functions on [0, 1] and their xi-derivatives (slope dofs unscaled)."""
    x2, x3 = xi * xi, xi**3
    h = np.stack([1 - 3 * x2 + 2 * x3, xi - 2 * x2 + x3, 3 * x2 - 2 * x3, x3 - x2], axis=-1)
    d1 = np.stack(
        [-6 * xi + 6 * x2, 1 - 4 * xi + 3 * x2, 6 * xi - 6 * x2, 3 * x2 - 2 * xi], axis=-1
    )
    d2 = np.stack([-6 + 12 * xi, -4 + 6 * xi, 6 - 12 * xi, 6 * xi - 2], axis=-1)
    return h, d1, d2


def element_functions(
    lengths: np.ndarray, xi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hermite functions of each element at local ``xi``, with d/dzeta derivatives.

    Returns arrays ``(element, point, 4)`` for dofs ``(f_a, f'_a, f_b, f'_b)``.
    """
    h, d1, d2 = _hermite(xi)
    le = lengths[:, None, None]
    scale = np.array([1.0, 0.0, 1.0, 0.0])[None, None, :] + np.array([0, 1.0, 0, 1.0]) * le
    return h * scale, d1 * scale / le, d2 * scale / le**2


@dataclass(frozen=True, eq=False)
class BladeMatrices:
    """Assembled matrices of one blade on one mesh (clamped root dofs removed).

    ``K(Omega) = stiffness + Omega^2 * (geometric - softening)`` (N/m per unit dof,
    ``Omega`` in rad/s) and ``mass``; dofs per node ``(w, dw/dzeta, v, dv/dzeta)``
    for nodes 1..n (node 0, the root, is clamped).
    """

    blade: Blade
    nodes: np.ndarray
    stiffness: np.ndarray
    geometric: np.ndarray
    softening: np.ndarray
    mass: np.ndarray
    discretisation: Discretisation

    @property
    def size(self) -> int:
        return int(self.mass.shape[0])

    def full_vector(self, x: np.ndarray) -> np.ndarray:
        """Free dofs ``x`` (..., size) -> nodal array (..., node, 4) with the root's zeros."""
        x = np.asarray(x)
        out = np.zeros(x.shape[:-1] + (self.nodes.size, DOF_PER_NODE))
        out[..., 1:, :] = x.reshape(x.shape[:-1] + (self.nodes.size - 1, DOF_PER_NODE))
        return out


def tension_per_omega2(blade: Blade, zeta: np.ndarray) -> np.ndarray:
    """``N / Omega^2`` (kg m) at ``zeta``, exact for linear mass between stations."""
    s, m, L, R = blade.span, blade.mass_per_length, blade.length, blade.hub_radius
    g, gw = gauss_legendre(3)  # exact for the quadratic m (R + L sigma)

    def integral(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        sig = 0.5 * (a + b)[..., None] + 0.5 * (b - a)[..., None] * g
        f = np.interp(sig, s, m) * (R + L * sig)
        return 0.5 * (b - a) * (f @ gw) * L

    seg = integral(s[:-1], s[1:])
    from_station = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])  # int_{s_k}^1
    j = np.clip(np.searchsorted(s, zeta, side="right") - 1, 0, s.size - 2)
    partial = integral(zeta, s[j + 1])
    cos2 = math.cos(math.radians(blade.precone)) ** 2
    return cos2 * (partial + from_station[j + 1] + blade.tip_mass * (R + L))


def assemble(blade: Blade, discretisation: Discretisation = Discretisation()) -> BladeMatrices:
    """Assemble stiffness, geometric (tension), softening and mass matrices.

    Parameters
    ----------
    blade : Blade
        The description (properties linear between stations).
    discretisation : Discretisation
        The mesh; nodes always include every station.
    """
    if blade.root != "clamped" or blade.support is not None:
        from ..errors import InputError

        raise InputError(
            f"root: only a clamped root without tower supports is solved, got {blade.root!r}"
        )
    nodes = mesh(blade, discretisation)
    L = blade.length
    le = np.diff(nodes)
    xg, wg = gauss_legendre(discretisation.gauss_points)
    xi = 0.5 * (xg + 1.0)
    zeta = nodes[:-1, None] + le[:, None] * xi  # (element, point)
    wq = 0.5 * wg[None, :] * le[:, None]  # d zeta weights
    h, d1, d2 = element_functions(le, xi)

    def at(values: np.ndarray) -> np.ndarray:
        return np.interp(zeta, blade.span, values)

    theta = np.radians(at(blade.twist) + blade.pitch)
    c, s = np.cos(theta), np.sin(theta)
    ef, ee = at(blade.flap_stiffness), at(blade.edge_stiffness)
    e_ww = ef * c * c + ee * s * s
    e_vv = ef * s * s + ee * c * c
    e_wv = (ef - ee) * s * c
    m = at(blade.mass_per_length)
    n = tension_per_omega2(blade, zeta)
    sin2b = math.sin(math.radians(blade.precone)) ** 2
    jf, je, jt = blade.section_inertias()
    ti = np.radians(at(jt) + blade.pitch)
    ci, si = np.cos(ti), np.sin(ti)
    jf, je = at(jf), at(je)
    j_ww = jf * ci * ci + je * si * si
    j_vv = jf * si * si + je * ci * ci
    j_wv = (jf - je) * si * ci

    def block(weight: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.matmul(np.swapaxes(a * (wq * weight)[:, :, None], 1, 2), b)

    def coupled(ww: np.ndarray, wv: np.ndarray, vv: np.ndarray, f: np.ndarray) -> np.ndarray:
        out = np.zeros((le.size, 8, 8))
        out[:, :4, :4] = block(ww, f, f)
        out[:, :4, 4:] = block(wv, f, f)
        out[:, 4:, :4] = np.swapaxes(out[:, :4, 4:], 1, 2)
        out[:, 4:, 4:] = block(vv, f, f)
        return out

    zero = np.zeros_like(m)
    k_e = coupled(e_ww, e_wv, e_vv, d2) / L**3
    k_g = coupled(n, zero, n, d1) / L
    k_s = coupled(sin2b * m, zero, m, h) * L
    m_e = coupled(m, zero, m, h) * L + coupled(j_ww, j_wv, j_vv, d1) / L

    size = DOF_PER_NODE * nodes.size
    # element dofs (w_a, w'_a, w_b, w'_b, v_a, v'_a, v_b, v'_b) -> global indices
    base = DOF_PER_NODE * np.arange(le.size)[:, None]
    local = np.array([0, 1, 4, 5, 2, 3, 6, 7])
    index = base + local  # (element, 8)

    def scatter(elements: np.ndarray) -> np.ndarray:
        flat = (index[:, :, None] * size + index[:, None, :]).ravel()
        return np.bincount(flat, elements.ravel(), minlength=size * size).reshape(size, size)

    K, G, S, M = (scatter(a) for a in (k_e, k_g, k_s, m_e))
    tip = size - DOF_PER_NODE  # w, w', v, v' of the tip node
    M[tip, tip] += blade.tip_mass
    M[tip + 2, tip + 2] += blade.tip_mass
    S[tip, tip] += sin2b * blade.tip_mass
    S[tip + 2, tip + 2] += blade.tip_mass
    # tip rotary inertia about the tip section's principal axes (theta at the tip)
    tt = math.radians(blade.twist[-1] + blade.pitch)
    ct, st = math.cos(tt), math.sin(tt)
    jf_t, je_t = blade.tip_flap_inertia / L**2, blade.tip_edge_inertia / L**2
    M[tip + 1, tip + 1] += jf_t * ct * ct + je_t * st * st
    M[tip + 3, tip + 3] += jf_t * st * st + je_t * ct * ct
    M[tip + 1, tip + 3] += (jf_t - je_t) * st * ct
    M[tip + 3, tip + 1] += (jf_t - je_t) * st * ct
    free = slice(DOF_PER_NODE, size)
    return BladeMatrices(
        blade,
        nodes,
        K[free, free],
        G[free, free],
        S[free, free],
        M[free, free],
        discretisation,
    )
