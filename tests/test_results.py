"""The one result base: a result saves, loads back equal, and says what it is in its status."""

from __future__ import annotations

import numpy as np
import pytest

import rotbeam
from rotbeam.results import Result
from rotbeam.simulation import SimulationResult, spin_up


def test_a_simulation_saves_and_loads_back_equal(tmp_path):
    r = spin_up(rotbeam.hub_beam_model("PM", 1), 0.5, duration=0.3)
    path = r.save(tmp_path / "run.json")
    back = SimulationResult.load(path)
    assert back.to_dict() == r.to_dict()
    for name in SimulationResult.SERIES:
        a, b = getattr(r, name), getattr(back, name)
        assert (a is None and b is None) or np.array_equal(a, b)
    assert back.success and back.usable


def test_json_keys_carry_units_and_both_forms():
    """The payload names its unit (``_s``, ``_rad_s``, ``_hz``, ``_rpm``) and gives the
    physical value beside the ratio, from the model's one scales object."""
    model = rotbeam.hub_beam_model("PM", 1)
    d = spin_up(model, 0.5, duration=0.3).to_dict()
    assert {"time_reached_s", "pulse_end_s", "omega_n_rad_s", "final_speed_rpm"} <= set(d)
    assert not {"time_reached", "pulse_end", "omega_n"} & set(d)
    assert d["final_speed_rpm"] == pytest.approx(model.scales.rpm(d["final_speed_ratio"]))
    assert d["vibration_frequency_hz"] == pytest.approx(
        model.scales.hz(d["vibration_frequency_ratio"])
    )


def test_every_status_bearing_result_derives_from_the_base():
    from rotbeam.nnm import NNMResult
    from rotbeam.reference.free_vibration import FreeVibration
    from rotbeam.response import BackboneResult, ResponseCurve, SteadyState

    for cls in (SimulationResult, ResponseCurve, BackboneResult, NNMResult, FreeVibration):
        assert issubclass(cls, Result), cls
    assert issubclass(SteadyState, Result)


def test_load_refuses_another_kind_of_file(tmp_path):
    path = tmp_path / "x.json"
    path.write_text('{"type": "Other", "frequency_hz": 3}', encoding="utf-8")
    with pytest.raises(ValueError, match="not a SimulationResult .a .Other. file"):
        SimulationResult.load(path)
