"""Geometrically exact reference of a real blade (Exudyn ANCF cables, per-element sections).

Physics pinned: the rotor-plane stiffness keeps the trace of the twisted tensor; element
sections keep the blade's mass; the small-amplitude exact frequency is the linear one
of the same (rotor-plane) blade; on a uniform beam the spatial flapwise cable and the
planar edgewise cable obey ``omega_flap^2 - omega_edge^2 = Omega^2`` (the in-plane
``-m Omega^2 v`` softening, which a held-speed clamp must produce by itself); the shipped
NREL 5MW table is the one its options regenerate.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam import TABLE2
from rotbeam.blade import blade_from_beam, load_blade
from rotbeam.errors import InputError
from rotbeam.modes.rotating import RPM
from rotbeam.reference import exudyn_available
from rotbeam.reference.blade import (
    BladeReferenceOptions,
    blade_reference_frequency,
    element_sections,
    resolve_blade_mode,
    rotor_plane_blade,
)
from rotbeam.reference.blade_table import load_exact_table

NREL = "examples/nrel5mw_blade.toml"
needs_exudyn = pytest.mark.skipif(not exudyn_available(), reason="exudyn not installed")
COARSE = BladeReferenceOptions(elements=8, steps_per_period=100, periods=4.0, richardson=False)


@pytest.fixture(scope="module")
def nrel():
    return load_blade(NREL, warn=False)


def test_rotor_plane_stiffness_keeps_the_trace_and_the_untwisted_limit(nrel):
    rp = rotor_plane_blade(nrel)
    np.testing.assert_allclose(
        rp.flap_stiffness + rp.edge_stiffness,
        nrel.flap_stiffness + nrel.edge_stiffness,
        rtol=1e-14,
    )
    assert np.all(rp.twist == 0.0) and rp.precone == 0.0 and rp.pitch == 0.0
    flat = nrel.replace(twist=np.zeros_like(nrel.span))
    rp0 = rotor_plane_blade(flat)
    np.testing.assert_array_equal(rp0.flap_stiffness, flat.flap_stiffness)
    np.testing.assert_array_equal(rp0.edge_stiffness, flat.edge_stiffness)
    # 90 deg of pitch swaps the directions
    rp90 = rotor_plane_blade(flat.replace(pitch=90.0))
    np.testing.assert_allclose(rp90.flap_stiffness, flat.edge_stiffness, rtol=1e-12)


@pytest.mark.parametrize("elements", [5, 16, 40])
def test_element_sections_keep_the_mass_and_bound_the_stiffness(nrel, elements):
    rp = rotor_plane_blade(nrel)
    m, ei = element_sections(rp, "edge", elements)
    assert np.sum(m) * nrel.length / elements == pytest.approx(nrel.mass, rel=1e-12)
    edges = np.linspace(0.0, 1.0, elements + 1)
    for j in range(elements):  # a harmonic mean lies between the extremes of its element
        inside = (rp.span >= edges[j]) & (rp.span <= edges[j + 1])
        z = np.concatenate([edges[j : j + 2], rp.span[inside]])
        values = np.interp(z, rp.span, rp.edge_stiffness)
        assert values.min() * (1 - 1e-12) <= ei[j] <= values.max() * (1 + 1e-12)


def test_uniform_sections_are_exact():
    m, ei = element_sections(blade_from_beam(TABLE2), "flap", 7)
    np.testing.assert_allclose(m, TABLE2.mass_per_length, rtol=1e-13)
    np.testing.assert_allclose(ei, TABLE2.flexural_rigidity, rtol=1e-13)


def test_modes_by_label_and_number(nrel):
    assert resolve_blade_mode(nrel, "1st flap", 12.1)[:2] == ("flap", 1)
    assert resolve_blade_mode(nrel, " 2nd  Edge", 0.0)[:2] == ("edge", 2)
    direction, number, modes = resolve_blade_mode(nrel, 2, 12.1)
    assert f"{number}" in modes.labels[1] and direction in modes.labels[1]
    with pytest.raises(InputError, match="mode"):
        resolve_blade_mode(nrel, "7th edge", 12.1)
    with pytest.raises(InputError, match="mode"):
        resolve_blade_mode(nrel, 0, 12.1)


def test_bad_tip_deflection_is_an_input_error(nrel):
    with pytest.raises(InputError, match="tip_deflection"):
        blade_reference_frequency(nrel, "1st flap", 12.1, 40.0, options=COARSE)


@needs_exudyn
def test_uniform_beam_flap_and_edge_obey_the_softening_identity():
    """``omega_flap^2 - omega_edge^2 = Omega^2`` for a uniform beam (exact for the linear
    operators; here from two independent Exudyn models at a small deflection)."""
    blade = blade_from_beam(TABLE2)
    rpm = 120.0
    flap = blade_reference_frequency(blade, "1st flap", rpm, 0.5, options=COARSE)
    edge = blade_reference_frequency(blade, "1st edge", rpm, 0.5, options=COARSE)
    assert flap.status == "ok" and edge.status == "ok"
    w_f, w_e = (2 * math.pi * r.frequency_hz for r in (flap, edge))
    omega = rpm * RPM
    assert (w_f**2 - w_e**2) / omega**2 == pytest.approx(1.0, abs=0.02)
    # each at its small-amplitude limit: the linear frequency of the same blade
    for r in (flap, edge):
        assert r.frequency_hz == pytest.approx(r.linear_frequency_hz, rel=2e-3)
        assert r.measured_tip_m == pytest.approx(r.tip_deflection_m, rel=0.05)
    assert flap.inplane_ratio < 0.05  # a flapwise release stays (nearly) out of plane


@needs_exudyn
def test_cli_blade_point_json(tmp_path):
    path = tmp_path / "uniform.toml"
    path.write_text(blade_from_beam(TABLE2).to_toml())
    from rotbeam.cli import cli as main

    args = ["reference", "--blade", str(path), "--mode", "1st edge", "--rpm", "60"]
    args += ["--tip-deflection", "0.5", "--elements", "6", "--steps-per-period", "100", "--json"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    data = json.loads(res.output[res.output.index("{") :])
    assert {"frequency_hz", "tip_deflection_m", "status", "mixing"} <= set(data)
    assert data["status"] == "ok" and data["tip_deflection_m"] == pytest.approx(0.5 / 100 * 0.4)
    assert data["frequency_hz"] == pytest.approx(data["linear_frequency_hz"], rel=5e-3)


@pytest.mark.parametrize(
    "args, field",
    [
        (["--mode", "9th edge"], "mode"),
        (["--tip-deflection", "45"], "tip_deflection"),
        (["--rpm", "-3"], "rpm"),
        (["--speed-ratio", "2"], "--speed-ratio"),
    ],
)
def test_cli_blade_bad_input_exit_2(args, field):
    from rotbeam.cli import cli as main

    res = CliRunner().invoke(main, ["reference", "--blade", NREL, *args])
    if not exudyn_available():
        pytest.skip("exudyn not installed")
    assert res.exit_code == 2, res.output
    assert field in res.output and len(res.output.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "args, field",
    [(["--rpm", "12"], "rpm"), (["--tip-deflection", "3"], "--tip-deflection")],
)
def test_cli_blade_options_need_blade(args, field):
    from rotbeam.cli import cli as main

    res = CliRunner().invoke(main, ["reference", *args])
    if not exudyn_available():
        pytest.skip("exudyn not installed")
    assert res.exit_code == 2 and field in res.output and "--blade" in res.output


def test_shipped_table_is_complete_and_consistent(nrel):
    table = load_exact_table()
    assert table["version"] and table["command"].startswith("rotbeam reference --blade")
    runs, points = table["runs"], table["points"]
    assert len(runs) == len(points) == 36
    keys = {"direction", "mode", "rpm", "tip_deflection_m", "frequency_hz", "status", "mixing"}
    for run, point in zip(runs, points):
        assert set(point) == keys
        assert point["tip_deflection_m"] == pytest.approx(
            run["tip_deflection_percent"] / 100 * nrel.length
        )
        if point["status"] == "ok":
            assert point["frequency_hz"] == run["frequency_hz"]
        else:
            assert point["frequency_hz"] is None
        assert run["wall_time"] > 0.0
    # the models' adjudication reads the points as they are
    from rotbeam.frequency.blade_adjudication import exact_points_from_json

    read = exact_points_from_json(table)
    assert [p.label for p in read] == [r["label"] for r in runs]
    assert all(p.ok for p in read)
    # the smallest deflection sits below the rotor-plane blade's linear frequency by the
    # 16-element discretisation error of piecewise-constant sections (O(h^2)): about 1 %
    # for the first modes, 2.5 % for the second (docs: convergence)
    for run in runs:
        if run["tip_deflection_percent"] == 1.0 and run["status"] == "ok":
            limit = 0.015 if run["mode"] == 1 else 0.03
            assert 0.0 < 1.0 - run["frequency_hz"] / run["linear_frequency_hz"] < limit


@pytest.mark.slow
@needs_exudyn
def test_shipped_table_regenerates(nrel):
    """One point of the shipped table, recomputed with its options."""
    from rotbeam.reference.blade_table import TABLE_OPTIONS

    table = load_exact_table()
    run = next(r for r in table["runs"] if r["label"] == "1st edge" and r["status"] == "ok")
    r = blade_reference_frequency(
        nrel, run["label"], run["rpm"], run["tip_deflection_percent"], options=TABLE_OPTIONS
    )
    assert r.frequency_hz == pytest.approx(run["frequency_hz"], rel=1e-9)


@pytest.mark.slow
@needs_exudyn
def test_element_convergence_is_second_order_to_the_linear_limit(nrel):
    """Piecewise-constant sections: the frequency error falls as h^2 (fitted order), and
    the extrapolated small-amplitude frequency is the rotor-plane blade's linear one
    (independent: the finite-element modes); measured 8/16/32 elements, 1st edge."""
    import dataclasses

    base = BladeReferenceOptions(elements=8, steps_per_period=400, periods=4.0, richardson=False)
    runs = [
        blade_reference_frequency(
            nrel, "1st edge", 12.1, 1.0, options=dataclasses.replace(base, elements=n)
        )
        for n in (8, 16, 32)
    ]
    f = [r.frequency_hz for r in runs]
    order = math.log2(abs(f[1] - f[0]) / abs(f[2] - f[1]))
    assert order == pytest.approx(2.0, abs=0.3)
    extrapolated = f[2] + (f[2] - f[1]) / 3.0
    assert extrapolated == pytest.approx(runs[0].linear_frequency_hz, rel=3e-4)


def _fake_result(label: str, rpm: float, pct: float, status: str = "ok"):
    from rotbeam.reference.blade import BladeReferenceResult

    direction = label.split()[1]
    return BladeReferenceResult(
        blade="uniform beam",
        label=label,
        direction=direction,
        mode=int(label[0]),
        rpm=rpm,
        tip_deflection_percent=pct,
        tip_deflection_m=pct / 100 * TABLE2.length,
        frequency_hz=10.0 + pct,
        frequency_hz_coarse=10.0 + pct,
        linear_frequency_hz=10.0,
        campbell_frequency_hz=10.0,
        measured_tip_m=pct / 100 * TABLE2.length,
        elements=8,
        steps=100,
        time_step=1e-3,
        axial_stiffness=1e9,
        root_strain=0.0,
        mixing=0.3 if status == "mixed" else 0.0,
        spread=0.0,
        inplane_ratio=0.0,
        wall_time=1.0,
        status=status,
        message="",
    )


def test_table_is_written_point_by_point_and_resumed(tmp_path, monkeypatch):
    """A finished point is on disk before the next starts, and a rerun does not redo it."""
    import rotbeam.reference.blade_table as bt

    blade = blade_from_beam(TABLE2)
    out = tmp_path / "table.json"
    calls: list[tuple] = []

    def fake(blade_, mode, rpm, pct, *, options):
        if calls and not out.is_file():
            raise AssertionError("the previous point was not written")
        calls.append((mode, rpm, pct))
        if len(calls) == 3:
            raise KeyboardInterrupt  # killed during the third point
        return _fake_result(mode, rpm, pct, "mixed" if pct == 2.0 else "ok")

    monkeypatch.setattr(bt, "blade_reference_frequency", fake)
    grid = dict(modes=("1st edge",), rpm=(0.0,), tip_deflections=(1.0, 2.0, 3.0))
    with pytest.raises(KeyboardInterrupt):
        bt.exact_beam_table(blade, out=out, **grid)
    saved = json.loads(out.read_text())
    assert len(saved["runs"]) == 2 and not list(tmp_path.glob("*.part"))
    # the mixed point keeps its status and measure, without a frequency for the models
    assert saved["points"][1] == {
        "direction": "edge",
        "mode": 1,
        "rpm": 0.0,
        "tip_deflection_m": pytest.approx(0.02 * TABLE2.length),
        "frequency_hz": None,
        "status": "mixed",
        "mixing": 0.3,
    }
    calls.clear()
    table = bt.exact_beam_table(blade, out=out, **grid)
    assert calls == [("1st edge", 0.0, 3.0)]  # only the missing point is computed
    assert [p["tip_deflection_m"] for p in table["points"]] == pytest.approx(
        [0.01 * TABLE2.length, 0.02 * TABLE2.length, 0.03 * TABLE2.length]
    )
    assert table["points"][0]["frequency_hz"] == 11.0


@needs_exudyn
def test_axial_stiffness_does_not_matter_once_nearly_inextensible():
    """A tenfold EA moves the frequency by less than 1e-4 (uniform beam, spatial cable),
    and the element extrapolation is ``f_2n + (f_2n - f_n)/3``."""
    import dataclasses

    blade = blade_from_beam(TABLE2)
    soft = blade_reference_frequency(blade, "1st flap", 120.0, 2.0, options=COARSE)
    stiff = blade_reference_frequency(
        blade,
        "1st flap",
        120.0,
        2.0,
        options=dataclasses.replace(COARSE, axial_stiffness=10 * soft.axial_stiffness),
    )
    assert stiff.status == soft.status == "ok"
    assert abs(stiff.frequency_hz / soft.frequency_hz - 1.0) < 1e-4
    refined = blade_reference_frequency(
        blade, "1st edge", 120.0, 0.5, options=dataclasses.replace(COARSE, refine_elements=True)
    )
    f1, f2 = refined.frequency_hz_meshes
    assert refined.elements == 2 * COARSE.elements
    assert refined.frequency_hz == pytest.approx(f2 + (f2 - f1) / 3.0, rel=1e-14)
    assert refined.frequency_hz == pytest.approx(refined.linear_frequency_hz, rel=2e-3)
