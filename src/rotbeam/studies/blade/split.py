"""Each model's error against an exact-beam table, split into its linear part and its
amplitude part, per mode and speed, with the exact beam's uncertainty of each.

The table of ``docs/blade-adjudication.md`` for every shipped blade: at the largest tip
deflection of each mode and speed, the exact beam's linear limit against the blade's
linear (Campbell) frequency that the models start on, its amplitude shift with its
uncertainty, and for each model the linear error ``f_model(0) / f_exact,linear - 1`` and
the amplitude error ``(f_model(A)/f_model(0) - 1) - shift_exact(A)``
(:func:`rotbeam.frequency.blade_adjudication.adjudicate_blade`); part of the blade study,
which writes it into the docs.
"""

from __future__ import annotations

from typing import Any

from ...blade.description import Blade
from ...frequency.blade_adjudication import (
    BladeAdjudication,
    adjudicate_blade,
    exact_points_from_json,
)
from .verdicts import split_sentences, verdicts

__all__ = [
    "SPLIT_MODELS",
    "campbell_of",
    "split_adjudication",
    "split_rows",
    "split_markdown",
    "split_section",
]

SPLIT_MODELS = ("PM", "KM")
"""The models of the table: PM (the paper's choice) and KM (the uniform beam's winner)."""


def split_adjudication(
    blade: Blade, table: dict[str, Any], *, n_modes: int = 6
) -> BladeAdjudication:
    """Every model against every point of ``table`` (single-mode and ``n_modes``-mode).

    Parameters
    ----------
    blade : Blade
        The blade of the table.
    table : dict
        An exact-beam table (:func:`~rotbeam.reference.blade_table.load_exact_table`).
    n_modes : int
        Basis modes of the N-mode models.

    Returns
    -------
    BladeAdjudication
        The adjudication.
    """
    return adjudicate_blade(blade, exact_points_from_json(table), n_modes=n_modes)


def split_rows(adjudication: BladeAdjudication) -> list[dict[str, Any]]:
    """One record per mode and speed at its largest tip deflection (module docstring).

    Parameters
    ----------
    adjudication : BladeAdjudication
        :func:`split_adjudication`'s result.

    Returns
    -------
    list of dict
        ``mode, rpm, tip_deflection_m, linear_offset`` (exact linear limit over the
        Campbell frequency, minus 1), ``exact_shift, exact_shift_uncertainty,
        exact_uncertainty`` and per model and kind ``<model>_<kind>_linear`` and
        ``<model>_<kind>_amplitude`` (kinds ``1`` and ``N``).
    """
    out: list[dict[str, Any]] = []
    keys = dict.fromkeys((r["mode"], r["rpm"]) for r in adjudication.rows)
    for mode, rpm in keys:
        rows = [r for r in adjudication.rows if r["mode"] == mode and r["rpm"] == rpm]
        tip = max(r["tip_deflection_m"] for r in rows)
        at = [r for r in rows if r["tip_deflection_m"] == tip]
        first = at[0]
        exact_linear = first.get("exact_linear_hz")
        rec: dict[str, Any] = {
            "mode": mode,
            "rpm": rpm,
            "tip_deflection_m": tip,
            "exact_hz": first["exact_hz"],
            "exact_shift": first.get("exact_shift"),
            "exact_shift_uncertainty": first.get("exact_shift_uncertainty"),
            "exact_uncertainty": first.get("exact_uncertainty"),
            "exact_linear_hz": exact_linear,
        }
        for r in at:
            for kind, name in (("single", "1"), ("nmode", "N")):
                rec[f"{r['model']}_{name}_linear"] = r.get(f"linear_error_{kind}")
                rec[f"{r['model']}_{name}_amplitude"] = r.get(f"amplitude_error_{kind}")
        out.append(rec)
    return out


def campbell_of(table: dict[str, Any]) -> dict[tuple[str, float], float]:
    """``(mode label, rpm) -> the blade's Campbell frequency (Hz)`` from a table's runs.

    Parameters
    ----------
    table : dict
        An exact-beam table.

    Returns
    -------
    dict
        The linear frequencies the models start on.
    """
    return {(r["label"], float(r["rpm"])): float(r["campbell_frequency_hz"]) for r in table["runs"]}


def _ppm(x: float | None) -> str:
    return "-" if x is None else f"{1e6 * x:+.0f}"


def split_markdown(
    rows: list[dict[str, Any]], length: float, campbell: dict[tuple[str, float], float]
) -> str:
    """Markdown table of :func:`split_rows` (ppm throughout).

    Parameters
    ----------
    rows : list of dict
        :func:`split_rows`' records.
    length : float
        Blade length (m), for the deflection in % of L.
    campbell : dict
        ``(mode label, rpm) -> Campbell frequency (Hz)``.

    Returns
    -------
    str
        The table: mode, speed, deflection, the exact beam's linear offset from the
        Campbell frequency, its shift (+- uncertainty), and each of
        :data:`SPLIT_MODELS`' linear and amplitude errors, single-mode (1) and N-mode (N).
    """
    head = ["mode", "rpm", "tip (% of L)", "exact linear / Campbell - 1", "exact shift"]
    for m in SPLIT_MODELS:
        head += [f"{m} 1 linear", f"{m} 1 amplitude", f"{m} N amplitude"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        c = campbell.get((r["mode"], r["rpm"]))
        offset = None if c is None or r["exact_linear_hz"] is None else r["exact_linear_hz"] / c - 1
        unc = r["exact_shift_uncertainty"]
        shift = (
            "-"
            if r["exact_shift"] is None
            else (
                f"{1e6 * r['exact_shift']:+.1f} +- {1e6 * unc:.1f}"
                if unc is not None
                else f"{1e6 * r['exact_shift']:+.1f}"
            )
        )
        cells = [
            r["mode"],
            f"{r['rpm']:g}",
            f"{100 * r['tip_deflection_m'] / length:g}",
            _ppm(offset),
            shift,
        ]
        for m in SPLIT_MODELS:
            cells += [
                _ppm(r.get(f"{m}_1_linear")),
                _ppm(r.get(f"{m}_1_amplitude")),
                _ppm(r.get(f"{m}_N_amplitude")),
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def split_section(blade: Blade, table: dict[str, Any], *, with_verdicts: bool) -> str:
    """The generated part of a blade's section in ``docs/blade-adjudication.md``.

    Parameters
    ----------
    blade : Blade
        The blade of ``table``.
    table : dict
        Its exact-beam table.
    with_verdicts : bool
        Also list the adjudication's verdict sentences (the NREL 5MW page has them from
        its own generated section).

    Returns
    -------
    str
        Markdown: the split table (:func:`split_markdown`), then the verdicts.
    """
    adj = split_adjudication(blade, table)
    text = split_markdown(split_rows(adj), blade.length, campbell_of(table))
    if with_verdicts:
        said = verdicts(adj, blade.length) + split_sentences(adj)
        text += "\n**Verdicts** (each sentence generated from the numbers):\n\n"
        text += "".join(f"- {v}\n" for v in said)
    return text
