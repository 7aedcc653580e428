"""The blade study behind ``rotbeam blade``: Campbell diagram, modes, backbones per model,
the adjudication when exact-beam points are available, the ignored inputs.

Everything the report says is computed here and kept in :class:`BladeStudy`; the page
(:mod:`.html`) only formats it. Every sentence is built from the numbers it cites.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ... import _validate as v
from ...blade.description import Blade
from ...coefficients.basis import BladeBasis, blade_basis
from ...frequency.blade import BladeBackbone, blade_backbone
from ...frequency.blade_adjudication import BladeAdjudication, adjudicate_blade
from ...frequency.blade_points import ExactBeamPoint
from ...models.variants import VARIANTS
from ...modes.campbell import CampbellResult, OperatingRange, campbell
from ...modes.fem import Discretisation
from ...modes.rotating import DEFAULT_MODES, BladeModes
from ..report import signed_pct
from .exact import ExactSource
from .naming import blade_title, ignored_effects
from .verdicts import summary as adjudication_summary
from .verdicts import verdicts

__all__ = [
    "BladeStudyOptions",
    "BladeStudy",
    "backbone_sentences",
    "ignored_effects",
    "run_blade_study",
]

Progress = Callable[[str, int, int, str], None]
"""``progress(stage, done, total, message)`` (as the paper study's)."""

log = logging.getLogger(__name__)

EXACT_FILE_HINT = (
    "or give --exact FILE, a JSON list of exact-beam points (direction, mode, rpm, "
    "tip_deflection_m, frequency_hz, status)"
)
"""The other way to an adjudication, named after every reason there is none."""


@dataclass(frozen=True, kw_only=True)
class BladeStudyOptions:
    """What ``rotbeam blade`` computes (the single source of its defaults).

    Parameters
    ----------
    rpm : float or None
        Held rotor speed of the backbones (rpm); ``None``: the rated speed.
    rated_rpm : float or None
        Rated rotor speed (rpm), where the Campbell margins are taken; ``None``: the file's
        rotor speed.
    cut_in_rpm : float or None
        Cut-in rotor speed (rpm); ``None``: not known (the operating range starts at 0).
    exclusion_percent : float or None
        Half-width of the Campbell exclusion bands (%); ``None``: no band check.
    campbell_rpm : tuple of float or None
        Speeds of the Campbell diagram; ``None``: 0 to ``campbell_top`` times the rated
        speed in ``campbell_count`` steps.
    campbell_count : int
        Speeds of the default Campbell range.
    campbell_top : float
        End of the default Campbell range, as a multiple of the rated speed.
    n_modes : int
        Modes of the Campbell diagram, the mode shapes and the basis.
    backbone_modes : int
        The lowest modes with backbones.
    max_tip_percent : float
        Largest tip deflection of the backbones (% of L).
    tip_points : int
        Points per backbone.
    n_modes_nmode : int
        > 1: add N-mode backbones with this many basis modes (nonlinear normal modes, at
        ``nmode_points`` deflections); 1: single-mode only.
    nmode_points : int
        Deflections of each N-mode backbone.
    models : tuple of str
        Variants of Table 1 drawn.
    adjudication_nmode : bool
        Adjudicate the N-mode models too (not only the single-mode ones).
    adjudication_all_speeds : bool
        Adjudicate at every speed of the exact-beam points; ``False``: only at the one
        nearest the held speed (one modal solution instead of one per speed).
    """

    rpm: float | None = None
    rated_rpm: float | None = None
    cut_in_rpm: float | None = None
    exclusion_percent: float | None = None
    campbell_rpm: tuple[float, ...] | None = None
    campbell_count: int = 11
    campbell_top: float = 1.2
    n_modes: int = DEFAULT_MODES
    backbone_modes: int = 4
    max_tip_percent: float = 10.0
    tip_points: int = 21
    n_modes_nmode: int = 1
    nmode_points: int = 5
    models: tuple[str, ...] = tuple(VARIANTS)
    adjudication_nmode: bool = True
    adjudication_all_speeds: bool = True

    def __post_init__(self) -> None:
        v.integer("campbell_count", self.campbell_count, minimum=2, maximum=1000)
        v.real("campbell_top", self.campbell_top, minimum=1.0, strict=False, maximum=10.0)
        v.integer("n_modes", self.n_modes, minimum=1, maximum=40)
        v.integer("backbone_modes", self.backbone_modes, minimum=1, maximum=self.n_modes)
        v.real("max_tip_percent", self.max_tip_percent, minimum=0.0, maximum=50.0)
        v.integer("tip_points", self.tip_points, minimum=2, maximum=10000)
        v.integer("n_modes_nmode", self.n_modes_nmode, minimum=1, maximum=self.n_modes)
        v.integer("nmode_points", self.nmode_points, minimum=2, maximum=100)

    @classmethod
    def quick(cls, **changes: Any) -> BladeStudyOptions:
        """Fewer speeds, modes and points (``--quick``: under 10 s).

        Parameters
        ----------
        **changes
            Fields to set on top of the quick defaults.

        Returns
        -------
        BladeStudyOptions
            The options.
        """
        base = dict(
            campbell_count=5,
            n_modes=4,
            backbone_modes=2,
            tip_points=11,
            adjudication_nmode=False,
            adjudication_all_speeds=False,
        )
        return cls(**{**base, **changes})


@dataclass(frozen=True, eq=False)
class BladeStudy:
    """Everything the blade report shows.

    Parameters
    ----------
    blade : Blade
        The description.
    options : BladeStudyOptions
        What was computed.
    rpm : float
        Held rotor speed of the backbones (rpm).
    campbell : CampbellResult
        The Campbell diagram.
    modes : BladeModes
        The modes at ``rpm``.
    basis : BladeBasis
        Those modes as the shortening models' basis, with their coefficients.
    backbones : list of BladeBackbone
        Frequency against tip deflection per model and mode.
    sentences : list of str
        What the backbones show, built from their numbers.
    adjudication : BladeAdjudication or None
        Model errors against the exact beam, when exact points were given.
    adjudication_reason : str or None
        Why there is no adjudication (``None`` when there is one).
    timings : dict
        Wall time per part (s).
    exact_source : ExactSource or None
        Where the exact-beam points came from.
    """

    blade: Blade
    options: BladeStudyOptions
    rpm: float
    campbell: CampbellResult
    modes: BladeModes
    basis: BladeBasis
    backbones: list[BladeBackbone]
    sentences: list[str]
    adjudication: BladeAdjudication | None
    adjudication_reason: str | None
    timings: dict[str, float] = field(default_factory=dict)
    exact_source: ExactSource | None = None

    @property
    def ignored(self) -> list[dict[str, Any]]:
        """The inputs the model does not use, each with its effect on the answer.

        Returns
        -------
        list of dict
            :func:`ignored_effects` of the blade at the held speed.
        """
        return ignored_effects(self.blade, self.rpm)

    def summary(self) -> dict[str, Any]:
        """The ``summary.json`` payload.

        Returns
        -------
        dict
            ``blade``, ``rpm``, ``campbell`` (as ``rotbeam campbell --json``), ``modes``,
            ``coefficients``, ``backbones``, ``backbone_sentences``, ``adjudication``
            (or ``None``), ``adjudication_reason``, ``ignored``, ``timings_s``.
        """
        b = self.blade
        return {
            "blade": {
                "name": b.name,
                "source": b.source,
                "length_m": b.length,
                "hub_radius_m": b.hub_radius,
                "precone_deg": b.precone,
                "pitch_deg": b.pitch,
                "tip_mass_kg": b.tip_mass,
                "mass_kg": b.mass,
                "stations": b.n_stations,
            },
            "rpm": self.rpm,
            "campbell": self.campbell.to_dict(),
            "modes": self.modes.summary(),
            "coefficients": self.basis.table,
            "backbones": [bb.to_dict() for bb in self.backbones],
            "backbone_sentences": self.sentences,
            "adjudication": None
            if self.adjudication is None
            else {
                **self.adjudication.to_dict(),
                "summary": adjudication_summary(self.adjudication, b.length),
                "verdicts": verdicts(self.adjudication, b.length),
                "source": None if self.exact_source is None else self.exact_source.to_dict(),
            },
            "adjudication_reason": self.adjudication_reason,
            "ignored": self.ignored,
            "timings_s": self.timings,
        }


def backbone_sentences(backbones: Sequence[BladeBackbone]) -> list[str]:
    """Per mode and kind: how much each model's frequency changes from zero to the
    largest deflection, and how far its linear value is from the blade's."""
    out = []
    keys = list(dict.fromkeys((b.mode, b.n_modes) for b in backbones))
    for mode, n in keys:
        sel = [b for b in backbones if b.mode == mode and b.n_modes == n]
        first = sel[0]
        top = float(first.tip_deflection_m[-1])
        pct = 100.0 * top / first.length
        parts, offsets = [], []
        for b in sel:
            ok = b.ok
            if not ok[0] or not ok[-1]:
                parts.append(f"{b.model} has no orbit there ({b.status[-1].replace('_', ' ')})")
                continue
            change = b.frequency_hz[-1] / b.frequency_hz[0] - 1.0
            if change == 0.0:
                parts.append(f"{b.model} not at all")
            else:
                parts.append(f"{b.model} {signed_pct(change)}")
            if np.isfinite(b.blade_frequency_hz) and b.blade_frequency_hz > 0:
                off = b.frequency_hz[0] / b.blade_frequency_hz - 1.0
                if abs(off) > 1e-6:
                    offsets.append(f"{b.model} {signed_pct(off)}")
        kind = "single-mode" if n == 1 else f"{n}-mode"
        text = (
            f"{mode} at {first.rpm:g} rpm ({kind}): from zero to a tip deflection of "
            f"{top:.3g} m ({pct:.3g} % of L) the frequency changes by " + ", ".join(parts) + "."
        )
        if offsets:
            text += (
                f" At zero deflection, against the blade's linear {first.blade_frequency_hz:.4g}"
                " Hz: " + ", ".join(offsets) + "."
            )
        out.append(text)
    return out


def _quiet(stage: str, done: int, total: int, message: str = "") -> None:
    log.debug("%s %d/%d %s", stage, done, total, message)


def _adjudication(
    blade: Blade,
    source: ExactSource,
    options: BladeStudyOptions,
    rpm: float,
    step: Progress,
) -> tuple[BladeAdjudication | None, str | None]:
    exact = source.points
    if exact is None:
        return None, f"{source.reason}; {EXACT_FILE_HINT}"
    if not exact:
        return None, "the exact-beam point file holds no points"
    if not options.adjudication_all_speeds:
        nearest = min({p.rpm for p in exact}, key=lambda x: abs(x - rpm))
        exact = [p for p in exact if p.rpm == nearest]
    top = max(p.mode for p in exact)
    n = max(options.n_modes, top * 2)
    adj = adjudicate_blade(
        blade,
        exact,
        models=options.models,
        n_modes=n,
        nmode=options.adjudication_nmode,
        progress=lambda done, total: step("adjudication", done, total, "modes and speeds"),
    )
    return adj, None


def _as_source(exact: Sequence[ExactBeamPoint] | ExactSource | None) -> ExactSource:
    if isinstance(exact, ExactSource):
        return exact
    if exact is None:
        return ExactSource(None, "none", "no exact-beam points were computed or given")
    return ExactSource(list(exact), "file")


def run_blade_study(
    blade: Blade,
    options: BladeStudyOptions = BladeStudyOptions(),
    *,
    exact: Sequence[ExactBeamPoint] | ExactSource | None = None,
    discretisation: Discretisation = Discretisation(),
    progress: Progress | None = None,
) -> BladeStudy:
    """Compute everything the blade report shows.

    Parameters
    ----------
    blade : Blade
        The description.
    options : BladeStudyOptions
        Speeds, modes, deflections, models.
    exact : sequence of ExactBeamPoint or ExactSource, optional
        Exact-beam frequencies (:func:`~rotbeam.studies.blade.exact.exact_points_for`);
        without them the adjudication is ``None`` with the reason.
    discretisation : Discretisation
        Finite-element mesh.
    progress : callable, optional
        ``progress(stage, done, total, message)``: each part starts with ``(stage, 0, 1,
        title)`` and ends with ``(stage, 1, 1, result)``, steps in between have
        ``total > 1`` (the CLI's progress display; the library itself only logs).

    Returns
    -------
    BladeStudy
        The numbers and sentences of the report.
    """
    step = progress or _quiet
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    operating = OperatingRange.of_blade(
        blade, rated_rpm=options.rated_rpm, cut_in_rpm=options.cut_in_rpm
    )
    rated = operating.rated_rpm if operating is not None else None
    rpm = options.rpm if options.rpm is not None else (rated or 0.0)
    rpm = v.real("rpm", rpm, minimum=0.0, strict=False)
    if options.campbell_rpm is not None:
        speeds = sorted(float(x) for x in options.campbell_rpm)
    else:
        top = options.campbell_top * (rated or rpm or 0.0)
        n = options.campbell_count  # as rotbeam campbell's default range
        speeds = [top * i / (n - 1) for i in range(n)] if top > 0 else [0.0]
    step("campbell", 0, 1, f"Campbell diagram, {len(speeds)} speeds")
    camp = campbell(
        blade,
        speeds,
        n_modes=options.n_modes,
        discretisation=discretisation,
        operating=operating,
        exclusion_percent=options.exclusion_percent,
        title=blade_title(blade),
    )
    timings["campbell"] = time.perf_counter() - t0
    step("campbell", 1, 1, f"{len(camp.crossings)} crossings, status {camp.status}")
    t1 = time.perf_counter()
    step("backbones", 0, 1, f"modes and backbones at {rpm:g} rpm")
    basis = blade_basis(blade, rpm, n_modes=options.n_modes, discretisation=discretisation)
    modes = basis.modes
    if modes is None:  # blade_basis always solves the blade's own modes
        raise RuntimeError("blade_basis returned no modes")
    tips = np.linspace(0.0, options.max_tip_percent / 100.0 * blade.length, options.tip_points)
    plan = [(i, model, 1) for i in range(1, options.backbone_modes + 1) for model in options.models]
    if options.n_modes_nmode > 1:
        top = min(options.backbone_modes, options.n_modes_nmode)
        plan += [(i, m, options.n_modes_nmode) for i in range(1, top + 1) for m in options.models]
    coarse = np.linspace(0.0, tips[-1], options.nmode_points)
    backbones = []
    for k, (i, model, n) in enumerate(plan):
        step("backbones", k, len(plan), f"{model} mode {i}, {n} mode(s)")
        backbones.append(
            blade_backbone(basis, model, i, rpm, tips)
            if n == 1
            else blade_backbone(basis, model, i, rpm, coarse, n_modes=n)
        )
    timings["backbones"] = time.perf_counter() - t1
    step("backbones", 1, 1, f"{len(backbones)} backbones")
    t2 = time.perf_counter()
    source = _as_source(exact)
    step("adjudication", 0, 1, "models against the exact beam")
    adjudication, reason = _adjudication(blade, source, options, rpm, step)
    timings["adjudication"] = time.perf_counter() - t2
    step(
        "adjudication",
        1,
        1,
        "none" if adjudication is None else f"{len(adjudication.rows)} model values",
    )
    return BladeStudy(
        blade,
        options,
        rpm,
        camp,
        modes,
        basis,
        backbones,
        backbone_sentences(backbones),
        adjudication,
        reason,
        timings,
        source,
    )


def load_exact_points(path: str | Path) -> list[ExactBeamPoint]:
    """Read exact-beam points from a JSON file.

    Parameters
    ----------
    path : str or Path
        A JSON list of :meth:`ExactBeamPoint.to_dict` records, or ``{"points": [...]}``.

    Returns
    -------
    list of ExactBeamPoint
        The points; :class:`InputError` names a missing file, bad JSON or a bad record.
    """
    import json

    from ...errors import InputError
    from ...frequency.blade_adjudication import exact_points_from_json

    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"exact: no such file {str(path)!r}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"exact: {path}: not valid JSON (line {exc.lineno})") from None
    return exact_points_from_json(data)
