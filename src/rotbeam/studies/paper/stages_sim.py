"""Stages built on time simulations: the spin-up cascades (Figs. 3-6) and the reference.

The cascades are free-hub results (the hub runs free after the torque pulse, eq. 36),
so their frequencies are the coupled ones, not those of the held-speed reduction used
by Figs. 7-15. Their tip amplitudes feed Figs. 7-9.
"""

from __future__ import annotations

import csv
import hashlib
import importlib.util
import json
import logging
import math
from pathlib import Path

import numpy as np

from ...io import write_csv, write_netcdf
from ...plots.style import line_key
from .captions import PAPER_CAPTIONS
from .findings import cascade_finding, cascade_peaks_finding, reference_finding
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


def _describe(cas, name: str, beam) -> tuple[str, dict]:
    """The comparison sentence for one model's cascade (mode ``cas.mode``)."""
    from ...models.linear import critical_speed_ratio
    from ...models.single import hub_beam_model

    i = cas.index(name)
    return cascade_finding(
        model=name,
        speed=cas.speed_ratio,
        status=cas.status[i],
        peak_frequency=cas.peak_frequency_ratio[i],
        peak_amplitude=cas.peak_amplitude[i],
        free_linear=np.sqrt(np.abs(cas.free_frequency_squared_ratio[i]))
        * (cas.free_frequency_squared_ratio[i] > 0),
        held_linear=np.sqrt(np.abs(cas.held_frequency_squared_ratio[i]))
        * (cas.held_frequency_squared_ratio[i] > 0),
        critical_speed=critical_speed_ratio(hub_beam_model(name, cas.mode, beam)),
    )


