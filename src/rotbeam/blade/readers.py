"""Blade readers: TOML (stations inline or a CSV table), BModes and ElastoDyn files.

:func:`load_blade` picks the reader from the file: ``.toml`` is rotbeam's own layout,
``.bmi`` a BModes main file, anything else an ElastoDyn main file. Every reader
raises :class:`~rotbeam.errors.InputError` with one line naming the file and the
key or line at fault.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from .. import _validate as v
from ..errors import InputError
from .description import STATION_FIELDS, Blade

__all__ = ["load_blade", "read_blade_toml"]

# TOML section -> {key: Blade field}; one table so the reader, writer and docs agree.
_SCALARS: dict[str, dict[str, str]] = {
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
    },
    "tip": {
        "mass": "tip_mass",
        "flap_inertia": "tip_flap_inertia",
        "edge_inertia": "tip_edge_inertia",
    },
}


def load_blade(path: str | Path, *, warn: bool = True) -> Blade:
    """Read a blade from a TOML, BModes (``.bmi``) or ElastoDyn main file.

    Parameters
    ----------
    path : str or Path
        The file. ``.toml``: rotbeam's layout (see :func:`read_blade_toml`);
        ``.bmi``: a BModes blade main file with its section-properties file;
        otherwise: an OpenFAST ElastoDyn main file naming its blade file (needs the
        ``openfast`` extra).
    warn : bool
        Log a warning for each ignored input that is nonzero.

    Returns
    -------
    Blade
        The validated description, with the inputs it ignores listed.

    Raises
    ------
    InputError
        One line naming the file and the key or line at fault.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"blade file {path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".toml":
        blade = read_blade_toml(path)
    elif suffix == ".bmi":
        from .bmodes import read_bmodes

        blade = read_bmodes(path)
    else:
        from .elastodyn import read_elastodyn

        blade = read_elastodyn(path)
    if warn:
        blade.warn_ignored()
    return blade


def read_blade_toml(path: str | Path) -> Blade:
    """Read rotbeam's blade TOML.

    Layout::

        [blade]
        name = "my blade"
        length = 61.5          # m (or tip_radius = 63.0)
        hub_radius = 1.5       # m
        precone = -2.5         # deg
        pitch = 0.0            # deg
        rotor_speed = 12.1     # rpm, optional
        hub_mass = 0.0         # kg, optional: the free hub of a spin-up
        hub_inertia = 0.0      # kg m^2, optional (default M_H R_H^2 / 2)
        [tip]                  # optional
        mass = 0.0             # kg
        flap_inertia = 0.0     # kg m^2
        edge_inertia = 0.0     # kg m^2
        [stations]
        span = [0.0, 0.5, 1.0]             # r/L
        mass_per_length = [...]            # kg/m
        flap_stiffness = [...]             # N m^2
        edge_stiffness = [...]             # N m^2
        twist = [...]                      # deg
        # optional: torsion_stiffness, flap_inertia, edge_inertia, inertia_twist,
        # axial_stiffness
        # or instead of the arrays: table = "sections.csv" (same names as columns)

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    Blade
        The validated description.
    """
    path = Path(path)
    data = v.read_toml(path, "blade file")
    try:
        return _from_mapping(data, path)
    except InputError as exc:
        raise InputError(f"blade file {path}: {exc}") from None


def _from_mapping(data: dict[str, Any], path: Path) -> Blade:
    v.no_unknown_keys("", data, ("blade", "tip", "stations"))
    kwargs: dict[str, Any] = {"source": str(path)}
    for section, keys in _SCALARS.items():
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise InputError(f"{section}: expected a table")
        v.no_unknown_keys(section, table, keys)
        for key, attr in keys.items():
            if key in table:
                value = table[key]
                if key == "name":
                    if not isinstance(value, str):
                        raise InputError(f"blade.name: expected a string, got {value!r}")
                    kwargs[attr] = value
                else:
                    kwargs[attr] = v.real(f"{section}.{key}", value)
    if "blade" not in data:
        raise InputError("blade: missing section [blade]")
    tip_radius = kwargs.pop("tip_radius", None)
    if ("length" in kwargs) == (tip_radius is not None):
        raise InputError("blade.length: give exactly one of blade.length and blade.tip_radius")
    if tip_radius is not None:
        kwargs["length"] = tip_radius - kwargs.get("hub_radius", 0.0)
        if kwargs["length"] <= 0:
            raise InputError(f"blade.tip_radius: must exceed blade.hub_radius, got {tip_radius:g}")
    stations = data.get("stations")
    if not isinstance(stations, dict):
        raise InputError("stations: missing section [stations]")
    if "table" in stations:
        v.no_unknown_keys("stations", stations, ("table",))
        name = stations["table"]
        if not isinstance(name, str):
            raise InputError(f"stations.table: expected a file name, got {name!r}")
        columns = _read_csv(path.parent / name)
    else:
        v.no_unknown_keys("stations", stations, STATION_FIELDS)
        columns = stations
    for key, (required, _) in STATION_FIELDS.items():
        if key in columns:
            kwargs[key] = _prefixed(f"stations.{key}", columns[key])
        elif required:
            raise InputError(f"stations.{key}: missing (required)")
    try:
        return Blade(**kwargs)
    except InputError as exc:
        text = str(exc)
        first = text.split(":")[0].split("[")[0]
        prefix = "stations." if first in STATION_FIELDS else ""
        raise InputError(prefix + text) from None


def _prefixed(name: str, values: Any) -> Any:
    if not isinstance(values, list):
        raise InputError(f"{name}: expected a list of numbers, got {values!r}")
    for i, x in enumerate(values):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise InputError(f"{name}[{i}]: expected a number, got {x!r}")
    return values


def _read_csv(path: Path) -> dict[str, list[float]]:
    """Columns of a CSV section table (header = station field names)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"stations.table {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"stations.table {path}: not UTF-8 text (offset {exc.start})") from None
    rows = list(csv.reader(line for line in text.splitlines() if not line.startswith("#")))
    if not rows:
        raise InputError(f"stations.table {path}: empty file")
    header = [h.strip() for h in rows[0]]
    for h in header:
        if h not in STATION_FIELDS:
            raise InputError(
                f"stations.table {path} line 1: unknown column {h!r} "
                f"(allowed: {', '.join(STATION_FIELDS)})"
            )
    columns: dict[str, list[float]] = {h: [] for h in header}
    line = 1
    for row in rows[1:]:
        line += 1
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise InputError(
                f"stations.table {path} line {line}: expected {len(header)} values, got {len(row)}"
            )
        for h, cell in zip(header, row):
            try:
                value = float(cell)
            except ValueError:
                raise InputError(
                    f"stations.table {path} line {line}: {h} is not a number ({cell.strip()!r})"
                ) from None
            if not math.isfinite(value):
                raise InputError(f"stations.table {path} line {line}: {h} must be finite")
            columns[h].append(value)
    return columns
