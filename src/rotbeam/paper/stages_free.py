"""Stages that need no time simulation: tables, Figs. 7-15, errata.

Each stage writes CSV/NetCDF data and PNG+SVG figures under the output folder and
phrases its comparison with the paper from the numbers it computed.
"""

from __future__ import annotations

import logging
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..frequency.curves import backbone, backbone_errors, frequency_vs_speed
from ..frequency.period import STATUS
from ..io import write_csv
from ..linear import critical_speed_ratio, linear_frequencies
from ..models import HubBeamModel, hub_beam_model
from .captions import (
    PAPER_CAPTIONS,
    PAPER_KPM_RATIO,
    PAPER_PM_KM_CROSSING,
    PAPER_RESPONSE_TRENDS,
    PAPER_TRENDS,
)
from .compare import amplitude_trend, fmt, verdict
from .study import Context, Figure, StageResult
from .tables import Table, coefficient_table, linear_table, table1, table2

__all__ = ["backbones", "errata", "forced_response", "speed_curves", "tables"]

log = logging.getLogger(__name__)

HELD = "held hub speed (constant-speed reduction, eqs. 37-39)"
FREE = "free hub after the torque pulse (coupled eq. 36)"


def _write_table(ctx: Context, table: Table) -> str:
    path = ctx.path("data", f"{table.name}.csv")
    write_csv(path, table.header, table.rows)
    return ctx.rel(path)


def _speed_grid(ctx: Context) -> np.ndarray:
    return np.linspace(0.0, max(ctx.config.cascade_speeds), ctx.config.speed_grid)


# --- tables and linear frequencies ----------------------------------------------------------
def tables(ctx: Context) -> StageResult:
    """Tables 1-2, the coefficients, linear frequencies (held and free hub), critical speeds."""
    from .plots import plot_linear_held_free

    cfg = ctx.config
    tabs = (
        table1(),
        table2(cfg.beam),
        coefficient_table(cfg.beam, cfg.modes),
        linear_table(cfg.beam, cfg.models, cfg.modes, cfg.speed_ratio),
    )
    files = [_write_table(ctx, t) for t in tabs]
    speed = _speed_grid(ctx)
    curves, linear, critical = {}, {}, {}
    for mode in cfg.modes:
        for name in cfg.models:
            m = hub_beam_model(name, mode, cfg.beam)
            for hub in ("held", "free"):
                curves[(name, mode, hub)] = linear_frequencies(
                    m, speed, hub=hub
                ).frequency_squared_ratio
            at = {
                hub: linear_frequencies(m, [cfg.speed_ratio], hub=hub).frequency_ratio[0]
                for hub in ("held", "free")
            }
            linear.setdefault(name, {})[str(mode)] = at
            critical.setdefault(name, {})[str(mode)] = critical_speed_ratio(m)
    ratios = {}
    for mode in cfg.modes:
        pm, kpm = linear["PM"][str(mode)]["held"], linear["KPM"][str(mode)]["held"]
        ratios[str(mode)] = None if not (pm and kpm) else kpm / pm
    rows = [[float(s)] + [float(curves[k][i]) for k in curves] for i, s in enumerate(speed)]
    header = ["speed_ratio"] + [f"freq_sq_ratio_{n}_mode{m}_{h}" for n, m, h in curves]
    write_csv(ctx.path("data", "linear_vs_speed.csv"), header, rows)
    stem = ctx.save_figure(
        plot_linear_held_free(speed, curves, cfg.modes), "extra_linear_held_free"
    )
    m1 = str(cfg.modes[0])
    kpm1 = linear["KPM"][m1]["held"]
    free_factor = (linear["PM"][m1]["free"] or math.nan) / (linear["PM"][m1]["held"] or math.nan)
    pct = 100.0 * ((kpm1 or math.nan) - 1.0)
    text = (
        f"At Omega = {cfg.speed_ratio:g}, mode {m1}, held hub: PM = KM = "
        f"{fmt(linear['PM'][m1]['held'])} (beta_7 = beta_9, so PM and KM share the linear "
        f"stiffening), KPM = {fmt(kpm1)}, i.e. {pct:.1f}% above the nonrotating "
        f"frequency and {fmt(ratios[m1])} times PM. The paper's 'about 65% higher' and "
        f"'{PAPER_KPM_RATIO:g} times the linear resonance frequency' "
        f"{'agree' if abs(kpm1 / PAPER_KPM_RATIO - 1) < 0.03 else 'differ'} "
        f"({100 * (kpm1 / PAPER_KPM_RATIO - 1):+.1f}%): KPM counts the centrifugal "
        f"stiffening twice. CM becomes statically unstable at Omega = "
        f"{fmt(critical['CM'][m1])}. With the hub free (Table 2's light hub) PM vibrates "
        f"{fmt(free_factor, 3)} times faster than with the speed held; that is the "
        f"frequency the cascades of Figs. 3-6 show."
    )
    fig = Figure(
        "extra_linear",
        None,
        "rotbeam addition: linear frequency versus speed, held versus free hub.",
        stem,
        f"{HELD} and {FREE}",
        text,
        ("data/linear_vs_speed.csv", files[3]),
    )
    numbers = {
        "linear_frequency_ratio": linear,
        "kpm_over_pm": ratios,
        "critical_speed_ratio": critical,
        "mass_definite_limit": {
            n: {str(m): hub_beam_model(n, m, cfg.beam).mass_definite_limit() for m in cfg.modes}
            for n in cfg.models
        },
    }
    return StageResult(
        "tables",
        "Tables 1-2, coefficients, linear frequencies",
        "ok",
        figures=(fig,),
        tables=tabs,
        numbers=numbers,
    )


