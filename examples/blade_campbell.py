"""Example 4: a real blade from file to Campbell diagram (NREL 5MW).

Loads ``nrel5mw_blade.toml`` (stations in ``nrel5mw_blade_sections.csv``), computes its
modes at the rated 12.1 rpm and the Campbell diagram from 0 to 12.1 rpm, and writes the
figure and tables with ``python examples/blade_campbell.py [OUT]``. Computed at import
(the test asserts :data:`RATED` against pyBmodes converged).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from rotbeam.blade import load_blade
from rotbeam.modes.campbell import campbell
from rotbeam.modes.rotating import blade_modes

BLADE = load_blade(Path(__file__).with_name("nrel5mw_blade.toml"))
MODES = blade_modes(BLADE, BLADE.rotor_speed, n_modes=6)
RATED = dict(zip(MODES.labels, MODES.frequencies_hz))
"""Label -> frequency (Hz) at the rated speed."""
CAMPBELL = campbell(BLADE, np.linspace(0.0, BLADE.rotor_speed, 31), n_modes=6)
EDGE_3P = [c for c in CAMPBELL.crossings if c["mode"] == "1st edge" and c["harmonic"] == 3]
"""Where the 1st edge mode meets 3P (none below rated: the rotor runs below it)."""


def main(out: str | Path = "blade-campbell") -> list[Path]:
    for label, f in RATED.items():
        print(f"{label:>9s}: {f:.4f} Hz at {BLADE.rotor_speed:g} rpm")
    for c in CAMPBELL.crossings:
        print(f"{c['mode']} meets {c['harmonic']}P at {c['rpm']:.2f} rpm")
    return CAMPBELL.save(out, stem="nrel5mw_campbell")


if __name__ == "__main__":
    main(*sys.argv[1:])
