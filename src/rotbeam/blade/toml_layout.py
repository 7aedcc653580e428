"""rotbeam's TOML blade file: its keys, and the writer that :func:`read_blade_toml` inverts.

One table of keys (:data:`SCALARS`) so the reader, the writer and the docs agree.
"""

from __future__ import annotations

import json
from typing import Any

from ..errors import InputError
from .fields import STATION_FIELDS

__all__ = ["SCALARS", "STRINGS", "blade_toml"]

# TOML section -> {key: Blade field}; one table so the reader, writer and docs agree.
SCALARS: dict[str, dict[str, str]] = {
    "blade": {
        "name": "name",
        "length": "length",
        "tip_radius": "tip_radius",
        "hub_radius": "hub_radius",
        "precone": "precone",
        "pitch": "pitch",
        "rotor_speed": "rotor_speed",
        "hub_mass": "hub_mass",
        "hub_inertia": "hub_inertia",
        "kind": "kind",
        "root": "root",
    },
    "tip": {
        "mass": "tip_mass",
        "flap_inertia": "tip_flap_inertia",
        "edge_inertia": "tip_edge_inertia",
        "torsion_inertia": "tip_torsion_inertia",
        "offset": "tip_offset",
        "axial_offset": "tip_axial_offset",
        "flap_edge_product": "tip_flap_edge_product",
        "torsion_edge_product": "tip_torsion_edge_product",
        "flap_torsion_product": "tip_flap_torsion_product",
    },
}
STRINGS = ("name", "kind", "root")


def blade_toml(blade: Any) -> str:
    """The TOML text of ``blade`` that :func:`read_blade_toml` reads back to an equal one.

    Parameters
    ----------
    blade : rotbeam.blade.Blade
        The description (a tower's wires and platform have no TOML form).

    Returns
    -------
    str
        The blade-file text.
    """
    lines = ["[blade]", f"name = {json.dumps(blade.name)}"]
    lines += [f"length = {blade.length!r}", f"hub_radius = {blade.hub_radius!r}"]
    lines += [f"precone = {blade.precone!r}", f"pitch = {blade.pitch!r}"]
    lines.append(f"hub_mass = {blade.hub_mass!r}")
    if blade.hub_inertia is not None:
        lines.append(f"hub_inertia = {blade.hub_inertia!r}")
    if blade.rotor_speed is not None:
        lines.append(f"rotor_speed = {blade.rotor_speed!r}")
    if blade.kind != "blade":
        lines.append(f"kind = {json.dumps(blade.kind)}")
    if blade.root != "clamped":
        lines.append(f"root = {json.dumps(blade.root)}")
    lines += ["", "[tip]", f"mass = {blade.tip_mass!r}"]
    for key, name in SCALARS["tip"].items():
        value = getattr(blade, name)
        if key != "mass" and (value != 0.0 or key in ("flap_inertia", "edge_inertia")):
            lines.append(f"{key} = {value!r}")
    lines += ["", "[stations]"]
    for name in STATION_FIELDS:
        value = getattr(blade, name)
        if value is not None:
            lines.append(f"{name} = [{', '.join(repr(float(x)) for x in value)}]")
    if blade.support is not None:
        raise InputError(
            "support: a tower's wires and platform have no TOML form yet; keep its BModes deck"
        )
    return "\n".join(lines) + "\n"
