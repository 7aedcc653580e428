"""NNM branches by pseudo-arclength continuation through a 3:1 internal-resonance tongue."""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam.errors import InputError
from rotbeam.models.equations import PolynomialSystem
from rotbeam.nnm import nnm_backbone, nnm_branch
from rotbeam.nnm.backbone import extended_system
from rotbeam.response.harmonic import harmonic_basis


def _coupled_pair() -> PolynomialSystem:
    """Hardening Duffing oscillator (k3 = 4) coupled by a spring of -0.1 to a linear one
    of frequency 3.6: its first NNM hardens into the 3:1 resonance with the second, and
    the tip amplitude q1 + q2 turns back there as the orbit's energy moves to q2."""
    z4 = np.zeros((2, 2, 2, 2))
    K3 = z4.copy()
    K3[0, 0, 0, 0] = 4.0
    K = np.array([[1.0 - 0.1, 0.1], [0.1, 3.6**2 - 0.1]])
    return PolynomialSystem(
        np.eye(2), z4, z4, np.zeros((2, 2, 2)), np.zeros((2, 2)), K, K3, np.zeros(2),
        "Duffing + linear, coupled",
    )  # fmt: skip


@pytest.fixture(scope="module")
def tongue():
    return nnm_branch("custom", 1, 2, 0.0, 0.8, harmonics=15, system=_coupled_pair())


def test_natural_continuation_stops_at_the_fold():
    r = nnm_backbone(
        "custom", 1, 2, 0.0, np.linspace(0, 0.8, 81), harmonics=15, system=_coupled_pair()
    )
    assert r.status == "failed" and 0.35 < r.amplitude[r.converged].max() < 0.45


def test_arclength_branch_passes_the_fold_with_zero_residual(tongue):
    b = tongue
    assert b.status == "ok"
    a, w = b.amplitude, b.frequency_ratio
    turn = np.flatnonzero(np.diff(np.sign(np.diff(a))) != 0)
    assert turn.size == 1  # one fold in amplitude
    k = int(turn[0]) + 1
    assert k > 10 and a.size - k > 10  # well-resolved on both sides
    assert np.all(np.diff(w) > -1e-9)  # the frequency keeps rising through the fold
    # every point solves the HB + phase + amplitude system, with no artificial damping
    basis = harmonic_basis(15)
    n = 2 * basis.size
    for i in range(1, a.size):
        y = np.concatenate([b.coefficients[i], [w[i], 0.0]])
        F, _ = extended_system(_coupled_pair(), basis, float(a[i]))(y)
        assert np.max(np.abs(F)) < 1e-10, i
    assert np.all(b.residual < 1e-10) and b.coefficients.shape[1] == n


def test_past_the_fold_the_orbit_is_locked_at_3_to_1(tongue):
    b = tongue
    k = int(np.argmax(b.amplitude))
    ratio = b.partner_frequency[:, 1] / b.frequency_ratio
    assert ratio[1] > 3.3  # linear limit: 3.6 / 1 away from the resonance
    beyond = slice(k + 5, None)
    np.testing.assert_allclose(ratio[beyond], 3.0, atol=0.05)
    # the energy moved to the second coordinate: its turning value dominates at the end
    q = b.turning_shape
    assert abs(q[-1, 1]) > abs(q[-1, 0]) * 0.9


def test_bad_max_amplitude():
    with pytest.raises(InputError, match="max_amplitude"):
        nnm_branch("KM", 1, 3, 1.0, 1.5)


def test_arclength_meets_the_backbone_and_the_cli():
    """Without a fold both continuations give the same orbits: KM mode 2 at
    theta_dot = omega_2 (6 modes), through its 1:5 internal resonance with mode 1."""
    import json

    from click.testing import CliRunner

    from rotbeam.cli import cli

    b = nnm_branch("KM", 2, 6, 1.0, 0.2)
    r = nnm_backbone("KM", 2, 6, 1.0, b.amplitude)
    assert b.status == r.status == "ok"
    np.testing.assert_allclose(b.frequency_ratio, r.frequency_ratio, rtol=1e-9)
    assert [(p.partner_mode, p.ratio) for p in b.branch_points] == [
        (p.partner_mode, p.ratio) for p in r.branch_points
    ]
    args = ["nnm", "--model", "KM", "--mode", "2", "--amplitudes", "0:0.2:3", "--arclength"]
    out = CliRunner().invoke(cli, [*args, "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["status"] == "ok" and len(data["points"]) == b.amplitude.size
    bad = CliRunner().invoke(cli, ["nnm", "--amplitudes", "0:0:1", "--arclength"])
    assert bad.exit_code == 2 and "amplitudes" in bad.output
