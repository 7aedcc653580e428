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
* the amplitude change ``f(A)/f(A_0) - 1`` of the exact beam and of each model, from
  which the report engine classifies the trends (:mod:`rotbeam.studies.report.trend`);
* where the exact point carries its own linear limit and amplitude shift (the exact rod
  does), the split of the error: the *linear error* ``f_model(0) / f_exact,linear - 1``
  (what no shortening term changes) and the *amplitude error*
  ``(f_model(A) / f_model(0) - 1) - (f_exact(A) / f_exact,linear - 1)`` (the shortening
  terms alone), each beside the exact beam's uncertainty of that part.

This module computes numbers only; the verdict sentences are the blade study's
(:mod:`rotbeam.studies.blade.verdicts`), built from these numbers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .. import status as STATUS
from ..blade.description import Blade
from ..errors import InputError
from ..models.variants import VARIANTS, variant
from ..modes.fem import Discretisation
from .blade import basis_at, blade_backbone
from .blade_points import DIRECTIONS, ExactBeamPoint

__all__ = ["BladeAdjudication", "adjudicate_blade", "exact_points_from_json"]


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
        shift_error_nmode, change_exact, change_single, change_nmode, status_single,
        status_nmode``; the errors and changes are relative (-), the changes
        ``f(A)/f(A_0) - 1`` (``None`` at ``A_0`` itself); and where the exact point has
        them ``exact_linear_hz, exact_shift, exact_uncertainty, exact_shift_uncertainty,
        linear_error_single, linear_error_nmode, amplitude_error_single,
        amplitude_error_nmode`` (module docstring).
    summary : list of dict
        Per (direction, model, kind): ``max_abs_error``, ``max_abs_shift_error``,
        ``n_points``, ``max_abs_linear_error``, ``max_abs_amplitude_error``, the exact
        beam's largest uncertainties ``max_exact_uncertainty``,
        ``max_exact_shift_uncertainty`` and its uncertainty where each largest error is,
        ``linear_error_uncertainty``, ``amplitude_error_uncertainty`` (``None`` without
        them).
    skipped : list of dict
        Exact points without a value, with their status.
    """

    blade: str
    models: tuple[str, ...]
    n_modes: int
    rows: list[dict[str, Any]]
    summary: list[dict[str, Any]]
    skipped: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record.

        Returns
        -------
        dict
            ``blade``, ``models``, ``n_modes``, ``rows``, ``summary``, ``skipped``.
        """
        return {
            "blade": self.blade,
            "models": list(self.models),
            "n_modes": self.n_modes,
            "rows": self.rows,
            "summary": self.summary,
            "skipped": self.skipped,
        }

    def header(self) -> list[str]:
        """Column names of :meth:`table_rows`.

        Returns
        -------
        list of str
            The keys of a row.
        """
        return list(self.rows[0]) if self.rows else []

    def table_rows(self) -> list[list]:
        """The rows as lists (for a CSV file).

        Returns
        -------
        list of list
            One list of values per row.
        """
        return [list(r.values()) for r in self.rows]


def _hz(point: ExactBeamPoint) -> float:
    """The frequency of a usable point (``ok`` points always carry one)."""
    if point.frequency_hz is None:
        raise InputError(f"exact-beam point {point.label} at {point.rpm} rpm: no frequency_hz")
    return float(point.frequency_hz)


def _change(f0: float | None, f: float | None) -> float | None:
    return None if f0 is None or f is None else f / f0 - 1.0


def adjudicate_blade(
    blade: Blade,
    points: Sequence[ExactBeamPoint],
    *,
    models: Sequence[str] = tuple(VARIANTS),
    n_modes: int = 6,
    nmode: bool = True,
    discretisation: Discretisation = Discretisation(),
    progress: Callable[[int, int], None] | None = None,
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
    discretisation : Discretisation
        Finite-element mesh of the blade's modes.
    progress : callable, optional
        ``progress(done, total)`` before each (speed, mode) group, ``done`` of them
        finished.

    Returns
    -------
    BladeAdjudication
        Errors and amplitude changes of every model at every point.
    """
    names = tuple(variant(m).name for m in models)
    if not points:
        raise InputError("points: need at least one exact-beam point")
    skipped = [p.to_dict() for p in points if not p.ok]
    good = [p for p in points if p.ok]
    rows: list[dict[str, Any]] = []
    groups = len({(p.rpm, p.label) for p in good})
    done = 0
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
            if progress is not None:
                progress(done, groups)  # groups finished so far
            done += 1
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
                            "change_exact": None if first else _change(exact0, ex),
                            "change_single": None if first else _change(s0, fs),
                            "change_nmode": None if first else _change(m0, fm),
                            "status_single": single.status[k + 1],
                            "status_nmode": (
                                multi.status[k + 1] if multi is not None else "skipped"
                            ),
                            **split,
                        }
                    )
    return BladeAdjudication(blade.name, names, n_modes, rows, _summarise(rows, names), skipped)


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
                out.append(
                    {
                        "direction": direction,
                        "model": model,
                        "kind": kind,
                        "n_points": len(err),
                        "max_abs_error": float(max(err)) if err else None,
                        "max_abs_shift_error": float(max(shift)) if shift else None,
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


def exact_points_from_json(data: Any) -> list[ExactBeamPoint]:
    """A list of :meth:`ExactBeamPoint.to_dict` records (or ``{"points": [...]}``)."""
    if isinstance(data, dict):
        data = data.get("points")
    if not isinstance(data, list):
        raise InputError("exact points: expected a list of point records")
    return [ExactBeamPoint.from_dict(d) for d in data]
