"""The numbers of a sentence: values, percentages, counts of cases, agree or differ.

Both reports write their findings with these, so a relative error is printed as a
percentage everywhere (never as a fraction beside a percentage in the text) and a
verdict always says how many cases it rests on.
"""

from __future__ import annotations

import numpy as np

__all__ = ["cases", "fmt", "pct", "ppm", "signed_pct", "verdict"]


def fmt(x: float | None, digits: int = 4) -> str:
    """A number for a sentence (``n/a`` for none or NaN).

    Parameters
    ----------
    x : float or None
        The value.
    digits : int
        Significant digits.

    Returns
    -------
    str
        E.g. ``"1.179"``.

    Examples
    --------
    >>> fmt(1.178853), fmt(None), fmt(float("nan"))
    ('1.179', 'n/a', 'n/a')
    """
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def pct(fraction: float | None, digits: int = 3) -> str:
    """A relative quantity (a fraction) as a percentage: ``0.0705 -> "7.05 %"``.

    Parameters
    ----------
    fraction : float or None
        The relative value (-).
    digits : int
        Significant digits.

    Returns
    -------
    str
        The percentage with its sign only when negative, or ``"n/a"``.

    Examples
    --------
    >>> pct(0.0705), pct(-0.002), pct(None)
    ('7.05 %', '-0.2 %', 'n/a')
    """
    if fraction is None or not np.isfinite(fraction):
        return "n/a"
    return f"{100.0 * fraction:.{digits}g} %"


def ppm(fraction: float, digits: int = 3) -> str:
    """A small relative quantity in ppm, a large one (>= 1e-3) in %.

    Parameters
    ----------
    fraction : float
        The relative value (-).
    digits : int
        Significant digits.

    Returns
    -------
    str
        E.g. ``"332 ppm"`` or ``"1.2 %"``.

    Examples
    --------
    >>> ppm(3.324e-4), ppm(0.012)
    ('332 ppm', '1.2 %')
    """
    return f"{1e6 * fraction:.{digits}g} ppm" if abs(fraction) < 1e-3 else pct(fraction, digits)


def signed_pct(fraction: float | None, digits: int = 3) -> str:
    """As :func:`pct` with the sign always written: ``"+7.05 %"``.

    Parameters
    ----------
    fraction : float or None
        The relative value (-).
    digits : int
        Significant digits.

    Returns
    -------
    str
        E.g. ``"+7.05 %"``, ``"-0.2 %"``, ``"n/a"``.
    """
    if fraction is None or not np.isfinite(fraction):
        return "n/a"
    return f"{100.0 * fraction:+.{digits}g} %"


def cases(k: int, n: int, what: str = "cases") -> str:
    """``"3 of 12 cases"``: how many of how many, in words.

    Parameters
    ----------
    k, n : int
        How many of how many.
    what : str
        What is counted (plural).

    Returns
    -------
    str
        The phrase.

    Examples
    --------
    >>> cases(3, 12), cases(1, 1, "points")
    ('3 of 12 cases', '1 of 1 points')
    """
    return f"{k} of {n} {what}"


def verdict(computed: str, paper: str | None) -> str:
    """``"agrees"``/``"differs"`` wording of a computed trend against the paper's.

    Parameters
    ----------
    computed : str
        rotbeam's trend (:data:`~.trend.KINDS`).
    paper : str or None
        The paper's; ``None`` when it states none.

    Returns
    -------
    str
        E.g. ``"the paper also reports hardening: agrees"``.
    """
    if paper is None:
        return "(the paper states no trend)"
    if computed == paper:
        return f"the paper also reports {paper}: agrees"
    return f"the paper reports {paper}: differs"