def cascades(ctx: Context) -> StageResult:
    """Figs. 3-6: spin-up to each preset speed, FFT after the pulse, cascaded spectra."""
    title = "Spin-up simulations and cascades (Figs. 3-6)"
    try:
        from ...plots.cascade import waterfall
        from ...simulation.cascade import cascade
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
    duration = cfg.cascade_duration()
    figures: list[Figure] = []
    numbers: dict[str, dict] = {}
    amplitudes: dict[tuple[str, int], tuple] = {}
    cascades_: dict[int, object] = {}
    for k, mode in enumerate(cfg.modes):

        def prog(done: int, total: int, mode: int = mode) -> None:
            ctx.step("cascades", done, total, f"mode {mode} spin-ups")

        cas = cascade(
            cfg.models,
            mode,
            cfg.cascade_speeds,
            beam=cfg.beam,
            duration=duration,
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
            text, nums = _describe(cas, name, cfg.beam)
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
    text = cascade_peaks_finding(
        [
            numbers[n][str(m)].get("max_deviation_from_free_linear")
            for n in numbers
            for m in numbers[n]
        ]
    )
    figures.append(
        Figure(
            "extra_cascade_peaks",
            None,
            "Spin-up peak frequencies per mode against the free-hub and held-hub linear "
            f"frequencies. Markers and lines: {line_key(cfg.models)}; free hub thick, held "
            "hub thin; a red cross marks a run that diverged.",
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
            "duration_s": duration,
            "duration_periods_of_mode": [cfg.cascade_periods, min(cfg.modes)],
            "speed_ratios": list(cfg.cascade_speeds),
        },
    )


_DATA = Path(__file__).resolve().parents[2] / "data"
ADJUDICATION_TABLE = _DATA / "adjudication_table2.csv"
"""The full ``rotbeam adjudicate`` grid for Table 2, shipped with rotbeam."""
ADJUDICATION_PROVENANCE = _DATA / "adjudication_table2.json"
"""What produced :data:`ADJUDICATION_TABLE` (written by ``rotbeam adjudicate``)."""

LIVE_POINT = (1, 1.0, 0.1)
"""(mode, speed ratio, tip amplitude) of the point a full run recomputes with Exudyn."""


def adjudication_rows(path: Path = ADJUDICATION_TABLE) -> list[dict]:
    """The rows of an ``adjudication.csv``: numbers as floats (NaN for empty), mode as int."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d: dict = {}
        for k, x in r.items():
            if k == "reference_status":
                d[k] = x
            else:
                d[k] = float(x) if x not in ("", "nan") else math.nan
        d["mode"] = int(d["mode"])
        out.append(d)
    return out


def adjudication_provenance(
    table: Path = ADJUDICATION_TABLE, meta: Path = ADJUDICATION_PROVENANCE
) -> dict:
    """The provenance of the shipped table, with ``digest_matches``: the CSV is the one
    the metadata describes (its SHA-256)."""
    try:
        info = json.loads(meta.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        info = {"command": "unknown", "rotbeam_version": "unknown"}
    digest = hashlib.sha256(table.read_bytes()).hexdigest()
    info["digest_matches"] = info.get("csv_sha256") == digest
    info["table"] = "rotbeam/data/" + table.name
    return info


def _live_check(ctx: Context, rows: list[dict]) -> tuple[str, dict]:
    """One reference point recomputed in this installation, against the shipped table."""
    from ...reference import ReferenceOptions, reference_frequency

    mode, speed, amp = LIVE_POINT
    row = next(
        r
        for r in rows
        if r["mode"] == mode and r["speed_ratio"] == speed and r["tip_amplitude"] == amp
    )
    res = reference_frequency(mode, speed, amp, options=ReferenceOptions(), beam=ctx.config.beam)
    if res.status not in ("ok", "mixed"):
        return (
            f"A live check of one point (mode {mode}, Omega = {speed:g}, A = {amp:g}) did "
            f"not finish: {res.status} ({res.message}).",
            {"live_status": res.status},
        )
    diff = res.frequency_ratio / row["reference"] - 1.0
    return (
        f"Computed in this run for mode {mode}, Omega = {speed:g}, A = {amp:g}: "
        f"{res.frequency_ratio:.6f} against {row['reference']:.6f} in the shipped table "
        f"({100 * diff:+.3f} %).",
        {
            "live_point": {"mode": mode, "speed_ratio": speed, "tip_amplitude": amp},
            "live_frequency_ratio": res.frequency_ratio,
            "live_relative_difference": diff,
        },
    )


MIXED_NOTE = (
    "Reference status 'mixed': the exact beam's record contains other modes besides the "
    "one excited (the nonlinear Coriolis and inertia terms couple them; reference_mixing "
    "is their RMS share); its frequency comes from a harmonic fit that separates those "
    "lines and is usable, but less certain than an 'ok' point."
)


def reference(ctx: Context) -> StageResult:
    """Adjudication against the geometrically exact reference (extra ``rotbeam[reference]``).

    The full grid takes minutes (``rotbeam adjudicate``), more than this run's budget;
    its result for Table 2 ships with rotbeam with the version and command that
    produced it (:data:`ADJUDICATION_PROVENANCE`) and is reported as such. With Exudyn
    installed and a full (not ``--quick``) run, one point is recomputed live.
    """
    from ...blade.beam import TABLE2
    from ...plots.adjudicate import error_figure_from_rows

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
    rows = adjudication_rows()
    prov = adjudication_provenance()
    n = int(prov.get("options", {}).get("n_modes", 6))
    elements = prov.get("options", {}).get("elements", "?")
    models = tuple(m for m in ("CM", "PM", "KM", "KPM") if f"{m}_1" in rows[0])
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
                    else round(100 * r[f"{m}_{k}_error"], 3) + 0.0
                )
                for m in models
                for k in (1, n)
            ),
        )
        for r in rows
    )
    shipped = (
        f"shipped table {prov['table']}, written by rotbeam {prov.get('rotbeam_version')} "
        f"with `{prov.get('command')}` ({elements} elements"
        + (f", {prov['created_utc']}" if "created_utc" in prov else "")
        + ")"
    )
    table = Table(
        "adjudication",
        f"Frequency error (%) against the exact ANCF beam, held hub speed ({shipped})",
        header,
        table_rows,
    )
    ctx.write_table(table)  # data/adjudication.csv
    text, numbers = reference_finding(rows, n)
    numbers["source"] = shipped
    numbers["provenance"] = prov
    notes = [f"Every number of this section except the live point below comes from the {shipped}."]
    if not prov["digest_matches"]:
        notes.append(
            "The shipped table's SHA-256 does not match its provenance file: it was "
            "edited after `rotbeam adjudicate` wrote it."
        )
    if any(r["reference_status"] == "mixed" for r in rows):
        notes.append(MIXED_NOTE)
    installed = importlib.util.find_spec("exudyn") is not None
    computed = (
        "none (a quick run recomputes no point)"
        if ctx.config.quick
        else "none (Exudyn, the exact-beam reference, is not installed)"
    )
    if installed and not ctx.config.quick:
        live, nums = _live_check(ctx, rows)
        notes.append(live)
        numbers.update(nums)
        computed = "one point (mode {}, Omega = {:g}, A = {:g})".format(*LIVE_POINT)
    else:
        notes.append(
            "No point recomputed live: a quick run recomputes none (run without --quick)."
            if ctx.config.quick
            else "No point recomputed live: Exudyn, the exact-beam reference, is not "
            "installed (`pip install 'rotbeam[reference]'`)."
        )
    numbers["computed_in_this_run"] = computed
    source = f"{shipped}; computed in this run: {computed}"
    if ctx.config.quick:  # the 3 x 3 panel figure costs seconds of rendering
        notes.insert(0, text)
        return StageResult(
            "reference",
            title,
            "ok",
            tables=(table,),
            numbers=numbers,
            notes=tuple(notes),
            source=source,
        )
    plot_rows = [{**r, **{f"{m}_N": r[f"{m}_{n}"] for m in models}} for r in rows]
    fig = error_figure_from_rows(
        plot_rows,
        modes=sorted({r["mode"] for r in rows}),
        speed_ratios=sorted({r["speed_ratio"] for r in rows}),
        n_modes=n,
        models=models,
    )
    stem = ctx.save_figure(fig, "adjudication_error")
    figure = Figure(
        "extra_adjudication",
        None,
        "Frequency error of each shortening model against the geometrically exact beam; "
        + line_key(models)
        + f"; thin with open markers: single mode (eq. 38), thick with filled markers: {n} modes.",
        stem,
        "held hub speed (eq. 38)",
        text,
        ("data/adjudication.csv",),
    )
    return StageResult(
        "reference",
        title,
        "ok",
        figures=(figure,),
        tables=(table,),
        numbers=numbers,
        notes=tuple(notes),
        source=source,
    )
