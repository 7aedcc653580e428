"""The finding sentences of ``rotbeam paper`` turn with their numbers.

Each builder of :mod:`rotbeam.studies.paper.findings` is called with the numbers rotbeam
computes and with fabricated ones that reverse the verdict; the sentence must follow.
The real numbers come from the library (or the shipped adjudication table), so the
first half of each test also checks what the report says today.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotbeam
from rotbeam.studies.paper import findings as fd
from rotbeam.studies.paper.stages_sim import adjudication_rows


def _linear(**over):
    held = {"CM": None, "PM": 1.1789, "KM": 1.1789, "KPM": 1.6672}
    kw = dict(
        speed_ratio=1.0,
        mode=1,
        held=held,
        free={"PM": 3.09, "KM": 3.09},
        eps1={"CM": 1.0, "PM": -0.3897, "KM": -0.3897, "KPM": -1.7794},
        critical={"CM": 1.0, "PM": None},
    )
    kw.update(over)
    return fd.linear_finding(**kw)


def test_linear_finding_follows_the_numbers():
    text = _linear()
    assert "PM = KM = 1.179" in text and "agree (+1.0%)" in text
    assert "KPM counts the stiffening twice" in text
    assert "CM becomes statically unstable at Omega = 1" in text
    assert "2.62 times faster" in text
    # a KPM that stiffens like PM: no "twice", and the paper's 1.65 no longer agrees
    other = _linear(
        held={"PM": 1.1789, "KM": 1.1789, "KPM": 1.1789},
        eps1={"CM": 1.0, "PM": -0.3897, "KPM": -0.3897},
    )
    assert "twice" not in other and "differ (" in other
    # PM and KM apart: said so, with the difference
    split = _linear(held={"PM": 1.1789, "KM": 1.2, "KPM": 1.6672})
    assert "PM = KM" not in split and "PM = 1.179, KM = 1.2" in split
    # no critical speed, a hub slower when free
    calm = _linear(critical={"CM": None}, free={"PM": 1.0})
    assert "statically unstable" not in calm and "slower" in calm


def test_linear_finding_from_the_library_numbers():
    """What the tables stage states, from rotbeam's own linear frequencies."""
    held = {}
    eps1 = {}
    for name in rotbeam.VARIANTS:
        m = rotbeam.hub_beam_model(name, 1)
        r = rotbeam.linear_frequencies(m, [1.0]).frequency_ratio[0]
        held[name] = None if r is None else float(r)
        eps1[name] = m.constant_speed().eps1
    text = _linear(held=held, eps1=eps1)
    assert "PM = KM = 1.179" in text and "counts the stiffening twice" in text


def _cascade(model="PM", f=(2.7, 3.0, 3.6), status=("ok", "ok", "ok"), **over):
    kw = dict(
        model=model,
        speed=[0.5, 1.0, 1.5],
        status=list(status),
        peak_frequency=list(f),
        peak_amplitude=[0.002, 0.004, 0.006],
        free_linear=[2.7, 3.0, 3.6],
        held_linear=[1.03, 1.18, 1.37],
        critical_speed=None,
    )
    kw.update(over)
    return fd.cascade_finding(**kw)[0]


def test_cascade_finding_follows_the_numbers():
    rising = _cascade()
    assert "frequency rises" in rising and "it rises (agrees)" in rising
    assert "(up; the paper reports a decrease: differs" in rising
    assert "show the coupled frequency" in rising
    falling = _cascade(f=(3.6, 3.0, 2.7), free_linear=[3.6, 3.0, 2.7])
    assert "frequency falls" in falling and "it rises (differs)" in falling
    off = _cascade(f=(2.0, 2.2, 2.5))  # 25 % below the free-hub line
    assert "follow neither linearisation" in off and "coupled frequency" not in off
    cm = _cascade(
        "CM",
        f=(2.4, 1.7, 0.0),
        status=("ok", "ok", "statically_unstable"),
        critical_speed=1.0,
    )
    assert "1 run(s) diverged" in cm and "all beyond the critical speed 1" in cm
    early = _cascade(
        "CM", f=(2.4, 1.7, 0.0), status=("ok", "ok", "statically_unstable"), critical_speed=2.0
    )
    assert "some below the critical speed 2" in early
    text, nums = fd.cascade_finding(
        model="PM",
        speed=[1.0, 2.0],
        status=["failed", "ok"],
        peak_frequency=[0, 3],
        peak_amplitude=[0, 1],
        free_linear=[3, 3],
        held_linear=[1, 1],
        critical_speed=None,
    )
    assert text.startswith("Only 1 of 2 runs") and nums["stable_runs"] == 1


