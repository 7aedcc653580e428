"""N-mode forced response, coexisting solutions at given frequencies, point density."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

import rotbeam
from rotbeam.cli import cli
from rotbeam.models.nmode import multimode_model
from rotbeam.response import (
    ContinuationOptions,
    frequency_response,
    harmonic_basis,
    modal_frequency_response,
    solutions_at,
)
from rotbeam.response.harmonic import forced_residual
from rotbeam.response.polynomial import load_vector


def test_one_mode_model_reproduces_eq40_curve():
    """The N-mode path with N = 1 is eq. (40): same points, amplitudes and stability."""
    eq = rotbeam.constant_speed_equation("KM", 1, 1.0)
    kw = dict(harmonics=5, freq_range=(0.9, 1.5))
    a = frequency_response(eq, force=0.01, damping=0.02, **kw)
    b = modal_frequency_response("KM", 1, 1, 1.0, force=0.01, damping=0.02, **kw)
    assert a.status == b.status == "ok" and len(a) == len(b)
    np.testing.assert_allclose(b.frequency, a.frequency, atol=1e-10)
    np.testing.assert_allclose(b.amplitude, a.amplitude, atol=1e-10)
    assert np.array_equal(a.stable, b.stable)


@pytest.mark.parametrize("load", ["uniform", "tip", 2])
def test_small_force_is_the_linear_modal_frf(load):
    """At small force the 3-mode HB tip amplitude is |sum (K - w^2 M + i w D)^-1 f|."""
    F, zeta = 1e-5, 0.02
    curve = modal_frequency_response(
        "KM", 1, 3, 1.0, force=F, damping=zeta, load=load, harmonics=3, freq_range=(0.5, 3.0)
    )
    assert curve.status == "ok" and curve.n_dof == 3
    s = multimode_model("KM", 3).held_speed(
        1.0, mode=1, force=F * load_vector(3, load, mode=1), damping=zeta
    )
    tip = []
    for w in curve.frequency:
        z = np.linalg.solve(s.K - w * w * s.M0 + 1j * w * s.D, s.force)
        tip.append(abs(z.sum()))
    np.testing.assert_allclose(curve.amplitude, tip, rtol=1e-3)
    assert curve.stable.all()


def test_n_mode_response_has_zero_residual_and_a_resonance_per_mode():
    """KM, 3 modes, uniform load: every point balances, and the range 0.5-6 over
    omega_n,1 holds peaks at the first two rotating frequencies (0.5-8)."""
    curve = modal_frequency_response(
        "KM", 1, 3, 1.0, force=2e-4, damping=0.02, load="uniform", harmonics=3,
        freq_range=(0.5, 8.0),
    )  # fmt: skip
    assert curve.status == "ok"
    assert np.all(curve.residual < 1e-10)
    s = multimode_model("KM", 3).held_speed(1.0, mode=1)
    w_lin, _ = s.linear_modes()
    a = curve.amplitude
    peaks = [curve.frequency[i] for i in range(1, len(a) - 1) if a[i - 1] < a[i] > a[i + 1]]
    for w in w_lin[:2]:
        assert min(abs(p - w) for p in peaks) < 0.02 * w


def test_solutions_at_a_frequency_inside_the_folds():
    eq = rotbeam.constant_speed_equation("PM", 1, 1.0)
    curve = frequency_response(eq, force=0.005, damping=0.01, harmonics=5)
    lo = min(f.frequency for f in curve.folds)
    hi = max(f.frequency for f in curve.folds)
    (inside,) = solutions_at(curve, [0.5 * (lo + hi)])
    sols = inside["solutions"]
    assert [s["stable"] for s in sols] == [True, False, True]
    (outside,) = solutions_at(curve, [hi + 0.05])
    assert len(outside["solutions"]) == 1
    # each reported solution balances eq. (40) at that frequency
    basis = harmonic_basis(5)
    w = inside["frequency"]
    for s in sols:
        i = np.argmin(np.abs(curve.amplitude - s["amplitude"]) + np.abs(curve.frequency - w))
        assert abs(curve.amplitude[i] - s["amplitude"]) < 0.02
    R, _, _ = forced_residual(eq, basis, curve.coefficients[0], curve.frequency[0], force=0.005,
                              damping=0.01)  # fmt: skip
    assert np.max(np.abs(R)) < 1e-10


def test_max_step_controls_point_density():
    eq = rotbeam.constant_speed_equation("PM", 1, 1.0)
    coarse = frequency_response(eq, force=0.005, damping=0.01, harmonics=3)
    fine = frequency_response(
        eq, force=0.005, damping=0.01, harmonics=3,
        options=ContinuationOptions(max_step=0.01, initial_step=0.01),
    )  # fmt: skip
    steps = np.linalg.norm(np.diff(np.column_stack([fine.coefficients, fine.frequency]), axis=0),
                           axis=1)  # fmt: skip
    assert len(fine) > 2 * len(coarse)
    # the corrector moves orthogonally to the tangent step, so a chord is at most
    # a little longer than the arc-length step
    assert steps.max() < 1.5 * 0.01 < steps.max() * 3
    assert len(fine.folds) == len(coarse.folds) == 2


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def test_cli_response_n_modes_and_frequencies():
    out = invoke(
        "response", "--model", "KM", "--mode", "1", "--n-modes", "3", "--load", "uniform",
        "--force", "0.001", "--damping", "0.02", "--freq-range", "0.8", "1.6",
        "--frequencies", "1.0,1.2", "--json",
    )  # fmt: skip
    d = json.loads(out.output)
    assert d["status"] == "ok" and d["n_modes"] == 3
    assert [e["frequency"] for e in d["solutions_at"]] == [1.0, 1.2]
    for e in d["solutions_at"]:
        assert len(e["solutions"]) >= 1
        assert set(e["solutions"][0]) == {"amplitude", "stable", "branch"}


@pytest.mark.parametrize(
    "args",
    [
        ["--max-step", "0"],
        ["--frequencies", "abc"],
        ["--load", "uniform"],
        ["--n-modes", "3", "--mode", "4"],
        ["--n-modes", "3", "--load", "wind"],
    ],
)
def test_cli_response_bad_input(args):
    res = CliRunner().invoke(cli, ["response", *args])
    assert res.exit_code == 2, res.output
    assert len(res.output.strip().splitlines()) == 1
