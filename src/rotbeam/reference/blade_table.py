"""The exact-beam table of a blade: reference frequencies on a grid of modes, speeds and
tip deflections, written point by point, and the tables shipped with rotbeam (NREL 5MW,
IEA-15).

The table is JSON: ``{"version", "command", "blade", "blade_digest", "options", "points",
"runs"}``; ``blade_digest`` (:func:`blade_digest`) identifies the blade by its content, so a
report can tell whether a table belongs to the blade it was given.
``points`` are the records the models' adjudication reads (direction, mode, rpm,
tip_deflection_m, frequency_hz, status, mixing, the linear limit, the shift and both
uncertainties; see :meth:`~rotbeam.reference.blade.BladeReferenceResult.exact_point`);
``runs`` hold every point's full result (measured amplitude, linear limits,
discretisation, uncertainty parts, CPU and wall time).
A long run never loses finished points: the file is rewritten (atomically) after each
one, and a rerun with the same blade and options skips the points already there.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections.abc import Sequence
from dataclasses import asdict
from importlib import resources
from pathlib import Path
from typing import Any

from ..blade.description import Blade
from ..errors import InputError
from ..modes.rotating import ordinal
from .blade import (
    BladeReferenceOptions,
    blade_reference_frequency,
    options_dict,
    resolve_blade_mode,
)

__all__ = [
    "TABLE_MODES",
    "TABLE_SPEED_FRACTIONS",
    "TABLE_TIP_FRACTIONS",
    "TABLE_OPTIONS",
    "NREL5MW_TABLE",
    "IEA15_TABLE",
    "SHIPPED_TABLES",
    "blade_digest",
    "exact_beam_table",
    "load_exact_table",
    "shipped_table_for",
    "convergence_study",
    "table_speeds",
    "table_tip_deflections",
]

log = logging.getLogger(__name__)

TABLE_MODES = ("1st flap", "1st edge", "2nd flap")
TABLE_SPEED_FRACTIONS = (0.0, 1.0, 2.0)
"""Held speeds of a table as fractions of the blade's rated speed: rest, rated, twice."""
TABLE_TIP_FRACTIONS = (0.025, 0.05, 0.075, 0.1)
"""Tip deflections of a table as fractions of the blade length L."""
TABLE_OPTIONS = BladeReferenceOptions()
"""Options of the shipped tables: the converged defaults (mesh and step checks on)."""
NREL5MW_TABLE = "blade_reference_nrel5mw.json"
"""The shipped NREL 5MW table (package data in ``rotbeam/data``)."""
IEA15_TABLE = "blade_reference_iea15.json"
"""The shipped IEA 15 MW table (package data in ``rotbeam/data``)."""
SHIPPED_TABLES = (NREL5MW_TABLE, IEA15_TABLE)
"""Every exact-beam table rotbeam ships."""


def table_speeds(blade: Blade, rpm: Sequence[float] | None = None) -> tuple[float, ...]:
    """The held speeds of a table (rpm): ``rpm``, or :data:`TABLE_SPEED_FRACTIONS` of the
    blade's rated speed.

    Parameters
    ----------
    blade : Blade
        The blade (its ``rotor_speed`` is the rated speed).
    rpm : sequence of float, optional
        Explicit speeds (rpm).

    Returns
    -------
    tuple of float
        Speeds (rpm).
    """
    if rpm is not None:
        return tuple(float(x) for x in rpm)
    if not blade.rotor_speed:
        raise InputError("rpm: the blade file names no rotor speed; give the speeds (rpm)")
    return tuple(f * float(blade.rotor_speed) for f in TABLE_SPEED_FRACTIONS)


def table_tip_deflections(
    blade: Blade,
    tip_deflections_m: Sequence[float] | None = None,
    tip_percent: Sequence[float] | None = None,
) -> tuple[float, ...]:
    """The tip deflections of a table (m): given in m, in % of L, or the default fractions.

    Parameters
    ----------
    blade : Blade
        The blade (its length).
    tip_deflections_m : sequence of float, optional
        Tip deflections (m).
    tip_percent : sequence of float, optional
        Tip deflections (% of L); not together with ``tip_deflections_m``.

    Returns
    -------
    tuple of float
        Tip deflections (m).
    """
    if tip_deflections_m is not None and tip_percent is not None:
        raise InputError("tip_percent: give the tip deflections in m or in % of L, not both")
    if tip_deflections_m is not None:
        return tuple(float(x) for x in tip_deflections_m)
    if tip_percent is not None:
        return tuple(float(x) / 100.0 * blade.length for x in tip_percent)
    return tuple(f * blade.length for f in TABLE_TIP_FRACTIONS)