def test_cascade_peaks_finding():
    assert "confirm" in fd.cascade_peaks_finding([0.001, 0.0017, None])
    assert "0.17%" in fd.cascade_peaks_finding([0.001, 0.0017])
    assert "check the runs" in fd.cascade_peaks_finding([0.001, 0.2])
    assert fd.cascade_peaks_finding([None, math.nan]) == "No bounded spin-up run to compare."


def test_speed_finding_follows_the_numbers():
    s = np.linspace(0, 1.5, 31)
    with np.errstate(invalid="ignore"):
        cm = np.where(s < 1.0, np.sqrt(np.clip(1 - s**2, 0, None)), np.nan)
    pm = np.sqrt(1 + 0.39 * s**2)
    kpm = np.sqrt(1 + 1.78 * s**2)
    text, nums = fd.speed_finding(
        mode=1, speed=s, frequency={"CM": cm, "PM": pm, "KM": pm, "KPM": kpm}, cm_critical=1.0
    )
    assert "as the paper says (static instability)" in text
    assert "steepest is KPM" in text and "as the paper (KPM)" in text
    assert "PM and KM are identical" in text
    assert nums["steepest"] == "KPM" and nums["cm_last_stable_speed"] == pytest.approx(0.95)
    # CM that never loses stability, PM steeper than KPM, KM 1 % off PM
    text, nums = fd.speed_finding(
        mode=2,
        speed=s,
        frequency={"CM": 1 - 0.1 * s, "PM": kpm, "KM": 1.01 * kpm, "KPM": pm},
        cm_critical=None,
    )
    assert "stays stable over the range" in text and "unlike the paper (which" in text
    assert "steepest is KM" in text and "unlike the paper (KPM)" in text
    assert "PM and KM differ by up to 1%" in text
    assert "PM rises slower than KM" in text and "unlike the paper" in text
    # 0.1 % apart: coincide at the figure's resolution, said with the number
    text, _ = fd.speed_finding(
        mode=1, speed=s, frequency={"PM": pm, "KM": 1.001 * pm}, cm_critical=None
    )
    assert "PM and KM coincide in the figure (they differ by at most 0.1%)" in text


def test_pm_km_backbone_finding():
    a = np.linspace(0, 0.3, 31)
    same = fd.pm_km_backbone_finding(a, 1.18 + 0.5 * a**2, 1.18 + 0.03 * a**2)
    assert "start from the same linear frequency (1.18)" in same
    assert "do not cross for A > 0" in same and "errata E3" in same
    # different starts that cross at 0.07, as the paper draws it
    pm, km = 1.17 + 0.14 * a, 1.17 + 0.0098 + 0.0 * a  # cross at 0.0098 / 0.14 = 0.07
    crossing = fd.pm_km_backbone_finding(a, pm, km)
    assert "different linear frequencies" in crossing and "cross at A = 0.07" in crossing
    assert "(agrees)" in crossing and "errata" not in crossing
    apart = fd.pm_km_backbone_finding(a, 1.17 + 0 * a, 1.2 + 0 * a)
    assert "do not cross" in apart and "(differs)" in apart


def _alter(rows, key, f):
    return [{**r, key: f(r)} for r in rows]


