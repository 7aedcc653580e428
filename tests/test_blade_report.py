"""``rotbeam blade FILE --out DIR``: summary.json contents, sentences from their numbers,
the adjudication with and without exact-beam points, and the page in headless Chromium."""

from __future__ import annotations

import json
import re
import shutil
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam.blade import load_blade
from rotbeam.cli import cli
from rotbeam.frequency.blade import blade_backbone
from rotbeam.frequency.blade_points import ExactBeamPoint

NREL5MW = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


def _exact_file(path: Path) -> Path:
    """Stand-in exact-beam points: PM's single-mode values (so PM must come out best)."""
    blade = load_blade(NREL5MW)
    points = []
    for label, direction in (("1st flap", "flap"), ("1st edge", "edge")):
        bb = blade_backbone(blade, "PM", label, 12.1, [0.0, 3.0, 6.0])
        points += [
            ExactBeamPoint(direction, 1, 12.1, float(a), float(f)).to_dict()
            for a, f in zip(bb.tip_deflection_m, bb.frequency_hz)
        ]
    points.append(ExactBeamPoint("flap", 2, 12.1, 3.0, None, "mixed", 0.4).to_dict())
    path.write_text(json.dumps(points))
    return path


@lru_cache(maxsize=3)
def report(with_exact: bool | str) -> Path:
    """``True``: the stand-in --exact file; ``False``: --reference none; a string: that
    --reference choice."""
    import tempfile

    out = Path(tempfile.mkdtemp(prefix="rotbeam-blade-report-"))
    args = ["blade", NREL5MW, "--out", out / "report", "--quick"]
    if with_exact is True:
        args += ["--exact", _exact_file(out / "exact.json")]
    elif with_exact is False:
        args += ["--reference", "none"]
    else:
        args += ["--reference", with_exact]
    result = invoke(*args)
    assert result.exit_code == 0, result.output
    return out / "report"


def test_summary_holds_campbell_backbones_adjudication_ignored():
    out = report(False)
    summary = json.loads((out / "summary.json").read_text())
    assert {"campbell", "backbones", "adjudication", "ignored"} <= set(summary)
    # the same object as rotbeam campbell --json at the same speeds and modes
    speeds = ",".join(repr(x) for x in summary["campbell"]["rpm"])
    assert summary["campbell"]["rpm"][-1] == pytest.approx(1.2 * 12.1)  # 0 to 1.2 x rated
    cli_campbell = json.loads(
        invoke("campbell", NREL5MW, "--rpm", speeds, "--modes", "4", "--json").stdout
    )
    assert cli_campbell.pop("notes")  # the command's notes (here: the deck's own mesh)
    assert summary["campbell"] == cli_campbell
    assert summary["adjudication"] is None
    assert (
        "exact-beam" in summary["adjudication_reason"]
        and "--exact" in (summary["adjudication_reason"])
    )
    names = {i["name"] for i in summary["ignored"]}
    assert {"cg_offst", "axial_stff"} <= names
    models = {(b["mode"], b["model"]) for b in summary["backbones"]}
    assert models == {(m, x) for m in ("1st flap", "1st edge") for x in ("CM", "PM", "KM", "KPM")}
    page = (out / "report.html").read_text()
    assert "No adjudication" in page and "--exact" in page


def test_backbone_sentences_cite_their_numbers():
    summary = json.loads((report(False) / "summary.json").read_text())
    for sentence in summary["backbone_sentences"]:
        mode = sentence.split(" at ")[0]
        for b in (x for x in summary["backbones"] if x["mode"] == mode):
            f = [p["frequency_hz"] for p in b["points"]]
            change = 100 * (f[-1] / f[0] - 1)
            text = "not at all" if change == 0 else f"{change:+.3g} %"
            assert f"{b['model']} {text}" in sentence


