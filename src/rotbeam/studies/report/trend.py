r"""How a frequency moves with amplitude: one classifier, one threshold, one encoding.

Both reports ask the same question of their numbers: does this frequency rise with the
vibration amplitude (hardening), fall (softening), or stay put? The paper's backbones and
response curves, and the blade adjudication's exact-beam points and model values, are
all classified here, by :func:`classify`, from the relative change
:math:`f(A)/f(A_0) - 1` between two amplitudes.

The measure is the change per unit squared amplitude, the backbone coefficient

.. math::
    \kappa = \frac{f(A)/f(A_0) - 1}{(A^2 - A_0^2)/L^2},

with the tip amplitudes in units of the beam length :math:`L` (:func:`coefficient`): a
backbone starts as :math:`f \approx f_0 (1 + \kappa A^2/L^2)`, so :math:`\kappa` does not
depend on how far the amplitudes go, and the paper's backbones (to ``A = 0.3 L``) and a
blade's points (1 to 10 % of L) are measured on one scale.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "KINDS",
    "TREND_TOLERANCE",
    "Trend",
    "amplitude_trend",
    "classify",
    "coefficient",
    "moves",
]

TREND_TOLERANCE = 3e-3
r"""A backbone coefficient :math:`|\kappa|` below this is "nearly constant".

Why this value: such a curve changes its frequency by less than 3e-5 at a tip deflection
of 10 % of the length, below the 5e-5 to which the exact beam's changes with deflection
are converged (the blade reference's convergence study), so its sign is not resolved.
Every coefficient rotbeam's reports classify lies at least a factor 1.7 from it: the
paper's KPM mode-1 backbone (-4.8e-4) and its first-order time transformation (1.8e-3)
below, the KM mode-1 response curve (6.0e-3) and the NREL 5MW 1st edge (0.03) above."""

KINDS = ("hardening", "softening", "nearly constant", "undetermined")
"""The encoding of a trend (the words the reports print)."""

_WAY = {"hardening": "rises", "softening": "falls", "nearly constant": "stays", "undetermined": "?"}


def coefficient(change: float | None, amplitude: float, reference: float = 0.0) -> float | None:
    """The backbone coefficient ``kappa`` of a relative change between two amplitudes.

    Parameters
    ----------
    change : float or None
        ``f(A) / f(A_0) - 1`` (-).
    amplitude, reference : float
        ``A`` and ``A_0`` (-), tip amplitudes in units of the beam length.

    Returns
    -------
    float or None
        ``change / (A^2 - A_0^2)``; ``None`` without a change or with ``A = A_0``.
    """
    span = amplitude * amplitude - reference * reference
    if change is None or not np.isfinite(change) or span == 0.0:
        return None
    return float(change) / span


def classify(change: float | None, amplitude: float, reference: float = 0.0) -> str:
    """The trend of a relative frequency change between two amplitudes.

    Parameters
    ----------
    change : float or None
        ``f(A) / f(A_0) - 1`` (-); ``None`` or NaN: no value.
    amplitude, reference : float
        ``A`` and ``A_0`` (-), tip amplitudes in units of the beam length.

    Returns
    -------
    str
        One of :data:`KINDS`: ``"nearly constant"`` when ``|kappa|`` is below
        :data:`TREND_TOLERANCE`.

    Examples
    --------
    >>> classify(0.01, 0.3), classify(-0.01, 0.3), classify(1e-5, 0.3), classify(None, 0.3)
    ('hardening', 'softening', 'nearly constant', 'undetermined')
    """
    kappa = coefficient(change, amplitude, reference)
    if kappa is None:
        return "undetermined"
    if kappa > TREND_TOLERANCE:
        return "hardening"
    if kappa < -TREND_TOLERANCE:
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
        Tip amplitudes in units of the beam length (-), increasing.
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
    kind = classify(rel, float(a[-1]), float(a[0]))
    return Trend(kind, float(f[0]), float(f[-1]), float(a[-1]), rel, monotonic)
