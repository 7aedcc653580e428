"""Free-vibration backbone by HB: converges to the exact energy-integral period."""

from __future__ import annotations

import numpy as np
import pytest

import rotbeam
from rotbeam.response import backbone_hb, single_term_frequency


def period_integral_frequency(eq, A, nodes=512):
    """2 pi / T, T = int_0^2pi sqrt((1 + eps3 A^2 cos^2)/(k1 + k3 A^2 (1 + cos^2)/2)) dtau.

    Periodic trapezoid rule: exponentially convergent for this analytic integrand.
    """
    tau = 2 * np.pi * np.arange(nodes) / nodes
    c2 = np.cos(tau) ** 2
    A2 = np.asarray(A, float)[:, None] ** 2
    T = (
        np.mean(np.sqrt((1 + eq.eps3 * A2 * c2) / (eq.k1 + eq.k3 * A2 * (1 + c2) / 2)), axis=1)
        * 2
        * np.pi
    )
    return 2 * np.pi / T


AMPS = np.linspace(0.0, 0.3, 16)


@pytest.mark.parametrize("model", ["PM", "KM", "KPM"])
def test_converges_to_the_exact_backbone(model):
    eq = rotbeam.constant_speed_equation(model, 1, 1.0)
    ref = period_integral_frequency(eq, AMPS)
    assert np.allclose(ref, period_integral_frequency(eq, AMPS, 1024), rtol=1e-15)
    Hs = [1, 3, 5, 7, 9]
    err = []
    for H in Hs:
        r = backbone_hb(eq, AMPS, harmonics=H)
        assert r.status == "ok", r.message
        assert np.all(r.residual < 1e-11)
        err.append(np.max(np.abs(r.frequency / ref - 1)))
    err = np.array(err)
    assert np.all(np.diff(err) < 0)
    assert np.polyfit(Hs, np.log(err), 1)[0] < -1.5  # geometric convergence
    assert err[-1] < 1e-8


def test_mode2_km_softens_and_converges():
    eq = rotbeam.constant_speed_equation("KM", 2, 1.0)
    A = np.linspace(0.0, 0.1, 6)
    ref = period_integral_frequency(eq, A)
    errs = [np.max(np.abs(backbone_hb(eq, A, harmonics=H).frequency / ref - 1)) for H in (3, 7, 11)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-6
    assert np.all(np.diff(ref) < 0)  # softening (the paper's Fig. 11)


def test_single_harmonic_is_the_closed_form():
    for model in ("PM", "KM", "KPM"):
        eq = rotbeam.constant_speed_equation(model, 1, 1.0)
        r = backbone_hb(eq, AMPS, harmonics=1)
        assert np.allclose(r.frequency, single_term_frequency(eq, AMPS), rtol=1e-14)


def test_amplitude_is_the_turning_point_and_order_is_kept():
    eq = rotbeam.constant_speed_equation("KM", 1, 1.0)
    A = np.array([0.25, 0.0, 0.1, 0.3])
    r = backbone_hb(eq, A, harmonics=7)
    assert np.array_equal(r.amplitude, A)
    assert r.frequency[1] == pytest.approx(np.sqrt(eq.k1), rel=1e-15)
    assert np.allclose(r.coefficients.sum(axis=1), A, atol=1e-13)  # q(0) = A
    tau = np.linspace(0, 2 * np.pi, 4001)
    ks = np.arange(r.coefficients.shape[1])
    q = r.coefficients @ np.cos(np.outer(ks, tau))
    assert np.allclose(q.max(axis=1), A, atol=1e-12)
    assert np.allclose(q.min(axis=1), -A, atol=1e-12)
    assert np.allclose(r.frequency, period_integral_frequency(eq, A), rtol=1e-7)


def test_failure_and_bad_input():
    cm = rotbeam.constant_speed_equation("CM", 1, 1.2)  # k1 < 0: statically unstable
    r = backbone_hb(cm, [0.1, 0.2])
    assert r.status == "failed" and "statically unstable" in r.message
    assert r.point_status == ("failed", "failed") and np.all(np.isnan(r.frequency))
    with pytest.raises(rotbeam.InputError, match="amplitudes"):
        backbone_hb(cm, [-0.1])
    with pytest.raises(rotbeam.InputError, match="harmonics"):
        backbone_hb(cm, [0.1], harmonics=0)
