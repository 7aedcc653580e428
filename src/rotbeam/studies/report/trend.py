"""How a frequency moves with amplitude: one classifier, one threshold, one encoding.

Both reports ask the same question of their numbers: does this frequency rise with the
vibration amplitude (hardening), fall (softening), or stay put? The paper's backbones and
response curves, and the blade adjudication's exact-beam points and model values, are
all classified here by :func:`classify` of the relative change ``f(A) / f(A_0) - 1``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["KINDS", "TREND_TOLERANCE", "Trend", "amplitude_trend", "classify", "moves"]

TREND_TOLERANCE = 5e-5
"""A relative frequency change smaller than this (0.005 %) is "nearly constant".

Why this value: the exact beam's frequency changes with deflection are converged to
about 5e-5 (the blade reference's convergence study), so a smaller change is not
resolved; and a curve that changes less is flat in every figure (the paper's KPM mode-1
backbone, -4.3e-5 over ``A <= 0.3``). Every change rotbeam classifies as hardening or
softening is at least 1.5 times this (the NREL 5MW 1st edge at 5 % of L: +7.4e-5)."""

KINDS = ("hardening", "softening", "nearly constant", "undetermined")
"""The encoding of a trend (the words the reports print)."""

_WAY = {"hardening": "rises", "softening": "falls", "nearly constant": "stays", "undetermined": "?"}


def classify(change: float | None, tolerance: float = TREND_TOLERANCE) -> str:
    """The trend of a relative frequency change ``f / f_0 - 1``.

    Parameters
    ----------
    change : float or None
        The relative change (-); ``None`` or NaN: no value.
    tolerance : float
        Below this in magnitude: ``"nearly constant"``.

    Returns
    -------
    str
        One of :data:`KINDS`.

    Examples
    --------
    >>> classify(0.01), classify(-0.01), classify(1e-6), classify(None)
    ('hardening', 'softening', 'nearly constant', 'undetermined')
    """
    if change is None or not np.isfinite(change):
        return "undetermined"
    if change > tolerance:
        return "hardening"
    if change < -tolerance:
        return "softening"
    return "nearly constant"


def moves(kind: str) -> str:
    """The verb of a trend: ``"rises"``, ``"falls"``, ``"stays"`` (``"?"`` undetermined).

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.

    Returns
    -------
    str
        The verb.
    """
    return _WAY[kind]


@dataclass(frozen=True)
class Trend:
    """How a frequency-versus-amplitude curve bends.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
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
        """The fields as a dict (``summary.json``).

        Returns
        -------
        dict
            Field name to value.
        """
        return asdict(self)


def amplitude_trend(amplitude: np.ndarray, frequency: np.ndarray) -> Trend:
    """Hardening/softening of a curve ``frequency(amplitude)`` from its finite values.

    Parameters
    ----------
    amplitude : ndarray
        Amplitudes, increasing.
    frequency : ndarray
        Frequencies there (NaN: no value).

    Returns
    -------
    Trend
        :func:`classify` of the change from the first to the last finite value.
    """
    a = np.asarray(amplitude, dtype=float)
    f = np.asarray(frequency, dtype=float)
    ok = np.isfinite(f)
    if ok.sum() < 2:
        nan = float("nan")
        return Trend("undetermined", nan, nan, nan, nan, False)
    a, f = a[ok], f[ok]
    rel = float(f[-1] / f[0] - 1.0)
    d = np.diff(f)
    monotonic = bool(np.all(d >= -1e-12 * abs(f[0])) or np.all(d <= 1e-12 * abs(f[0])))
    return Trend(classify(rel), float(f[0]), float(f[-1]), float(a[-1]), rel, monotonic)
