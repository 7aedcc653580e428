r"""The shortening models' coefficients for a non-uniform blade, from its own modes.

The blade (root at the hub radius ``R_H``, length ``L``, precone ``beta_p``) bends out of
the plane of rotation (``w``) and in it (``v``); the inextensible blade shortens along
its axis by ``u``. With ``zeta = s/L``, the basis of the blade's linear modes
:math:`\boldsymbol\phi_i = (\phi_{w,i}, \phi_{v,i})` (tip deflection 1, so ``q`` is the
tip deflection over ``L``) and the hub-frame position

.. math::
    \mathbf r = (R_H + s - u)\,\mathbf e_s + v\,\mathbf e_y + w\,\mathbf e_n,\qquad
    \mathbf e_s = \cos\beta_p\,\mathbf x + \sin\beta_p\,\mathbf z,\quad
    \mathbf e_n = -\sin\beta_p\,\mathbf x + \cos\beta_p\,\mathbf z,

turning at :math:`\dot\theta` about ``z``, the kinetic energy, the bending energy
:math:`\tfrac12\int\boldsymbol\kappa^T\mathbf E\boldsymbol\kappa\,ds` (curvature in the
section axes to third order, :math:`\boldsymbol\kappa = \boldsymbol\kappa_0 + \tfrac12
(\boldsymbol\psi'\cdot\boldsymbol\kappa_0)\boldsymbol\psi'`) and the work of the
centrifugal tension (PM) give, in units of ``m_b L^2/2``, exactly the generalized
Lagrangian of :mod:`rotbeam.models.single` with the weighted integrals below (single mode;
the N-mode tensors of :mod:`rotbeam.models.nmode` are the same with index pairs). The
derivation is checked by :func:`rotbeam.coefficients.symbolic.derive_blade`.

Notation: ``mu = m / m_bar`` (``m_bar = m_b / L``), ``<f> = int_0^1 mu f dzeta + tau f(1)``
with ``tau = M_tip / m_b``, ``r = zeta + delta``, ``c = cos beta_p``, ``s = sin beta_p``,
``g = phi_w'^2 + phi_v'^2`` (the shortening rate ``u' = g q^2/2 + g^2 q^4/8``),
``G = int_0^zeta g``, ``H = int_0^zeta g^2``, ``F = int_zeta^1 mu r + tau (1 + delta)``
(centrifugal tension over ``m_bar L^2 theta_dot^2 cos^2 beta_p``), ``E_hat = E / EI_ref``:

========  =============================================  ===========================
beta_1    c^2 <r^2> + I_H / (m_b L^2)                     rigid inertia
beta_2    <phi_v^2 + s^2 phi_w^2>                         in-plane softening
beta_3    2 c <r phi_v>                                   hub coupling (edgewise)
beta_4    <phi_w^2 + phi_v^2> + rotary inertia            v_dot^2 + w_dot^2
beta_5    int phi''^T E_hat phi''                         linear bending
beta_6    int (phi'.phi'') (phi'^T E_hat phi'')           nonlinear bending
beta_7    c^2 int g F                                     PM, q^2
beta_8    c^2/4 int g^2 F                                 PM, q^4
beta_9    c^2 <r G>                                       KM, q^2
beta_10   c^2/4 <G^2>                                     KM, u^2 theta_dot^2
beta_11   c^2/4 <r H>                                     KM, q^4
beta_12   c <phi_v G>                                     KM, theta_dot q^2 q_dot
beta_13   <G^2>                                           KM, u_dot^2
========  =============================================  ===========================

Edgewise (``phi_w = 0``, no precone) this is the paper's beam with weights; flapwise
(``phi_v = 0``) ``beta_3 = beta_12 = 0``: no hub-angle coupling, no ``-m Omega^2 v``
softening (only the precone's ``s^2``), while the shortening still works against the
tension (``beta_7 ... beta_11``). For a uniform blade every entry equals
:func:`rotbeam.mode_coefficients` (``tests/test_blade_coefficients.py``, to 1e-10).

Left out, as in the linear modes (vibration about the straight blade): with precone,
the terms odd in ``q`` (the steady coning load ``-2 c s <r phi_w> theta_dot^2 q`` and
its cubic companion), and in the N-mode tensors the precone's Coriolis coupling
``2 s theta_dot (v w_dot - v_dot w)`` (it cancels for one mode).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import _validate as v
from ..blade.beam import BeamHub
from ..blade.description import Blade
from ..errors import InputError
from ..modes.cantilever import cantilever_mode
from ..modes.fem import Discretisation
from ..modes.rotating import DEFAULT_MODES, BladeModes, blade_modes, ordinal
from ..quadrature import nodes_for_wavenumber
from .betas import BETA_NAMES, Coefficients
from .tensors import symmetric_part

__all__ = [
    "BladeBasis",
    "ModeShapes",
    "blade_basis",
    "cantilever_shapes",
    "mode_shapes",
]

_INNER = 6  # fewest Gauss points of the nested integrals on [element start, zeta] (g^2: degree 8)
Shape = Callable[[np.ndarray, int], np.ndarray]


@dataclass(frozen=True, eq=False)
class ModeShapes:
    """A modal basis in the rotor-plane frame, with the span rule that integrates it.

    Attributes
    ----------
    shape : callable
        ``shape(zeta, derivative) -> (mode, 2, point)``: components ``(w, v)`` (m per m of
        tip deflection) and their ``zeta``-derivatives, ``derivative`` in 0..2.
    breaks : ndarray
        Element boundaries on [0, 1] (every property station among them); the shapes
        are smooth between breaks.
    points : int
        Gauss-Legendre points per element.
    labels : tuple of str
        "1st flap", "1st edge", ... (one per mode).
    rpm : float
        Rotor speed the shapes belong to (rpm).
    """

    shape: Shape
    breaks: np.ndarray
    points: int
    labels: tuple[str, ...]
    rpm: float = 0.0

    @property
    def n_modes(self) -> int:
        return len(self.labels)


def mode_shapes(modes: BladeModes, *, points: int = 6) -> ModeShapes:
    """The finite-element modes as a basis (6 points per element integrate every
    polynomial product of the coefficients exactly: degree <= 11)."""
    return ModeShapes(modes.shape, modes.matrices.nodes, points, modes.labels, modes.rpm)


def cantilever_shapes(
    indices: Sequence[int], direction: str = "edge", *, points: int | None = None
) -> ModeShapes:
    """Closed-form clamped-free modes ``indices`` bending ``direction`` ("edge" or "flap").

    The uniform beam's exact basis: with it a uniform blade reproduces
    :func:`rotbeam.mode_coefficients` to round-off.
    """
    if direction not in ("edge", "flap"):
        raise InputError(f"direction: must be 'edge' or 'flap', got {direction!r}")
    shapes = [cantilever_mode(i) for i in indices]
    comp = 1 if direction == "edge" else 0

    def shape(zeta: np.ndarray, derivative: int = 0) -> np.ndarray:
        zeta = np.atleast_1d(np.asarray(zeta, dtype=float))
        out = np.zeros((len(shapes), 2, zeta.size))
        for i, s in enumerate(shapes):
            out[i, comp] = s(zeta, derivative)
        return out

    n = points if points is not None else nodes_for_wavenumber(shapes[-1].k)
    labels = tuple(f"{ordinal(i)} {direction}" for i in indices)
    return ModeShapes(shape, np.array([0.0, 1.0]), n, labels)


def _rotated(blade: Blade, zeta: np.ndarray, flap: np.ndarray, edge: np.ndarray, twist):
    """``(ww, wv, vv)`` of ``diag(flap, edge)`` turned by ``twist + pitch`` (as the FE)."""
    theta = np.radians(np.interp(zeta, blade.span, twist) + blade.pitch)
    c, s = np.cos(theta), np.sin(theta)
    f, e = np.interp(zeta, blade.span, flap), np.interp(zeta, blade.span, edge)
    return f * c * c + e * s * s, (f - e) * s * c, f * s * s + e * c * c


@dataclass(frozen=True, eq=False)
class _Samples:
    """The basis and the blade's properties at the span rule's points."""

    zeta: np.ndarray
    w: np.ndarray  # d zeta weights
    mu_w: np.ndarray  # mu * w
    phi: np.ndarray  # (mode, 2, point)
    d1: np.ndarray
    d2: np.ndarray
    tip: tuple[np.ndarray, np.ndarray]  # phi(1), phi'(1): (mode, 2)
    stiffness: np.ndarray  # (3, point): E_hat ww, wv, vv
    rotary: np.ndarray  # (3, point): rotary inertia / (m_bar L^2), ww, wv, vv
    tip_rotary: np.ndarray  # (3,) tip rotary inertia / (m_b L^2)
    F: np.ndarray  # tension over m_bar L^2 theta_dot^2 cos^2 (point,)
    g_in: np.ndarray  # (mode, mode, point, inner) g_ij at the nested rule's points
    w_in: np.ndarray  # (point, inner) weights of the inner rule on [element start, zeta_p]
    G: np.ndarray  # (mode, mode, point)
    element: np.ndarray  # element of each point
    tau: float
    delta: float


def _samples(blade: Blade, basis: ModeShapes, ei_ref: float) -> _Samples:
    L = blade.length
    m_b = blade.mass
    m_bar = m_b / L
    breaks = np.asarray(basis.breaks, dtype=float)
    missing = np.setdiff1d(blade.span, breaks)
    if missing.size:  # properties must be smooth inside every element
        breaks = np.union1d(breaks, blade.span)
    x, wx = np.polynomial.legendre.leggauss(basis.points)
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
    g2, w2 = np.polynomial.legendre.leggauss(2)

    def piece(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        z = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * g2
        f = np.interp(z, blade.span, blade.mass_per_length) / m_bar * (z + delta)
        return 0.5 * (b - a) * (f @ w2)

    per_element = piece(breaks[:-1], breaks[1:])
    after = np.concatenate([np.cumsum(per_element[::-1])[::-1][1:], [0.0]])  # elements > e
    F = piece(zeta, breaks[element + 1]) + after[element] + tau * (1.0 + delta)
    # nested rule on [0, zeta_p]: the previous elements' outer points plus an inner rule
    # on [start of element, zeta_p]
    inner = max(_INNER, basis.points)
    xin, win = np.polynomial.legendre.leggauss(inner)
    xin, win = 0.5 * (xin + 1.0), 0.5 * win
    start = breaks[element]
    z_in = start[:, None] + (zeta - start)[:, None] * xin
    d1_in = basis.shape(z_in.ravel(), 1).reshape(phi.shape[0], 2, zeta.size, inner)
    g_in = np.einsum("iapk,japk->ijpk", d1_in, d1_in)
    w_in = (zeta - start)[:, None] * win
    g = np.einsum("iap,jap->ijp", d1, d1)
    elem_int = np.zeros(g.shape[:2] + (le.size,))
    # numpy's stub rejects a tuple of slices and an index array here (valid at run time)
    np.add.at(elem_int, (slice(None), slice(None), element), g * w)  # type: ignore[arg-type]
    before = np.concatenate([np.zeros(g.shape[:2] + (1,)), np.cumsum(elem_int, axis=-1)], axis=-1)
    G = np.einsum("ijpk,pk->ijp", g_in, w_in) + before[..., element]
    stiff = np.array(_rotated(blade, zeta, blade.flap_stiffness, blade.edge_stiffness, blade.twist))
    jf, je, jt = blade.section_inertias()
    rot = np.array(_rotated(blade, zeta, jf, je, jt)) / (m_bar * L * L)
    tt = math.radians(blade.twist[-1] + blade.pitch)
    ct, st = math.cos(tt), math.sin(tt)
    jft, jet = blade.tip_flap_inertia, blade.tip_edge_inertia
    tip_rot = np.array(
        [jft * ct * ct + jet * st * st, (jft - jet) * st * ct, jft * st * st + jet * ct * ct]
    ) / (m_b * L * L)
    return _Samples(
        zeta,
        w,
        mu * w,
        phi,
        d1,
        d2,
        tip,
        stiff / ei_ref,
        rot,
        tip_rot,
        F,
        g_in,
        w_in,
        G,
        element,
        tau,
        delta,
    )


def _quadratic(form: np.ndarray, a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """``sum_p weight a_i^T [[ww, wv], [wv, vv]] b_j`` -> (i, j)."""
    ww, wv, vv = form
    return (
        np.einsum("ip,jp,p->ij", a[:, 0], b[:, 0], ww * weight)
        + np.einsum("ip,jp,p->ij", a[:, 1], b[:, 1], vv * weight)
        + np.einsum("ip,jp,p->ij", a[:, 0], b[:, 1], wv * weight)
        + np.einsum("ip,jp,p->ij", a[:, 1], b[:, 0], wv * weight)
    )


def _tensors(blade: Blade, basis: ModeShapes, ei_ref: float) -> dict[str, np.ndarray]:
    """beta2 ... beta13 as tensors over the basis (module docstring), and beta1."""
    s = _samples(blade, basis, ei_ref)
    beta = math.radians(blade.precone)
    c, sn = math.cos(beta), math.sin(beta)
    r = s.zeta + s.delta
    mw, w, tau = s.mu_w, s.w, s.tau
    tip_phi, tip_d1 = s.tip
    g = np.einsum("iap,jap->ijp", s.d1, s.d1)
    G1 = np.einsum("ijp,p->ij", g, w)  # G(1)
    pw, pv = s.phi[:, 0], s.phi[:, 1]
    t: dict[str, np.ndarray] = {}
    t["beta1"] = np.array(c * c * (np.sum(mw * r * r) + tau * (1.0 + s.delta) ** 2))
    t["beta2"] = np.einsum("ip,jp,p->ij", pv, pv, mw) + sn * sn * np.einsum(
        "ip,jp,p->ij", pw, pw, mw
    )
    t["beta2"] += tau * (
        np.outer(tip_phi[:, 1], tip_phi[:, 1]) + sn * sn * np.outer(tip_phi[:, 0], tip_phi[:, 0])
    )
    t["beta3"] = (
        2.0 * c * (np.einsum("ip,p->i", pv, mw * r) + tau * (1.0 + s.delta) * tip_phi[:, 1])
    )
    t["beta4"] = (
        np.einsum("iap,jap,p->ij", s.phi, s.phi, mw)
        + tau * tip_phi @ tip_phi.T
        + _quadratic(s.rotary, s.d1, s.d1, w)
        + _quadratic(s.tip_rotary[:, None], tip_d1[:, :, None], tip_d1[:, :, None], np.ones(1))
    )
    t["beta5"] = _quadratic(s.stiffness, s.d2, s.d2, w)
    dot12 = np.einsum("iap,jap->ijp", s.d1, s.d2)  # phi_i' . phi_j''
    ww, wv, vv = s.stiffness
    ed2 = np.stack([ww * s.d2[:, 0] + wv * s.d2[:, 1], wv * s.d2[:, 0] + vv * s.d2[:, 1]], 1)
    e12 = np.einsum("kap,lap->klp", s.d1, ed2)  # phi_k'^T E_hat phi_l''
    t["beta6"] = symmetric_part(
        np.einsum("ijp,klp,p->ijkl", dot12, e12, w, optimize=True), (0, 1, 2, 3)
    )
    c2 = c * c
    t["beta7"] = c2 * np.einsum("ijp,p->ij", g, s.F * w)
    t["beta8"] = 0.25 * c2 * np.einsum("ijp,klp,p->ijkl", g, g, s.F * w, optimize=True)
    t["beta9"] = c2 * (np.einsum("ijp,p->ij", s.G, mw * r) + tau * (1.0 + s.delta) * G1)
    GG = np.einsum("ijp,klp,p->ijkl", s.G, s.G, mw, optimize=True) + tau * np.einsum(
        "ij,kl->ijkl", G1, G1
    )
    t["beta10"] = 0.25 * c2 * symmetric_part(GG, (0, 1, 2, 3))
    t["beta11"] = 0.25 * c2 * symmetric_part(_r_h(s, g, r), (0, 1, 2, 3))
    vG = np.einsum("ijp,kp,p->ijk", s.G, pv, mw) + tau * np.einsum("ij,k->ijk", G1, tip_phi[:, 1])
    Gv = np.einsum("ip,jkp,p->ijk", pv, s.G, mw) + tau * np.einsum("i,jk->ijk", tip_phi[:, 1], G1)
    b12 = c * (2.0 * vG - Gv)
    t["beta12"] = 0.5 * (b12 + b12.transpose(0, 2, 1))
    t["beta13"] = GG
    for arr in t.values():
        arr.flags.writeable = False
    return t


def _r_h(s: _Samples, g: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``<r H_ijkl>``, ``H = int_0^zeta g_ij g_kl``, as sums of positive-weight products.

    ``H(zeta_p)`` = the elements before ``p`` (outer points) + the inner rule; the
    outer part regroups as ``sum_q w_q g g (q) S(q)`` with ``S`` the weight of all
    points in later elements (and the tip).
    """
    n = g.shape[0]
    weight = s.mu_w * r
    element = s.element
    per_element = np.bincount(element, weight)
    after = np.concatenate([np.cumsum(per_element[::-1])[::-1][1:], [0.0]])
    outer_w = s.w * (after[element] + s.tau * (1.0 + s.delta))
    y = (g * np.sqrt(outer_w)).reshape(n * n, -1)
    out = y @ y.T
    # the inner rules of the points' own elements
    win = weight[:, None] * s.w_in
    z = (s.g_in * np.sqrt(win)).reshape(n * n, -1)
    out += z @ z.T
    return out.reshape((n,) * 4)