def test_reference_finding_on_the_shipped_table_contradicts_the_paper():
    rows = adjudication_rows()
    text, nums = fd.reference_finding(rows, 6)
    assert "the exact beam softens with amplitude in every mode" in text
    assert "This contradicts the paper's conclusion" in text
    assert "CM is statically unstable at Omega >= 1 while the exact beam is not" in text
    assert nums["km_closer_than_pm"] is True
    assert nums["pm_hardens_where_exact_softens"] == 6  # modes 1-3 at Omega = 1 and 2
    km, pm = nums["mean_abs_error_percent"]["KM_1"], nums["mean_abs_error_percent"]["PM_1"]
    assert f"PM with 1 mode {pm:.2f} %" in text and km < pm
    assert "Closest model: KM with 6 modes" in text


def test_reference_finding_turns_when_the_exact_beam_agrees_with_pm():
    """Make the 'exact beam' equal to single-mode PM: the verdict must support the paper."""
    rows = adjudication_rows()
    fake = _alter(rows, "reference", lambda r: r["PM_1"] if math.isfinite(r["PM_1"]) else 1.0)
    for m in ("CM", "PM", "KM", "KPM"):
        for k in (1, 6):
            fake = _alter(
                fake, f"{m}_{k}_error", lambda r, m=m, k=k: r[f"{m}_{k}"] / r["reference"] - 1
            )
    text, nums = fd.reference_finding(fake, 6)
    assert "contradicts" not in text
    assert "supports the paper's conclusion that PM is the right model" in text
    assert "softens with amplitude in every mode" not in text
    assert nums["km_closer_than_pm"] is False and nums["pm_hardens_where_exact_softens"] == 0


def test_reference_finding_mixed_verdict():
    """KM closer on average, but the exact beam hardens: neither verdict, the counts told."""
    rows = adjudication_rows()
    fake = _alter(rows, "reference", lambda r: r["reference"] * (1 + r["tip_amplitude"]))
    text, nums = fd.reference_finding(fake, 6)
    assert "The verdict on the paper is mixed" in text
    assert "contradicts" not in text and "supports" not in text
    assert "softens at 0 of 6 (mode, speed) pairs" in text


def test_approximation_finding():
    ok = fd.approximation_finding(0.41, "KM", 0.3, {"PM": ("hardening", "hardening")})
    assert "off by up to 41% (KM, A = 0.3)" in ok and "every model's trend right" in ok
    bad = fd.approximation_finding(
        0.41, "KM", 0.3, {"PM": ("hardening", "hardening"), "KM": ("softening", "hardening")}
    )
    assert "wrong for KM (hardening instead of softening)" in bad and "right" not in bad


# The blade report's sentences turn with their numbers too (same engine, same rule).


def _blade_adjudication(pm_error: float, pm_change: float):
    """Two models on one edge mode at one speed, three deflections; the exact beam
    softens, KM's error is 1 %, PM's ``pm_error`` and its change ``pm_change``."""
    from rotbeam.frequency.blade_adjudication import BladeAdjudication

    rows = []
    for k, tip in enumerate((0.6, 3.0, 6.0)):
        for model, err, change in (("KM", 0.01, -0.004), ("PM", pm_error, pm_change)):
            rows.append(
                dict(direction="edge", mode="2nd edge", rpm=12.1, tip_deflection_m=tip,
                     model=model, exact_hz=4.0, single_hz=4.0 * (1 + err), nmode_hz=None,
                     error_single=err, error_nmode=None,
                     shift_error_single=None if k == 0 else 0.001, shift_error_nmode=None,
                     change_exact=None if k == 0 else -0.005,
                     change_single=None if k == 0 else change, change_nmode=None)
            )  # fmt: skip
    summary = [
        dict(direction="edge", model=m, kind="single", n_points=3, max_abs_error=abs(e),
             max_abs_shift_error=0.001)
        for m, e in (("KM", 0.01), ("PM", pm_error))
    ]  # fmt: skip
    return BladeAdjudication("b", ("KM", "PM"), 1, rows, summary)