# --- Figs. 7-9 --------------------------------------------------------------------------
def _simulated_amplitudes(
    ctx: Context, mode: int, speed: np.ndarray
) -> tuple[dict[str, np.ndarray], bool]:
    """Per model, the spin-up tip amplitude interpolated onto ``speed`` (0 if unavailable)."""
    table = ctx.shared.get("cascade_amplitude", {})
    out, found = {}, True
    for name in ctx.config.models:
        entry = table.get((name, mode))
        if entry is None:
            out[name], found = np.zeros_like(speed), False
            continue
        s, a = (np.asarray(x, dtype=float) for x in entry)
        ok = np.isfinite(a)
        out[name] = np.interp(speed, s[ok], a[ok]) if ok.sum() >= 1 else np.zeros_like(speed)
    return out, found


def speed_curves(ctx: Context) -> StageResult:
    """Figs. 7-9: nonlinear frequency versus speed at the simulated amplitudes (eq. 38)."""
    from ..plots.frequency import plot_frequency_vs_speed

    cfg = ctx.config
    speed = _speed_grid(ctx)
    figures, numbers, notes = [], {}, []
    for i, mode in enumerate(cfg.modes):
        ctx.step("speed", i, len(cfg.modes), f"mode {mode}")
        amps, simulated = _simulated_amplitudes(ctx, mode, speed)
        curves = frequency_vs_speed(cfg.models, mode, speed, amplitude=amps, beam=cfg.beam)
        header, cols = ["speed_ratio"], [speed]
        for name, res in curves.results.items():
            header += [f"amplitude_{name}", f"frequency_ratio_{name}", f"status_{name}"]
            cols += [
                curves.amplitude[name],
                res.frequency_ratio,
                np.array([STATUS[int(s)] for s in res.status]),
            ]
        rows = [
            [c[j].item() if hasattr(c[j], "item") else c[j] for c in cols]
            for j in range(speed.size)
        ]
        rows = [
            ["" if isinstance(x, float) and not math.isfinite(x) else x for x in r] for r in rows
        ]
        data = ctx.rel(
            write_csv(ctx.path("data", f"fig{6 + mode:02d}_speed_mode{mode}.csv"), header, rows)
        )
        source = "spin-up amplitudes" if simulated else "A = 0 (no simulations)"
        stem = ctx.save_figure(
            plot_frequency_vs_speed(
                curves,
                title=(
                    f"Mode {mode}: nonlinear frequency vs speed, held speed, amplitude from "
                    f"{source}"
                ),
            ),
            f"fig{6 + mode:02d}_speed_mode{mode}",
        )
        end = {n: float(r.frequency_ratio[-1]) for n, r in curves.results.items()}
        start = {n: float(r.frequency_ratio[0]) for n, r in curves.results.items()}
        rate = {n: end[n] - start[n] for n in end if n != "CM"}
        cm = curves.results.get("CM")
        cm_end = float(speed[np.flatnonzero(cm.ok)[-1]]) if cm is not None and cm.ok.any() else None
        steepest = max(rate, key=lambda n: rate[n] if math.isfinite(rate[n]) else -1e300)
        parts = []
        if cm is not None:
            parts.append(
                f"CM falls from {fmt(start['CM'])} and ends at Omega = "
                f"{fmt(cm_end, 3)} (critical speed "
                f"{fmt(critical_speed_ratio(hub_beam_model('CM', mode, cfg.beam)), 4)}"
                f"), as the paper says (static instability)"
            )
        rising = [n for n in rate if rate[n] > 0]
        parts.append(
            f"{', '.join(rising) or 'none'} rise with speed; the steepest is "
            f"{steepest} ({fmt(start[steepest])} -> {fmt(end[steepest])}), "
            f"{'as' if steepest == 'KPM' else 'unlike'} the paper (KPM)"
        )
        if mode > 1 and "PM" in rate and "KM" in rate:
            harder = rate["PM"] > rate["KM"]
            parts.append(
                f"PM rises {'faster' if harder else 'slower'} than KM "
                f"({fmt(rate['PM'], 3)} vs {fmt(rate['KM'], 3)} over the range), "
                f"{'as the paper reports' if harder else 'unlike the paper'}"
            )
        why = (
            "The frequencies are those of the held-speed eq. (38), at the tip amplitude "
            "each spin-up simulation produced (interpolated between the simulated speeds)."
            if simulated
            else "The spin-up simulations were not available, so the curves are evaluated at "
            "zero amplitude (the linear limit), not at simulated amplitudes as in the paper."
        )
        if not simulated:
            notes.append(f"Fig. {6 + mode}: amplitude 0 used (no spin-up simulations).")
        figures.append(
            Figure(
                f"fig{6 + mode:02d}",
                6 + mode,
                PAPER_CAPTIONS[6 + mode],
                stem,
                HELD,
                "; ".join(parts) + ". " + why,
                (data,),
            )
        )
        numbers[str(mode)] = {
            "frequency_at_max_speed": end,
            "cm_last_stable_speed": cm_end,
            "steepest": steepest,
            "amplitude_source": source,
        }
    return StageResult(
        "speed",
        "Nonlinear frequency versus speed (Figs. 7-9)",
        "ok",
        figures=tuple(figures),
        numbers=numbers,
        notes=tuple(notes),
    )


