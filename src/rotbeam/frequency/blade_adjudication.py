r"""The models' side of a real blade's adjudication: each shortening model against the
geometrically exact blade.

Given exact-beam frequencies at (direction, mode, rpm, tip deflection)
(:class:`~rotbeam.frequency.blade_points.ExactBeamPoint`, produced by the reference), every
model of Table 1 is evaluated at the same points, single-mode (period integral) and
N-mode (nonlinear normal mode by harmonic balance), on the blade's modes at each held speed
(:mod:`rotbeam.frequency.blade`). Per point:

* ``error = f_model / f_exact - 1``;
* the amplitude-dependence error ``f_model(A)/f_model(A_0) - f_exact(A)/f_exact(A_0)``
  against the smallest deflection ``A_0`` of the same mode and speed, which isolates the
  nonlinear terms from the linear (discretisation) difference;
* the trend: whether frequency rises or falls from ``A_0`` to ``A``, model and exact;
* where the exact point carries its own linear limit and amplitude shift (the exact rod
  does), the split of the error: the *linear error* ``f_model(0) / f_exact,linear - 1``
  (what no shortening term changes) and the *amplitude error*
  ``(f_model(A) / f_model(0) - 1) - (f_exact(A) / f_exact,linear - 1)`` (the shortening
  terms alone), each beside the exact beam's uncertainty of that part.

Every verdict sentence is built from these numbers (:func:`verdicts`,
:func:`split_sentences`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from .. import status as STATUS
from ..blade.description import Blade
from ..errors import InputError
from ..models.variants import VARIANTS, variant
from ..modes.fem import Discretisation
from .blade import basis_at, blade_backbone
from .blade_points import DIRECTIONS, ExactBeamPoint

__all__ = [
    "BladeAdjudication",
    "adjudicate_blade",
    "exact_points_from_json",
    "split_sentences",
    "uniform_verdict",
    "verdicts",
]

TREND_TOLERANCE = 1e-5
"""A relative frequency change below this counts as flat (neither rising nor falling)."""


@dataclass(frozen=True, eq=False)
class BladeAdjudication:
    """Model errors against the exact blade.

    Attributes
    ----------
    blade : str
    models : tuple of str
    n_modes : int
        Modes of the N-mode models.
    rows : list of dict
        One per (point, model): ``direction, mode, rpm, tip_deflection_m, model,
        exact_hz, single_hz, nmode_hz, error_single, error_nmode, shift_error_single,
        shift_error_nmode, trend_exact, trend_single, trend_nmode, status``, and where the
        exact point has them ``exact_linear_hz, exact_shift, exact_uncertainty,
        exact_shift_uncertainty, linear_error_single, linear_error_nmode,
        amplitude_error_single, amplitude_error_nmode`` (module docstring).
    summary : list of dict
        Per (direction, model, kind): ``max_abs_error``, ``max_abs_shift_error``,
        ``trend_cases`` (points where the exact frequency changes with amplitude),
        ``trend_agreement`` (of them, where the model changes the same way),
        ``trend_flat`` (where the model does not change at all), ``n_points``,
        ``max_abs_linear_error``, ``max_abs_amplitude_error``, the exact beam's largest
        uncertainties ``max_exact_uncertainty``, ``max_exact_shift_uncertainty`` and its
        uncertainty where each largest error is, ``linear_error_uncertainty``,
        ``amplitude_error_uncertainty`` (``None`` without them).
    verdicts : list of str
        Sentences generated from :attr:`summary`.
    skipped : list of dict
        Exact points without a value, with their status.
    """

    blade: str
    models: tuple[str, ...]
    n_modes: int
    rows: list[dict[str, Any]]
    summary: list[dict[str, Any]]
    verdicts: list[str]
    skipped: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "blade": self.blade,
            "models": list(self.models),
            "n_modes": self.n_modes,
            "rows": self.rows,
            "summary": self.summary,
            "verdicts": self.verdicts,
            "skipped": self.skipped,
        }

    def header(self) -> list[str]:
        return list(self.rows[0]) if self.rows else []

    def table_rows(self) -> list[list]:
        return [list(r.values()) for r in self.rows]


def _hz(point: ExactBeamPoint) -> float:
    """The frequency of a usable point (``ok`` points always carry one)."""
    if point.frequency_hz is None:
        raise InputError(f"exact-beam point {point.label} at {point.rpm} rpm: no frequency_hz")
    return float(point.frequency_hz)


def _trend(f0: float | None, f: float | None) -> int | None:
    if f0 is None or f is None:
        return None
    change = f / f0 - 1.0
    return 0 if abs(change) < TREND_TOLERANCE else (1 if change > 0 else -1)


def adjudicate_blade(
    blade: Blade,
    points: Sequence[ExactBeamPoint],
    *,
    models: Sequence[str] = tuple(VARIANTS),
    n_modes: int = 6,
    nmode: bool = True,
    discretisation: Discretisation = Discretisation(),
) -> BladeAdjudication:
    """Each model's error against exact-beam ``points`` (module docstring).

    Parameters
    ----------
    blade : Blade
        The blade the exact points were computed for.
    points : sequence of ExactBeamPoint
        Exact frequencies; points without a value (status not ``"ok"``) are listed in
        :attr:`BladeAdjudication.skipped`.
    models : sequence of str
        Variants of Table 1.
    n_modes : int
        Basis modes of the N-mode models (>= the highest mode adjudicated).
    nmode : bool
        Also the N-mode models (harmonic balance of the NNM); ``False``: the
        single-mode models only (N-mode entries ``None``).
    """
    names = tuple(variant(m).name for m in models)
    if not points:
        raise InputError("points: need at least one exact-beam point")
    skipped = [p.to_dict() for p in points if not p.ok]
    good = [p for p in points if p.ok]
    rows: list[dict[str, Any]] = []
    for rpm in sorted({p.rpm for p in good}):
        basis = basis_at(blade, rpm, n_modes, discretisation)
        at_speed = [p for p in good if p.rpm == rpm]
        for label in dict.fromkeys(p.label for p in at_speed):
            if label not in basis.labels:
                skipped += [
                    {
                        **p.to_dict(),
                        "status": STATUS.MODE_NOT_FOUND,
                        "reason": f"no {label} among the modes",
                    }
                    for p in at_speed
                    if p.label == label
                ]
                continue
            pts = sorted(
                (p for p in at_speed if p.label == label), key=lambda p: p.tip_deflection_m
            )
            tips = [0.0] + [p.tip_deflection_m for p in pts]  # 0: the models' linear limit
            exact0 = _hz(pts[0])
            for model in names:
                single = blade_backbone(basis, model, label, rpm, tips)
                multi = (
                    blade_backbone(basis, model, label, rpm, tips, n_modes=n_modes)
                    if nmode
                    else None
                )
                lin_s = float(single.frequency_hz[0]) if single.status[0] == "ok" else None
                lin_m = (
                    float(multi.frequency_hz[0])
                    if multi is not None and multi.status[0] == "ok"
                    else None
                )
                s0 = single.frequency_hz[1] if single.status[1] == "ok" else None
                m0 = multi.frequency_hz[1] if multi and multi.status[1] == "ok" else None
                for k, p in enumerate(pts):
                    fs = float(single.frequency_hz[k + 1]) if single.status[k + 1] == "ok" else None
                    fm = (
                        float(multi.frequency_hz[k + 1])
                        if multi is not None and multi.status[k + 1] == "ok"
                        else None
                    )
                    ex = _hz(p)
                    first = k == 0
                    split = _split(p, fs, fm, lin_s, lin_m)
                    rows.append(
                        {
                            "direction": p.direction,
                            "mode": label,
                            "rpm": rpm,
                            "tip_deflection_m": p.tip_deflection_m,
                            "model": model,
                            "exact_hz": ex,
                            "single_hz": fs,
                            "nmode_hz": fm,
                            "error_single": None if fs is None else fs / ex - 1.0,
                            "error_nmode": None if fm is None else fm / ex - 1.0,
                            "shift_error_single": None
                            if fs is None or s0 is None or first
                            else fs / s0 - ex / exact0,
                            "shift_error_nmode": None
                            if fm is None or m0 is None or first
                            else fm / m0 - ex / exact0,
                            "trend_exact": None if first else _trend(exact0, ex),
                            "trend_single": None if first else _trend(s0, fs),
                            "trend_nmode": None if first else _trend(m0, fm),
                            "status_single": single.status[k + 1],
                            "status_nmode": (
                                multi.status[k + 1] if multi is not None else "skipped"
                            ),
                            **split,
                        }
                    )
    summary = _summarise(rows, names)
    sentences = verdicts(summary, names) + split_sentences(summary, names)
    return BladeAdjudication(blade.name, names, n_modes, rows, summary, sentences, skipped)


def _split(
    p: ExactBeamPoint,
    fs: float | None,
    fm: float | None,
    lin_s: float | None,
    lin_m: float | None,
) -> dict[str, Any]:
    """The linear and amplitude parts of a model's error at an exact point (module doc)."""
    out: dict[str, Any] = {
        "exact_linear_hz": p.linear_frequency_hz,
        "exact_shift": p.shift_rel,
        "exact_uncertainty": p.uncertainty_rel,
        "exact_shift_uncertainty": p.shift_uncertainty_rel,
    }
    lin, shift = p.linear_frequency_hz, p.shift_rel
    for kind, f, f0 in (("single", fs, lin_s), ("nmode", fm, lin_m)):
        ok = lin is not None and shift is not None and f is not None and f0 is not None
        out[f"linear_error_{kind}"] = f0 / lin - 1.0 if ok else None  # type: ignore[operator]
        out[f"amplitude_error_{kind}"] = (f / f0 - 1.0) - shift if ok else None  # type: ignore[operator]
    return out


