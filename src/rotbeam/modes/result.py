"""The modes of one beam at one rotor speed, and the span quadrature on its mesh.

:class:`BladeModes` holds frequencies, shapes, labels and energy shares; it saves,
plots and serialises itself. Shapes: ``w``, ``v`` (Hermite cubics, continuous slopes),
``phi`` and ``u`` (cubic in each element) of the twist axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..blade.description import Blade, IgnoredInput
from ..errors import InputError
from .fem import BladeMatrices, element_functions, gauss_legendre, lagrange_functions

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["COMPONENTS", "BladeModes", "SpanQuadrature", "span_quadrature"]

COMPONENTS = ("w", "v", "phi", "u")
"""Shape components: out of and in the plane of rotation (m per m of tip deflection;
a tower's fore-aft and side-side), twist (rad) and stretch (m)."""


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


def evaluate(
    matrices: BladeMatrices, vectors: np.ndarray, zeta: np.ndarray, derivative: int, name: str
) -> np.ndarray:
    """``d^n(name)/d zeta^n`` ``(mode, point)`` of free-dof ``vectors`` at ``zeta``."""
    nodes = matrices.nodes
    e = np.clip(np.searchsorted(nodes, zeta, side="right") - 1, 0, nodes.size - 2)
    le = np.diff(nodes)[e]
    xi = (zeta - nodes[e]) / le
    if name in ("w", "v"):
        funcs = element_functions(le, xi[:, None] * np.ones((1, 1)))
        f = funcs[derivative][:, 0, :]  # (point, 4)
        q = matrices.full_vector(vectors)  # (mode, node, 4)
        k = 0 if name == "w" else 2
        dofs = np.stack([q[:, e, k], q[:, e, k + 1], q[:, e + 1, k], q[:, e + 1, k + 1]], axis=-1)
        return np.sum(dofs * f, axis=-1)
    if derivative > 1:
        raise InputError(f"derivative: {name} is continuous only to order 0 or 1, got 2")
    nodal = matrices.component(vectors, name)
    mid = matrices.midpoints(vectors, name)
    f, d = lagrange_functions(le, xi[:, None])
    g = (f if derivative == 0 else d)[:, 0, :]
    dofs = np.stack([nodal[:, e], mid[:, e, 0], mid[:, e, 1], nodal[:, e + 1]], axis=-1)
    return np.sum(dofs * g, axis=-1)


@dataclass(frozen=True, eq=False)
class BladeModes:
    """Modes of one blade (or tower) at one rotor speed.

    Parameters
    ----------
    rpm : float
        Rotor speed (rpm).
    frequency_squared : ndarray
        ``omega^2`` (rad^2/s^2), ascending; < 0 means statically unstable, 0 a
        rigid-body mode of a free root.
    vectors : ndarray
        Free-dof eigenvectors ``(mode, dof)``. A bending mode is scaled to unit tip
        deflection ``sqrt(w^2 + v^2) = 1`` (m per m), a torsion mode to a unit tip
        twist (rad), an axial mode to a unit tip stretch (m); the larger tip component
        positive.
    participation : ndarray
        ``(mode, family)`` kinetic-energy shares, in the order of :attr:`families`;
        each row sums to 1.
    labels : tuple of str
        "1st flap", "1st edge", "1st torsion", ... ("1st fore-aft", "1st side-side" for a
        tower).
    matrices : BladeMatrices
        The assembled problem (mesh, matrices, model options) the modes belong to.
    ignored : tuple of IgnoredInput
        Inputs the model does not use.
    status, message : str
        ``"ok"`` or ``"statically_unstable"`` (a mode with ``omega^2 < 0``).
    families : tuple of str
        The columns of :attr:`participation`: ``("flap", "edge")`` for the bending
        model, then ``"torsion"`` and ``"axial"`` when the model has them; a tower's
        bending families are ``"fore-aft"`` and ``"side-side"``.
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
    families: tuple[str, ...] = ("flap", "edge")

    @property
    def blade(self) -> Blade:
        return self.matrices.blade

    @property
    def frequencies_hz(self) -> np.ndarray:
        """``omega / 2 pi`` (Hz); 0 where statically unstable or a rigid-body mode."""
        return np.sqrt(np.maximum(self.frequency_squared, 0.0)) / (2.0 * math.pi)

    @property
    def n_modes(self) -> int:
        return int(self.frequency_squared.size)

    @property
    def nodal(self) -> np.ndarray:
        """Nodal values ``(mode, node, 4)``: ``w, dw/dzeta, v, dv/dzeta`` (root included)."""
        return self.matrices.full_vector(self.vectors)

    @property
    def components(self) -> tuple[str, ...]:
        """The shape components the model has: ``w``, ``v``, then ``phi``, ``u``."""
        out = ["w", "v"]
        if self.matrices.torsion:
            out.append("phi")
        if self.matrices.axial:
            out.append("u")
        return tuple(out)

    def shape(
        self,
        zeta: np.ndarray | float,
        derivative: int = 0,
        components: tuple[str, ...] = ("w", "v"),
    ) -> np.ndarray:
        """``d^n / d zeta^n`` of the shape components at ``zeta``.

        Parameters
        ----------
        zeta : float or ndarray
            Span fractions ``r / L`` in [0, 1].
        derivative : int
            0, 1 or 2 for ``w`` and ``v`` (Hermite cubics: continuous slopes, curvature
            piecewise linear); 0 or 1 for ``phi`` and ``u`` (cubic in each element).
        components : tuple of str
            Any of :data:`COMPONENTS`: ``w`` (out of the plane of rotation, m per m of
            tip deflection), ``v`` (in it), ``phi`` (twist, rad), ``u`` (stretch, m);
            zero for an unknown the model does not have.

        Returns
        -------
        ndarray
            ``(mode, component, point)``; with the default, component 0 is ``w`` and
            1 is ``v`` (a tower's fore-aft and side-side).
        """
        derivative = v.integer("derivative", derivative, minimum=0, maximum=2)
        for name in components:
            if name not in COMPONENTS:
                raise InputError(
                    f"components: each must be one of {', '.join(COMPONENTS)}, got {name!r}"
                )
        zeta = np.atleast_1d(np.asarray(zeta, dtype=float))
        return np.stack(
            [evaluate(self.matrices, self.vectors, zeta, derivative, c) for c in components],
            axis=1,
        )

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
        """``x^T M x`` of each mode at its scaling.

        Returns
        -------
        ndarray
            ``(mode,)`` generalized masses (kg; kg m^2 for a unit-twist mode).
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
                "stable": bool(self.frequency_squared[i] >= 0.0),
                "participation": dict(zip(self.families, map(float, self.participation[i]))),
            }
            for i in range(self.n_modes)
        ]

    def to_dict(self, *, shapes: bool = True) -> dict[str, Any]:
        """JSON-ready payload.

        Parameters
        ----------
        shapes : bool
            Include the nodal ``w``, ``v`` (and ``phi``, ``u`` when the model has them)
            of each mode.

        Returns
        -------
        dict
            Blade, kind, speed, status, model options, families, modes and ignored
            inputs.
        """
        out: dict[str, Any] = {
            "blade": self.blade.name,
            "kind": self.blade.kind,
            "rpm": self.rpm,
            "status": self.status,
            "message": self.message,
            "families": list(self.families),
            "model": self.matrices.model.to_dict(),
            "modes": self.summary(),
            "ignored": [item.to_dict() for item in self.ignored],
        }
        if shapes:
            q = self.nodal
            out["span"] = self.matrices.nodes.tolist()
            extra = {c: self.matrices.component(self.vectors, c) for c in self.components[2:]}
            for i, mode in enumerate(out["modes"]):
                mode["shape"] = {"w": q[i, :, 0].tolist(), "v": q[i, :, 2].tolist()}
                for c, values in extra.items():
                    mode["shape"][c] = values[i].tolist()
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
        extra = {c: self.matrices.component(self.vectors, c) for c in self.components[2:]}
        names = ("w", "v") + tuple(extra)
        header = ["span"] + [f"{label} {c}" for label in self.labels for c in names]
        rows = []
        for j, z in enumerate(self.matrices.nodes):
            row = [float(z)]
            for i in range(self.n_modes):
                row += [float(q[i, j, 0]), float(q[i, j, 2])]
                row += [float(extra[c][i, j]) for c in extra]
            rows.append(row)
        paths.append(io.write_csv(out / f"{stem}.csv", header, rows))
        paths += io.save_figure(self.plot(), out / stem)
        return paths