def test_adjudication_with_exact_points():
    out = report(True)
    summary = json.loads((out / "summary.json").read_text())
    adj = summary["adjudication"]
    assert adj is not None and summary["adjudication_reason"] is None
    single = [s for s in adj["summary"] if s["kind"] == "single"]
    pm = [s for s in single if s["model"] == "PM"]
    assert all(s["max_abs_error"] < 1e-12 for s in pm)  # the stand-in is PM's own values
    first = [v for v in adj["verdicts"] if v.startswith("Flapwise, single-mode, from ")][0]
    # the evidence: two points of the 1st flap at 12.1 rpm (the third has no exact value)
    assert first.startswith(
        "Flapwise, single-mode, from 3 points: 1st flap at 12.1 rpm, tip deflections 0, 4.88, "
        "9.76 % of L: PM follows the exact beam best"
    ), first
    # every percentage of the ranking is one of the summary's numbers, in % (never a fraction)
    cited = re.findall(
        r"\b(CM|PM|KM|KPM) (?:follows the exact beam best )?\((?:largest frequency error )?"
        r"([-+0-9.e]+) % and (?:amplitude-dependence error )?([-+0-9.e]+) %\)",
        first,
    )
    flap = {s["model"]: s for s in single if s["direction"] == "flap"}
    assert {m for m, *_ in cited} == set(flap)
    for model, err, shift in cited:
        assert float(err) == pytest.approx(100 * flap[model]["max_abs_error"], rel=5e-3, abs=1e-9)
        assert float(shift) == pytest.approx(
            100 * flap[model]["max_abs_shift_error"], rel=5e-3, abs=1e-9
        )
    assert [p["label"] for p in adj["skipped"]] == ["2nd flap"]
    page = (out / "report.html").read_text()
    assert 'id="adjudication-summary"' in page and "PM follows the exact beam best" in page


def test_bad_exact_file_is_one_line(tmp_path):
    bad = tmp_path / "exact.json"
    bad.write_text('[{"direction": "sideways", "mode": 1, "rpm": 0, "tip_deflection_m": 1,'
                   ' "frequency_hz": 1.0}]')  # fmt: skip
    result = CliRunner().invoke(cli, ["blade", str(NREL5MW), "--out", str(tmp_path / "r"),
                                      "--quick", "--exact", str(bad)])  # fmt: skip
    assert result.exit_code == 2 and "direction: must be 'flap' or 'edge'" in result.output


@pytest.mark.skipif(CHROMIUM is None or DRIVER is None, reason="chromium/chromedriver missing")
def test_report_in_headless_chromium():
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium not installed")
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--allow-file-access-from-files", "--window-size=1280,1024"):  # fmt: skip
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    try:
        driver.set_page_load_timeout(60)
        page = (report(True) / "report.html").resolve()
        driver.get(page.as_uri())
        images = driver.execute_script(
            "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.alt,"
            " i.src.slice(0, 22)]);"
        )
        # Campbell, mode shapes, two backbones, adjudication
        assert len(images) == 5
        assert all(c and w > 0 for c, w, _, _ in images), images
        assert all(src == "data:image/png;base64," for *_, src in images)  # self-contained
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert not errors, errors
        assert "rotbeam" in driver.title
        hrefs = driver.execute_script(
            "return Array.from(document.links).map(a => a.getAttribute('href'));"
        )
        assert hrefs and not [h for h in hrefs if "://" in h]
        for h in hrefs:
            assert (page.parent / h).is_file(), h
        sections = driver.execute_script(
            "return Array.from(document.querySelectorAll('h2')).map(h => h.id);"
        )
        assert sections == ["inputs", "campbell", "modes", "backbones", "adjudication", "ignored"]
    finally:
        driver.quit()


# Where the exact-beam points come from (--reference auto/shipped/compute/none).

EXAMPLE_TOML = Path(__file__).parents[1] / "examples" / "nrel5mw_blade.toml"


def _other_blade(tmp_path: Path) -> Path:
    """The NREL 5MW blade with 10 % stiffer sections: no shipped table is for it."""
    path = tmp_path / "stiffer.toml"
    path.write_text(load_blade(EXAMPLE_TOML).scaled(stiffness=1.1).to_toml())
    return path


def test_blade_digest_is_content_not_file():
    from rotbeam.reference.blade_table import blade_digest, load_exact_table

    bmi, toml = load_blade(NREL5MW), load_blade(EXAMPLE_TOML)
    assert bmi.name != toml.name and blade_digest(bmi) == blade_digest(toml)
    assert blade_digest(toml.scaled(stiffness=1.0 + 1e-12)) != blade_digest(toml)
    assert blade_digest(toml.replace(tip_mass=1.0)) != blade_digest(toml)
    # the shipped table was computed for the example blade, with the same digest function
    assert load_exact_table()["blade_digest"] == blade_digest(toml)


def test_auto_uses_the_shipped_table_for_the_same_blade_in_another_file():
    out = report("auto")  # the BModes file of the blade the shipped table holds (TOML)
    summary = json.loads((out / "summary.json").read_text())
    adj = summary["adjudication"]
    assert adj is not None and summary["adjudication_reason"] is None
    source = adj["source"]
    assert source["kind"] == "shipped" and source["command"].startswith("rotbeam reference")
    assert source["version"] and source["blade_digest"].startswith("sha256:")
    # --quick: the shipped points at the held speed only, single-mode
    assert {r["rpm"] for r in adj["rows"]} == {12.1}
    assert all(r["nmode_hz"] is None for r in adj["rows"])
    assert not (out / "exact_points.json").exists()
    page = (out / "report.html").read_text()
    assert 'id="adjudication-source"' in page and "shipped with rotbeam" in page