@dataclass(frozen=True, eq=False)
class BladeBasis:
    """The modal basis of one blade and its shortening-model coefficients.

    A coefficient source (:class:`rotbeam.models.single.CoefficientSource`) for
    :func:`rotbeam.hub_beam_model` and :func:`rotbeam.models.nmode.multimode_model`:
    ``coefficients(i)`` gives mode ``i``'s betas, ``tensors(n)`` the N-mode tensors,
    ``scales`` the reference beam whose ``m_b L^2``, ``EI_ref / (m_bar L^4)`` and
    ``R_H / L`` the betas are made with.

    Parameters
    ----------
    blade : Blade
        The description.
    shapes : ModeShapes
        The modal basis.
    modes : BladeModes or None
        The finite-element modes (``None`` for a closed-form basis).
    hub_inertia : float
        ``I_H`` (kg m^2) in ``beta_1`` (held-speed results do not depend on it).
    """

    blade: Blade
    shapes: ModeShapes
    modes: BladeModes | None = None
    hub_inertia: float = 0.0

    @property
    def labels(self) -> tuple[str, ...]:
        return self.shapes.labels

    @property
    def rpm(self) -> float:
        return self.shapes.rpm

    def index(self, mode: int | str) -> int:
        """1-based index of a basis mode.

        Parameters
        ----------
        mode : int or str
            A label ("1st edge", as ``rotbeam campbell`` prints it) or a number.

        Returns
        -------
        int
            The index, 1-based.
        """
        if isinstance(mode, str):
            text = mode.strip()
            if text.isdigit():
                mode = int(text)
            else:
                for i, label in enumerate(self.labels):
                    if label.lower() == " ".join(text.lower().split()):
                        return i + 1
                raise InputError(
                    f"mode: must be one of {', '.join(repr(x) for x in self.labels)} "
                    f"or 1..{len(self.labels)}, got {text!r}"
                )
        return v.integer("mode", mode, minimum=1, maximum=len(self.labels))

    def family(self, mode: int | str) -> str:
        """The family that names a basis mode.

        Parameters
        ----------
        mode : int or str
            Label or 1-based number.

        Returns
        -------
        str
            ``"flap"`` or ``"edge"``.
        """
        return self.labels[self.index(mode) - 1].split()[-1]

    @property
    def reference_stiffness(self) -> float:
        """``EI_ref`` (N m^2): the span mean of the edgewise stiffness (the paper's
        bending direction); only the products ``beta^2 beta_5``, ``beta^2 beta_6``
        are physical."""
        b = self.blade
        return float(np.trapezoid(b.edge_stiffness, b.span))

    @property
    def scales(self) -> BeamHub:
        """The reference uniform beam: the blade's ``L``, ``m_b``, ``R_H``; ``EI_ref``."""
        b = self.blade
        return BeamHub(
            length=b.length,
            flexural_rigidity=self.reference_stiffness,
            mass_per_length=b.mass / b.length,
            hub_radius=b.hub_radius,
            hub_mass=0.0,
            hub_inertia=self.hub_inertia,
        )

    @cached_property
    def _all(self) -> dict[str, np.ndarray]:
        return _tensors(self.blade, self.shapes, self.reference_stiffness)

    def coefficients(self, mode: int | str = 1) -> Coefficients:
        """beta_1 ... beta_13 of one basis mode (the diagonal of the tensors).

        Parameters
        ----------
        mode : int or str
            Label or 1-based number.

        Returns
        -------
        Coefficients
            The mode's betas and frequency scales.

        Notes
        -----
        ``omega_n = sqrt(beta^2 beta_5 / beta_4)`` is the mode's nonrotating Rayleigh
        frequency (rad/s); ``k = (beta_5 / beta_4)^(1/4)``, both as for the uniform
        beam (where they are the clamped-free ``k_i`` and ``k_i^2 beta``).
        """
        i = self.index(mode) - 1
        t = self._all
        scale = self.scales
        values = {"beta1": float(t["beta1"]) + scale.hub_inertia_value / scale.inertia_scale}
        for name in BETA_NAMES[1:]:
            a = t[name]
            values[name] = float(a[(i,) * a.ndim])
        k = (values["beta5"] / values["beta4"]) ** 0.25
        return Coefficients(
            mode=i + 1,
            k=k,
            delta=scale.delta,
            beta_squared=scale.beta_squared,
            omega_n=k * k * math.sqrt(scale.beta_squared),
            **values,
        )

    def tensors(self, n_modes: int | None = None) -> dict[str, np.ndarray]:
        """The tensors ``"beta2" ... "beta13"`` over the first basis modes.

        Parameters
        ----------
        n_modes : int or None
            Modes (all by default).

        Returns
        -------
        dict
            Name -> ndarray.
        """
        n = (
            len(self.labels)
            if n_modes is None
            else v.integer("n_modes", n_modes, minimum=1, maximum=len(self.labels))
        )
        full = self._all
        return {name: full[name][(slice(0, n),) * full[name].ndim] for name in BETA_NAMES[1:]}

    @cached_property
    def table(self) -> list[dict]:
        """JSON-ready single-mode coefficients of every basis mode, with labels."""
        return [
            {"label": label, **self.coefficients(i + 1).to_dict()}
            for i, label in enumerate(self.labels)
        ]


