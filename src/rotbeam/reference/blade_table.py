"""The exact-beam table of a blade: reference frequencies on a grid of modes, speeds and
tip deflections, written point by point, and the NREL 5MW table shipped with rotbeam.

The table is JSON: ``{"version", "command", "blade", "blade_digest", "options", "points",
"runs"}``; ``blade_digest`` (:func:`blade_digest`) identifies the blade by its content, so a
report can tell whether a table belongs to the blade it was given.
``points`` are the records the models' adjudication reads (direction, mode, rpm,
tip_deflection_m, frequency_hz, status, mixing; see
:meth:`~rotbeam.reference.blade.BladeReferenceResult.exact_point`); ``runs`` hold every
point's full result (measured amplitude, linear limits, discretisation, wall time).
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
from .blade import BladeReferenceOptions, blade_reference_frequency, resolve_blade_mode

__all__ = [
    "TABLE_MODES",
    "TABLE_RPM",
    "TABLE_TIP_DEFLECTIONS",
    "TABLE_OPTIONS",
    "NREL5MW_TABLE",
    "blade_digest",
    "exact_beam_table",
    "load_exact_table",
    "convergence_study",
]

log = logging.getLogger(__name__)

TABLE_MODES = ("1st flap", "2nd flap", "1st edge", "2nd edge")
TABLE_RPM = (0.0, 6.05, 12.1)
"""0, half and full rated speed of the NREL 5MW rotor (rpm)."""
TABLE_TIP_DEFLECTIONS = (1.0, 5.0, 10.0)
"""Tip deflections (% of L)."""
TABLE_OPTIONS = BladeReferenceOptions(
    elements=16, steps_per_period=400, periods=6.0, richardson=False
)
"""Options of the shipped table (the cost each point may take on a shared machine)."""
NREL5MW_TABLE = "blade_reference_nrel5mw.json"
"""The shipped NREL 5MW table (package data in ``rotbeam/data``)."""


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


def _key(label: str, rpm: float, pct: float) -> tuple[str, float, float]:
    return (label, round(float(rpm), 9), round(float(pct), 9))


def _options_dict(options: BladeReferenceOptions) -> dict[str, Any]:
    return {k: (str(x) if k == "modes_mesh" else x) for k, x in asdict(options).items()}


def _write(path: Path, payload: dict[str, Any]) -> None:
    from ..io import write_json

    write_json(path, payload)  # atomic: a kill leaves the previous complete table


def exact_beam_table(
    blade: Blade,
    *,
    modes: Sequence[str | int] = TABLE_MODES,
    rpm: Sequence[float] = TABLE_RPM,
    tip_deflections: Sequence[float] = TABLE_TIP_DEFLECTIONS,
    options: BladeReferenceOptions = TABLE_OPTIONS,
    out: str | Path | None = None,
    command: str = "",
) -> dict[str, Any]:
    """Reference frequencies on the grid ``modes x rpm x tip_deflections`` (module doc).

    Parameters
    ----------
    blade : Blade
    modes : sequence of str or int
        Labels ("1st flap") or numbers.
    rpm : sequence of float
        Held rotor speeds (rpm).
    tip_deflections : sequence of float
        Initial tip deflections (% of L).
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
                done[_key(run["label"], run["rpm"], run["tip_deflection_percent"])] = run
            log.info("resuming %s: %d points done", path, len(done))
    start = time.perf_counter()
    for speed in rpm:
        for mode in modes:
            for pct in tip_deflections:
                direction, number, _ = resolve_blade_mode(blade, mode, speed)
                key = _key(f"{ordinal(number)} {direction}", speed, pct)
                run = done.get(key)
                if run is None:
                    r = blade_reference_frequency(blade, mode, speed, pct, options=options)
                    run = r.to_dict()
                    run.pop("options")
                    point = r.exact_point()
                else:
                    point = {
                        k: run[k]
                        for k in ("direction", "mode", "rpm", "tip_deflection_m", "status")
                    }
                    ok = run["status"] == "ok"
                    point["frequency_hz"] = run["frequency_hz"] if ok else None
                    point["mixing"] = run["mixing"]
                payload["runs"].append(run)
                payload["points"].append(point)
                if path is not None:
                    _write(path, payload)
    payload["wall_time"] = time.perf_counter() - start
    if path is not None:
        _write(path, payload)
    return payload


def load_exact_table(path: str | Path | None = None) -> dict[str, Any]:
    """A table written by :func:`exact_beam_table`; default the shipped NREL 5MW one."""
    if path is None:
        text = resources.files("rotbeam").joinpath("data").joinpath(NREL5MW_TABLE).read_text()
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


def convergence_study(
    blade: Blade,
    mode: str | int,
    rpm: float,
    tip_deflection: float,
    *,
    base: BladeReferenceOptions = TABLE_OPTIONS,
    elements: Sequence[int] = (8, 24, 32),
    steps_per_period: Sequence[int] = (200, 800),
    axial_stiffness: Sequence[float] = (2e10, 2e11, 1e12, 1e16),
) -> list[dict[str, Any]]:
    """One point of ``base``, then one parameter varied at a time (the docs' tables).

    Returns one dict per run: ``varied``, ``value``, and the run's
    :meth:`~rotbeam.reference.blade.BladeReferenceResult.to_dict` fields (without options).
    """
    import dataclasses

    cases: list[tuple[str, float | None]] = [("base", None)]
    cases += [("elements", n) for n in elements]
    cases += [("steps_per_period", n) for n in steps_per_period]
    cases += [("axial_stiffness", ea) for ea in axial_stiffness]
    rows = []
    for name, value in cases:
        opts = base if value is None else dataclasses.replace(base, **{name: value})  # type: ignore[arg-type]
        r = blade_reference_frequency(blade, mode, rpm, tip_deflection, options=opts)
        row = {"varied": name, "value": value, **r.to_dict()}
        row.pop("options")
        rows.append(row)
    return rows
