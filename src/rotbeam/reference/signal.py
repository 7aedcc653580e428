r"""Frequency of a free-vibration record: zero crossings, or a harmonic fit near the mode.

Shared by the Exudyn reference and the reduced-model time integrations, so both
are measured the same way.

A nonlinear free vibration released in (nearly) one mode shape also carries
other modes, driven by the quadratic Coriolis and inertia terms; zero crossings
of such a record are meaningless. Given the expected frequency, the record is
fitted (variable projection, :func:`scipy.optimize.least_squares`) by

.. math:: y(t) \approx c_0 + \sum_{h=1}^{3} (a_h\cos h\omega t + b_h\sin h\omega t)
          + \sum_j (c_j\cos\omega_j t + d_j\sin\omega_j t),

the ``omega_j`` being the other spectral peaks above 3 % of the largest; ``omega``
is the frequency of the dominant line near the mode. For a clean periodic record
it equals the zero-crossing value to round-off.

**Weighted fit.** Lines weaker than the floor (another mode the release excited, a
combination tone) are not fitted (with Blackman-Harris weights the floor is 0.1 %, found
on that window's spectrum); in a record of a few periods their leakage biases a
plain least-squares fit by up to ``1e-5`` (measured on a blade's flapwise record at
rated speed, 8 periods). With ``window="blackman-harris"`` the residuals are weighted
by the 4-term Blackman-Harris window (sidelobes below -92 dB), which confines each
unfitted line's leakage to a few bins around it: on the same record the weighted fit is
within 1e-6 of its long-record value after 8 periods and 2e-8 after 12.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..simulation.spectra import amplitude_spectrum, spectrum
from ..status import (
    FAILED,
    FIT_FAILED,
    IRREGULAR,
    MIXED,
    NOT_CONVERGED,
    OK,
    TOO_FEW_CROSSINGS,
    check,
)

__all__ = ["MeasuredFrequency", "measure_frequency"]

nan = float("nan")
_MAX_NFEV = 200
"""Cap on the harmonic fit's function evaluations (it converges in < 20)."""
_LINE_FLOOR = 0.03
"""Spectral lines below this fraction of the strongest are not fitted (module docstring)."""
_MAX_LINES = 24
"""Cap on the other-mode lines fitted besides the harmonics of the mode."""
_WEIGHTED_LINE_FLOOR = 1e-3
"""With Blackman-Harris weights, lines above this fraction of the mode's are fitted: the
window's sidelobes (below 3e-5) cannot pass for lines."""
_WEIGHTED_APART = 4.0
"""With Blackman-Harris weights, lines closer than this many bins to a harmonic are
inside its main lobe and not separable (the record is too short for them)."""
WINDOWS = ("rectangular", "hann", "blackman-harris")
"""Weights of the harmonic fit's residuals (module docstring)."""


