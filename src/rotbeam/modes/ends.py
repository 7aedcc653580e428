r"""The ends of a beam: the root condition, the tip mass, and a tower's supports.

The tip mass is a rigid body: mass ``M`` with its centre at ``q`` across the span
(from the reference axis) and ``a`` beyond the tip, and inertia tensor ``J`` about its
centre. With ``\rho = q - s`` from the twist axis and ``\omega = (-v', w', \phi)`` its
rotation, its centre moves by
``(X, W, V) = (u - \rho_v v' - \rho_w w',\; w + a w' - \rho_v \phi,\; v + a v' + \rho_w \phi)``;
its kinetic energy is ``M (X_t^2 + W_t^2 + V_t^2) + \omega_t^T J \omega_t`` (halved), and
the centrifugal potential that of a section (:mod:`rotbeam.modes.sections`) at the
radius ``r_t = R_H + L + a``: ``-\Omega^2/2`` times
``M [(\cos\beta X - \sin\beta W)^2 + V^2] + 2 M r_t \cos^2\beta\,[\phi (w'\rho_v - v'\rho_w)
- a (w'^2 + v'^2)/2] + \phi^2 [M(-q_v\rho_v - \sin^2\beta\, q_w\rho_w)
+ \cos^2\beta (\Sigma_{ww} - \Sigma_{vv}) + \sin\beta\cos\beta\,\Sigma_{sw}]`` with ``\Sigma``
the body's second moments. Its pull at ``r_t`` is in the tension of every section.

The tip frame of BModes: ``x`` the edgewise bending axis (a tower's fore-aft axis),
``y`` the flapwise one (side-side), ``z`` the span. The products of inertia enter the
inertia tensor as BModes' equations take them: ``ixy_tip`` and ``iyz_tip`` negated,
``izx_tip`` as given (established against BModes' element on the certification decks
with each product alone, to 1e-8; every other combination of signs differs by up to
1 %). So ``ixy_tip`` and ``iyz_tip`` are ``\int x y\, dm`` and ``\int y z\, dm`` in this
frame, and ``izx_tip`` is minus ``\int z x\, dm``.

A tower's platform matrices act at its base in surge, sway, heave, roll, pitch, yaw =
``(w, v, u, -v', w', \phi)``; its wires add their lateral stiffness to ``w`` and ``v``
of the node at their height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..blade.description import Blade
from ..blade.support import TowerSupport

__all__ = ["ROOT_FIXED", "TipMatrices", "root_fixed", "support_matrices", "tip_matrices"]

ROOT_FIXED: dict[str, tuple[str, ...]] = {
    "clamped": ("w", "w'", "v", "v'", "phi", "u"),
    "free": (),
    "axial_torsion": ("phi", "u"),
    "pinned": ("w", "v", "phi", "u"),
}
"""Root condition -> the root unknowns it fixes."""


@dataclass(frozen=True, eq=False)
class TipMatrices:
    """6x6 matrices of the tip mass in ``(w, w', v, v', phi, u)`` (slopes per metre).

    Parameters
    ----------
    mass : ndarray
        Kinetic energy (kg, kg m, kg m^2).
    tension, centrifugal : ndarray
        Per ``Omega^2``: the geometric part (its axial offset's pull on the tip slope)
        and the rest of the centrifugal potential (the softening ``A_S``).
    """

    mass: np.ndarray
    tension: np.ndarray
    centrifugal: np.ndarray


def tip_matrices(blade: Blade, twist_axis: str) -> TipMatrices:
    """The tip mass's matrices.

    Parameters
    ----------
    blade : Blade
        The description (tip mass, offsets, inertia tensor, tip twist and pitch).
    twist_axis : {"shear_centre", "reference"}
        The axis the sections twist about.

    Returns
    -------
    TipMatrices
        Mass, tension and centrifugal matrices (zero without a tip mass).
    """
    mass = blade.tip_mass
    theta = math.radians(blade.twist[-1] + blade.pitch)
    chord = np.array([-math.sin(theta), math.cos(theta)])
    normal = np.array([math.cos(theta), math.sin(theta)])
    if blade.kind == "tower":
        q = np.array([blade.tip_offset, 0.0])  # fore-aft, downwind positive
    else:
        q = -blade.tip_offset * chord  # BModes' sign, as the section offsets
    e_s = blade.offsets()[1][-1]
    s = np.zeros(2) if twist_axis == "reference" else -e_s * chord
    rho = q - s
    a = blade.tip_axial_offset
    x = np.array([0.0, -rho[0], 0.0, -rho[1], 0.0, 1.0])
    w = np.array([1.0, a, 0.0, 0.0, -rho[1], 0.0])
    v = np.array([0.0, 0.0, 1.0, a, rho[0], 0.0])
    omega = np.array(
        [[0.0, 0.0, 0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0, 0, 0, 0, 1.0, 0]]
    )
    axes = np.array(
        [[normal[0], chord[0], 0.0], [normal[1], chord[1], 0.0], [0.0, 0.0, 1.0]]
    )  # columns: x, y, z of the tip frame in (w, v, s)
    pxy, pxz, pyz = (
        blade.tip_flap_edge_product,
        blade.tip_torsion_edge_product,
        blade.tip_flap_torsion_product,
    )
    j_frame = np.array(  # the products as BModes' equations take them (see the module)
        [
            [blade.tip_edge_inertia, -pxy, pxz],
            [-pxy, blade.tip_flap_inertia, -pyz],
            [pxz, -pyz, blade.tip_torsion_inertia],
        ]
    )
    j = axes @ j_frame @ axes.T
    m_tip = mass * (np.outer(x, x) + np.outer(w, w) + np.outer(v, v)) + omega.T @ j @ omega
    beta = math.radians(blade.precone)
    cb, sb = math.cos(beta), math.sin(beta)
    r_t = blade.hub_radius + blade.length + a
    g = np.zeros((6, 6))
    g[1, 1] = g[3, 3] = mass * r_t * cb * cb * a
    radial = cb * x - sb * w
    c = mass * (np.outer(radial, radial) + np.outer(v, v))
    c[1, 4] += mass * r_t * cb * cb * rho[1]
    c[4, 1] += mass * r_t * cb * cb * rho[1]
    c[3, 4] -= mass * r_t * cb * cb * rho[0]
    c[4, 3] -= mass * r_t * cb * cb * rho[0]
    sigma = 0.5 * np.trace(j) * np.eye(3) - j  # second moments of the body
    c[4, 4] += (
        mass * (-q[1] * rho[1] - sb * sb * q[0] * rho[0])
        + cb * cb * (sigma[0, 0] - sigma[1, 1])
        + cb * sb * sigma[2, 0]
    )
    return TipMatrices(m_tip, g, c)


def root_fixed(layout: object, root: str) -> np.ndarray:
    """Global indices of the root unknowns the root condition fixes.

    Parameters
    ----------
    layout : rotbeam.modes.fem.Layout
        Where the unknowns sit.
    root : str
        A key of :data:`ROOT_FIXED`.

    Returns
    -------
    ndarray
        Indices (only of unknowns the model has).
    """
    out = []
    for name in ROOT_FIXED[root]:
        base = name.rstrip("'")
        if base in ("w", "v"):
            out.append(int(layout.index(base)[0, 1 if name.endswith("'") else 0]))  # type: ignore[attr-defined]
        elif (base == "phi" and layout.torsion) or (base == "u" and layout.axial):  # type: ignore[attr-defined]
            out.append(int(layout.index(base)[0]))  # type: ignore[attr-defined]
    return np.array(out, dtype=int)


_PLATFORM_TO_BASE = np.array(
    [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],  # surge = w
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],  # sway = v
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],  # heave = u
        [0.0, 0.0, 0.0, -1.0, 0.0, 0.0],  # roll = -v'
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],  # pitch = w'
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],  # yaw = phi
    ]
)


def support_matrices(
    support: TowerSupport, heights: np.ndarray
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, float]]]:
    """A tower's base matrices and wire springs.

    Parameters
    ----------
    support : TowerSupport
        The supports.
    heights : ndarray
        Node heights above the flexible base (m); every wire height is one of them.

    Returns
    -------
    mass, stiffness : ndarray
        6x6 in ``(w, w', v, v', phi, u)`` at the base node (zero without a platform).
    wires : list of (int, float)
        Node index and lateral stiffness (N/m) of each wire set.
    """
    mass = np.zeros((6, 6))
    stiffness = np.zeros((6, 6))
    if support.platform is not None:
        pm, pk = support.platform.base_matrices()
        # BModes' solver takes the matrices as given; the modes of a conservative system
        # need them symmetric (a deck's mooring matrix can differ by its rounding)
        pm, pk = 0.5 * (pm + pm.T), 0.5 * (pk + pk.T)
        t = _PLATFORM_TO_BASE
        mass, stiffness = t.T @ pm @ t, t.T @ pk @ t
    wires = []
    for wire in support.wires:
        k = int(np.argmin(np.abs(heights - wire.height)))
        wires.append((k, wire.lateral_stiffness))
    return mass, stiffness, wires
