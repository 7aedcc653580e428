"""Against pyBmodes converged, on the NREL 5MW and IEA-15 blade decks it ships.

The reference (``tests/data/pybmodes_reference.json``, made by
``python tests/data/make_pybmodes_reference.py``) is pyBmodes on a mesh with a node on
every station, each interval split 4 and 8 times, Richardson-extrapolated: the decks'
own 20 elements are 1-3 % below it. The slow test recomputes it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rotbeam.blade import load_blade
from rotbeam.modes.mac import mac_matrix
from rotbeam.modes.rotating import blade_modes

pybmodes = pytest.importorskip("pybmodes")
DATA = Path(__file__).parent / "data"
REFERENCE = json.loads((DATA / "pybmodes_reference.json").read_text(encoding="utf-8"))
ROOT = Path(pybmodes.__file__).parent / "_examples" / "sample_inputs" / "reference_turbines"
CASES = [(name, i) for name, deck in REFERENCE["decks"].items() for i in range(len(deck["cases"]))]


def _case(name: str, i: int):
    deck = REFERENCE["decks"][name]
    return load_blade(ROOT / deck["deck"], warn=False), deck["cases"][i]


@pytest.mark.parametrize("name, i", CASES)
def test_frequencies_labels_and_shapes(name, i):
    blade, case = _case(name, i)
    ref = np.array(case["frequencies_hz"])
    # the extrapolation's own uncertainty is far below the tolerance
    raw = np.array(case["raw_hz"]["8"])
    assert np.max(np.abs(raw / ref - 1)) < 3e-4
    m = blade_modes(blade, case["rpm"], n_modes=6)
    assert m.frequencies_hz == pytest.approx(ref, rel=3e-3)  # the requirement: 0.3 %
    assert m.labels == tuple(case["labels"])
    for k, shape in enumerate(case["shapes"]):
        ours = m.shape(np.array(shape["span"]))[k]
        mac = mac_matrix(np.concatenate(ours), np.concatenate([shape["flap"], shape["lag"]]))[0, 0]
        assert mac > 0.99
        assert mac > 0.9999  # measured: MAC >= 0.99999 on both decks


@pytest.mark.parametrize("name, i", CASES)
def test_remaining_difference_is_precone(name, i):
    """pyBmodes does not model precone; without it the two agree to ~2e-6."""
    blade, case = _case(name, i)
    m = blade_modes(blade.replace(precone=0.0), case["rpm"], n_modes=6)
    assert m.frequencies_hz == pytest.approx(np.array(case["frequencies_hz"]), rel=2e-5)


@pytest.mark.slow
def test_reference_file_is_reproducible():
    """Recompute the cached reference with the installed pyBmodes (about 10 s)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_ref", DATA / "make_pybmodes_reference.py")
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    for name, deck in REFERENCE["decks"].items():
        for case in deck["cases"]:
            f1 = make.run(name, case["rpm"], make.SPLITS[0])[0]
            f2, labels, _ = make.run(name, case["rpm"], make.SPLITS[1])
            # Round-off of pyBmodes' refined (ill-conditioned) eigenproblems differs between
            # BLAS builds and thread counts: 2.5e-7 relative measured on mode 6 in a fresh
            # environment. The reference serves comparisons at 2e-5 and 3e-3.
            extrapolated = (4 * f2 - f1) / 3
            assert extrapolated == pytest.approx(case["frequencies_hz"], rel=1e-6)
            assert labels == case["labels"]