# --- Figs. 10-12 --------------------------------------------------------------------------
def _crossing(a: np.ndarray, f1: np.ndarray, f2: np.ndarray) -> float | None:
    """First amplitude > 0 where ``f1 - f2`` changes sign (linear interpolation)."""
    d = f1 - f2
    for j in range(1, d.size - 1):
        if np.isfinite(d[j]) and np.isfinite(d[j + 1]) and d[j] * d[j + 1] < 0:
            return float(a[j] - d[j] * (a[j + 1] - a[j]) / (d[j + 1] - d[j]))
    return None


def backbones(ctx: Context) -> StageResult:
    """Figs. 10-12: exact and approximate backbones at Omega = 1, and approximation errors."""
    from ..plots.frequency import plot_backbones
    from .plots import plot_approximation_errors

    cfg = ctx.config
    amps = np.linspace(0.0, cfg.amplitude_max, cfg.amplitude_points)
    methods = ("exact", *cfg.approximations)
    figures, trends, errors = [], {}, {}
    computed = {
        (n, mode): backbone(n, mode, cfg.speed_ratio, amps, methods=methods, beam=cfg.beam)
        for n in cfg.nonlinear_models
        for mode in cfg.modes
    }
    errs = [e for bb in computed.values() for e in backbone_errors(bb, cfg.approximations)]
    for i, mode in enumerate(cfg.modes):
        ctx.step("backbones", i, len(cfg.modes), f"mode {mode}")
        bbs = [computed[(n, mode)] for n in cfg.nonlinear_models]
        data = []
        for bb in bbs:
            path = ctx.path("data", f"fig{9 + mode:02d}_backbone_mode{mode}_{bb.model}.csv")
            data.append(ctx.rel(write_csv(path, bb.header(), bb.rows())))
            ex = bb.results["exact"]
            t = amplitude_trend(amps, ex.frequency_ratio)
            trends.setdefault(bb.model, {})[str(mode)] = t.as_dict()
            for m in cfg.approximations:
                errors[(bb.model, mode, m)] = bb.results[m].frequency_ratio / ex.frequency_ratio - 1
        stem = ctx.save_figure(plot_backbones(bbs), f"fig{9 + mode:02d}_backbone_mode{mode}")
        parts = []
        for bb in bbs:
            t = trends[bb.model][str(mode)]
            paper = PAPER_TRENDS.get((bb.model, mode))
            parts.append(
                f"{bb.model} {t['kind']} ({fmt(t['f0'])} at A = 0 to "
                f"{fmt(t['f_end'])} at A = {fmt(t['a_end'], 3)}; "
                f"{verdict(t['kind'], paper)})"
            )
        text = "Exact period integral: " + "; ".join(parts) + "."
        by = {bb.model: bb for bb in bbs}
        if mode == 1 and "PM" in by and "KM" in by:
            x = _crossing(
                amps,
                by["PM"].results["exact"].frequency_ratio,
                by["KM"].results["exact"].frequency_ratio,
            )
            text += (
                " PM and KM start from the same linear frequency (beta_7 = beta_9) "
                + (
                    f"and cross again at A = {fmt(x, 3)}"
                    if x is not None
                    else "and do not cross for A > 0"
                )
                + f"; the paper's crossing at A = {PAPER_PM_KM_CROSSING:g}, with PM "
                "lower below it, needs different linear frequencies, which its "
                "misprinted coefficients (errata E3) give."
            )
        worst = [
            e
            for e in errs
            if e["mode"] == mode and e["method"] == "ttm1" and e["max_relative_error"] is not None
        ]
        if worst:
            w = max(worst, key=lambda e: e["max_relative_error"])
            text += (
                f" The paper's first-order time transformation (ttm1, thin lines) is off "
                f"by up to {100 * w['max_relative_error']:.2g}% ({w['model']}, A = "
                f"{fmt(w['at_amplitude'], 3)}); the trends do not depend on it."
            )
        figures.append(
            Figure(
                f"fig{9 + mode:02d}",
                9 + mode,
                PAPER_CAPTIONS[9 + mode],
                stem,
                HELD,
                text,
                tuple(data),
            )
        )
    err_path = ctx.rel(
        write_csv(
            ctx.path("data", "approximation_errors.csv"),
            ["model", "mode", "method", "max_relative_error", "at_amplitude", "n_points"],
            [
                [
                    e["model"],
                    e["mode"],
                    e["method"],
                    "" if e["max_relative_error"] is None else e["max_relative_error"],
                    "" if e["at_amplitude"] is None else e["at_amplitude"],
                    e["n_points"],
                ]
                for e in errs
            ],
        )
    )
    stem = ctx.save_figure(
        plot_approximation_errors(amps, errors, cfg.modes), "extra_approximation_errors"
    )
    best = {
        m: max((e["max_relative_error"] or 0.0) for e in errs if e["method"] == m)
        for m in cfg.approximations
    }
    text = (
        "Largest relative error over models and modes for A <= "
        f"{cfg.amplitude_max:g}: "
        + ", ".join(f"{m} {100 * v:.2g}%" for m, v in best.items())
        + ". The paper used only the first-order time transformation (its ref. 14); rotbeam "
        "computes the exact period of eq. (38) from the energy integral, so the errors "
        "are measured, not estimated."
    )
    figures.append(
        Figure(
            "extra_errors",
            None,
            "rotbeam addition: error of the approximate "
            "backbones against the exact period integral.",
            stem,
            HELD,
            text,
            (err_path,),
        )
    )
    return StageResult(
        "backbones",
        "Backbones, exact and approximate (Figs. 10-12)",
        "ok",
        figures=tuple(figures),
        numbers={"amplitude_trend": trends, "approximation_errors": errs},
    )


