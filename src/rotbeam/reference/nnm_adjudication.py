r"""The adjudication rebuilt on nonlinear normal modes.

Same grid and table as :func:`rotbeam.reference.adjudicate.adjudicate`, with two changes that
remove the modal mixing of the single-shape release:

* the exact beam starts on the KM NNM at that amplitude (shape and velocity at its
  turning point, :func:`rotbeam.reference.initial.nnm_start`), and
* each N-mode model's value is its own NNM frequency at that amplitude (harmonic
  balance, :func:`rotbeam.nnm.nnm_backbone`), not a timed release from one shape.

The single-mode columns stay eq. (38)'s energy integral. Each row also says why a
reference is still flagged ``mixed`` (``reference_note``), from the row's numbers: the
half-period spread and the other lines' RMS of the record, the share of constant and
even harmonics in the KM NNM (an asymmetric orbit has unequal half periods), and the
internal resonances (branch points) the KM NNM passes below that amplitude.
"""

from __future__ import annotations

import csv
import logging
import math
import time
from pathlib import Path

import numpy as np

from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..modes.cantilever import cantilever_mode
from ..modes.continuum import continuum_inplane_frequency_ratios
from .adjudicate import Adjudication, AdjudicationOptions, run_grid
from .free_vibration import single_mode_free_vibration

__all__ = [
    "NNM_COLUMNS",
    "NNM_PROVENANCE",
    "NNM_TABLE",
    "adjudicate_nnm",
    "nnm_markdown",
    "nnm_table",
    "table_rows",
]

NNM_COLUMNS = ("KM_N_status", "nnm_branch_points", "nnm_even_harmonics", "reference_note")
"""Columns the NNM table adds to :meth:`rotbeam.reference.adjudicate.Adjudication.table`'s."""

log = logging.getLogger(__name__)


def _nnm_value(model, mode, n_modes, speed, amp, beam):
    from ..nnm import nnm_backbone

    amps = np.linspace(0.0, amp, max(3, int(math.ceil(amp / 0.005)) + 1))
    r = nnm_backbone(model, mode, n_modes, speed, amps, beam=beam)
    f = float(r.frequency_ratio[-1]) if r.converged.size and r.converged[-1] else float("nan")
    return f, r


def _even_share(result) -> float:
    """RMS share of the constant and even harmonics in the KM NNM's tip motion (-)."""
    from ..response.harmonic import harmonic_basis

    if not (result.converged.size and result.converged[-1]):
        return float("nan")
    b = harmonic_basis(result.harmonics)
    tip = result.coefficients[-1].reshape(result.n_modes, b.size).sum(axis=0)
    weight = np.where(b.kinds == 0, 1.0, 0.5)  # mean square of each term
    power = weight * tip**2
    return float(np.sqrt(power[b.orders % 2 == 0].sum() / max(power.sum(), 1e-300)))


def _note(ref, even: float, branch_points: list[str]) -> str:
    """Why a reference is ``mixed``, from the numbers of the row ('' when it is not)."""
    if ref.status != "mixed":
        return ""
    parts = [
        f"half periods spread by {ref.spread:.2f} (> 0.25), "
        f"other lines {100 * ref.mixing:.1f} % RMS"
    ]
    if math.isfinite(even) and ref.mixing < 0.02:
        parts.append(
            f"the KM NNM's constant and even harmonics carry {100 * even:.1f} % of its tip "
            "RMS: an asymmetric periodic orbit, whose positive and negative half periods "
            "differ without any other mode's line"
        )
    if branch_points:
        parts.append("internal resonances below this amplitude: " + "; ".join(branch_points))
    return "; ".join(parts)


