"""Stages built on time simulations: the spin-up cascades (Figs. 3-6) and the reference.

The cascades are free-hub results (the hub runs free after the torque pulse, eq. 36),
so their frequencies are the coupled ones, not those of the held-speed reduction used
by Figs. 7-15 (PAPER-NOTES, "free hub"). Their tip amplitudes feed Figs. 7-9.
"""

from __future__ import annotations

import csv
import importlib.util
import logging
import math
from pathlib import Path

import numpy as np

from ..io import write_csv, write_netcdf
from .captions import PAPER_CAPTIONS
from .compare import fmt
from .stage import Context, Figure, StageResult
from .tables import Table

__all__ = ["cascades", "reference"]

log = logging.getLogger(__name__)

FREE = "free hub after the torque pulse (coupled eq. 36)"


def _cascade_rows(cas) -> tuple[list[str], list[list]]:
    header = [
        "model",
        "speed_ratio",
        "status",
        "peak_frequency_ratio",
        "peak_amplitude",
        "free_hub_linear_ratio",
        "held_hub_linear_ratio",
        "final_speed_ratio",
        "energy_drift",
        "angular_momentum_drift",
    ]
    rows = []
    for i, name in enumerate(cas.models):
        for j, s in enumerate(cas.speed_ratio):
            fr, hr = cas.free_frequency_squared_ratio[i, j], cas.held_frequency_squared_ratio[i, j]
            rows.append(
                [
                    name,
                    float(s),
                    str(cas.status[i, j]),
                    float(cas.peak_frequency_ratio[i, j]),
                    float(cas.peak_amplitude[i, j]),
                    math.sqrt(fr) if fr > 0 else "",
                    math.sqrt(hr) if hr > 0 else "",
                    float(cas.final_speed_ratio[i, j]),
                    float(cas.energy_drift[i, j]),
                    float(cas.angular_momentum_drift[i, j]),
                ]
            )
    return header, rows


def _describe(cas, name: str) -> tuple[str, dict]:
    """The comparison sentence for one model's cascade (mode ``cas.mode``)."""
    i = cas.index(name)
    ok = cas.status[i] == "ok"
    s, f, a = cas.speed_ratio, cas.peak_frequency_ratio[i], cas.peak_amplitude[i]
    free = np.sqrt(np.abs(cas.free_frequency_squared_ratio[i]))
    held = np.sqrt(np.abs(cas.held_frequency_squared_ratio[i]))
    nums = {"stable_runs": int(ok.sum()), "runs": int(ok.size)}
    if ok.sum() < 2:
        return (
            f"Only {int(ok.sum())} of {ok.size} runs stayed bounded; no trend to compare.",
            nums,
        )
    fi, fe, ai, ae = f[ok][0], f[ok][-1], a[ok][0], a[ok][-1]
    lin = ok & (free > 0) & (held > 0)  # CM exactly at its critical speed has none
    dev = float(np.max(np.abs(f[lin] / free[lin] - 1.0))) if lin.any() else math.nan
    ratio = float(np.median(f[lin] / held[lin])) if lin.any() else math.nan
    rising = fe > fi
    nums.update(
        first_speed=float(s[ok][0]),
        last_stable_speed=float(s[ok][-1]),
        frequency_first=float(fi),
        frequency_last=float(fe),
        amplitude_first=float(ai),
        amplitude_last=float(ae),
        max_deviation_from_free_linear=dev,
        median_ratio_to_held=ratio,
    )
    expect = "falls" if name == "CM" else "rises"
    got = "rises" if rising else "falls"
    text = (
        f"The vibration frequency {got} with speed ({fmt(fi)} omega_n at Omega = "
        f"{fmt(s[ok][0], 3)} to {fmt(fe)} at {fmt(s[ok][-1], 3)}); the paper: it "
        f"{expect} ({'agrees' if got == expect else 'differs'}). The spectral amplitude "
        f"goes from {fmt(ai, 3)} to {fmt(ae, 3)} ({'down' if ae < ai else 'up'}; the "
        f"paper reports {'an increase' if name == 'CM' else 'a decrease'}: "
        f"{'agrees' if (ae > ai) == (name == 'CM') else 'differs'}; the amplitude depends "
        "on the torque pulse, which the paper does not give: rotbeam uses a sin^2 pulse)."
    )
    if (~ok).any():
        bad = s[~ok]
        text += (
            f" {int((~ok).sum())} run(s) diverged (Omega >= {fmt(bad.min(), 3)}): static "
            "instability beyond the critical speed."
        )
    text += (
        f" The peaks match the free-hub linear frequency to {100 * dev:.2g}% and are "
        f"about {fmt(ratio, 3)} times the held-speed frequency of eq. (37): these "
        "cascades show the coupled frequency of a hub left free after the pulse."
    )
    return text, nums


