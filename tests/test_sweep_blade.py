"""Sweep specifications with a blade file: blade axes, values equal to the direct call."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rotbeam import InputError
from rotbeam.blade import load_blade
from rotbeam.modes.rotating import blade_modes
from rotbeam.sweep.spec import SweepSpec, load_spec

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_example_spec_loads_with_blade_axes():
    spec = load_spec(EXAMPLES / "sweep_blade.toml")
    assert spec.blade is not None and spec.blade.name == "NREL 5MW blade"
    assert spec.dims("blade_frequency") == (
        "pitch",
        "stiffness_scale",
        "mass_scale",
        "blade_mode",
        "rpm",
    )
    assert spec.axis("mass_scale").values == (1.0,)  # default
    assert "blade" in spec.to_dict() and "source" not in spec.to_dict()["blade"]


def test_blade_sweep_values_are_the_direct_modes():
    from rotbeam.sweep.run import compute_sweep

    spec = SweepSpec.from_mapping(
        {
            "blade": "nrel5mw_blade.toml",
            "axes": {
                "rpm": [0.0, 12.1],
                "pitch": [0.0, 15.0],
                "mass_scale": [1.0, 1.2],
                "blade_mode": [1, 2, 3],
            },
            "quantities": {"blade_frequency": {}},
        },
        base=EXAMPLES,
    )
    ds = compute_sweep(spec)
    blade = load_blade(EXAMPLES / "nrel5mw_blade.toml")
    direct = blade_modes(blade.replace(pitch=15.0).scaled(mass=1.2), 12.1, n_modes=3)
    got = ds["blade_frequency_hz"].sel(pitch=15.0, mass_scale=1.2, stiffness_scale=1.0, rpm=12.1)
    np.testing.assert_allclose(got.values, direct.frequencies_hz, rtol=1e-12)
    assert np.all(ds["blade_status"].values == 0)
    share = ds["blade_flap_share"].sel(pitch=0.0, mass_scale=1.0, rpm=0.0).values.ravel()
    assert share[0] > 0.9 and share[1] < 0.1  # 1st flap, 1st edge


@pytest.mark.parametrize(
    "data, needle",
    [
        ({"quantities": {"blade_frequency": {}}}, "blade: missing"),
        ({"blade": "nrel5mw_blade.toml", "quantities": ["linear_frequency"]}, "blade: not used"),
        (
            {
                "blade": "nrel5mw_blade.toml",
                "axes": {"mass_scale": [0.0]},
                "quantities": ["blade_frequency"],
            },
            r"axes\.mass_scale\[0\]: must be > 0",
        ),
        ({"blade": "nope.toml", "quantities": ["blade_frequency"]}, "no such file"),
    ],
)
def test_blade_spec_errors(data, needle):
    with pytest.raises(InputError, match=needle):
        SweepSpec.from_mapping(data, base=EXAMPLES)
