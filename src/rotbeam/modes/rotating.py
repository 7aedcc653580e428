"""Linear modes of a rotating blade: frequencies (Hz), labels, shapes and a span quadrature.

The stiffness is affine in ``Omega^2``, ``K = K_E + Omega^2 (K_G - K_S)``, so one
assembly (:class:`BladeSolver`) serves every speed.

Modes are labelled by their energy share: the share of the modal kinetic energy
``int m u^2 ds`` carried by displacement along the section's principal flap and
edge directions (turned by twist + pitch). The larger share names the family,
counted in ascending frequency: "1st flap", "1st edge", "2nd flap", ...
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..blade.description import Blade, IgnoredInput
from ..limits import BLADE_RANGES
from ..status import STATICALLY_UNSTABLE
from .fem import (
    DOF_PER_NODE,
    BladeMatrices,
    Discretisation,
    assemble,
    element_functions,
    gauss_legendre,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["BladeModes", "BladeSolver", "SpanQuadrature", "blade_modes", "ordinal", "unused_inputs"]

FAMILIES = ("flap", "edge")
DEFAULT_MODES = 6
"""Modes computed when none is asked for (API and CLI)."""
RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


def ordinal(n: int) -> str:
    """``1 -> "1st"``, ``2 -> "2nd"``, ``11 -> "11th"``."""
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def unused_inputs(blade: Blade) -> tuple[IgnoredInput, ...]:
    """The blade's ignored inputs plus those the bending model never uses."""
    extra = []
    for name, reason, warn in (
        ("torsion_stiffness", "sections taken torsionally rigid (no torsion modes)", False),
        ("axial_stiffness", "blade taken inextensible (no axial modes)", False),
        ("mass_centre_offset", "mass centre taken on the reference axis", True),
        ("shear_centre_offset", "shear centre taken on the reference axis", True),
        ("tension_centre_offset", "tension centre taken on the reference axis", True),
    ):
        values = getattr(blade, name)
        if values is not None:
            size = float(np.max(np.abs(values)))
            extra.append(IgnoredInput(blade.source_name(name), size, reason, warn))
    for name, reason in (
        ("tip_torsion_inertia", "no torsion degree of freedom"),
        ("tip_offset", "tip mass taken on the blade axis"),
        ("tip_axial_offset", "tip mass taken at the tip"),
        ("tip_flap_edge_product", "tip inertia taken about its principal axes"),
        ("tip_torsion_edge_product", "tip inertia taken about its principal axes"),
        ("tip_flap_torsion_product", "tip inertia taken about its principal axes"),
    ):
        if getattr(blade, name):
            extra.append(IgnoredInput(blade.source_name(name), abs(getattr(blade, name)), reason))
    return tuple(blade.ignored) + tuple(extra)


@dataclass(frozen=True, eq=False)
class SpanQuadrature:
    """Gauss points ``zeta`` (-) and weights (d zeta) over the mesh, piecewise per element.

    Exact for polynomials of degree ``2 * points_per_element - 1`` on each element, so
    products of mode shapes and linear properties integrate exactly.
    """

    zeta: np.ndarray
    weights: np.ndarray
    element: np.ndarray
    xi: np.ndarray

    def integrate(self, values: np.ndarray) -> np.ndarray:
        """``int_0^1 f d zeta`` from ``f`` at the points (last axis)."""
        return values @ self.weights


