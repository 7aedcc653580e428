r"""Independent SymPy derivation of every variant's equations of motion.

This module does not use the beta definitions of :mod:`rotbeam.coefficients.betas` nor
the generalized form of :mod:`rotbeam.models.single`. It starts from the kinematics:

* the inextensibility condition (eq. 13), expanded by SymPy to
  ``u_s = v_s^2/2 + v_s^4/8`` (eq. 14);
* the hub-frame position ``(R_H + s - u) i + v j`` (KM, KPM) or ``(R_H + s) i + v j``
  (CM, PM), differentiated in the rotating frame, *including* the
  ``2 theta_dot v u_dot`` cross term (errata E5);
* the bending energy ``EI/2 v_ss^2 (1 + v_s^2)`` (errata E2; linear for CM);
* the centrifugal potential ``int N(s) u_s ds`` with the tension
  ``N = rho theta_dot^2 int_s^l (R_H + x) dx`` (PM, KPM; errata E3).

It keeps the Lagrangian to fourth order in ``(q, q_dot)`` as the paper does, turns
each monomial's spanwise integrand into a number by quadrature over the sampled
mode, and applies Lagrange's equations with :class:`sympy.physics.mechanics.LagrangesMethod`.
Tests compare the result, monomial by monomial and as mass matrix and forcing,
with the numeric model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from types import SimpleNamespace
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..modes.cantilever import CantileverMode, cantilever_mode
from ..quadrature import Rule, gauss_rule, nodes_for_wavenumber

if TYPE_CHECKING:
    from .basis import BladeBasis

__all__ = ["SymbolicModel", "derive", "derive_blade", "mode_samples", "section_curvature"]

# What each variant puts into the Lagrangian (paper section 2): the data of Table 1
# restated physically, independent of the beta bookkeeping.
_PHYSICS = {
    "CM": dict(kinetic_shortening=False, potential_shortening=False, nonlinear_bending=False),
    "PM": dict(kinetic_shortening=False, potential_shortening=True, nonlinear_bending=True),
    "KM": dict(kinetic_shortening=True, potential_shortening=False, nonlinear_bending=True),
    "KPM": dict(kinetic_shortening=True, potential_shortening=True, nonlinear_bending=True),
}

_z = sp.Symbol("zeta", nonnegative=True)
_q, _qd, _thd = sp.symbols("q q_dot theta_dot", real=True)
_eps = sp.Symbol("epsilon")
_phi, _G, _H = (sp.Function(n)(_z) for n in ("phi", "G", "H"))


def mode_samples(mode: CantileverMode, delta: float, n: int) -> tuple[SimpleNamespace, Rule]:
    """The mode and its nested integrals at the nodes of an ``n``-point rule.

    The derivation's own sampling, independent of :mod:`rotbeam.coefficients.tensors`:
    the paper's single-mode integrands evaluated on one Gauss rule, the nested
    integrals ``G``, ``H`` by the rule's running integral.

    Parameters
    ----------
    mode : CantileverMode
        The mode shape.
    delta : float
        ``R_H / l`` (-).
    n : int
        Gauss-Legendre nodes.

    Returns
    -------
    samples : types.SimpleNamespace
        ``zeta, phi, d1, d2, F, G, H, delta`` at the nodes (eqs. 14, 17), with the
        dimensionless centrifugal force ``F = delta (1 - zeta) + (1 - zeta^2)/2``.
    rule : Rule
        The quadrature rule on [0, 1].
    """
    rule = gauss_rule(n)
    z = rule.x
    s = SimpleNamespace(
        zeta=z,
        delta=delta,
        phi=mode(z),
        d1=mode(z, 1),
        d2=mode(z, 2),
        F=delta * (1.0 - z) + 0.5 * (1.0 - z**2),
        G=rule.running(lambda x: mode(x, 1) ** 2),
        H=rule.running(lambda x: mode(x, 1) ** 4),
    )
    return s, rule


@dataclass(frozen=True)
class SymbolicModel:
    """The result of :func:`derive`.

    Parameters
    ----------
    lagrangian_terms : dict
        ``{monomial in (theta_dot, q, q_dot): coefficient}`` of L, in SI units.
    mass_matrix : sympy.Matrix
        2x2 mass matrix in ``(theta, q)`` from Lagrange's equations (kg m^2).
    forcing : sympy.Matrix
        Right-hand side ``M x'' = forcing`` with the torque symbol ``T``.
    states : tuple
        The SymPy symbols ``(q, q_dot, theta_dot, T)`` to substitute.
    """

    lagrangian_terms: dict
    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    states: tuple


def shortening_series() -> sp.Expr:
    """``u_s`` from ``(1 - u_s)^2 + v_s^2 = 1`` to fourth order in ``v_s`` (eq. 14)."""
    w = sp.Symbol("v_s")
    exact = 1 - sp.sqrt(1 - w**2)  # the root with u_s -> 0 as v_s -> 0
    return sp.series(exact, w, 0, 6).removeO()


def _spanwise_lagrangian(name: str, beam: Blade) -> sp.Expr:
    """Integrand over ``zeta`` of L (SI units per unit zeta), in plain symbols."""
    flags = _PHYSICS[name]
    l, rho, EI, R = (
        sp.nsimplify(x)
        for x in (beam.length, beam.mean_mass_per_length, beam.flexural_rigidity, beam.hub_radius)
    )
    w = sp.Symbol("v_s")
    us_of = sp.Lambda(w, shortening_series())
    d1 = sp.diff(_phi, _z)
    v_s = d1 * _q  # dv/ds with v = l phi q and s = l zeta
    v_ss = sp.diff(_phi, _z, 2) * _q / l
    # u/l = q^2 G/2 + q^4 H/8 with G' = phi'^2, H' = phi'^4: check it against the series.
    u = l * (_q**2 * _G / 2 + _q**4 * _H / 8)
    du_dz = sp.diff(u / l, _z).subs({sp.diff(_G, _z): d1**2, sp.diff(_H, _z): d1**4})
    assert sp.expand(du_dz - us_of(v_s)) == 0, "u(zeta) does not integrate eq. (14)"
    u_dot = sp.diff(u, _q) * _qd
    s = l * _z
    x = R + s - (u if flags["kinetic_shortening"] else 0)
    y = l * _phi * _q
    x_dot = -(u_dot if flags["kinetic_shortening"] else 0)
    y_dot = l * _phi * _qd
    vx, vy = x_dot - _thd * y, y_dot + _thd * x  # inertial velocity, hub components
    kinetic = rho / 2 * (vx**2 + vy**2) * l
    bend = EI / 2 * v_ss**2 * (1 + (v_s**2 if flags["nonlinear_bending"] else 0)) * l
    potential = bend
    if flags["potential_shortening"]:
        xi = sp.Symbol("xi")
        tension = rho * _thd**2 * sp.integrate(R + xi, (xi, s, l))
        potential += tension * us_of(v_s) * l
    return kinetic - potential


def _truncate(expr: sp.Expr, order: int = 4) -> sp.Expr:
    """Keep the terms of total degree <= ``order`` in ``(q, q_dot)``."""
    scaled = sp.expand(expr.subs({_q: _eps * _q, _qd: _eps * _qd}, simultaneous=True))
    return sum(scaled.coeff(_eps, n) for n in range(order + 1))


@lru_cache(maxsize=32)
def derive(name: str, mode: int = 1, beam: Blade = TABLE2) -> SymbolicModel:
    """Derive variant ``name``'s equations of motion for one mode, independently.

    Parameters
    ----------
    name : {"CM", "PM", "KM", "KPM"}
    mode : int
        Assumed cantilever mode (``phi(1) = 1``).
    beam : Blade
    """
    density = _truncate(_spanwise_lagrangian(name.upper(), beam))
    poly = sp.Poly(density, _thd, _q, _qd)
    shape = cantilever_mode(mode)
    samples, rule = mode_samples(shape, beam.delta, nodes_for_wavenumber(shape.k))
    fields = (_z, _phi, sp.diff(_phi, _z), sp.diff(_phi, _z, 2), _G, _H)
    plain = sp.symbols("z p p1 p2 g h")
    arrays = (samples.zeta, samples.phi, samples.d1, samples.d2, samples.G, samples.H)
    terms: dict = {}
    for powers, integrand in zip(poly.monoms(), poly.coeffs()):
        # Highest derivatives first so phi' is not replaced inside phi''.
        f = integrand.subs(list(zip(fields[::-1], plain[::-1])))
        values = sp.lambdify(plain, f, "numpy")(*arrays)
        value = float(rule.integrate(np.broadcast_to(values, rule.x.shape)))
        monomial = _thd ** powers[0] * _q ** powers[1] * _qd ** powers[2]
        terms[monomial] = value
    terms[_thd**2] = terms.get(_thd**2, 0.0) + 0.5 * beam.hub_inertia_value

    theta, q = dynamicsymbols("theta q")
    theta_d, q_d = dynamicsymbols("theta q", 1)
    torque = sp.Symbol("T")
    lag = sum(
        sp.Float(c) * m.subs({_thd: theta_d, _q: q, _qd: q_d}, simultaneous=True)
        for m, c in terms.items()
    )
    frame_free = LagrangesMethod(lag, [theta, q], forcelist=None)
    frame_free.form_lagranges_equations()
    mass = frame_free.mass_matrix
    forcing = frame_free.forcing + sp.Matrix([torque, 0])
    subs_back = {theta_d: _thd, q_d: _qd, q: _q}
    return SymbolicModel(
        lagrangian_terms=terms,
        mass_matrix=mass.subs(subs_back),
        forcing=forcing.subs(subs_back),
        states=(_q, _qd, _thd, torque),
    )


# --- Real blades: variable properties, flap and edge, precone -----------------------------

_w, _v, _w1, _v1, _w2, _v2 = sp.symbols("w v w1 v1 w2 v2", real=True)
_Gs, _Hs, _mu, _F, _B = sp.symbols("G H mu F B", real=True)
_Eww, _Ewv, _Evv, _Jww, _Jwv, _Jvv = sp.symbols("E_ww E_wv E_vv J_ww J_wv J_vv", real=True)
_r = sp.Symbol("r", positive=True)
_cb, _sb = sp.symbols("c s", real=True)


@lru_cache(maxsize=4)
def section_curvature(order: int = 3) -> tuple[sp.Expr, sp.Expr]:
    """Curvature ``(kappa_w, kappa_v)`` of an inextensible blade in its section axes.

    The section axes follow the tangent ``t = (1 - u', v', w')`` by the smallest rotation
    from the blade axis (Rodrigues: ``R x = x cos a + (e_s x t) x x + (e_s x t)((e_s x t).x)
    / (1 + cos a)``, ``cos a = 1 - u'``); the curvature components are ``r'' . R e``. Series
    to ``order`` in the slopes ``(w', v') = (w1, v1)`` with curvatures ``(w2, v2)``.
    """
    e = sp.Symbol("epsilon")
    us = shortening_series().subs(sp.Symbol("v_s"), sp.sqrt(_v1**2 + _w1**2))
    us = sp.expand(us)
    # u'' by the chain rule on u'(v', w'): d/ds = v'' d/dv' + w'' d/dw'
    uss = sp.diff(us, _v1) * _v2 + sp.diff(us, _w1) * _w2
    t = sp.Matrix([1 - us, _v1, _w1])  # components along (e_s, e_y, e_n)
    rss = sp.Matrix([-uss, _v2, _w2])
    axis = sp.Matrix([1, 0, 0]).cross(t)
    cos_a = 1 - us

    def rotate(x: sp.Matrix) -> sp.Matrix:
        return x * cos_a + axis.cross(x) + axis * axis.dot(x) / (1 + cos_a)

    scale = {_v1: e * _v1, _w1: e * _w1, _v2: e * _v2, _w2: e * _w2}
    out = []
    for x in (sp.Matrix([0, 0, 1]), sp.Matrix([0, 1, 0])):  # w (e_n), then v (e_y)
        k = rss.dot(rotate(x)).subs(scale, simultaneous=True)
        series = sp.series(k, e, 0, order + 1).removeO()
        out.append(sp.expand(series.subs(e, 1)))
    return out[0], out[1]


@lru_cache(maxsize=16)
def _blade_density(name: str, precone: float) -> tuple[sp.Expr, sp.Expr]:
    """Spanwise Lagrangian density over ``zeta`` (units ``m_b L^2 / 2``, ``L = 1``) of the
    blade, and the tip mass's (per unit ``M_tip / m_b``), in plain symbols."""
    flags = _PHYSICS[name]
    c, s = sp.cos(sp.rad(sp.nsimplify(precone))), sp.sin(sp.rad(sp.nsimplify(precone)))
    g = (_v1**2 + _w1**2) * _q**2
    us = sp.expand(shortening_series().subs(sp.Symbol("v_s"), sp.sqrt(g)))  # u'(zeta)
    u = _q**2 * _Gs / 2 + _q**4 * _Hs / 8  # check below: u' = dG/dzeta = g, dH = g^2
    du = sp.expand(_q**2 * (_v1**2 + _w1**2) / 2 + _q**4 * (_v1**2 + _w1**2) ** 2 / 8)
    assert sp.expand(du - us) == 0, "u(zeta) does not integrate the inextensibility condition"
    u_dot = sp.diff(u, _q) * _qd
    ks = 1 if flags["kinetic_shortening"] else 0
    v, w = _v * _q, _w * _q
    v_dot, w_dot = _v * _qd, _w * _qd
    # hub frame (x radial in the plane of rotation, y in it, z along the axis); the blade
    # axis e_s = (c, 0, s), its normal e_n = (-s, 0, c); theta_dot about z
    along = _r - ks * u
    pos = sp.Matrix([along * c - w * s, v, along * s + w * c])
    rel = sp.Matrix([-ks * u_dot * c - w_dot * s, v_dot, -ks * u_dot * s + w_dot * c])
    vel = rel + sp.Matrix([0, 0, _thd]).cross(pos)
    kinetic = sp.expand(vel.dot(vel))
    slope_rate = sp.Matrix([_w1, _v1]) * _qd
    rotary = (
        _Jww * slope_rate[0] ** 2 + 2 * _Jwv * slope_rate[0] * slope_rate[1]
    ) + _Jvv * slope_rate[1] ** 2
    kw, kv = section_curvature()
    if not flags["nonlinear_bending"]:
        kw, kv = _w2, _v2
    kw, kv = (
        k.subs({_w1: _w1 * _q, _v1: _v1 * _q, _w2: _w2 * _q, _v2: _v2 * _q}) for k in (kw, kv)
    )
    bend = _B * (_Eww * kw**2 + 2 * _Ewv * kw * kv + _Evv * kv**2)
    potential = bend
    if flags["potential_shortening"]:
        potential += 2 * c**2 * _thd**2 * _F * us
    density = _mu * kinetic + rotary - potential
    tip = kinetic
    return _truncate(density), _truncate(tip)


def derive_blade(name: str, basis: BladeBasis, mode: int | str = 1) -> dict:
    """Variant ``name``'s single-mode Lagrangian for a blade, derived independently.

    The kinematics of a preconed blade point (flap ``w``, edge ``v``, shortening ``u`` from
    inextensibility), the curvature in the section axes (:func:`section_curvature`), the
    stiffness tensor turned by twist and pitch, and the centrifugal tension from the
    finite-element assembly's own integral (:func:`rotbeam.modes.fem` tension), integrated
    over the span with the basis mode sampled; properties enter through ``mu(zeta)``,
    ``E(zeta)``, ``J(zeta)`` and the tip mass.

    Parameters
    ----------
    name : str
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    basis : BladeBasis
        The blade's modal basis (:class:`rotbeam.coefficients.basis.BladeBasis`).
    mode : int or str
        Mode number (1-based) or its label.

    Returns
    -------
    dict
        ``{monomial in (theta_dot, q, q_dot): coefficient}`` in units of ``m_b L^2/2``
        with ``beta^2`` factored out of the bending terms (symbol ``B``, set to 1 here so
        the coefficients of ``q^2`` and ``q^4`` are ``-beta_5`` and ``-beta_6``), and
        ``I_H = 0``.
    """
    from ..modes.fem import tension_per_omega2

    blade = basis.blade
    i = basis.index(mode) - 1
    density, tip = _blade_density(name.upper(), blade.precone)
    L, m_b = blade.length, blade.mass
    m_bar = m_b / L
    # span rule: Gauss points per piece between the basis breaks and the stations
    breaks = np.union1d(basis.shapes.breaks, blade.span)
    x, wx = np.polynomial.legendre.leggauss(8)
    lo, hi = breaks[:-1, None], breaks[1:, None]
    zeta = (lo + (hi - lo) * 0.5 * (x + 1)).ravel()
    wz = ((hi - lo) * 0.5 * wx).ravel()
    shape = [basis.shapes.full(zeta, k)[i] for k in range(3)]

    def nested(power: int) -> np.ndarray:
        """int_0^zeta (w'^2 + v'^2)^power at every point, piece by piece."""
        out = np.empty(zeta.size)
        for p, z in enumerate(zeta):
            edges = np.append(breaks[breaks < z], z)
            a, b = edges[:-1, None], edges[1:, None]
            pts = (a + (b - a) * 0.5 * (x + 1)).ravel()
            d1 = basis.shapes.full(pts, 1)[i]
            out[p] = np.sum(((d1[0] ** 2 + d1[1] ** 2) ** power) * ((b - a) * 0.5 * wx).ravel())
        return out

    th = np.radians(np.interp(zeta, blade.span, blade.twist) + blade.pitch)
    cs, sn = np.cos(th), np.sin(th)
    ef = np.interp(zeta, blade.span, blade.flap_stiffness)
    ee = np.interp(zeta, blade.span, blade.edge_stiffness)
    ei_ref = basis.reference_stiffness
    jf, je, jt = blade.section_inertias()
    ti = np.radians(np.interp(zeta, blade.span, jt) + blade.pitch)
    ci, si = np.cos(ti), np.sin(ti)
    jf, je = np.interp(zeta, blade.span, jf), np.interp(zeta, blade.span, je)
    cos2 = math.cos(math.radians(blade.precone)) ** 2
    values = {
        _r: zeta + blade.hub_radius / L,
        _mu: np.interp(zeta, blade.span, blade.mass_per_length) / m_bar,
        _w: shape[0][0],
        _v: shape[0][1],
        _w1: shape[1][0],
        _v1: shape[1][1],
        _w2: shape[2][0],
        _v2: shape[2][1],
        _Gs: nested(1),
        _Hs: nested(2),
        _F: tension_per_omega2(blade, zeta) / (cos2 * m_bar * L * L),
        _Eww: (ef * cs * cs + ee * sn * sn) / ei_ref,
        _Ewv: (ef - ee) * sn * cs / ei_ref,
        _Evv: (ef * sn * sn + ee * cs * cs) / ei_ref,
        _Jww: (jf * ci * ci + je * si * si) / (m_bar * L * L),
        _Jwv: (jf - je) * si * ci / (m_bar * L * L),
        _Jvv: (jf * si * si + je * ci * ci) / (m_bar * L * L),
        _B: 1.0,
    }
    one = np.array([1.0])
    end = [basis.shapes.full(one, k)[i][:, 0] for k in range(2)]
    at_tip = {
        _r: 1.0 + blade.hub_radius / L,
        _w: end[0][0],
        _v: end[0][1],
        _Gs: float(np.sum((shape[1][0] ** 2 + shape[1][1] ** 2) * wz)),
        _Hs: float(np.sum((shape[1][0] ** 2 + shape[1][1] ** 2) ** 2 * wz)),
    }
    tt = math.radians(blade.twist[-1] + blade.pitch)
    jt_f, jt_e = blade.tip_flap_inertia, blade.tip_edge_inertia
    tip_rot = (
        (jt_f * math.cos(tt) ** 2 + jt_e * math.sin(tt) ** 2) * end[1][0] ** 2
        + 2 * (jt_f - jt_e) * math.sin(tt) * math.cos(tt) * end[1][0] * end[1][1]
        + (jt_f * math.sin(tt) ** 2 + jt_e * math.cos(tt) ** 2) * end[1][1] ** 2
    ) / (m_b * L * L)
    tau = blade.tip_mass / m_b
    terms: dict = {}
    for expr, sample, weight in ((density, values, wz), (tip, at_tip, None)):
        poly = sp.Poly(expr, _thd, _q, _qd)
        for powers, integrand in zip(poly.monoms(), poly.coeffs()):
            free = sorted(integrand.free_symbols, key=str)
            f = sp.lambdify(free, integrand, "numpy")
            val = np.asarray(f(*(sample[s_] for s_ in free)), dtype=float)
            value = (
                float(np.sum(np.broadcast_to(val, wz.shape) * wz))
                if weight is not None
                else (tau * float(val))
            )
            monomial = _thd ** powers[0] * _q ** powers[1] * _qd ** powers[2]
            terms[monomial] = terms.get(monomial, 0.0) + value
    terms[_qd**2] = terms.get(_qd**2, 0.0) + tip_rot
    return terms
