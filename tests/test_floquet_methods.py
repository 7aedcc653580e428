"""N-mode Floquet stability: the Magnus monodromy (default) against Hill's method.

Two independent routes to the same multipliers: a time-domain product of matrix
exponentials over one period (fourth-order Magnus, :func:`rotbeam.response.hbcore.
multipliers`) and the eigenvalues of the frequency-domain Hill matrix built from the HB
Jacobian's blocks (:func:`rotbeam.response.hill.hill_multipliers`). Hill's truncation
error is spectral in ``H``, Magnus's falls as ``h^4``; they must meet.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam.models.nmode import multimode_model
from rotbeam.response import frequency_response, harmonic_basis, hbcore
from rotbeam.response.hill import hill_multipliers


@pytest.fixture(scope="module")
def branch():
    """3-mode PM forced response through its hardening peak (two folds, unstable middle)."""
    system = multimode_model("PM", 3).held_speed(
        1.0, mode=1, force=np.array([0.005, 0.0, 0.0]), damping=0.01
    )
    curve = frequency_response(system, harmonics=5, freq_range=(0.8, 2.5))
    assert curve.status == "ok" and len(curve.folds) == 2
    return system, harmonic_basis(5), curve


def test_magnus_and_hill_agree_along_a_branch_with_folds(branch):
    system, basis, curve = branch
    X, w = curve.coefficients, curve.frequency
    magnus = hbcore.multipliers(system, basis, X, w)
    hill = hill_multipliers(system, basis, X, w)
    # multiplier moduli: the default Magnus steps are within 1e-6 of Hill's method
    assert np.max(np.abs(np.abs(magnus) - np.abs(hill))) < 1e-6
    assert np.max(np.abs(np.sort_complex(magnus) - np.sort_complex(hill))) < 1e-5
    # same stability verdict at every point, and the fold-bounded middle is unstable
    tol = 1e-5
    s_m = np.abs(magnus).max(axis=1) <= 1 + tol
    s_h = np.abs(hill).max(axis=1) <= 1 + tol
    np.testing.assert_array_equal(s_m, s_h)
    i, j = sorted(f.index for f in curve.folds)
    assert not s_m[i + 1 : j].any() and s_m[: i - 1].all() and s_m[j + 2 :].all()
    np.testing.assert_array_equal(curve.stable, s_h)  # the curve's own verdict


def test_magnus_converges_at_fourth_order_to_hill(branch):
    """Self-convergence gives the order; the converged Magnus value meets Hill's."""
    system, basis, curve = branch
    k = int(np.argmax(curve.amplitude))  # the strongest nonlinearity on the branch
    X, w = curve.coefficients[k : k + 1], curve.frequency[k : k + 1]
    mu = {
        n: np.sort_complex(hbcore.multipliers(system, basis, X, w, steps=n)[0])
        for n in (32, 64, 128, 256)
    }
    diff = [np.max(np.abs(mu[n] - mu[2 * n])) for n in (32, 64, 128)]
    rates = np.log2(np.array(diff[:-1]) / np.array(diff[1:]))
    assert np.all(rates > 3.7), (diff, rates)
    hill = np.sort_complex(hill_multipliers(system, basis, X, w)[0])
    assert np.max(np.abs(mu[256] - hill)) < 1e-7
