"""Every CLI default that the library also has is the library's (one source of truth)."""

from __future__ import annotations

import inspect

import click
import numpy as np
import pytest

import rotbeam
from rotbeam.cli import COMMANDS, cli
from rotbeam.frequency.curves import DEFAULT_AMPLITUDES, backbone, frequency_ratio
from rotbeam.models.linear import linear_frequencies
from rotbeam.reference import ReferenceOptions
from rotbeam.reference.adjudicate import AdjudicationOptions
from rotbeam.response import ContinuationOptions, frequency_response
from rotbeam.response.forced import modal_frequency_response
from rotbeam.simulation import spin_up
from rotbeam.simulation.cascade import cascade


def _default(target, name):
    return inspect.signature(target).parameters[name].default


def _cli_default(command: str, option: str):
    cmd = cli.get_command(click.Context(cli), command)
    (param,) = [p for p in cmd.params if p.name == option]
    return param.default


# (command, CLI option, library object, library parameter)
PAIRS = [
    ("reference", "elements", ReferenceOptions, "elements"),
    ("reference", "steps_per_period", ReferenceOptions, "steps_per_period"),
    ("adjudicate", "n_modes", AdjudicationOptions, "n_modes"),
    ("adjudicate", "workers", AdjudicationOptions, "workers"),
    ("response", "damping", modal_frequency_response, "damping"),
    ("response", "harmonics", frequency_response, "harmonics"),
    ("response", "freq_range", frequency_response, "freq_range"),
    ("response", "max_amplitude", ContinuationOptions, "max_amplitude"),
    ("frequency", "harmonics", frequency_ratio, "harmonics"),
    ("backbone", "speed_ratio", backbone, "speed_ratio"),
    ("linear", "hub", linear_frequencies, "hub"),
    ("simulate", "duration", spin_up, "duration"),
    ("cascade", "duration", cascade, "duration"),
]


@pytest.mark.parametrize(("command", "option", "target", "name"), PAIRS)
def test_cli_default_is_the_librarys(command, option, target, name):
    want = _default(target, name)
    got = _cli_default(command, option)
    assert (tuple(got) if isinstance(want, tuple) else got) == want


def test_grid_and_list_defaults_spell_the_librarys():
    from rotbeam.cli._common import parse_range

    amps = _cli_default("backbone", "amplitudes")
    assert parse_range(amps, "amplitudes") == pytest.approx(list(DEFAULT_AMPLITUDES), abs=1e-15)
    assert _cli_default("backbone", "methods").split(",") == list(_default(backbone, "methods"))


def test_the_adjudication_discretisation_is_the_references():
    assert AdjudicationOptions().elements == ReferenceOptions().elements
    assert AdjudicationOptions().steps_per_period == ReferenceOptions().steps_per_period


def test_undamped_by_default_as_in_the_paper():
    """Decided: eq. (40) is undamped in the paper (Figs. 13-15), so zeta = 0 by default
    in the library and the CLI alike (``frequency_response`` takes ``None`` = 0 for
    eq. 40, since an N-mode system carries its own damping)."""
    assert _default(modal_frequency_response, "damping") == 0.0
    assert _cli_default("response", "damping") == 0.0
    assert _default(frequency_response, "damping") is None
    eq = rotbeam.constant_speed_equation("PM", 1, speed_ratio=1.0)
    a = frequency_response(eq, force=0.005, freq_range=(1.1, 1.3))
    b = frequency_response(eq, force=0.005, damping=0.0, freq_range=(1.1, 1.3))
    assert a.damping == b.damping == 0.0
    assert np.array_equal(a.amplitude, b.amplitude)


def test_pairs_cover_real_commands():
    assert {c for c, *_ in PAIRS} <= set(COMMANDS)
