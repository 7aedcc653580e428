"""The three worked examples run and give the expected number (scikit-fem style)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(
        f"rotbeam_example_{name}", EXAMPLES / f"{name}.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_paper_reproduction(tmp_path, capsys):
    summary = _load("paper_reproduction").main(tmp_path / "out")
    # KPM = 1.6672 omega_1 at Omega = 1 (the paper: "about 65% higher"); docs/theory.md,
    # "Reference values for Table 2"
    assert summary["headline"]["kpm_over_nonrotating_linear"]["1"] == pytest.approx(
        1.6672, abs=1e-4
    )
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["inputs"]["quick"]
    assert "report:" in capsys.readouterr().out


def test_custom_beam():
    ex = _load("custom_beam")
    # delta = 0.25: PM's linear stiffening eps_1 = (beta_2 - beta_7)/beta_4 gives
    # (omega/omega_n)^2 = 1 - eps_1 at Omega = 1
    c = ex.COEFFS
    assert ex.PM_LINEAR_RATIO == pytest.approx(
        (1 - (c.beta2 - c.beta7) / c.beta4) ** 0.5, rel=1e-12
    )
    # independent value: with beta_2 = beta_4, PM's (omega/omega_n)^2 at Omega = 1 is the
    # Southwell coefficient K = int phi'^2 F / int phi^2, F = (1 - z^2)/2 + delta (1 - z),
    # here by quadrature of the closed-form first cantilever mode; K(delta = 0) = 1.1933,
    # the classical first-mode value
    assert _southwell(0.0) == pytest.approx(1.1933, abs=1e-4)
    assert ex.PM_LINEAR_RATIO == pytest.approx(_southwell(0.25) ** 0.5, rel=1e-9)
    assert ex.PM_LINEAR_RATIO == pytest.approx(1.2594, abs=1e-4)
    assert ex.CM_CRITICAL == pytest.approx(1.0)
    ex.main()


def _southwell(delta: float) -> float:
    import math

    from scipy.integrate import quad

    k = 1.8751040687119611  # first root of cos k cosh k = -1
    sig = (math.cosh(k) + math.cos(k)) / (math.sinh(k) + math.sin(k))

    def phi(z):
        return math.cosh(k * z) - math.cos(k * z) - sig * (math.sinh(k * z) - math.sin(k * z))

    def dphi(z):
        return k * (math.sinh(k * z) + math.sin(k * z) - sig * (math.cosh(k * z) - math.cos(k * z)))

    num = quad(lambda z: dphi(z) ** 2 * ((1 - z * z) / 2 + delta * (1 - z)), 0, 1, epsabs=1e-13)
    den = quad(lambda z: phi(z) ** 2, 0, 1, epsabs=1e-13)
    return num[0] / den[0]


def test_frequency_response():
    ex = _load("frequency_response")
    # a lightly damped peak sits on the backbone at its own amplitude
    assert ex.PEAK_FREQUENCY == pytest.approx(ex.BACKBONE_AT_PEAK, rel=5e-3)
    assert ex.PEAK_FREQUENCY > (ex.EQUATION.k1) ** 0.5  # PM mode 1 hardens
    assert all(c.status == "ok" for c in ex.CURVES.values())


def test_kane_spin_up(tmp_path, capsys):
    pytest.importorskip("exudyn")
    ex = _load("kane_spin_up")
    table = ex.main(
        tmp_path, models=("CM", "KM", "KPM"), n_modes=(1, 4), elements=8, time_step=0.01
    )
    exact, km = table["exact"], table["KM N=4"]
    # KM with 4 modes follows the exact beam to about a millimetre (coarse exact run)
    assert max(abs(a - b) for a, b in zip(km, exact)) < 2e-3
    assert table["CM N=4"][-1] is None  # CM diverges before the end of the ramp
    assert min(table["KPM N=4"]) > min(exact) + 0.1  # KPM is far too stiff
    assert (tmp_path / "kane_tip_deflection.png").is_file()
    assert "diverged" in capsys.readouterr().out
