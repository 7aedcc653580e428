"""Bad input raises :class:`rotbeam.InputError` naming the field, in every layer."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import rotbeam
from rotbeam import InputError
from rotbeam.frequency import approximate_frequency, period_integral_frequency
from rotbeam.models.linear import multimode_linear_frequencies
from rotbeam.reference.free_vibration import multimode_free_vibration
from rotbeam.sweep import SweepSpec


def _spec():
    return SweepSpec.from_mapping(
        {"axes": {"amplitude": [0.1]}, "quantities": {"nonlinear_frequency": {}}}
    )


CASES = {
    "hub": lambda: rotbeam.linear_frequencies(rotbeam.hub_beam_model("PM", 1), [1.0], hub="x"),
    "method": lambda: approximate_frequency("ttm3", 1.0, 0.0, 0.0, 0.1),
    "amplitude": lambda: period_integral_frequency(1.0, 0.0, 0.0, -0.1),
    "tol": lambda: period_integral_frequency(1.0, 0.0, 0.0, 0.1, tol=0.0),
    "max_nodes": lambda: period_integral_frequency(1.0, 0.0, 0.0, 0.1, max_nodes=2),
    "k3": lambda: period_integral_frequency(1.0, float("nan"), 0.0, 0.1),
    "derivative": lambda: rotbeam.cantilever_mode(1)(0.5, 4),
    "shape": lambda: multimode_free_vibration("PM", 2, shape="flat"),
    "mode": lambda: multimode_linear_frequencies("PM", 2, [1.0], mode=3),
    "scalar()": lambda: period_integral_frequency(1.0, 0.0, 0.0, [0.1, 0.2]).scalar(),
    "quantity": lambda: _spec().quantity("spin_up"),
    "axis": lambda: _spec().axis("damping"),
}


@pytest.mark.parametrize("field", sorted(CASES))
def test_bad_input_is_an_input_error_naming_the_field(field):
    with pytest.raises(InputError) as info:
        CASES[field]()
    message = str(info.value)
    assert message.startswith(f"{field}:") or f"{field}:" in message, message
    assert "\n" not in message


def test_the_library_raises_no_bare_value_error():
    """Only :mod:`rotbeam.status` raises ``ValueError`` (an unknown status is a bug in
    rotbeam, not bad input); everything else that refuses a value raises InputError."""
    package = Path(rotbeam.__file__).parent
    offenders = []
    for path in package.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and node.exc is not None:
                exc = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                name = getattr(exc, "id", None)
                if name in ("ValueError", "TypeError", "KeyError") and path.name != "status.py":
                    offenders.append(f"{path.relative_to(package)}:{node.lineno} {name}")
    # cli/_common.py converts a parse failure internally (raise ValueError, caught below it)
    assert [o for o in offenders if not o.startswith("cli/_common.py")] == []
