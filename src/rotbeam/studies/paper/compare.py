"""Classify computed curves and phrase the comparison with the paper from the numbers."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["Trend", "amplitude_trend", "fmt", "verdict"]

TREND_TOLERANCE = 1e-3
"""Relative frequency change over the amplitude range below which a curve is 'nearly
constant' rather than hardening or softening."""


@dataclass(frozen=True)
class Trend:
    """How a frequency-versus-amplitude curve bends.

    Attributes
    ----------
    kind : str
        ``"hardening"``, ``"softening"``, ``"nearly constant"`` or ``"undetermined"``.
    f0, f_end : float
        Frequency ratio at the smallest and largest amplitude with a value.
    a_end : float
        That largest amplitude.
    relative_change : float
        ``f_end / f0 - 1``.
    monotonic : bool
        Whether the curve moves one way only.
    """

    kind: str
    f0: float
    f_end: float
    a_end: float
    relative_change: float
    monotonic: bool

    def as_dict(self) -> dict:
        return asdict(self)


def amplitude_trend(
    amplitude: np.ndarray, frequency: np.ndarray, tolerance: float = TREND_TOLERANCE
) -> Trend:
    """Hardening/softening of ``frequency(amplitude)`` from its finite values."""
    a = np.asarray(amplitude, dtype=float)
    f = np.asarray(frequency, dtype=float)
    ok = np.isfinite(f)
    if ok.sum() < 2:
        return Trend("undetermined", float("nan"), float("nan"), float("nan"), float("nan"), False)
    a, f = a[ok], f[ok]
    rel = float(f[-1] / f[0] - 1.0)
    d = np.diff(f)
    monotonic = bool(np.all(d >= -1e-12 * abs(f[0])) or np.all(d <= 1e-12 * abs(f[0])))
    if rel > tolerance:
        kind = "hardening"
    elif rel < -tolerance:
        kind = "softening"
    else:
        kind = "nearly constant"
    return Trend(kind, float(f[0]), float(f[-1]), float(a[-1]), rel, monotonic)


def verdict(computed: str, paper: str | None) -> str:
    """``"agrees"``/``"differs"`` wording of a computed trend against the paper's."""
    if paper is None:
        return "(the paper states no trend)"
    if computed == paper:
        return f"the paper also reports {paper}: agrees"
    return f"the paper reports {paper}: differs"


def fmt(x: float | None, digits: int = 4) -> str:
    """A number for a sentence (``n/a`` for none or NaN)."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"
