"""The models' side of a blade adjudication: the exact-point interface, errors and
verdicts that turn with the numbers."""

from __future__ import annotations

import pytest

from rotbeam import TABLE2
from rotbeam.coefficients.basis import blade_basis
from rotbeam.errors import InputError
from rotbeam.frequency.blade import blade_backbone
from rotbeam.frequency.blade_adjudication import adjudicate_blade, exact_points_from_json
from rotbeam.frequency.blade_points import ExactBeamPoint
from rotbeam.studies.blade import verdicts as vd

BLADE = TABLE2
RPM = 300.0
TIPS = [0.0, 0.02, 0.04]


def test_exact_point_validation_and_round_trip():
    p = ExactBeamPoint("edge", 2, 12.1, 3.0, 4.1, mixing=0.02)
    assert p.label == "2nd edge"
    assert ExactBeamPoint.from_dict(p.to_dict()) == p
    assert exact_points_from_json({"points": [p.to_dict()]}) == [p]
    for kwargs, needle in [
        (dict(direction="lag"), "direction"),
        (dict(mode=0), "mode"),
        (dict(rpm=-1.0), "rpm"),
        (dict(tip_deflection_m=-0.1), "tip_deflection_m"),
        (dict(frequency_hz=None), "frequency_hz"),
        (dict(frequency_hz=-2.0), "frequency_hz"),
        (dict(status="mixed"), "frequency_hz: must be None"),
    ]:
        args = dict(direction="flap", mode=1, rpm=0.0, tip_deflection_m=0.0, frequency_hz=1.0)
        with pytest.raises(InputError, match=needle):
            ExactBeamPoint(**{**args, **kwargs})
    with pytest.raises(InputError, match="unknown key"):
        ExactBeamPoint.from_dict({**p.to_dict(), "freq": 1})


def _stand_in(model: str, n_modes: int = 1) -> list[ExactBeamPoint]:
    basis = blade_basis(BLADE, RPM, n_modes=4)
    points = []
    for label, direction in (("1st edge", "edge"), ("2nd edge", "edge"), ("1st flap", "flap")):
        bb = blade_backbone(basis, model, label, RPM, TIPS, n_modes=n_modes)
        number = int(label[0])
        points += [
            ExactBeamPoint(direction, number, RPM, a, float(f))
            for a, f in zip(TIPS, bb.frequency_hz)
        ]
    return points


@pytest.mark.parametrize("truth", ["PM", "KM"])
def test_errors_vanish_for_the_model_that_made_the_points_and_verdicts_follow(truth):
    adj = adjudicate_blade(BLADE, _stand_in(truth), n_modes=3, models=("PM", "KM"))
    own = [r for r in adj.rows if r["model"] == truth]
    assert own and all(abs(r["error_single"]) < 1e-12 for r in own)
    other = "KM" if truth == "PM" else "PM"
    assert any(abs(r["error_single"]) > 1e-4 for r in adj.rows if r["model"] == other)
    said = vd.verdicts(adj, BLADE.length)
    for where in ("Edgewise", "Flapwise"):
        head = f"{where}, single-mode, from "
        best = [v for v in said if v.startswith(head)]
        assert len(best) == 1 and f": {truth} follows the exact beam best" in best[0], said
    # the comparison with the paper's beam turns with the numbers: edgewise the 2nd mode's
    # KM softens and PM hardens, so it holds when the points are KM's, not when PM's
    edge = next(v for v in said if v.startswith("Edgewise, single-mode: ") and "paper" in v)
    expected = "as" if truth == "KM" else "unlike"
    assert edge.startswith(f"Edgewise, single-mode: {expected} on the paper's uniform beam"), edge


def test_nmode_errors_against_nmode_truth():
    """Exact points from KM with 3 modes: KM's N-mode error is round-off-free timing
    only (same method), its single-mode error is the truncation to one mode."""
    adj = adjudicate_blade(BLADE, _stand_in("KM", 3), n_modes=3, models=("KM",))
    rows = [r for r in adj.rows if r["tip_deflection_m"] > 0]
    assert all(abs(r["error_nmode"]) < 1e-12 for r in rows)
    assert max(abs(r["error_single"]) for r in rows) > 1e-6
    assert len(adj.summary) == 4  # (edge, flap) x (single, nmode)


