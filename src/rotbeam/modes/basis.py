"""A modal basis: mode shapes in the rotor-plane frame with the span rule that integrates them.

Every coefficient of the shortening models is an integral over the span of products of
basis shapes and section properties (:mod:`rotbeam.coefficients.tensors`). Two kinds of
basis provide the shapes behind one interface, :class:`ModeShapes`:

* :func:`cantilever_shapes`: the closed-form clamped-free modes of the uniform beam
  (:mod:`rotbeam.modes.cantilever`), bending in one direction: the paper's basis, the fast
  path and the test oracle;
* :func:`mode_shapes`: a blade's finite-element modes at a rotor speed
  (:class:`rotbeam.modes.rotating.BladeModes`), coupled flap and edge.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..quadrature import nodes_for_wavenumber
from .cantilever import cantilever_mode
from .rotating import BladeModes, ordinal

__all__ = ["COMPONENTS", "ModeShapes", "cantilever_shapes", "mode_shapes"]

COMPONENTS = ("w", "v")
"""Displacement components of a shape: ``w`` out of the plane of rotation (flapwise at zero
twist and pitch), ``v`` in it (edgewise)."""

Shape = Callable[[np.ndarray, int], np.ndarray]


@dataclass(frozen=True, eq=False)
class ModeShapes:
    """A modal basis in the rotor-plane frame, with the span rule that integrates it.

    Parameters
    ----------
    shape : callable
        ``shape(zeta, derivative) -> (mode, len(components), point)``: the components
        named by ``components`` (m per m of tip deflection) and their
        ``zeta``-derivatives, ``derivative`` in 0..2.
    breaks : ndarray
        Element boundaries on [0, 1] (every property station among them); the shapes
        are smooth between breaks.
    points : int
        Gauss-Legendre points per element.
    labels : tuple of str
        "1st flap", "1st edge", ... (one per mode).
    rpm : float
        Rotor speed the shapes belong to (rpm).
    components : tuple of int
        Which of :data:`COMPONENTS` the shapes have (indices): ``(0, 1)`` for coupled
        shapes, ``(1,)`` for a basis bending in the plane of rotation only. The other
        component is zero, so the quadrature never evaluates or stores it.
    """

    shape: Shape
    breaks: np.ndarray
    points: int
    labels: tuple[str, ...]
    rpm: float = 0.0
    components: tuple[int, ...] = (0, 1)

    @property
    def n_modes(self) -> int:
        """Modes in the basis."""
        return len(self.labels)

    def full(self, zeta: np.ndarray | float, derivative: int = 0) -> np.ndarray:
        """Both components ``(w, v)`` of every shape, the absent one zero.

        Parameters
        ----------
        zeta : float or ndarray
            Span fractions ``r / L`` in [0, 1].
        derivative : int
            0, 1 or 2.

        Returns
        -------
        ndarray
            ``(mode, 2, point)`` (m per m of tip deflection, per ``zeta^derivative``).
        """
        zeta = np.atleast_1d(np.asarray(zeta, dtype=float))
        values = self.shape(zeta, derivative)
        if self.components == (0, 1):
            return values
        out = np.zeros((values.shape[0], 2, zeta.size))
        out[:, list(self.components)] = values
        return out


def mode_shapes(modes: BladeModes, *, points: int = 6) -> ModeShapes:
    """The finite-element modes as a basis.

    Parameters
    ----------
    modes : BladeModes
        A blade's modes at one rotor speed.
    points : int
        Gauss points per element: 6 integrate every polynomial product of the
        coefficients exactly (degree <= 11).

    Returns
    -------
    ModeShapes
        Coupled shapes ``(w, v)`` on the finite-element mesh.
    """
    return ModeShapes(modes.shape, modes.matrices.nodes, points, modes.labels, modes.rpm)


def cantilever_shapes(
    indices: Sequence[int], direction: str = "edge", *, points: int | None = None
) -> ModeShapes:
    """Closed-form clamped-free modes ``indices`` bending in one direction.

    The uniform beam's exact basis: with it a uniform blade gives the paper's
    coefficients (:func:`rotbeam.mode_coefficients`).

    Parameters
    ----------
    indices : sequence of int
        Cantilever mode numbers (1-based).
    direction : {"edge", "flap"}
        Bending in the plane of rotation (``v``, the paper's) or out of it (``w``).
    points : int or None
        Gauss-Legendre points on the one element [0, 1]; default: enough for the
        highest mode's wavenumber (:func:`rotbeam.quadrature.nodes_for_wavenumber`).

    Returns
    -------
    ModeShapes
        One component, one element.
    """
    if direction not in ("edge", "flap"):
        raise InputError(f"direction: must be 'edge' or 'flap', got {direction!r}")
    shapes = [cantilever_mode(i) for i in indices]

    def shape(zeta: np.ndarray, derivative: int = 0) -> np.ndarray:
        zeta = np.asarray(zeta, dtype=float)
        return np.stack([s(zeta, derivative) for s in shapes])[:, None]

    n = points if points is not None else nodes_for_wavenumber(shapes[-1].k)
    labels = tuple(f"{ordinal(i)} {direction}" for i in indices)
    component = COMPONENTS.index("v" if direction == "edge" else "w")
    return ModeShapes(shape, np.array([0.0, 1.0]), n, labels, components=(component,))
