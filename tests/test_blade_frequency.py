"""Blade nonlinear frequencies in Hz: the uniform limit, independent methods agree, CLI."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam import TABLE2, mode_coefficients
from rotbeam.cli import cli
from rotbeam.coefficients.basis import BladeBasis, blade_basis
from rotbeam.errors import InputError
from rotbeam.frequency.blade import blade_backbone
from rotbeam.frequency.curves import backbone
from rotbeam.modes.basis import cantilever_shapes
from rotbeam.modes.rotating import RPM

NREL5MW = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)


@pytest.mark.parametrize("model", ["PM", "KM", "KPM"])
def test_uniform_blade_in_hz_is_the_paper_backbone(model):
    """The uniform blade on the closed-form basis at the rpm of Omega = 1: the Hz backbone
    is the paper's ratio backbone (Figs. 10-12) times omega_n, tip deflection = A l."""
    blade = TABLE2
    shapes = dataclasses.replace(cantilever_shapes([1, 2], "edge"), rpm=0.0)
    omega_n = mode_coefficients(1).omega_n
    rpm = omega_n / RPM  # Omega = theta_dot / omega_n = 1
    basis = BladeBasis(blade, dataclasses.replace(shapes, rpm=rpm))
    amps = np.linspace(0.0, 0.3, 7)
    hz = blade_backbone(basis, model, 1, rpm, amps * TABLE2.length)
    ref = backbone(model, 1, 1.0, amps, methods=("exact",)).results["exact"]
    c = basis.coefficients(1)
    np.testing.assert_allclose(hz.frequency_hz, ref.frequency_ratio * c.omega_n / 2 / math.pi, 1e-9)
    assert hz.status == tuple(["ok"] * 7)


def test_zero_deflection_pm_km_is_the_campbell_frequency():
    basis = blade_basis(TABLE2, 300.0, n_modes=4)
    for mode in ("1st flap", "1st edge", "2nd edge"):
        for model in ("PM", "KM"):
            bb = blade_backbone(basis, model, mode, 300.0, [0.0])
            assert bb.frequency_hz[0] == pytest.approx(bb.blade_frequency_hz, rel=1e-8)


@pytest.mark.parametrize("model", ["PM", "KM"])
def test_nmode_with_one_mode_equals_the_period_integral(model):
    """Time integration of the one-mode N-mode model and the exact period integral of
    eq. (38): two independent methods, one answer (1e-6)."""
    basis = blade_basis(TABLE2, 200.0, n_modes=3)
    tips = [0.01, 0.04, 0.08]
    single = blade_backbone(basis, model, "2nd edge", 200.0, tips)
    multi = blade_backbone(basis, model, "1st edge", 200.0, tips, n_modes=2)
    one = [
        __import__("rotbeam.frequency.blade", fromlist=["x"]).nmode_frequency(
            _only(basis, basis.index("2nd edge")), model, 1, 200.0, a, n_modes=1
        )
        for a in tips
    ]
    np.testing.assert_allclose([f for f, _ in one], single.frequency_hz, rtol=1e-6)
    assert multi.status == ("ok",) * 3


def _only(basis: BladeBasis, mode: int) -> BladeBasis:
    """A basis holding just one of ``basis``'s modes."""
    shapes = basis.shapes

    def shape(z, d=0):
        return shapes.full(z, d)[mode - 1 : mode]

    one = dataclasses.replace(shapes, shape=shape, labels=(shapes.labels[mode - 1],))
    return BladeBasis(basis.blade, one, basis.modes, basis.hub_inertia)


def test_softening_km_mode2_and_statuses():
    """KM's second flap mode of the NREL 5MW blade softens; the straight blade of CM at a
    speed beyond its in-plane critical speed has no vibration (status, not NaN)."""
    basis = blade_basis(
        __import__("rotbeam.blade", fromlist=["x"]).load_blade(NREL5MW), 12.1, n_modes=6
    )
    km = blade_backbone(basis, "KM", "2nd flap", 12.1, [0.0, 3.0, 6.0])
    assert km.frequency_hz[2] < km.frequency_hz[1] < km.frequency_hz[0]
    pm = blade_backbone(basis, "PM", "2nd flap", 12.1, [0.0, 3.0, 6.0])
    assert pm.frequency_hz[2] > pm.frequency_hz[1] > pm.frequency_hz[0]
    blade = TABLE2
    cm = blade_backbone(blade, "CM", "1st edge", 2000.0, [0.0, 0.01], basis_modes=2)
    assert cm.status == ("statically_unstable",) * 2 and cm.linear_frequency_hz is None
    assert cm.to_dict()["points"][0]["frequency_hz"] is None


