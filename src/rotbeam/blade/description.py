"""The beam description: spanwise section properties, root, hub, precone, pitch, tip mass.

One frozen :class:`Blade` is the single source of truth for every analysis of a blade
or a tower (``kind="tower"``: a beam whose base is the root and whose top carries the
tower-top mass, never rotating). Section properties are given at stations ``r/L`` in
[0, 1] (measured from the root, at the hub radius) and vary **linearly between
stations** (the BModes convention), so a table means the same beam whatever
discretisation reads it. A station may repeat once: a step in the properties.

Axes (the rotor-plane frame): ``w`` is the displacement out of the plane of rotation
(flapwise at zero twist and pitch; a tower's fore-aft), ``v`` the displacement in the
plane of rotation (edgewise at zero twist and pitch, positive as BModes' "lag"; a
tower's side-side), ``phi`` the twist of the section about the span axis (it adds to
``theta``) and ``u`` the stretch along it. The section's principal flap and edge axes
are turned from these by ``theta = twist + pitch``, with BModes' sign: the flapwise
displacement is ``u_f = w cos(theta) + v sin(theta)`` (checked against pyBmodes' mode
shapes, MAC > 0.9999). Offsets follow :mod:`rotbeam.blade.fields`.
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..limits import BLADE_RANGES
from .fields import (
    KINDS,
    ROOTS,
    SOURCE_NAMES,
    STATION_FIELDS,
    Adjustment,
    IgnoredInput,
    span_array,
    station_array,
)
from .support import TowerSupport
from .uniform import ReferenceBeam

__all__ = ["KINDS", "ROOTS", "STATION_FIELDS", "Blade", "IgnoredInput"]

_log = logging.getLogger(__name__)

_TIP_SCALARS = (
    "tip_mass",
    "tip_flap_inertia",
    "tip_edge_inertia",
    "tip_torsion_inertia",
)
_TIP_SIGNED = (
    "tip_offset",
    "tip_axial_offset",
    "tip_flap_edge_product",
    "tip_torsion_edge_product",
    "tip_flap_torsion_product",
)
_OFFSETS = ("mass_centre_offset", "shear_centre_offset", "tension_centre_offset")
_AT_DEFAULT_OMITTED = (
    _OFFSETS + _TIP_SIGNED + ("tip_torsion_inertia", "kind", "root", "support", "adjustments")
)
_DEFAULTS: dict[str, Any] = {"kind": "blade", "root": "clamped", "support": None}


def _is_default(name: str, value: Any) -> bool:
    """Whether a field added after the first blade files holds its neutral value."""
    if name in _DEFAULTS:
        return value == _DEFAULTS[name] if value is None or isinstance(value, str) else False
    if isinstance(value, np.ndarray):
        return not np.any(value)
    if isinstance(value, tuple):
        return not value
    return value is None or value == 0.0


@dataclass(frozen=True, eq=False)
class Blade(ReferenceBeam):
    """A beam (a rotating blade or a tower): section properties at stations, a root.

    Properties vary linearly in ``r/L`` between stations (the BModes convention).

    Parameters
    ----------
    span : array_like
        Stations ``r/L`` (-), non-decreasing from 0 to 1; a station may repeat once
        (a step in the properties).
    mass_per_length : array_like
        ``m`` (kg/m), > 0.
    flap_stiffness, edge_stiffness : array_like
        Bending stiffness about the principal axes (N m^2), > 0: flapwise (bending out
        of the chord; a tower's fore-aft) and edgewise (along the chord; side-side).
    twist : array_like
        Structural twist of the principal axes (deg), the BModes ``str_tw``.
    length : float
        Flexible length ``L`` from root to tip (m), > 0.
    hub_radius : float
        Radius of the blade root ``R_H`` (m), >= 0 (a tower's rigid base height; it
        does not enter a tower's modes).
    precone : float
        Precone ``beta`` (deg), in (-90, 90): the blade axis leans out of the plane of
        rotation; the distance to the axis is ``(R_H + s) cos beta``.
    pitch : float
        Pitch setting (deg), added to the twist.
    tip_mass : float
        Point mass at the tip (kg), >= 0 (a tower's top mass: the rotor and nacelle).
    tip_flap_inertia, tip_edge_inertia : float
        Mass moments of inertia of the tip mass (kg m^2), >= 0, about its mass centre:
        about the flapwise bending axis (BModes ``iyy_tip``; a tower's fore-aft
        ``iyy_tip``) and the edgewise one (``ixx_tip``; side-side ``ixx_tip``).
    torsion_stiffness : array_like or None
        ``GJ`` (N m^2), > 0; ``None``: the sections are torsionally rigid.
    flap_inertia, edge_inertia, inertia_twist : array_like or None
        Section mass moments of inertia per length (kg m), >= 0, about the flapwise
        and edgewise bending axes (their sum is the polar moment of torsion), and the
        twist of their principal axes (deg; default the structural twist).
    axial_stiffness : array_like or None
        ``EA`` (N), > 0; ``None``: inextensible (the geometrically exact reference
        then picks a nearly inextensible value).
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
        Inputs of the source file the model does not use, each with its effect.
    mass_centre_offset, shear_centre_offset, tension_centre_offset : array_like or None
        Chordwise offsets from the reference axis (m), BModes' ``cg_offst``,
        ``sc_offst`` and ``tc_offst`` (sign: :mod:`rotbeam.blade.fields`).
    tip_torsion_inertia : float
        Mass moment of inertia of the tip mass about the span axis (kg m^2), >= 0,
        BModes ``izz_tip``.
    tip_offset : float
        Offset of the tip mass centre across the span (m), BModes' ``cm_loc``: along
        the tip chord, signed as the section offsets, for a blade; fore-aft (downwind
        positive) for a tower.
    tip_axial_offset : float
        Offset of the tip mass centre beyond the tip along the span (m), ``cm_axial``.
    tip_flap_edge_product, tip_torsion_edge_product, tip_flap_torsion_product : float
        Products of inertia of the tip mass (kg m^2), BModes' ``ixy_tip``, ``izx_tip``
        and ``iyz_tip`` (x the edgewise bending axis, y the flapwise one, z the span).
    kind : {"blade", "tower"}
        A tower never rotates; its flap and edge directions are fore-aft and side-side.
    root : {"clamped", "free", "axial_torsion", "pinned"}
        The root condition (:data:`ROOTS`).
    support : TowerSupport or None
        Wires, platform and distributed springs of a tower.
    adjustments : tuple of Adjustment
        Factors of the source file (multipliers, tuners), applied or listed.
    source_format : {"", "toml", "bmodes", "elastodyn"}
        The format of ``source``; messages and lists name inputs as it does.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> b = TABLE2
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
    mass_centre_offset: np.ndarray | None = None
    shear_centre_offset: np.ndarray | None = None
    tension_centre_offset: np.ndarray | None = None
    tip_torsion_inertia: float = 0.0
    tip_offset: float = 0.0
    tip_axial_offset: float = 0.0
    tip_flap_edge_product: float = 0.0
    tip_torsion_edge_product: float = 0.0
    tip_flap_torsion_product: float = 0.0
    kind: str = "blade"
    root: str = "clamped"
    support: TowerSupport | None = None
    adjustments: tuple[Adjustment, ...] = field(default=())
    source_format: str = ""

    def __post_init__(self) -> None:
        s = span_array(self.span)
        object.__setattr__(self, "span", s)
        for name in STATION_FIELDS:
            value = getattr(self, name)
            if name != "span" and value is not None:
                object.__setattr__(self, name, station_array(name, value, s.size))
        for name in ("length", "hub_radius", "hub_mass") + _TIP_SCALARS:
            object.__setattr__(
                self, name, v.in_range(name, getattr(self, name), BLADE_RANGES[name])
            )
        for name in _TIP_SIGNED:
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
        if self.kind not in KINDS:
            raise InputError(f"kind: must be one of {', '.join(KINDS)}, got {self.kind!r}")
        if self.root not in ROOTS:
            raise InputError(f"root: must be one of {', '.join(ROOTS)}, got {self.root!r}")
        if self.kind == "tower":
            moving = [
                f"{n} = {getattr(self, n):g}"
                for n in ("precone", "pitch")
                if getattr(self, n) != 0.0
            ]
            if self.rotor_speed:
                moving.append(f"rotor_speed = {self.rotor_speed:g} rpm")
            if moving:
                raise InputError(f"kind: a tower does not rotate or pitch, got {moving[0]}")
        elif self.support is not None:
            raise InputError("support: only a tower (kind = 'tower') has a support")
        if self.support is not None and self.support.wires:
            high = max(w.height for w in self.support.wires)
            if high > self.length:
                raise InputError(
                    f"wire height: must be within the tower (<= {self.length:g} m), got {high:g}"
                )
        object.__setattr__(self, "ignored", tuple(self.ignored))
        object.__setattr__(self, "adjustments", tuple(self.adjustments))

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
            and self.kind == "blade"
            and self.root == "clamped"
            and all(getattr(self, n) == 0.0 for n in _TIP_SCALARS + _TIP_SIGNED)
            and not any(
                a is not None and np.any(a)
                for a in (self.flap_inertia, self.edge_inertia, *self.offsets())
            )
        )

    # Derived quantities (never stored, so they cannot disagree with the inputs).
    @property
    def tip_radius(self) -> float:
        """``R_H + L`` (m), along the blade axis."""
        return self.hub_radius + self.length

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

    def source_name(self, name: str) -> str:
        """How the source file names the field ``name`` (``"cg_offst"`` in a BModes deck).

        Parameters
        ----------
        name : str
            A field name of :class:`Blade`.

        Returns
        -------
        str
            The source format's name for it, or ``name`` itself.
        """
        return SOURCE_NAMES.get(self.source_format, {}).get(name, name)

    def offsets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass-, shear- and tension-centre offsets at the stations.

        Returns
        -------
        mass, shear, tension : ndarray
            The offsets (m); zero where not given.
        """
        zero = np.zeros_like(self.span)
        return tuple(  # type: ignore[return-value]
            zero if getattr(self, n) is None else getattr(self, n) for n in _OFFSETS
        )

    @property
    def has_offsets(self) -> bool:
        """Whether any section or tip-mass offset, or tip product of inertia, is nonzero."""
        return any(np.any(a) for a in self.offsets()) or any(
            getattr(self, n) != 0.0 for n in _TIP_SIGNED
        )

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
        tip = {
            name: getattr(self, name) * ms
            for name in _TIP_SCALARS + _TIP_SIGNED
            if name not in ("tip_offset", "tip_axial_offset")
        }
        return self.replace(
            mass_per_length=self.mass_per_length * ms,
            flap_stiffness=self.flap_stiffness * ks,
            edge_stiffness=self.edge_stiffness * ks,
            **tip,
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
            if f.name in _AT_DEFAULT_OMITTED and _is_default(f.name, value):
                continue  # descriptions without them keep their content digests
            if isinstance(value, np.ndarray):
                value = value.tolist()
            elif f.name == "ignored":
                value = [item.to_dict() for item in value]
            elif f.name == "support":
                value = value.to_dict()
            elif f.name in ("adjustments", "source_format"):
                continue  # provenance (adjustments are already applied): provenance()
            out[f.name] = value
        return out

    def provenance(self) -> dict[str, Any]:
        """Where the description came from and what reading it did.

        Returns
        -------
        dict
            ``source``, ``ignored`` inputs and ``adjustments`` (factors applied or listed).
        """
        return {
            "source": self.source,
            "ignored": [item.to_dict() for item in self.ignored],
            "adjustments": [item.to_dict() for item in self.adjustments],
        }

    def to_toml(self) -> str:
        """TOML text that :func:`rotbeam.blade.load_blade` reads back to an equal blade.

        Returns
        -------
        str
            The blade-file text (the layout of :func:`rotbeam.blade.read_blade_toml`).
        """
        from .toml_layout import blade_toml

        return blade_toml(self)

    def __eq__(self, other: object) -> bool:
        """Two blades are equal when they describe the same structure: every input of
        :meth:`same_as` but the name."""
        return isinstance(other, Blade) and (
            other is self or _same(self, other, _NOT_COMPARED + ("name",))
        )

    def __hash__(self) -> int:
        """A hash of what :meth:`__eq__` compares (computed once), so equal blades share
        cached coefficients."""
        key = self.__dict__.get("_hash")
        if key is None:
            parts = []
            for f in dataclasses.fields(self):
                if f.name in _NOT_COMPARED + ("name",):
                    continue
                value = getattr(self, f.name)
                if f.name in _OFFSETS and value is None:  # same_as: absent = zero
                    value = np.zeros_like(self.span)
                if isinstance(value, np.ndarray):
                    value = value.tobytes()
                elif f.name == "support" and value is not None:
                    value = repr(sorted(value.to_dict().items()))
                parts.append((f.name, value if _hashable(value) else repr(value)))
            key = hash(tuple(parts))
            self.__dict__["_hash"] = key
        return key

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
        return _same(self, other, _NOT_COMPARED)


def _hashable(value: Any) -> bool:
    try:
        hash(value)
    except TypeError:
        return False
    return True


_NOT_COMPARED = ("source", "ignored", "adjustments", "source_format")
"""Fields that say where a blade came from, not what it is."""


def _same(a: Blade, b: Blade, skip: tuple[str, ...]) -> bool:
    """Whether ``a`` and ``b`` have the same inputs but ``skip`` (arrays elementwise, an
    absent offset as zero)."""
    for f in dataclasses.fields(a):
        if f.name in skip:
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name in _OFFSETS:
            x, y = (np.zeros_like(a.span) if z is None else z for z in (x, y))
        if f.name == "support":
            if (x is None) != (y is None) or (x is not None and x.to_dict() != y.to_dict()):
                return False
        elif isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if x is None or y is None or not np.array_equal(x, y):
                return False
        elif x != y:
            return False
    return True
