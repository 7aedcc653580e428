"""Windowed, zero-padded FFT with peak refinement."""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam import InputError
from rotbeam.simulation.spectra import WINDOWS, amplitude_spectrum, spectrum


@pytest.mark.parametrize("f0", [71.3, 71.337, 12.05])
@pytest.mark.parametrize("window", ["hann", "blackman"])
def test_peak_of_a_sinusoid_is_refined_far_below_a_bin(f0, window):
    dt = 1 / 1200.0
    t = np.arange(12000) * dt  # 10 s: raw bin 0.1 Hz
    x = 0.01 * np.sin(2 * np.pi * f0 * t + 0.3) + 1e-3 * np.sin(2 * np.pi * 3 * f0 * t)
    s = spectrum(x + 0.5, dt, window=window)
    assert s.peak_frequency == pytest.approx(f0, rel=1e-6)
    assert s.peak_amplitude == pytest.approx(0.01, rel=1e-3)
    assert s.resolution == pytest.approx(0.1)


def test_frequency_ratio_and_batch():
    dt = 1e-3
    t = np.arange(5000) * dt
    rows = np.stack([np.sin(2 * np.pi * 20 * t), 2 * np.sin(2 * np.pi * 30 * t)])
    f, a, _ = amplitude_spectrum(rows, dt)
    assert a.shape == (2, f.size)
    s = spectrum(rows[0], dt, omega_n=2 * np.pi * 10)
    assert s.peak_frequency_ratio == pytest.approx(2.0, rel=1e-6)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(window="kaiser"), "window"),
        (dict(zero_padding=0), "zero_padding"),
    ],
)
def test_bad_input(kwargs, field):
    with pytest.raises(InputError, match=field):
        spectrum(np.ones(100), 1e-3, **kwargs)
    with pytest.raises(InputError, match="signal"):
        spectrum(np.array([1.0, np.nan] * 10), 1e-3)
    assert "hann" in WINDOWS
