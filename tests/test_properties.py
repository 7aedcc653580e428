"""Beam-hub properties: Table 2, derived scales, TOML loading and validation."""

from __future__ import annotations

import math

import pytest

from rotbeam import TABLE2, Blade, InputError, load_beam


def test_table2_scales():
    # beta^2 = EI/(rho l^4) = 2170.1 s^-2, delta = 0.125 (docs/theory.md, Table 2 values).
    assert TABLE2.beta_squared == pytest.approx(75 / (1.35 * 0.4**4), rel=1e-15)
    assert round(TABLE2.beta_squared, 1) == 2170.1
    assert TABLE2.delta == pytest.approx(0.125)
    assert TABLE2.hub_inertia_value == pytest.approx(0.5 * 3.18 * 0.05**2)


def test_toml_round_trip(tmp_path):
    beam = Blade.uniform(
        length=1.2,
        flexural_rigidity=3e4,
        mass_per_length=10.0,
        hub_radius=0.0,
        hub_mass=0.0,
        hub_inertia=2.5,
    )
    path = tmp_path / "b.toml"
    path.write_text(beam.to_toml())
    assert load_beam(path) == beam


def test_zero_hub_allowed(tmp_path):
    path = tmp_path / "b.toml"
    path.write_text(
        "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=0\nmass=0\n"
    )
    beam = load_beam(path)
    assert beam.hub_radius == 0 and beam.hub_inertia_value == 0


@pytest.mark.parametrize(
    ("text", "key"),
    [
        (
            "[beam]\nlength=-1\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=0\nmass=0",
            "beam.length",
        ),
        (
            "[beam]\nlength=1\nflexural_rigidity=0\nmass_per_length=1\n[hub]\nradius=0\nmass=0",
            "beam.flexural_rigidity",
        ),
        (
            "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=nan\n[hub]\nradius=0\nmass=0",
            "beam.mass_per_length",
        ),
        ("[beam]\nlength=1\nflexural_rigidity=1\n[hub]\nradius=0\nmass=0", "beam.mass_per_length"),
        (
            "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\nlenght=2\n"
            "[hub]\nradius=0\nmass=0",
            "beam.lenght",
        ),
        (
            "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=-0.1\nmass=0",
            "hub.radius",
        ),
        (
            "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=0\nmass=0\n"
            "inertia=-1",
            "hub.inertia",
        ),
        (
            "[beam]\nlength='a'\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=0\nmass=0",
            "beam.length",
        ),
        (
            "[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\n[hub]\nradius=0\nmass=0\n"
            "[extra]\nx=1",
            "extra",
        ),
        ("[beam]\nlength=1\nflexural_rigidity=1\nmass_per_length=1\n", "hub"),
    ],
)
def test_bad_values_name_the_key(tmp_path, text, key):
    path = tmp_path / "b.toml"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        load_beam(path)
    assert str(info.value).startswith(key)


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(InputError, match="beam file"):
        load_beam(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[beam\n")
    with pytest.raises(InputError, match="invalid TOML"):
        load_beam(bad)


@pytest.mark.parametrize("value", [0.0, -1.0, math.inf, math.nan])
def test_dataclass_validates(value):
    with pytest.raises(InputError, match="^length"):
        Blade.uniform(length=value)