DIGEST_EXCLUDED = ("name", "source", "ignored", "rotor_speed", "hub_mass", "hub_inertia")
"""Blade fields that do not enter the exact beam at a held speed: labels, provenance, the
commands' default speed (a table's points carry their own speeds), the hub's mass and
inertia (they act only when the hub is free)."""

DIGEST_WHEN_GIVEN = ("axial_stiffness",)
"""Optional fields that enter the digest only when given (absent, the exact beam picks its
own value), so a blade described before they existed keeps its digest."""


def blade_digest(blade: Blade) -> str:
    """Content digest of a blade's structural description (the one function used both when
    a table is written and when a report checks whether a table belongs to a blade).

    Parameters
    ----------
    blade : Blade

    Returns
    -------
    str
        ``"sha256:"`` and the hex digest of the canonical JSON of every field except
        :data:`DIGEST_EXCLUDED` (floats at full precision, defaults made explicit), so the
        same blade read from a BModes, ElastoDyn or TOML file has the same digest and any
        changed section property changes it.
    """
    data = {
        k: x
        for k, x in blade.to_dict().items()
        if k not in DIGEST_EXCLUDED and not (k in DIGEST_WHEN_GIVEN and x is None)
    }
    if data.get("inertia_twist") is None:  # documented default: the structural twist
        data["inertia_twist"] = data["twist"]
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return "sha256:" + hashlib.sha256(text.encode()).hexdigest()


def _key(label: str, rpm: float, tip_m: float) -> tuple[str, float, float]:
    return (label, round(float(rpm), 9), round(float(tip_m), 9))


def _options_dict(options: BladeReferenceOptions) -> dict[str, Any]:
    return options_dict(asdict(options))


def _write(path: Path, payload: dict[str, Any]) -> None:
    from ..io import write_json

    write_json(path, payload)  # atomic: a kill leaves the previous complete table


def exact_beam_table(
    blade: Blade,
    *,
    modes: Sequence[str | int] = TABLE_MODES,
    rpm: Sequence[float] | None = None,
    tip_deflections_m: Sequence[float] | None = None,
    tip_percent: Sequence[float] | None = None,
    options: BladeReferenceOptions = TABLE_OPTIONS,
    out: str | Path | None = None,
    command: str = "",
    tip_deflections: Any = None,
) -> dict[str, Any]:
    """Reference frequencies on the grid ``modes x rpm x tip deflections`` (module doc).

    Parameters
    ----------
    blade : Blade
        The blade.
    modes : sequence of str or int
        Labels ("1st flap") or numbers.
    rpm : sequence of float, optional
        Held rotor speeds (rpm); default :func:`table_speeds`.
    tip_deflections_m : sequence of float, optional
        Initial tip deflections (m); default :data:`TABLE_TIP_FRACTIONS` of L.
    tip_percent : sequence of float, optional
        The same in % of L (instead of ``tip_deflections_m``).
    options : BladeReferenceOptions
    out : path, optional
        JSON file rewritten after every point; an existing file for the same blade
        and options is resumed.
    command : str
        The command line that produced the table (stored with it).

    Returns
    -------
    dict
        The table (module docstring).
    """
    from .. import __version__

    if tip_deflections is not None:  # the unit changed: never read a percent as metres
        raise InputError("tip_deflections: give tip_deflections_m (m) or tip_percent (% of L)")
    speeds = table_speeds(blade, rpm)
    tips = table_tip_deflections(blade, tip_deflections_m, tip_percent)
    opts = _options_dict(options)
    payload: dict[str, Any] = {
        "version": __version__,
        "command": command,
        "blade": blade.name,
        "blade_digest": blade_digest(blade),
        "options": opts,
        "points": [],
        "runs": [],
    }
    path = Path(out) if out is not None else None
    done: dict[tuple[str, float, float], dict[str, Any]] = {}
    if path is not None and path.is_file():
        try:
            old = json.loads(path.read_text())
        except json.JSONDecodeError:
            raise InputError(f"out: {path} exists and is not a reference table") from None
        same_blade = old.get("blade_digest", blade_digest(blade)) == blade_digest(blade)
        if same_blade and old.get("blade") == blade.name and old.get("options") == opts:
            for run in old.get("runs", []):
                done[_key(run["label"], run["rpm"], run["tip_deflection_m"])] = run
            log.info("resuming %s: %d points done", path, len(done))
    start = time.perf_counter()
    for speed in speeds:
        for mode in modes:
            direction, number, _ = resolve_blade_mode(blade, mode, speed)
            label = f"{ordinal(number)} {direction}"
            for tip in tips:
                run = done.get(_key(label, speed, tip))
                if run is None:
                    r = blade_reference_frequency(blade, label, speed, tip, options=options)
                    run = r.to_dict()
                    run.pop("options")
                    point = r.exact_point()
                else:
                    point = point_from_run(run)
                payload["runs"].append(run)
                payload["points"].append(point)
                if path is not None:
                    _write(path, payload)
    payload["wall_time"] = time.perf_counter() - start
    if path is not None:
        _write(path, payload)
    return payload