def _largest(values: list[float | None]) -> float | None:
    found = [abs(x) for x in values if x is not None]
    return float(max(found)) if found else None


def _at_largest(rows: list[dict], key: str, beside: str) -> float | None:
    """``beside`` of the row where ``|key|`` is largest (the exact beam's uncertainty of
    the part whose largest error is reported)."""
    found = [r for r in rows if r.get(key) is not None]
    if not found:
        return None
    value = max(found, key=lambda r: abs(r[key])).get(beside)
    return None if value is None else float(value)


def _summarise(rows: list[dict], models: tuple[str, ...]) -> list[dict]:
    out = []
    for direction in DIRECTIONS:
        for model in models:
            sel = [r for r in rows if r["direction"] == direction and r["model"] == model]
            if not sel:
                continue
            for kind in ("single", "nmode"):
                err = [abs(r[f"error_{kind}"]) for r in sel if r[f"error_{kind}"] is not None]
                shift = [
                    abs(r[f"shift_error_{kind}"])
                    for r in sel
                    if r[f"shift_error_{kind}"] is not None
                ]
                cases = [
                    r
                    for r in sel
                    if r["trend_exact"] not in (None, 0) and r[f"trend_{kind}"] is not None
                ]
                agree = sum(r[f"trend_{kind}"] == r["trend_exact"] for r in cases)
                flat = sum(r[f"trend_{kind}"] == 0 for r in cases)
                out.append(
                    {
                        "direction": direction,
                        "model": model,
                        "kind": kind,
                        "n_points": len(err),
                        "max_abs_error": float(max(err)) if err else None,
                        "max_abs_shift_error": float(max(shift)) if shift else None,
                        "trend_cases": len(cases),
                        "trend_agreement": agree,
                        "trend_flat": flat,
                        "max_abs_linear_error": _largest(
                            [r.get(f"linear_error_{kind}") for r in sel]
                        ),
                        "max_abs_amplitude_error": _largest(
                            [r.get(f"amplitude_error_{kind}") for r in sel]
                        ),
                        "max_exact_uncertainty": _largest(
                            [r.get("exact_uncertainty") for r in sel]
                        ),
                        "max_exact_shift_uncertainty": _largest(
                            [r.get("exact_shift_uncertainty") for r in sel]
                        ),
                        "linear_error_uncertainty": _at_largest(
                            sel, f"linear_error_{kind}", "exact_uncertainty"
                        ),
                        "amplitude_error_uncertainty": _at_largest(
                            sel, f"amplitude_error_{kind}", "exact_shift_uncertainty"
                        ),
                    }
                )
    return out


