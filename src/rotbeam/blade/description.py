"""The blade description: spanwise section properties, hub, precone, pitch and tip mass.

One frozen :class:`Blade` is the single source of truth for every blade analysis.
Section properties are given at stations ``r/L`` in [0, 1] (measured from the blade
root, at the hub radius) and vary **linearly between stations** (the BModes
convention), so a table means the same beam whatever discretisation reads it.

Axes (the rotor-plane frame): ``w`` is the displacement out of the plane of rotation
(flapwise at zero twist and pitch), ``v`` the displacement in the plane of rotation
(edgewise at zero twist and pitch), positive as BModes' "lag". The section's
principal flap and edge axes are turned from these by ``theta = twist + pitch``,
with BModes' sign: the flapwise displacement is ``u_f = w cos(theta) + v sin(theta)``
(checked against pyBmodes' mode shapes, MAC > 0.9999).
"""

from __future__ import annotations

import dataclasses
import json
import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..limits import BLADE_RANGES
from .beam import BeamHub

__all__ = ["Blade", "IgnoredInput", "blade_from_beam"]

_log = logging.getLogger(__name__)

# Per-station arrays: name -> (required, unit). The TOML keys and CSV columns are these names.
STATION_FIELDS: dict[str, tuple[bool, str]] = {
    "span": (True, "-"),
    "mass_per_length": (True, "kg/m"),
    "flap_stiffness": (True, "N m^2"),
    "edge_stiffness": (True, "N m^2"),
    "twist": (True, "deg"),
    "torsion_stiffness": (False, "N m^2"),
    "flap_inertia": (False, "kg m"),
    "edge_inertia": (False, "kg m"),
    "inertia_twist": (False, "deg"),
    "axial_stiffness": (False, "N"),
}


