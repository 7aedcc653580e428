"""Nonlinear natural frequencies of eq. (38): exact period integral against independent
routes (time integration, elliptic integrals, linear limit) and the approximations."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import ellipk

from rotbeam import VARIANTS, constant_speed_equation
from rotbeam.frequency import (
    approximate_frequency,
    period_integral_frequency,
    time_domain_frequency,
)
from rotbeam.frequency.curves import (
    approximation_errors,
    backbone,
    frequency_ratio,
    frequency_vs_speed,
)


@pytest.mark.parametrize("name", ["PM", "KM", "KPM"])
@pytest.mark.parametrize("mode", [1, 2, 3])
def test_exact_equals_time_domain(name, mode):
    eq = constant_speed_equation(name, mode, speed_ratio=1.0)
    for amp in (0.02, 0.15):
        exact = period_integral_frequency(eq.k1, eq.k3, eq.eps3, amp).frequency_ratio
        direct = time_domain_frequency(eq, amp).frequency_ratio
        assert float(direct) == pytest.approx(float(exact), rel=1e-8)


@pytest.mark.parametrize("name", list(VARIANTS))
def test_small_amplitude_limit_is_linear(name):
    eq = constant_speed_equation(name, 2, speed_ratio=0.6)
    amps = np.array([1e-3, 1e-4, 0.0])
    f = period_integral_frequency(eq.k1, eq.k3, eq.eps3, amps).frequency_ratio
    lin = np.sqrt(eq.k1)
    assert f[2] == pytest.approx(lin, rel=1e-14)
    # The deviation is quadratic in A: two decades of A give four of frequency change.
    dev = np.abs(f[:2] - lin)
    if dev[0] > 0:
        assert np.log10(dev[0] / dev[1]) == pytest.approx(2.0, abs=0.01)


@pytest.mark.parametrize("k3", [2.0, 0.3, -0.5])
def test_duffing_elliptic_closed_form(k3):
    """eps_3 = 0: T = 4 K(m) / sqrt(k1 + k3 A^2), m = k3 A^2 / (2 (k1 + k3 A^2))."""
    k1 = 1.3
    amps = np.linspace(0.05, 1.0, 20)
    amps = amps[k1 + k3 * amps**2 > 0.05]
    m = k3 * amps**2 / (2 * (k1 + k3 * amps**2))
    closed = np.pi * np.sqrt(k1 + k3 * amps**2) / (2 * ellipk(m))
    ours = period_integral_frequency(k1, k3, 0.0, amps).frequency_ratio
    np.testing.assert_allclose(ours, closed, rtol=1e-12)


def test_pure_inertia_nonlinearity_closed_form():
    """k3 = 0: <sqrt(1 + e c^2)> = (2/pi) E(-e) with e = eps3 A^2 (complete elliptic E)."""
    from scipy.special import ellipe

    k1, eps3 = 2.0, 40.0
    amps = np.linspace(0.01, 0.4, 9)
    e = eps3 * amps**2
    closed = np.sqrt(k1) / ((2 / np.pi) * ellipe(-e))
    ours = period_integral_frequency(k1, 0.0, eps3, amps).frequency_ratio
    np.testing.assert_allclose(ours, closed, rtol=1e-12)


def test_statuses_and_no_garbage():
    # CM beyond the critical speed: statically unstable, for every amplitude.
    cm = constant_speed_equation("CM", 1, speed_ratio=1.5)
    r = period_integral_frequency(cm.k1, cm.k3, cm.eps3, [0.0, 0.1])
    assert list(r.status) == ["statically_unstable"] * 2
    assert r.frequency_ratio.shape == (2,)
    # A softening potential: the orbit exists below the barrier A^2 = -k1/k3 only.
    r = period_integral_frequency(1.0, -4.0, 0.0, [0.3, 0.49, 0.5, 0.7])
    assert list(r.status) == ["ok", "ok", "no_periodic_orbit", "no_periodic_orbit"]
    assert np.isfinite(r.frequency_ratio[:2]).all()
    assert r.frequency_ratio[1] < r.frequency_ratio[0]  # slows towards the separatrix


def test_near_separatrix_converges_or_says_so():
    barrier = 0.5
    r = period_integral_frequency(1.0, -4.0, 0.0, barrier * (1 - np.array([1e-3, 1e-12])))
    assert r.status[0] == "ok"
    assert r.status[1] in ("ok", "not_converged")


def test_vectorised_equals_scalar():
    eq = constant_speed_equation("KPM", 3, speed_ratio=1.0)
    amps = np.linspace(0, 0.2, 7)
    vec = period_integral_frequency(eq.k1, eq.k3, eq.eps3, amps).frequency_ratio
    one = [float(period_integral_frequency(eq.k1, eq.k3, eq.eps3, a).frequency_ratio) for a in amps]
    np.testing.assert_allclose(vec, one, rtol=1e-14)


def test_closed_form_means_in_ttm():
    """ttm1 is sqrt(<f>) and ttm2 its second-order correction: check against quadrature."""
    eq = constant_speed_equation("KM", 2, speed_ratio=1.0)
    a = 0.2
    tau = np.pi * (np.arange(4096) + 0.5) / 4096
    c2 = np.cos(tau) ** 2
    f = (eq.k1 + eq.k3 * a * a * (1 + c2) / 2) / (1 + eq.eps3 * a * a * c2)
    ttm1 = approximate_frequency("ttm1", eq.k1, eq.k3, eq.eps3, a).frequency_ratio
    ttm2 = approximate_frequency("ttm2", eq.k1, eq.k3, eq.eps3, a).frequency_ratio
    assert float(ttm1) == pytest.approx(np.sqrt(f.mean()), rel=1e-13)
    g2 = np.mean((f / f.mean() - 1) ** 2)
    assert float(ttm2) == pytest.approx(np.sqrt(f.mean()) / (1 + 0.375 * g2), rel=1e-13)


def test_approximation_orders():
    """Errors against exact: hb1 and ttm1 are O(A^4); ttm2 is O(A^8), since the
    third-order term <g^3> of its expansion vanishes to O(A^8) (fitted log-log slopes)."""
    eq = constant_speed_equation("KPM", 2, speed_ratio=1.0)
    amps = np.array([0.01, 0.02, 0.04])
    exact = period_integral_frequency(eq.k1, eq.k3, eq.eps3, amps).frequency_ratio
    for method, order in (("ttm1", 4), ("hb1", 4), ("ttm2", 8)):
        approx = approximate_frequency(method, eq.k1, eq.k3, eq.eps3, amps).frequency_ratio
        slope = np.polyfit(np.log(amps), np.log(np.abs(approx / exact - 1)), 1)[0]
        assert slope == pytest.approx(order, abs=0.15), method


def test_error_report_over_paper_range():
    rows = approximation_errors(models=("PM", "KM"), modes=(1, 3))
    worst = {(r["model"], r["mode"], r["method"]): r["max_relative_error"] for r in rows}
    assert worst[("PM", 1, "ttm2")] < 1e-6  # PM mode 1 is nearly linear over A <= 0.3
    assert worst[("KM", 3, "ttm1")] > 0.1  # the paper's method fails for KM mode 3


def test_paper_qualitative_findings():
    """PM hardens for modes 1-3; KM softens for modes 2 and 3 (paper, Figs. 10-12)."""
    for mode in (1, 2, 3):
        pm = backbone("PM", mode, 1.0, [0.0, 0.1], methods=("exact",)).results["exact"]
        assert pm.frequency_ratio[1] > pm.frequency_ratio[0]
    for mode in (2, 3):
        km = backbone("KM", mode, 1.0, [0.0, 0.1], methods=("exact",)).results["exact"]
        assert km.frequency_ratio[1] < km.frequency_ratio[0]


def test_frequency_vs_speed_cm_ends_at_critical():
    curves = frequency_vs_speed(("CM", "PM"), 1, np.linspace(0, 2, 21), amplitude=0.05)
    cm = curves.results["CM"]
    assert cm.ok[:10].all() and not cm.ok[10:].any()  # Omega >= 1 is unstable for CM
    assert np.all(np.diff(curves.results["PM"].frequency_ratio) > 0)


def test_frequency_ratio_dispatch_rejects_unknown():
    from rotbeam import InputError

    with pytest.raises(InputError, match="method"):
        frequency_ratio(constant_speed_equation("PM", 1, 1.0), 0.1, method="magic")


def test_harmonic_balance_converges_to_exact():
    """H-term harmonic balance -> exact as H grows (geometric convergence), through the
    same dispatch the CLI uses; unstable points keep their status."""
    eq = constant_speed_equation("KM", 2, speed_ratio=1.0)
    exact = float(frequency_ratio(eq, 0.2).frequency_ratio)
    errors = [
        abs(float(frequency_ratio(eq, 0.2, method="hb", harmonics=h).frequency_ratio) / exact - 1)
        for h in (7, 11, 15, 19)
    ]
    assert errors[-1] < 1e-7
    assert all(b < 0.2 * a for a, b in zip(errors, errors[1:]))
    cm = constant_speed_equation("CM", 1, speed_ratio=2.0)
    assert frequency_ratio(cm, [0.1], method="hb").status[0] == "statically_unstable"
