"""Linear frequencies: the paper's headline numbers and the free-hub linearisation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotbeam import (
    VARIANTS,
    critical_speed_ratio,
    hub_beam_model,
    linear_frequencies,
    mode_coefficients,
)


def test_paper_headline_ratios():
    """At Omega = 1, PM = KM = 1.1789, KPM = 1.6672; CM unstable (docs/theory.md,
    "Reference values for Table 2")."""
    at1 = {n: linear_frequencies(hub_beam_model(n, 1), [1.0]) for n in VARIANTS}
    assert at1["PM"].frequency_ratio[0] == pytest.approx(1.1789, abs=5e-5)
    assert at1["KM"].frequency_ratio[0] == pytest.approx(1.1789, abs=5e-5)
    assert at1["KPM"].frequency_ratio[0] == pytest.approx(1.6672, abs=5e-5)
    assert not at1["CM"].stable[0] and at1["CM"].frequency_ratio == [None]
    # The paper: KPM "about 65% higher than the linear model".
    assert at1["KPM"].frequency_ratio[0] == pytest.approx(1.65, abs=0.02)


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_cm_critical_speed_equals_own_frequency(mode):
    m = hub_beam_model("CM", mode)
    assert critical_speed_ratio(m) == pytest.approx(1.0, rel=1e-13)
    res = linear_frequencies(m, [0.5, 0.999, 1.0, 1.001, 2.0])
    assert list(res.stable) == [True, True, False, False, False]
    assert res.frequency_squared_ratio[-1] == pytest.approx(1 - 4.0)  # finite, not NaN


@pytest.mark.parametrize("name", ["PM", "KM", "KPM"])
def test_stiffening_models_never_critical(name):
    m = hub_beam_model(name, 2)
    assert critical_speed_ratio(m) is None
    f = linear_frequencies(m, np.linspace(0, 3, 31)).frequency_squared_ratio
    assert np.all(np.diff(f) > 0)


def test_pm_and_km_share_linear_stiffening():
    for mode in (1, 2, 3):
        a = linear_frequencies(hub_beam_model("PM", mode), [0.3, 1, 2]).frequency_squared_ratio
        b = linear_frequencies(hub_beam_model("KM", mode), [0.3, 1, 2]).frequency_squared_ratio
        np.testing.assert_allclose(a, b, rtol=1e-12)


def test_free_hub_linearisation():
    """PM at Omega = 0.5 vibrates at 2.750 omega_1 with the hub free and 1.048 omega_1 with
    the speed held (docs/theory.md, "Free hub versus held speed")."""
    m = hub_beam_model("PM", 1)
    assert linear_frequencies(m, [0.5], hub="free").frequency_ratio[0] == pytest.approx(
        2.750, abs=5e-4
    )
    assert linear_frequencies(m, [0.5], hub="held").frequency_ratio[0] == pytest.approx(
        1.048, abs=5e-4
    )


def test_free_hub_from_eigenvalues_of_linearised_eq36():
    """Independent route: eigenvalues of M^-1 K of the (theta, q) system linearised at spin."""
    m = hub_beam_model("KPM", 2)
    c = m.coefficients
    omega = 0.7
    thd = omega * c.omega_n
    mass = m.mass_matrix(0.0)
    # Perturbation stiffness: only the q row has one, 2 (beta^2 beta_5 - c2 thd^2).
    stiff = np.array([[0.0, 0.0], [0.0, 2 * (c.beta_squared * c.beta5 - m.c2 * thd**2)]])
    w2 = np.linalg.eigvals(np.linalg.solve(mass, stiff)).real.max()
    ours = linear_frequencies(m, [omega], hub="free").frequency_ratio[0]
    assert ours == pytest.approx(math.sqrt(w2) / c.omega_n, rel=1e-12)


def test_heavy_hub_limit():
    """A very heavy hub cannot be turned by the beam: free-hub -> held-hub frequency."""
    from rotbeam import Blade

    beam = Blade.uniform(hub_inertia=1e8)  # within the documented range (rotbeam.limits)
    m = hub_beam_model("PM", 1, beam)
    free = linear_frequencies(m, [0.8], hub="free").frequency_ratio[0]
    held = linear_frequencies(m, [0.8], hub="held").frequency_ratio[0]
    assert free == pytest.approx(held, rel=1e-6)
    assert mode_coefficients(1, beam).beta1 > 1e6