def cascades(ctx: Context) -> StageResult:
    """Figs. 3-6: spin-up to each preset speed, FFT after the pulse, cascaded spectra."""
    title = "Spin-up simulations and cascades (Figs. 3-6)"
    try:
        from ..cascade import cascade
        from ..plots.cascade import waterfall
    except ImportError as exc:
        return StageResult(
            "cascades",
            title,
            "missing",
            f"the spin-up cascades are not available ({exc}); Figs. 3-6 are "
            "missing and Figs. 7-9 use zero amplitude",
        )
    from .plots import plot_cascade_peaks

    cfg = ctx.config
    figures, numbers, amplitudes, cascades_ = [], {}, {}, {}
    for k, mode in enumerate(cfg.modes):

        def prog(done: int, total: int, mode: int = mode) -> None:
            ctx.step("cascades", done, total, f"mode {mode} spin-ups")

        cas = cascade(
            cfg.models,
            mode,
            cfg.cascade_speeds,
            beam=cfg.beam,
            duration=cfg.cascade_duration,
            progress=prog,
        )
        cascades_[mode] = cas
        header, rows = _cascade_rows(cas)
        data = [ctx.rel(write_csv(ctx.path("data", f"cascade_mode{mode}.csv"), header, rows))]
        if cfg.netcdf:
            data.append(
                ctx.rel(write_netcdf(ctx.path("data", f"cascade_mode{mode}.nc"), cas.to_dataset()))
            )
        for i, name in enumerate(cas.models):
            amp = np.where(cas.status[i] == "ok", cas.peak_amplitude[i], np.nan)
            amplitudes[(name, mode)] = (cas.speed_ratio, amp)
            text, nums = _describe(cas, name)
            numbers.setdefault(name, {})[str(mode)] = nums
            if k == 0:  # the paper's Figs. 3-6: one per model, first mode
                number = {"CM": 3, "PM": 4, "KM": 5, "KPM": 6}.get(name)
                if number is None:
                    continue
                stem = ctx.save_figure(waterfall(cas, name), f"fig{number:02d}_cascade_{name}")
                figures.append(
                    Figure(
                        f"fig{number:02d}",
                        number,
                        PAPER_CAPTIONS[number],
                        stem,
                        FREE,
                        f"Mode {mode}. " + text,
                        tuple(data),
                    )
                )
    ctx.shared["cascade_amplitude"] = amplitudes
    stem = ctx.save_figure(plot_cascade_peaks(cascades_), "extra_cascade_peaks")
    checks = [
        numbers[n][str(m)].get("max_deviation_from_free_linear")
        for n in numbers
        for m in numbers[n]
    ]
    checks = [c for c in checks if c is not None and math.isfinite(c)]
    text = (
        "Peak frequencies of all spin-up runs (markers) against the two linearisations: "
        "free hub (dashed, coupled eq. 36) and held hub (dotted, eq. 37). The largest "
        f"deviation from the free-hub line is {100 * max(checks):.2g}% "
        "(spectral resolution and nonlinearity), so the simulations confirm that the "
        "paper's cascades show the coupled frequency."
        if checks
        else "No bounded spin-up run to compare."
    )
    figures.append(
        Figure(
            "extra_cascade_peaks",
            None,
            "rotbeam addition: spin-up peak "
            "frequencies for modes 1-3 against the free-hub and held-hub linear "
            "frequencies.",
            stem,
            FREE,
            text,
            tuple(f"data/cascade_mode{m}.csv" for m in cfg.modes),
        )
    )
    return StageResult(
        "cascades",
        title,
        "ok",
        figures=tuple(figures),
        numbers={
            "spin_up": numbers,
            "duration_s": cfg.cascade_duration,
            "speed_ratios": list(cfg.cascade_speeds),
        },
    )


_ADJUDICATION = Path(__file__).resolve().parents[1] / "data" / "adjudication_table2.csv"
"""The full ``rotbeam adjudicate`` grid for Table 2 (16 elements; see docs/reference.md)."""