def point_from_run(run: dict[str, Any]) -> dict[str, Any]:
    """The adjudication's record of a table's run (as
    :meth:`~rotbeam.reference.blade.BladeReferenceResult.exact_point` writes it).

    Parameters
    ----------
    run : dict
        One of a table's ``runs``.

    Returns
    -------
    dict
        The point record.
    """
    keys = ("direction", "mode", "rpm", "tip_deflection_m", "status")
    point = {k: run[k] for k in keys}
    ok = run["status"] == "ok"
    point["frequency_hz"] = run["frequency_hz"] if ok else None
    point["mixing"] = run.get("mixing")
    point["linear_frequency_hz"] = run.get("linear_frequency_hz")
    for k in ("shift_rel", "uncertainty_rel", "shift_uncertainty_rel"):
        point[k] = run.get(k) if ok else None
    return point


def load_exact_table(
    path: str | Path | None = None, *, shipped: str = NREL5MW_TABLE
) -> dict[str, Any]:
    """A table written by :func:`exact_beam_table`; default a shipped one.

    Parameters
    ----------
    path : str or Path, optional
        A table file; default the shipped table ``shipped``.
    shipped : str
        One of :data:`SHIPPED_TABLES`.

    Returns
    -------
    dict
        The table.
    """
    if path is None:
        if shipped not in SHIPPED_TABLES:
            raise InputError(f"shipped: one of {', '.join(SHIPPED_TABLES)}, got {shipped!r}")
        text = resources.files("rotbeam").joinpath("data").joinpath(shipped).read_text()
    else:
        p = Path(path)
        if not p.is_file():
            raise InputError(f"table: no such file {str(p)!r}")
        text = p.read_text()
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"table: not valid JSON (line {exc.lineno})") from None
    if not isinstance(data, dict) or "points" not in data:
        raise InputError("table: expected an object with 'points'")
    return data


def shipped_table_for(blade: Blade) -> dict[str, Any] | None:
    """The shipped exact-beam table of ``blade``, if rotbeam ships one.

    Parameters
    ----------
    blade : Blade
        Any blade (matched by :func:`blade_digest`, whatever file it was read from).

    Returns
    -------
    dict or None
        The table (:func:`load_exact_table`), or ``None``.
    """
    digest = blade_digest(blade)
    for name in SHIPPED_TABLES:
        table = load_exact_table(shipped=name)
        if table.get("blade_digest") == digest:
            return table
    return None


def convergence_study(
    blade: Blade,
    mode: str | int,
    rpm: float,
    tip_deflection: float,
    *,
    base: BladeReferenceOptions | None = None,
    elements: Sequence[int] = (10, 40, 80),
    steps_per_period: Sequence[int] = (100, 200, 800),
    axial_stiffness: Sequence[float] = (1e10, 1e11, 1e13),
    periods: Sequence[float] = (12.0, 16.0),
) -> list[dict[str, Any]]:
    """One point of ``base``, then one parameter varied at a time (the docs' tables).

    Parameters
    ----------
    blade : Blade
        The blade.
    mode : str or int
        The mode (label or number).
    rpm : float
        Held rotor speed (rpm).
    tip_deflection : float
        Initial tip deflection (m).
    base : BladeReferenceOptions, optional
        The settings varied from; default :data:`TABLE_OPTIONS` with both checks off, so
        each row is one run.
    elements, steps_per_period, axial_stiffness, periods : sequence
        The values tried (``axial_stiffness`` in N).

    Returns
    -------
    list of dict
        Per run: ``varied``, ``value`` and the run's
        :meth:`~rotbeam.reference.blade.BladeReferenceResult.to_dict` (without options).
    """
    import dataclasses

    if base is None:
        base = dataclasses.replace(TABLE_OPTIONS, richardson=False, refine_elements=False)
    cases: list[tuple[str, float | None]] = [("base", None)]
    cases += [("elements", n) for n in elements]
    cases += [("steps_per_period", n) for n in steps_per_period]
    cases += [("axial_stiffness", ea) for ea in axial_stiffness]
    cases += [("periods", p) for p in periods]
    rows = []
    for name, value in cases:
        opts = base if value is None else dataclasses.replace(base, **{name: value})  # type: ignore[arg-type]
        r = blade_reference_frequency(blade, mode, rpm, tip_deflection, options=opts)
        row = {"varied": name, "value": value, **r.to_dict()}
        row.pop("options")
        rows.append(row)
    return rows
