"""Frequency of a free-vibration record: zero crossings, with an FFT cross-check.

Shared by the Exudyn reference and the reduced-model time integrations, so both
are measured the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MeasuredFrequency", "measure_frequency"]


@dataclass(frozen=True)
class MeasuredFrequency:
    """The fundamental angular frequency of a record.

    Attributes
    ----------
    omega : float
        Angular frequency (rad per unit of ``t``); NaN when ``status != "ok"``.
    crossings : int
        Zero crossings used.
    spread : float
        Relative spread (max - min)/mean of the half periods: ~0 for a clean
        single-harmonic-like record, large when other modes are mixed in.
    amplitude : float
        ``max |y - mean|`` over the record.
    omega_fft : float
        Peak of the Hann-windowed spectrum (parabolic interpolation); coarse.
    status, message : str
        ``"ok"`` or ``"too-few-crossings"`` / ``"irregular"``.
    """

    omega: float
    crossings: int
    spread: float
    amplitude: float
    omega_fft: float
    status: str
    message: str

    @property
    def success(self) -> bool:
        return self.status == "ok"


def _fft_peak(t: np.ndarray, y: np.ndarray) -> float:
    n = y.size
    if n < 8:
        return float("nan")
    dt = (t[-1] - t[0]) / (n - 1)
    pad = 8 * (1 << int(math.ceil(math.log2(n))))
    spec = np.abs(np.fft.rfft(y * np.hanning(n), pad))
    i = int(np.argmax(spec[1:])) + 1
    if 1 <= i < spec.size - 1:
        a, b, c = spec[i - 1], spec[i], spec[i + 1]
        den = a - 2 * b + c
        i = i + (0.5 * (a - c) / den if den != 0 else 0.0)
    return 2.0 * math.pi * i / (pad * dt)


def measure_frequency(t: np.ndarray, y: np.ndarray, *, max_spread: float = 0.25
                      ) -> MeasuredFrequency:
    """Fundamental frequency of ``y(t)`` from its zero crossings about the mean.

    Crossings are located by cubic interpolation through the four samples around
    each sign change; the period is ``2 (t_last - t_first) / (n - 1)`` over the
    ``n`` crossings, i.e. an average over whole half cycles.

    Parameters
    ----------
    t, y : ndarray
        Uniformly or non-uniformly sampled record.
    max_spread : float
        Half-period spread above which the record is flagged ``"irregular"``.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    y0 = y - 0.5 * (y.max() + y.min())
    amp = float(np.max(np.abs(y - y.mean()))) if y.size else 0.0
    omega_fft = _fft_peak(t, y - y.mean())
    idx = np.nonzero(np.signbit(y0[:-1]) != np.signbit(y0[1:]))[0]
    roots = []
    for i in idx:
        lo, hi = max(i - 1, 0), min(i + 3, y0.size)
        tt, yy = t[lo:hi], y0[lo:hi]
        if tt.size >= 4:
            poly = np.polynomial.Polynomial.fit(tt, yy, 3)
            cand = [r.real for r in poly.roots() if abs(r.imag) < 1e-12 * (1 + abs(r))
                    and t[i] <= r.real <= t[i + 1]]
            if cand:
                roots.append(cand[0])
                continue
        roots.append(t[i] - y0[i] * (t[i + 1] - t[i]) / (y0[i + 1] - y0[i]))
    roots = np.asarray(roots)
    if roots.size < 3:
        return MeasuredFrequency(float("nan"), int(roots.size), float("nan"), amp, omega_fft,
                                 "too-few-crossings",
                                 f"only {roots.size} zero crossings; record too short")
    halves = np.diff(roots)
    spread = float((halves.max() - halves.min()) / halves.mean())
    omega = math.pi * (roots.size - 1) / (roots[-1] - roots[0])
    if spread > max_spread:
        return MeasuredFrequency(omega, int(roots.size), spread, amp, omega_fft, "irregular",
                                 f"half periods spread by {spread:.2f} (> {max_spread}):"
                                 " other modes mixed in; zero-crossing value unreliable")
    return MeasuredFrequency(omega, int(roots.size), spread, amp, omega_fft, "ok",
                             "zero crossings")