def _pct(x: float) -> str:
    return f"{100.0 * x:.3g} %"


def _both(s: dict) -> str:
    """The frequency error, then the amplitude-dependence error, of one summary row."""
    shift = s["max_abs_shift_error"]
    text = _pct(shift) if shift is not None else "n/a"
    return f"{_pct(s['max_abs_error'])}; amplitude dependence {text}"


def verdicts(summary: list[dict], models: Sequence[str]) -> list[str]:
    """Sentences from the summary numbers: per direction and kind, the ranking by the
    largest frequency error (with the amplitude-dependence error beside it), the models
    whose frequency moves the other way from the exact beam's or not at all, and whether
    the uniform beam's verdict survives (:func:`uniform_verdict`).

    Examples
    --------
    >>> s = [
    ...     dict(direction="edge", model="PM", kind="single", n_points=2, max_abs_error=0.02,
    ...          max_abs_shift_error=0.01, trend_cases=2, trend_agreement=0, trend_flat=0),
    ...     dict(direction="edge", model="KM", kind="single", n_points=2, max_abs_error=0.001,
    ...          max_abs_shift_error=0.0005, trend_cases=2, trend_agreement=2, trend_flat=0),
    ... ]
    >>> print(verdicts(s, ["PM", "KM"])[0])  # doctest: +NORMALIZE_WHITESPACE
    Edgewise, single-mode: KM follows the exact beam best (largest error of the
    frequency 0.1 %; amplitude dependence 0.05 %), then PM (2 %; amplitude dependence 1 %).
    """
    out = []
    for direction in DIRECTIONS:
        for kind, kind_text in (("single", "single-mode"), ("nmode", "N-mode")):
            sel = [
                s
                for s in summary
                if s["direction"] == direction
                and s["kind"] == kind
                and s["model"] in models
                and s["max_abs_error"] is not None
            ]
            if not sel:
                continue
            key = "max_abs_shift_error"
            ranked = sorted(sel, key=lambda s: (s["max_abs_error"], s[key] or math.inf))
            best = ranked[0]
            where = "Flapwise" if direction == "flap" else "Edgewise"

            text = (
                f"{where}, {kind_text}: {best['model']} follows the exact beam best (largest "
                f"error of the frequency {_both(best)})"
            )
            rest = [f"{s['model']} ({_both(s)})" for s in ranked[1:]]
            out.append(text + (", then " + ", ".join(rest) if rest else "") + ".")
            for s in sel:
                opposite = s["trend_cases"] - s["trend_agreement"] - s["trend_flat"]
                if opposite:
                    out.append(
                        f"{where}, {kind_text}: {s['model']}'s frequency moves the other way "
                        f"from the exact beam's with amplitude in {opposite} of "
                        f"{s['trend_cases']} cases."
                    )
                if s["trend_flat"]:
                    out.append(
                        f"{where}, {kind_text}: {s['model']}'s frequency does not change with "
                        f"amplitude in {s['trend_flat']} of {s['trend_cases']} cases where the "
                        "exact beam's does."
                    )
            sentence = uniform_verdict(summary, direction, kind)
            if sentence:
                out.append(sentence)
    return out


