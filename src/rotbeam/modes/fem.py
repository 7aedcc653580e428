r"""Finite-element matrices of a rotating blade or a tower: bending, twist and stretch.

The unknowns are the displacements of the twist axis out of the plane of rotation
(``w``) and in it (``v``), the twist ``phi`` of the sections and the stretch ``u``
along the span; their energies at each point of the span are the quadratic forms of
:mod:`rotbeam.modes.sections`. ``w`` and ``v`` are Hermite cubics (continuous slopes);
``phi`` and ``u`` are cubic Lagrange polynomials (a node at each end and two inside every
element). Bending eigenvalue errors fall as ``h^4``; the cubics give the second-order
twist and stretch equations ``h^6``, so a coupled mode converges as fast as its
bending part. (Quadratics, ``h^4`` in principle, left the torsion modes of the
certification blade 30 times less accurate than its bending modes on the same mesh.)

Nodes sit on every property station, so each element sees properties that are linear
(no jumps inside an element); a tower's wire heights and the ends of its distributed
support tables are nodes too. Gauss-Legendre rules of 6 points per element integrate
the polynomial terms exactly (degree <= 7) and the twisted stiffness to far below the
discretisation error.

Twist and stretch are included when they couple to bending (:class:`ModelOptions`):
without section or tip-mass offsets they are separate problems, and the bending model
alone is the fast path (today's matrices, ``w, w', v, v'`` per node).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from .ends import root_fixed, support_matrices, tip_matrices
from .sections import VARIABLES, section_points

__all__ = [
    "DOF_PER_NODE",
    "BladeMatrices",
    "Discretisation",
    "Layout",
    "ModelOptions",
    "assemble",
    "mesh",
    "tension_per_omega2",
]

DOF_PER_NODE = 4  # bending: w, dw/dzeta, v, dv/dzeta (the nodal layout of `full_vector`)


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
    grading : float or None
        Largest ratio of the mass per length, or of a bending stiffness, between the ends
        of one element (-), > 1: a station interval where the properties change steeply
        is split until each element stays within it. ``None``: no grading (the meshes
        of ``max_element`` and ``refine`` alone). The certification blade, whose mass
        falls 8-fold in its first 2 % of span, needs ``grading=1.5`` to put its first ten
        coupled modes within 1e-5 of their converged values on the default element
        size (6.2e-6 with 65 elements; 4.4e-4 without grading).
    """

    max_element: float = 0.025
    refine: int = 1
    gauss_points: int = 6
    grading: float | None = None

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
        if self.grading is not None:
            object.__setattr__(
                self, "grading", v.real("grading", self.grading, minimum=1.0, maximum=1e6)
            )