def _adjudication_rows() -> list[dict]:
    with open(_ADJUDICATION, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d: dict = {k: (float(x) if k not in ("reference_status",) else x) for k, x in r.items()}
        d["mode"] = int(d["mode"])
        out.append(d)
    return out


def _live_check(ctx: Context, rows: list[dict]) -> tuple[str, dict]:
    """One reference point recomputed in this installation, against the shipped table."""
    from ..reference import ReferenceOptions, reference_frequency

    row = next(
        r
        for r in rows
        if r["mode"] == 1 and r["speed_ratio"] == 1.0 and r["mode1_amplitude"] == 0.1
    )
    res = reference_frequency(1, 1.0, 0.1, options=ReferenceOptions(), beam=ctx.config.beam)
    if res.status not in ("ok", "mixed"):
        return (
            f"A live check of one point (mode 1, Omega = 1, A = 0.1) did not finish: "
            f"{res.status} ({res.message}).",
            {"live_status": res.status},
        )
    diff = res.frequency_ratio / row["reference"] - 1.0
    return (
        f"Recomputed here for mode 1, Omega = 1, A = 0.1: {res.frequency_ratio:.6f} "
        f"against {row['reference']:.6f} in the table ({100 * diff:+.3f} %).",
        {"live_frequency_ratio": res.frequency_ratio, "live_relative_difference": diff},
    )


def reference(ctx: Context) -> StageResult:
    """Adjudication against the geometrically exact reference (extra ``rotbeam[reference]``).

    The full grid takes minutes (``rotbeam adjudicate``), more than this run's budget;
    its result for Table 2 ships with rotbeam and is reported here, labelled as such.
    With Exudyn installed and a full (not ``--quick``) run, one point is recomputed live.
    """
    from types import SimpleNamespace

    from ..plots.adjudicate import error_figure
    from ..properties import TABLE2

    title = "Geometrically exact reference (adjudication)"
    if ctx.config.beam != TABLE2:
        return StageResult(
            "reference",
            title,
            "missing",
            "the shipped adjudication is for Table 2; for this beam run "
            "`rotbeam adjudicate --beam FILE --out DIR` (needs "
            "`pip install 'rotbeam[reference]'`)",
        )
    rows = _adjudication_rows()
    models = ("CM", "PM", "KM", "KPM")
    n = 6
    header = (
        "mode",
        "speed_ratio",
        "tip_amplitude",
        "reference",
        "reference_status",
        *(f"{m}_{k}_error_percent" for m in models for k in (1, n)),
    )
    table_rows = tuple(
        (
            r["mode"],
            r["speed_ratio"],
            r["tip_amplitude"],
            r["reference"],
            r["reference_status"],
            *(
                (
                    ""
                    if not math.isfinite(r[f"{m}_{k}_error"])
                    else round(100 * r[f"{m}_{k}_error"], 3)
                )
                for m in models
                for k in (1, n)
            ),
        )
        for r in rows
    )
    table = Table(
        "adjudication",
        "Frequency error (%) against the exact ANCF beam, held hub "
        "speed (shipped result of `rotbeam adjudicate`, 16 elements)",
        header,
        table_rows,
    )
    write_csv(ctx.path("data", "adjudication.csv"), table.header, table.rows)
    # Mean |error| where the model has a value, per model and basis size.
    means = {}
    for m in models:
        for k in (1, n):
            vals = [
                abs(r[f"{m}_{k}_error"])
                for r in rows
                if math.isfinite(r[f"{m}_{k}_error"]) and r["speed_ratio"] > 0
            ]
            means[f"{m}_{k}"] = (100 * float(np.mean(vals))) if vals else None
    ranked = sorted((v, key) for key, v in means.items() if v is not None)
    best = ranked[0][1].replace("_", " with ") + " modes"
    soft = all(
        r["reference"] <= p["reference"] + 1e-9
        for r, p in zip(rows[1:], rows)
        if r["mode"] == p["mode"] and r["speed_ratio"] == p["speed_ratio"] and r["speed_ratio"] > 0
    )
    text = (
        f"At speed ratios 1 and 2 the exact beam {'softens' if soft else 'does not soften'} "
        f"with amplitude in every mode; the closest model is {best} "
        f"(mean |error| {ranked[0][0]:.2f} %), PM with {n} modes {means[f'PM_{n}']:.2f} %, "
        f"single-mode PM {means['PM_1']:.2f} %, single-mode KM {means['KM_1']:.2f} %, KPM "
        f"{means['KPM_1']:.0f} %; CM is statically unstable there while the exact beam is "
        "not. This contradicts the paper's conclusion that PM is right and KM's softening "
        "unphysical: the inextensibility constraint in the kinetic energy (KM) is what the "
        "exact beam obeys."
    )
    numbers = {
        "mean_abs_error_percent": means,
        "reference_softens": soft,
        "source": "shipped adjudication table (rotbeam adjudicate, 16 elements)",
    }
    notes = [
        "Shipped result: `rotbeam adjudicate --out DIR` recomputes the whole grid "
        "(about 2 minutes on two cores)."
    ]
    if importlib.util.find_spec("exudyn") is not None and not ctx.config.quick:
        live, nums = _live_check(ctx, rows)
        notes.append(live)
        numbers.update(nums)
    else:
        notes.append(
            "Exudyn not installed or quick run: no point recomputed live "
            "(`pip install 'rotbeam[reference]'`)."
        )
    if ctx.config.quick:  # the 3 x 3 panel figure costs seconds of rendering
        notes.insert(0, text)
        return StageResult(
            "reference", title, "ok", tables=(table,), numbers=numbers, notes=tuple(notes)
        )
    opts = SimpleNamespace(modes=(1, 2, 3), speed_ratios=(0.0, 1.0, 2.0), n_modes=n, models=models)
    plot_rows = [{**r, **{f"{m}_N": r[f"{m}_{n}"] for m in models}} for r in rows]
    stem = ctx.save_figure(
        error_figure(SimpleNamespace(options=opts, rows=plot_rows)), "adjudication_error"
    )
    fig = Figure(
        "extra_adjudication",
        None,
        "rotbeam addition: frequency error of each "
        "shortening model against the geometrically exact beam",
        stem,
        "held hub speed (eq. 38)",
        text,
        ("data/adjudication.csv",),
    )
    return StageResult(
        "reference",
        title,
        "ok",
        figures=(fig,),
        tables=(table,),
        numbers=numbers,
        notes=tuple(notes),
    )
