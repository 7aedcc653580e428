r"""Independent SymPy derivation of every variant's equations of motion.

This module does not use the beta definitions of :mod:`rotbeam.coefficients` nor
the generalized form of :mod:`rotbeam.models`. It starts from the kinematics:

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

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from .coefficients import mode_samples
from .modes import cantilever_mode
from .properties import TABLE2, BeamHub
from .quadrature import nodes_for_wavenumber

__all__ = ["SymbolicModel", "derive"]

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


def _spanwise_lagrangian(name: str, beam: BeamHub) -> sp.Expr:
    """Integrand over ``zeta`` of L (SI units per unit zeta), in plain symbols."""
    flags = _PHYSICS[name]
    l, rho, EI, R = (
        sp.nsimplify(x)
        for x in (beam.length, beam.mass_per_length, beam.flexural_rigidity, beam.hub_radius)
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
def derive(name: str, mode: int = 1, beam: BeamHub = TABLE2) -> SymbolicModel:
    """Derive variant ``name``'s equations of motion for one mode, independently.

    Parameters
    ----------
    name : {"CM", "PM", "KM", "KPM"}
    mode : int
        Assumed cantilever mode (``phi(1) = 1``).
    beam : BeamHub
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