@dataclass(frozen=True)
class IgnoredInput:
    """An input the bending model does not use, kept so every result can list it.

    Parameters
    ----------
    name : str
        The input's name in its source file (e.g. ``"cg_offst"``).
    max_abs : float
        Largest magnitude found (0 means the omission changes nothing).
    reason : str
        What the model assumes instead.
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


def _array(name: str, values: Any, *, minimum: float | None, strict: bool) -> np.ndarray:
    try:
        a = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a list of numbers") from None
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise InputError(f"{name}[{i}]: must be finite, got {a[i]!r}")
    if minimum is not None:
        bad = a <= minimum if strict else a < minimum
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            op = ">" if strict else ">="
            raise InputError(f"{name}[{i}]: must be {op} {minimum:g}, got {a[i]:g}")
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class Blade:
    """A rotating blade: section properties at stations, root at the hub radius.

    Properties vary linearly in ``r/L`` between stations (the BModes convention).

    Parameters
    ----------
    span : array_like
        Stations ``r/L`` (-), strictly increasing from 0 to 1.
    mass_per_length : array_like
        ``m`` (kg/m), > 0.
    flap_stiffness, edge_stiffness : array_like
        Bending stiffness about the principal axes (N m^2), > 0: flapwise (bending out
        of the chord) and edgewise (bending along the chord).
    twist : array_like
        Structural twist of the principal axes (deg), the BModes ``str_tw``.
    length : float
        Blade length ``L`` from root to tip (m), > 0.
    hub_radius : float
        Radius of the blade root ``R_H`` (m), >= 0.
    precone : float
        Precone ``beta`` (deg), in (-90, 90): the blade axis leans out of the plane of
        rotation; the distance to the axis is ``(R_H + s) cos beta``.
    pitch : float
        Pitch setting (deg), added to the twist.
    tip_mass : float
        Point mass at the tip (kg), >= 0.
    tip_flap_inertia, tip_edge_inertia : float
        Rotary inertia of the tip mass (kg m^2), >= 0, about the tip section's principal
        axes: flap (turned by flapwise slope) and edge (turned by edgewise slope).
    torsion_stiffness, flap_inertia, edge_inertia, inertia_twist : array_like or None
        Optional: ``GJ`` (N m^2, kept but unused: the bending model is torsionally
        rigid), section mass moments of inertia (kg m) for the rotary inertia of
        flapwise and edgewise bending, and the twist of their axes (deg; default the
        structural twist).
    axial_stiffness : array_like or None
        Optional ``EA`` (N), > 0: the reduced models are inextensible; the
        geometrically exact reference stretches with it (``None``: it picks a nearly
        inextensible value).
    hub_mass : float
        Mass of the rigid hub ``M_H`` (kg), >= 0: enters only the free-hub (spin-up)
        dynamics, never the modes at a held rotor speed.
    hub_inertia : float or None
        ``I_H`` (kg m^2), >= 0; ``None`` is a uniform disc, ``M_H R_H^2 / 2`` (paper
        eq. 4).
    rotor_speed : float or None
        The rotor speed the source file names (rpm), >= 0, for commands' defaults.
    name : str
        A label for reports.
    source : str
        The file it came from (empty when built in code).
    ignored : tuple of IgnoredInput
        Inputs of the source file the model does not use.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> b = blade_from_beam(TABLE2)
    >>> b.tip_radius, b.mass
    (0.45, 0.54)
    """

    span: np.ndarray
    mass_per_length: np.ndarray
    flap_stiffness: np.ndarray
    edge_stiffness: np.ndarray
    twist: np.ndarray
    length: float
    hub_radius: float = 0.0
    precone: float = 0.0
    pitch: float = 0.0
    tip_mass: float = 0.0
    tip_flap_inertia: float = 0.0
    tip_edge_inertia: float = 0.0
    torsion_stiffness: np.ndarray | None = None
    flap_inertia: np.ndarray | None = None
    edge_inertia: np.ndarray | None = None
    inertia_twist: np.ndarray | None = None
    axial_stiffness: np.ndarray | None = None
    hub_mass: float = 0.0
    hub_inertia: float | None = None
    rotor_speed: float | None = None
    name: str = "blade"
    source: str = ""
    ignored: tuple[IgnoredInput, ...] = field(default=())

    def __post_init__(self) -> None:
        s = _array("span", self.span, minimum=0.0, strict=False)
        if s.size < 2:
            raise InputError(f"span: need at least 2 stations, got {s.size}")
        if s[0] != 0.0 or s[-1] != 1.0:
            raise InputError(f"span: must run from 0 to 1, got {s[0]:g} .. {s[-1]:g}")
        if np.any(np.diff(s) <= 0.0):
            i = int(np.flatnonzero(np.diff(s) <= 0.0)[0]) + 1
            raise InputError(f"span[{i}]: stations must increase strictly, got {s[i]:g}")
        object.__setattr__(self, "span", s)
        for name in STATION_FIELDS:
            if name == "span":
                continue
            value = getattr(self, name)
            if value is None:
                continue
            angle = name in ("twist", "inertia_twist")
            positive = name in (
                "mass_per_length",
                "flap_stiffness",
                "edge_stiffness",
                "axial_stiffness",
            )
            a = _array(name, value, minimum=None if angle else 0.0, strict=positive)
            bounds = BLADE_RANGES.get(name)
            out = ~((a >= bounds.low) & (a <= bounds.high)) if bounds else np.zeros(0, bool)
            if bounds is not None and out.any():  # e.g. EI = 1e308 overflows the matrices
                i = int(np.flatnonzero(out)[0])
                raise InputError(f"{name}[{i}]: must be in {bounds.text()}, got {a[i]:g}")
            if a.size != s.size:
                raise InputError(
                    f"{name}: expected {s.size} values (one per station), got {a.size}"
                )
            object.__setattr__(self, name, a)
        for name in (
            "length",
            "hub_radius",
            "tip_mass",
            "tip_flap_inertia",
            "tip_edge_inertia",
            "hub_mass",
        ):
            object.__setattr__(
                self, name, v.in_range(name, getattr(self, name), BLADE_RANGES[name])
            )
        precone = v.real("precone", self.precone, minimum=-90.0, maximum=90.0)
        if abs(precone) >= 90.0:
            raise InputError(f"precone: must be in (-90, 90) deg, got {precone:g}")
        object.__setattr__(self, "precone", precone)
        object.__setattr__(self, "pitch", v.in_range("pitch", self.pitch, BLADE_RANGES["pitch"]))
        if self.hub_inertia is not None:
            object.__setattr__(
                self,
                "hub_inertia",
                v.in_range("hub_inertia", self.hub_inertia, BLADE_RANGES["hub_inertia"]),
            )
        if self.rotor_speed is not None:
            object.__setattr__(
                self,
                "rotor_speed",
                v.in_range("rotor_speed", self.rotor_speed, BLADE_RANGES["rotor_speed"]),
            )
        object.__setattr__(self, "ignored", tuple(self.ignored))

    @classmethod
    def uniform(
        cls,
        length: float = 0.4,
        flexural_rigidity: float = 75.0,
        mass_per_length: float = 1.35,
        *,
        hub_radius: float = 0.05,
        hub_mass: float = 3.18,
        hub_inertia: float | None = None,
        axial_stiffness: float | None = None,
        name: str = "uniform beam",
    ) -> Blade:
        """A uniform beam clamped radially to a rigid hub (the paper's Fig. 1).

        Flap and edge stiffness both equal ``EI``, so the flapwise and in-plane problems
        decouple; the in-plane one is the paper's (``delta = R_H / l``). The defaults are
        the paper's Table 2.

        Parameters
        ----------
        length : float
            ``l`` (m), in [1e-3, 1e3].
        flexural_rigidity : float
            ``EI`` (N m^2), in [1e-12, 1e15].
        mass_per_length : float
            ``rho`` (kg/m), in [1e-9, 1e5].
        hub_radius : float
            ``R_H`` (m), in [0, 1e3] (0 puts the clamp on the axis).
        hub_mass : float
            ``M_H`` (kg), in [0, 1e7].
        hub_inertia : float or None
            ``I_H`` (kg m^2), in [0, 1e10]; ``None``: a uniform disc, ``M_H R_H^2 / 2``.
        axial_stiffness : float or None
            ``EA`` (N) for the geometrically exact reference; ``None``: nearly
            inextensible.
        name : str
            A label for reports.

        Returns
        -------
        Blade
            Two stations (root and tip) with uniform properties, no twist, pitch,
            precone or tip mass.

        Examples
        --------
        >>> Blade.uniform().mass  # Table 2: rho l
        0.54
        """
        ones = np.ones(2)
        return cls(
            span=np.array([0.0, 1.0]),
            mass_per_length=mass_per_length * ones,
            flap_stiffness=flexural_rigidity * ones,
            edge_stiffness=flexural_rigidity * ones,
            twist=np.zeros(2),
            length=length,
            hub_radius=hub_radius,
            hub_mass=hub_mass,
            hub_inertia=hub_inertia,
            axial_stiffness=None if axial_stiffness is None else axial_stiffness * ones,
            name=name,
        )

    @property
    def is_uniform(self) -> bool:
        """Whether this is a uniform beam on its hub, as :meth:`uniform` builds it.

        Constant mass, equal constant flap and edge stiffness, no twist, pitch, precone,
        tip mass or section rotary inertia: its in-plane modes are then the closed-form
        clamped-free cantilever modes (:mod:`rotbeam.modes.cantilever`), the fast path.
        """

        def constant(a: np.ndarray | None) -> bool:
            return a is None or bool(np.all(a == a[0]))

        return (
            constant(self.mass_per_length)
            and constant(self.flap_stiffness)
            and np.array_equal(self.flap_stiffness, self.edge_stiffness)
            and constant(self.axial_stiffness)
            and not np.any(self.twist)
            and self.pitch == 0.0
            and self.precone == 0.0
            and self.tip_mass == 0.0
            and self.tip_flap_inertia == 0.0
            and self.tip_edge_inertia == 0.0
            and not any(a is not None and np.any(a) for a in (self.flap_inertia, self.edge_inertia))
        )

    @property
    def hub_inertia_value(self) -> float:
        """``I_H`` (kg m^2): the given value, or ``M_H R_H^2 / 2``."""
        if self.hub_inertia is not None:
            return self.hub_inertia
        return 0.5 * self.hub_mass * self.hub_radius**2

    # Derived quantities (never stored, so they cannot disagree with the inputs).
    @property
    def tip_radius(self) -> float:
        """``R_H + L`` (m), along the blade axis."""
        return self.hub_radius + self.length

    @property
    def mass(self) -> float:
        """Blade mass ``int m ds`` (kg), exact for linear variation (trapezoid)."""
        return float(np.trapezoid(self.mass_per_length, self.span) * self.length)

    @property
    def n_stations(self) -> int:
        return int(self.span.size)

    def at(self, zeta: np.ndarray | float, name: str) -> np.ndarray:
        """A station property between stations (linear interpolation).

        Parameters
        ----------
        zeta : float or ndarray
            Span fraction ``r / L`` in [0, 1].
        name : str
            Field name, e.g. ``"mass_per_length"``.

        Returns
        -------
        ndarray
            The property at ``zeta``, in the field's units.
        """
        values = getattr(self, name)
        if values is None:
            raise InputError(f"{name}: not given for blade {self.name!r}")
        return np.interp(zeta, self.span, values)

    def section_inertias(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Flap and edge section inertias and the twist of their axes.

        Returns
        -------
        flap, edge : ndarray
            Section mass moments of inertia per length (kg m); zero if absent.
        twist : ndarray
            Angle of their axes (deg): ``inertia_twist``, else the structural twist.
        """
        zero = np.zeros_like(self.span)
        flap = self.flap_inertia if self.flap_inertia is not None else zero
        edge = self.edge_inertia if self.edge_inertia is not None else zero
        twist = self.inertia_twist if self.inertia_twist is not None else self.twist
        return flap, edge, twist

    def replace(self, **changes: Any) -> Blade:
        """A copy with some fields changed (validated again).

        Parameters
        ----------
        **changes
            Field name -> new value, e.g. ``blade.replace(pitch=10)``.

        Returns
        -------
        Blade
            The new blade.
        """
        return dataclasses.replace(self, **changes)

    def scaled(self, *, stiffness: float = 1.0, mass: float = 1.0) -> Blade:
        """Bending stiffness and mass (distributed and tip) multiplied by factors.

        Parameters
        ----------
        stiffness : float
            Factor on flap and edge stiffness (> 0).
        mass : float
            Factor on mass per length, section and tip inertias and tip mass (> 0).

        Returns
        -------
        Blade
            The scaled blade.
        """
        ks = v.real("stiffness scale", stiffness, minimum=0.0)
        ms = v.real("mass scale", mass, minimum=0.0)
        opt = {
            name: None if getattr(self, name) is None else getattr(self, name) * ms
            for name in ("flap_inertia", "edge_inertia")
        }
        return self.replace(
            mass_per_length=self.mass_per_length * ms,
            flap_stiffness=self.flap_stiffness * ks,
            edge_stiffness=self.edge_stiffness * ks,
            tip_mass=self.tip_mass * ms,
            tip_flap_inertia=self.tip_flap_inertia * ms,
            tip_edge_inertia=self.tip_edge_inertia * ms,
            **opt,
        )

    def warn_ignored(self) -> None:
        """Log a warning for every ignored input that is nonzero."""
        for item in self.ignored:
            if item.warn and item.nonzero:
                _log.warning(
                    "%s: %s ignored (max |value| %.4g): %s",
                    self.source or self.name,
                    item.name,
                    item.max_abs,
                    item.reason,
                )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready inputs.

        Returns
        -------
        dict
            Field name -> value, arrays as lists.
        """
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value = value.tolist()
            elif f.name == "ignored":
                value = [item.to_dict() for item in value]
            out[f.name] = value
        return out

    def to_toml(self) -> str:
        """TOML text that :func:`rotbeam.blade.load_blade` reads back to an equal blade.

        Returns
        -------
        str
            The blade-file text.
        """
        lines = ["[blade]", f"name = {json.dumps(self.name)}"]
        lines += [f"length = {self.length!r}", f"hub_radius = {self.hub_radius!r}"]
        lines += [f"precone = {self.precone!r}", f"pitch = {self.pitch!r}"]
        lines.append(f"hub_mass = {self.hub_mass!r}")
        if self.hub_inertia is not None:
            lines.append(f"hub_inertia = {self.hub_inertia!r}")
        if self.rotor_speed is not None:
            lines.append(f"rotor_speed = {self.rotor_speed!r}")
        lines += [
            "",
            "[tip]",
            f"mass = {self.tip_mass!r}",
            f"flap_inertia = {self.tip_flap_inertia!r}",
            f"edge_inertia = {self.tip_edge_inertia!r}",
            "",
            "[stations]",
        ]
        for name in STATION_FIELDS:
            value = getattr(self, name)
            if value is not None:
                lines.append(f"{name} = [{', '.join(repr(float(x)) for x in value)}]")
        return "\n".join(lines) + "\n"

    def same_as(self, other: Blade) -> bool:
        """Whether two blades have the same inputs.

        Parameters
        ----------
        other : Blade
            The blade to compare with.

        Returns
        -------
        bool
            True if every input equals ``other``'s (arrays elementwise; the source and
            the ignored inputs do not count).
        """
        for f in dataclasses.fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if a is None or b is None or not np.array_equal(a, b):
                    return False
            elif f.name not in ("source", "ignored") and a != b:
                return False
        return True


def blade_from_beam(beam: BeamHub, *, name: str = "uniform beam") -> Blade:
    """The paper's uniform beam on its hub as a :class:`Blade` (no twist, pitch, precone).

    :meth:`Blade.uniform` with the beam's values (hub mass and inertia included; they
    do not enter the blade's modes at a held rotor speed).

    Parameters
    ----------
    beam : BeamHub
        The uniform beam and hub (SI units).
    name : str
        The blade's name.

    Returns
    -------
    Blade
        Two stations (root and tip) with the beam's uniform properties.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> blade_from_beam(TABLE2).hub_radius
    0.05
    """
    return Blade.uniform(
        beam.length,
        beam.flexural_rigidity,
        beam.mass_per_length,
        hub_radius=beam.hub_radius,
        hub_mass=beam.hub_mass,
        hub_inertia=beam.hub_inertia,
        axial_stiffness=beam.axial_stiffness,
        name=name,
    )
