"""Where the blade report's exact-beam points come from.

``reference="auto"`` (the default of ``rotbeam blade``) takes, in order:

1. a table shipped with rotbeam (NREL 5MW, IEA 15 MW), when it was computed for this blade
   (same content digest, :func:`~rotbeam.reference.blade_table.blade_digest`, not the
   same file name);
2. else, unless the run is ``--quick``, a small exact-beam grid for this blade
   (:data:`COMPUTE_MODES` at the held speed, :data:`COMPUTE_TIP_PERCENT`) on rotbeam's
   geometrically exact rod, written to the output folder point by point, so a killed run
   keeps its finished points and a rerun resumes them;
3. else nothing, with the reason.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...blade.description import Blade
from ...errors import InputError
from ...frequency.blade_points import ExactBeamPoint

__all__ = [
    "REFERENCE_CHOICES",
    "COMPUTE_MODES",
    "COMPUTE_TIP_PERCENT",
    "EXACT_POINTS_FILE",
    "ExactSource",
    "exact_points_for",
]

REFERENCE_CHOICES = ("auto", "shipped", "compute", "none")
"""``--reference``: where the exact-beam points come from (module docstring)."""
COMPUTE_MODES = ("1st flap", "1st edge")
"""Modes of the grid computed for a blade without a shipped table."""
COMPUTE_TIP_PERCENT = (1.0, 10.0)
"""Tip deflections of that grid (% of L): the smallest is the amplitude trend's base."""
EXACT_POINTS_FILE = "exact_points.json"
"""The computed grid in the report folder (rewritten after every point)."""

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ExactSource:
    """Exact-beam points and where they came from.

    Parameters
    ----------
    points : list of ExactBeamPoint or None
        ``None``: no adjudication (see ``reason``).
    kind : str
        ``"shipped"``, ``"computed"``, ``"file"`` or ``"none"``.
    reason : str or None
        Why there are no points.
    provenance : dict
        ``version``, ``command``, ``blade``, ``blade_digest``, ``path``, ``options``.
    """

    points: list[ExactBeamPoint] | None
    kind: str
    reason: str | None = None
    provenance: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The ``adjudication.source`` of ``summary.json``.

        Returns
        -------
        dict
            ``kind``, ``n_points`` and the provenance fields.
        """
        n = None if self.points is None else len(self.points)
        return {"kind": self.kind, "n_points": n, **self.provenance}

    def sentence(self) -> str:
        """Where the points come from, for the report.

        Returns
        -------
        str
            One sentence citing the table's version and command, or the reason.
        """
        p = self.provenance
        if self.kind == "shipped":
            return (
                f"Exact-beam points: the table shipped with rotbeam for this blade "
                f"(same content digest), {len(self.points or [])} points, computed by rotbeam "
                f"{p.get('version')} with '{p.get('command')}'."
            )
        if self.kind == "computed":
            return (
                f"Exact-beam points: computed for this blade by rotbeam {p.get('version')} "
                f"({len(self.points or [])} points, written to {p.get('path')}; a rerun "
                "resumes them)."
            )
        if self.kind == "file":
            return f"Exact-beam points: read from {p.get('path')}."
        return f"No exact-beam points: {self.reason}."


def _provenance(table: dict[str, Any], path: str) -> dict[str, Any]:
    keys = ("version", "command", "blade", "blade_digest", "options")
    return {**{k: table.get(k) for k in keys}, "path": path}


def _points(table: dict[str, Any]) -> list[ExactBeamPoint]:
    from ...frequency.blade_adjudication import exact_points_from_json

    return exact_points_from_json(table)


def exact_points_for(
    blade: Blade,
    reference: str = "auto",
    *,
    out_dir: str | Path | None = None,
    quick: bool = False,
    rpm: float | None = None,
    options: Any = None,
    modes: tuple[str, ...] = COMPUTE_MODES,
    tip_percent: tuple[float, ...] = COMPUTE_TIP_PERCENT,
) -> ExactSource:
    """The exact-beam points of ``blade`` by the rule of the module docstring.

    Parameters
    ----------
    blade : Blade
        The blade of the report.
    reference : {"auto", "shipped", "compute", "none"}
        ``shipped`` / ``compute`` force that source (an :class:`InputError` if it is not
        available); ``none`` skips the adjudication.
    out_dir : path, optional
        Folder of :data:`EXACT_POINTS_FILE` (needed to compute).
    quick : bool
        Never compute exact points (``--quick``).
    rpm : float, optional
        Held speed of the computed grid (rpm); default the blade's rotor speed (0 if none).
    options : BladeReferenceOptions, optional
        Exact-beam discretisation of the computed grid; default that of the shipped table.
    modes, tip_percent : tuple
        The computed grid: mode labels, tip deflections (% of L).

    Returns
    -------
    ExactSource
        The points (or ``None`` with the reason) and their provenance.
    """
    if reference not in REFERENCE_CHOICES:
        raise InputError(f"reference: must be one of {', '.join(REFERENCE_CHOICES)}")
    if reference == "none":
        return ExactSource(None, "none", "not asked for (--reference none)")
    from ...reference.blade_table import SHIPPED_TABLES, blade_digest, load_exact_table

    digest = blade_digest(blade)
    for name in SHIPPED_TABLES if reference in ("auto", "shipped") else ():
        shipped = load_exact_table(shipped=name)
        if shipped.get("blade_digest") == digest:
            return ExactSource(
                _points(shipped), "shipped", provenance=_provenance(shipped, f"rotbeam/data/{name}")
            )
    if reference == "shipped":
        raise InputError(
            f"reference: rotbeam ships exact-beam tables for {', '.join(SHIPPED_TABLES)}, "
            f"none for this blade ({digest}); use --reference auto or compute"
        )
    if quick:
        if reference == "compute":
            raise InputError("reference: --quick never computes exact points; drop --quick")
        return ExactSource(
            None,
            "none",
            "--quick never computes exact-beam points and rotbeam ships no exact table for "
            "this blade; rerun without --quick to compute them",
        )
    if out_dir is None:
        raise InputError("out: a folder is needed to compute exact-beam points")
    return _compute(blade, Path(out_dir), rpm, options, modes, tip_percent)


def _compute(
    blade: Blade,
    out_dir: Path,
    rpm: float | None,
    options: Any,
    modes: tuple[str, ...],
    tip_percent: tuple[float, ...],
) -> ExactSource:
    from ...reference.blade_table import TABLE_OPTIONS, exact_beam_table

    speed = float(rpm if rpm is not None else (blade.rotor_speed or 0.0))
    opts = TABLE_OPTIONS if options is None else options
    path = out_dir / EXACT_POINTS_FILE
    command = (
        f'rotbeam reference --blade {blade.source or "BLADE"} --mode "{",".join(modes)}" '
        f"--rpm {speed:g} --tip-deflection {','.join(f'{t:g}' for t in tip_percent)} "
        f"--table {path}"
    )
    log.info("computing %d exact-beam points into %s", len(modes) * len(tip_percent), path)
    table = exact_beam_table(
        blade,
        modes=modes,
        rpm=(speed,),
        tip_percent=tip_percent,
        options=opts,
        out=path,
        command=command,
    )
    return ExactSource(_points(table), "computed", provenance=_provenance(table, str(path)))
