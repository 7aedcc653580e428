"""Beam-hub properties: the physical description every analysis starts from.

The system (paper Fig. 1): a rigid hub of radius ``R_H``, mass ``M_H`` and inertia
``I_H`` turns by ``theta`` under a torque; a uniform Euler-Bernoulli beam of length
``l``, flexural rigidity ``EI`` and mass per length ``rho`` is clamped radially at
the hub rim and bends in the plane of rotation.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .. import _validate as v
from ..errors import InputError
from ..limits import BEAM_RANGES

__all__ = ["BeamHub", "TABLE2", "load_beam"]

_BEAM_KEYS = {
    "length": "length",
    "flexural_rigidity": "flexural_rigidity",
    "mass_per_length": "mass_per_length",
    "axial_stiffness": "axial_stiffness",
}
_OPTIONAL_KEYS = {"beam": {"axial_stiffness"}, "hub": {"inertia"}}
_HUB_KEYS = {"radius": "hub_radius", "mass": "hub_mass", "inertia": "hub_inertia"}


@dataclass(frozen=True)
class BeamHub:
    """A uniform beam clamped radially to a rigid hub.

    Parameters
    ----------
    length : float
        Beam length ``l`` (m), in [1e-3, 1e3].
    flexural_rigidity : float
        ``EI`` (N m^2), in [1e-12, 1e15].
    mass_per_length : float
        ``rho`` (kg/m), in [1e-9, 1e5].
    hub_radius : float
        ``R_H`` (m), in [0, 1e3] (0 puts the clamp on the axis).
    hub_mass : float
        ``M_H`` (kg), in [0, 1e7].
    hub_inertia : float or None
        ``I_H`` (kg m^2), in [0, 1e10]; ``None`` means a uniform disc, ``M_H R_H^2 / 2``
        (paper eq. 4).
    axial_stiffness : float or None
        ``EA`` (N), > 0, used by the geometrically exact reference (the reduced
        models are inextensible); ``None``: the reference picks a nearly
        inextensible value.

    Notes
    -----
    The ranges (:data:`rotbeam.limits.BEAM_RANGES`, with the reason for each) span
    a millimetre cantilever to a kilometre tether; a value outside is an
    :class:`InputError` naming the field and its range.

    Examples
    --------
    >>> TABLE2.beta_squared  # EI / (rho l^4), s^-2
    2170.138...
    """

    length: float = 0.4
    flexural_rigidity: float = 75.0
    mass_per_length: float = 1.35
    hub_radius: float = 0.05
    hub_mass: float = 3.18
    hub_inertia: float | None = field(default=None)
    axial_stiffness: float | None = field(default=None)

    def __post_init__(self) -> None:
        # Each field within its documented physical range (rotbeam.limits.BEAM_RANGES),
        # so no derived scale (beta^2, m_b l^2, omega_n) can overflow or underflow.
        for name, bounds in BEAM_RANGES.items():
            value = getattr(self, name)
            if value is not None:  # hub_inertia, axial_stiffness None: their defaults
                object.__setattr__(self, name, v.in_range(name, value, bounds))

    # Derived quantities (never stored, so they cannot disagree with the inputs).
    @property
    def beam_mass(self) -> float:
        """``m_b = rho l`` (kg)."""
        return self.mass_per_length * self.length

    @property
    def hub_inertia_value(self) -> float:
        """``I_H`` (kg m^2): the given value, or ``M_H R_H^2 / 2``."""
        if self.hub_inertia is not None:
            return self.hub_inertia
        return 0.5 * self.hub_mass * self.hub_radius**2

    @property
    def delta(self) -> float:
        """Hub radius ratio ``R_H / l`` (-)."""
        return self.hub_radius / self.length

    @property
    def beta_squared(self) -> float:
        """``beta^2 = EI / (rho l^4)`` (s^-2), paper eq. (11)."""
        return self.flexural_rigidity / (self.mass_per_length * self.length**4)

    @property
    def inertia_scale(self) -> float:
        """``m_b l^2`` (kg m^2): the Lagrangians are written in units of half this."""
        return self.beam_mass * self.length**2

    def to_dict(self) -> dict[str, Any]:
        """Plain dict of the inputs (for JSON stamps and TOML round trips).

        ``axial_stiffness`` appears only when set, so stamps and hashes of beams
        without it are those of the beam description before the key existed.

        Returns
        -------
        dict
            The fields by name (SI units).
        """
        out = asdict(self)
        if out["axial_stiffness"] is None:
            del out["axial_stiffness"]
        return out

    def to_toml(self) -> str:
        """TOML text that :func:`load_beam` reads back to an equal object.

        Returns
        -------
        str
            ``[beam]`` and ``[hub]`` tables, the keys of the beam-file format.
        """
        lines = ["[beam]"]
        lines += [
            f"{key} = {getattr(self, attr)!r}"
            for key, attr in _BEAM_KEYS.items()
            if getattr(self, attr) is not None
        ]
        lines.append("[hub]")
        for key, attr in _HUB_KEYS.items():
            value = getattr(self, attr)
            if value is not None:
                lines.append(f"{key} = {value!r}")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_mapping(cls, data: dict[str, Any]) -> BeamHub:
        """Build from the TOML layout ``{"beam": {...}, "hub": {...}}``.

        Every key of ``[beam]`` and ``[hub]`` except ``beam.axial_stiffness`` and
        ``hub.inertia`` is required;
        unknown sections or keys are an :class:`InputError` naming them.

        Parameters
        ----------
        data : dict
            The parsed TOML: ``beam.length`` (m), ``beam.flexural_rigidity`` (N m^2),
            ``beam.mass_per_length`` (kg/m), ``hub.radius`` (m), ``hub.mass`` (kg) and
            optionally ``hub.inertia`` (kg m^2).

        Returns
        -------
        BeamHub
            The validated beam and hub.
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
                    kwargs[attr] = _named(f"{section}.{key}", table[key])
                elif key not in _OPTIONAL_KEYS[section]:
                    raise InputError(f"{section}.{key}: missing (required)")
        try:
            return cls(**kwargs)
        except InputError as exc:  # rename dataclass field to the TOML key
            raise InputError(_toml_name(str(exc))) from None


def _named(name: str, value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{name}: must be finite, got {value!r}")
    return value


def _toml_name(message: str) -> str:
    field_name, _, rest = message.partition(":")
    for section, keys in (("beam", _BEAM_KEYS), ("hub", _HUB_KEYS)):
        for key, attr in keys.items():
            if attr == field_name:
                return f"{section}.{key}:{rest}"
    return message


def load_beam(path: str | Path) -> BeamHub:
    """Read a beam-hub TOML file (layout in the README) and validate it.

    Parameters
    ----------
    path : str or Path
        The TOML file (keys as in :meth:`BeamHub.from_mapping`).

    Returns
    -------
    BeamHub
        The validated beam and hub.

    Raises
    ------
    InputError
        If the file is missing, is not valid TOML, or any value is missing, unknown,
        non-finite or out of range; the message names the key.
    """
    data = v.read_toml(path, "beam file")
    return BeamHub.from_mapping(data)


TABLE2 = BeamHub()
"""The paper's Table 2 beam and hub (the default everywhere)."""
