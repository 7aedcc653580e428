"""Regenerate ``pybmodes_reference.json``: pyBmodes converged on its shipped blade decks.

Run from the repository root: ``python tests/data/make_pybmodes_reference.py``.

pyBmodes samples section properties at element midpoints. On a mesh with a node on
every property station and each station interval split into ``k`` equal elements,
that is the midpoint rule on properties that are linear between stations, so its
frequencies converge as ``k^-2``; the reference is the Richardson extrapolation of
``k`` and ``2k`` (recorded with both raw values, so the test can bound its error).
"""

from __future__ import annotations

import json
import sys
import warnings
from importlib.metadata import version
from pathlib import Path

import numpy as np

DECKS = {
    "nrel5mw": "01_nrel5mw_land/01_nrel5mw_land_blade.bmi",
    "iea15": "05_iea15_monopile/05_iea15_monopile_blade.bmi",
}
N_MODES = 6
SPLITS = (4, 8)


def deck_path(name: str) -> Path:
    import pybmodes

    root = Path(pybmodes.__file__).parent / "_examples" / "sample_inputs" / "reference_turbines"
    return root / DECKS[name]


def run(name: str, rpm: float, split: int):
    """pyBmodes frequencies (Hz), labels and nodal shapes on a station-aligned mesh."""
    from pybmodes.campbell._classify import _label_blade_modes, _participation
    from pybmodes.io.sec_props import read_sec_props
    from pybmodes.models.blade import RotatingBlade

    blade = RotatingBlade(deck_path(name))
    bmi = blade._bmi
    span = np.asarray(read_sec_props(bmi.resolve_sec_props_path()).span_loc, dtype=float)
    nodes = np.concatenate(
        [np.linspace(a, b, split, endpoint=False) for a, b in zip(span[:-1], span[1:])] + [[1.0]]
    )
    bmi.el_loc = nodes
    bmi.n_elements = nodes.size - 1
    bmi.rot_rpm, bmi.rpm_mult = rpm, 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = blade.run(n_modes=N_MODES)
    part = np.array([_participation(s) for s in result.shapes])
    shapes = [
        {"span": s.span_loc.tolist(), "flap": s.flap_disp.tolist(), "lag": s.lag_disp.tolist()}
        for s in result.shapes
    ]
    return np.asarray(result.frequencies[:N_MODES]), _label_blade_modes(part), shapes


def main() -> None:
    from rotbeam.blade import load_blade

    out: dict = {
        "pybmodes_version": version("pybmodes"),
        "splits": list(SPLITS),
        "command": "python tests/data/make_pybmodes_reference.py",
        "decks": {},
    }
    for name in DECKS:
        deck_rpm = load_blade(deck_path(name), warn=False).rotor_speed
        cases = []
        for rpm in (0.0, deck_rpm):
            (f1, _, _), (f2, labels, shapes) = (run(name, rpm, k) for k in SPLITS)
            cases.append(
                {
                    "rpm": rpm,
                    "frequencies_hz": ((4.0 * f2 - f1) / 3.0).tolist(),
                    "raw_hz": {str(SPLITS[0]): f1.tolist(), str(SPLITS[1]): f2.tolist()},
                    "labels": labels,
                    "shapes": shapes,
                }
            )
            print(name, rpm, cases[-1]["frequencies_hz"], labels, file=sys.stderr)
        out["decks"][name] = {"deck": DECKS[name], "cases": cases}
    target = Path(__file__).with_name("pybmodes_reference.json")
    target.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
