r"""The four ways to account for axial shortening: rows of the paper's Table 1.

A variant is data: the betas (single mode) or the tensors of the same names (N modes)
that it sets to zero. Every model form of :mod:`rotbeam.models` applies it through
:func:`effective` (single mode) or by zeroing the named tensors, once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..coefficients.betas import Coefficients
from ..errors import InputError

__all__ = ["VARIANTS", "Variant", "effective", "variant"]


@dataclass(frozen=True)
class Variant:
    """A way to account for axial shortening: the betas it sets to zero (Table 1).

    Parameters
    ----------
    name : str
        Model name: ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    vanishing : frozenset of str
        Names of the coefficients (``"beta6"`` ... ``"beta13"``) the model drops.
    description : str
        One line saying what the model keeps.
    """

    name: str
    vanishing: frozenset[str]
    description: str


VARIANTS: dict[str, Variant] = {
    v.name: v
    for v in (
        Variant(
            "CM",
            frozenset(f"beta{i}" for i in range(6, 14)),
            "consistent model: no axial shortening, linear bending",
        ),
        Variant(
            "PM",
            frozenset(f"beta{i}" for i in range(9, 14)),
            "potential-energy model: shortening times centrifugal force in V",
        ),
        Variant(
            "KM",
            frozenset({"beta7", "beta8"}),
            "kinetic-energy model: shortening in the position vector",
        ),
        Variant("KPM", frozenset(), "both: shortening in T and in V"),
    )
}
"""Table 1 of the paper, keyed by model name."""


def variant(name: str | Variant) -> Variant:
    """Look up a variant by name (case-insensitive).

    Parameters
    ----------
    name : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``, or a :class:`Variant` (returned as is).

    Returns
    -------
    Variant
        The row of Table 1.

    Raises
    ------
    InputError
        If the name is not one of the four models.
    """
    if isinstance(name, Variant):
        return name
    try:
        return VARIANTS[str(name).upper()]
    except KeyError:
        raise InputError(f"model: must be one of {', '.join(VARIANTS)}, got {name!r}") from None


def effective(coeffs: Coefficients, model: str | Variant) -> Coefficients:
    """``coeffs`` with the betas that ``model`` drops set to zero (Table 1).

    Parameters
    ----------
    coeffs : Coefficients
        All thirteen coefficients of one mode (:func:`rotbeam.mode_coefficients`).
    model : str or Variant
        The axial-shortening model.

    Returns
    -------
    Coefficients
        A copy with the model's vanishing betas equal to 0.
    """
    var = variant(model)
    zeros: dict[str, Any] = {name: 0.0 for name in var.vanishing}
    return replace(coeffs, **zeros)
