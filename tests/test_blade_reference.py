"""Geometrically exact reference of a real blade (the exact rod), its tables and command.

Physics pinned: the reference's small-amplitude limit is the blade's converged linear
frequency within 1e-5 (measured 1e-7 to 4e-7 on an untwisted blade without precone); its
amplitude shift agrees with an independent formulation (Exudyn's planar ANCF cable, on
the untwisted NREL 5MW blade) within its uncertainty; on the uniform beam it agrees with
the Exudyn reference; every point carries the uncertainty of the frequency and of the
shift; tip deflections are metres; the shipped tables are the ones their options
regenerate and carry provenance.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam import TABLE2
from rotbeam.blade import load_blade
from rotbeam.errors import InputError
from rotbeam.reference import exudyn_available
from rotbeam.reference.blade import (
    BladeReferenceOptions,
    BladeReferenceResult,
    blade_reference_frequency,
    resolve_blade_mode,
)
from rotbeam.reference.blade_table import (
    IEA15_TABLE,
    NREL5MW_TABLE,
    SHIPPED_TABLES,
    blade_digest,
    load_exact_table,
)

NREL = "examples/nrel5mw_blade.toml"
needs_exudyn = pytest.mark.skipif(not exudyn_available(), reason="exudyn not installed")
QUICK = BladeReferenceOptions(elements=4, steps_per_period=64)
"""Coarse enough to be quick, fine enough for a 1e-5 linear limit on the uniform beam."""


@pytest.fixture(scope="module")
def nrel():
    return load_blade(NREL, warn=False)


@pytest.fixture(scope="module")
def planar(nrel):
    """The NREL 5MW blade made planar: no twist, precone or pitch."""
    zero = np.zeros_like(nrel.span)
    return nrel.replace(twist=zero, inertia_twist=zero, precone=0.0, pitch=0.0)


def test_modes_by_label_and_number(nrel):
    assert resolve_blade_mode(nrel, "1st flap", 12.1)[:2] == ("flap", 1)
    assert resolve_blade_mode(nrel, " 2nd  Edge", 0.0)[:2] == ("edge", 2)
    direction, number, modes = resolve_blade_mode(nrel, 2, 12.1)
    assert f"{number}" in modes.labels[1] and direction in modes.labels[1]
    with pytest.raises(InputError, match="mode"):
        resolve_blade_mode(nrel, "7th edge", 12.1)
    with pytest.raises(InputError, match="mode"):
        resolve_blade_mode(nrel, 0, 12.1)


def test_tip_deflection_is_metres_and_its_error_names_the_unit(nrel):
    with pytest.raises(InputError, match=r"tip_deflection: must be in \(0, 18.45\] m .*60 m"):
        blade_reference_frequency(nrel, "1st flap", 12.1, 60.0, options=QUICK)
    with pytest.raises(InputError, match="tip_deflection"):
        blade_reference_frequency(nrel, "1st flap", 12.1, 0.0, options=QUICK)


def test_a_point_reports_its_shift_and_uncertainties():
    """Uniform beam at speed: the linear limit is the blade's linear frequency within 1e-5;
    the shift of 5 % of L is resolved (its uncertainty below 5 ppm); CPU time is kept."""
    blade = TABLE2
    r = blade_reference_frequency(blade, "1st edge", 120.0, 0.05 * blade.length, options=QUICK)
    assert r.status == "ok" and r.tip_deflection_m == pytest.approx(0.02)
    assert r.linear_frequency_hz == pytest.approx(r.campbell_frequency_hz, rel=1e-5)
    assert r.frequency_hz == pytest.approx(r.linear_frequency_hz * (1 + r.shift_rel), rel=1e-14)
    assert r.uncertainty_rel is not None and r.shift_uncertainty_rel is not None
    assert r.shift_uncertainty_rel < 5e-6 and r.uncertainty_rel < 1e-5
    assert set(r.uncertainty) == {"time_step", "mesh", "mesh_linear", "axial_stiffness", "record"}
    assert r.cpu_time > 0.0
    point = r.exact_point()
    assert point["uncertainty_rel"] == r.uncertainty_rel
    from rotbeam.frequency.blade_points import ExactBeamPoint

    assert ExactBeamPoint.from_dict(point).shift_rel == r.shift_rel  # the models read it


def test_checks_off_leave_the_uncertainty_unknown():
    blade = TABLE2
    opts = BladeReferenceOptions(
        elements=4, steps_per_period=64, richardson=False, refine_elements=False
    )
    r = blade_reference_frequency(blade, "1st edge", 120.0, 0.01, options=opts)
    assert r.status == "ok" and r.uncertainty_rel is None and r.shift_uncertainty_rel is None


@pytest.mark.parametrize("label", ["1st flap", "1st edge"])
def test_planar_blade_linear_limit_is_the_converged_linear_frequency(planar, label):
    """The issue's check: the planar NREL 5MW blade at rest, the linear limit against the
    blade's converged linear frequency (1.114412 Hz, 1st edge) within 1e-5; measured 1.3e-7
    and 1.8e-7. One shift, at 2.5 % of L, is resolved to 1 ppm."""
    r = blade_reference_frequency(planar, label, 0.0, 0.025 * planar.length)
    assert r.status == "ok"
    assert r.linear_frequency_hz == pytest.approx(r.campbell_frequency_hz, rel=1e-5)
    assert r.frequency_hz == pytest.approx(r.campbell_frequency_hz * (1 + r.shift_rel), rel=1e-5)
    assert r.shift_uncertainty_rel < 1e-6
    assert 1e-5 < r.shift_rel < 1e-4  # both first modes harden slightly at rest


def _fake_result(label: str, rpm: float, tip: float, status: str = "ok"):
    direction = label.split()[1]
    return BladeReferenceResult(
        blade="uniform beam",
        label=label,
        direction=direction,
        mode=int(label[0]),
        rpm=rpm,
        tip_deflection_m=tip,
        tip_deflection_percent=100 * tip / TABLE2.length,
        frequency_hz=10.0 + tip,
        frequency_hz_coarse=10.0 + tip,
        linear_frequency_hz=10.0,
        campbell_frequency_hz=10.0,
        shift_rel=tip / 10.0,
        uncertainty_rel=1e-6,
        shift_uncertainty_rel=1e-7,
        uncertainty={},
        measured_tip_m=tip,
        cross_ratio=0.0,
        elements=8,
        steps=100,
        time_step=1e-3,
        axial_stiffness=1e9,
        root_strain=0.0,
        mixing=0.3 if status == "mixed" else 0.0,
        spread=0.0,
        mac=1.0,
        cpu_time=1.0,
        wall_time=1.0,
        status=status,
        message="",
    )


def test_table_is_written_point_by_point_and_resumed(tmp_path, monkeypatch):
    """A finished point is on disk before the next starts, and a rerun does not redo it."""
    import rotbeam.reference.blade_table as bt

    blade = TABLE2
    out = tmp_path / "table.json"
    calls: list[tuple] = []

    def fake(blade_, mode, rpm, tip, *, options):
        if calls and not out.is_file():
            raise AssertionError("the previous point was not written")
        calls.append((mode, rpm, tip))
        if len(calls) == 3:
            raise KeyboardInterrupt  # killed during the third point
        return _fake_result(mode, rpm, tip, "mixed" if tip == 0.02 else "ok")

    monkeypatch.setattr(bt, "blade_reference_frequency", fake)
    grid = dict(modes=("1st edge",), rpm=(0.0,), tip_deflections_m=(0.01, 0.02, 0.03))
    with pytest.raises(KeyboardInterrupt):
        bt.exact_beam_table(blade, out=out, **grid)
    saved = json.loads(out.read_text())
    assert len(saved["runs"]) == 2 and not list(tmp_path.glob("*.part"))
    # the mixed point keeps its status and measure, without a frequency for the models
    point = saved["points"][1]
    assert point["status"] == "mixed" and point["frequency_hz"] is None
    assert point["mixing"] == 0.3 and point["uncertainty_rel"] is None
    calls.clear()
    table = bt.exact_beam_table(blade, out=out, **grid)
    assert calls == [("1st edge", 0.0, 0.03)]  # only the missing point is computed
    assert [p["tip_deflection_m"] for p in table["points"]] == pytest.approx([0.01, 0.02, 0.03])
    assert table["points"][0]["frequency_hz"] == pytest.approx(10.01)
    assert table["points"][0]["shift_rel"] == pytest.approx(0.001)


def test_table_grid_units():
    import rotbeam.reference.blade_table as bt

    blade = TABLE2.replace(rotor_speed=100.0)
    assert bt.table_speeds(blade) == (0.0, 100.0, 200.0)
    assert bt.table_tip_deflections(blade) == pytest.approx((0.01, 0.02, 0.03, 0.04))
    assert bt.table_tip_deflections(blade, tip_percent=(5.0,)) == pytest.approx((0.02,))
    with pytest.raises(InputError, match="tip_deflections_m"):
        bt.exact_beam_table(blade, tip_deflections=(1.0, 10.0))  # the old percent keyword
    with pytest.raises(InputError, match="rotor speed"):
        bt.table_speeds(TABLE2)


@pytest.mark.parametrize("name", SHIPPED_TABLES)
def test_shipped_tables_are_complete_with_provenance_and_uncertainty(name):
    table = load_exact_table(shipped=name)
    assert table["version"] and table["command"].startswith("rotbeam reference --blade")
    runs, points = table["runs"], table["points"]
    assert len(runs) == len(points) == 36  # 3 modes x 3 speeds x 4 deflections
    assert table["options"]["richardson"] and table["options"]["refine_elements"]
    from rotbeam.frequency.blade_adjudication import exact_points_from_json

    read = exact_points_from_json(table)
    assert [p.label for p in read] == [r["label"] for r in runs]
    rated = max(r["rpm"] for r in runs) / 2.0
    for run, point in zip(runs, points):
        assert run["status"] == "ok" and point["frequency_hz"] == run["frequency_hz"]
        assert 0.0 < run["cpu_time"] < 60.0  # a converged point: under a minute of CPU
        assert point["uncertainty_rel"] > 0.0 and point["shift_uncertainty_rel"] > 0.0
        # the linear limit of the exact blade: the blade's linear modes plus what they leave
        # out (the Coriolis forces of the precone, the steady coning); at rest the same to 1e-6
        assert run["linear_frequency_hz"] == pytest.approx(run["campbell_frequency_hz"], rel=3e-3)
        if run["rpm"] == 0.0:
            assert run["linear_frequency_hz"] == pytest.approx(
                run["campbell_frequency_hz"], rel=1e-6
            )
        # the first modes at rest and at rated speed: the shift resolved to 5 ppm or 2 % of
        # itself, whichever is larger (docs: where and why the others are not)
        if run["mode"] == 1 and run["rpm"] <= rated:
            limit = max(5e-6, 0.02 * abs(run["shift_rel"]))
            assert run["shift_uncertainty_rel"] < limit, (run["label"], run["rpm"])


def test_shipped_tables_belong_to_their_blades(nrel):
    assert load_exact_table(shipped=NREL5MW_TABLE)["blade_digest"] == blade_digest(nrel)
    assert "05_iea15" in load_exact_table(shipped=IEA15_TABLE)["command"]


@pytest.mark.slow
def test_shipped_table_regenerates(nrel):
    """One point of the shipped NREL 5MW table, recomputed with its options."""
    from rotbeam.reference.blade_table import TABLE_OPTIONS

    table = load_exact_table()
    run = next(r for r in table["runs"] if r["label"] == "1st edge" and r["rpm"] > 0)
    r = blade_reference_frequency(
        nrel, run["label"], run["rpm"], run["tip_deflection_m"], options=TABLE_OPTIONS
    )
    assert r.frequency_hz == pytest.approx(run["frequency_hz"], rel=1e-9)


@pytest.mark.slow
@needs_exudyn
def test_planar_blade_shift_agrees_with_exudyns_planar_cable(planar):
    """An independent formulation: Exudyn's planar ANCF cable (its own element, solver and
    clamp) on the same EA and release shape; the shift from 1 to 10 % of L at rated speed
    agrees within 2 ppm (measured 1.3 ppm on 302 ppm; Exudyn on 48 elements 0.02 ppm)."""
    from rotbeam.reference.planar import planar_reference_frequency

    shifts = {}
    for tip in (0.01, 0.1):
        p = planar_reference_frequency(planar, "1st edge", 12.1, tip * planar.length)
        r = blade_reference_frequency(
            planar,
            "1st edge",
            12.1,
            tip * planar.length,
            options=BladeReferenceOptions(axial_stiffness=p.axial_stiffness),
        )
        assert p.status == r.status == "ok"
        shifts[tip] = (p.frequency_hz, r.frequency_hz)
    exudyn = shifts[0.1][0] / shifts[0.01][0] - 1.0
    rod = shifts[0.1][1] / shifts[0.01][1] - 1.0
    assert exudyn == pytest.approx(rod, abs=2e-6)


@pytest.mark.slow
@needs_exudyn
def test_uniform_beam_rod_agrees_with_the_exudyn_reference():
    """The uniform beam's reference on the rod against the Exudyn one (16 elements,
    Richardson in the step): at Omega = 1 and a small amplitude the rod's linear limit is
    the continuum's to 1e-6 (Chebyshev collocation, independent of both), and the Exudyn
    beam lies within 1e-4 of the rod (measured +7.8e-5: docs/reference.md)."""
    from rotbeam.modes.continuum import continuum_inplane_frequency_ratios
    from rotbeam.reference import ReferenceOptions, reference_frequency

    rod = reference_frequency(1, 1.0, 0.01)
    exudyn = reference_frequency(1, 1.0, 0.01, options=ReferenceOptions(engine="exudyn"))
    exact = math.sqrt(continuum_inplane_frequency_ratios(1, [1.0], TABLE2)[0, 0])
    assert rod.engine == "rod" and rod.uncertainty_rel < 1e-5
    assert rod.frequency_ratio / (1 + rod.shift_rel) == pytest.approx(exact, rel=1e-6)
    assert exudyn.frequency_ratio == pytest.approx(rod.frequency_ratio, rel=1e-4)


def test_uniform_beam_rod_engine_reports_uncertainty():
    from rotbeam.modes.continuum import continuum_inplane_frequency_ratios
    from rotbeam.reference import ReferenceOptions, reference_frequency

    r = reference_frequency(1, 1.0, 0.01, options=ReferenceOptions(elements=6))
    exact = math.sqrt(continuum_inplane_frequency_ratios(1, [1.0], TABLE2)[0, 0])
    assert r.status == "ok" and r.engine == "rod"
    assert r.frequency_ratio == pytest.approx(exact * (1 + r.shift_rel), rel=1e-5)
    assert r.shift_uncertainty_rel < 5e-6
    assert ReferenceOptions(free_hub=True).engine == "exudyn"  # "auto"
    with pytest.raises(InputError, match="engine"):
        ReferenceOptions(free_hub=True, engine="rod")


def test_cli_blade_point_json(tmp_path):
    path = tmp_path / "uniform.toml"
    path.write_text(TABLE2.to_toml())
    from rotbeam.cli import cli as main

    args = ["reference", "--blade", str(path), "--mode", "1st edge", "--rpm", "60"]
    args += ["--tip-deflection", "0.02", "--elements", "4", "--steps-per-period", "64", "--json"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert {
        "frequency_hz",
        "tip_deflection_m",
        "status",
        "uncertainty_rel",
        "shift_uncertainty_rel",
        "cpu_time",
    } <= set(data)
    assert data["status"] == "ok" and data["tip_deflection_m"] == 0.02
    assert data["tip_deflection_percent"] == pytest.approx(5.0)


@pytest.mark.parametrize(
    "args, field",
    [
        (["--mode", "9th edge"], "mode"),
        (["--tip-deflection", "45"], "tip_deflection: must be in (0, 18.45] m"),
        (["--tip-percent", "45"], "tip_deflection: must be in (0, 18.45] m"),
        (["--rpm", "-3"], "rpm"),
        (["--speed-ratio", "2"], "--speed-ratio"),
        (["--tip-deflection", "1", "--tip-percent", "2"], "--tip-percent"),
    ],
)
def test_cli_blade_bad_input_exit_2(args, field):
    from rotbeam.cli import cli as main

    res = CliRunner().invoke(main, ["reference", "--blade", NREL, *args])
    assert res.exit_code == 2, res.output
    assert field in res.output and len(res.output.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "args, field",
    [
        (["--rpm", "12"], "rpm"),
        (["--tip-deflection", "3"], "--tip-deflection"),
        (["--tip-percent", "3"], "--tip-percent"),
    ],
)
def test_cli_blade_options_need_blade(args, field):
    from rotbeam.cli import cli as main

    res = CliRunner().invoke(main, ["reference", *args])
    assert res.exit_code == 2 and field in res.output and "--blade" in res.output
