"""The fields of a beam description: per-station arrays, their units, validation and the
records of inputs that are listed rather than used (:class:`IgnoredInput`) or applied on
reading (:class:`Adjustment`).

Sign conventions (rotbeam's rotor-plane frame, see :mod:`rotbeam.blade.description`):
``w`` is out of the plane of rotation, ``v`` in it; the section's principal flap and
edge axes are turned from ``(w, v)`` by ``theta = twist + pitch``. The chord direction
(the section's edgewise axis) is ``(-sin theta, cos theta)`` in ``(w, v)``. The three
chordwise offsets are measured from the blade's reference axis along the chord, with
BModes' sign: a positive offset points along ``-(-sin theta, cos theta)``, i.e. towards
``-v`` at zero twist and pitch (verified against BModes v3.00's element, which negates
the offsets of a wind-turbine blade before using them in its helicopter-convention
equations).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..limits import BLADE_RANGES

__all__ = [
    "HUB_CONN",
    "KINDS",
    "ROOTS",
    "SOURCE_NAMES",
    "STATION_FIELDS",
    "Adjustment",
    "IgnoredInput",
    "StationField",
    "station_array",
]


@dataclass(frozen=True)
class StationField:
    """One per-station property of a beam description.

    Parameters
    ----------
    required : bool
        Whether every description must give it.
    unit : str
        Its unit as the docs print it.
    sign : {"positive", "nonnegative", "any"}
        ``"positive"``: every value > 0; ``"nonnegative"``: >= 0; ``"any"``: angles and
        offsets of either sign.
    meaning : str
        One line for the docs and the TOML reference.
    """

    required: bool
    unit: str
    sign: str
    meaning: str


STATION_FIELDS: dict[str, StationField] = {
    "span": StationField(True, "-", "nonnegative", "station r/L from the root, 0 to 1"),
    "mass_per_length": StationField(True, "kg/m", "positive", "mass per length"),
    "flap_stiffness": StationField(True, "N m^2", "positive", "flapwise (fore-aft) EI"),
    "edge_stiffness": StationField(True, "N m^2", "positive", "edgewise (side-side) EI"),
    "twist": StationField(True, "deg", "any", "structural twist of the principal axes"),
    "torsion_stiffness": StationField(False, "N m^2", "positive", "torsional stiffness GJ"),
    "flap_inertia": StationField(
        False, "kg m", "nonnegative", "mass moment of inertia about the flapwise bending axis"
    ),
    "edge_inertia": StationField(
        False, "kg m", "nonnegative", "mass moment of inertia about the edgewise bending axis"
    ),
    "inertia_twist": StationField(False, "deg", "any", "twist of the inertia principal axes"),
    "axial_stiffness": StationField(False, "N", "positive", "axial stiffness EA"),
    "mass_centre_offset": StationField(
        False, "m", "any", "chordwise offset of the mass centre from the reference axis"
    ),
    "shear_centre_offset": StationField(
        False, "m", "any", "chordwise offset of the shear centre from the reference axis"
    ),
    "tension_centre_offset": StationField(
        False, "m", "any", "chordwise offset of the tension centre from the reference axis"
    ),
}
"""Per-station arrays by name (the TOML keys and CSV columns are these names)."""

KINDS = ("blade", "tower")
"""What a :class:`Blade` describes: a rotating blade or a tower (never rotating)."""

ROOTS: dict[str, str] = {
    "clamped": "every root motion fixed (BModes hub_conn 1, cantilever)",
    "free": "nothing fixed at the root (hub_conn 2, free-free: a floating tower on its platform)",
    "axial_torsion": "stretch and twist fixed, lateral motion and rocking free "
    "(hub_conn 3: a monopile on foundation springs)",
    "pinned": "displacements and twist fixed, bending slopes free (hub_conn 4: a "
    "hinged blade or a cable)",
}
"""Root conditions by name, with the BModes ``hub_conn`` each reads as."""

HUB_CONN = {1: "clamped", 2: "free", 3: "axial_torsion", 4: "pinned"}
"""BModes ``hub_conn`` -> root condition."""

SOURCE_NAMES: dict[str, dict[str, str]] = {
    "bmodes": {
        "span": "sec_loc",
        "mass_per_length": "mass_den",
        "flap_stiffness": "flp_stff",
        "edge_stiffness": "edge_stff",
        "twist": "str_tw",
        "torsion_stiffness": "tor_stff",
        "axial_stiffness": "axial_stff",
        "flap_inertia": "flp_iner",
        "edge_inertia": "edge_iner",
        "inertia_twist": "tw_iner",
        "mass_centre_offset": "cg_offst",
        "shear_centre_offset": "sc_offst",
        "tension_centre_offset": "tc_offst",
        "tip_mass": "tip_mass",
        "tip_offset": "cm_loc",
        "tip_axial_offset": "cm_axial",
        "tip_edge_inertia": "ixx_tip",
        "tip_flap_inertia": "iyy_tip",
        "tip_torsion_inertia": "izz_tip",
        "tip_flap_edge_product": "ixy_tip",
        "tip_torsion_edge_product": "izx_tip",
        "tip_flap_torsion_product": "iyz_tip",
        "length": "radius",
        "hub_radius": "hub_rad",
        "pitch": "bl_thp",
        "rotor_speed": "rot_rpm",
        "root": "hub_conn",
    },
    "elastodyn": {
        "span": "BlFract",
        "mass_per_length": "BMassDen",
        "flap_stiffness": "FlpStff",
        "edge_stiffness": "EdgStff",
        "twist": "StrcTwst",
        "precone": "PreCone(1)",
        "pitch": "BlPitch(1)",
        "tip_mass": "TipMass(1)",
        "rotor_speed": "RotSpeed",
    },
}
"""Field -> the input's name in each source format (for lists and messages)."""