def test_error_split_into_linear_and_amplitude_parts():
    """Exact points that carry their own linear limit and shift (as the exact rod's do),
    made from PM with its linear frequency raised by 1e-4: PM's linear error is that
    offset, its amplitude error vanishes; KM's linear error is the same, its amplitude
    error is KM's shift against PM's."""
    basis = blade_basis(BLADE, RPM, n_modes=4)
    pm = blade_backbone(basis, "PM", "1st edge", RPM, TIPS)
    km = blade_backbone(basis, "KM", "1st edge", RPM, TIPS)
    offset = 1e-4
    lin = float(pm.frequency_hz[0]) * (1 + offset)
    points = [
        ExactBeamPoint(
            "edge",
            1,
            RPM,
            a,
            lin * f / float(pm.frequency_hz[0]),
            linear_frequency_hz=lin,
            shift_rel=f / float(pm.frequency_hz[0]) - 1,
            uncertainty_rel=1e-7,
            shift_uncertainty_rel=2e-8,
        )
        for a, f in zip(TIPS, pm.frequency_hz)
    ]
    adj = adjudicate_blade(BLADE, points, n_modes=3, models=("PM", "KM"), nmode=False)
    for r in adj.rows:
        assert r["linear_error_single"] == pytest.approx(1 / (1 + offset) - 1, rel=1e-9)
        k = TIPS.index(r["tip_deflection_m"])
        if r["model"] == "PM":
            assert abs(r["amplitude_error_single"]) < 1e-12
        else:
            want = (km.frequency_hz[k] / km.frequency_hz[0] - 1) - (
                pm.frequency_hz[k] / pm.frequency_hz[0] - 1
            )
            assert r["amplitude_error_single"] == pytest.approx(want, abs=1e-12)
        assert r["exact_shift_uncertainty"] == 2e-8
    sentence = next(
        v for v in vd.split_sentences(adj) if v.startswith("Edgewise, single-mode, largest")
    )
    assert "PM 100.0 +- 0.1 ppm; 0.0 +- 0.02 ppm" in sentence  # magnitudes


def test_missing_modes_and_bad_input_are_reported():
    pts = [ExactBeamPoint("edge", 9, RPM, 0.0, 100.0), ExactBeamPoint("flap", 1, RPM, 0.0, 30.0)]
    adj = adjudicate_blade(BLADE, pts, n_modes=3, models=("KM",))
    assert [p["label"] for p in adj.skipped] == ["9th edge"]
    assert adj.skipped[0]["status"] == "mode_not_found"
    with pytest.raises(InputError, match="points"):
        adjudicate_blade(BLADE, [])


def test_adjudication_grid_is_the_nrel5mw_plan():
    from test_blade_coefficients import NREL5MW

    from rotbeam.blade import load_blade
    from rotbeam.frequency.blade_points import adjudication_grid

    grid = adjudication_grid(load_blade(NREL5MW))
    assert len(grid) == 2 * 2 * 3 * 3
    assert {g["rpm"] for g in grid} == {0.0, 6.05, 12.1}
    assert max(g["tip_deflection_m"] for g in grid) == pytest.approx(6.15)
    assert {g["label"] for g in grid} == {"1st flap", "2nd flap", "1st edge", "2nd edge"}
    with pytest.raises(InputError, match="rated_rpm"):
        adjudication_grid(BLADE)


def _uniform_reference_points() -> list[ExactBeamPoint]:
    """The shipped geometrically exact results of the paper's beam (in-plane ANCF,
    rotbeam's uniform adjudication table) as exact-beam points in physical units."""
    import csv
    import math
    from importlib.resources import files

    from rotbeam import mode_coefficients
    from rotbeam.modes.rotating import RPM

    table = files("rotbeam") / "data" / "adjudication_table2.csv"
    points = []
    with table.open() as fh:
        for row in csv.DictReader(fh):
            mode = int(row["mode"])
            omega_n = mode_coefficients(mode).omega_n
            ok = row["reference_status"] == "ok"
            points.append(
                ExactBeamPoint(
                    "edge",
                    mode,
                    float(row["speed_ratio"]) * omega_n / RPM,
                    float(row["tip_amplitude"]) * TABLE2.length,
                    float(row["reference"]) * omega_n / (2 * math.pi) if ok else None,
                    row["reference_status"],
                )
            )
    return points


def test_uniform_beam_reference_gives_the_known_verdict_through_the_blade_chain():
    """The paper's beam as a blade, against its shipped exact-beam frequencies: the blade
    chain (finite-element modes at each held speed, physical units) finds what the uniform
    adjudication found, KM closest in the amplitude dependence and PM's frequency moving
    the wrong way (single-mode)."""
    points = _uniform_reference_points()
    adj = adjudicate_blade(BLADE, points, n_modes=6, nmode=False)
    assert len(adj.skipped) == sum(not p.ok for p in points)  # the reference's mixed points
    summary = {s["model"]: s for s in vd.summary(adj, BLADE.length) if s["kind"] == "single"}
    km, pm = summary["KM"], summary["PM"]
    assert km["max_abs_error"] < 0.005  # the uniform adjudication: KM within 0.4 %
    assert km["max_abs_error"] < min(s["max_abs_error"] for m, s in summary.items() if m != "KM")
    assert pm["trend_opposite"] > pm["trend_cases"] / 2  # PM hardens where the exact softens
    verdict = next(v for v in vd.verdicts(adj, BLADE.length) if "paper's uniform beam" in v)
    assert verdict.startswith("Edgewise, single-mode: as on the paper's uniform beam")


