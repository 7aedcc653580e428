"""``summary.json``: inputs, version stamp, headline numbers, figures and a file manifest.

Everything a reader (or a second run) needs to know what produced the folder: the
full :class:`~rotbeam.studies.paper.config.PaperConfig`, the rotbeam version, a digest of
both, the environment, each stage's status and wall time, and the SHA-256 of every
file written.
"""

from __future__ import annotations

import datetime as _dt
import platform
import sys
from collections.abc import Sequence
from typing import Any

from ...io import jsonable  # the one JSON cleaner; re-exported here for the paper
from ...io import manifest as io_manifest
from .captions import PAPER_RESPONSE_TRENDS, PAPER_TRENDS
from .config import PaperConfig
from .stage import COMPUTED, StageResult

__all__ = ["GENERATOR", "build_summary", "jsonable", "manifest"]

manifest = io_manifest
"""The file list of ``summary.json`` (:func:`rotbeam.io.manifest`)."""

GENERATOR = "rotbeam paper"
"""Value of ``summary.json["generator"]``: marks a folder as a rotbeam paper output."""


def _environment() -> dict[str, str]:
    env = {"python": platform.python_version(), "platform": platform.platform()}
    for name in ("numpy", "scipy", "numba", "matplotlib", "xarray", "exudyn"):
        mod = sys.modules.get(name)
        if mod is None:
            from importlib.metadata import PackageNotFoundError, version

            try:
                env[name] = version(name)
            except PackageNotFoundError:  # absent optional package
                pass
        else:
            env[name] = getattr(mod, "__version__", "?")
    return env


def _headline(stages: dict[str, StageResult]) -> dict[str, Any]:
    h: dict[str, Any] = {}
    t = stages.get("tables")
    if t is not None and t.status == "ok":
        n = t.numbers
        h["linear_frequency_ratio"] = n["linear_frequency_ratio"]
        h["kpm_over_pm_linear"] = n["kpm_over_pm"]
        h["kpm_over_nonrotating_linear"] = {
            m: v["held"] for m, v in n["linear_frequency_ratio"]["KPM"].items()
        }
        h["critical_speed_ratio"] = n["critical_speed_ratio"]
        h["mass_definite_limit"] = n["mass_definite_limit"]
    b = stages.get("backbones")
    if b is not None and b.status == "ok":
        trends = b.numbers["amplitude_trend"]
        h["amplitude_trend"] = {
            model: {mode: d["kind"] for mode, d in per.items()} for model, per in trends.items()
        }
        h["amplitude_trend_detail"] = trends
        h["amplitude_trend_paper"] = {
            m: {str(k): v for (mm, k), v in PAPER_TRENDS.items() if mm == m} for m in trends
        }
        h["amplitude_trend_agrees_with_paper"] = {
            model: {
                mode: d["kind"] == PAPER_TRENDS.get((model, int(mode))) for mode, d in per.items()
            }
            for model, per in trends.items()
        }
        h["approximation_errors"] = b.numbers["approximation_errors"]
    r = stages.get("response")
    if r is not None and r.status == "ok":
        h["forced_response"] = r.numbers
        h["forced_response_agrees_with_paper"] = {
            model: {
                mode: d["bending"] == PAPER_RESPONSE_TRENDS.get((model, int(mode)))
                for mode, d in per.items()
            }
            for model, per in r.numbers.items()
        }
    s = stages.get("speed")
    if s is not None and s.status == "ok":
        h["frequency_vs_speed"] = s.numbers
    c = stages.get("cascades")
    if c is not None and c.numbers:
        h["spin_up"] = c.numbers.get("spin_up", {})
        if "cascade" in c.numbers:
            h["cascade"] = c.numbers["cascade"]
    e = stages.get("errata")
    if e is not None and e.status == "ok":
        h["errata_consequences"] = {
            k: v for k, v in e.numbers.items() if k != "mass_definite_limit"
        }
    ref = stages.get("reference")
    if ref is not None:
        h["reference"] = {"status": ref.status, "message": ref.message, **ref.numbers}
    return h


def build_summary(
    config: PaperConfig, version: str, stages: Sequence[StageResult], *, seconds: float
) -> dict[str, Any]:
    """The ``summary.json`` payload (without the manifest, which is added last)."""
    by = {s.name: s for s in stages}
    return jsonable(
        {
            "generator": GENERATOR,
            "rotbeam_version": version,
            "inputs": config.as_dict(),
            "inputs_digest": config.digest(version),
            "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "wall_time_s": seconds,
            "environment": _environment(),
            "stages": [
                {
                    "name": s.name,
                    "title": s.title,
                    "status": s.status,
                    "message": s.message,
                    "seconds": s.seconds,
                    "source": s.source,
                    "notes": list(s.notes),
                }
                for s in stages
            ],
            "sources": {
                "computed_in_this_run": [
                    s.name for s in stages if s.status == "ok" and s.source == COMPUTED
                ],
                "shipped": {
                    s.name: {"source": s.source, "provenance": s.numbers.get("provenance")}
                    for s in stages
                    if s.status == "ok" and s.source != COMPUTED
                },
            },
            "failed": {s.name: s.message for s in stages if s.status == "failed"},
            "missing": [f"{s.title}: {s.message}" for s in stages if s.status != "ok"],
            "headline": _headline(by),
            "figures": [
                {
                    "key": f.key,
                    "paper_figure": f.paper_figure,
                    "caption": f.caption,
                    "hub": f.hub,
                    "files": [f"{f.stem}.png", f"{f.stem}.svg"],
                    "data": list(f.data),
                    "comparison": f.comparison,
                }
                for s in stages
                for f in s.figures
            ],
        }
    )
