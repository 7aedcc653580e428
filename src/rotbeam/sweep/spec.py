"""Sweep specifications: the base beam, the axes and the quantities, read from TOML.

A specification is data (:class:`SweepSpec`, frozen); :func:`load_spec` and
:meth:`SweepSpec.from_mapping` validate a TOML document into it, every error an
:class:`~rotbeam.InputError` naming the key (``axes.speed_ratio.num: ...``). The layout
(see ``docs/sweeps.md`` and ``examples/sweep_design.toml``)::

    [beam]                      # optional, with [hub]: the beam-file layout;
    length = 0.4                # default the paper's Table 2
    ...
    [axes]
    model = ["PM", "KM", "KPM"]
    mode = [1, 2]
    speed_ratio = { start = 0.0, stop = 2.0, num = 201 }
    amplitude = [0.0, 0.1, 0.2]

    [quantities.nonlinear_frequency]
    [quantities.spin_up]
    duration = 2.0

:meth:`SweepSpec.canonical` is the resolved specification (axis values expanded,
every option default filled in) as canonical JSON; its hash keys the resumable
store, so a rerun only continues a sweep that would produce the same numbers.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate as v
from ..blade.beam import TABLE2, beam_from_mapping
from ..blade.description import Blade
from ..errors import InputError
from ..limits import BEAM_RANGES, MAX_MODE, MAX_SPEED_RATIO
from ..models.single import hub_beam_model
from ..models.variants import VARIANTS

__all__ = [
    "AXES",
    "MAX_POINTS",
    "SPEC_FORMAT",
    "Axis",
    "AxisInfo",
    "QuantityRequest",
    "SweepSpec",
    "load_spec",
]

SPEC_FORMAT = 1
"""Version of the canonical specification layout (part of the hash)."""
MAX_POINTS = 10**10
"""Cap on the points of one quantity's grid (a typo guard: 1e10 points is days of work)."""
MAX_AXIS_VALUES = 10**7

_HBM = inspect.signature(hub_beam_model).parameters


@dataclass(frozen=True)
class AxisInfo:
    """What an axis means: units, value type, bounds and default.

    ``default`` is used as a one-value axis when a requested quantity needs the axis
    and the specification does not give it; ``None`` means "required". The hub
    axes take their default from the specification's beam.
    """

    name: str
    units: str
    long_name: str
    kind: type
    default: Any = None
    minimum: float | None = None
    strict: bool = False
    maximum: float | None = None


AXES: dict[str, AxisInfo] = {
    a.name: a
    for a in (
        AxisInfo(
            "model", "1", "axial-shortening model (paper Table 1)", str, _HBM["model"].default
        ),
        AxisInfo(
            "mode", "1", "cantilever mode index", int, _HBM["mode"].default, 1, False, MAX_MODE
        ),
        AxisInfo(
            "hub_radius",
            "m",
            "hub radius R_H",
            float,
            "beam",
            0.0,
            False,
            BEAM_RANGES["hub_radius"].high,
        ),
        # the ratio's upper bound depends on the beam length: checked in from_mapping
        AxisInfo("hub_radius_ratio", "1", "hub radius ratio delta = R_H / l", float, "beam", 0.0),
        AxisInfo(
            "hub_mass",
            "kg",
            "hub mass M_H",
            float,
            "beam",
            0.0,
            False,
            BEAM_RANGES["hub_mass"].high,
        ),
        AxisInfo(
            "speed_ratio",
            "1",
            "hub speed ratio Omega = theta_dot / omega_n",
            float,
            0.0,
            0.0,
            False,
            MAX_SPEED_RATIO,
        ),
        AxisInfo(
            "amplitude",
            "1",
            "tip amplitude A = max|q| (tip deflection / l)",
            float,
            None,
            0.0,
            False,
            1.0,
        ),
        AxisInfo(
            "damping", "1", "viscous damping ratio zeta (eq. 40 with 2 zeta q')", float, 0.0, 0.0
        ),
        AxisInfo(
            "force", "1", "forcing amplitude F of eq. (40) (time omega_n t)", float, None, 0.0, True
        ),
        # blade axes (with a [blade] file): defaults "blade" come from the blade file
        AxisInfo("pitch", "deg", "blade pitch setting", float, "blade"),
        AxisInfo(
            "stiffness_scale",
            "1",
            "factor on flap and edge bending stiffness",
            float,
            1.0,
            0.0,
            True,
        ),
        AxisInfo(
            "mass_scale", "1", "factor on mass per length and tip mass", float, 1.0, 0.0, True
        ),
        AxisInfo("blade_mode", "1", "blade mode index (ascending frequency)", int, 1, 1),
        AxisInfo("rpm", "rpm", "rotor speed", float, "blade", 0.0),
    )
}
"""Every axis a sweep may have, in the canonical dimension order (beam axes first)."""