@dataclass(frozen=True, eq=False)
class BladeModes:
    """Modes of one blade at one rotor speed.

    Parameters
    ----------
    rpm : float
        Rotor speed (rpm).
    frequency_squared : ndarray
        ``omega^2`` (rad^2/s^2), ascending; <= 0 means statically unstable.
    vectors : ndarray
        Free-dof eigenvectors ``(mode, dof)``, scaled to unit tip deflection
        ``sqrt(w^2 + v^2) = 1`` (m per m), the larger tip component positive.
    participation : ndarray
        ``(mode, 2)`` energy shares (flap, edge); each row sums to 1.
    labels : tuple of str
        "1st flap", "1st edge", ...
    matrices : BladeMatrices
        The assembled problem (mesh, matrices) the modes belong to.
    ignored : tuple of IgnoredInput
        Inputs the model does not use.
    status, message : str
        ``"ok"`` or ``"statically_unstable"`` (a mode with ``omega^2 <= 0``).
    """

    rpm: float
    frequency_squared: np.ndarray
    vectors: np.ndarray
    participation: np.ndarray
    labels: tuple[str, ...]
    matrices: BladeMatrices
    ignored: tuple[IgnoredInput, ...]
    status: str = "ok"
    message: str = ""

    @property
    def blade(self) -> Blade:
        return self.matrices.blade

    @property
    def frequencies_hz(self) -> np.ndarray:
        """``omega / 2 pi`` (Hz); 0 where statically unstable."""
        return np.sqrt(np.maximum(self.frequency_squared, 0.0)) / (2.0 * math.pi)

    @property
    def n_modes(self) -> int:
        return int(self.frequency_squared.size)

    @property
    def nodal(self) -> np.ndarray:
        """Nodal values ``(mode, node, 4)``: ``w, dw/dzeta, v, dv/dzeta`` (root included)."""
        return self.matrices.full_vector(self.vectors)

    def shape(self, zeta: np.ndarray | float, derivative: int = 0) -> np.ndarray:
        """``d^n (w, v) / d zeta^n`` at ``zeta`` (m per m of tip deflection).

        Parameters
        ----------
        zeta : float or ndarray
            Span fractions ``r / L`` in [0, 1].
        derivative : int
            0, 1 or 2 (Hermite cubics have continuous slopes; curvature is piecewise
            linear).

        Returns
        -------
        ndarray
            ``(mode, 2, point)``: component 0 is ``w`` (out of the plane of rotation),
            1 is ``v`` (in it).
        """
        derivative = v.integer("derivative", derivative, minimum=0, maximum=2)
        zeta = np.atleast_1d(np.asarray(zeta, dtype=float))
        nodes = self.matrices.nodes
        e = np.clip(np.searchsorted(nodes, zeta, side="right") - 1, 0, nodes.size - 2)
        le = np.diff(nodes)[e]
        xi = (zeta - nodes[e]) / le
        funcs = element_functions(le, xi[:, None] * np.ones((1, 1)))
        f = funcs[derivative][:, 0, :]  # (point, 4)
        q = self.nodal  # (mode, node, 4)
        w = np.stack([q[:, e, 0], q[:, e, 1], q[:, e + 1, 0], q[:, e + 1, 1]], axis=-1)
        vv = np.stack([q[:, e, 2], q[:, e, 3], q[:, e + 1, 2], q[:, e + 1, 3]], axis=-1)
        return np.stack([np.sum(w * f, axis=-1), np.sum(vv * f, axis=-1)], axis=1)

    def quadrature(self, points_per_element: int = 4) -> SpanQuadrature:
        """The span quadrature on this mesh (for modal integrals such as shortening).

        Parameters
        ----------
        points_per_element : int
            Gauss-Legendre points per element.

        Returns
        -------
        SpanQuadrature
            Points and weights on [0, 1].
        """
        return span_quadrature(self.matrices.nodes, points_per_element)

    def generalized_mass(self) -> np.ndarray:
        """``x^T M x`` of each mode at its unit-tip scaling.

        Returns
        -------
        ndarray
            ``(mode,)`` generalized masses (kg).
        """
        return np.sum(self.vectors * (self.vectors @ self.matrices.mass), axis=1)

    def summary(self) -> list[dict[str, Any]]:
        """JSON-ready list of modes: label, frequency (Hz), participation.

        Returns
        -------
        list of dict
            ``label``, ``frequency_hz``, ``stable`` and ``participation`` per mode.
        """
        return [
            {
                "label": self.labels[i],
                "frequency_hz": float(self.frequencies_hz[i]),
                "stable": bool(self.frequency_squared[i] > 0.0),
                "participation": dict(zip(FAMILIES, map(float, self.participation[i]))),
            }
            for i in range(self.n_modes)
        ]

    def to_dict(self, *, shapes: bool = True) -> dict[str, Any]:
        """JSON-ready payload.

        Parameters
        ----------
        shapes : bool
            Include the nodal ``w``, ``v`` of each mode (m per m of tip deflection).

        Returns
        -------
        dict
            Blade, speed, status, modes and ignored inputs.
        """
        out: dict[str, Any] = {
            "blade": self.blade.name,
            "rpm": self.rpm,
            "status": self.status,
            "message": self.message,
            "modes": self.summary(),
            "ignored": [item.to_dict() for item in self.ignored],
        }
        if shapes:
            q = self.nodal
            out["span"] = self.matrices.nodes.tolist()
            for i, mode in enumerate(out["modes"]):
                mode["shape"] = {"w": q[i, :, 0].tolist(), "v": q[i, :, 2].tolist()}
        return out

    def plot(self, *, title: str | None = None) -> Figure:
        """Mode shapes ``w`` and ``v`` along the span.

        Parameters
        ----------
        title : str or None
            Figure title; default names the blade and speed.

        Returns
        -------
        matplotlib.figure.Figure
            The figure (outside pyplot).
        """
        from ..plots.campbell import plot_mode_shapes

        return plot_mode_shapes(self, title=title)

    def save(self, out_dir: str | Path, *, stem: str = "modes") -> list[Path]:
        """Write ``stem.json`` (with shapes), ``stem.csv`` (nodal shapes), ``.png``, ``.svg``.

        Parameters
        ----------
        out_dir : str or Path
            Folder (created if missing).
        stem : str
            File name stem.

        Returns
        -------
        list of Path
            The files written.
        """
        from .. import io

        out = Path(out_dir)
        paths = [io.write_json(out / f"{stem}.json", self.to_dict(shapes=True))]
        q = self.nodal
        header = ["span"] + [f"{label} {c}" for label in self.labels for c in ("w", "v")]
        rows = [
            [float(z)] + [float(q[i, j, k]) for i in range(self.n_modes) for k in (0, 2)]
            for j, z in enumerate(self.matrices.nodes)
        ]
        paths.append(io.write_csv(out / f"{stem}.csv", header, rows))
        paths += io.save_figure(self.plot(), out / stem)
        return paths