@dataclass(frozen=True)
class IgnoredInput:
    """An input the model does not use, kept so every result can list it.

    Parameters
    ----------
    name : str
        The input's name in its source file (e.g. ``"FlStTunr(1)"``).
    max_abs : float
        Largest magnitude found (0 means the omission changes nothing).
    reason : str
        What the model assumes instead, and the effect of leaving it out.
    warn : bool
        Whether leaving it out changes the answer (a nonzero offset does; a finite
        torsional stiffness, replaced by a rigid section, is an idealisation).
    """

    name: str
    max_abs: float
    reason: str
    warn: bool = True

    @property
    def nonzero(self) -> bool:
        return self.max_abs != 0.0

    def to_dict(self) -> dict[str, Any]:
        """The record as JSON-ready data.

        Returns
        -------
        dict
            ``name``, ``max_abs``, ``reason`` and ``warning`` (it matters here).
        """
        return {
            "name": self.name,
            "max_abs": self.max_abs,
            "reason": self.reason,
            "warning": self.warn and self.nonzero,
        }


@dataclass(frozen=True)
class Adjustment:
    """A factor of the source file that scales inputs (BModes multipliers, ElastoDyn tuners).

    Parameters
    ----------
    name : str
        The name in the source file (``"AdjBlMs"``, ``"sec_mass_mult"``).
    value : float
        The factor (-).
    applied : bool
        True if rotbeam applied it to the description on reading (section-property
        factors); False if it acts on something rotbeam does not model, such as
        ElastoDyn's modal stiffness tuners, which multiply the generalized stiffness of
        one of ElastoDyn's own modes.
    effect : str
        What it scales, and for one that is not applied, what applying it would do.
    """

    name: str
    value: float
    applied: bool
    effect: str

    def to_dict(self) -> dict[str, Any]:
        """The record as JSON-ready data.

        Returns
        -------
        dict
            ``name``, ``value``, ``applied`` and ``effect``.
        """
        return {
            "name": self.name,
            "value": self.value,
            "applied": self.applied,
            "effect": self.effect,
        }


def as_numbers(name: str, values: Any) -> np.ndarray:
    """``values`` as a finite float vector, or an :class:`InputError` naming ``name``."""
    try:
        a = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a list of numbers") from None
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise InputError(f"{name}[{i}]: must be finite, got {a[i]!r}")
    return a


def station_array(name: str, values: Any, size: int) -> np.ndarray:
    """Validate one per-station array (read-only on return).

    Parameters
    ----------
    name : str
        A key of :data:`STATION_FIELDS` other than ``"span"``.
    values : array_like
        One value per station, in the field's unit.
    size : int
        Number of stations.

    Returns
    -------
    ndarray
        The validated values (read-only).
    """
    spec = STATION_FIELDS[name]
    a = as_numbers(name, values)
    if spec.sign != "any":
        bad = a <= 0.0 if spec.sign == "positive" else a < 0.0
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            op = ">" if spec.sign == "positive" else ">="
            raise InputError(f"{name}[{i}]: must be {op} 0 {spec.unit}, got {a[i]:g}")
    bounds = BLADE_RANGES.get(name)
    if bounds is not None:  # e.g. EI = 1e308 overflows the matrices
        out = ~((a >= bounds.low) & (a <= bounds.high))
        if out.any():
            i = int(np.flatnonzero(out)[0])
            raise InputError(f"{name}[{i}]: must be in {bounds.text()}, got {a[i]:g}")
    if a.size != size:
        raise InputError(f"{name}: expected {size} values (one per station), got {a.size}")
    a.flags.writeable = False
    return a


def span_array(values: Any) -> np.ndarray:
    """Validate the stations ``r/L``: from 0 to 1, non-decreasing, at most two equal in a
    row (a repeated station is a step in the properties, as BModes tower decks write the
    joint of a pile and a tower)."""
    s = as_numbers("span", values)
    if s.size < 2:
        raise InputError(f"span: need at least 2 stations, got {s.size}")
    if s[0] != 0.0 or s[-1] != 1.0:
        raise InputError(f"span: must run from 0 to 1, got {s[0]:g} .. {s[-1]:g}")
    d = np.diff(s)
    if np.any(d < 0.0):
        i = int(np.flatnonzero(d < 0.0)[0]) + 1
        raise InputError(f"span[{i}]: stations must not decrease, got {s[i]:g}")
    flat = d == 0.0
    if np.any(flat[:-1] & flat[1:]) or flat[0] or flat[-1]:
        i = int(np.flatnonzero(flat)[0]) + 1
        raise InputError(
            f"span[{i}]: a station may repeat once (a step in the properties), not three "
            f"times or at the root or tip, got {s[i]:g}"
        )
    s.flags.writeable = False
    return s
