"""Sweep specifications: layout, validation naming the key, canonical identity, chunk plan."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rotbeam
from rotbeam.sweep import QUANTITIES, SweepSpec, load_spec, plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def spec(**axes) -> SweepSpec:
    quantities = axes.pop("quantities", {"nonlinear_frequency": {}})
    return SweepSpec.from_mapping({"axes": axes, "quantities": quantities})


def test_example_specs_load():
    s = load_spec(EXAMPLES / "sweep_design.toml")
    assert s.dims("nonlinear_frequency") == (
        "model",
        "mode",
        "hub_radius_ratio",
        "speed_ratio",
        "amplitude",
    )
    assert s.dims("free_linear_frequency")[3] == "hub_mass"  # free hub depends on M_H
    assert s.shape("nonlinear_frequency") == (3, 3, 4, 41, 31)
    sim = load_spec(EXAMPLES / "sweep_simulation.toml")
    assert sim.dims("forced_response")[-2:] == ("damping", "force")


def test_defaults_fill_missing_axes_and_options():
    s = spec(amplitude=[0.1])
    assert [a.name for a in s.axes] == ["model", "mode", "hub_radius", "speed_ratio", "amplitude"]
    assert s.axis("model").values == ("PM",) and s.axis("mode").values == (1,)
    assert s.axis("hub_radius").values == (rotbeam.TABLE2.hub_radius,)
    opts = s.quantity("nonlinear_frequency").option_dict()
    assert opts == {"tol": 1e-13, "max_nodes": 1 << 16}  # period_integral_frequency's own defaults
    assert (
        s.quantity("nonlinear_frequency").chunk_size == QUANTITIES["nonlinear_frequency"].chunk_size
    )


def test_range_and_list_give_the_same_hash():
    a = spec(amplitude={"start": 0.0, "stop": 0.5, "num": 3}, model=["pm", "KM"])
    b = spec(amplitude=[0.0, 0.25, 0.5], model=["PM", "KM"])
    assert a.canonical() == b.canonical() and a.hash == b.hash
    c = spec(amplitude=[0.0, 0.25, 0.5], model=["KM", "PM"])
    assert c.hash != a.hash  # axis order is part of the result layout


def test_hub_radius_ratio_axis_builds_the_beam():
    s = spec(amplitude=[0.1], hub_radius_ratio=[0.0, 0.5])
    assert s.radius_axis == "hub_radius_ratio"
    assert s.beam_for(0.5).hub_radius == pytest.approx(0.2)
    assert s.beam_for(0.5).delta == pytest.approx(0.5)


@pytest.mark.parametrize(
    "data, key",
    [
        ({"axes": {"speed": [1.0]}}, "axes.speed: unknown key"),
        ({"axes": {"amplitude": {"start": 0, "stop": 1}}}, "axes.amplitude.num: missing"),
        ({"axes": {"amplitude": {"start": 0, "stop": 1, "num": 0}}}, "axes.amplitude.num"),
        ({"axes": {"amplitude": [0.1], "model": ["PM", "XM"]}}, "axes.model[1]"),
        ({"axes": {"amplitude": [0.1, 1.5]}}, "axes.amplitude[1]: must be in [0, 1], got 1.5"),
        ({"axes": {"amplitude": [0.1, 0.1]}}, "axes.amplitude: value 0.1 is repeated"),
        ({"axes": {"amplitude": [0.1], "mode": [1.5]}}, "axes.mode[0]: expected an integer"),
        ({"axes": {"amplitude": [0.1], "speed_ratio": [-1.0]}}, "axes.speed_ratio[0]"),
        ({"axes": {"amplitude": [0.1], "hub_mass": [1.0]}}, "axes.hub_mass: not used"),
        ({"axes": {}}, "axes.amplitude: missing (required by nonlinear_frequency)"),
        (
            {"axes": {"amplitude": [0.1], "hub_radius": [0.1], "hub_radius_ratio": [0.1]}},
            "axes.hub_radius_ratio: give either",
        ),
        (
            {
                "axes": {"amplitude": [0.1]},
                "beam": {"length": -1.0, "flexural_rigidity": 75.0, "mass_per_length": 1.35},
                "hub": {"radius": 0.05, "mass": 3.18},
            },
            "beam.length",
        ),
        (
            {"axes": {"amplitude": [0.1]}, "quantities": {"nonlinear_frequency": {"tols": 1}}},
            "quantities.nonlinear_frequency.tols: unknown key",
        ),
        (
            {"axes": {"amplitude": [0.1]}, "quantities": {"nonlinear_frequency": {"tol": "x"}}},
            "quantities.nonlinear_frequency.tol: expected a number",
        ),
        (
            {
                "axes": {"amplitude": [0.1]},
                "quantities": {"nonlinear_frequency": {"chunk_size": 0}},
            },
            "quantities.nonlinear_frequency.chunk_size",
        ),
        (
            {"axes": {"amplitude": [0.1]}, "quantities": {"nonsense": {}}},
            "quantities.nonsense: unknown key",
        ),
        (
            {"axes": {}, "quantities": {"spin_up": {"options": {"rtol": 1.0}}}},
            "quantities.spin_up.options.rtol",
        ),
        (
            {"axes": {"speed_ratio": [0.0, 1.0]}, "quantities": {"spin_up": {}}},
            "axes.speed_ratio[0] (for spin_up)",
        ),
        (
            {"axes": {"force": [0.01]}, "quantities": {"forced_response": {"freq_range": [2, 1]}}},
            "quantities.forced_response.freq_range: must be increasing",
        ),
        ({"axes": {"amplitude": [0.1]}}, "quantities: missing"),
        (
            {"axes": {"amplitude": [0.1]}, "quantities": ["nonlinear_frequency"], "extra": 1},
            "extra: unknown key",
        ),
    ],
)
def test_validation_errors_name_the_key(data, key):
    data = dict(data)
    if "quantities" not in data and key != "quantities: missing":
        data["quantities"] = {"nonlinear_frequency": {}}
    with pytest.raises(rotbeam.InputError) as info:
        SweepSpec.from_mapping(data)
    assert key in str(info.value)
    assert "\n" not in str(info.value)


def test_missing_optional_extra_is_an_input_error(monkeypatch):
    """Without Exudyn the reference quantity is refused up front, naming the package."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "exudyn" else real(name, *a)
    )
    with pytest.raises(
        rotbeam.InputError, match="quantities.reference_frequency: needs the optional package"
    ):
        spec(amplitude=[0.1], quantities={"reference_frequency": {}})


def test_load_spec_file_errors(tmp_path):
    with pytest.raises(rotbeam.InputError, match="sweep spec .*missing.toml"):
        load_spec(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[axes\n")
    with pytest.raises(rotbeam.InputError, match="invalid TOML"):
        load_spec(bad)


def test_plan_covers_every_point_once_whatever_the_chunk_size():
    for chunk in (1, 7, 64, 10**6):
        s = spec(
            amplitude={"start": 0, "stop": 0.3, "num": 13},
            model=["PM", "KM", "CM"],
            speed_ratio=[0.0, 1.0, 2.0],
            quantities={
                "nonlinear_frequency": {"chunk_size": chunk},
                "linear_frequency": {"chunk_size": chunk},
            },
        )
        chunks = plan(s)
        for name in ("nonlinear_frequency", "linear_frequency"):
            mine = [c for c in chunks if c.quantity == name]
            covered = np.concatenate([np.arange(c.start, c.stop) for c in mine])
            assert np.array_equal(covered, np.arange(math.prod(s.shape(name))))
            assert max(c.size for c in mine) <= chunk
        assert len({c.id for c in chunks}) == len(chunks)