def _ppm(x: float) -> str:
    """A small relative amount in ppm, a large one in %."""
    return f"{1e6 * x:.3g} ppm" if abs(x) < 1e-3 else _pct(x)


def split_sentences(summary: list[dict], models: Sequence[str]) -> list[str]:
    """Per direction and kind, how much of each model's error is linear and how much is
    the amplitude effect, each beside the exact beam's uncertainty of that part at the
    point of the largest error (sentences from the numbers; none where the exact points
    carry no linear limit).

    Parameters
    ----------
    summary : list of dict
        :attr:`BladeAdjudication.summary`.
    models : sequence of str
        Variant names, in the order to report.

    Returns
    -------
    list of str
        One sentence per direction and kind.

    Examples
    --------
    >>> s = [dict(direction="flap", model="KM", kind="single", max_abs_linear_error=1e-4,
    ...           max_abs_amplitude_error=2e-5, linear_error_uncertainty=3e-6,
    ...           amplitude_error_uncertainty=1e-6)]
    >>> print(split_sentences(s, ["KM"])[0])  # doctest: +NORMALIZE_WHITESPACE
    Flapwise, single-mode, largest error of each part (linear; amplitude effect), each
    +- the exact beam's uncertainty there: KM 100.0 +- 3 ppm; 20.0 +- 1 ppm.
    """

    def part(x: float, u: float | None) -> str:
        if u is None:
            return _ppm(x)
        if abs(x) < 1e-3 and u < 1e-3:
            return f"{1e6 * x:.1f} +- {1e6 * u:.2g} ppm"
        return f"{_ppm(x)} (+- {_ppm(u)})"

    out = []
    for direction in DIRECTIONS:
        for kind, kind_text in (("single", "single-mode"), ("nmode", "N-mode")):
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