def blade_basis(
    blade: Blade,
    rpm: float | None = None,
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
    hub_inertia: float = 0.0,
) -> BladeBasis:
    """The blade's linear modes at ``rpm`` as the shortening models' basis.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : float or None
        Rotor speed (rpm) of the modes; ``None`` takes the file's (0 if none). At a
        held speed, the modes at that speed make the single-mode linear frequency of
        PM and KM equal the blade's own (Campbell) frequency.
    n_modes : int
        Modes in the basis (ascending frequency).
    discretisation : Discretisation
        The finite-element mesh.
    hub_inertia : float
        ``I_H`` (kg m^2), >= 0, for ``beta_1``.

    Returns
    -------
    BladeBasis
        The basis and its coefficients (computed on first use).

    Examples
    --------
    >>> from rotbeam import TABLE2, mode_coefficients
    >>> from rotbeam.blade import blade_from_beam
    >>> b = blade_basis(blade_from_beam(TABLE2), 0.0, n_modes=2)
    >>> b.labels, round(b.coefficients("1st edge").beta7, 5)
    (('1st flap', '1st edge'), 0.34742)
    """
    hub_inertia = v.real("hub_inertia", hub_inertia, minimum=0.0, strict=False)
    modes = blade_modes(blade, rpm, n_modes=n_modes, discretisation=discretisation)
    return BladeBasis(blade, mode_shapes(modes), modes, hub_inertia)