def span_quadrature(nodes: np.ndarray, points_per_element: int = 4) -> SpanQuadrature:
    """Gauss-Legendre points per element of the mesh ``nodes`` (on [0, 1])."""
    n = v.integer("points_per_element", points_per_element, minimum=1, maximum=40)
    x, w = gauss_legendre(n)
    xi = 0.5 * (x + 1.0)
    le = np.diff(nodes)
    zeta = (nodes[:-1, None] + le[:, None] * xi).ravel()
    weights = (0.5 * le[:, None] * w).ravel()
    element = np.repeat(np.arange(le.size), n)
    return SpanQuadrature(zeta, weights, element, np.tile(xi, le.size))


class BladeSolver:
    """One blade on one mesh, solved at any rotor speed (the factorisation is shared).

    Parameters
    ----------
    blade : Blade
        The description.
    discretisation : Discretisation
        The mesh. The defaults put the first eight modes of the NREL 5MW and IEA-15
        decks within 5e-6 of a mesh 8x finer (the first ten within 1.1e-5).
    """

    def __init__(self, blade: Blade, discretisation: Discretisation = Discretisation()) -> None:
        self.matrices = mat = assemble(blade, discretisation)
        self._ignored = unused_inputs(blade)
        # labels use the kinetic energy in principal axes at the Gauss points
        self._quad = span_quadrature(mat.nodes, 4)
        q = self._quad
        le = np.diff(mat.nodes)[q.element]
        h = element_functions(le, q.xi[:, None])[0][:, 0, :]
        self._h, self._e = h, q.element
        theta = np.radians(blade.at(q.zeta, "twist") + blade.pitch)
        self._cos, self._sin = np.cos(theta), np.sin(theta)
        self._mw = blade.at(q.zeta, "mass_per_length") * q.weights

    @property
    def blade(self) -> Blade:
        return self.matrices.blade

    def stiffness(self, rpm: float) -> np.ndarray:
        """``K(Omega) = K_E + Omega^2 (K_G - K_S)`` on the free dofs.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm).

        Returns
        -------
        ndarray
            The stiffness matrix (N/m per unit dof).
        """
        omega = v.in_range("rpm", rpm, BLADE_RANGES["rotor_speed"]) * RPM
        mat = self.matrices
        return mat.stiffness + (omega * omega) * (mat.geometric - mat.softening)

    def eigen(self, rpm: float, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
        """``omega^2`` (ascending) and M-orthonormal free-dof vectors ``(mode, dof)``.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm).
        n_modes : int
            Lowest modes to compute.

        Returns
        -------
        omega2 : ndarray
            ``(n_modes,)`` squared circular frequencies (rad^2/s^2).
        vectors : ndarray
            ``(n_modes, dof)`` mass-normalised eigenvectors.

        Notes
        -----
        Solved as ``M x = mu K x`` for the largest ``mu = 1/omega^2``: the low modes
        are then the well-conditioned end of the spectrum (solving ``K x = omega^2 M x``
        directly loses them to round-off on fine meshes of blades whose stiffness
        spans five decades). A stiffness that is not positive definite (statically
        unstable) falls back to the direct form, which resolves the negative root.
        """
        import scipy.linalg  # on use: keeps the CLI's start-up light

        mat = self.matrices
        n = v.integer("modes", n_modes, minimum=1, maximum=mat.size)
        k = self.stiffness(rpm)
        try:
            mu, x = scipy.linalg.eigh(mat.mass, k, subset_by_index=[mat.size - n, mat.size - 1])
            lam, x = 1.0 / mu[::-1], x[:, ::-1]
        except np.linalg.LinAlgError:
            lam, x = scipy.linalg.eigh(k, mat.mass, subset_by_index=[0, n - 1])
        x = x / np.sqrt(np.sum(x * (mat.mass @ x), axis=0))
        return lam, x.T

    def _principal(self, vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Flap and edge displacements ``(mode, point)`` at the quadrature points."""
        q = self.matrices.full_vector(vectors)
        e, h = self._e, self._h

        def value(k: int) -> np.ndarray:
            return (
                q[:, e, k] * h[:, 0]
                + q[:, e, k + 1] * h[:, 1]
                + (q[:, e + 1, k] * h[:, 2] + q[:, e + 1, k + 1] * h[:, 3])
            )

        w, vv = value(0), value(2)
        return w * self._cos + vv * self._sin, vv * self._cos - w * self._sin

    def participation(self, vectors: np.ndarray) -> np.ndarray:
        """Kinetic-energy shares along the principal flap and edge axes.

        Parameters
        ----------
        vectors : ndarray
            ``(mode, dof)`` free-dof vectors.

        Returns
        -------
        ndarray
            ``(mode, 2)`` shares (flap, edge), each row summing to 1.
        """
        uf, ue = self._principal(vectors)
        flap, edge = uf**2 @ self._mw, ue**2 @ self._mw
        total = flap + edge
        return np.stack([flap / total, edge / total], axis=1)

    def _split_degenerate(self, lam: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Within a cluster of equal eigenvalues (an untwisted blade with equal flap and
        edge stiffness at rest), pick the basis that separates flap from edge."""
        tol = 1e-9 * max(float(np.max(np.abs(lam))), 1e-300)
        x = x.copy()
        i = 0
        while i < lam.size:
            j = i + 1
            while j < lam.size and abs(lam[j] - lam[i]) <= tol:
                j += 1
            if j - i > 1:
                uf, _ = self._principal(x[i:j])
                form = (uf * self._mw) @ uf.T  # flap kinetic energy, bilinear
                _, rot = np.linalg.eigh(form)
                x[i:j] = rot[:, ::-1].T @ x[i:j]  # flap-most first
            i = j
        return x

    def modes(self, rpm: float, n_modes: int = DEFAULT_MODES) -> BladeModes:
        """The lowest ``n_modes`` modes at ``rpm``, labelled and tip-normalised.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm), >= 0.
        n_modes : int
            Modes to return (ascending frequency).

        Returns
        -------
        BladeModes
            Frequencies, shapes, labels and a status.
        """
        lam, x = self.eigen(rpm, n_modes)
        x = _tip_normalised(self.matrices, self._split_degenerate(lam, x))
        part = self.participation(x)
        labels = label_modes(part)
        unstable = np.flatnonzero(lam <= 0.0)
        status, message = "ok", ""
        if unstable.size:
            status = STATICALLY_UNSTABLE
            message = (
                f"{labels[unstable[0]]} has omega^2 = {lam[unstable[0]]:.4g} rad^2/s^2 <= 0 "
                f"at {rpm:g} rpm: the straight blade buckles under the in-plane softening"
            )
        return BladeModes(
            float(rpm), lam, x, part, labels, self.matrices, self._ignored, status, message
        )


def _tip_normalised(mat: BladeMatrices, x: np.ndarray) -> np.ndarray:
    tip = x[:, -DOF_PER_NODE:]
    w, vv = tip[:, 0], tip[:, 2]
    size = np.hypot(w, vv)
    dominant = np.where(np.abs(w) >= np.abs(vv), w, vv)
    scale = np.where(size > 0, np.sign(dominant) / np.where(size > 0, size, 1.0), 1.0)
    return x * scale[:, None]


def label_modes(participation: np.ndarray) -> tuple[str, ...]:
    """ "1st flap", "1st edge", ... from energy shares, counted in row order."""
    counts = dict.fromkeys(FAMILIES, 0)
    labels = []
    for row in participation:
        family = FAMILIES[int(np.argmax(row))]
        counts[family] += 1
        labels.append(f"{ordinal(counts[family])} {family}")
    return tuple(labels)


def blade_modes(
    blade: Blade,
    rpm: float | None = None,
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
) -> BladeModes:
    """Linear modes of ``blade`` at a held rotor speed.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : float or None
        Rotor speed (rpm), >= 0; ``None`` takes the blade file's own speed (0 if none).
    n_modes : int
        Modes to return (ascending frequency).
    discretisation : Discretisation
        Finite-element mesh.

    Returns
    -------
    BladeModes
        Frequencies (Hz), shapes and flap/edge labels of the lowest ``n_modes`` modes.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> from rotbeam.blade import blade_from_beam
    >>> m = blade_modes(blade_from_beam(TABLE2), 0.0, n_modes=2)
    >>> m.labels
    ('1st flap', '1st edge')
    """
    if rpm is None:
        rpm = blade.rotor_speed or 0.0
    return BladeSolver(blade, discretisation).modes(rpm, n_modes)
