"""Example 3: a frequency-response study of PM, mode 1, at Omega = 1.

Harmonic balance with arc-length continuation of eq. (40) for three forcing levels with
light damping; Floquet stability of each point; the response peak against the exact
backbone at the same amplitude. Computed at import (the test asserts
:data:`PEAK_FREQUENCY` of the strongest forcing against the exact backbone).
"""

from __future__ import annotations

import numpy as np

import rotbeam
from rotbeam.frequency import period_integral_frequency
from rotbeam.response import frequency_response

EQUATION = rotbeam.constant_speed_equation("PM", 1, 1.0)
DAMPING = 0.01
FORCES = (0.001, 0.003, 0.006)
CURVES = {
    F: frequency_response(EQUATION, force=F, damping=DAMPING, harmonics=3, freq_range=(0.9, 1.6))
    for F in FORCES
}
_top = CURVES[FORCES[-1]]
_i = int(np.argmax(_top.amplitude))
PEAK_FREQUENCY = float(_top.frequency[_i])
"""Excitation frequency (over omega_n) of the largest response, strongest forcing."""
PEAK_AMPLITUDE = float(_top.amplitude[_i])
BACKBONE_AT_PEAK = float(
    period_integral_frequency(
        EQUATION.k1, EQUATION.k3, EQUATION.eps3, PEAK_AMPLITUDE
    ).frequency_ratio
)
"""The exact free-vibration frequency at the peak amplitude: a damped peak sits near it."""


def main() -> None:
    print(f"linear frequency sqrt(k1) = {np.sqrt(EQUATION.k1):.4f}")
    for F, c in CURVES.items():
        j = int(np.argmax(c.amplitude))
        print(
            f"F = {F:g}: {c.status}, {len(c)} points, {len(c.folds)} folds, "
            f"{int((~c.stable).sum())} unstable, peak A = {c.amplitude[j]:.4f} at "
            f"w = {c.frequency[j]:.4f}"
        )
    print(f"exact backbone at the strongest peak amplitude: {BACKBONE_AT_PEAK:.4f}")
    try:
        from rotbeam.io import save_figure
        from rotbeam.plots.response import plot_response

        save_figure(plot_response(_top), "frequency_response_PM_mode1")
        print("wrote frequency_response_PM_mode1.png/.svg")
    except ImportError:
        pass


if __name__ == "__main__":
    main()