def test_blade_verdicts_follow_the_numbers():
    from rotbeam.studies.blade.verdicts import verdicts

    length = 61.5
    right = verdicts(_blade_adjudication(0.03, 0.004), length)  # PM worse and the wrong way
    assert ": KM follows the exact beam best (largest frequency error 1 %" in right[0]
    assert right[0].startswith("Edgewise, single-mode, from 3 points: 2nd edge at 12.1 rpm")
    assert any("PM's frequency moves the other way" in s and "2 of the 2 points" in s
               for s in right)  # fmt: skip
    assert right[-1].startswith("Edgewise, single-mode: as on the paper's uniform beam")
    # PM better and softening like the exact beam: the ranking and the comparison turn
    turned = verdicts(_blade_adjudication(0.002, -0.004), length)
    assert ": PM follows the exact beam best (largest frequency error 0.2 %" in turned[0]
    assert not any(s.startswith("Edgewise, single-mode: PM's frequency moves") for s in turned)
    assert "PM's frequency moves the other way from the exact beam's in 0 of 2 points" in turned[-1]
    assert turned[-1].startswith("Edgewise, single-mode: unlike on the paper's uniform beam")
    # PM flat (a change far below the threshold): counted as such, not as opposite
    flat = verdicts(_blade_adjudication(0.03, 1e-9), length)
    assert any("PM's frequency stays nearly constant in 2 of the 2 points" in s for s in flat)


def test_trend_classifier_one_threshold_for_both_reports():
    """The backbone coefficient kappa = change / ((A^2 - A0^2)/L^2) against 3e-3: the
    paper's flat KPM mode-1 backbone and its ttm1 stay nearly constant, the smallest blade
    trend (1st edge, 1 to 5 % of L) stays a trend."""
    from rotbeam.studies.report import TREND_TOLERANCE, classify, coefficient

    assert classify(-4.35e-5, 0.3) == "nearly constant"  # paper KPM mode 1, exact
    assert classify(1.60e-4, 0.3) == "nearly constant"  # its ttm1 approximation
    assert classify(2.76e-3, 0.3) == "hardening"  # paper KM mode 1
    assert classify(7.36e-5, 0.05, 0.01) == "hardening"  # NREL 5MW 1st edge, exact beam
    assert coefficient(7.36e-5, 0.05, 0.01) == pytest.approx(0.0307, abs=1e-4)
    edge = TREND_TOLERANCE * (0.1**2 - 0.01**2)
    assert classify(1.01 * edge, 0.1, 0.01) == "hardening"
    assert classify(0.99 * edge, 0.1, 0.01) == "nearly constant"
    assert classify(-1.01 * edge, 0.1, 0.01) == "softening"


def test_campbell_sentences_follow_the_numbers():
    from types import SimpleNamespace

    import numpy as np

    from rotbeam.modes.campbell import OperatingRange
    from rotbeam.studies.blade.html import campbell_sentences

    def study(crossing_rpm: float, flap_hz: float):
        op = OperatingRange(rated_rpm=12.1, cut_in_rpm=6.9)
        margins = [
            dict(mode="1st flap", harmonic=h, rpm=12.1, frequency_hz=flap_hz,
                 excitation_hz=h * 12.1 / 60, margin_percent=100 * (flap_hz / (h * 12.1 / 60) - 1))
            for h in (3, 4)
        ]  # fmt: skip
        inside = op.low <= crossing_rpm <= op.rated_rpm
        crossings = [
            dict(mode="1st flap", harmonic=4, rpm=crossing_rpm,
                 frequency_hz=4 * crossing_rpm / 60, in_operating_range=inside)
        ]  # fmt: skip
        camp = SimpleNamespace(
            operating=op, crossings=crossings, harmonics=(3, 4), rpm=np.array([0.0, 14.52]),
            margins=margins, exclusion=None,
        )  # fmt: skip
        return SimpleNamespace(campbell=camp)

    near_4p = campbell_sentences(study(11.03, 0.79))
    assert "1 of them in the operating range (6.9 to 12.1 rpm): 1st flap with 4P" in near_4p[0]
    assert "1st flap 0.79 Hz, -2.07 % from 4P" in near_4p[1]
    near_3p = campbell_sentences(study(13.5, 0.62))
    assert "0 of them in the operating range" in near_3p[0]
    assert "1st flap 0.62 Hz, +2.48 % from 3P" in near_3p[1]