@dataclass(frozen=True)
class ModelOptions:
    """Which physics the modes keep: the conventions BModes and ElastoDyn differ on.

    Parameters
    ----------
    torsion : bool or None
        Twist of the sections as a degree of freedom (needs ``torsion_stiffness``).
        ``None``: when something couples it to bending (a mass- or shear-centre
        offset, a tip mass off the twist axis, a tip product of inertia with the span
        axis) or the root is free (a floating platform's yaw); otherwise the
        sections are torsionally rigid and the torsion modes, which then do not change
        the bending ones, are not computed. BModes always has it; ElastoDyn never.
    axial : bool or None
        Stretch along the span as a degree of freedom (needs ``axial_stiffness``).
        ``None``: when a tension-centre offset couples it to bending or the root is
        free (a floating platform's heave). BModes always has it; ElastoDyn never.
    rotary_inertia : bool
        Bending rotary inertia of the sections from ``flap_inertia`` and
        ``edge_inertia`` (a Rayleigh beam). BModes and ElastoDyn leave it out (BModes
        uses those inertias only for torsion); it raises no frequency and lowers the
        higher edge modes by up to ~2 % on real blades.
    twist_axis : {"shear_centre", "reference"}
        The axis the sections twist about. ``"shear_centre"``: the mass-centre and
        tension-centre offsets act from the shear centre, so the answer does not
        depend on where the reference axis is drawn. ``"reference"``: BModes' choice
        (it measures the mass-centre offset from the reference axis and uses the
        shear-centre offset only in the tension-centre offset).
    inertia_interpolation : {"linear", "gyration"}
        Between stations, the section inertias vary linearly (like every other
        property) or their radii of gyration do, the inertia following the mass
        (BModes' choice; 0.2 to 0.4 % on the torsion frequencies of its certification
        blade, whose mass falls 8-fold between two stations).
    """

    torsion: bool | None = None
    axial: bool | None = None
    rotary_inertia: bool = True
    twist_axis: Literal["shear_centre", "reference"] = "shear_centre"
    inertia_interpolation: Literal["linear", "gyration"] = "linear"

    @classmethod
    def bmodes(cls) -> ModelOptions:
        """BModes v3.00's conventions: twist and stretch always, no bending rotary inertia,
        twist about the reference axis, radii of gyration linear between stations.

        Returns
        -------
        ModelOptions
            The options that reproduce converged BModes where its physics is right.
        """
        return cls(
            torsion=True,
            axial=True,
            rotary_inertia=False,
            twist_axis="reference",
            inertia_interpolation="gyration",
        )

    @classmethod
    def elastodyn(cls) -> ModelOptions:
        """ElastoDyn's blade and tower: bending only, no rotary inertia.

        Returns
        -------
        ModelOptions
            Torsionally rigid, inextensible sections without rotary inertia.
        """
        return cls(torsion=False, axial=False, rotary_inertia=False)

    def __post_init__(self) -> None:
        for name in ("torsion", "axial"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, bool):
                raise InputError(f"{name}: must be true, false or None (automatic), got {value!r}")
        if not isinstance(self.rotary_inertia, bool):
            raise InputError(f"rotary_inertia: must be true or false, got {self.rotary_inertia!r}")
        if self.twist_axis not in ("shear_centre", "reference"):
            raise InputError(
                f"twist_axis: must be 'shear_centre' or 'reference', got {self.twist_axis!r}"
            )
        if self.inertia_interpolation not in ("linear", "gyration"):
            raise InputError(
                "inertia_interpolation: must be 'linear' or 'gyration', got "
                f"{self.inertia_interpolation!r}"
            )

    def to_dict(self) -> dict[str, object]:
        """The options as JSON-ready data.

        Returns
        -------
        dict
            Field name -> value.
        """
        return {
            "torsion": self.torsion,
            "axial": self.axial,
            "rotary_inertia": self.rotary_inertia,
            "twist_axis": self.twist_axis,
            "inertia_interpolation": self.inertia_interpolation,
        }


def mesh(blade: Blade, discretisation: Discretisation = Discretisation()) -> np.ndarray:
    """Node positions ``zeta`` (-): every station (and support point), each interval split.

    Parameters
    ----------
    blade : Blade
        The description: its stations, and a tower's wire heights and support tables.
    discretisation : Discretisation
        Largest element and least elements per interval.

    Returns
    -------
    ndarray
        Increasing ``zeta`` from 0 to 1.
    """
    s = np.unique(blade.span)  # a repeated station (a step) is one node
    if blade.support is not None:
        extra = blade.support.breakpoints / blade.length
        s = np.unique(np.concatenate([s, extra[(extra > 0.0) & (extra < 1.0)]]))
    parts = np.maximum(
        discretisation.refine, np.ceil(np.diff(s) / discretisation.max_element - 1e-9).astype(int)
    )
    if discretisation.grading is not None:
        steep = np.zeros(s.size - 1)
        for values in (blade.mass_per_length, blade.flap_stiffness, blade.edge_stiffness):
            steep = np.maximum(steep, np.abs(np.diff(np.log(np.interp(s, blade.span, values)))))
        need = np.ceil(steep / math.log(discretisation.grading) - 1e-9).astype(int)
        parts = np.maximum(parts, need)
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


