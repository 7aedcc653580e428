"""Stages that need no time simulation: tables and Figs. 7-15.

Each stage writes CSV/NetCDF data and PNG+SVG figures under the output folder and
phrases its comparison with the paper from the numbers it computed.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ...frequency.curves import backbone, backbone_errors, frequency_vs_speed
from ...io import write_csv
from ...models.linear import critical_speed_ratio, linear_frequencies
from ...models.single import hub_beam_model
from ...plots.style import line_key, marker_key
from ..report import amplitude_trend, classify, fmt, verdict
from .captions import PAPER_CAPTIONS, PAPER_KPM_RATIO, PAPER_RESPONSE_TRENDS, PAPER_TRENDS
from .findings import approximation_finding, linear_finding, pm_km_backbone_finding, speed_finding
from .stage import Context, Figure, StageResult
from .tables import coefficient_table, linear_table, table1, table2

__all__ = ["backbones", "forced_response", "speed_curves", "tables"]

log = logging.getLogger(__name__)

HELD = "held hub speed (constant-speed reduction, eqs. 37-39)"
FREE = "free hub after the torque pulse (coupled eq. 36)"


def _speed_grid(ctx: Context) -> np.ndarray:
    # rounded: the grid's values are what the CSV files print (0.4, not 0.4000000000000001)
    return np.round(np.linspace(0.0, max(ctx.config.cascade_speeds), ctx.config.speed_grid), 12)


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
    files = [ctx.write_table(t) for t in tabs]
    speed = _speed_grid(ctx)
    curves: dict = {}
    linear: dict[str, dict[str, dict[str, float | None]]] = {}
    critical: dict[str, dict[str, float | None]] = {}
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
    eps1 = {n: hub_beam_model(n, cfg.modes[0], cfg.beam).constant_speed().eps1 for n in cfg.models}
    text = linear_finding(
        speed_ratio=cfg.speed_ratio,
        mode=cfg.modes[0],
        held={n: linear[n][m1]["held"] for n in cfg.models},
        free={n: linear[n][m1]["free"] for n in cfg.models},
        eps1=eps1,
        critical={n: critical[n][m1] for n in cfg.models},
    )
    fig = Figure(
        "extra_linear",
        None,
        f"Linear frequency versus speed, held versus free hub. Lines: {line_key(cfg.models)}; "
        "free hub thick, held hub thin.",
        stem,
        f"{HELD} and {FREE}",
        text,
        ("data/linear_vs_speed.csv", files[3]),
    )
    numbers = {
        "linear_frequency_ratio": linear,
        "kpm_over_pm": ratios,
        "critical_speed_ratio": critical,
        "eps1": {n: float(v) for n, v in eps1.items()},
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
    from ...plots.frequency import plot_frequency_vs_speed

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
                np.array([str(s) for s in res.status]),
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
        cm_model = hub_beam_model("CM", mode, cfg.beam) if "CM" in curves.results else None
        sentence, found = speed_finding(
            mode=mode,
            speed=speed,
            frequency={n: r.frequency_ratio for n, r in curves.results.items()},
            cm_critical=critical_speed_ratio(cm_model) if cm_model is not None else None,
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
                f"{PAPER_CAPTIONS[6 + mode]} Lines: {line_key(curves.results)}.",
                stem,
                HELD,
                sentence + " " + why,
                (data,),
            )
        )
        numbers[str(mode)] = {**found, "amplitude_source": source}
    return StageResult(
        "speed",
        "Nonlinear frequency versus speed (Figs. 7-9)",
        "ok",
        figures=tuple(figures),
        numbers=numbers,
        notes=tuple(notes),
    )


# --- Figs. 10-12 --------------------------------------------------------------------------
def backbones(ctx: Context) -> StageResult:
    """Figs. 10-12: exact and approximate backbones at Omega = 1, and approximation errors."""
    from ...plots.frequency import plot_backbones
    from .plots import plot_approximation_errors

    cfg = ctx.config
    amps = np.linspace(0.0, cfg.amplitude_max, cfg.amplitude_points)
    methods = ("exact", *cfg.approximations)
    figures: list[Figure] = []
    trends: dict[str, dict[str, dict]] = {}
    errors: dict[tuple[str, int, str], np.ndarray] = {}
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
            trend = amplitude_trend(amps, ex.frequency_ratio)
            trends.setdefault(bb.model, {})[str(mode)] = trend.as_dict()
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
            text += pm_km_backbone_finding(
                amps,
                by["PM"].results["exact"].frequency_ratio,
                by["KM"].results["exact"].frequency_ratio,
            )
        worst = [
            e
            for e in errs
            if e["mode"] == mode and e["method"] == "ttm1" and e["max_relative_error"] is not None
        ]
        if worst:
            w = max(worst, key=lambda e: e["max_relative_error"])
            text += approximation_finding(
                w["max_relative_error"],
                w["model"],
                w["at_amplitude"],
                {
                    bb.model: (
                        trends[bb.model][str(mode)]["kind"],
                        amplitude_trend(amps, bb.results["ttm1"].frequency_ratio).kind,
                    )
                    for bb in bbs
                    if "ttm1" in bb.results
                },
            )
        figures.append(
            Figure(
                f"fig{9 + mode:02d}",
                9 + mode,
                f"{PAPER_CAPTIONS[9 + mode]} Lines: {line_key(cfg.nonlinear_models)}, "
                "exact period integral thick, approximations thin with markers "
                f"({marker_key(cfg.approximations)}).",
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
            "Error of the approximate backbones against the exact period integral. Lines: "
            f"{line_key(cfg.nonlinear_models)}; markers: {marker_key(cfg.approximations)}.",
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

    The curves come from :func:`~rotbeam.studies.paper.forced_figures.paper_figure` (its
    documented force and frequency window); the comparison classifies each curve's bending from the
    point of largest amplitude and checks the HB backbone against the exact one.
    """
    try:
        from .forced_figures import paper_figure
        from .plots import plot_paper_figure
    except ImportError as exc:
        return StageResult(
            "response",
            "Forced response (Figs. 13-15)",
            "missing",
            f"rotbeam.response is not available ({exc})",
        )
    from ...frequency.period import period_integral_frequency
    from ...io import write_netcdf

    cfg = ctx.config
    figures: list[Figure] = []
    numbers: dict[str, dict] = {}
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
            assert eq is not None  # Figs. 13-15 solve eq. (40), a single-mode equation
            lin = math.sqrt(eq.k1) if eq.k1 > 0 else math.nan
            j = int(np.nanargmax(c.amplitude)) if len(c) else 0
            w_top, a_top = (
                (float(c.frequency[j]), float(c.amplitude[j])) if len(c) else (math.nan, math.nan)
            )
            shift = w_top / lin - 1.0
            kind = classify(shift, a_top)  # from the linear frequency at zero amplitude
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
        if mode == 1 and kpm is not None and kpm.equation is not None and kpm.equation.k1 > 0:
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
                f"{PAPER_CAPTIONS[12 + mode]} Lines: {line_key(fig_data.curves)}; "
                "Floquet-unstable parts thin and faded, folds as circles, HB backbones grey.",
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
