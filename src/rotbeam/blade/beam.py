"""The paper's uniform beam on its hub: one :class:`~rotbeam.blade.Blade`, Table 2, the beam file.

The system (paper Fig. 1): a rigid hub of radius ``R_H``, mass ``M_H`` and inertia
``I_H`` turns by ``theta`` under a torque; a uniform Euler-Bernoulli beam of length
``l``, flexural rigidity ``EI`` and mass per length ``rho`` is clamped radially at the hub
rim and bends in the plane of rotation. It is :meth:`Blade.uniform` (two stations, equal
flap and edge stiffness); its scalars are every blade's reference beam
(:mod:`rotbeam.blade.uniform`).

The beam file is the TOML layout ``[beam] length, flexural_rigidity, mass_per_length,
axial_stiffness`` and ``[hub] radius, mass, inertia``, validated against
:data:`rotbeam.limits.BEAM_RANGES` with its own key names; a blade file (``[blade]``,
``[stations]``) is read as a blade.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .. import _validate as v
from ..errors import InputError
from ..limits import BEAM_RANGES
from .description import Blade

__all__ = ["TABLE2", "beam_from_mapping", "beam_toml", "load_beam"]

_BEAM_KEYS = {
    "length": "length",
    "flexural_rigidity": "flexural_rigidity",
    "mass_per_length": "mass_per_length",
    "axial_stiffness": "axial_stiffness",
}
_OPTIONAL_KEYS = {"beam": {"axial_stiffness"}, "hub": {"inertia"}}
_HUB_KEYS = {"radius": "hub_radius", "mass": "hub_mass", "inertia": "hub_inertia"}


def _named(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{name}: must be finite, got {value!r}")
    return float(value)


def beam_from_mapping(data: dict[str, Any], *, name: str = "uniform beam") -> Blade:
    """The uniform beam of the beam file's layout ``{"beam": {...}, "hub": {...}}``.

    Every key of ``[beam]`` and ``[hub]`` except ``beam.axial_stiffness`` and
    ``hub.inertia`` is required; unknown sections or keys, and values outside
    :data:`rotbeam.limits.BEAM_RANGES`, are an :class:`InputError` naming the TOML key.

    Parameters
    ----------
    data : dict
        The parsed TOML: ``beam.length`` (m), ``beam.flexural_rigidity`` (N m^2),
        ``beam.mass_per_length`` (kg/m), optionally ``beam.axial_stiffness`` (N),
        ``hub.radius`` (m), ``hub.mass`` (kg) and optionally ``hub.inertia`` (kg m^2).
    name : str
        The blade's name.

    Returns
    -------
    Blade
        The validated uniform beam (:meth:`Blade.uniform`).
    """
    v.no_unknown_keys("", data, ("beam", "hub"))
    kwargs: dict[str, Any] = {}
    for section, keys in (("beam", _BEAM_KEYS), ("hub", _HUB_KEYS)):
        table = data.get(section)
        if table is None:
            raise InputError(f"{section}: missing section [{section}]")
        if not isinstance(table, dict):
            raise InputError(f"{section}: expected a table, got {table!r}")
        v.no_unknown_keys(section, table, keys)
        for key, attr in keys.items():
            if key in table:
                value = _named(f"{section}.{key}", table[key])
                kwargs[attr] = v.in_range(f"{section}.{key}", value, BEAM_RANGES[attr])
            elif key not in _OPTIONAL_KEYS[section]:
                raise InputError(f"{section}.{key}: missing (required)")
    return Blade.uniform(**kwargs, name=name)


def load_beam(path: str | Path) -> Blade:
    """Read a beam file (layout in the README) or a blade file, validated.

    Parameters
    ----------
    path : str or Path
        The TOML file: ``[beam]`` and ``[hub]`` (:func:`beam_from_mapping`), or a blade
        file's ``[blade]`` and ``[stations]`` (:func:`rotbeam.blade.read_blade_toml`).

    Returns
    -------
    Blade
        The validated beam.

    Raises
    ------
    InputError
        If the file is missing, is not valid TOML, or any value is missing, unknown,
        non-finite or out of range; the message names the key.
    """
    data = v.read_toml(path, "beam file")
    if "beam" not in data and ("blade" in data or "stations" in data):
        from .readers import read_blade_toml

        return read_blade_toml(path)
    return beam_from_mapping(data, name=Path(path).stem)


def beam_toml(beam: Blade) -> str:
    """The beam file of a uniform beam: TOML that :func:`load_beam` reads back equal.

    Parameters
    ----------
    beam : Blade
        A uniform beam (:attr:`Blade.is_uniform`).

    Returns
    -------
    str
        ``[beam]`` and ``[hub]`` tables.
    """
    if not beam.is_uniform:
        raise InputError(f"beam: {beam.name!r} is not a uniform beam; write it with to_toml()")
    p = beam.beam_parameters()
    lines = ["[beam]"]
    lines += [f"{key} = {p[key]!r}" for key in _BEAM_KEYS if p.get(key) is not None]
    lines.append("[hub]")
    lines += [f"{key} = {p[attr]!r}" for key, attr in _HUB_KEYS.items() if p[attr] is not None]
    return "\n".join(lines) + "\n"


TABLE2 = Blade.uniform(name="Table 2 beam")
"""The paper's Table 2 beam and hub (the default everywhere)."""