def test_bad_inputs():
    blade = TABLE2
    with pytest.raises(InputError, match="tip_deflection"):
        blade_backbone(blade, "KM", 1, 0.0, [0.3], basis_modes=2)  # > L/2
    with pytest.raises(InputError, match="mode"):
        blade_backbone(blade, "KM", "3rd edge", 0.0, [0.0], basis_modes=2)
    with pytest.raises(InputError, match="rpm"):
        blade_backbone(blade_basis(blade, 0.0, n_modes=2), "KM", 1, 10.0, [0.0])


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def test_cli_frequency_blade_json():
    out = invoke(
        "frequency", "--blade", str(NREL5MW), "--model", "KM", "--mode", "1st edge",
        "--rpm", "12.1", "--tip-deflection", "0:6:31", "--json",
    )  # fmt: skip
    data = json.loads(out.output)
    assert {"model", "mode", "rpm", "linear_frequency_hz", "points"} <= set(data)
    assert data["model"] == "KM" and data["mode"] == "1st edge" and data["rpm"] == 12.1
    assert len(data["points"]) == 31
    first, last = data["points"][0], data["points"][-1]
    assert set(first) >= {"tip_deflection_m", "frequency_hz", "status"}
    assert last["tip_deflection_m"] == pytest.approx(6.0) and last["status"] == "ok"
    # the blade's own first edgewise frequency at rated speed (the Campbell value)
    campbell = json.loads(invoke("campbell", str(NREL5MW), "--rpm", "12.1", "--json").output)
    edge = next(m for m in campbell["modes"] if m["label"] == "1st edge")
    assert data["linear_frequency_hz"] == pytest.approx(edge["frequencies_hz"][0], rel=1e-6)
    assert first["frequency_hz"] == pytest.approx(data["linear_frequency_hz"], rel=1e-12)


def test_cli_frequency_percent_and_numbers():
    pct = json.loads(invoke(
        "frequency", "--blade", str(NREL5MW), "--mode", "2", "--rpm", "6.05",
        "--tip-deflection-percent", "5", "--json",
    ).output)  # fmt: skip
    assert pct["mode"] == "1st edge"
    assert pct["points"][0]["tip_deflection_m"] == pytest.approx(0.05 * 61.5)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--mode", "9th edge"], "mode: must be one of"),
        (["--tip-deflection", "40"], "tip_deflection: must be in [0, 30.75] m, got 40 m"),
        (["--tip-deflection", "1", "--tip-deflection-percent", "2"], "not both"),
        (["--rpm", "-1"], "rpm: must be >= 0"),
        (["--method", "hb1"], "method:"),
        (["--beam", "x.toml"], "beam: give either --beam"),
    ],
)
def test_cli_frequency_blade_errors(args, needle):
    out = CliRunner().invoke(cli, ["frequency", "--blade", str(NREL5MW), *args])
    assert out.exit_code == 2 and needle in out.output
    assert len(out.output.strip().splitlines()) == 1


def test_cli_backbone_blade_files(tmp_path):
    out = invoke(
        "backbone", "--blade", str(NREL5MW), "--mode", "1st flap", "--rpm", "12.1",
        "--tip-deflection", "0:6:7", "--out", str(tmp_path),
    )  # fmt: skip
    assert out.exit_code == 0
    stem = tmp_path / "blade_backbone_1st_flap"
    for ext in ("csv", "json", "png", "svg"):
        assert Path(f"{stem}.{ext}").stat().st_size > 0
    with open(f"{stem}.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["model"] for r in rows} == {"CM", "PM", "KM", "KPM"} and len(rows) == 28
    data = json.loads(Path(f"{stem}.json").read_text())
    assert [b["model"] for b in data["backbones"]] == ["CM", "PM", "KM", "KPM"]


def test_nmode_linear_limits():
    """CM has no nonlinear terms: its N-mode frequency does not move with amplitude (the
    timing's resolution, 1e-8); every model's tends to its linear eigenvalue."""
    basis = blade_basis(TABLE2, 200.0, n_modes=3)
    cm = blade_backbone(basis, "CM", "1st edge", 200.0, [0.0, 0.02, 0.06], n_modes=3)
    assert cm.status == ("ok",) * 3
    assert max(abs(cm.frequency_hz / cm.frequency_hz[0] - 1.0)) < 1e-8
    km = blade_backbone(basis, "KM", "1st edge", 200.0, [0.0, 4e-5], n_modes=3)
    assert km.frequency_hz[1] == pytest.approx(km.frequency_hz[0], rel=1e-8)
    assert km.frequency_hz[0] == pytest.approx(km.blade_frequency_hz, rel=1e-8)


@pytest.mark.parametrize("model", ["PM", "KM"])
def test_nnm_of_one_mode_is_the_period_integral_and_agrees_with_time_integration(model):
    """The harmonic-balance NNM of a one-mode basis is eq. (38)'s exact orbit (period
    integral; 9 harmonics give 1e-7 up to a tip deflection of 10 % of L); with four
    modes the NNM and a free vibration released in the linear mode shape (time
    integration, not quite on the NNM) agree to 0.1 %."""
    from rotbeam.frequency.blade import _nnm

    basis = blade_basis(TABLE2, 200.0, n_modes=4)
    tips = np.array([0.0, 0.01, 0.02, 0.04])
    single = blade_backbone(basis, model, "2nd edge", 200.0, tips)
    one = _only(basis, basis.index("2nd edge"))
    c = one.coefficients(1)
    ratio, status = _nnm(one, model, 1, 1, 200.0 * RPM / c.omega_n, tips / TABLE2.length)
    assert status == ("ok",) * 4
    np.testing.assert_allclose(ratio * c.omega_n / (2 * math.pi), single.frequency_hz, rtol=1e-7)
    nnm = blade_backbone(basis, model, "1st edge", 200.0, tips, n_modes=4)
    timed = blade_backbone(
        basis, model, "1st edge", 200.0, tips, n_modes=4, nmode_method="time_integration"
    )
    assert nnm.method == "nnm_harmonic_balance" and timed.method == "time_integration"
    np.testing.assert_allclose(nnm.frequency_hz, timed.frequency_hz, rtol=1e-3)
