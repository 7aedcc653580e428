"""Example 2: a custom beam from TOML: coefficients, linear and nonlinear frequencies.

Loads ``custom_beam.toml``, prints the corrected coefficients of mode 1, the linear
frequency of each model at Omega = 1 with the hub held and free, the critical speed of
CM, and the exact PM and KM backbones at Omega = 1. Computed at import (the test
asserts :data:`PM_LINEAR_RATIO`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import rotbeam
from rotbeam.frequency.curves import backbone

BEAM = rotbeam.load_beam(Path(__file__).with_name("custom_beam.toml"))
COEFFS = rotbeam.mode_coefficients(1, BEAM)
MODELS = {name: rotbeam.hub_beam_model(name, 1, BEAM) for name in rotbeam.VARIANTS}
LINEAR = {
    name: {
        hub: rotbeam.linear_frequencies(m, [1.0], hub=hub).frequency_ratio[0]
        for hub in ("held", "free")
    }
    for name, m in MODELS.items()
}
PM_LINEAR_RATIO = LINEAR["PM"]["held"]
"""omega / omega_n of PM, mode 1, at Omega = 1 with the hub speed held."""
CM_CRITICAL = rotbeam.critical_speed_ratio(MODELS["CM"])
AMPLITUDES = np.linspace(0.0, 0.2, 5)
BACKBONES = {
    name: backbone(name, 1, 1.0, AMPLITUDES, methods=("exact",), beam=BEAM) for name in ("PM", "KM")
}


def main() -> None:
    print(
        f"omega_1 = {COEFFS.omega_n:.2f} rad/s, beta_1 = {COEFFS.beta1:.4f}, "
        f"beta_7 = {COEFFS.beta7:.5f}"
    )
    for name, per in LINEAR.items():
        held, free = (per[h] for h in ("held", "free"))
        print(
            f"{name:>3}: held {held if held is None else f'{held:.4f}'}, "
            f"free {free if free is None else f'{free:.4f}'}"
        )
    print(f"CM critical speed ratio: {CM_CRITICAL:.4f}")
    for name, bb in BACKBONES.items():
        f = bb.results["exact"].frequency_ratio
        print(f"{name} backbone at A = {AMPLITUDES.tolist()}: {np.round(f, 5).tolist()}")


if __name__ == "__main__":
    main()