BEAM_AXES = (
    "model",
    "mode",
    "hub_radius",
    "hub_radius_ratio",
    "hub_mass",
    "pitch",
    "stiffness_scale",
    "mass_scale",
)
"""Axes that change the model (its coefficients); chunks are grouped by them."""


@dataclass(frozen=True)
class Axis:
    """One axis of the grid: a name (a key of :data:`AXES`) and its values.

    Parameters
    ----------
    name : str
        Axis name, a key of :data:`AXES` (its units are there).
    values : tuple
        The values, validated against the axis's kind and bounds.
    """

    name: str
    values: tuple

    @property
    def info(self) -> AxisInfo:
        return AXES[self.name]

    def __len__(self) -> int:
        return len(self.values)

    def array(self) -> np.ndarray:
        """The values as a numpy array.

        Returns
        -------
        ndarray
            Of dtype ``str``, ``int64`` or ``float64`` after the axis's kind.
        """
        dtype = {str: str, int: np.int64, float: np.float64}[self.info.kind]
        return np.asarray(self.values, dtype=dtype)


@dataclass(frozen=True)
class QuantityRequest:
    """A requested quantity: its registry name, resolved options and chunk size.

    Parameters
    ----------
    name : str
        Name in the quantity registry (:data:`rotbeam.sweep.QUANTITIES`).
    options : tuple of tuple
        ``(option, value)`` pairs, every option resolved (defaults filled in).
    chunk_size : int
        Grid points per chunk (a unit of commit and resume).
    """

    name: str
    options: tuple[tuple[str, Any], ...]
    chunk_size: int

    def option_dict(self) -> dict[str, Any]:
        """The options as a fresh dict.

        Returns
        -------
        dict
            Option -> value, a deep copy.
        """
        return json.loads(json.dumps(dict(self.options)))  # a fresh, deep copy


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: base beam, axes (canonical order) and quantities.

    Build with :func:`load_spec` or :meth:`from_mapping`; :meth:`canonical` and
    :attr:`hash` identify it.

    Parameters
    ----------
    beam : Blade
        The base beam and hub (SI units); axes may vary its hub.
    axes : tuple of Axis
        The grid's axes, in canonical order.
    quantities : tuple of QuantityRequest
        What to compute over the grid.
    blade : Blade or None
        The blade of the blade quantities (``blade = "file"`` in the TOML), else None.
    """

    beam: Blade
    axes: tuple[Axis, ...]
    quantities: tuple[QuantityRequest, ...]
    blade: Blade | None = None

    # --- lookup ------------------------------------------------------------------------
    def axis(self, name: str) -> Axis:
        """The axis called ``name``.

        Parameters
        ----------
        name : str
            Axis name.

        Returns
        -------
        Axis
            The axis; :class:`~rotbeam.errors.InputError` if the sweep has none of that name.
        """
        for a in self.axes:
            if a.name == name:
                return a
        raise InputError(
            f"axis: {name!r} is not an axis of this sweep ({', '.join(a.name for a in self.axes)})"
        )

    @property
    def radius_axis(self) -> str:
        """``"hub_radius_ratio"`` if the sweep gives the hub radius as a ratio, else
        ``"hub_radius"``."""
        return (
            "hub_radius_ratio"
            if any(a.name == "hub_radius_ratio" for a in self.axes)
            else "hub_radius"
        )

    def quantity(self, name: str) -> QuantityRequest:
        """The requested quantity called ``name``.

        Parameters
        ----------
        name : str
            Quantity name.

        Returns
        -------
        QuantityRequest
            Its resolved request.
        """
        for q in self.quantities:
            if q.name == name:
                return q
        raise InputError(
            f"quantity: {name!r} is not computed by this sweep "
            f"({', '.join(q.name for q in self.quantities)})"
        )

    def dims(self, quantity: str) -> tuple[str, ...]:
        """Dimensions of one quantity's grid.

        Parameters
        ----------
        quantity : str
            Quantity name.

        Returns
        -------
        tuple of str
            Axis names, canonical order.
        """
        from .quantities import QUANTITIES

        req = self.quantity(quantity)
        dims = QUANTITIES[quantity].dims_for(req.option_dict())
        return tuple(self.radius_axis if d == "hub_radius" else d for d in dims)

    def shape(self, quantity: str) -> tuple[int, ...]:
        """Shape of one quantity's grid.

        Parameters
        ----------
        quantity : str
            Quantity name.

        Returns
        -------
        tuple of int
            Length of each of :meth:`dims`.
        """
        return tuple(len(self.axis(d)) for d in self.dims(quantity))

    def n_points(self, quantity: str | None = None) -> int:
        """Points of one quantity's grid, or of all quantities.

        Parameters
        ----------
        quantity : str, optional
            Quantity name; default all.

        Returns
        -------
        int
            Number of grid points.
        """
        names = [quantity] if quantity else [q.name for q in self.quantities]
        return sum(math.prod(self.shape(n)) for n in names)

    def beam_for(self, radius: float | None = None, mass: float | None = None) -> Blade:
        """The base beam with the hub radius and hub mass replaced.

        Parameters
        ----------
        radius : float, optional
            Hub radius in the units of :attr:`radius_axis`: m, or ``R_H / l`` (-).
        mass : float, optional
            Hub mass (kg).

        Returns
        -------
        Blade
            The beam for one grid point.
        """
        changes: dict[str, float] = {}
        if radius is not None:
            changes["hub_radius"] = (
                float(radius) * self.beam.length
                if self.radius_axis == "hub_radius_ratio"
                else float(radius)
            )
        if mass is not None:
            changes["hub_mass"] = float(mass)
        return Blade.uniform(**{**self.beam.beam_parameters(), **changes}) if changes else self.beam

    def blade_for(
        self,
        pitch: float | None = None,
        stiffness_scale: float | None = None,
        mass_scale: float | None = None,
    ) -> Blade:
        """The spec's blade with the pitch replaced and stiffness and mass scaled.

        Parameters
        ----------
        pitch : float, optional
            Blade pitch (deg); default the blade's.
        stiffness_scale : float, optional
            Factor on the bending stiffness; default 1.
        mass_scale : float, optional
            Factor on the mass; default 1.

        Returns
        -------
        Blade
            The blade for one grid point.
        """
        if self.blade is None:
            raise InputError("blade: this sweep has no blade file")
        blade = self.blade if pitch is None else self.blade.replace(pitch=float(pitch))
        ks = 1.0 if stiffness_scale is None else float(stiffness_scale)
        ms = 1.0 if mass_scale is None else float(mass_scale)
        return blade.scaled(stiffness=ks, mass=ms) if (ks, ms) != (1.0, 1.0) else blade

    # --- identity ----------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The resolved specification as plain JSON-ready data.

        Returns
        -------
        dict
            Format version, beam (and blade, if any), axes and quantities with every
            default filled in.
        """
        out = {
            "format": SPEC_FORMAT,
            "beam": _beam_dict(self.beam),
            "axes": {a.name: list(a.values) for a in self.axes},
            "quantities": {
                q.name: {**dict(q.options), "chunk_size": q.chunk_size} for q in self.quantities
            },
        }
        if self.blade is not None:  # only then, so beam-only specs keep their hashes
            blade = self.blade.to_dict()
            blade.pop("source")  # the numbers identify the sweep, not where they came from
            out["blade"] = blade
        return out

    def canonical(self) -> str:
        """Canonical JSON of :meth:`to_dict`.

        Returns
        -------
        str
            Sorted keys, no spaces, exact float ``repr``: equal sweeps, equal text.
        """
        return self._canonical

    @cached_property
    def _canonical(self) -> str:  # a frozen spec: serialise its (large) axes once
        return json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)

    @cached_property
    def hash(self) -> str:
        """First 16 hex digits of the SHA-256 of :meth:`canonical`."""
        return hashlib.sha256(self.canonical().encode()).hexdigest()[:16]

    # --- construction ------------------------------------------------------------------
    @classmethod
    def from_mapping(cls, data: dict[str, Any], *, base: str | Path | None = None) -> SweepSpec:
        """Validate a parsed TOML document (layout in the module docstring).

        Parameters
        ----------
        data : dict
            The parsed TOML.
        base : str or Path, optional
            The folder a relative ``blade = "file"`` is read from (default: the working
            directory).

        Returns
        -------
        SweepSpec
            The validated sweep.
        """
        from .quantities import QUANTITIES

        if not isinstance(data, dict):
            raise InputError(f"spec: expected a table, got {data!r}")
        v.no_unknown_keys("", data, ("beam", "hub", "axes", "quantities", "format", "blade"))
        if "format" in data and data["format"] != SPEC_FORMAT:
            raise InputError(f"format: only {SPEC_FORMAT} is supported, got {data['format']!r}")
        beam = TABLE2
        if "beam" in data or "hub" in data:
            beam = beam_from_mapping({k: data[k] for k in ("beam", "hub") if k in data})
        requests = _quantities(data.get("quantities"))
        blade = _blade(data, requests, base)
        raw_axes = data.get("axes", {})
        if not isinstance(raw_axes, dict):
            raise InputError(f"axes: expected a table, got {raw_axes!r}")
        v.no_unknown_keys("axes", raw_axes, AXES)
        if "hub_radius" in raw_axes and "hub_radius_ratio" in raw_axes:
            raise InputError(
                "axes.hub_radius_ratio: give either hub_radius (m) or "
                "hub_radius_ratio (R_H / l), not both"
            )
        radius_name = "hub_radius_ratio" if "hub_radius_ratio" in raw_axes else "hub_radius"
        used: dict[str, list[str]] = {}
        for req in requests:
            q = QUANTITIES[req.name]
            for d in q.dims_for(req.option_dict()):
                used.setdefault(radius_name if d == "hub_radius" else d, []).append(req.name)
        axes = []
        for name, info in AXES.items():
            if name in raw_axes:
                if name not in used:
                    raise InputError(
                        f"axes.{name}: not used by any requested quantity "
                        f"({', '.join(r.name for r in requests)})"
                    )
                values = _axis_values(f"axes.{name}", info, raw_axes[name])
            elif name in used:
                values = _default_values(name, info, beam, used[name], blade=blade)
            else:
                continue
            for qname in used[name]:
                QUANTITIES[qname].check_axis(f"axes.{name}", name, values)
            axes.append(Axis(name, values))
        spec = cls(beam, tuple(axes), requests, blade)
        if radius_name in raw_axes:  # each hub within Blade's ranges (names the axis)
            for i, r in enumerate(spec.axis(radius_name).values):
                try:
                    spec.beam_for(radius=r)
                except InputError as exc:
                    raise InputError(f"axes.{radius_name}[{i}]: {exc}") from None
        for req in requests:
            n = spec.n_points(req.name)
            if n > MAX_POINTS:
                raise InputError(f"axes: {req.name} has {n:.3g} points, more than {MAX_POINTS:.0e}")
        return spec


