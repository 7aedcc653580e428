"""What holds a tower besides its base: tension wires, a platform, distributed springs.

Frame of a tower: ``z`` up the tower from its flexible base, ``x`` fore-aft (downwind,
rotbeam's ``w``: the tower's "flap" direction), ``y`` side-side (rotbeam's ``v``). Rigid-
body motions of a point are ordered as the platform matrices of BModes and HydroDyn:
surge (x), sway (y), heave (z), roll (about x), pitch (about y), yaw (about z); units
N/m, N/rad, N m/rad for stiffness and kg, kg m, kg m^2 for mass.

The records hold the inputs as BModes takes them (``tow_support``): wires as a lateral
spring at a height, the platform's rigid-body mass and inertia about its mass centre and
its hydrodynamic added mass, hydrostatic and mooring stiffness about a reference point,
and springs and added mass per length along the tower (a monopile's soil, water).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..limits import BLADE_RANGES
from .fields import as_numbers

__all__ = ["Platform", "SpanTable", "TowerSupport", "Wires"]


def _matrix(name: str, value: Any) -> np.ndarray:
    a = as_numbers(name, value)
    if a.size != 36:
        raise InputError(f"{name}: expected a 6x6 matrix (36 numbers), got {a.size}")
    a = a.reshape(6, 6)
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class Wires:
    """Tension wires attached at one height of a tower (BModes' ``tow_support`` 1).

    BModes adds ``n k cos^2(angle)`` to the fore-aft and to the side-side translational
    stiffness of the attachment node, the wires' horizontal stiffness.

    Parameters
    ----------
    height : float
        Attachment height above the flexible base (m), within the tower.
    count : int
        Number of wires at this height (>= 3, as BModes requires).
    stiffness : float
        Spring constant of one wire (N/m), >= 0.
    angle : float
        Angle of the wires to the horizontal plane (deg), in [0, 90].
    """

    height: float
    count: int
    stiffness: float
    angle: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "height", v.real("wire height", self.height, minimum=0.0))
        object.__setattr__(self, "count", v.integer("n_wires", self.count, minimum=3))
        object.__setattr__(
            self,
            "stiffness",
            v.in_range("wire_stfness", self.stiffness, BLADE_RANGES["wire_stiffness"]),
        )
        angle = v.real("th_wire", self.angle, minimum=0.0, strict=False, maximum=90.0)
        object.__setattr__(self, "angle", angle)

    @property
    def lateral_stiffness(self) -> float:
        """``n k cos^2(angle)`` (N/m), added in each horizontal direction."""
        return self.count * self.stiffness * float(np.cos(np.radians(self.angle))) ** 2


@dataclass(frozen=True, eq=False)
class SpanTable:
    """A quantity per length given at heights along a tower, linear between them and zero
    outside (as BModes interpolates ``distr_k`` and ``distr_m``).

    Parameters
    ----------
    height : array_like
        Heights above the flexible base (m), increasing.
    value : array_like
        Values at those heights (N/m^2 for springs, kg/m for added mass), >= 0.
    """

    height: np.ndarray
    value: np.ndarray

    def __post_init__(self) -> None:
        z = as_numbers("z_distr", self.height)
        q = as_numbers("distr", self.value)
        if z.size != q.size or z.size < 2:
            raise InputError(
                f"distributed support: need as many heights as values (at least 2), got "
                f"{z.size} and {q.size}"
            )
        if np.any(np.diff(z) <= 0.0):
            raise InputError("z_distr: heights must increase strictly")
        if np.any(q < 0.0):
            raise InputError("distr: values must be >= 0")
        z.flags.writeable = q.flags.writeable = False
        object.__setattr__(self, "height", z)
        object.__setattr__(self, "value", q)

    def at(self, height: np.ndarray) -> np.ndarray:
        """The value at ``height`` (m): linear inside the table, 0 outside."""
        h = np.asarray(height, dtype=float)
        inside = (h >= self.height[0]) & (h <= self.height[-1])
        return np.where(inside, np.interp(h, self.height, self.value), 0.0)


@dataclass(frozen=True, eq=False)
class Platform:
    """A platform or foundation under a tower base (BModes' platform block).

    Parameters
    ----------
    mass : ndarray
        6x6 rigid-body mass matrix of the platform about its mass centre (kg, kg m,
        kg m^2), surge..yaw.
    mass_height : float
        Height of the platform's mass centre relative to the flexible tower base (m,
        negative below it).
    added_mass, hydrostatic, mooring : ndarray
        6x6 hydrodynamic added mass, hydrostatic stiffness and mooring (or foundation)
        stiffness about the reference point.
    reference_height : float
        Height of that reference point relative to the flexible tower base (m).
    """

    mass: np.ndarray
    mass_height: float
    added_mass: np.ndarray
    hydrostatic: np.ndarray
    mooring: np.ndarray
    reference_height: float

    def __post_init__(self) -> None:
        for name in ("mass", "added_mass", "hydrostatic", "mooring"):
            object.__setattr__(self, name, _matrix(name, getattr(self, name)))
        for name in ("mass_height", "reference_height"):
            object.__setattr__(self, name, v.real(name, getattr(self, name)))
        if np.any(np.diag(self.mass) < 0.0):
            raise InputError("platform mass: diagonal must be >= 0")

    @staticmethod
    def transfer(height: float) -> np.ndarray:
        """``T`` with (point motion) = ``T`` (base motion) for a rigid link from the base
        to a point ``height`` (m) above it: surge = x + h pitch, sway = y - h roll.

        Parameters
        ----------
        height : float
            Height of the point above the base (m, negative below).

        Returns
        -------
        ndarray
            6x6 matrix.
        """
        t = np.eye(6)
        t[0, 4] = height
        t[1, 3] = -height
        return t

    def base_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Mass and stiffness (6x6, surge..yaw) seen at the tower base.

        Returns
        -------
        mass, stiffness : ndarray
            ``T_c^T M T_c + T_r^T A T_r`` and ``T_r^T (C + K) T_r``.
        """
        tc, tr = self.transfer(self.mass_height), self.transfer(self.reference_height)
        mass = tc.T @ self.mass @ tc + tr.T @ self.added_mass @ tr
        stiffness = tr.T @ (self.hydrostatic + self.mooring) @ tr
        return mass, stiffness


@dataclass(frozen=True, eq=False)
class TowerSupport:
    """Everything that holds a tower besides its root condition.

    Parameters
    ----------
    wires : tuple of Wires
        Tension wires (BModes allows two attachment heights).
    platform : Platform or None
        Platform or foundation matrices at the base.
    springs : SpanTable or None
        Lateral springs per length (N/m^2), fore-aft and side-side alike.
    added_mass : SpanTable or None
        Lateral added mass per length (kg/m), fore-aft and side-side alike.
    """

    wires: tuple[Wires, ...] = field(default=())
    platform: Platform | None = None
    springs: SpanTable | None = None
    added_mass: SpanTable | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "wires", tuple(self.wires))

    @property
    def breakpoints(self) -> np.ndarray:
        """Heights (m) where a support acts or its table starts, ends or bends; the mesh
        puts a node on each, so no element straddles a kink."""
        points = [w.height for w in self.wires]
        for table in (self.springs, self.added_mass):
            if table is not None:
                points += table.height.tolist()
        return np.array(sorted(set(points)))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready inputs.

        Returns
        -------
        dict
            Wires, platform matrices and distributed tables, arrays as lists.
        """
        out: dict[str, Any] = {
            "wires": [
                {"height": w.height, "count": w.count, "stiffness": w.stiffness, "angle": w.angle}
                for w in self.wires
            ]
        }
        if self.platform is not None:
            p = self.platform
            out["platform"] = {
                "mass": p.mass.tolist(),
                "mass_height": p.mass_height,
                "added_mass": p.added_mass.tolist(),
                "hydrostatic": p.hydrostatic.tolist(),
                "mooring": p.mooring.tolist(),
                "reference_height": p.reference_height,
            }
        for name in ("springs", "added_mass"):
            table = getattr(self, name)
            if table is not None:
                out[name] = {"height": table.height.tolist(), "value": table.value.tolist()}
        return out
