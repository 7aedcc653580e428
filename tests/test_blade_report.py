"""``rotbeam blade FILE --out DIR``: summary.json contents, sentences from their numbers,
the adjudication with and without exact-beam points, and the page in headless Chromium."""

from __future__ import annotations

import json
import re
import shutil
from functools import lru_cache
from pathlib import Path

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


@lru_cache(maxsize=2)
def report(with_exact: bool) -> Path:
    import tempfile

    out = Path(tempfile.mkdtemp(prefix="rotbeam-blade-report-"))
    args = ["blade", NREL5MW, "--out", out / "report", "--quick"]
    if with_exact:
        args += ["--exact", _exact_file(out / "exact.json")]
    result = invoke(*args)
    assert result.exit_code == 0, result.output
    return out / "report"


def test_summary_holds_campbell_backbones_adjudication_ignored():
    out = report(False)
    summary = json.loads((out / "summary.json").read_text())
    assert {"campbell", "backbones", "adjudication", "ignored"} <= set(summary)
    # the same object as rotbeam campbell --json at the same speeds and modes
    cli_campbell = json.loads(
        invoke("campbell", NREL5MW, "--rpm", "0:12.1:5", "--modes", "4", "--json").output
    )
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
    first = [v for v in adj["verdicts"] if v.startswith("Flapwise, single-mode:")][0]
    assert first.startswith("Flapwise, single-mode: PM follows the exact beam best")
    # every percentage in the ranking sentence is one of the summary's numbers
    cited = re.findall(r"([A-Z]+) \(([-+0-9.e]+) %\)", first)
    flap = {s["model"]: s for s in single if s["direction"] == "flap"}
    for model, value in cited:
        assert float(value) == pytest.approx(100 * flap[model]["max_abs_shift_error"], rel=5e-3)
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