def _quantities(raw: Any) -> tuple[QuantityRequest, ...]:
    from .quantities import QUANTITIES

    if raw is None:
        raise InputError(f"quantities: missing (name at least one of {', '.join(QUANTITIES)})")
    if isinstance(raw, list):
        if not all(isinstance(x, str) for x in raw):
            raise InputError(f"quantities: expected names or tables, got {raw!r}")
        if len(set(raw)) != len(raw):
            raise InputError("quantities: a quantity is listed twice")
        raw = {name: {} for name in raw}
    if not isinstance(raw, dict) or not raw:
        raise InputError(f"quantities: expected a non-empty table, got {raw!r}")
    v.no_unknown_keys("quantities", raw, QUANTITIES)
    out = []
    for name in QUANTITIES:  # registry order: deterministic whatever the file's order
        if name not in raw:
            continue
        table = raw[name]
        where = f"quantities.{name}"
        if not isinstance(table, dict):
            raise InputError(f"{where}: expected a table, got {table!r}")
        q = QUANTITIES[name]
        q.check_available(where)
        table = dict(table)
        chunk = v.integer(
            f"{where}.chunk_size", table.pop("chunk_size", q.chunk_size), minimum=1, maximum=10**8
        )
        options = q.parse_options(where, table)
        out.append(QuantityRequest(name, tuple(sorted(options.items())), chunk))
    return tuple(out)


