"""The sentences of ``rotbeam paper`` that state a finding, each built from its numbers.

Every function here takes the numbers a stage computed (plain floats, arrays, dicts)
and returns the sentence; no verdict is typed in: "agrees"/"differs", "as the paper
says", "contradicts the paper" are chosen by comparing the numbers with the paper's
claims (:mod:`rotbeam.studies.paper.captions`). The tests call these builders with altered
numbers and check that the sentence turns with them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..report import classify, fmt
from .captions import PAPER_KPM_RATIO, PAPER_PM_KM_CROSSING

__all__ = [
    "approximation_finding",
    "COINCIDE_TOLERANCE",
    "VISUAL_TOLERANCE",
    "FREE_HUB_TOLERANCE",
    "cascade_peaks_finding",
    "cascade_finding",
    "coincidence",
    "linear_finding",
    "pm_km_backbone_finding",
    "reference_finding",
    "speed_finding",
]

COINCIDE_TOLERANCE = 1e-6
"""Largest relative difference at which two curves are said to be identical."""

VISUAL_TOLERANCE = 5e-3
"""Largest relative difference at which two curves are said to coincide in a figure
(0.5 %: less than a line width on the figures' frequency axes)."""

FREE_HUB_TOLERANCE = 0.02
"""Largest relative deviation of the spin-up peaks from the free-hub linear frequency at
which the cascades are said to show the coupled (free-hub) frequency."""


def coincidence(names: tuple[str, str], a: ArrayLike, b: ArrayLike) -> str:
    """Whether two curves coincide: ``"PM and KM coincide (largest difference ...)"``."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x != 0)
    if not ok.any():
        return f"{names[0]} and {names[1]} have no common points"
    d = float(np.max(np.abs(y[ok] / x[ok] - 1.0)))
    if d <= COINCIDE_TOLERANCE:
        return (
            f"{names[0]} and {names[1]} are identical (largest relative difference "
            f"{d:.1e}): the {names[1]} line lies on the {names[0]} line"
        )
    if d <= VISUAL_TOLERANCE:
        return (
            f"{names[0]} and {names[1]} coincide in the figure (they differ by at most "
            f"{100 * d:.2g}%): the {names[1]} line lies on the {names[0]} line"
        )
    return f"{names[0]} and {names[1]} differ by up to {100 * d:.3g}%"


def linear_finding(
    *,
    speed_ratio: float,
    mode: int,
    held: Mapping[str, float | None],
    free: Mapping[str, float | None],
    eps1: Mapping[str, float],
    critical: Mapping[str, float | None],
) -> str:
    """Linear frequencies at ``speed_ratio``: PM vs KM, KPM vs the paper, CM, free hub.

    ``held``/``free``: linear ``omega/omega_n`` per model (None if unstable);
    ``eps1``: the eq. (39) coefficient per model (``k_1 = 1 - eps1 Omega^2``);
    ``critical``: critical speed ratio per model (None: none).
    """
    pm, km, kpm = held.get("PM"), held.get("KM"), held.get("KPM")
    parts = []
    if pm and km:
        same = abs(km / pm - 1.0) <= COINCIDE_TOLERANCE
        parts.append(
            f"At Omega = {speed_ratio:g}, mode {mode}, held hub: "
            + (
                f"PM = KM = {fmt(pm)} (they share the linear stiffening)"
                if same
                else f"PM = {fmt(pm)}, KM = {fmt(km)} (they differ by {100 * (km / pm - 1):+.3g}%)"
            )
        )
    if kpm:
        pct = 100.0 * (kpm - 1.0)
        rel = kpm / PAPER_KPM_RATIO - 1.0
        text = f"KPM = {fmt(kpm)}, {pct:.1f}% above the nonrotating frequency"
        if pm:
            text += f" and {fmt(kpm / pm)} times PM"
        text += (
            f"; the paper's 'about 65% higher' and '{PAPER_KPM_RATIO:g} times the linear "
            f"resonance frequency' {'agree' if abs(rel) < 0.03 else 'differ'} "
            f"({100 * rel:+.1f}%)"
        )
        if all(k in eps1 for k in ("CM", "PM", "KPM")):
            # centrifugal stiffening of a model: how much less its eps1 is than CM's
            s_pm, s_kpm = eps1["CM"] - eps1["PM"], eps1["CM"] - eps1["KPM"]
            if s_pm != 0:
                r = s_kpm / s_pm
                text += (
                    "; KPM's centrifugal stiffening (eps1 of CM minus its own) is "
                    f"{fmt(r, 4)} times PM's"
                )
                if abs(r - 2.0) < 1e-3:
                    text += ": KPM counts the stiffening twice"
        parts.append(text)
    cm_crit = critical.get("CM")
    if cm_crit is not None and math.isfinite(cm_crit):
        parts.append(f"CM becomes statically unstable at Omega = {fmt(cm_crit)}")
    pf, ph = free.get("PM"), held.get("PM")
    if pf and ph:
        factor = pf / ph
        parts.append(
            f"with the hub free PM vibrates {fmt(factor, 3)} times "
            + ("faster" if factor > 1 else "slower")
            + " than with the speed held; that is the frequency the cascades of Figs. 3-6 show"
        )
    return "; ".join(parts) + "."


def cascade_finding(
    *,
    model: str,
    speed: ArrayLike,
    status: Sequence[str],
    peak_frequency: ArrayLike,
    peak_amplitude: ArrayLike,
    free_linear: ArrayLike,
    held_linear: ArrayLike,
    critical_speed: float | None,
) -> tuple[str, dict]:
    """One model's spin-up cascade against the paper (Figs. 3-6), and its numbers.

    ``free_linear``/``held_linear``: linear ``omega/omega_n`` at each speed (0 or NaN
    where the linearisation is unstable).
    """
    s = np.asarray(speed, dtype=float)
    st = np.asarray(status, dtype=object)
    f, a = np.asarray(peak_frequency, dtype=float), np.asarray(peak_amplitude, dtype=float)
    free, held = np.asarray(free_linear, dtype=float), np.asarray(held_linear, dtype=float)
    ok = st == "ok"
    nums: dict = {"stable_runs": int(ok.sum()), "runs": int(ok.size)}
    if ok.sum() < 2:
        return f"Only {int(ok.sum())} of {ok.size} runs stayed bounded; no trend to compare.", nums
    fi, fe, ai, ae = f[ok][0], f[ok][-1], a[ok][0], a[ok][-1]
    lin = ok & (free > 0) & (held > 0)
    dev = float(np.max(np.abs(f[lin] / free[lin] - 1.0))) if lin.any() else math.nan
    ratio = float(np.median(f[lin] / held[lin])) if lin.any() else math.nan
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
    expect = "falls" if model == "CM" else "rises"
    got = "rises" if fe > fi else "falls"
    up = ae > ai
    paper_up = model == "CM"
    text = (
        f"The vibration frequency {got} with speed ({fmt(fi)} omega_n at Omega = "
        f"{fmt(s[ok][0], 3)} to {fmt(fe)} at {fmt(s[ok][-1], 3)}); the paper: it "
        f"{expect} ({'agrees' if got == expect else 'differs'}). The spectral amplitude "
        f"goes from {fmt(ai, 3)} to {fmt(ae, 3)} ({'up' if up else 'down'}; the paper "
        f"reports {'an increase' if paper_up else 'a decrease'}: "
        f"{'agrees' if up == paper_up else 'differs'}; the amplitude depends on the "
        "torque pulse, which the paper does not give: rotbeam uses a sin^2 pulse)."
    )
    if (~ok).any():
        bad, kinds = s[~ok], sorted(set(st[~ok]))
        text += (
            f" {int((~ok).sum())} run(s) diverged (Omega >= {fmt(bad.min(), 3)}, "
            f"{', '.join(kinds)})"
        )
        if critical_speed is not None and kinds == ["statically_unstable"]:
            beyond = bool(np.all(bad >= critical_speed - 1e-12))
            text += (
                f", all beyond the critical speed {fmt(critical_speed, 4)}: static instability."
                if beyond
                else f", some below the critical speed {fmt(critical_speed, 4)}."
            )
        else:
            text += "."
    if math.isfinite(dev):
        text += (
            f" The peaks match the free-hub linear frequency to {100 * dev:.2g}% and are "
            f"about {fmt(ratio, 3)} times the held-speed frequency of eq. (37): "
            + (
                "these cascades show the coupled frequency of a hub left free after the pulse."
                if dev <= FREE_HUB_TOLERANCE
                else "they follow neither linearisation closely (nonlinearity or resolution)."
            )
        )
    return text, nums


def cascade_peaks_finding(deviations: Sequence[float | None]) -> str:
    """All spin-up peaks against the free-hub line (the extra cascade-peaks figure)."""
    checks = [float(d) for d in deviations if d is not None and math.isfinite(d)]
    if not checks:
        return "No bounded spin-up run to compare."
    worst = max(checks)
    text = (
        "Peak frequencies of all spin-up runs (markers) against the two linearisations: "
        "free hub (thick, coupled eq. 36) and held hub (thin, eq. 37). The largest "
        f"deviation from the free-hub line is {100 * worst:.2g}%"
    )
    if worst <= FREE_HUB_TOLERANCE:
        return text + (
            " (spectral resolution and nonlinearity), so the simulations confirm that the "
            "paper's cascades show the coupled frequency."
        )
    return text + ", more than the spectral resolution explains: check the runs."


def speed_finding(
    *,
    mode: int,
    speed: ArrayLike,
    frequency: Mapping[str, ArrayLike],
    cm_critical: float | None,
) -> tuple[str, dict]:
    """Figs. 7-9: trends with speed per model, against the paper's text, from the curves."""
    s = np.asarray(speed, dtype=float)
    f = {n: np.asarray(v, dtype=float) for n, v in frequency.items()}
    start = {n: float(v[0]) for n, v in f.items()}
    end = {n: float(v[-1]) for n, v in f.items()}
    rate = {n: end[n] - start[n] for n in end if n != "CM"}
    parts = []
    cm_end = None
    if "CM" in f:
        cm = f["CM"]
        good = np.isfinite(cm)
        cm_end = float(s[np.flatnonzero(good)[-1]]) if good.any() else None
        falls = good.sum() > 1 and cm[good][-1] < cm[good][0]
        ends = cm_end is not None and cm_end < s[-1]
        step = float(s[1] - s[0]) if s.size > 1 else 0.0
        at_crit = (
            ends
            and cm_end is not None
            and cm_critical is not None
            and abs(cm_end - cm_critical) <= 1.5 * step
        )
        parts.append(
            f"CM {'falls' if falls else 'does not fall'} from {fmt(start['CM'])}"
            + (
                f" and ends at Omega = {fmt(cm_end, 3)} (critical speed {fmt(cm_critical, 4)})"
                if ends
                else " and stays stable over the range"
            )
            + (
                ", as the paper says (static instability)"
                if falls and at_crit
                else ", unlike the paper (which has it fall to zero at its critical speed)"
            )
        )
    finite = {n: r for n, r in rate.items() if math.isfinite(r)}
    if finite:
        steepest = max(finite, key=finite.__getitem__)
        rising = [n for n in rate if rate[n] > 0]
        parts.append(
            f"{', '.join(rising) or 'none'} rise with speed; the steepest is "
            f"{steepest} ({fmt(start[steepest])} -> {fmt(end[steepest])}), "
            f"{'as' if steepest == 'KPM' else 'unlike'} the paper (KPM)"
        )
    else:
        steepest = None
    if "PM" in f and "KM" in f:
        parts.append(coincidence(("PM", "KM"), f["PM"], f["KM"]))
        if mode > 1 and "PM" in rate and "KM" in rate:
            harder = rate["PM"] > rate["KM"]
            parts.append(
                f"PM rises {'faster' if harder else 'slower'} than KM "
                f"({fmt(rate['PM'], 3)} vs {fmt(rate['KM'], 3)} over the range), "
                f"{'as the paper reports' if harder else 'unlike the paper'}"
            )
    nums = {"frequency_at_max_speed": end, "cm_last_stable_speed": cm_end, "steepest": steepest}
    return "; ".join(parts) + ".", nums


def pm_km_backbone_finding(amplitude: ArrayLike, pm: ArrayLike, km: ArrayLike) -> str:
    """Fig. 10: where the PM and KM backbones start and whether they cross (the paper: 0.07)."""
    a = np.asarray(amplitude, dtype=float)
    p, k = np.asarray(pm, dtype=float), np.asarray(km, dtype=float)
    d = p - k
    x = None
    # first sign change of p - k for A > 0 (exact zeros skipped, then interpolated)
    idx = [j for j in range(1, d.size) if np.isfinite(d[j]) and d[j] != 0]
    for j0, j1 in zip(idx, idx[1:]):
        if d[j0] * d[j1] < 0:
            x = float(a[j0] - d[j0] * (a[j1] - a[j0]) / (d[j1] - d[j0]))
            break
    same = abs(k[0] / p[0] - 1.0) <= COINCIDE_TOLERANCE
    cross = f"cross at A = {fmt(x, 3)}" if x is not None else "do not cross for A > 0"
    if same:
        return (
            f" PM and KM start from the same linear frequency ({fmt(p[0])}) and {cross}; "
            f"the paper's crossing at A = {PAPER_PM_KM_CROSSING:g}, with PM lower below "
            "it, needs different linear frequencies, which its misprinted coefficients "
            "(errata E3) give."
        )
    agree = x is not None and abs(x - PAPER_PM_KM_CROSSING) < 0.02
    return (
        f" PM and KM start from different linear frequencies ({fmt(p[0])} and "
        f"{fmt(k[0])}) and {cross}; the paper: a crossing at A = "
        f"{PAPER_PM_KM_CROSSING:g} ({'agrees' if agree else 'differs'})."
    )


def approximation_finding(
    worst: float, model: str, at: float, kinds: Mapping[str, tuple[str, str]]
) -> str:
    """Figs. 10-12: the paper's ttm1 error and whether it changes a trend.

    ``kinds[model] = (exact trend, ttm1 trend)`` (``"hardening"``, ``"softening"``, ...).
    """
    text = (
        f" The paper's first-order time transformation (ttm1, thin lines) is off by up to "
        f"{100 * worst:.2g}% ({model}, A = {fmt(at, 3)})"
    )
    wrong = [f"{m} ({t} instead of {e})" for m, (e, t) in kinds.items() if e != t]
    if not wrong:
        return text + "; it gives every model's trend right."
    return text + "; it gets the trend wrong for " + ", ".join(wrong) + "."


def _basis(key: str) -> str:
    """``"PM_1"`` -> ``"PM with 1 mode"``, ``"KM_6"`` -> ``"KM with 6 modes"``."""
    model, n = key.split("_")
    return f"{model} with {n} mode{'' if n == '1' else 's'}"


def _mean_abs(rows: Sequence[Mapping], key: str) -> float | None:
    vals = [abs(r[key]) for r in rows if math.isfinite(r[key]) and r["speed_ratio"] > 0]
    return 100 * float(np.mean(vals)) if vals else None


def _trend_by_amplitude(rows: Sequence[Mapping], key: str) -> dict[tuple[int, float], float]:
    """Per (mode, speed > 0): ``f(A_max) / f(A_min) - 1`` of column ``key``."""
    return {g: change for g, (change, _, _) in _changes(rows, key).items()}


def _changes(rows: Sequence[Mapping], key: str) -> dict[tuple[int, float], tuple]:
    """Per (mode, speed > 0): ``(f(A_max) / f(A_min) - 1, A_max, A_min)`` of ``key``."""
    out = {}
    groups: dict[tuple[int, float], list] = {}
    for r in rows:
        if r["speed_ratio"] > 0:
            groups.setdefault((r["mode"], r["speed_ratio"]), []).append(r)
    for g, rs in groups.items():
        rs = sorted(rs, key=lambda r: r["tip_amplitude"])
        lo, hi = rs[0][key], rs[-1][key]
        if len(rs) > 1 and math.isfinite(lo) and math.isfinite(hi):
            out[g] = (hi / lo - 1.0, rs[-1]["tip_amplitude"], rs[0]["tip_amplitude"])
    return out


def reference_finding(rows: Sequence[Mapping], n_modes: int) -> tuple[str, dict]:
    """The adjudication's verdict on the paper, from the table's rows.

    ``rows`` are dicts with ``mode``, ``speed_ratio``, ``tip_amplitude``, ``reference``
    and per model ``<model>_<k>`` / ``<model>_<k>_error`` for ``k`` in (1, ``n_modes``)
    (NaN: no value). Compared: mean ``|error|`` over the rotating points (Omega > 0), and
    the amplitude dependence ``f(A_max)/f(A_min) - 1`` of the exact beam and of the
    single-mode PM and KM.
    """
    models = [m for m in ("CM", "PM", "KM", "KPM") if f"{m}_1_error" in rows[0]]
    means = {f"{m}_{k}": _mean_abs(rows, f"{m}_{k}_error") for m in models for k in (1, n_modes)}
    ranked = sorted((v, key) for key, v in means.items() if v is not None)
    exact = _trend_by_amplitude(rows, "reference")
    pm = _trend_by_amplitude(rows, "PM_1") if "PM" in models else {}
    km = _trend_by_amplitude(rows, "KM_1") if "KM" in models else {}
    amps = {g: (a, a0) for g, (_, a, a0) in _changes(rows, "reference").items()}
    kind = {g: classify(v, *amps[g]) for g, v in exact.items()}

    def trend_of(curve: dict, g: tuple) -> str:
        return classify(curve.get(g), *amps[g])

    soft = bool(exact) and all(k == "softening" for k in kind.values())
    pm_hard = [g for g in exact if kind[g] == "softening" and trend_of(pm, g) == "hardening"]
    km_soft = [g for g in exact if kind[g] == "softening" and trend_of(km, g) == "softening"]
    speeds = sorted({s for _, s in exact})
    numbers = {
        "mean_abs_error_percent": means,
        "reference_softens": soft,
        "amplitude_dependence": {
            f"mode{m}_speed{s:g}": {
                "exact": exact[(m, s)],
                "PM_1": pm.get((m, s)),
                "KM_1": km.get((m, s)),
            }
            for m, s in sorted(exact)
        },
    }
    if not ranked:
        return "No model has a value to compare with the exact beam.", numbers
    best = ranked[0][1]
    text = (
        f"At speed ratios {', '.join(f'{s:g}' for s in speeds)} the exact beam "
        + (
            "softens with amplitude in every mode"
            if soft
            else f"softens at {sum(k == 'softening' for k in kind.values())} of {len(exact)} "
            "(mode, speed) pairs"
        )
        + f"; single-mode PM hardens at {len(pm_hard)} of those"
        + f" and single-mode KM softens at {len(km_soft)}. Closest model: "
        + f"{_basis(best)} (mean |error| {ranked[0][0]:.2f} %)"
    )
    for key in ("PM_1", "KM_1", f"PM_{n_modes}", f"KM_{n_modes}", "KPM_1"):
        if means.get(key) is not None and key != best:
            text += f", {_basis(key)} {means[key]:.2f} %"
    cm_gone = "CM" in models and all(
        not math.isfinite(r["CM_1"]) for r in rows if r["speed_ratio"] >= 1.0
    )
    ref_ok = all(math.isfinite(r["reference"]) for r in rows if r["speed_ratio"] >= 1.0)
    if cm_gone and ref_ok:
        text += "; CM is statically unstable at Omega >= 1 while the exact beam is not"
    km1, pm1 = means.get("KM_1"), means.get("PM_1")
    if km1 is not None and pm1 is not None:
        km_wins = km1 < pm1
        wrong_way = soft and len(pm_hard) == len(exact)
        if km_wins and wrong_way:
            text += (
                ". This contradicts the paper's conclusion that PM is right and KM's "
                "softening unphysical: PM hardens where the exact beam softens, and the "
                "inextensibility constraint in the kinetic energy (KM) is what the exact "
                "beam obeys."
            )
        elif not km_wins and not pm_hard:
            text += ". This supports the paper's conclusion that PM is the right model."
        else:
            text += (
                f". The verdict on the paper is mixed: KM is {'closer' if km_wins else 'farther'} "
                f"than PM on average, and PM hardens where the exact beam softens at "
                f"{len(pm_hard)} of {len(exact)} (mode, speed) pairs."
            )
        numbers["km_closer_than_pm"] = km_wins
        numbers["pm_hardens_where_exact_softens"] = len(pm_hard)
    else:
        text += "."
    return text, numbers
