r"""The shortening models' coefficients from any modal basis: one quadrature for every beam.

The beam (root at the hub radius ``R_H``, length ``L``, precone ``beta_p``) bends out of
the plane of rotation (``w``) and in it (``v``); the inextensible beam shortens along
its axis by ``u``. With ``zeta = s/L``, a basis of shapes
:math:`\boldsymbol\phi_i = (\phi_{w,i}, \phi_{v,i})` (tip deflection 1, so ``q`` is the
tip deflection over ``L``; :class:`rotbeam.modes.basis.ModeShapes`) and the hub-frame
position

.. math::
    \mathbf r = (R_H + s - u)\,\mathbf e_s + v\,\mathbf e_y + w\,\mathbf e_n,\qquad
    \mathbf e_s = \cos\beta_p\,\mathbf x + \sin\beta_p\,\mathbf z,\quad
    \mathbf e_n = -\sin\beta_p\,\mathbf x + \cos\beta_p\,\mathbf z,

turning at :math:`\dot\theta` about ``z``, the kinetic energy, the bending energy
:math:`\tfrac12\int\boldsymbol\kappa^T\mathbf E\boldsymbol\kappa\,ds` (curvature in the
section axes to third order, :math:`\boldsymbol\kappa = \boldsymbol\kappa_0 + \tfrac12
(\boldsymbol\psi'\cdot\boldsymbol\kappa_0)\boldsymbol\psi'`) and the work of the
centrifugal tension (PM) give, in units of ``m_b L^2/2``, the generalized Lagrangian of
:mod:`rotbeam.models.nmode` with the tensors below; the single-mode betas of
:mod:`rotbeam.coefficients.betas` are their diagonals. The derivation is checked by
:func:`rotbeam.coefficients.symbolic.derive_blade`.

Notation: ``mu = m / m_bar`` (``m_bar = m_b / L``), ``<f> = int_0^1 mu f dzeta + tau f(1)``
with ``tau = M_tip / m_b``, ``r = zeta + delta``, ``c = cos beta_p``, ``s = sin beta_p``,
``g_ij = phi_i' . phi_j'`` (the shortening rate ``u' = g q q/2 + g g q q q q/8``),
``G = int_0^zeta g``, ``H_ijkl = int_0^zeta g_ij g_kl``, ``F = int_zeta^1 mu r + tau (1 +
delta)`` (centrifugal tension over ``m_bar L^2 theta_dot^2 cos^2 beta_p``), ``E_hat = E /
EI_ref`` (the section stiffness turned by twist and pitch):

===========  ===============================================  ==========================
beta1        c^2 <r^2> (+ I_H / (m_b L^2), added by the user)  rigid inertia (errata E1)
beta2_ij     <phi_v,i phi_v,j + s^2 phi_w,i phi_w,j>          in-plane softening
beta3_i      2 c <r phi_v,i>                                  hub coupling
beta4_ij     <phi_i . phi_j> + rotary inertia                 kinetic energy
beta5_ij     int phi_i''^T E_hat phi_j''                      linear bending
beta6_ijkl   int (phi_i'.phi_j'') (phi_k'^T E_hat phi_l'')    nonlinear bending (E2)
beta7_ij     c^2 int g_ij F                                   PM, q^2 (E3)
beta8_ijkl   c^2/4 int g_ij g_kl F                            PM, q^4 (E3)
beta9_ij     c^2 <r G_ij>                                     KM, q^2
beta10_ijkl  c^2/4 <G_ij G_kl>                                KM, u^2 theta_dot^2
beta11_ijkl  c^2/4 <r H_ijkl>                                 KM, q^4
beta12_ijk   c (2 <G_ij phi_v,k> - <phi_v,i G_jk>)            KM, theta_dot q^2 q_dot (E4)
beta13_ijkl  <G_ij G_kl>                                      KM, u_dot^2
===========  ===============================================  ==========================

``beta6``, ``beta10``, ``beta11`` are symmetrised over all four indices, ``beta12`` over
its last two (only those parts enter the Lagrangian); ``beta13`` keeps its velocity
indices ``(i, k)``. ``beta12`` comes from ``2 theta_dot (u_dot v - v_dot u)``.

For the paper's uniform beam (``mu = 1``, ``E_hat = 1``, no precone or tip mass) and its
closed-form in-plane cantilever modes these are the paper's definitions with the errata's
corrections (``docs/errata.md``); flapwise (``phi_v = 0``) ``beta3 = beta12 = 0``: no
hub-angle coupling, no ``-m Omega^2 v`` softening (only the precone's ``s^2``), while the
shortening still works against the tension (``beta7 ... beta11``).

Left out, as in the linear modes (vibration about the straight beam): with precone, the
terms odd in ``q`` (the steady coning load ``-2 c s <r phi_w> theta_dot^2 q`` and its cubic
companion), and in the N-mode tensors the precone's Coriolis coupling ``2 s theta_dot (v
w_dot - v_dot w)`` (it cancels for one mode).

The quadrature: Gauss-Legendre on every element of the basis (each property station is a
break, so the linearly varying properties are smooth inside elements), and for the nested
integrals ``G``, ``H`` the previous elements' points plus an inner rule on ``[element
start, zeta]``. The quartic tensors cost ``O(N^4)`` memory and ``O(N^4 P n)`` work in ``P``
points and ``n`` inner nodes (about 7 s for 40 cantilever modes); a linear analysis never
reads them, so they are computed on first use (:class:`LazyTensors`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..modes.basis import ModeShapes, cantilever_shapes
from ..modes.cantilever import cantilever_mode
from ..modes.fem import gauss_legendre

__all__ = [
    "EAGER",
    "LAZY",
    "LazyTensors",
    "MultiModeCoefficients",
    "map_tensors",
    "modal_tensors",
    "multimode_coefficients",
    "symmetric_part",
    "uniform_rigid_inertia",
]

EAGER = ("beta2", "beta3", "beta4", "beta5", "beta7", "beta9")
"""Tensors computed at once: the linear (and rigid) parts, what a linear analysis reads."""
LAZY = ("beta6", "beta8", "beta10", "beta11", "beta12", "beta13")
"""The quartic (and cubic) tensors, computed on first use."""

_INNER = 6  # fewest Gauss points of the nested integrals on [element start, zeta] (g^2: degree 8)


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
    if all(t.shape[a] == 1 for a in axes):  # one mode: already symmetric
        return t.copy()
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

    ``eager`` holds the cheap ones, ``lazy()`` returns the rest (:data:`LAZY`).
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
        """``fn(name, tensor)`` of every tensor, the lazy group still computed on use.

        Parameters
        ----------
        fn : callable
            ``fn(name, tensor) -> tensor``.

        Returns
        -------
        LazyTensors
            The mapped tensors.
        """
        return LazyTensors(
            {k: fn(k, t) for k, t in self._eager.items()},
            lambda: {k: fn(k, t) for k, t in self._load().items()},
            self._names,
        )

    def sliced(self, n: int) -> LazyTensors:
        """The tensors of the first ``n`` basis modes (the lazy group still lazy).

        Parameters
        ----------
        n : int
            Modes kept.

        Returns
        -------
        LazyTensors
            Every tensor cut to ``n`` along each mode axis.
        """
        return self.map(lambda _name, t: t[(slice(0, n),) * t.ndim])


def map_tensors(tensors: Mapping, fn: Callable[[str, np.ndarray], np.ndarray]) -> Mapping:
    """``fn(name, tensor)`` of every tensor, keeping a lazy group lazy.

    Parameters
    ----------
    tensors : Mapping
        Name -> tensor (a :class:`LazyTensors` or a dict).
    fn : callable
        ``fn(name, tensor) -> tensor``.

    Returns
    -------
    Mapping
        The mapped tensors.
    """
    if isinstance(tensors, LazyTensors):
        return tensors.map(fn)
    return {name: fn(name, t) for name, t in tensors.items()}


def _rotated(blade: Blade, zeta: np.ndarray, flap: np.ndarray, edge: np.ndarray, twist):
    """``(ww, wv, vv)`` of ``diag(flap, edge)`` turned by ``twist + pitch`` (as the FE)."""
    theta = np.radians(np.interp(zeta, blade.span, twist) + blade.pitch)
    c, s = np.cos(theta), np.sin(theta)
    f, e = np.interp(zeta, blade.span, flap), np.interp(zeta, blade.span, edge)
    return f * c * c + e * s * s, (f - e) * s * c, f * s * s + e * c * c


def _form(parts, comps: tuple[int, ...]) -> list[list]:
    """The 2x2 form ``[[ww, wv], [wv, vv]]`` of ``parts = (ww, wv, vv)`` restricted to the
    basis' components."""
    ww, wv, vv = parts
    full = ((ww, wv), (wv, vv))
    return [[full[a][b] for b in comps] for a in comps]