def test_a_blade_without_a_shipped_table_says_how_to_get_its_points(tmp_path):
    """The exact rod needs no extra: without a shipped table, --quick explains that a run
    without it computes the points (or that --exact FILE gives them), never an install."""
    blade = _other_blade(tmp_path)
    result = invoke("blade", blade, "--out", tmp_path / "r", "--quick")
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["adjudication"] is None
    reason = summary["adjudication_reason"]
    assert "rerun without --quick" in reason and "pip install" not in reason


def test_quick_never_computes_and_shipped_needs_the_same_blade(tmp_path):
    import rotbeam.studies.blade.exact as exact

    blade = load_blade(_other_blade(tmp_path))
    source = exact.exact_points_for(blade, "auto", out_dir=tmp_path, quick=True)
    assert source.points is None and "--quick never computes" in source.reason
    assert not (tmp_path / exact.EXACT_POINTS_FILE).exists()
    from rotbeam.errors import InputError

    with pytest.raises(InputError, match="none for this blade"):
        exact.exact_points_for(blade, "shipped", out_dir=tmp_path)
    with pytest.raises(InputError, match="--quick"):
        exact.exact_points_for(blade, "compute", out_dir=tmp_path, quick=True)


def test_compute_writes_each_point_and_resumes(tmp_path, monkeypatch):
    """A coarse exact-beam grid for a blade without a shipped table: a run killed after
    its first point keeps it, the rerun computes only the rest, a third run none."""
    import rotbeam.reference.blade_table as table
    from rotbeam.reference.blade import BladeReferenceOptions
    from rotbeam.studies.blade import exact

    blade = load_blade(_other_blade(tmp_path))
    coarse = BladeReferenceOptions(elements=6, steps_per_period=80, periods=3.0, richardson=False)
    grid = dict(out_dir=tmp_path, options=coarse, modes=("1st edge",), tip_percent=(1.0, 10.0))
    real = table.blade_reference_frequency
    calls = []

    def once_then_killed(*args, **kwargs):
        if calls:
            raise KeyboardInterrupt  # as if the run were killed during its second point
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(table, "blade_reference_frequency", once_then_killed)
    with pytest.raises(KeyboardInterrupt):
        exact.exact_points_for(blade, "auto", **grid)
    saved = json.loads((tmp_path / exact.EXACT_POINTS_FILE).read_text())
    assert len(saved["points"]) == 1 and saved["blade_digest"] == table.blade_digest(blade)

    def counted(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(table, "blade_reference_frequency", counted)
    source = exact.exact_points_for(blade, "compute", **grid)
    assert len(calls) == 2  # the first point was reused
    assert source.kind == "computed" and len(source.points) == 2
    assert all(p.rpm == blade.rotor_speed for p in source.points)
    ok = [p for p in source.points if p.ok]
    from rotbeam.modes.rotating import blade_modes

    modes = blade_modes(blade, blade.rotor_speed, n_modes=4)
    linear = float(modes.frequencies_hz[modes.labels.index("1st edge")])
    assert ok  # coarse (6 elements) but close to the blade's own linear edge frequency
    for p in ok:
        assert p.frequency_hz == pytest.approx(linear, rel=0.1)
    again = exact.exact_points_for(blade, "compute", **grid)
    assert len(calls) == 2 and [p.to_dict() for p in again.points] == [
        p.to_dict() for p in source.points
    ]
    assert "rotbeam reference --blade" in source.provenance["command"]


# The output folder: refused when not empty, replaced whole with --force, listed in full.


def _listed(out: Path) -> set[str]:
    summary = json.loads((out / "summary.json").read_text())
    return {f["path"] for f in summary["files"]} | {"summary.json"}


def _present(out: Path) -> set[str]:
    return {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()}


def test_out_folder_is_refused_when_not_empty_and_replaced_whole_with_force(tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    (out / "summary.json").write_text('{"generator": "rotbeam paper"}')
    (out / "report.html").write_text("the paper's report")
    result = invoke("blade", NREL5MW, "--out", out, "--quick")
    assert result.exit_code == 2
    assert "is not empty (it holds an earlier rotbeam output); pass --force" in result.output
    assert (out / "report.html").read_text() == "the paper's report"  # untouched
    # a full report, then a quick one over it: nothing of the full one is left
    full = invoke("blade", NREL5MW, "--out", out, "--force", "--reference", "none")
    assert full.exit_code == 0, full.output
    assert "campbell.svg" in _present(out) and _listed(out) == _present(out)
    quick = invoke("blade", NREL5MW, "--out", out, "--quick", "--force", "--reference", "none")
    assert quick.exit_code == 0, quick.output
    assert _listed(out) == _present(out)
    assert not {"campbell.svg", "campbell.nc", "mode_shapes.svg"} & _present(out)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["generator"] == "rotbeam blade"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".report.")]


