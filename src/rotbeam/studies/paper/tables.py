"""Tables 1 and 2 of the paper as data, and rotbeam's coefficient and linear tables.

Each function returns a :class:`Table` (header + rows) that the study writes as CSV
and the report renders as HTML; nothing here is typed in by hand: Table 1 is
:data:`rotbeam.VARIANTS`, Table 2 is :data:`rotbeam.TABLE2` (or the user's beam).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ...blade.description import Blade
from ...coefficients.betas import BETA_NAMES, mode_coefficients
from ...models.linear import critical_speed_ratio, linear_frequencies
from ...models.single import hub_beam_model
from ...models.variants import VARIANTS

__all__ = ["Table", "coefficient_table", "linear_table", "table1", "table2"]


@dataclass(frozen=True)
class Table:
    """A titled table of plain values (written as CSV and shown in the report).

    Parameters
    ----------
    name : str
        File stem.
    title : str
        Caption.
    header : tuple of str
        Column names.
    rows : tuple of tuple
        One tuple of plain values per row.
    """

    name: str
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple, ...]


def table1() -> Table:
    """Table 1: which of beta_6 ... beta_13 each model keeps (1) or drops (0).

    Returns
    -------
    Table
        One row per model, from :data:`rotbeam.VARIANTS`.
    """
    kept = BETA_NAMES[5:]
    rows = tuple(
        (v.name, v.description, *(0 if b in v.vanishing else 1 for b in kept))
        for v in VARIANTS.values()
    )
    return Table(
        "table1",
        "Table 1. The four models: nonlinear coefficients kept (1) or dropped (0)",
        ("model", "description", *kept),
        rows,
    )


def table2(beam: Blade) -> Table:
    """Table 2: the beam and hub properties (SI units), with derived scales.

    Parameters
    ----------
    beam : Blade
        Beam and hub (SI units).

    Returns
    -------
    Table
        Quantity, value and unit per row.
    """
    rows = (
        ("beam length l", beam.length, "m"),
        ("flexural rigidity EI", beam.flexural_rigidity, "N m^2"),
        ("mass per length rho", beam.mean_mass_per_length, "kg/m"),
        ("hub radius R_H", beam.hub_radius, "m"),
        ("hub mass M_H", beam.hub_mass, "kg"),
        ("hub inertia I_H", beam.hub_inertia_value, "kg m^2"),
        ("beta^2 = EI/(rho l^4)", beam.beta_squared, "s^-2"),
        ("delta = R_H/l", beam.delta, "-"),
    )
    return Table("table2", "Table 2. Beam and hub properties", ("quantity", "value", "unit"), rows)


def coefficient_table(beam: Blade, modes: Sequence[int]) -> Table:
    """beta_1 ... beta_13, k_i and omega_n per mode (corrected definitions, errata E1-E4).

    Parameters
    ----------
    beam : Blade
        Beam and hub (SI units).
    modes : sequence of int
        Cantilever mode indices.

    Returns
    -------
    Table
        One row per mode; ``omega_n`` in rad/s, the rest dimensionless.
    """
    rows = []
    for mode in modes:
        c = mode_coefficients(mode, beam)
        rows.append((mode, c.k, c.omega_n, *(c.beta(i) for i in range(1, 14))))
    return Table(
        "coefficients",
        "Coefficients beta_1 ... beta_13 per mode (corrected)",
        ("mode", "k", "omega_n_rad_s", *BETA_NAMES),
        tuple(rows),
    )


def linear_table(
    beam: Blade, models: Sequence[str], modes: Sequence[int], speed_ratio: float
) -> Table:
    """Linear frequency ratios at ``speed_ratio``, held and free hub, and critical speeds.

    Parameters
    ----------
    beam : Blade
        Beam and hub (SI units).
    models : sequence of str
        Variant names.
    modes : sequence of int
        Cantilever mode indices.
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).

    Returns
    -------
    Table
        Per model and mode: ``omega / omega_n`` with the hub held and free, the critical
        speed ratio and the mass-matrix definiteness limit (empty where none).
    """
    rows = []
    for mode in modes:
        for name in models:
            m = hub_beam_model(name, mode, beam)
            held = linear_frequencies(m, [speed_ratio], hub="held").frequency_ratio[0]
            free = linear_frequencies(m, [speed_ratio], hub="free").frequency_ratio[0]
            crit = critical_speed_ratio(m)
            limit = m.mass_definite_limit()
            rows.append((name, mode, _num(held), _num(free), _num(crit), _num(limit)))
    return Table(
        "linear",
        f"Linear frequency ratio omega/omega_n at Omega = {speed_ratio:g}; "
        "critical speed ratio; amplitude where the eq. (36) mass matrix stops "
        "being positive definite",
        ("model", "mode", "held_hub", "free_hub", "critical_speed_ratio", "mass_definite_limit"),
        tuple(rows),
    )


def _num(x: float | None) -> float | str:
    """CSV cell: a finite float, or an empty string for none."""
    return "" if x is None or not math.isfinite(x) else float(x)