def _quadratic(form: list[list], a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """``sum_p weight a_i^T form b_j`` over the basis' components -> (i, j)."""
    out = 0.0
    for x, row in enumerate(form):
        for y, f in enumerate(row):
            out = out + np.einsum("ip,jp,p->ij", a[:, x], b[:, y], f * weight)
    return np.asarray(out)


@dataclass(frozen=True, eq=False)
class _Samples:
    """The basis and the beam's properties at the span rule's points (one place)."""

    zeta: np.ndarray
    w: np.ndarray  # d zeta weights
    mu_w: np.ndarray  # mu * w
    phi: np.ndarray  # (mode, component, point)
    d1: np.ndarray
    d2: np.ndarray
    tip: tuple[np.ndarray, np.ndarray]  # phi(1), phi'(1): (mode, component)
    stiffness: list[list]  # E_hat as a form on the components, each (point,)
    rotary: list[list]  # rotary inertia / (m_bar L^2)
    tip_rotary: list[list]  # tip rotary inertia / (m_b L^2), scalars
    F: np.ndarray  # tension over m_bar L^2 theta_dot^2 cos^2 (point,)
    d1_in: np.ndarray  # (point, mode, component * inner): phi' at the inner rules' points
    w_in: np.ndarray  # (point, component * inner): inner weights, tiled per component
    G: np.ndarray  # (mode, mode, point)
    element: np.ndarray  # element of each point
    tau: float
    delta: float
    v: int | None  # index of the in-plane component among the basis' components
    components: int  # how many components the basis has


def _samples(blade: Blade, basis: ModeShapes, ei_ref: float) -> _Samples:
    L = blade.length
    m_b = blade.mass
    m_bar = m_b / L
    comps = tuple(basis.components)
    breaks = np.asarray(basis.breaks, dtype=float)
    if np.setdiff1d(blade.span, breaks).size:  # properties must be smooth in every element
        breaks = np.union1d(breaks, blade.span)
    x, wx = gauss_legendre(basis.points)
    xi, wxi = 0.5 * (x + 1.0), 0.5 * wx
    le = np.diff(breaks)
    zeta = (breaks[:-1, None] + le[:, None] * xi).ravel()
    w = (le[:, None] * wxi).ravel()
    element = np.repeat(np.arange(le.size), basis.points)
    mu = np.interp(zeta, blade.span, blade.mass_per_length) / m_bar
    phi, d1, d2 = (basis.shape(zeta, k) for k in range(3))
    one = np.array([1.0])
    tip = (basis.shape(one, 0)[:, :, 0], basis.shape(one, 1)[:, :, 0])
    delta = blade.hub_radius / L
    tau = blade.tip_mass / m_b
    # F = int_zeta^1 mu r + tau (1 + delta): exact (mu r is quadratic in each element)
    g2, w2 = gauss_legendre(2)

    def piece(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        z = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * g2
        f = np.interp(z, blade.span, blade.mass_per_length) / m_bar * (z + delta)
        return 0.5 * (b - a) * (f @ w2)

    per_element = piece(breaks[:-1], breaks[1:])
    after = np.concatenate([np.cumsum(per_element[::-1])[::-1][1:], [0.0]])  # elements > e
    F = piece(zeta, breaks[element + 1]) + after[element] + tau * (1.0 + delta)
    # nested rule on [0, zeta_p]: the previous elements' outer points plus an inner rule
    # on [start of element, zeta_p]; kept point-major, (point, mode, component * inner), so
    # G is one batched product over the points and nothing of size N^2 P n is stored
    inner = max(_INNER, basis.points)
    n_modes, n_c = phi.shape[0], len(comps)
    xin, win = gauss_legendre(inner)
    xin, win = 0.5 * (xin + 1.0), 0.5 * win
    start = breaks[element]
    z_in = start[:, None] + (zeta - start)[:, None] * xin  # (point, inner)
    by_mode = basis.shape(z_in.ravel(), 1).reshape(n_modes, n_c, zeta.size, inner)
    d1_in = np.ascontiguousarray(by_mode.transpose(2, 0, 1, 3)).reshape(
        zeta.size, n_modes, n_c * inner
    )
    w_in = np.tile((zeta - start)[:, None] * win, (1, n_c))
    G = np.einsum("pik,pjk->ijp", d1_in * w_in[:, None, :], d1_in, optimize=True)
    if le.size > 1:  # the elements before the point's own, from the outer points
        g = np.einsum("iap,jap->ijp", d1, d1)
        elem_int = np.zeros(g.shape[:2] + (le.size,))
        # numpy's stub rejects a tuple of slices and an index array here (valid at run time)
        np.add.at(elem_int, (slice(None), slice(None), element), g * w)  # type: ignore[arg-type]
        before = np.concatenate(
            [np.zeros(g.shape[:2] + (1,)), np.cumsum(elem_int, axis=-1)], axis=-1
        )
        G += before[..., element]
    stiff = _rotated(blade, zeta, blade.flap_stiffness, blade.edge_stiffness, blade.twist)
    jf, je, jt = blade.section_inertias()
    rot = _rotated(blade, zeta, jf, je, jt)
    tt = math.radians(blade.twist[-1] + blade.pitch)
    ct, st = math.cos(tt), math.sin(tt)
    jft, jet = blade.tip_flap_inertia, blade.tip_edge_inertia
    tip_rot = (
        jft * ct * ct + jet * st * st,
        (jft - jet) * st * ct,
        jft * st * st + jet * ct * ct,
    )
    return _Samples(
        zeta,
        w,
        mu * w,
        phi,
        d1,
        d2,
        tip,
        _form([x / ei_ref for x in stiff], comps),
        _form([x / (m_bar * L * L) for x in rot], comps),
        _form([x / (m_b * L * L) for x in tip_rot], comps),
        F,
        d1_in,
        w_in,
        G,
        element,
        tau,
        delta,
        comps.index(1) if 1 in comps else None,
        n_c,
    )


def _in_plane(s: _Samples, a: np.ndarray) -> np.ndarray:
    """The ``v`` component of ``a`` (mode, component, ...), zero if the basis has none."""
    return a[:, s.v] if s.v is not None else np.zeros_like(a[:, 0])


def _eager(blade: Blade, s: _Samples, comps: tuple[int, ...]) -> dict[str, np.ndarray]:
    beta = math.radians(blade.precone)
    c, sn = math.cos(beta), math.sin(beta)
    c2 = c * c
    r = s.zeta + s.delta
    mw, w, tau = s.mu_w, s.w, s.tau
    tip_phi, tip_d1 = s.tip
    pv, tv = _in_plane(s, s.phi), _in_plane(s, tip_phi[:, :, None])[:, 0]
    t: dict[str, np.ndarray] = {}
    b2 = np.einsum("ip,jp,p->ij", pv, pv, mw) + tau * np.outer(tv, tv)
    if 0 in comps and sn != 0.0:
        pw, tw = s.phi[:, comps.index(0)], tip_phi[:, comps.index(0)]
        b2 = b2 + sn * sn * (np.einsum("ip,jp,p->ij", pw, pw, mw) + tau * np.outer(tw, tw))
    t["beta2"] = b2
    t["beta3"] = 2.0 * c * (np.einsum("ip,p->i", pv, mw * r) + tau * (1.0 + s.delta) * tv)
    t["beta4"] = (
        np.einsum("iap,jap,p->ij", s.phi, s.phi, mw)
        + tau * tip_phi @ tip_phi.T
        + _quadratic(s.rotary, s.d1, s.d1, w)
        + _quadratic(s.tip_rotary, tip_d1[:, :, None], tip_d1[:, :, None], np.ones(1))
    )
    t["beta5"] = _quadratic(s.stiffness, s.d2, s.d2, w)
    g = np.einsum("iap,jap->ijp", s.d1, s.d1)
    t["beta7"] = c2 * np.einsum("ijp,p->ij", g, s.F * w)
    G1 = np.einsum("ijp,p->ij", g, w)  # G(1)
    t["beta9"] = c2 * (np.einsum("ijp,p->ij", s.G, mw * r) + tau * (1.0 + s.delta) * G1)
    return t


def _quartic(blade: Blade, s: _Samples) -> dict[str, np.ndarray]:
    beta = math.radians(blade.precone)
    c = math.cos(beta)
    c2 = c * c
    r = s.zeta + s.delta
    mw, w, tau = s.mu_w, s.w, s.tau
    tip_phi = s.tip[0]
    tv = _in_plane(s, tip_phi[:, :, None])[:, 0]
    pv = _in_plane(s, s.phi)
    g = np.einsum("iap,jap->ijp", s.d1, s.d1)
    G1 = np.einsum("ijp,p->ij", g, w)
    t: dict[str, np.ndarray] = {}
    dot12 = np.einsum("iap,jap->ijp", s.d1, s.d2)  # phi_i' . phi_j''
    ed2 = np.stack([sum(f * s.d2[:, b] for b, f in enumerate(row)) for row in s.stiffness], axis=1)
    e12 = np.einsum("kap,lap->klp", s.d1, ed2)  # phi_k'^T E_hat phi_l''
    t["beta6"] = symmetric_part(
        np.einsum("ijp,klp,p->ijkl", dot12, e12, w, optimize=True), (0, 1, 2, 3)
    )
    t["beta8"] = 0.25 * c2 * np.einsum("ijp,klp,p->ijkl", g, g, s.F * w, optimize=True)
    GG = np.einsum("ijp,klp,p->ijkl", s.G, s.G, mw, optimize=True)
    if tau:
        GG = GG + tau * np.einsum("ij,kl->ijkl", G1, G1)
    t["beta10"] = 0.25 * c2 * symmetric_part(GG, (0, 1, 2, 3))
    t["beta11"] = 0.25 * c2 * symmetric_part(_r_h(s, g, r), (0, 1, 2, 3))
    vG = np.einsum("ijp,kp,p->ijk", s.G, pv, mw) + tau * np.einsum("ij,k->ijk", G1, tv)
    Gv = np.einsum("ip,jkp,p->ijk", pv, s.G, mw) + tau * np.einsum("i,jk->ijk", tv, G1)
    b12 = c * (2.0 * vG - Gv)
    t["beta12"] = 0.5 * (b12 + b12.transpose(0, 2, 1))
    t["beta13"] = GG
    return t


def _r_h(s: _Samples, g: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``<r H_ijkl>``, ``H = int_0^zeta g_ij g_kl``, as sums of positive-weight products.

    ``H(zeta_p)`` = the elements before ``p`` (outer points) + the inner rule; the
    outer part regroups as ``sum_q w_q g g (q) S(q)`` with ``S`` the weight of all
    points in later elements (and the tip): two Gram products, one GEMM each.
    """
    n = g.shape[0]
    weight = s.mu_w * r
    element = s.element
    per_element = np.bincount(element, weight)
    after = np.concatenate([np.cumsum(per_element[::-1])[::-1][1:], [0.0]])
    outer_w = s.w * (after[element] + s.tau * (1.0 + s.delta))
    out = np.zeros((n * n, n * n))
    if np.any(outer_w):
        y = (g * np.sqrt(outer_w)).reshape(n * n, -1)
        out += y @ y.T
    # the inner rules of the points' own elements: g_ij at every inner point, weighted
    points = s.d1_in.shape[0]
    per = s.d1_in.reshape(points, n, s.components, -1)
    pair = np.einsum("pick,pjck->ijpk", per, per)  # g_ij at (point, inner node)
    win = weight[:, None] * s.w_in[:, : per.shape[-1]]
    z = (pair * np.sqrt(win)).reshape(n * n, -1)
    out += z @ z.T
    return out.reshape((n,) * 4)


def modal_tensors(
    blade: Blade, basis: ModeShapes, reference_stiffness: float
) -> tuple[float, LazyTensors]:
    """The coefficients ``beta1 ... beta13`` of a beam over a modal basis (module docstring).

    Parameters
    ----------
    blade : Blade
        The description (section properties, hub radius, precone, tip mass).
    basis : ModeShapes
        The shapes and their span rule.
    reference_stiffness : float
        ``EI_ref`` (N m^2) that makes ``beta5, beta6`` dimensionless (only the products
        ``beta^2 beta5`` are physical).

    Returns
    -------
    beta1 : float
        ``c^2 <r^2>``: the beam's rigid inertia about the axis over ``m_b L^2`` (the hub's
        ``I_H / (m_b L^2)`` is the caller's to add).
    tensors : LazyTensors
        ``beta2 ... beta13``: :data:`EAGER` at once, the quartic group :data:`LAZY` on
        first use; every array read-only.
    """
    s = _samples(blade, basis, float(reference_stiffness))
    c2 = math.cos(math.radians(blade.precone)) ** 2
    r = s.zeta + s.delta
    beta1 = c2 * (float(np.sum(s.mu_w * r * r)) + s.tau * (1.0 + s.delta) ** 2)
    comps = tuple(basis.components)
    eager = _eager(blade, s, comps)
    for arr in eager.values():
        arr.flags.writeable = False

    def quartic() -> dict[str, np.ndarray]:
        q = _quartic(blade, s)
        for arr in q.values():
            arr.flags.writeable = False
        return q

    return beta1, LazyTensors(eager, quartic, LAZY)


@dataclass(frozen=True)
class MultiModeCoefficients:
    """Tensor coefficients of ``n_modes`` modes and the scales they are made with.

    Parameters
    ----------
    n_modes : int
        Modes in the basis.
    k : ndarray
        ``(beta5_ii / beta4_ii)^(1/4)`` per mode (-): the clamped-free eigenvalues ``k_i``
        for the uniform beam.
    delta, beta_squared, beta1 : float
        ``R_H/l`` (-), ``EI/(rho l^4)`` (s^-2), rigid inertia (-), hub included.
    tensors : Mapping
        ``"beta2" ... "beta13"`` -> ndarray (a :class:`LazyTensors`).
    """

    n_modes: int
    k: np.ndarray
    delta: float
    beta_squared: float
    beta1: float
    tensors: Mapping[str, np.ndarray] = field(repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.tensors[name]


def uniform_rigid_inertia(beam: Blade) -> float:
    """``beta_1 = 1/3 + delta + delta^2 + I_H/(m_b l^2)`` of the uniform beam (errata E1).

    The closed form of :func:`modal_tensors`' ``c^2 <r^2>`` for a uniform beam, plus the
    hub: exact (the quadrature's value differs by round-off).

    Parameters
    ----------
    beam : Blade
        The uniform beam and hub.

    Returns
    -------
    float
        Rigid inertia of beam and hub about the axis over ``m_b l^2`` (-).
    """
    d = beam.delta
    return 1.0 / 3.0 + d + d * d + beam.hub_inertia_value / beam.inertia_scale


@lru_cache(maxsize=32)
def multimode_coefficients(
    n_modes: int, beam: Blade = TABLE2, *, nodes: int | None = None
) -> MultiModeCoefficients:
    """Tensor coefficients of cantilever modes ``1..n_modes`` of the uniform beam.

    The basis is the closed-form in-plane cantilever modes
    (:func:`rotbeam.modes.basis.cantilever_shapes`) on one element; the quadrature is
    :func:`modal_tensors`, the one used for every beam. For ``n_modes = 1`` the tensors
    are :func:`rotbeam.mode_coefficients`'s betas.

    Parameters
    ----------
    n_modes : int
        Cantilever modes in the basis, 1..40.
    beam : Blade
        The uniform beam and hub; default the paper's Table 2.
    nodes : int or None
        Gauss-Legendre nodes (outer and inner); default: enough for mode ``n_modes``.

    Returns
    -------
    MultiModeCoefficients
        The tensors (quartic ones on first use) and the scales.
    """
    n_modes = v.integer("n_modes", n_modes, minimum=1, maximum=40)
    basis = cantilever_shapes(range(1, n_modes + 1), "edge", points=nodes)
    _, tensors = modal_tensors(beam, basis, beam.flexural_rigidity)
    k = np.array([cantilever_mode(i).k for i in range(1, n_modes + 1)])
    return MultiModeCoefficients(
        n_modes, k, beam.delta, beam.beta_squared, uniform_rigid_inertia(beam), tensors
    )
