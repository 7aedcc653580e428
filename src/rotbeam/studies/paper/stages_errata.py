"""The errata stage: the paper's typos (docs/errata.md) and their computed consequences."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from ...models.single import HubBeamModel, hub_beam_model
from ..report import fmt
from .stage import Context, StageResult
from .tables import Table

__all__ = ["errata"]


def _errata_markdown() -> Path | None:
    """The errata table shipped with the package (docs/errata.md includes the same file)."""
    p = Path(__file__).resolve().parents[2] / "data" / "errata.md"
    return p if p.is_file() else None


def _split_row(line: str) -> list[str]:
    """Cells of one Markdown table row: a ``|`` inside a code span or escaped (``\\|``)
    belongs to the cell (``|R_P_dot|^2`` in errata E4), as in GitHub's renderer."""
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") and not body.endswith("\\|") else body
    out, cell, code, i = [], [], False, 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body) and body[i + 1] == "|":
            cell.append("|")
            i += 2
            continue
        if ch == "`":
            code = not code
        if ch == "|" and not code:
            out.append("".join(cell))
            cell = []
        else:
            cell.append(ch)
        i += 1
    out.append("".join(cell))
    return out


def _markdown_table(text: str) -> tuple[tuple[str, ...], tuple[tuple[str, ...], ...]]:
    """The first pipe table of ``text``: header and rows (cells stripped of backticks)."""
    lines = [ln.strip() for ln in text.splitlines()]
    start = next((i for i, ln in enumerate(lines) if ln.startswith("|")), None)
    if start is None:
        return (), ()
    block = []
    for ln in lines[start:]:
        if not ln.startswith("|"):
            break
        block.append(ln)

    def cells(ln: str) -> tuple[str, ...]:
        return tuple(c.strip().replace("`", "") for c in _split_row(ln))

    rows = tuple(cells(ln) for ln in block[2:] if not re.fullmatch(r"[|\-\s:]+", ln))
    return cells(block[0]), rows


def errata(ctx: Context) -> StageResult:
    """The paper's typos (docs/errata.md) and their computed consequences."""
    cfg = ctx.config
    tabs, notes = [], []
    path = _errata_markdown()
    if path is not None:
        header, rows = _markdown_table(path.read_text(encoding="utf-8"))
        if rows:
            t = Table("errata", "Errata of the paper (docs/errata.md)", header, rows)
            ctx.write_table(t)
            tabs.append(t)
    else:
        notes.append(
            "docs/errata.md is not part of this installation; see the "
            "documentation site or the source repository."
        )
    numbers: dict[str, Any] = {}
    for mode in cfg.modes:
        pm = hub_beam_model("PM", mode, cfg.beam)
        c = pm.coefficients
        printed = HubBeamModel(pm.variant, replace(c, beta7=-c.beta7, beta8=-c.beta8), pm.beam)
        k1_printed = printed.constant_speed(cfg.speed_ratio).k1
        k1 = pm.constant_speed(cfg.speed_ratio).k1
        half = 1.0 - 0.5 * pm.constant_speed().eps1 * cfg.speed_ratio**2
        numbers[str(mode)] = {
            "k1_correct": k1,
            "k1_printed_E3": k1_printed,
            "frequency_ratio_printed_E8": math.sqrt(half) if half > 0 else None,
        }
        notes.append(
            f"Mode {mode}, PM at Omega = {cfg.speed_ratio:g}: the corrected linear stiffness "
            f"is k_1 = {fmt(k1)} (omega/omega_n = {fmt(math.sqrt(k1)) if k1 > 0 else 'n/a'}); "
            f"with E3's printed signs of beta_7, beta_8 it would be {fmt(k1_printed)} "
            + (
                "(statically unstable: rotation would soften the beam)"
                if k1_printed <= 0
                else f"(omega/omega_n = {fmt(math.sqrt(k1_printed))}, softer than at rest)"
            )
            + f"; with eq. (37)'s missing factor 2 (E8) omega/omega_n = "
            f"{fmt(math.sqrt(half)) if half > 0 else 'n/a'}."
        )
    limits = {
        n: {str(m): hub_beam_model(n, m, cfg.beam).mass_definite_limit() for m in cfg.modes}
        for n in cfg.models
    }
    for n, per in limits.items():
        if any(v is not None for v in per.values()):
            notes.append(
                f"{n}: eq. (36)'s mass matrix stops being positive definite at |q| = "
                + ", ".join(f"{fmt(v, 3)} (mode {m})" for m, v in per.items())
                + "; simulations report reaching it as a failure."
            )
    numbers["mass_definite_limit"] = limits
    return StageResult(
        "errata",
        "Errata and model limits",
        "ok",
        tables=tuple(tabs),
        numbers=numbers,
        notes=tuple(notes),
    )
