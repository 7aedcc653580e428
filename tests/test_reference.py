"""Exudyn reference: nonrotating cantilever, exact rotating frequencies, its own convergence."""

from __future__ import annotations

import json
import math

import pytest

from rotbeam.modes.continuum import continuum_frequency_ratio
from rotbeam.reference import ReferenceOptions, reference_frequency
from rotbeam.reference.signal import measure_frequency

SHORT = dict(periods=3.0, steps_per_period=400, engine="exudyn")


def test_zero_crossing_frequency_of_a_sine():
    import numpy as np

    t = np.linspace(0, 10, 2001)
    m = measure_frequency(t, 0.3 * np.cos(2.7 * t))
    assert m.success and m.omega == pytest.approx(2.7, rel=1e-7)


def test_harmonic_fit_exact_for_periodic_record_with_mean_and_even_harmonic():
    """Zero crossings are biased by a mean offset / 2nd harmonic; the fit is not."""
    import numpy as np

    t = np.linspace(0, 6 * 2 * np.pi / 2.7, 1201)
    y = 0.05 + np.cos(2.7 * t) + 0.1 * np.cos(8.1 * t) + 0.03 * np.cos(5.4 * t)
    m = measure_frequency(t, y, expected=2.8)
    assert m.status == "ok" and m.omega == pytest.approx(2.7, rel=1e-9)
    assert abs(m.omega_zero / 2.7 - 1) > 1e-3


def test_harmonic_fit_separates_another_mode_and_flags_it():
    import numpy as np

    t = np.linspace(0, 8 * 2 * np.pi, 1601)
    y = np.cos(t) + 0.1 * np.cos(3 * t) + 0.4 * np.cos(0.41 * t + 1.0)
    m = measure_frequency(t, y, expected=1.05)
    assert m.status == "mixed" and m.success
    assert m.omega == pytest.approx(1.0, rel=2e-3) and m.mixing > 0.2


def test_default_axial_stiffness_is_nearly_inextensible():
    from rotbeam.reference import axial_stiffness_ratio

    assert axial_stiffness_ratio(1, 1.0, ReferenceOptions()) == 1e6
    r = axial_stiffness_ratio(3, 2.0, ReferenceOptions())  # lambda = 123.4
    assert r * 1e-3 == pytest.approx(123.4**2 * 0.625, rel=1e-3)
    assert axial_stiffness_ratio(3, 2.0, ReferenceOptions(axial_stiffness_ratio=1e5)) == 1e5


def test_options_reject_bad_values():
    from rotbeam import InputError

    with pytest.raises(InputError):
        ReferenceOptions(shape="wobbly")
    with pytest.raises(TypeError):
        ReferenceOptions(8)  # keyword-only


@pytest.mark.parametrize("mode", [1, 2])
def test_nonrotating_cantilever_frequencies(mode):
    """omega_n = k_i^2 sqrt(EI/(rho l^4)) to 1.5e-4 with 8 elements, 3 periods."""
    pytest.importorskip("exudyn")
    r = reference_frequency(mode, 0.0, 1e-3, options=ReferenceOptions(elements=8, **SHORT))
    assert r.success, r.message
    assert r.frequency_ratio == pytest.approx(1.0, abs=1.5e-4)
    assert r.tip_amplitude == pytest.approx(1e-3, rel=2e-3)


def test_rotating_linear_matches_exact_inplane():
    pytest.importorskip("exudyn")
    r = reference_frequency(1, 1.0, 1e-3, options=ReferenceOptions(elements=8, **SHORT))
    assert r.success, r.message
    assert r.frequency_ratio == pytest.approx(continuum_frequency_ratio(1, 1.0), abs=3e-4)


def test_time_step_convergence_second_order():
    """Without extrapolation the period error falls ~4x per halving of the step."""
    pytest.importorskip("exudyn")
    f = [
        reference_frequency(
            1,
            0.0,
            1e-3,
            options=ReferenceOptions(
                elements=6, periods=3.0, steps_per_period=s, richardson=False, engine="exudyn"
            ),
        ).frequency_ratio
        for s in (100, 200, 400)
    ]  # 50 steps/period is pre-asymptotic
    e = [abs(x - 1.0) for x in f]
    assert e[0] > e[1] > e[2]
    assert math.log2(e[0] / e[1]) > 1.6


def test_element_convergence():
    pytest.importorskip("exudyn")
    f = [
        reference_frequency(
            2, 0.0, 1e-3, options=ReferenceOptions(elements=n, **SHORT)
        ).frequency_ratio
        for n in (2, 4, 8)
    ]
    e = [abs(x - 1.0) for x in f]
    assert e[0] > e[1] > e[2]


def test_cli_reference_json():
    pytest.importorskip("exudyn")
    from click.testing import CliRunner

    from rotbeam.cli import cli

    res = CliRunner().invoke(
        cli,
        [
            "reference",
            "--mode",
            "1",
            "--speed-ratio",
            "0",
            "--amplitude",
            "0.001",
            "--elements",
            "4",
            "--steps-per-period",
            "100",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert set(out) >= {"frequency_ratio", "tip_amplitude", "elements", "status"}
    assert out["status"] == "ok" and out["elements"] == 4
    assert out["frequency_ratio"] == pytest.approx(1.0, abs=1e-3)


def test_free_hub_small_amplitude_matches_coupled_linearisation():
    """Free hub: the beam turns the light hub back and forth (docs/theory.md, "Free hub
    versus held speed")."""
    pytest.importorskip("exudyn")
    import rotbeam

    r = reference_frequency(
        1, 0.5, 1e-3, options=ReferenceOptions(elements=8, free_hub=True, periods=3.0)
    )
    assert r.success, r.message
    m = rotbeam.hub_beam_model("PM", 1)
    held = rotbeam.linear_frequencies(m, [0.5]).frequency_squared_ratio[0]
    free = rotbeam.linear_frequencies(m, [0.5], hub="free").frequency_squared_ratio[0]
    # single-mode PM linearisation, scaled by the exact held-hub value
    expect = continuum_frequency_ratio(1, 0.5) * math.sqrt(free / held)
    # measured r / expect - 1 = -1.835 %, -1.843 %, -1.844 % with 4, 8, 16 elements: the
    # exact beam is converged in elements, the -1.84 % is the single-mode model's
    # hub-beam coupling (its free/held factor), not a discretisation error.
    assert r.frequency_ratio / expect - 1.0 == pytest.approx(-0.0184, abs=1e-3)
    assert r.frequency_ratio > 2.0 * continuum_frequency_ratio(1, 0.5)


@pytest.mark.slow
def test_reference_mode1_amplitude_dependence_matches_km_nmode():
    """16 elements: the exact beam softens slightly at Omega = 1 (docs/reference.md)."""
    pytest.importorskip("exudyn")
    from rotbeam.reference.free_vibration import multimode_free_vibration

    exudyn = ReferenceOptions(engine="exudyn")
    f = [reference_frequency(1, 1.0, a, options=exudyn).frequency_ratio for a in (0.01, 0.2)]
    km = [
        multimode_free_vibration("KM", 6, mode=1, speed_ratio=1.0, amplitude=a).frequency_ratio
        for a in (0.01, 0.2)
    ]
    assert f[1] < f[0]
    assert f[1] / f[0] - 1 == pytest.approx(km[1] / km[0] - 1, abs=3e-4)