def uniform_verdict(summary: list[dict], direction: str, kind: str = "single") -> str | None:
    """Whether the uniform beam's verdict (KM right; PM's amplitude trend wrong) survives in
    ``direction``: a sentence from the numbers, or ``None`` without KM and PM rows.

    It holds when KM has the smallest frequency error and PM's frequency moves the other
    way from the exact beam's in at least one case; the sentence also names the model with
    the smallest amplitude-dependence error, which the exact beam's own linear offset does
    not enter."""
    sel = {s["model"]: s for s in summary if s["direction"] == direction and s["kind"] == kind}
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
    pm_opposite = pm["trend_cases"] - pm["trend_agreement"] - pm["trend_flat"]
    pm_wrong = pm_opposite > 0
    where = "flapwise" if direction == "flap" else "edgewise"
    holds = km_best and pm_wrong
    parts = [
        f"KM {'has' if km_best else 'does not have'} the smallest frequency error "
        f"({_pct(km['max_abs_error'])})",
        f"PM's frequency moves the other way from the exact beam's in {pm_opposite} of "
        f"{pm['trend_cases']} cases",
    ]
    if shift_best is not None and km["max_abs_shift_error"] is not None:
        parts.append(
            "the smallest amplitude-dependence error is "
            + (
                f"KM's ({_pct(km['max_abs_shift_error'])})"
                if shift_best == "KM"
                else f"{shift_best}'s ({_pct(shifts[shift_best])}; KM "
                f"{_pct(km['max_abs_shift_error'])})"
            )
        )
    return (
        f"The uniform-beam verdict {'holds' if holds else 'does not hold'} {where} "
        f"({kind.replace('nmode', 'N-mode').replace('single', 'single-mode')}): "
        + "; ".join(parts)
        + "."
    )


def exact_points_from_json(data: Any) -> list[ExactBeamPoint]:
    """A list of :meth:`ExactBeamPoint.to_dict` records (or ``{"points": [...]}``)."""
    if isinstance(data, dict):
        data = data.get("points")
    if not isinstance(data, list):
        raise InputError("exact points: expected a list of point records")
    return [ExactBeamPoint.from_dict(d) for d in data]
