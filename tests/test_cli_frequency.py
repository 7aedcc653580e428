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
    # independent value: the period of eq. (38), T = 4 int_0^A sqrt(m(q) / 2(V(A) - V(q))) dq,
    # by adaptive quadrature (q = A sin(t) removes the end singularity)
    ref = _period_quadrature("PM", 1, 1.0, 0.1)
    assert ref == pytest.approx(1.184406, abs=1e-6)
    if method == "exact":
        assert data["frequency_ratio"] == pytest.approx(ref, rel=1e-10)
    else:  # first-order approximations: measured error 1.8e-6 at A = 0.1
        assert data["frequency_ratio"] == pytest.approx(ref, rel=5e-6)
        assert abs(data["frequency_ratio"] / ref - 1) > 1e-7  # not the exact method


def _period_quadrature(model: str, mode: int, speed_ratio: float, a: float) -> float:
    import math

    from scipy.integrate import quad

    import rotbeam

    e = rotbeam.hub_beam_model(model, mode).constant_speed(speed_ratio)

    def v(q):
        return e.k1 * q * q / 2 + e.k3 * q**4 / 4

    def integrand(t):
        q = a * math.sin(t)
        return math.sqrt((1 + e.eps3 * q * q) / (2 * (v(a) - v(q)))) * a * math.cos(t)

    return 2 * math.pi / (4 * quad(integrand, 0, math.pi / 2, limit=200, epsabs=1e-13)[0])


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
    import matplotlib.image

    png = matplotlib.image.imread(tmp_path / "backbone_PM_mode1.png")
    assert png.shape[0] > 200 and png.shape[1] > 300 and png.std() > 0.05  # a drawn figure
    svg = (tmp_path / "backbone_PM_mode1.svg").read_text()
    for label in ("PM exact", "PM ttm1", "tip amplitude $A$ (tip deflection / $l$)"):
        assert f"<!-- {label} -->" in svg  # Matplotlib's SVG keeps each text as a comment
    with open(tmp_path / "backbone_PM_mode1.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 61 and float(rows[-1]["amplitude"]) == pytest.approx(0.3)
    assert float(rows[0]["frequency_ratio_exact"]) == pytest.approx(1.178854, abs=1e-6)
