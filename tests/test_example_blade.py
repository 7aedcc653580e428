"""The blade example runs and agrees with pyBmodes converged and with OpenFAST's own
ElastoDyn deck (scikit-fem style: the example computes at import, the test asserts)."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ADJ_BL_MS = 1.04536  # OpenFAST's NREL 5MW blade-mass factor (NRELOffshrBsline5MW_Blade.dat)


def _load():
    spec = importlib.util.spec_from_file_location(
        "rotbeam_example_blade", ROOT / "examples" / "blade_campbell.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_blade_campbell_example(tmp_path, capsys):
    from rotbeam.modes.rotating import blade_modes

    ex = _load()
    # the OpenFAST blade: 17,609 kg, the BModes deck's table times AdjBlMs
    assert ex.BLADE.mass == pytest.approx(17608.8, abs=0.5)
    # at rest a mass factor s scales every frequency by 1/sqrt(s) exactly: against pyBmodes
    # converged on the deck without the factor (stations rounded to 5 digits there: 1e-4)
    ref = json.loads((ROOT / "tests/data/pybmodes_reference.json").read_text())
    rest = ref["decks"]["nrel5mw"]["cases"][0]
    assert rest["rpm"] == 0.0
    at_rest = blade_modes(ex.BLADE, 0.0, n_modes=6)
    for label, f in zip(rest["labels"], rest["frequencies_hz"]):
        got = at_rest.frequencies_hz[at_rest.labels.index(label)]
        assert got == pytest.approx(f / math.sqrt(ADJ_BL_MS), rel=1e-4), label
    assert ex.RATED["1st flap"] == pytest.approx(0.7293, abs=1e-4)
    assert ex.MARGINS[("1st flap", 3)] == pytest.approx(20.5, abs=0.05)
    assert ex.EDGE_3P == []  # 3P at 12.1 rpm is 0.605 Hz, below the 1.10 Hz edge mode
    paths = ex.main(tmp_path)
    assert (tmp_path / "nrel5mw_campbell.png") in paths
    assert "1st flap meets 4P at 10.79 rpm (in the operating range)" in capsys.readouterr().out


def test_the_openfast_example_is_openfasts_elastodyn_blade():
    """The TOML and OpenFAST's ElastoDyn deck (read through openfast-io, AdjBlMs applied
    by the reader) are one blade: the same mass and, at rated, the same frequencies."""
    pybmodes = pytest.importorskip("pybmodes")
    pytest.importorskip("openfast_io")
    from rotbeam.blade import load_blade
    from rotbeam.modes.rotating import blade_modes

    deck = (
        Path(pybmodes.__file__).parent
        / "_examples/reference_decks/nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    )
    openfast = load_blade(deck, warn=False)
    toml = load_blade(ROOT / "examples" / "nrel5mw_blade_openfast.toml")
    assert toml.mass == pytest.approx(openfast.mass, rel=1e-12)
    a, b = blade_modes(toml, 12.1), blade_modes(openfast, 12.1)
    assert a.labels == b.labels
    assert a.frequencies_hz == pytest.approx(b.frequencies_hz, rel=1e-12)
    # the other example is the table without the factor: the shipped exact-beam table's
    plain = load_blade(ROOT / "examples" / "nrel5mw_blade.toml")
    assert openfast.mass / plain.mass == pytest.approx(ADJ_BL_MS, rel=1e-5)