def _axis_values(where: str, info: AxisInfo, raw: Any) -> tuple:
    if isinstance(raw, dict):
        if info.kind is str:
            raise InputError(f"{where}: expected a list of names, got a range table")
        v.no_unknown_keys(where, raw, ("start", "stop", "num"))
        for key in ("start", "stop", "num"):
            if key not in raw:
                raise InputError(
                    f"{where}.{key}: missing (a range is "
                    "{ start = ..., stop = ..., num = ... }, stop included)"
                )
        start = v.real(f"{where}.start", raw["start"])
        stop = v.real(f"{where}.stop", raw["stop"])
        num = v.integer(f"{where}.num", raw["num"], minimum=1, maximum=MAX_AXIS_VALUES)
        grid = np.linspace(start, stop, num)
        values = [int(x) for x in grid] if info.kind is int else [float(x) for x in grid]
        if info.kind is int and not np.all(grid == np.round(grid)):
            raise InputError(f"{where}: an integer range needs integer steps")
    else:
        values = list(raw) if isinstance(raw, list) else [raw]
        if not values:
            raise InputError(f"{where}: empty list")
    out = tuple(_value(f"{where}[{i}]", info, x) for i, x in enumerate(values))
    if len(set(out)) != len(out):
        dup = next(x for x in out if out.count(x) > 1)
        raise InputError(f"{where}: value {dup!r} is repeated (each point once)")
    return out