def lagrange_functions(lengths: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Lagrange functions (nodes at ``xi`` = 0, 1/3, 2/3, 1) and their d/dzeta.

    Returns arrays ``(element, point, 4)`` for dofs ``(f_a, f_1/3, f_2/3, f_b)``.
    """
    xi = np.asarray(xi)
    x2, x3 = xi * xi, xi**3
    f = np.stack(
        [
            -4.5 * x3 + 9.0 * x2 - 5.5 * xi + 1.0,
            13.5 * x3 - 22.5 * x2 + 9.0 * xi,
            -13.5 * x3 + 18.0 * x2 - 4.5 * xi,
            4.5 * x3 - 4.5 * x2 + xi,
        ],
        axis=-1,
    )
    d = np.stack(
        [
            -13.5 * x2 + 18.0 * xi - 5.5,
            40.5 * x2 - 45.0 * xi + 9.0,
            -40.5 * x2 + 36.0 * xi - 4.5,
            13.5 * x2 - 9.0 * xi + 1.0,
        ],
        axis=-1,
    )
    le = lengths[:, None, None]
    return f * np.ones_like(le), d / le


INTERIOR = 2
"""Interior nodes per element of each Lagrange unknown (``phi``, ``u``): cubics."""


@dataclass(frozen=True, eq=False)
class Layout:
    """Where each unknown sits in the global vector.

    Per node ``w, w', v, v'`` (slopes per unit ``zeta``), then ``phi`` and ``u`` if
    present; per element after its first node, the interior ``phi`` and ``u`` (at 1/3
    and 2/3 of the element).

    Parameters
    ----------
    torsion, axial : bool
        Whether ``phi`` and ``u`` are unknowns.
    n_nodes : int
        Number of nodes.
    """

    torsion: bool
    axial: bool
    n_nodes: int

    @property
    def per_node(self) -> int:
        return DOF_PER_NODE + int(self.torsion) + int(self.axial)

    @property
    def per_element(self) -> int:
        return INTERIOR * (int(self.torsion) + int(self.axial))

    @property
    def size(self) -> int:
        """All unknowns, the root's included."""
        return self.n_nodes * self.per_node + (self.n_nodes - 1) * self.per_element

    def node(self, k: np.ndarray | int) -> np.ndarray:
        """Start index of node ``k``'s block."""
        return np.asarray(k) * (self.per_node + self.per_element)

    def index(self, name: str) -> np.ndarray:
        """Global indices of one unknown at every node: ``(node,)`` (``(node, 2)`` for
        ``w`` and ``v``: value and slope); ``phi_mid``/``u_mid``: ``(element, 2)``, the
        interior nodes."""
        k = np.arange(self.n_nodes)
        base = self.node(k)
        offsets = {"w": (0, 1), "v": (2, 3)}
        if name in offsets:
            return base[:, None] + np.array(offsets[name])
        extra = 0
        for present, key in ((self.torsion, "phi"), (self.axial, "u")):
            if present:
                if name == key:
                    return base + DOF_PER_NODE + extra
                if name == f"{key}_mid":
                    start = self.node(np.arange(self.n_nodes - 1)) + self.per_node
                    return start[:, None] + INTERIOR * extra + np.arange(INTERIOR)
                extra += 1
        raise InputError(f"component: the model has no {name!r} unknown")

    def element_index(self) -> np.ndarray:
        """``(element, dof)`` global indices of the element dofs
        ``(w_a, w'_a, w_b, w'_b, v_a, v'_a, v_b, v'_b[, phi_a .. phi_b][, u_a .. u_b])``,
        four per Lagrange unknown (end, two interior, end)."""
        e = np.arange(self.n_nodes - 1)
        w, vv = self.index("w"), self.index("v")
        cols = [w[e, 0], w[e, 1], w[e + 1, 0], w[e + 1, 1]]
        cols += [vv[e, 0], vv[e, 1], vv[e + 1, 0], vv[e + 1, 1]]
        for present, key in ((self.torsion, "phi"), (self.axial, "u")):
            if present:
                nodal, mid = self.index(key), self.index(f"{key}_mid")
                cols += [nodal[e], mid[:, 0], mid[:, 1], nodal[e + 1]]
        return np.stack(cols, axis=1)


@dataclass(frozen=True, eq=False)
class BladeMatrices:
    """Assembled matrices of one beam on one mesh (fixed root unknowns removed).

    ``K(Omega) = stiffness + Omega^2 * (geometric - softening)`` (``Omega`` in rad/s)
    and ``mass``, over the free unknowns ``free`` of :attr:`layout`.
    """

    blade: Blade
    nodes: np.ndarray
    stiffness: np.ndarray
    geometric: np.ndarray
    softening: np.ndarray
    mass: np.ndarray
    discretisation: Discretisation
    layout: Layout
    free: np.ndarray
    model: ModelOptions
    pattern: np.ndarray | None = None

    @property
    def size(self) -> int:
        return int(self.mass.shape[0])

    def sparse(self, name: str):  # noqa: ANN201 (a scipy.sparse matrix)
        """One of the matrices (``"stiffness"``, ``"geometric"``, ``"softening"``,
        ``"mass"``) in compressed sparse column form, built once from its band."""
        import scipy.sparse

        cache = self.__dict__.setdefault("_sparse", {})
        if name not in cache:
            dense = getattr(self, name)
            n = self.size
            flat = self.pattern if self.pattern is not None else np.flatnonzero(dense)
            rows, cols = np.divmod(flat, n)
            matrix = scipy.sparse.csc_matrix((dense.ravel()[flat], (rows, cols)), shape=(n, n))
            matrix.eliminate_zeros()
            cache[name] = matrix
        return cache[name]

    @property
    def torsion(self) -> bool:
        return self.layout.torsion

    @property
    def axial(self) -> bool:
        return self.layout.axial

    def full(self, x: np.ndarray) -> np.ndarray:
        """Free unknowns ``x`` (..., size) -> all unknowns (..., layout.size), fixed ones 0."""
        x = np.asarray(x)
        out = np.zeros(x.shape[:-1] + (self.layout.size,))
        out[..., self.free] = x
        return out

    def full_vector(self, x: np.ndarray) -> np.ndarray:
        """Free unknowns ``x`` (..., size) -> bending nodal array (..., node, 4):
        ``w, dw/dzeta, v, dv/dzeta`` with the root's (zero when fixed)."""
        q = self.full(x)
        w, vv = self.layout.index("w"), self.layout.index("v")
        return np.concatenate([q[..., w], q[..., vv]], axis=-1)

    def component(self, x: np.ndarray, name: str) -> np.ndarray:
        """Nodal values ``(..., node)`` of ``"phi"`` (rad) or ``"u"`` (m); zero if absent."""
        if name not in ("phi", "u"):
            raise InputError(f"component: must be 'phi' or 'u', got {name!r}")
        present = self.torsion if name == "phi" else self.axial
        x = np.asarray(x)
        if not present:
            return np.zeros(x.shape[:-1] + (self.nodes.size,))
        return self.full(x)[..., self.layout.index(name)]

    def midpoints(self, x: np.ndarray, name: str) -> np.ndarray:
        """Interior values ``(..., element, 2)`` of ``"phi"`` or ``"u"`` (at 1/3 and 2/3 of
        each element); zero if absent."""
        present = self.torsion if name == "phi" else self.axial
        x = np.asarray(x)
        if not present:
            return np.zeros(x.shape[:-1] + (self.nodes.size - 1, INTERIOR))
        return self.full(x)[..., self.layout.index(f"{name}_mid")]


def tension_per_omega2(blade: Blade, zeta: np.ndarray) -> np.ndarray:
    """``N / Omega^2`` (kg m) at ``zeta``, exact for linear mass between stations.

    The tip mass pulls at its own radius, ``R_H + L`` plus its axial offset.
    """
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
    tip = blade.tip_mass * (R + L + blade.tip_axial_offset)
    return cos2 * (partial + from_station[j + 1] + tip)


def resolve(blade: Blade, model: ModelOptions) -> tuple[bool, bool]:
    """Whether the model of ``blade`` twists and stretches (``torsion``, ``axial``)."""

    def need(flag: bool | None, name: str, field: str, coupled: bool) -> bool:
        given = getattr(blade, field) is not None
        if flag is True and not given:
            raise InputError(f"{name}: needs {field} ({blade.name!r} has none)")
        return given and (coupled if flag is None else flag)

    e_g, e_s, e_t = blade.offsets()
    mass_offset = e_g if model.twist_axis == "reference" else e_g - e_s
    tip_off = blade.tip_offset != 0.0 or (
        model.twist_axis == "shear_centre" and e_s[-1] != 0.0 and blade.tip_mass != 0.0
    )
    twist_coupled = bool(
        np.any(mass_offset)
        or (blade.tip_mass and tip_off)
        or blade.tip_torsion_edge_product
        or blade.tip_flap_torsion_product
    )
    # a free root has rigid-body yaw and heave (a floating platform's): keep them
    free = blade.root == "free"
    torsion = need(model.torsion, "torsion", "torsion_stiffness", twist_coupled or free)
    axial = need(model.axial, "axial", "axial_stiffness", bool(np.any(e_t - e_s)) or free)
    return torsion, axial


def assemble(
    blade: Blade,
    discretisation: Discretisation = Discretisation(),
    model: ModelOptions = ModelOptions(),
) -> BladeMatrices:
    """Assemble stiffness, geometric (tension), softening and mass matrices.

    Parameters
    ----------
    blade : Blade
        The description (properties linear between stations).
    discretisation : Discretisation
        The mesh; nodes always include every station.
    model : ModelOptions
        Which physics to keep.

    Returns
    -------
    BladeMatrices
        The matrices over the free unknowns.
    """
    torsion, axial = resolve(blade, model)
    nodes = mesh(blade, discretisation)
    layout = Layout(torsion, axial, nodes.size)
    L = blade.length
    le = np.diff(nodes)
    xg, wg = gauss_legendre(discretisation.gauss_points)
    xi = 0.5 * (xg + 1.0)
    zeta = nodes[:-1, None] + le[:, None] * xi  # (element, point)
    wq = 0.5 * wg[None, :] * le[:, None] * L  # ds weights
    springs = added = None
    if blade.support is not None:
        z = zeta * L
        springs = None if blade.support.springs is None else blade.support.springs.at(z)
        added = None if blade.support.added_mass is None else blade.support.added_mass.at(z)
    points = section_points(
        blade,
        zeta,
        tension_per_omega2(blade, zeta),
        rotary_inertia=model.rotary_inertia,
        twist_axis=model.twist_axis,
        inertia_interpolation=model.inertia_interpolation,
        springs=springs,
        added_mass=added,
    )
    b = _b_matrix(le, xi, L, torsion, axial)  # (element, point, variable, dof)
    keep = _used(torsion, axial)
    b = b[:, :, keep, :]
    n_el, n_pt, n_var, n_dof = b.shape
    bt = b.transpose(0, 3, 1, 2).reshape(n_el, n_dof, n_pt * n_var)  # B^T, points stacked

    pick: tuple[Any, ...]
    if np.array_equal(keep, np.arange(keep.size)):  # a leading block: a view, no copy
        pick = (Ellipsis, slice(0, keep.size), slice(0, keep.size))
    else:
        pick = (Ellipsis, keep[:, None], keep[None, :])

    def integrate(a: np.ndarray) -> np.ndarray:
        """sum over points of w B^T A B, as one batched product per element."""
        a = a[pick] * wq[..., None, None]
        ab = np.matmul(a, b).reshape(n_el, n_pt * n_var, n_dof)
        return np.matmul(bt, ab)

    # assembled straight onto the free unknowns (the root's fixed ones dropped)
    free = np.setdiff1d(np.arange(layout.size), root_fixed(layout, blade.root))
    where = np.full(layout.size, -1)
    where[free] = np.arange(free.size)
    size = free.size
    index = where[layout.element_index()]
    pairs = (index[:, :, None] >= 0) & (index[:, None, :] >= 0)
    flat = (index[:, :, None] * size + index[:, None, :])[pairs]

    def scatter(elements: np.ndarray) -> np.ndarray:
        values = elements[pairs]
        return np.bincount(flat, values, minlength=size * size).reshape(size, size)

    K, G, S, M = (
        scatter(integrate(a))
        for a in (points.elastic, points.tension, points.centrifugal, points.mass)
    )
    tip = tip_matrices(blade, model.twist_axis)
    node = _mapped(where, _node_dofs(layout, nodes.size - 1))
    for target, local in ((M, tip.mass), (G, tip.tension), (S, tip.centrifugal)):
        _add_at(target, node, local, L)
    if blade.support is not None:
        base_mass, base_stiffness, wires = support_matrices(blade.support, nodes * L)
        root = _mapped(where, _node_dofs(layout, 0))
        _add_at(M, root, base_mass, L)
        _add_at(K, root, base_stiffness, L)
        for k, stiffness in wires:
            for name in ("w", "v"):
                j = where[layout.index(name)[k, 0]]
                if j >= 0:
                    K[j, j] += stiffness
    pattern = np.unique(flat)  # the band: every element block (tip, base and wires in it)
    return BladeMatrices(blade, nodes, K, G, S, M, discretisation, layout, free, model, pattern)


def _mapped(where: np.ndarray, dofs: np.ndarray) -> np.ndarray:
    """Global unknowns -> free positions (-1 where absent or fixed)."""
    return np.where(dofs >= 0, where[np.maximum(dofs, 0)], -1)


def _used(torsion: bool, axial: bool) -> np.ndarray:
    keep = [0, 1, 2, 3, 4, 5]
    if torsion:
        keep += [6, 7]
    if axial:
        keep += [8, 9]
    return np.array(keep)


def _b_matrix(le: np.ndarray, xi: np.ndarray, L: float, torsion: bool, axial: bool) -> np.ndarray:
    """``z = B q_e``: the local variables (all ten) from the element dofs, at each point."""
    h, d1, d2 = element_functions(le, xi[None, :])  # (element, point, 4)
    lag, dlag = lagrange_functions(le, xi[None, :])
    n_el, n_pt = le.size, xi.size
    n_dof = 8 + (INTERIOR + 2) * (int(torsion) + int(axial))
    b = np.zeros((n_el, n_pt, len(VARIABLES), n_dof))
    for k, cols in ((0, slice(0, 4)), (3, slice(4, 8))):
        b[:, :, k, cols] = h
        b[:, :, k + 1, cols] = d1 / L
        b[:, :, k + 2, cols] = d2 / L**2
    col = 8
    for present, k in ((torsion, 6), (axial, 8)):
        if present:
            b[:, :, k, col : col + INTERIOR + 2] = lag
            b[:, :, k + 1, col : col + INTERIOR + 2] = dlag / L
            col += INTERIOR + 2
    return b


def _node_dofs(layout: Layout, k: int) -> np.ndarray:
    """Global indices of node ``k``'s ``(w, w', v, v', phi, u)``; -1 where absent."""
    w, vv = layout.index("w")[k], layout.index("v")[k]
    phi = layout.index("phi")[k] if layout.torsion else -1
    u = layout.index("u")[k] if layout.axial else -1
    return np.array([w[0], w[1], vv[0], vv[1], phi, u])


def _add_at(target: np.ndarray, dofs: np.ndarray, local: np.ndarray, length: float) -> None:
    """Add a 6x6 matrix in ``(w, dw/ds, v, dv/ds, phi, u)`` at node unknowns ``dofs``
    (their slopes are per unit ``zeta``: ``dw/ds = (dw/dzeta) / L``)."""
    d = np.array([1.0, 1.0 / length, 1.0, 1.0 / length, 1.0, 1.0])
    local = local * d[:, None] * d[None, :]
    present = dofs >= 0
    idx = dofs[present]
    target[np.ix_(idx, idx)] += local[np.ix_(present, present)]