def test_a_folder_of_someone_elses_files_keeps_them_with_force(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    assert invoke("blade", NREL5MW, "--out", out, "--quick").exit_code == 2
    assert invoke("blade", NREL5MW, "--out", out, "--quick", "--force").exit_code == 0
    assert (out / "notes.txt").read_text() == "keep me" and (out / "report.html").is_file()


def test_report_gives_errors_in_percent_with_their_evidence():
    out = report(True)
    summary = json.loads((out / "summary.json").read_text())
    page = (out / "report.html").read_text()
    assert "Errors (fractions)" not in page and "largest error (%)" in page
    edge_km = next(
        s for s in summary["adjudication"]["summary"]
        if (s["direction"], s["model"], s["kind"]) == ("edge", "KM", "single")
    )  # fmt: skip
    assert f"<td>{100 * edge_km['max_abs_error']:.6g}</td>" in page
    assert "3 points: 1st edge at 12.1 rpm, tip deflections 0, 4.88, 9.76 % of L" in page
    assert "uniform-beam verdict" not in page
    # the Campbell section: margins at rated as a table, in %
    camp = summary["campbell"]
    m = next(x for x in camp["margins"] if (x["mode"], x["harmonic"]) == ("1st flap", 3))
    assert m["margin_percent"] == pytest.approx(22.88, abs=0.01)
    assert 'id="margins"' in page and "<td>22.88</td>" in page


def test_ignored_inputs_state_their_effect_from_the_file():
    """Torsion: no effect on the bending modes while every offset is zero; once one is not,
    the coupled model uses both (neither is left out); the axial stiffness: the root
    strain it allows. From the numbers."""
    from rotbeam.studies.blade.naming import ignored_effects

    blade = load_blade(NREL5MW)
    effects = {e["name"]: e for e in ignored_effects(blade, 12.1)}
    assert "every offset is zero" in effects["tor_stff"]["effect"]
    assert effects["tor_stff"]["changes_answer"] is False
    assert effects["cg_offst"]["effect"] == "none: zero everywhere in the file"
    strain = float(effects["axial_stff"]["effect"].split("allows is ")[1].split()[0])
    assert 1e-14 < strain < 1e-10  # a 1e16 N stand-in: nothing stretches
    # a mass-centre offset couples twist to bending: the model then uses both, so neither
    # is listed as left out
    offset = blade.replace(mass_centre_offset=np.full(blade.n_stations, 0.2))
    turned = {e["name"]: e for e in ignored_effects(offset, 12.1)}
    assert "tor_stff" not in turned and "cg_offst" not in turned
    assert turned["tc_offst"]["changes_answer"] is False


def test_no_adjudication_reasons_do_not_contradict_each_other(tmp_path, monkeypatch):
    import rotbeam.studies.blade.exact as exact
    from rotbeam.studies.blade.study import BladeStudyOptions, run_blade_study

    blade = load_blade(_other_blade(tmp_path))
    source = exact.exact_points_for(blade, "auto", out_dir=tmp_path, quick=True)
    study = run_blade_study(blade, BladeStudyOptions.quick(), exact=source)
    reason = study.adjudication_reason
    assert "rerun without --quick" in reason and "pip install" not in reason
    assert "--exact FILE" in reason


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--max-tip-deflection", "40"], "max_tip_deflection: must be in (0, 30.75] m, got 40 m"),
        (
            ["--max-tip-deflection-percent", "60"],
            "max_tip_deflection_percent: must be in (0, 50] %, got 60 %",
        ),
        (["--max-tip-deflection", "3", "--max-tip-deflection-percent", "5"], "not both"),
    ],
)
def test_the_tip_deflection_is_metres_with_a_percent_form_of_its_own(tmp_path, args, needle):
    """As every blade command: the backbones' largest tip deflection in metres, or in % of L
    under its own name; out of range, one line that names the unit."""
    result = invoke("blade", NREL5MW, "--out", tmp_path / "r", "--quick", *args)
    assert result.exit_code == 2
    assert needle in result.stderr and len(result.stderr.strip().splitlines()) == 1
