"""Beam readers: TOML (stations inline or a CSV table), BModes, ElastoDyn and OpenFAST.

:func:`load_blade` recognises the kind of file from its content and picks the reader.
Every reader raises :class:`~rotbeam.errors.InputError` with one line naming the file
and the key or line at fault.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from .. import _validate as v
from ..errors import InputError
from .description import Blade
from .fields import STATION_FIELDS
from .toml_layout import SCALARS as _SCALARS
from .toml_layout import STRINGS as _STRINGS

__all__ = ["load_blade", "read_blade_toml"]


def load_blade(path: str | Path, *, part: str | None = None, warn: bool = True) -> Blade:
    """Read a blade or a tower from a TOML, BModes, ElastoDyn or OpenFAST file.

    The kind of file is recognised from its content (:mod:`.filetype`) before any
    parsing, so a file that is not a beam input (an image, a CSV table, an ElastoDyn
    blade file on its own) is refused with a message that says what it is and what to
    pass instead.

    Parameters
    ----------
    path : str or Path
        rotbeam's TOML (see :func:`read_blade_toml`); a BModes main file (``.bmi``,
        with its section-properties file; a blade or a tower deck); an ElastoDyn main
        file (naming its blade and tower files); or an OpenFAST main file (``.fst``,
        naming its ElastoDyn file).
    part : {"blade", "tower"} or None
        Which beam of an ElastoDyn or OpenFAST model (default the blade); for a BModes
        deck or a TOML file, the kind it must describe (``None``: whatever it is).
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
    from .filetype import file_kind, refuse

    path = Path(path)
    if part not in (None, "blade", "tower"):
        raise InputError(f"part: must be 'blade' or 'tower', got {part!r}")
    if not path.is_file():
        raise InputError(f"blade file {path}: no such file")
    kind, detail = file_kind(path)
    if kind == "openfast":
        path = _elastodyn_of(path)
        kind = "elastodyn"
    if kind == "toml" or (kind == "text" and path.suffix.lower() == ".toml"):
        blade = read_blade_toml(path)
    elif kind == "bmodes":
        from .bmodes import read_bmodes

        blade = read_bmodes(path)
    elif kind == "elastodyn":
        from .elastodyn import read_elastodyn

        blade = read_elastodyn(path, part=part or "blade")
    else:
        raise refuse(path, kind, detail)
    if part is not None and blade.kind != part:
        raise InputError(
            f"blade file {path}: describes a {blade.kind}, not a {part} (part = {part!r})"
        )
    if warn:
        blade.warn_ignored()
    return blade


def _elastodyn_of(path: Path) -> Path:
    """The ElastoDyn main file an OpenFAST main file names (``EDFile``)."""
    from .fast_text import FastFile

    fst = FastFile(path, "OpenFAST file")
    name = fst.text("EDFile").replace("\\", "/")
    target = path.parent / name
    if not target.is_file():
        e = fst.entry("EDFile")
        raise InputError(f"OpenFAST file {path} line {e.line}: EDFile: no such file {target}")
    return target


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
        kind = "blade"         # or "tower" (never rotates), optional
        root = "clamped"       # "free", "axial_torsion" or "pinned", optional
        [tip]                  # optional; inertias about the tip mass's centre
        mass = 0.0             # kg
        flap_inertia = 0.0     # kg m^2
        edge_inertia = 0.0     # kg m^2
        torsion_inertia = 0.0  # kg m^2
        offset = 0.0           # m, across the span (BModes cm_loc)
        axial_offset = 0.0     # m, beyond the tip (cm_axial)
        flap_edge_product = 0.0     # kg m^2 (ixy_tip)
        torsion_edge_product = 0.0  # (izx_tip)
        flap_torsion_product = 0.0  # (iyz_tip)
        [stations]
        span = [0.0, 0.5, 1.0]             # r/L
        mass_per_length = [...]            # kg/m
        flap_stiffness = [...]             # N m^2
        edge_stiffness = [...]             # N m^2
        twist = [...]                      # deg
        # optional: torsion_stiffness, flap_inertia, edge_inertia, inertia_twist,
        # axial_stiffness, mass_centre_offset, shear_centre_offset,
        # tension_centre_offset (m)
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
    kwargs: dict[str, Any] = {"source": str(path), "source_format": "toml"}
    for section, keys in _SCALARS.items():
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise InputError(f"{section}: expected a table")
        v.no_unknown_keys(section, table, keys)
        for key, attr in keys.items():
            if key in table:
                value = table[key]
                if key in _STRINGS:
                    if not isinstance(value, str):
                        raise InputError(f"blade.{key}: expected a string, got {value!r}")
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
    for key, spec in STATION_FIELDS.items():
        required = spec.required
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