def _value(where: str, info: AxisInfo, x: Any) -> Any:
    if info.kind is str:
        if not isinstance(x, str) or x.upper() not in VARIANTS:
            raise InputError(f"{where}: must be one of {', '.join(VARIANTS)}, got {x!r}")
        return x.upper()
    if info.kind is int:
        top = None if info.maximum is None else int(info.maximum)
        return v.integer(where, x, minimum=int(info.minimum or 0), maximum=top)
    return v.real(where, x, minimum=info.minimum, strict=info.strict, maximum=info.maximum)


def _blade(data: dict[str, Any], requests: tuple[QuantityRequest, ...], base) -> Blade | None:
    """The ``blade = "file"`` of the spec, required exactly when a blade quantity is asked."""
    from ..blade import load_blade
    from .quantities import QUANTITIES

    users = [r.name for r in requests if QUANTITIES[r.name].subject == "blade"]
    if "blade" not in data:
        if users:
            raise InputError(f"blade: missing (a blade file, required by {', '.join(users)})")
        return None
    if not users:
        raise InputError("blade: not used by any requested quantity")
    name = data["blade"]
    if not isinstance(name, str):
        raise InputError(f"blade: expected a file name, got {name!r}")
    path = Path(name) if base is None else Path(base) / name
    return load_blade(path)


def _default_values(
    name: str, info: AxisInfo, beam: Blade, users: list[str], *, blade: Blade | None = None
) -> tuple:
    if info.default is None:
        raise InputError(f"axes.{name}: missing (required by {', '.join(users)})")
    if info.default == "blade":
        if blade is None:  # pragma: no cover - blade quantities require the blade
            raise InputError(f"axes.{name}: missing (required by {', '.join(users)})")
        if name == "rpm":
            if blade.rotor_speed is None:
                raise InputError(
                    f"axes.rpm: missing (the blade file names no rotor speed; "
                    f"required by {', '.join(users)})"
                )
            return (blade.rotor_speed,)
        return (blade.pitch,)
    if info.default == "beam":
        return (
            {
                "hub_radius": beam.hub_radius,
                "hub_radius_ratio": beam.delta,
                "hub_mass": beam.hub_mass,
            }[name],
        )
    return (info.default,)


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep specification TOML file.

    Parameters
    ----------
    path : str or Path
        The TOML file (layout in the module docstring).

    Returns
    -------
    SweepSpec
        The validated sweep.

    Raises
    ------
    InputError
        Missing file, invalid TOML, or any unknown, missing or out-of-range key; the
        message names it.
    """
    data = v.read_toml(path, "sweep spec")
    return SweepSpec.from_mapping(data, base=Path(path).parent)


def _beam_dict(beam: Blade) -> dict[str, Any]:
    """The base beam's scalars as the specification's hash has always read them (the
    optional ``axial_stiffness`` only when given, ``hub_inertia`` always)."""
    return beam.beam_parameters()