def _point(args) -> dict:
    from . import ReferenceOptions, reference_frequency

    (mode, speed, a1, amp), options, beam = args
    start = time.perf_counter()
    ref = reference_frequency(
        mode,
        speed,
        amp,
        beam=beam,
        options=ReferenceOptions(
            elements=options.elements,
            steps_per_period=options.steps_per_period,
            shape="nnm",
            engine="exudyn",
        ),
    )
    r2 = continuum_inplane_frequency_ratios(mode, [speed], beam)[0, mode - 1]
    z = np.linspace(0.0, 1.0, 4001)
    row = {
        "mode": mode,
        "speed_ratio": speed,
        "mode1_amplitude": a1,
        "tip_amplitude": amp,
        "max_slope": float(amp * np.abs(cantilever_mode(mode)(z, 1)).max()),
        "reference": ref.frequency_ratio if ref.success else float("nan"),
        "reference_status": ref.status,
        "reference_mixing": ref.mixing,
        "reference_message": ref.message,
        "axial_ratio": ref.axial_stiffness_ratio,
        "reference_measured_amplitude": ref.tip_amplitude,
        "continuum_linear": math.sqrt(r2) if r2 > 0 else float("nan"),
    }
    notes: list[str] = []
    even = float("nan")
    for name in options.models:
        one = single_mode_free_vibration(
            name, mode=mode, speed_ratio=speed, amplitude=amp, beam=beam
        )
        f, nnm = _nnm_value(name, mode, options.n_modes, speed, amp, beam)
        row[f"{name}_1"] = one.frequency_ratio
        row[f"{name}_N"] = f
        row[f"{name}_N_status"] = nnm.status
        if name == "KM":
            notes = [
                f"{b.ratio} with mode {b.partner_mode} at A = {b.amplitude:.4g}"
                for b in nnm.branch_points
            ]
            even = _even_share(nnm)
    row["nnm_branch_points"] = "; ".join(notes)
    row["nnm_even_harmonics"] = even
    row["reference_note"] = _note(ref, even, notes)
    row["wall_time"] = time.perf_counter() - start
    log.info(
        "adjudicate (NNM) mode %d Omega %g A %.4g: ref %.6g (%s, %.1f s)",
        mode,
        speed,
        amp,
        row["reference"],
        ref.status,
        row["wall_time"],
    )
    return row


def adjudicate_nnm(
    options: AdjudicationOptions = AdjudicationOptions(), *, beam: Blade = TABLE2
) -> Adjudication:
    """The adjudication with NNM-started references and NNM backbones (module docstring).

    Parameters
    ----------
    options : AdjudicationOptions
        Grid, N of the N-mode models (also the modes of the NNM start), discretisation
        and worker processes.
    beam : Blade

    Returns
    -------
    Adjudication
        Its rows carry ``nnm_branch_points`` besides the usual columns.
    """
    return run_grid(_point, options, beam)


def nnm_table(result: Adjudication) -> tuple[list[str], list[list]]:
    """CSV header and rows of an NNM adjudication: the usual columns and ``NNM_COLUMNS``.

    ``KM_N_status`` is written as ``KM_<N>_status`` (the KM NNM continuation's status).
    """
    head, rows = result.table()
    n = result.options.n_modes
    head = head + [c.replace("_N_", f"_{n}_") for c in NNM_COLUMNS]
    rows = [line + [r.get(c, "") for c in NNM_COLUMNS] for line, r in zip(rows, result.rows)]
    return head, rows


_DATA = Path(__file__).resolve().parents[1] / "data"
NNM_TABLE = _DATA / "adjudication_nnm_table2.csv"
"""``rotbeam adjudicate --start nnm`` on the full Table 2 grid, shipped with rotbeam."""
NNM_PROVENANCE = _DATA / "adjudication_nnm_table2.json"
"""What produced :data:`NNM_TABLE` (version, command, options, beam, SHA-256)."""
MODE_TABLE = _DATA / "adjudication_table2.csv"
"""The same grid with the single-shape release (``rotbeam adjudicate``)."""