# --- Figs. 13-15 --------------------------------------------------------------------------
def forced_response(ctx: Context) -> StageResult:
    """Figs. 13-15: harmonic balance + continuation at Omega = 1, with Floquet stability.

    The curves come from :func:`rotbeam.response.paper.paper_figure` (its documented force
    and frequency window); the comparison classifies each curve's bending from the
    point of largest amplitude and checks the HB backbone against the exact one.
    """
    try:
        from ..plots.response import plot_paper_figure
        from ..response.paper import paper_figure
    except ImportError as exc:
        return StageResult(
            "response",
            "Forced response (Figs. 13-15)",
            "missing",
            f"rotbeam.response is not available ({exc})",
        )
    from ..frequency.period import period_integral_frequency
    from ..io import write_netcdf

    cfg = ctx.config
    figures, numbers = [], {}
    for i, mode in enumerate(cfg.modes):
        ctx.step("response", i, len(cfg.modes), f"mode {mode}")
        fig_data = paper_figure(
            mode,
            models=cfg.nonlinear_models,
            speed_ratio=cfg.speed_ratio,
            damping=cfg.response_damping,
            harmonics=cfg.response_harmonics,
            beam=cfg.beam,
        )
        data, parts = [], []
        for name, c in fig_data.curves.items():
            base = f"fig{12 + mode:02d}_response_mode{mode}_{name}"
            if cfg.netcdf:
                data.append(ctx.rel(write_netcdf(ctx.path("data", f"{base}.nc"), c.to_dataset())))
            data.append(ctx.rel(c.to_csv(ctx.path("data", f"{base}.csv"))))
            hb = fig_data.backbones[name]
            data.append(ctx.rel(hb.to_csv(ctx.path("data", f"{base}_backbone_hb.csv"))))
            eq = c.equation
            lin = math.sqrt(eq.k1) if eq.k1 > 0 else math.nan
            j = int(np.nanargmax(c.amplitude)) if len(c) else 0
            w_top, a_top = (
                (float(c.frequency[j]), float(c.amplitude[j])) if len(c) else (math.nan, math.nan)
            )
            shift = w_top / lin - 1.0
            kind = (
                "hardening" if shift > 1e-3 else "softening" if shift < -1e-3 else "nearly constant"
            )
            ex = period_integral_frequency(eq.k1, eq.k3, eq.eps3, hb.amplitude).frequency_ratio
            both = np.isfinite(ex) & np.isfinite(hb.frequency)
            hb_err = (
                float(np.max(np.abs(hb.frequency[both] / ex[both] - 1))) if both.any() else None
            )
            unstable = int((~c.stable).sum())
            numbers.setdefault(name, {})[str(mode)] = {
                "status": c.status,
                "force": fig_data.force,
                "damping": fig_data.damping,
                "freq_range": list(fig_data.freq_range),
                "linear_frequency": lin,
                "top_frequency": w_top,
                "top_amplitude": a_top,
                "bending": kind,
                "hb_backbone_vs_exact_max_rel": hb_err,
                "unstable_points": unstable,
                "points": len(c),
                "folds": [f.as_dict() for f in c.folds],
            }
            paper = PAPER_RESPONSE_TRENDS.get((name, mode))
            parts.append(
                f"{name} bends {'right' if shift > 0 else 'left'} ({kind}: linear "
                f"{fmt(lin)}, A = {fmt(a_top, 3)} reached at w = {fmt(w_top)}; "
                f"{verdict(kind, paper)}; {len(c.folds)} fold(s), {unstable} of "
                f"{len(c)} points Floquet-unstable; HB backbone within "
                f"{fmt(None if hb_err is None else 100 * hb_err, 2)}% of the exact one"
                + (f"; status {c.status}: {c.message}" if c.status != "ok" else "")
                + ")"
            )
        stem = ctx.save_figure(
            plot_paper_figure(fig_data), f"fig{12 + mode:02d}_response_mode{mode}"
        )
        kpm = fig_data.curves.get("KPM")
        text = "; ".join(parts) + "."
        if mode == 1 and kpm is not None and kpm.equation.k1 > 0:
            r = math.sqrt(kpm.equation.k1)
            text += (
                f" The KPM backbone starts at {fmt(r)} times the nonrotating frequency "
                f"(the paper: {PAPER_KPM_RATIO:g})."
            )
        text += (
            f" Harmonic balance (H = {cfg.response_harmonics}) with arc-length "
            f"continuation of eq. (40), F = {fmt(fig_data.force, 3)}, damping ratio "
            f"{cfg.response_damping:g} (the paper's equation is undamped); stability "
            "from Floquet multipliers, which the paper does not compute."
        )
        figures.append(
            Figure(
                f"fig{12 + mode:02d}",
                12 + mode,
                PAPER_CAPTIONS[12 + mode],
                stem,
                HELD,
                text,
                tuple(data),
            )
        )
    return StageResult(
        "response",
        "Forced response and stability (Figs. 13-15)",
        "ok",
        figures=tuple(figures),
        numbers=numbers,
    )


# --- errata ------------------------------------------------------------------------------
def _errata_markdown() -> Path | None:
    """The errata table shipped with the package (docs/errata.md includes the same file)."""
    p = Path(__file__).resolve().parents[1] / "data" / "errata.md"
    return p if p.is_file() else None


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
        return tuple(c.strip().replace("`", "") for c in ln.strip("|").split("|"))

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
            _write_table(ctx, t)
            tabs.append(t)
    else:
        notes.append(
            "docs/errata.md is not part of this installation; see the "
            "documentation site or the source repository."
        )
    numbers = {}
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
