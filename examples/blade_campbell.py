"""Example 4: a real blade from file to a design-review Campbell diagram (NREL 5MW).

Loads ``nrel5mw_blade_openfast.toml``, the NREL 5MW blade as OpenFAST's ElastoDyn model
has it (mass density times AdjBlMs = 1.04536: 17,609 kg), computes its modes at the rated
12.1 rpm and the Campbell diagram from 0 to 1.2 times rated with the operating range
(cut-in 6.9 rpm to rated), the margin of every mode to every excitation line at rated and
the modes inside a +-5 % band, and writes the figure and tables with
``python examples/blade_campbell.py [OUT]``. Computed at import (the test asserts
:data:`RATED` against pyBmodes converged and OpenFAST's own deck).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from rotbeam.blade import load_blade
from rotbeam.modes.campbell import OperatingRange, campbell
from rotbeam.modes.rotating import blade_modes

BLADE = load_blade(Path(__file__).with_name("nrel5mw_blade_openfast.toml"))
CUT_IN = 6.9
"""Cut-in rotor speed of the NREL 5MW turbine (rpm; NREL/TP-500-38060, Table 1-1)."""
MODES = blade_modes(BLADE, BLADE.rotor_speed, n_modes=6)
RATED = dict(zip(MODES.labels, MODES.frequencies_hz))
"""Label -> frequency (Hz) at the rated speed."""
OPERATING = OperatingRange.of_blade(BLADE, cut_in_rpm=CUT_IN)
CAMPBELL = campbell(
    BLADE,
    np.linspace(0.0, 1.2 * BLADE.rotor_speed, 25),
    n_modes=6,
    operating=OPERATING,
    exclusion_percent=5.0,
)
MARGINS = {(m["mode"], m["harmonic"]): m["margin_percent"] for m in CAMPBELL.margins}
"""(mode, h) -> margin (%) of the mode to the h P line at rated."""
EDGE_3P = [c for c in CAMPBELL.crossings if c["mode"] == "1st edge" and c["harmonic"] == 3]
"""Where the 1st edge mode meets 3P (none: the rotor runs below it)."""


def main(out: str | Path = "blade-campbell") -> list[Path]:
    for label, f in RATED.items():
        print(f"{label:>9s}: {f:.4f} Hz at {BLADE.rotor_speed:g} rpm")
    for c in CAMPBELL.crossings:
        where = " (in the operating range)" if c["in_operating_range"] else ""
        print(f"{c['mode']} meets {c['harmonic']}P at {c['rpm']:.2f} rpm{where}")
    print(f"1st flap at rated: {MARGINS[('1st flap', 3)]:+.1f} % from 3P")
    for v in CAMPBELL.exclusion["violations"]:
        print(f"{v['mode']} within 5 % of {v['harmonic']}P from {v['rpm_from']:.2f} to "
              f"{v['rpm_to']:.2f} rpm")  # fmt: skip
    return CAMPBELL.save(out, stem="nrel5mw_campbell")


if __name__ == "__main__":
    main(*sys.argv[1:])
