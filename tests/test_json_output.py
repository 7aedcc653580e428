"""One strict-JSON cleaner for every JSON rotbeam writes: NaN and inf become null."""

from __future__ import annotations

import json
import math

import numpy as np
from click.testing import CliRunner

from rotbeam.cli import cli
from rotbeam.io import json_text, jsonable, write_json


def _strict(text: str):
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_values_become_null_at_any_depth(tmp_path):
    payload = {
        "a": float("nan"),
        "b": [1.0, float("inf"), (np.float64(-np.inf), np.int8(3))],
        "c": {"d": np.array([0.5, np.nan]), 2: np.bool_(True)},
        "path": tmp_path,
    }
    want = {
        "a": None,
        "b": [1.0, None, [None, 3]],
        "c": {"d": [0.5, None], "2": True},
        "path": str(tmp_path),
    }
    assert jsonable(payload) == want
    assert _strict(json_text(payload)) == want
    assert _strict(write_json(tmp_path / "x.json", payload).read_text()) == want


def test_cli_json_of_an_unstable_point_is_strict():
    """CM above its critical speed has no frequency: the JSON says null, not NaN."""
    r = CliRunner().invoke(
        cli, ["frequency", "--model", "CM", "--speed-ratio", "1.5", "--amplitude", "0.1", "--json"]
    )
    assert r.exit_code == 0, r.output
    out = _strict(r.output)
    assert out["status"] == "statically_unstable"
    assert out["frequency_ratio"] is None


def test_the_paper_and_the_cli_use_the_same_cleaner(tmp_path):
    from rotbeam.cli import _common
    from rotbeam.studies.paper import summary

    assert summary.jsonable is jsonable
    assert _common.json_text is json_text  # --json prints through the same cleaner
    write_json(tmp_path / "x.json", {"x": math.nan})  # what simulate --out writes through
    assert json.loads((tmp_path / "x.json").read_text()) == {"x": None}