def table_rows(path: Path = NNM_TABLE) -> list[dict]:
    """Rows of an ``adjudication.csv``: numbers as floats (NaN for empty), text kept."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d: dict = {}
        for k, x in r.items():
            try:
                d[k] = float(x) if x not in ("", "nan") else math.nan
            except ValueError:
                d[k] = x
        for k in ("reference_status", "nnm_branch_points", "reference_note"):
            if k in d and not isinstance(d[k], str):
                d[k] = ""
        d["mode"] = int(d["mode"])
        out.append(d)
    return out


def _key(r: dict) -> tuple:
    return (r["mode"], r["speed_ratio"], r["mode1_amplitude"])


def _pct(x: float) -> str:
    return "-" if not math.isfinite(x) else f"{100 * x:+.2f} %"


def nnm_markdown(rows: list[dict] | None = None, single: list[dict] | None = None) -> str:
    """The NNM adjudication as markdown: table, then verdicts computed from its numbers.

    ``rows``: the NNM table (default the shipped one); ``single``: the single-shape
    release of the same grid (default the shipped one), for the mixing comparison.
    """
    rows = table_rows() if rows is None else rows
    single = table_rows(MODE_TABLE) if single is None else single
    old = {_key(r): r for r in single}
    n = next(int(k.split("_")[1]) for k in rows[0] if k.startswith("KM_") and k.endswith("_status"))
    models = ("CM", "PM", "KM", "KPM")
    head = (
        "| mode | Omega | tip A | reference (NNM start) | single-shape release | "
        + " | ".join(f"{m} 1 / {n}" for m in models)
        + " | KM NNM internal resonances below A |"
    )
    lines = [head, "|" + "---|" * (6 + len(models))]
    for r in rows:
        o = old.get(_key(r), {})
        ref = f"{r['reference']:.6f} ({r['reference_status']}, {100 * r['reference_mixing']:.1f} %)"
        rel = (
            f"{o['reference']:.6f} ({o['reference_status']}, {100 * o['reference_mixing']:.1f} %)"
            if o
            else "-"
        )
        errs = [f"{_pct(r[f'{m}_1_error'])} / {_pct(r[f'{m}_{n}_error'])}" for m in models]
        lines.append(
            f"| {r['mode']} | {r['speed_ratio']:g} | {r['tip_amplitude']:.4f} | {ref} | {rel} | "
            + " | ".join(errs)
            + f" | {r['nnm_branch_points'] or '-'} |"
        )
    verdicts = _verdicts(rows, old, n, models)
    return "\n".join(lines) + "\n\n" + "\n".join(f"* {v}" for v in verdicts) + "\n"


def _verdicts(rows, old, n, models) -> list[str]:
    total = len(rows)
    status = [r["reference_status"] for r in rows]
    mixed_new = [r for r in rows if r["reference_status"] == "mixed"]
    mixed_old = [k for k, o in old.items() if o["reference_status"] == "mixed"]
    out = [
        f"{status.count('ok')} of {total} NNM-started references are `ok` and "
        f"{len(mixed_new)} `mixed`; the single-shape release flags {len(mixed_old)} of the "
        f"same {len(old)} points `mixed`. The largest share of other spectral lines is "
        f"{100 * max(r['reference_mixing'] for r in rows):.1f} % with the NNM start, "
        f"{100 * max(o['reference_mixing'] for o in old.values()):.1f} % with the release."
    ]
    for r in mixed_new:
        out.append(
            f"Mode {r['mode']}, Omega = {r['speed_ratio']:g}, A = {r['tip_amplitude']:.4f} "
            f"stays `mixed`: {r['reference_note']}."
        )
    best = {m: 0 for m in models}
    worst: dict[str, tuple[float, dict]] = {}
    for r in rows:
        errs = {m: abs(r[f"{m}_{n}_error"]) for m in models if math.isfinite(r[f"{m}_{n}_error"])}
        if errs:
            best[min(errs, key=lambda m: errs[m])] += 1
        for m, e in errs.items():
            if m not in worst or e > worst[m][0]:
                worst[m] = (e, r)
    ranked = sorted(models, key=lambda m: -best[m])
    out.append(
        f"Among the {n}-mode NNM values, the smallest |error| against the exact beam is "
        + ", ".join(f"{m}'s in {best[m]}" for m in ranked if best[m])
        + f" of {total} rows."
    )
    for m in models:
        if m in worst:
            e, r = worst[m]
            valid = sum(math.isfinite(x[f"{m}_{n}_error"]) for x in rows)
            out.append(
                f"{m} ({n} modes): largest |error| {100 * e:.2f} % (mode {r['mode']}, "
                f"Omega = {r['speed_ratio']:g}, A = {r['tip_amplitude']:.4f}); a value in "
                f"{valid} of {total} rows."
            )
    # amplitude dependence: sign of f(A_max)/f(A_min) - 1, reference vs PM 1-mode vs KM N
    groups: dict = {}
    for r in rows:
        groups.setdefault((r["mode"], r["speed_ratio"]), []).append(r)
    agree = {"PM_1": 0, f"KM_{n}": 0}
    counted = 0
    for g in groups.values():
        g = sorted(g, key=lambda r: r["tip_amplitude"])
        lo, hi = g[0], g[-1]
        d_ref = hi["reference"] / lo["reference"] - 1.0
        if not math.isfinite(d_ref):
            continue
        counted += 1
        for col in agree:
            d = hi[col] / lo[col] - 1.0
            agree[col] += bool(math.isfinite(d) and np.sign(d) == np.sign(d_ref))
    out.append(
        f"Frequency change from the smallest to the largest amplitude: the {n}-mode KM NNM "
        f"has the exact beam's sign in {agree[f'KM_{n}']} of {counted} (mode, Omega) "
        f"groups, the paper's single-mode PM in {agree['PM_1']}."
    )
    return out