def fit_weights(name: str, n: int) -> np.ndarray:
    """Square roots of the residual weights of the harmonic fit (module docstring).

    Parameters
    ----------
    name : str
        One of :data:`WINDOWS`.
    n : int
        Samples.

    Returns
    -------
    ndarray
        ``sqrt(w)`` per sample (the weighted residual is ``sqrt(w) (model - y)``).
    """
    if name not in WINDOWS:
        raise InputError(f"window: must be one of {', '.join(WINDOWS)}, got {name!r}")
    if name == "rectangular":
        return np.ones(n)
    x = 2.0 * math.pi * np.arange(n) / max(n - 1, 1)
    if name == "hann":
        w = 0.5 - 0.5 * np.cos(x)
    else:
        w = 0.35875 - 0.48829 * np.cos(x) + 0.14128 * np.cos(2 * x) - 0.01168 * np.cos(3 * x)
    return np.sqrt(np.maximum(w, 0.0))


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
        ``"ok"``; ``"mixed"`` (other modes in the record, spread above the limit:
        ``omega`` from the harmonic fit, usable but flagged); ``"irregular"``
        (mixed and no expected frequency given: zero-crossing value unreliable);
        ``"too_few_crossings"``; ``"fit_failed"``; ``"not_converged"`` (the fit hit its
        evaluation cap); ``"failed"`` (non-finite samples). See :mod:`rotbeam.status`.
    omega_zero : float
        Zero-crossing value (cross-check).
    mixing : float
        RMS of the fitted other-mode lines over the RMS of the record (-).
    """

    omega: float
    crossings: int
    spread: float
    amplitude: float
    omega_fft: float
    status: str
    message: str
    omega_zero: float = float("nan")
    mixing: float = 0.0

    def __post_init__(self) -> None:
        check(self.status)

    @property
    def success(self) -> bool:
        """A usable value (``"ok"`` or ``"mixed"``)."""
        return self.status in (OK, MIXED)


def _fft_peak(t: np.ndarray, y: np.ndarray) -> float:
    """Angular frequency of the dominant spectral line (the simulation spectra's peak)."""
    if y.size < 8:
        return float("nan")
    dt = (t[-1] - t[0]) / (y.size - 1)
    return 2.0 * math.pi * spectrum(y, dt, zero_padding=8).peak_frequency


class _Fit(NamedTuple):
    omega: float
    mixing: float
    status: str
    message: str


def _harmonic_fit(
    t: np.ndarray, y: np.ndarray, expected: float, harmonics: int = 3, window: str = "rectangular"
) -> _Fit:
    """``omega`` and ``mixing`` of the dominant line near ``expected`` (module docstring),
    with status ``ok``, ``fit_failed`` (no line near ``expected``, or a singular
    fit) or ``not_converged`` (the fit hit its evaluation cap)."""
    from scipy.optimize import least_squares
    from scipy.signal import find_peaks

    n = y.size
    if n < 8:
        return _Fit(nan, nan, FIT_FAILED, f"only {n} samples; too few for a spectrum")
    dt = (t[-1] - t[0]) / (n - 1)
    tt = t - t[0]
    yc = y - y.mean()
    yc = yc / max(float(np.sqrt(np.mean(yc**2))), 1e-300)  # scale-free tolerances
    freq, spec, _ = amplitude_spectrum(yc, dt, zero_padding=16)
    freq = 2.0 * math.pi * freq  # rad per unit t
    band = np.flatnonzero((freq > 0.75 * expected) & (freq < 1.25 * expected))
    if not band.size or spec[band].max() <= _LINE_FLOOR * spec.max():
        return _Fit(nan, nan, FIT_FAILED, "no spectral line near the expected frequency")
    # The raw bin as the fit's start: with 16x padding it is within 1/32 of a bin, and
    # the fit (not the interpolation) sets the value.
    w0 = float(freq[band][np.argmax(spec[band])])
    bin_w = 2.0 * math.pi / (tt[-1] + dt)  # one DFT bin (rad per unit t)
    floor, apart = _LINE_FLOOR, 1.5  # lines searched, and their distance from harmonics
    if window == "blackman-harris":  # low sidelobes: weak lines are found and fitted
        taper = fit_weights(window, n) ** 2
        nfft = 1 << int(math.ceil(math.log2(16 * n)))
        spec = np.abs(np.fft.rfft(yc * taper, nfft))
        freq = 2.0 * math.pi * np.fft.rfftfreq(nfft, dt)
        band = np.flatnonzero((freq > 0.75 * expected) & (freq < 1.25 * expected))
        floor, apart = _WEIGHTED_LINE_FLOOR, _WEIGHTED_APART
    peaks, _ = find_peaks(spec, height=floor * spec[band].max())
    others = [
        i
        for i in peaks
        if 0.2 * bin_w < freq[i] < (harmonics + 0.5) * w0
        and min(abs(freq[i] - h * w0) for h in range(1, harmonics + 1)) > apart * bin_w
    ]
    # the strongest lines only: each costs two basis columns and one fitted frequency
    others = [float(freq[i]) for i in sorted(others, key=lambda i: -spec[i])[:_MAX_LINES]]

    weight = fit_weights(window, n)
    yw = yc * weight

    def basis(p):
        cols = [np.ones(n)]
        for w in [p[0] * h for h in range(1, harmonics + 1)] + list(p[1:]):
            cols += [np.cos(w * tt), np.sin(w * tt)]
        return np.column_stack(cols)

    def resid(p):
        b = basis(p) * weight[:, None]
        coef = np.linalg.lstsq(b, yw, rcond=None)[0]
        return b @ coef - yw

    p0 = np.array([w0] + others)
    try:
        sol = least_squares(
            resid, p0, x_scale=bin_w, xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=_MAX_NFEV
        )
    except (ValueError, np.linalg.LinAlgError) as exc:
        return _Fit(nan, nan, FIT_FAILED, f"harmonic fit failed: {exc}")
    if not sol.success:  # status 0: evaluation cap reached before any tolerance
        return _Fit(
            nan,
            nan,
            NOT_CONVERGED,
            f"harmonic fit not converged after {sol.nfev} evaluations ({sol.message})",
        )
    b = basis(sol.x)
    coef = np.linalg.lstsq(b * weight[:, None], yw, rcond=None)[0]
    k = 1 + 2 * harmonics
    other = b[:, k:] @ coef[k:]
    mixing = float(np.sqrt(np.mean(other**2) / max(np.mean(yc**2), 1e-300)))
    return _Fit(float(sol.x[0]), mixing, OK, "harmonic fit")


def measure_frequency(
    t: np.ndarray,
    y: np.ndarray,
    *,
    expected: float | None = None,
    max_spread: float = 0.25,
    window: str = "rectangular",
) -> MeasuredFrequency:
    """Fundamental frequency of ``y(t)`` from its zero crossings about the mean.

    Crossings are located by cubic interpolation through the four samples around
    each sign change; the period is ``2 (t_last - t_first) / (n - 1)`` over the
    ``n`` crossings, i.e. an average over whole half cycles.

    Parameters
    ----------
    t, y : ndarray
        Uniformly or non-uniformly sampled record.
    expected : float, optional
        Expected angular frequency (rad per unit of ``t``, e.g. the linear one):
        enables the harmonic fit (module docstring), whose value is then ``omega``.
    max_spread : float
        Half-period spread above which the record is flagged ``"mixed"``/``"irregular"``.
    window : str
        Weights of the harmonic fit's residuals, one of :data:`WINDOWS` (module
        docstring); the zero-crossing value is unweighted.

    Returns
    -------
    MeasuredFrequency
        The frequency and its measures, with a status.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        return MeasuredFrequency(nan, 0, nan, nan, nan, FAILED, "the record is not finite")
    y0 = y - 0.5 * (y.max() + y.min())
    amp = float(np.max(np.abs(y - y.mean()))) if y.size else 0.0
    omega_fft = _fft_peak(t, y - y.mean())
    idx = np.nonzero(np.signbit(y0[:-1]) != np.signbit(y0[1:]))[0]
    found: list[float] = []
    for i in idx:
        lo, hi = max(i - 1, 0), min(i + 3, y0.size)
        tt, yy = t[lo:hi], y0[lo:hi]
        if tt.size >= 4:
            poly = np.polynomial.Polynomial.fit(tt, yy, 3)
            cand = [
                r.real
                for r in np.asarray(poly.roots(), dtype=complex)
                if abs(r.imag) < 1e-12 * (1 + abs(r)) and t[i] <= r.real <= t[i + 1]
            ]
            if cand:
                found.append(float(cand[0]))
                continue
        found.append(float(t[i] - y0[i] * (t[i + 1] - t[i]) / (y0[i + 1] - y0[i])))
    roots = np.asarray(found)
    if roots.size < 3:
        return MeasuredFrequency(
            float("nan"),
            int(roots.size),
            float("nan"),
            amp,
            omega_fft,
            TOO_FEW_CROSSINGS,
            f"only {roots.size} zero crossings; record too short",
        )
    halves = np.diff(roots)
    spread = float((halves.max() - halves.min()) / halves.mean())
    omega0 = math.pi * (roots.size - 1) / (roots[-1] - roots[0])
    if expected is not None:
        fit = _harmonic_fit(t, y, float(expected), window=window)
        omega, mixing = fit.omega, fit.mixing
        if fit.status != OK:
            return MeasuredFrequency(
                nan, int(roots.size), spread, amp, omega_fft, fit.status, fit.message, omega0, nan
            )
        if spread > max_spread:
            return MeasuredFrequency(
                omega,
                int(roots.size),
                spread,
                amp,
                omega_fft,
                "mixed",
                f"harmonic fit; half periods spread by {spread:.2f}, "
                f"other lines {100 * mixing:.1f}% RMS",
                omega0,
                mixing,
            )
        return MeasuredFrequency(
            omega,
            int(roots.size),
            spread,
            amp,
            omega_fft,
            OK,
            f"harmonic fit (other lines {100 * mixing:.1f}% RMS)",
            omega0,
            mixing,
        )
    if spread > max_spread:
        return MeasuredFrequency(
            omega0,
            int(roots.size),
            spread,
            amp,
            omega_fft,
            IRREGULAR,
            f"half periods spread by {spread:.2f} (> {max_spread}):"
            " other modes mixed in; zero-crossing value unreliable",
            omega0,
        )
    return MeasuredFrequency(
        omega0, int(roots.size), spread, amp, omega_fft, OK, "zero crossings", omega0
    )
