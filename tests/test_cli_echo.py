"""Inputs are echoed as given and derived values named apart; the help writes the models
as the paper does; figures and reports name a blade by its file's title."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from rotbeam.cli import cli

PYBMODES = Path(__import__("pybmodes").__file__).parent / "_examples"


def _invoke(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def test_response_echoes_the_force_as_given():
    """A uniform load on 3 modes: the force is the input, the largest modal projection
    of it has its own name (it differs: the load's share on each mode)."""
    r = _invoke(
        "response", "--model", "KM", "--mode", "1", "--n-modes", "3", "--load", "uniform",
        "--force", "0.001", "--damping", "0.02", "--freq-range", "1.1", "1.25", "--json",
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["force"] == 0.001 and data["damping"] == 0.02
    assert data["largest_modal_force"] > 0 and data["largest_modal_force"] != 0.001


@pytest.mark.parametrize(("command", "choices"), [
    ("linear", "[CM|PM|KM|KPM]"), ("cascade", "[CM|PM|KM|KPM|all]"),
])  # fmt: skip
def test_help_writes_the_models_as_the_paper_does(command, choices):
    r = _invoke(command, "--help")
    assert choices in r.output and choices.lower() not in r.output
    bad = _invoke(command, "--model", "xx")
    assert bad.exit_code == 2 and "'CM', 'PM', 'KM', 'KPM'" in bad.output


def test_a_blade_is_named_by_its_file():
    from rotbeam.blade import load_blade
    from rotbeam.studies.blade.naming import blade_title, deck_mesh_elements

    bmi = (
        PYBMODES / "sample_inputs/reference_turbines/05_iea15_monopile/05_iea15_monopile_blade.bmi"
    )
    blade = load_blade(bmi, warn=False)
    assert blade.name == "05_iea15_monopile_blade"  # the reader keeps the stem
    assert blade_title(blade).startswith("IEA-15-240-RWT")  # the deck's own title line
    assert deck_mesh_elements(blade) == 20
    ed = load_blade(
        PYBMODES / "reference_decks/nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat",
        warn=False,
    )
    # an ElastoDyn description's first sentence, not its whole line
    assert blade_title(ed) == "NREL 5.0 MW Baseline Wind Turbine for Use in Offshore Analysis"
    toml = load_blade(Path(__file__).parents[1] / "examples" / "nrel5mw_blade_openfast.toml")
    assert blade_title(toml) == toml.name and deck_mesh_elements(toml) is None
