"""``rotbeam paper``: the quick study end to end, the summary's numbers, the folder rules."""

from __future__ import annotations

import atexit
import functools
import hashlib
import json
import shutil
import tempfile
from dataclasses import replace
from pathlib import Path

import pytest

import rotbeam
from rotbeam.cli import main
from rotbeam.paper import PaperConfig, StageResult, run_paper, table1, table2
from rotbeam.paper import output as paper_output


@functools.lru_cache(maxsize=1)
def quick_paper_output() -> rotbeam.paper.PaperRun:
    """One quick run per test session (shared with test_report_browser.py)."""
    base = Path(tempfile.mkdtemp(prefix="rotbeam-paper-test-"))
    atexit.register(shutil.rmtree, base, True)
    return run_paper(base / "paper-output", quick=True)


@pytest.fixture(scope="module")
def run():
    return quick_paper_output()


def test_summary_is_stamped_with_inputs_and_version(run):
    s = json.loads((run.out / "summary.json").read_text())
    assert s["generator"] == "rotbeam paper"
    assert s["rotbeam_version"] == rotbeam.__version__
    assert s["inputs"]["quick"] is True
    assert s["inputs"]["beam"]["length"] == 0.4
    assert s["inputs_digest"] == PaperConfig.preset(quick=True).digest(rotbeam.__version__)
    assert s["wall_time_s"] > 0
    assert {st["name"] for st in s["stages"]} >= {
        "tables",
        "cascades",
        "speed",
        "backbones",
        "response",
        "reference",
        "errata",
    }


def test_headline_numbers_reproduce_the_paper(run):
    h = json.loads((run.out / "summary.json").read_text())["headline"]
    # PM = KM = 1.1789, KPM = 1.6672 at Omega = 1, mode 1, held speed (docs/theory.md,
    # "Reference values for Table 2")
    lin = h["linear_frequency_ratio"]
    assert lin["PM"]["1"]["held"] == pytest.approx(1.1789, abs=1e-4)
    assert lin["KM"]["1"]["held"] == pytest.approx(1.1789, abs=1e-4)
    assert h["kpm_over_nonrotating_linear"]["1"] == pytest.approx(1.6672, abs=1e-4)
    assert h["kpm_over_pm_linear"]["1"] == pytest.approx(1.6672 / 1.1789, rel=1e-4)
    assert h["critical_speed_ratio"]["CM"]["1"] == pytest.approx(1.0)
    assert h["critical_speed_ratio"]["PM"]["1"] is None
    # the paper's findings: PM hardens for all modes, KM softens for modes 2 and 3
    trend = h["amplitude_trend"]
    assert [trend["PM"][m] for m in "123"] == ["hardening"] * 3
    assert [trend["KM"][m] for m in "23"] == ["softening"] * 2
    assert {e["method"] for e in h["approximation_errors"]} == {"ttm1", "ttm2", "hb1"}


def test_every_figure_has_png_svg_data_and_a_comparison(run):
    s = json.loads((run.out / "summary.json").read_text())
    numbers = {f["paper_figure"] for f in s["figures"]}
    expected = set(range(7, 16))
    by = {st["name"]: st["status"] for st in s["stages"]}
    if by["cascades"] == "ok":
        expected |= {3, 4, 5, 6}
    assert expected <= numbers
    for f in s["figures"]:
        for rel in f["files"] + f["data"]:
            assert (run.out / rel).is_file() and (run.out / rel).stat().st_size > 0, rel
        assert len(f["comparison"]) > 40
        assert "hub" in f["hub"]


def test_manifest_matches_the_files(run):
    s = json.loads((run.out / "summary.json").read_text())
    listed = {f["path"]: f["sha256"] for f in s["files"]}
    assert "report.html" in listed
    for rel, digest in listed.items():
        assert hashlib.sha256((run.out / rel).read_bytes()).hexdigest() == digest
    assert not [p for p in run.out.rglob("*") if p.name.endswith(".part")]
    assert not list(run.out.parent.glob(".paper-output.*"))  # no staging left behind


def test_report_is_self_contained(run):
    text = (run.out / "report.html").read_text()
    assert "http://" not in text and "https://" not in text
    assert "<script" not in text
    for n in range(7, 16):
        assert f'id="fig{n:02d}"' in text
    assert text.count("data:image/png;base64,") == len(
        json.loads((run.out / "summary.json").read_text())["figures"]
    )


def test_tables_are_the_papers():
    t1 = table1()
    assert [r[0] for r in t1.rows] == ["CM", "PM", "KM", "KPM"]
    kpm = dict(zip(t1.header, t1.rows[3]))
    assert all(kpm[f"beta{i}"] == 1 for i in range(6, 14))
    t2 = {r[0]: r[1] for r in table2(rotbeam.TABLE2).rows}
    assert t2["beam length l"] == 0.4 and t2["hub mass M_H"] == 3.18


def test_digest_depends_on_inputs_and_version():
    full, quick = PaperConfig.preset(), PaperConfig.preset(quick=True)
    assert full.digest("0.1.0") != quick.digest("0.1.0")
    assert full.digest("0.1.0") != full.digest("0.1.1")
    assert full.digest("0.1.0") == PaperConfig.preset().digest("0.1.0")
    beam = replace(rotbeam.TABLE2, hub_mass=1.0)
    assert PaperConfig.preset(beam=beam).digest("0.1.0") != full.digest("0.1.0")


# --- output-folder rules, with the study stubbed out (fast) ------------------------------
def _stub_study(marker: str, *, fail: BaseException | None = None):
    def run_study(out, config, *, progress=None, only=None):
        (out / "data").mkdir(parents=True, exist_ok=True)
        (out / "data" / "marker.txt").write_text(marker)
        if fail is not None:
            raise fail
        return [StageResult("stub", "stub stage", "ok")]

    return run_study


def test_non_empty_folder_is_refused_without_force(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    with pytest.raises(SystemExit) as exc:
        main(["paper", "--out", str(out), "--quick"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not empty" in err[0] and "--force" in err[0]
    assert (out / "mine.txt").read_text() == "keep"


def test_force_replaces_a_previous_output_without_stale_files(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(paper_output, "run_study", _stub_study("second"))
    out = tmp_path / "out"
    run_paper(out, quick=True)
    (out / "figures").mkdir()
    (out / "figures" / "stale.png").write_bytes(b"old")
    main(["paper", "--out", str(out), "--quick", "--force"])
    printed = capsys.readouterr().out
    assert "time taken:" in printed
    assert not (out / "figures" / "stale.png").exists()
    assert (out / "data" / "marker.txt").read_text() == "second"
    assert json.loads((out / "summary.json").read_text())["generator"] == "rotbeam paper"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_force_on_a_foreign_folder_keeps_foreign_files(tmp_path, monkeypatch):
    monkeypatch.setattr(paper_output, "run_study", _stub_study("x"))
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    run_paper(out, force=True)
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "summary.json").is_file()


def test_interrupted_run_leaves_the_previous_output_intact(tmp_path, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setattr(paper_output, "run_study", _stub_study("first"))
    run_paper(out)
    before = (out / "summary.json").read_bytes()
    monkeypatch.setattr(paper_output, "run_study", _stub_study("second", fail=KeyboardInterrupt()))
    with pytest.raises(KeyboardInterrupt):
        run_paper(out, force=True)
    assert (out / "summary.json").read_bytes() == before
    assert (out / "data" / "marker.txt").read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_output_path_that_is_a_file_is_an_input_error(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(rotbeam.InputError, match="not a folder"):
        run_paper(f)
