"""What the blade adjudication says, in sentences built from its numbers.

:func:`~rotbeam.frequency.blade_adjudication.adjudicate_blade` computes each model's
error and amplitude change against the exact beam; here the report engine's one trend
classifier (:func:`~rotbeam.studies.report.trend.classify`) turns the changes into
trends, :func:`summary` counts them, and the sentence builders write the findings. Every
sentence names the evidence it rests on (how many points, which modes, speeds and tip
deflections), so a finding from one point never reads like one from thirty-six, and every
percentage in it is one of :func:`summary`'s numbers.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ...frequency.blade_adjudication import BladeAdjudication
from ...frequency.blade_points import DIRECTIONS
from ..report import classify, moves, pct, ppm, signed_pct

__all__ = [
    "KINDS_TEXT",
    "bases",
    "evidence",
    "offset_sentences",
    "paper_beam_sentence",
    "split_sentences",
    "summary",
    "trend",
    "trend_sentences",
    "verdicts",
]

KINDS_TEXT = {"single": "single-mode", "nmode": "N-mode"}
_WHERE = {"flap": "Flapwise", "edge": "Edgewise"}


def trend(row: dict[str, Any], kind: str, base: dict[tuple, float], length: float) -> str | None:
    """The trend of a row's exact (``kind="exact"``) or model frequency with amplitude.

    Parameters
    ----------
    row : dict
        A row of :attr:`BladeAdjudication.rows`.
    kind : {"exact", "single", "nmode"}
        Whose change.
    base : dict
        ``(mode, rpm) -> `` the smallest tip deflection (m), the change's reference.
    length : float
        Blade length (m).

    Returns
    -------
    str or None
        ``"hardening"``, ``"softening"``, ``"nearly constant"``, ``"undetermined"``
        (:func:`~rotbeam.studies.report.trend.classify`); ``None`` at the smallest
        deflection itself.
    """
    change = row[f"change_{kind}"]
    if change is None and row["change_exact"] is None:
        return None
    a0 = base[(row["mode"], row["rpm"])]
    return classify(change, row["tip_deflection_m"] / length, a0 / length)


def bases(adj: BladeAdjudication) -> dict[tuple, float]:
    """``(mode, rpm) ->`` the smallest tip deflection of the points (m).

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication.

    Returns
    -------
    dict
        The reference deflection of each (mode, speed)'s changes.
    """
    out: dict[tuple, float] = {}
    for r in adj.rows:
        key = (r["mode"], r["rpm"])
        out[key] = min(out.get(key, r["tip_deflection_m"]), r["tip_deflection_m"])
    return out


def _span(values: Sequence[float], unit: str, digits: str = "g") -> str:
    v = sorted(set(values))
    text = ", ".join(f"{x:{digits}}" for x in v)
    return f"{text} {unit}"


def evidence(rows: Sequence[dict[str, Any]], length: float, *, key: str = "exact_hz") -> str:
    """The points a finding rests on: ``"18 points: 1st flap, 2nd flap at 0, 12.1 rpm, ..."``.

    Parameters
    ----------
    rows : sequence of dict
        Adjudication rows of one model (one per point).
    length : float
        Blade length (m), for the tip deflections in % of L.
    key : str
        The column that must have a value for the point to count.

    Returns
    -------
    str
        Count, modes, speeds and tip deflections.
    """
    sel = [r for r in rows if r.get(key) is not None]
    if not sel:
        return "no point"
    modes = list(dict.fromkeys(r["mode"] for r in sel))
    tips = [100.0 * r["tip_deflection_m"] / length for r in sel]
    count = len({(r["mode"], r["rpm"], r["tip_deflection_m"]) for r in sel})
    return (
        f"{count} point{'s' if count != 1 else ''}: {', '.join(modes)} at "
        f"{_span([r['rpm'] for r in sel], 'rpm')}, tip deflections "
        f"{_span(tips, '% of L', '.3g')}"
    )


def summary(adj: BladeAdjudication, length: float) -> list[dict[str, Any]]:
    """Per (direction, model, kind): the errors and the trend counts behind the verdicts.

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication.
    length : float
        Blade length (m).

    Returns
    -------
    list of dict
        :attr:`BladeAdjudication.summary`'s rows with ``trend_cases`` (points where the
        exact frequency changes with amplitude and the model has a value),
        ``trend_agreement`` (of them, where the model changes the same way),
        ``trend_flat`` (where the model's frequency is nearly constant) and
        ``trend_opposite``.
    """
    out = []
    base = bases(adj)
    for s in adj.summary:
        sel = [r for r in adj.rows if (r["direction"], r["model"]) == (s["direction"], s["model"])]
        ex = [(r, trend(r, "exact", base, length), trend(r, s["kind"], base, length)) for r in sel]
        cases = [
            (r, e, m)
            for r, e, m in ex
            if e in ("hardening", "softening") and m not in (None, "undetermined")
        ]
        agree = sum(m == e for _, e, m in cases)
        flat = sum(m == "nearly constant" for _, _, m in cases)
        out.append(
            {
                **s,
                "trend_cases": len(cases),
                "trend_agreement": agree,
                "trend_flat": flat,
                "trend_opposite": len(cases) - agree - flat,
            }
        )
    return out


def _both(s: dict[str, Any]) -> str:
    """Largest frequency error and amplitude-dependence error of a summary row, in %."""
    return f"{pct(s['max_abs_error'])} and {pct(s['max_abs_shift_error'])}"


def verdicts(adj: BladeAdjudication, length: float) -> list[str]:
    """Per direction and kind: the models ranked by their largest frequency error (with the
    amplitude-dependence error beside it), the models whose frequency moves the other way
    from the exact beam's or not at all, and how the result compares with the paper's
    uniform beam (:func:`paper_beam_sentence`); each with its evidence.

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication.
    length : float
        Blade length (m).

    Returns
    -------
    list of str
        The sentences.

    Examples
    --------
    >>> from rotbeam.frequency.blade_adjudication import BladeAdjudication
    >>> row = dict(direction="edge", mode="1st edge", rpm=0.0, tip_deflection_m=1.0,
    ...            exact_hz=1.0, single_hz=1.0, change_exact=None, change_single=None)
    >>> rows = [dict(row, model=m) for m in ("PM", "KM")]
    >>> s = [dict(direction="edge", model="PM", kind="single", n_points=1,
    ...           max_abs_error=0.02, max_abs_shift_error=0.01),
    ...      dict(direction="edge", model="KM", kind="single", n_points=1,
    ...           max_abs_error=0.001, max_abs_shift_error=0.0005)]
    >>> adj = BladeAdjudication("b", ("PM", "KM"), 1, rows, s)
    >>> print(verdicts(adj, 10.0)[0])  # doctest: +NORMALIZE_WHITESPACE
    Edgewise, single-mode, from 1 point: 1st edge at 0 rpm, tip deflections 10 % of L: KM
    follows the exact beam best (largest frequency error 0.1 % and amplitude-dependence
    error 0.05 %), then PM (2 % and 1 %).
    """
    table = summary(adj, length)
    out = []
    for direction in DIRECTIONS:
        for kind, kind_text in KINDS_TEXT.items():
            sel = [
                s
                for s in table
                if (s["direction"], s["kind"]) == (direction, kind)
                and s["model"] in adj.models
                and s["max_abs_error"] is not None
            ]
            if not sel:
                continue
            key = f"{kind}_hz"
            rows = [
                r for r in adj.rows if r["direction"] == direction and r["model"] == sel[0]["model"]
            ]
            head = f"{_WHERE[direction]}, {kind_text}, from {evidence(rows, length, key=key)}"
            ranked = sorted(
                sel,
                key=lambda s: (s["max_abs_error"], s["max_abs_shift_error"] or float("inf")),
            )
            best = ranked[0]
            text = (
                f"{head}: {best['model']} follows the exact beam best (largest frequency "
                f"error {pct(best['max_abs_error'])} and amplitude-dependence error "
                f"{pct(best['max_abs_shift_error'])})"
            )
            rest = [f"{s['model']} ({_both(s)})" for s in ranked[1:]]
            out.append(text + (", then " + ", ".join(rest) if rest else "") + ".")
            for s in sel:
                if s["trend_opposite"]:
                    out.append(
                        f"{_WHERE[direction]}, {kind_text}: {s['model']}'s frequency moves "
                        "the other way from the exact beam's with amplitude in "
                        f"{s['trend_opposite']} of the {s['trend_cases']} points where the "
                        "exact frequency changes."
                    )
                if s["trend_flat"]:
                    out.append(
                        f"{_WHERE[direction]}, {kind_text}: {s['model']}'s frequency stays "
                        f"nearly constant in {s['trend_flat']} of the {s['trend_cases']} "
                        "points where the exact frequency changes."
                    )
            sentence = paper_beam_sentence(table, direction, kind)
            if sentence:
                out.append(sentence)
    return out


def paper_beam_sentence(table: list[dict[str, Any]], direction: str, kind: str) -> str | None:
    """Whether this blade repeats what rotbeam found on the paper's uniform beam: KM has
    the smallest frequency error and PM's frequency moves the other way from the exact
    beam's in at least one point. ``None`` without KM and PM rows.

    Parameters
    ----------
    table : list of dict
        :func:`summary`'s rows.
    direction : {"flap", "edge"}
        Bending direction.
    kind : {"single", "nmode"}
        Single-mode or N-mode models.

    Returns
    -------
    str or None
        The sentence, with the numbers it rests on.
    """
    sel = {s["model"]: s for s in table if (s["direction"], s["kind"]) == (direction, kind)}
    if "KM" not in sel or "PM" not in sel or sel["KM"]["max_abs_error"] is None:
        return None
    km, pm = sel["KM"], sel["PM"]
    km_best = all(
        km["max_abs_error"] <= s["max_abs_error"]
        for s in sel.values()
        if s["max_abs_error"] is not None
    )
    shifts = {m: x["max_abs_shift_error"] for m, x in sel.items()}
    shift_best = min(
        (m for m in shifts if shifts[m] is not None), key=lambda m: shifts[m], default=None
    )
    same = km_best and pm["trend_opposite"] > 0
    parts = [
        f"KM {'has' if km_best else 'does not have'} the smallest frequency error "
        f"({pct(km['max_abs_error'])})",
        f"PM's frequency moves the other way from the exact beam's in {pm['trend_opposite']} "
        f"of {pm['trend_cases']} points",
    ]
    if shift_best is not None and km["max_abs_shift_error"] is not None:
        parts.append(
            "the smallest amplitude-dependence error is "
            + (
                f"KM's ({pct(km['max_abs_shift_error'])})"
                if shift_best == "KM"
                else f"{shift_best}'s ({pct(shifts[shift_best])}; KM "
                f"{pct(km['max_abs_shift_error'])})"
            )
        )
    return (
        f"{_WHERE[direction]}, {KINDS_TEXT[kind]}: "
        + ("as" if same else "unlike")
        + " on the paper's uniform beam (where KM is closest to the exact beam and PM's "
        "frequency moves the wrong way with amplitude), " + "; ".join(parts) + "."
    )


def offset_sentences(adj: BladeAdjudication, models: Sequence[str] = ("KM",)) -> list[str]:
    """How much of each model's largest frequency error is already there at the smallest
    deflection, where the shortening terms hardly act (the exact beam's offset from the
    linear frequency the models start on), against its amplitude-dependence error.

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication.
    models : sequence of str
        Models to describe.

    Returns
    -------
    list of str
        One sentence per direction and model.
    """
    out = []
    for direction in DIRECTIONS:
        for model in models:
            sel = [
                r
                for r in adj.rows
                if r["direction"] == direction
                and r["model"] == model
                and r["error_single"] is not None
            ]
            if not sel:
                continue
            first = [r for r in sel if r["shift_error_single"] is None]
            top = max(abs(r["error_single"]) for r in sel)
            base = max(abs(r["error_single"]) for r in first)
            shift = [
                abs(r["shift_error_single"]) for r in sel if r["shift_error_single"] is not None
            ]
            lo = min(r["error_single"] for r in first)
            hi = max(r["error_single"] for r in first)
            share = base / top if top > 0 else 0.0
            dominated = "is" if share >= 0.5 else "is not"
            out.append(
                f"{_WHERE[direction]}: {model}'s single-mode error at the smallest deflection "
                f"is {signed_pct(lo, 3)} to {signed_pct(hi, 3)}, {100 * share:.0f} % of its "
                f"largest error ({pct(top)}), against {pct(max(shift, default=0.0))} at most "
                f"for its amplitude dependence: the absolute error {dominated} dominated by "
                "the offset between the exact beam and the linear frequency the models start "
                "on, which no shortening model changes."
            )
    return out


def trend_sentences(adj: BladeAdjudication, length: float, kind: str = "single") -> list[str]:
    """Where each model's frequency moves the other way from the exact beam's: the modes
    and speeds, and which way each goes there.

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication.
    length : float
        Blade length (m).
    kind : {"single", "nmode"}
        Single-mode or N-mode models.

    Returns
    -------
    list of str
        One sentence per model that moves the other way somewhere.
    """
    out = []
    base = bases(adj)
    for model in adj.models:
        bad = []
        for r in adj.rows:
            e, m = trend(r, "exact", base, length), trend(r, kind, base, length)
            if (
                r["model"] == model
                and e in ("hardening", "softening")
                and m in ("hardening", "softening")
                and m != e
            ):
                bad.append((r, e, m))
        if not bad:
            continue
        groups = list(dict.fromkeys((r["mode"], e, m) for r, e, m in bad))
        parts = []
        for mode, ex, mo in groups:
            sel = [r for r, e, m in bad if (r["mode"], e, m) == (mode, ex, mo)]
            speeds = ", ".join(f"{x:g}" for x in dict.fromkeys(r["rpm"] for r in sel))
            parts.append(
                f"{mode} at {speeds} rpm ({len(sel)} points: the exact frequency "
                f"{moves(ex)}, {model}'s {moves(mo)})"
            )
        out.append(
            f"{model}'s {KINDS_TEXT[kind]} frequency moves the other way from the exact "
            f"beam's in: {'; '.join(parts)}."
        )
    return out


def split_sentences(adj: BladeAdjudication, models: Sequence[str] | None = None) -> list[str]:
    """Per direction and kind, how much of each model's error is linear and how much is
    the amplitude effect, each beside the exact beam's uncertainty of that part at the
    point of the largest error (sentences from the numbers; none where the exact points
    carry no linear limit).

    Parameters
    ----------
    adj : BladeAdjudication
        The adjudication (its :attr:`~BladeAdjudication.summary` holds the numbers).
    models : sequence of str or None
        Variant names, in the order to report; default the adjudication's.

    Returns
    -------
    list of str
        One sentence per direction and kind.

    Examples
    --------
    >>> s = [dict(direction="flap", model="KM", kind="single", max_abs_linear_error=1e-4,
    ...           max_abs_amplitude_error=2e-5, linear_error_uncertainty=3e-6,
    ...           amplitude_error_uncertainty=1e-6)]
    >>> adj = BladeAdjudication("b", ("KM",), 6, [], s)
    >>> print(split_sentences(adj)[0])  # doctest: +NORMALIZE_WHITESPACE
    Flapwise, single-mode, largest error of each part (linear; amplitude effect), each
    +- the exact beam's uncertainty there: KM 100.0 +- 3 ppm; 20.0 +- 1 ppm.
    """

    def part(x: float, u: float | None) -> str:
        if u is None:
            return ppm(x)
        if abs(x) < 1e-3 and u < 1e-3:
            return f"{1e6 * x:.1f} +- {1e6 * u:.2g} ppm"
        return f"{ppm(x)} (+- {ppm(u)})"

    summary = adj.summary
    models = adj.models if models is None else models
    out = []
    for direction in DIRECTIONS:
        for kind, kind_text in KINDS_TEXT.items():
            sel = [
                s
                for m in models
                for s in summary
                if s["direction"] == direction
                and s["kind"] == kind
                and s["model"] == m
                and s.get("max_abs_linear_error") is not None
                and s.get("max_abs_amplitude_error") is not None
            ]
            if not sel:
                continue
            where = "Flapwise" if direction == "flap" else "Edgewise"
            parts = [
                f"{s['model']} {part(s['max_abs_linear_error'], s.get('linear_error_uncertainty'))}"
                f"; {part(s['max_abs_amplitude_error'], s.get('amplitude_error_uncertainty'))}"
                for s in sel
            ]
            out.append(
                f"{where}, {kind_text}, largest error of each part (linear; amplitude effect), "
                "each +- the exact beam's uncertainty there: " + ", ".join(parts) + "."
            )
    return out
