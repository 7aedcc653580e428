"""rotbeam's own DOP853 tableau: equal to SciPy's, and a method of order 8 with error
estimators of orders 5 and 3 (order conditions and a measured convergence rate)."""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam.simulation import _dop853 as dop


def test_equals_scipys_tableau_bit_for_bit():
    """Same numbers, so the compiled kernel and scipy.integrate.DOP853 take the same steps."""
    scipy_dop = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")
    for name in ("A", "B", "C", "D", "E3", "E5"):
        assert np.array_equal(getattr(dop, name), getattr(scipy_dop, name)), name
    for name in ("N_STAGES", "N_STAGES_EXTENDED", "INTERPOLATOR_POWER"):
        assert getattr(dop, name) == getattr(scipy_dop, name), name


def test_order_conditions():
    """Row sums are the nodes; the quadrature conditions b c^(k-1) = 1/k hold to k = 8
    and fail at k = 9; the order-3 and order-5 estimators annihilate c^k below 3 and 5;
    some non-bushy trees of orders 4 and 5 (Hairer, Norsett & Wanner, Sec. II.2)."""
    c, b, a = dop.C[: dop.N_STAGES], dop.B, dop.A[: dop.N_STAGES, : dop.N_STAGES]
    assert np.allclose(dop.A.sum(axis=1), dop.C, atol=1e-14, rtol=0)
    for k in range(1, 9):
        assert b @ c ** (k - 1) == pytest.approx(1.0 / k, abs=1e-15)
    assert abs(b @ c**8 - 1.0 / 9.0) > 1e-6
    for k in range(3):
        assert dop.E3[: dop.N_STAGES] @ c**k == pytest.approx(0.0, abs=1e-15)
    assert abs(dop.E3[: dop.N_STAGES] @ c**3) > 1e-3
    for k in range(5):
        assert dop.E5[: dop.N_STAGES] @ c**k == pytest.approx(0.0, abs=1e-15)
    assert b @ a @ c == pytest.approx(1 / 6, abs=1e-15)
    assert b @ (c * (a @ c)) == pytest.approx(1 / 8, abs=1e-15)
    assert b @ a @ a @ c == pytest.approx(1 / 24, abs=1e-15)
    assert b @ a @ a @ a @ c == pytest.approx(1 / 120, abs=1e-15)
    assert np.array_equal(dop.B, dop.A[dop.N_STAGES, : dop.N_STAGES])  # FSAL row


def _rk_riccati(steps: int) -> float:
    """Fixed-step integration of y' = y^2, y(0) = 1 to t = 1/2; error against 1/(1-t).

    Nonlinear on purpose: for a linear problem only the stability polynomial counts,
    and it happens to match e^z one order further (a slope of 9)."""
    a, b = dop.A[: dop.N_STAGES, : dop.N_STAGES], dop.B
    h = 0.5 / steps
    y = 1.0
    k = np.zeros(dop.N_STAGES)
    for _ in range(steps):
        for i in range(dop.N_STAGES):
            k[i] = (y + h * (a[i, :i] @ k[:i])) ** 2
        y = y + h * (b @ k)
    return abs(y - 2.0)


def test_global_error_is_eighth_order():
    """The fitted log-log slope of the global error against the step count is 8."""
    steps = np.array([4, 6, 8, 12])
    err = np.array([_rk_riccati(int(n)) for n in steps])
    slope = -np.polyfit(np.log(steps), np.log(err), 1)[0]
    assert slope == pytest.approx(8.0, abs=0.3), (slope, err)
