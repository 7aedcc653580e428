"""`rotbeam frequency` and `rotbeam backbone`."""

from __future__ import annotations

import csv
import json

import pytest
from click.testing import CliRunner

from rotbeam.cli import cli


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


@pytest.mark.parametrize("method", ["exact", "ttm", "hb1"])
def test_frequency_json(method):
    out = invoke(
        "frequency",
        "--model",
        "PM",
        "--mode",
        "1",
        "--speed-ratio",
        "1",
        "--amplitude",
        "0.1",
        "--method",
        method,
        "--json",
    )
    data = json.loads(out.output)
    assert data["status"] == "ok" and data["method"] == method
    assert data["frequency_ratio"] == pytest.approx(1.18441, abs=5e-5)


def test_frequency_statuses():
    data = json.loads(invoke("frequency", "--model", "CM", "--speed-ratio", "1.2", "--json").output)
    assert data == {**data, "status": "statically_unstable", "frequency_ratio": None}


def test_frequency_bad_amplitude():
    out = CliRunner().invoke(cli, ["frequency", "--amplitude", "-0.1"])
    assert out.exit_code == 2 and "amplitude: must be in [0, 1], got -0.1" in out.output


def test_backbone_writes_data_and_figure(tmp_path):
    out = invoke(
        "backbone",
        "--model",
        "PM",
        "--mode",
        "1",
        "--speed-ratio",
        "1",
        "--amplitudes",
        "0:0.3:61",
        "--out",
        str(tmp_path),
    )
    assert out.exit_code == 0
    for ext in ("csv", "png", "svg"):
        assert (tmp_path / f"backbone_PM_mode1.{ext}").stat().st_size > 0
    with open(tmp_path / "backbone_PM_mode1.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 61 and float(rows[-1]["amplitude"]) == pytest.approx(0.3)
    assert float(rows[0]["frequency_ratio_exact"]) == pytest.approx(1.178854, abs=1e-6)
