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
