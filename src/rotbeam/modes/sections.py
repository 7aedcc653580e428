r"""Energy densities of a section: the quadratic forms the finite elements integrate.

At each point of the span the kinetic energy, the elastic energy, the tension's energy
and the rest of the centrifugal potential are quadratic forms in ten local variables

.. math:: z = (w, w', w'', v, v', v'', \phi, \phi', u, u')

(derivatives along the span ``s``; :data:`VARIABLES`): ``T = z_t^T A_M z_t / 2``,
``U = z^T (A_E + \Omega^2 (A_G - A_S)) z / 2``. Derivation (rotbeam's frame, see
:mod:`rotbeam.blade.description`; the sections twist about the twist axis, by default
the shear centre): a point at section position ``p`` moves by
``(u - v'\rho_v - w'\rho_w,\; w - \phi\rho_v,\; v + \phi\rho_w)`` (along the span, out of
and in the plane of rotation), ``\rho = p - s`` its position from the twist axis ``s``;
the second-order stretch along the span of an in-section vector follows from its
staying normal to the deformed axis, ``\phi(w'\rho_v - v'\rho_w)``. With the precone
``\beta`` the potential of the centrifugal force is
``-\Omega^2/2 \int (X^2 + Y^2) dm`` with ``X = (r + X_s)\cos\beta - (p_w + W)\sin\beta``,
``Y = p_v + V``. Integrated over the section with its mass ``m``, the mass centre's
offset ``\delta`` from the twist axis and the second moments ``\Sigma`` (about the
reference axis) and ``\Sigma_s`` (about the twist axis), keeping every term to first
order in the offsets and the second moments where they multiply the twist alone (the
stretch of the mass centre by the slopes, ``-\rho_v v' - \rho_w w'``, is of second
order in its energy and goes with the rotary inertia):

* mass: ``m (u_t^2 + w_t^2 + v_t^2) - 2 m \delta_v w_t \phi_t + 2 m \delta_w v_t \phi_t
  + J_p \phi_t^2`` (``J_p = \mathrm{tr}\,\Sigma_s``) plus, as an option, the bending
  rotary inertia ``\Sigma_{s,vv} v_t'^2 + 2\Sigma_{s,wv} v_t' w_t' + \Sigma_{s,ww} w_t'^2``
  with the stretch it couples, ``- 2 m u_t (\delta_v v_t' + \delta_w w_t')``: the two
  are the square of the mass centre's motion along the span and come or go together
  (the cross term alone would be a negative rotary inertia);
* elastic: ``\kappa^T EI \kappa + GJ \phi'^2 + EA u'^2 - 2 EA u' (\tau_w w'' + \tau_v v'')``
  with ``\tau`` the tension centre from the twist axis (BModes' form: ``EI`` about the
  twist axis) and ``k (w^2 + v^2)`` for a tower's distributed springs;
* tension: ``N (w'^2 + v'^2)``, ``N = \Omega^2 \cos^2\beta [\int_s^L m r + M_t r_t]``;
* the rest of the centrifugal potential, ``-\Omega^2`` times
  ``\cos^2\beta\, m u^2
  - 2\sin\beta\cos\beta\,[m u w - m\delta_v u\phi - m\delta_v v' w - m\delta_w w' w]
  + \sin^2\beta\,[m w^2 - 2 m \delta_v w \phi] + m v^2 + 2 m \delta_w v \phi
  + 2 r \cos^2\beta\, m (\delta_v w' - \delta_w v') \phi + P_\phi \phi^2``, with
  ``P_\phi = \Sigma_{s,ww} - (\Sigma_{vv} - s_v S_v)
  + \sin^2\beta\,(\Sigma_{s,vv} - \Sigma_{ww} + s_w S_w)`` (the propeller moment
  ``\Omega^2 (\Sigma_{vv} - \Sigma_{ww})`` when the twist axis is the reference axis:
  BModes' ``(k_{m2}^2 - k_{m1}^2) \cos 2\theta`` term).

Left out with the steady deflection under the centrifugal load (real modes about the
straight blade, as BModes computes them): terms of second order in the offsets times
the slopes, and the products of second-order rotations with the steady flap load of
a precone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..blade.description import Blade

__all__ = ["VARIABLES", "SectionPoints", "section_points"]

VARIABLES = ("w", "w'", "w''", "v", "v'", "v''", "phi", "phi'", "u", "u'")
"""The local variables of the energy densities, in order (derivatives along ``s``)."""
W, W1, W2, V, V1, V2, PHI, PHI1, U, U1 = range(10)


@dataclass(frozen=True, eq=False)
class SectionPoints:
    """Energy-density matrices at points of the span (each ``(point..., 10, 10)``).

    Parameters
    ----------
    elastic, mass, tension, centrifugal : ndarray
        ``A_E`` (N, N m, N m^2 per m of span, by variable), ``A_M`` (kg/m ...), ``A_G``
        (the tension per ``Omega^2``, kg m) and ``A_S`` (per ``Omega^2``), symmetric.
    """

    elastic: np.ndarray
    mass: np.ndarray
    tension: np.ndarray
    centrifugal: np.ndarray


def _rotation(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Chord ``c = (-sin, cos)`` and normal ``n = (cos, sin)`` in ``(w, v)``, shape (..., 2)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([-s, c], axis=-1), np.stack([c, s], axis=-1)


def second_moments(flap: np.ndarray, edge: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """``\\Sigma`` (..., 2, 2) in ``(w, v)`` of a section with mass moments of inertia
    ``flap`` (about the chordwise, flapwise-bending axis) and ``edge`` (about the normal),
    principal axes at ``angle`` (rad): ``flap n n^T + edge c c^T`` (kg m)."""
    chord, normal = _rotation(angle)
    return (
        flap[..., None, None] * normal[..., :, None] * normal[..., None, :]
        + edge[..., None, None] * chord[..., :, None] * chord[..., None, :]
    )


def section_points(
    blade: Blade,
    zeta: np.ndarray,
    tension: np.ndarray,
    *,
    rotary_inertia: bool,
    twist_axis: str,
    inertia_interpolation: str = "linear",
    springs: np.ndarray | None = None,
    added_mass: np.ndarray | None = None,
) -> SectionPoints:
    """The energy-density matrices of ``blade`` at span fractions ``zeta``.

    Parameters
    ----------
    blade : Blade
        The description (properties linear between stations).
    zeta : ndarray
        Span fractions ``r/L`` (-), any shape.
    tension : ndarray
        ``N / Omega^2`` at ``zeta`` (kg m), :func:`rotbeam.modes.fem.tension_per_omega2`.
    rotary_inertia : bool
        Include the bending rotary inertia of the sections.
    twist_axis : {"shear_centre", "reference"}
        The axis the sections twist about (and whose displacements are the unknowns).
    inertia_interpolation : {"linear", "gyration"}
        Section inertias linear between stations, or their radii of gyration (BModes).
    springs, added_mass : ndarray or None
        A tower's lateral springs (N/m^2) and added mass (kg/m) at ``zeta``.

    Returns
    -------
    SectionPoints
        ``A_E``, ``A_M``, ``A_G`` and ``A_S`` at every point.
    """

    def at(values: np.ndarray | None) -> np.ndarray:
        if values is None:
            return np.zeros_like(zeta)
        return np.interp(zeta, blade.span, values)

    shape = zeta.shape
    theta = np.radians(at(blade.twist) + blade.pitch)
    chord, _ = _rotation(theta)
    m = at(blade.mass_per_length)
    e_g, e_s, e_t = (at(a) for a in blade.offsets())
    # BModes' sign: a positive offset lies along -chord
    g = -e_g[..., None] * chord  # mass centre from the reference axis (m)
    sc = -e_s[..., None] * chord  # shear centre from the reference axis
    s = np.zeros_like(g) if twist_axis == "reference" else sc  # the twist axis
    t = -e_t[..., None] * chord
    delta, tau = g - s, t - sc  # tension centre from the shear centre, as BModes takes it
    jf, je, jt = blade.section_inertias()
    if inertia_interpolation == "gyration":  # BModes: k^2 = J / m linear, J = m k^2
        jf_at, je_at = m * at(jf / blade.mass_per_length), m * at(je / blade.mass_per_length)
    else:
        jf_at, je_at = at(jf), at(je)
    sigma = second_moments(jf_at, je_at, np.radians(at(jt) + blade.pitch))
    first = m[..., None] * g  # S = m g
    sig_s = (
        sigma
        - first[..., :, None] * s[..., None, :]
        - s[..., :, None] * first[..., None, :]
        + m[..., None, None] * s[..., :, None] * s[..., None, :]
    )
    beta = math.radians(blade.precone)
    cb, sb = math.cos(beta), math.sin(beta)
    radius = blade.hub_radius + blade.length * zeta
    md = m[..., None] * delta  # m delta

    ae = np.zeros(shape + (10, 10))
    c, sn = np.cos(theta), np.sin(theta)
    ef, ee = at(blade.flap_stiffness), at(blade.edge_stiffness)
    ae[..., W2, W2] = ef * c * c + ee * sn * sn
    ae[..., V2, V2] = ef * sn * sn + ee * c * c
    ae[..., W2, V2] = ae[..., V2, W2] = (ef - ee) * sn * c
    ae[..., PHI1, PHI1] = at(blade.torsion_stiffness)
    ea = at(blade.axial_stiffness)
    ae[..., U1, U1] = ea
    ae[..., U1, W2] = ae[..., W2, U1] = -ea * tau[..., 0]
    ae[..., U1, V2] = ae[..., V2, U1] = -ea * tau[..., 1]
    if springs is not None:
        ae[..., W, W] += springs
        ae[..., V, V] += springs

    am = np.zeros(shape + (10, 10))
    extra = 0.0 if added_mass is None else added_mass
    am[..., W, W] = am[..., V, V] = m + extra
    am[..., U, U] = m
    _sym(am, W, PHI, -md[..., 1])
    _sym(am, V, PHI, md[..., 0])
    am[..., PHI, PHI] = sig_s[..., 0, 0] + sig_s[..., 1, 1]
    if rotary_inertia:  # with the mass centre's stretch u - v' rho_v - w' rho_w, whole
        am[..., W1, W1] = sig_s[..., 0, 0]
        am[..., V1, V1] = sig_s[..., 1, 1]
        _sym(am, W1, V1, sig_s[..., 0, 1])
        _sym(am, U, W1, -md[..., 0])
        _sym(am, U, V1, -md[..., 1])

    ag = np.zeros(shape + (10, 10))
    ag[..., W1, W1] = ag[..., V1, V1] = tension

    a_s = np.zeros(shape + (10, 10))
    a_s[..., U, U] = cb * cb * m
    _sym(a_s, U, W, -cb * sb * m)
    _sym(a_s, U, PHI, cb * sb * md[..., 1])
    _sym(a_s, V1, W, cb * sb * md[..., 1])
    _sym(a_s, W1, W, cb * sb * md[..., 0])
    a_s[..., W, W] = sb * sb * m
    _sym(a_s, W, PHI, -sb * sb * md[..., 1])
    a_s[..., V, V] = m
    _sym(a_s, V, PHI, md[..., 0])
    _sym(a_s, W1, PHI, radius * cb * cb * md[..., 1])
    _sym(a_s, V1, PHI, -radius * cb * cb * md[..., 0])
    a_s[..., PHI, PHI] = (
        sig_s[..., 0, 0]
        - (sigma[..., 1, 1] - s[..., 1] * first[..., 1])
        + sb * sb * (sig_s[..., 1, 1] - sigma[..., 0, 0] + s[..., 0] * first[..., 0])
    )
    return SectionPoints(ae, am, ag, a_s)


def _sym(a: np.ndarray, i: int, j: int, value: np.ndarray | float) -> None:
    """Put the cross term ``2 value z_i z_j`` of a quadratic form into ``a``."""
    a[..., i, j] += value
    a[..., j, i] += value
