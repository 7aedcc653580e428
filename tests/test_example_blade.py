"""The blade example runs and agrees with pyBmodes converged (scikit-fem style)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load():
    spec = importlib.util.spec_from_file_location(
        "rotbeam_example_blade", ROOT / "examples" / "blade_campbell.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_blade_campbell_example(tmp_path, capsys):
    ex = _load()
    ref = json.loads((ROOT / "tests/data/pybmodes_reference.json").read_text())
    rated = ref["decks"]["nrel5mw"]["cases"][1]
    assert rated["rpm"] == ex.BLADE.rotor_speed
    for label, f in zip(rated["labels"], rated["frequencies_hz"]):
        assert ex.RATED[label] == pytest.approx(f, rel=3e-3)
    assert ex.RATED["1st flap"] == pytest.approx(0.7434, abs=1e-4)
    assert ex.EDGE_3P == []  # 3P at 12.1 rpm is 0.605 Hz, below the 1.12 Hz edge mode
    paths = ex.main(tmp_path)
    assert (tmp_path / "nrel5mw_campbell.png") in paths
    assert "1st flap meets 4P" in capsys.readouterr().out