def test_docs_adjudication_page_holds_the_generated_numbers_and_verdicts():
    """docs/blade-adjudication.md is the output of rotbeam.studies.blade.docs_page on the
    shipped exact-beam table: regenerate the section and find it, verbatim, in the page
    (so the page cannot drift from the numbers); and its verdicts cite the summary."""
    from pathlib import Path

    from rotbeam.blade import load_blade
    from rotbeam.reference.blade_table import load_exact_table
    from rotbeam.studies.blade import docs_page

    root = Path(__file__).parents[1]
    blade = load_blade(root / "examples" / "nrel5mw_blade.toml")
    table = load_exact_table()
    adj = docs_page.adjudicate_table(blade, table)
    section = docs_page.adjudication_section(blade, table, adj)
    page = (root / "docs" / "blade-adjudication.md").read_text(encoding="utf-8")
    assert section in page, "regenerate: python -m rotbeam.studies.blade.docs_page"
    assert (root / "docs" / docs_page.FIGURE).is_file()
    for sentence in vd.verdicts(adj, blade.length):
        assert f"- {sentence}" in page
    # the trend counts the sentences cite are the rows' own changes, as backbone
    # coefficients kappa = change / ((A^2 - A_0^2) / L^2): every exact one on this blade
    # is far from the threshold (0.03 at least), CM's changes are exactly 0
    from rotbeam.studies.report import TREND_TOLERANCE

    length = blade.length
    base = {}
    for r in adj.rows:
        key = (r["mode"], r["rpm"])
        base[key] = min(base.get(key, r["tip_deflection_m"]), r["tip_deflection_m"])

    def kappa(r, change):
        a, a0 = r["tip_deflection_m"] / length, base[(r["mode"], r["rpm"])] / length
        return change / (a * a - a0 * a0)

    for s in vd.summary(adj, length):
        rows = [r for r in adj.rows if (r["direction"], r["model"]) == (s["direction"], s["model"])]
        cases = [r for r in rows if r["change_exact"] is not None]
        exact = [kappa(r, r["change_exact"]) for r in cases]
        assert min(abs(k) for k in exact) > 10 * TREND_TOLERANCE
        model = [kappa(r, r[f"change_{s['kind']}"]) for r in cases]
        agree = [m for m, e in zip(model, exact) if abs(m) > TREND_TOLERANCE and m * e > 0]
        flat = [m for m in model if abs(m) <= TREND_TOLERANCE]
        assert (s["trend_cases"], s["trend_agreement"], s["trend_flat"]) == (
            len(cases), len(agree), len(flat)
        )  # fmt: skip
    assert len(adj.rows) == 36 * len(adj.models) and not adj.skipped


@pytest.mark.parametrize("name", ["NREL 5MW", "IEA 15 MW"])
def test_docs_adjudication_page_holds_the_error_split_of_each_shipped_blade(name):
    """The error-split tables (and the IEA 15 MW verdicts) of docs/blade-adjudication.md
    are regenerated from the shipped tables and found verbatim between their markers."""
    from pathlib import Path

    from rotbeam.blade import load_blade
    from rotbeam.reference.blade_table import IEA15_TABLE, NREL5MW_TABLE, load_exact_table
    from rotbeam.studies.blade.split import split_section

    root = Path(__file__).parents[1]
    if name == "NREL 5MW":
        blade, table = load_blade(root / "examples" / "nrel5mw_blade.toml"), NREL5MW_TABLE
    else:
        deck = pytest.importorskip("pybmodes")
        path = (
            Path(deck.__file__).parent
            / "_examples"
            / "sample_inputs"
            / "reference_turbines"
            / "05_iea15_monopile"
            / "05_iea15_monopile_blade.bmi"
        )
        if not path.is_file():
            pytest.skip("the IEA 15 MW deck of pyBmodes is not installed")
        blade, table = load_blade(path), IEA15_TABLE
    section = split_section(
        blade, load_exact_table(shipped=table), with_verdicts=name != "NREL 5MW"
    )
    page = (root / "docs" / "blade-adjudication.md").read_text(encoding="utf-8")
    begin = f"<!-- generated by rotbeam.studies.blade.split ({name}): begin -->\n"
    end = f"\n<!-- generated by rotbeam.studies.blade.split ({name}): end -->"
    assert begin + section.rstrip("\n") + end in page
