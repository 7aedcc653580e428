r"""Amplitude spectra of sampled signals: window, zero padding, peak refinement.

The signal (mean removed) is multiplied by a window :math:`w_k`, zero padded to
``zero_padding`` times its length (next power of two) and transformed. The
one-sided amplitude spectrum is :math:`A(f) = 2 |X(f)| / \sum_k w_k`, so a sinusoid
of amplitude :math:`A_0` peaks at :math:`A_0`. The dominant peak is refined by a
parabola through the logarithms of the three largest neighbouring bins (Gaussian
interpolation), exact for a Gaussian lobe and, for the Hann window with 4x
padding, biased by well under 1e-3 of a raw bin ``1 / (N dt)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError

__all__ = ["WINDOWS", "Peak", "Spectrum", "amplitude_spectrum", "refine_peaks", "spectrum"]

WINDOWS: dict[str, Callable[[int], np.ndarray]] = {
    "hann": np.hanning,
    "blackman": np.blackman,
    "hamming": np.hamming,
    "rectangular": np.ones,
}
"""Window functions by name (length -> weights)."""


@dataclass(frozen=True)
class Peak:
    """A refined spectral peak.

    Parameters
    ----------
    frequency : float
        Peak frequency (Hz).
    amplitude : float
        Peak amplitude (signal units).
    """

    frequency: float
    amplitude: float


@dataclass(frozen=True)
class Spectrum:
    """One-sided amplitude spectrum of a real signal.

    Parameters
    ----------
    frequency : ndarray
        Bin frequencies (Hz), zero padded grid.
    amplitude : ndarray
        Amplitude per bin (signal units, e.g. q = tip/l).
    peak_frequency : float
        Refined frequency of the dominant peak (Hz).
    peak_amplitude : float
        Refined amplitude of the dominant peak (signal units).
    omega_n : float or None
        Reference frequency (rad/s) for :attr:`frequency_ratio`.
    window : str
        Window name.
    resolution : float
        Raw resolution ``1 / (N dt)`` (Hz) before padding.
    """

    frequency: np.ndarray
    amplitude: np.ndarray
    peak_frequency: float
    peak_amplitude: float
    omega_n: float | None
    window: str
    resolution: float

    @property
    def peak_frequency_ratio(self) -> float | None:
        """``2 pi f_peak / omega_n`` (-), or None without a reference."""
        return None if self.omega_n is None else 2.0 * math.pi * self.peak_frequency / self.omega_n

    @property
    def frequency_ratio(self) -> np.ndarray:
        """Bin frequencies over ``omega_n`` (-)."""
        if self.omega_n is None:
            raise InputError("omega_n: a reference frequency is needed for frequency ratios")
        return 2.0 * math.pi * self.frequency / self.omega_n


def _check(signal: np.ndarray, sample_interval: float, window: str, zero_padding: int) -> None:
    if window not in WINDOWS:
        raise InputError(f"window: must be one of {', '.join(WINDOWS)}, got {window!r}")
    if signal.shape[-1] < 8:
        raise InputError(f"signal: needs at least 8 samples, got {signal.shape[-1]}")
    if not np.all(np.isfinite(signal)):
        raise InputError("signal: must be finite")
    if not (math.isfinite(sample_interval) and sample_interval > 0):
        raise InputError(f"sample_interval: must be > 0 (s), got {sample_interval!r}")
    if int(zero_padding) != zero_padding or zero_padding < 1:
        raise InputError(f"zero_padding: must be an integer >= 1, got {zero_padding!r}")


def amplitude_spectrum(
    signal: ArrayLike, sample_interval: float, *, window: str = "hann", zero_padding: int = 4
) -> tuple[np.ndarray, np.ndarray, float]:
    """Windowed, zero-padded one-sided amplitude spectrum of ``signal`` (last axis).

    Parameters
    ----------
    signal : array_like, shape (..., N)
        Uniformly sampled real signal(s); each row's mean is removed.
    sample_interval : float
        Sampling interval (s).
    window : str
        One of :data:`WINDOWS`.
    zero_padding : int
        Padded length is the next power of two >= ``zero_padding * N``.

    Returns
    -------
    frequency : ndarray
        Bin frequencies of the padded grid (Hz).
    amplitude : ndarray, shape (..., M)
        Amplitude per bin (signal units; a pure sine of amplitude ``a`` peaks at ``a``).
    resolution : float
        Raw resolution ``1 / (N dt)`` before padding (Hz).
    """
    x = np.asarray(signal, dtype=float)
    _check(x, sample_interval, window, zero_padding)
    n = x.shape[-1]
    w = WINDOWS[window](n)
    x = (x - x.mean(axis=-1, keepdims=True)) * w
    nfft = 1 << int(math.ceil(math.log2(zero_padding * n)))
    amp = np.abs(np.fft.rfft(x, nfft, axis=-1)) * (2.0 / w.sum())
    freq = np.fft.rfftfreq(nfft, sample_interval)
    return freq, amp, 1.0 / (n * sample_interval)


def refine_peaks(
    amplitude: np.ndarray, df: float, *, min_bin: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """Refined ``(frequency, amplitude)`` of the largest bin of each row.

    A Gaussian (log-parabola) through the largest bin and its neighbours refines
    each peak; one at the edge of the searched range is returned unrefined.

    Parameters
    ----------
    amplitude : ndarray, shape (M,) or (R, M)
        Amplitude spectra, one per row.
    df : float
        Bin spacing (Hz).
    min_bin : int
        Bins below it (near DC) are ignored.

    Returns
    -------
    frequency : ndarray, shape (R,)
        Refined peak frequency per row (Hz).
    amplitude : ndarray, shape (R,)
        Refined peak amplitude per row.
    """
    amp = np.atleast_2d(amplitude)
    rows = amp.shape[0]
    k = np.argmax(amp[:, min_bin:], axis=1) + min_bin
    freq = k * df
    peak = amp[np.arange(rows), k].copy()
    inner = (k > min_bin) & (k < amp.shape[1] - 1)
    r = np.arange(rows)[inner]
    ki = k[inner]
    tiny = np.finfo(float).tiny
    lm = np.log(np.maximum(amp[r, ki - 1], tiny))
    l0 = np.log(np.maximum(amp[r, ki], tiny))
    lp = np.log(np.maximum(amp[r, ki + 1], tiny))
    denom = lm - 2.0 * l0 + lp
    ok = denom < 0.0
    delta = np.zeros_like(l0)
    delta[ok] = 0.5 * (lm[ok] - lp[ok]) / denom[ok]
    delta = np.clip(delta, -0.5, 0.5)
    freq[inner] = (ki + delta) * df
    peak[inner] = np.exp(l0 - 0.25 * (lm - lp) * delta)
    return freq, peak


def spectrum(
    signal: ArrayLike,
    sample_interval: float,
    *,
    window: str = "hann",
    zero_padding: int = 4,
    omega_n: float | None = None,
    min_frequency: float = 0.0,
) -> Spectrum:
    """Amplitude spectrum of one signal and its refined dominant peak.

    Parameters
    ----------
    signal : array_like, shape (N,)
        Uniformly sampled real signal (e.g. ``q(t)`` after the pulse).
    sample_interval : float
        Sampling interval (s).
    window, zero_padding : str, int
        See :func:`amplitude_spectrum`.
    omega_n : float, optional
        Reference frequency (rad/s) for frequency ratios.
    min_frequency : float
        Peaks below this frequency (Hz) are ignored; at least two raw bins are
        always skipped so the removed mean cannot win.

    Returns
    -------
    Spectrum
        Frequencies (Hz), amplitudes, the refined dominant peak and the resolution.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(4000) * 1e-3
    >>> s = spectrum(0.01 * np.sin(2 * np.pi * 71.3 * t), 1e-3)
    >>> round(s.peak_frequency, 3), round(s.peak_amplitude, 5)
    (71.3, 0.01)
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim != 1:
        raise InputError(f"signal: expected a 1-D array, got shape {x.shape}")
    freq, amp, res = amplitude_spectrum(
        x, sample_interval, window=window, zero_padding=zero_padding
    )
    df = freq[1] - freq[0]
    min_bin = max(int(math.ceil(2.0 * res / df)), int(math.ceil(min_frequency / df)), 1)
    f, a = refine_peaks(amp, df, min_bin=min(min_bin, amp.size - 2))
    return Spectrum(freq, amp, float(f[0]), float(a[0]), omega_n, window, res)
