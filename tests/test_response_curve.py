"""Forced response: agreement with time integration, convergence in H, branches, failure."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import rotbeam
from rotbeam.response import (
    ContinuationOptions,
    ResponseCurve,
    frequency_response,
    harmonic_basis,
    steady_state,
)
from rotbeam.response.harmonic import forced_residual

FULL = os.environ.get("ROTBEAM_FULL") == "1"

PM1 = rotbeam.constant_speed_equation("PM", 1, 1.0)
KM1 = rotbeam.constant_speed_equation("KM", 1, 1.0)
KM2 = rotbeam.constant_speed_equation("KM", 2, 1.0)


@pytest.fixture(scope="module")
def km_curve() -> ResponseCurve:
    """KM mode 1 (nonlinear inertia and stiffness), damped, single-valued."""
    return frequency_response(KM1, force=0.02, damping=0.02, harmonics=9, freq_range=(0.9, 1.6))


@pytest.fixture(scope="module")
def pm_curve() -> ResponseCurve:
    """PM mode 1 (hardening Duffing), damped, with two folds."""
    return frequency_response(PM1, force=0.03, damping=0.03, harmonics=9, freq_range=(0.9, 1.6))


def _assert_residual_everywhere(curve: ResponseCurve, tol: float = 1e-10) -> None:
    basis = harmonic_basis(curve.harmonics, odd_only=curve.odd_only)
    for x, w in zip(curve.coefficients, curve.frequency):
        R, _, _ = forced_residual(
            curve.equation, basis, x, w, force=curve.force, damping=curve.damping
        )
        assert np.max(np.abs(R)) < tol
    assert np.all(curve.residual < tol)


def test_residual_at_every_point(km_curve, pm_curve):
    for c in (km_curve, pm_curve):
        assert c.status == "ok", c.message
        _assert_residual_everywhere(c)


def test_curve_spans_the_range_and_passes_both_folds(pm_curve):
    km_curve = pm_curve
    assert km_curve.frequency[0] == 0.9 and km_curve.frequency[-1] == 1.6
    assert len(km_curve.folds) == 2
    f_hi, f_lo = sorted(km_curve.folds, key=lambda f: -f.amplitude)
    assert f_hi.frequency > f_lo.frequency  # hardening: jump-down fold to the right
    # arc-length steps stay bounded (no point jumps across the fold)
    steps = np.linalg.norm(
        np.diff(np.column_stack([km_curve.coefficients, km_curve.frequency]), axis=0), axis=1
    )
    assert steps.max() <= 1.1 * ContinuationOptions().max_step  # chord ~ predictor step


def test_stability_changes_exactly_at_the_folds(pm_curve):
    km_curve = pm_curve
    s = km_curve.stable
    changes = np.flatnonzero(s[1:] != s[:-1])
    assert len(changes) == 2
    for c, f in zip(changes, km_curve.folds):
        assert abs(c - f.index) <= 1
    # the middle part between the folds is the unstable one
    assert not np.any(s[changes[0] + 1 : changes[1] + 1])


@pytest.mark.parametrize("w", [0.95, 1.12, 1.30, 1.50])
def test_stable_amplitudes_agree_with_time_integration(km_curve, w):
    """Long DOP853 integration from rest (transient decayed by 1e-9) vs HB, H = 9."""
    c = km_curve
    stable_idx = np.flatnonzero(c.stable)
    i = stable_idx[np.argmin(np.abs(c.frequency[stable_idx] - w))]
    s = steady_state(KM1, float(c.frequency[i]), force=c.force, damping=c.damping, decay=1e-9)
    assert s.status == "ok" and s.drift < 1e-8
    # only one stable solution at these frequencies (outside the fold interval)
    assert abs(s.amplitude / c.amplitude[i] - 1.0) < 1e-5


def test_upper_branch_in_the_fold_interval_matches_integration(pm_curve):
    """Inside the fold interval, start the integration on the HB upper-branch state."""
    c = pm_curve
    lo, hi = sorted(f.frequency for f in c.folds)
    inside = np.flatnonzero(c.stable & (c.frequency > lo) & (c.frequency < hi))
    top = inside[np.argmax(c.amplitude[inside])]
    basis = harmonic_basis(c.harmonics)
    V, D1, _ = basis.matrices_at(np.array([0.0]))
    x = c.coefficients[top]
    state = (float(V[0] @ x), float(c.frequency[top] * (D1[0] @ x)))
    s = steady_state(
        PM1,
        float(c.frequency[top]),
        force=c.force,
        damping=c.damping,
        initial=(state[0] * 1.01, state[1]),
        decay=1e-8,
    )
    assert abs(s.amplitude / c.amplitude[top] - 1.0) < 1e-5


def _amplitude_at(eq, w, H):
    c = frequency_response(
        eq, force=0.02, damping=0.03, harmonics=H, freq_range=(0.9, w), stability=False
    )
    assert c.status == "ok" and c.frequency[-1] == w
    return c.amplitude[-1]


def test_increasing_harmonics_converges():
    """Amplitude error against H = 15 decays geometrically with H (KM, mode 1)."""
    ref = _amplitude_at(KM1, 1.2, 15)
    Hs = np.array([1, 3, 5, 7])
    err = np.array([abs(_amplitude_at(KM1, 1.2, int(H)) / ref - 1.0) for H in Hs])
    assert np.all(np.diff(err) < 0)
    slope = np.polyfit(Hs, np.log(err), 1)[0]
    assert slope < -1.5  # > 4.5x per added odd harmonic
    assert err[-1] < 1e-7


def test_undamped_gives_both_branches_either_side_of_the_backbone():
    from rotbeam.response import backbone_hb

    c = frequency_response(
        PM1,
        force=0.01,
        damping=0.0,
        harmonics=5,
        freq_range=(0.8, 2.0),
        options=ContinuationOptions(max_amplitude=0.6),
    )
    assert c.status == "ok", c.message
    b0, b1 = c.branches()
    assert c.frequency[b0[0]] == 0.8 and c.frequency[b1[0]] == 2.0
    _assert_residual_everywhere(c)
    # in-phase branch (sin coefficient b1 > 0) and anti-phase branch (b1 < 0)
    i_sin = harmonic_basis(5).index(1, "sin")
    assert np.all(c.coefficients[b0, i_sin] > 0) and np.all(c.coefficients[b1, i_sin] < 0)
    # only the anti-phase branch folds, and both climb along the backbone
    assert len(c.folds) == 1 and c.folds[0].branch == 1
    for idx in (b0, b1):
        top = idx[np.argmax(c.amplitude[idx])]
        w_bb = backbone_hb(PM1, [c.amplitude[top]], harmonics=5).frequency[0]
        assert abs(c.frequency[top] - w_bb) < 0.01
    # the in-phase branch (left of the backbone) is stable throughout
    assert c.stable[b0].all()


def test_softening_branch_returns_to_the_low_end():
    """KM mode 2 softens: the in-phase branch folds and comes back to the lower bound."""
    w0 = np.sqrt(KM2.k1)
    c = frequency_response(
        KM2,
        force=0.05,
        damping=0.0,
        harmonics=5,
        freq_range=(0.7 * w0, 1.3 * w0),
        options=ContinuationOptions(max_amplitude=0.3),
    )
    assert c.status == "ok", c.message
    b0 = c.branches()[0]
    assert c.frequency[b0[0]] == c.frequency[b0[-1]] == pytest.approx(0.7 * w0)
    assert any(f.branch == 0 for f in c.folds)


def test_failure_is_a_result_and_keeps_converged_points():
    opts = ContinuationOptions(
        max_iterations=1, min_step=0.004, initial_step=0.01, max_step=0.05, tolerance=1e-13
    )
    c = frequency_response(
        KM1, force=0.02, damping=0.02, harmonics=5, freq_range=(0.9, 1.6), options=opts
    )
    assert c.status == "failed"
    assert "corrector failed" in c.message and "converged points kept" in c.message
    assert len(c) > 0
    assert np.all(c.residual < 1e-13)


def test_max_points_stops_with_its_own_status():
    c = frequency_response(
        KM1, force=0.02, damping=0.02, harmonics=3, options=ContinuationOptions(max_points=5)
    )
    assert c.status == "max_points" and 5 <= len(c) <= 10


def test_bad_input_names_the_field():
    with pytest.raises(rotbeam.InputError, match="force"):
        frequency_response(PM1, force=0.0)
    with pytest.raises(rotbeam.InputError, match="damping"):
        frequency_response(PM1, force=0.01, damping=-1)
    with pytest.raises(rotbeam.InputError, match="freq_range"):
        frequency_response(PM1, force=0.01, freq_range=(2.0, 1.0))
    with pytest.raises(rotbeam.InputError, match="initial_step"):
        ContinuationOptions(initial_step=1.0)


def test_save_load_roundtrip(tmp_path, km_curve):
    path = km_curve.save(tmp_path / "c.nc")
    back = ResponseCurve.load(path)
    assert back.equation == km_curve.equation and back.status == km_curve.status
    assert np.array_equal(back.amplitude, km_curve.amplitude)
    assert np.array_equal(back.stable, km_curve.stable)
    assert np.array_equal(back.multipliers, km_curve.multipliers)
    assert back.folds == km_curve.folds
    km_curve.to_csv(tmp_path / "c.csv")
    assert (tmp_path / "c.csv").read_text().count("\n") == len(km_curve) + 1


def test_cli_json_and_files(tmp_path):
    from click.testing import CliRunner

    from rotbeam.cli import cli

    r = CliRunner().invoke(
        cli,
        [
            "response",
            "--model",
            "PM",
            "--mode",
            "1",
            "--speed-ratio",
            "1",
            "--force",
            "0.005",
            "--damping",
            "0.01",
            "--harmonics",
            "5",
            "--freq-range",
            "0.8",
            "2.5",
            "--out",
            str(tmp_path),
            "--json",
        ],
    )
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert out["status"] == "ok" and len(out["folds"]) == 2
    assert set(out["points"][0]) == {"frequency", "amplitude", "stable"}
    for name in ("response.csv", "response.nc", "response.png", "response.svg"):
        assert (tmp_path / name).exists()
    bad = CliRunner().invoke(cli, ["response", "--force", "-1"])
    assert bad.exit_code == 2 and "force" in bad.output


@pytest.mark.slow
@pytest.mark.skipif(not FULL, reason="exhaustive: set ROTBEAM_FULL=1")
@pytest.mark.parametrize("model,mode", [("PM", 1), ("KM", 1), ("KPM", 1), ("PM", 2), ("KM", 2)])
def test_time_integration_all_models(model, mode):
    eq = rotbeam.constant_speed_equation(model, mode, 1.0)
    w0 = np.sqrt(eq.k1)
    F = 0.01 * eq.k1
    c = frequency_response(eq, force=F, damping=0.03, harmonics=11, freq_range=(0.8 * w0, 1.4 * w0))
    assert c.status == "ok"
    _assert_residual_everywhere(c, 1e-9)
    checked = 0
    for w in np.linspace(0.85, 1.35, 6) * w0:
        crossings = _stable_crossings(c, w)
        if len(crossings) != 1:
            continue  # several stable solutions (or a fold): start from rest is ambiguous
        i = crossings[0]
        s = steady_state(eq, float(c.frequency[i]), force=F, damping=0.03, decay=1e-9)
        assert abs(s.amplitude / c.amplitude[i] - 1.0) < 1e-5
        checked += 1
    assert checked >= 3


def _stable_crossings(c, w: float) -> list[int]:
    """Points of ``c`` nearest to each place where a stable part of a branch crosses
    frequency ``w`` (the upper and lower branches of a bent peak both count)."""
    out = []
    for b in c.branches():
        f = c.frequency[b]
        for j in range(len(b) - 1):
            if (f[j] - w) * (f[j + 1] - w) <= 0.0 and c.stable[b[j]] and c.stable[b[j + 1]]:
                out.append(int(b[j] if abs(f[j] - w) <= abs(f[j + 1] - w) else b[j + 1]))
    return sorted(set(out))
