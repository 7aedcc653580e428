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
from rotbeam.studies.paper import PaperConfig, StageResult, run_paper, table1, table2
from rotbeam.studies.paper import output as paper_output


@functools.lru_cache(maxsize=1)
def quick_paper_output() -> rotbeam.studies.paper.PaperRun:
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


def test_every_stage_ran_and_every_figure_has_png_svg_data_and_a_comparison(run):
    s = json.loads((run.out / "summary.json").read_text())
    assert {st["name"]: st["status"] for st in s["stages"]} == dict.fromkeys(
        ("tables", "cascades", "speed", "backbones", "response", "reference", "errata"), "ok"
    )
    assert s["failed"] == {}
    assert {f["paper_figure"] for f in s["figures"]} >= set(range(3, 16))
    for f in s["figures"]:
        for rel in f["files"] + f["data"]:
            assert (run.out / rel).is_file() and (run.out / rel).stat().st_size > 0, rel
        assert "hub" in f["hub"]


def _fmt(x, digits=4):
    return f"{x:.{digits}g}"


def test_comparisons_quote_the_numbers_of_the_summary(run):
    """Each paper figure's sentence cites the numbers its stage put in summary.json."""
    s = json.loads((run.out / "summary.json").read_text())
    h, by = s["headline"], {f["key"]: f["comparison"] for f in s["figures"]}
    for number, model in ((3, "CM"), (4, "PM"), (5, "KM"), (6, "KPM")):
        spin = h["spin_up"][model]["1"]
        for key in ("frequency_first", "frequency_last"):
            assert _fmt(spin[key]) in by[f"fig{number:02d}"]
    for mode in (1, 2, 3):
        speed = h["frequency_vs_speed"][str(mode)]
        steep = speed["steepest"]
        assert f"steepest is {steep} " in by[f"fig{6 + mode:02d}"]
        assert _fmt(speed["frequency_at_max_speed"][steep]) in by[f"fig{6 + mode:02d}"]
        for model, per in h["amplitude_trend_detail"].items():
            t = per[str(mode)]
            assert (
                f"{model} {t['kind']} ({_fmt(t['f0'])} at A = 0 to {_fmt(t['f_end'])}"
                in (by[f"fig{9 + mode:02d}"])
            )
        for model, per in h["forced_response"].items():
            r = per[str(mode)]
            assert f"{model} bends" in by[f"fig{12 + mode:02d}"]
            assert f"linear {_fmt(r['linear_frequency'])}" in by[f"fig{12 + mode:02d}"]
    lin = h["linear_frequency_ratio"]
    assert f"KPM = {_fmt(lin['KPM']['1']['held'])}" in by["extra_linear"]


def test_captions_name_the_line_styles_drawn(run):
    from rotbeam.plots.style import line_key

    s = json.loads((run.out / "summary.json").read_text())
    caps = {f["paper_figure"]: f["caption"] for f in s["figures"]}
    for n in (7, 8, 9):
        assert line_key(("CM", "PM", "KM", "KPM")) in caps[n]
    for n in range(10, 16):
        assert line_key(("PM", "KM", "KPM")) in caps[n]
        assert "-----" not in caps[n] and "\u00b7" not in caps[n]
    assert not [c for c in caps.values() if "rotbeam addition" in c]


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


# --- report.html: tables, captions, provenance ----------------------------------------
def _tables(text: str) -> dict[str, list[list[str]]]:
    """``{table id: rows of cell texts}`` of an HTML page (header row first)."""
    from html.parser import HTMLParser

    class P(HTMLParser):
        def __init__(self):
            super().__init__()
            self.tables, self.cur, self.row, self.cell = {}, None, None, None

        def handle_starttag(self, tag, attrs):
            if tag == "table":
                self.cur = self.tables.setdefault(dict(attrs).get("id", f"t{len(self.tables)}"), [])
            elif tag == "tr" and self.cur is not None:
                self.row = []
                self.cur.append(self.row)
            elif tag in ("td", "th") and self.row is not None:
                self.cell = []

        def handle_endtag(self, tag):
            if tag in ("td", "th") and self.cell is not None:
                self.row.append("".join(self.cell))
                self.cell = None
            elif tag == "table":
                self.cur = None

        def handle_data(self, data):
            if self.cell is not None:
                self.cell.append(data)

    p = P()
    p.feed(text)
    return p.tables


def test_report_tables_keep_their_columns_and_print_no_minus_zero(run):
    text = (run.out / "report.html").read_text()
    tables = _tables(text)
    errata = tables["errata"]
    assert {len(r) for r in errata} == {len(errata[0])} == {6}
    e4 = next(r for r in errata if r[0] == "E4")
    assert "|R_P_dot|^2" in e4[2] and e4[5].startswith("test_symbolic.py")
    cells = [c.strip() for rows in tables.values() for r in rows for c in r]
    assert "-0" not in cells and "-0.0" not in cells
    assert text.count('<div class="scroll"><table') == text.count("<table")
    assert "rotbeam addition. rotbeam addition" not in text
    assert "redone for the paper&#x27;s beam (Table 2)" in text or (
        "redone for the paper's beam (Table 2)" in text
    )


def test_report_and_summary_say_where_the_numbers_come_from(run):
    import hashlib as _h

    from rotbeam.studies.paper.stages_sim import ADJUDICATION_PROVENANCE, ADJUDICATION_TABLE

    prov = json.loads(ADJUDICATION_PROVENANCE.read_text())
    assert prov["csv_sha256"] == _h.sha256(ADJUDICATION_TABLE.read_bytes()).hexdigest()
    assert prov["command"].startswith("rotbeam adjudicate")
    s = json.loads((run.out / "summary.json").read_text())
    assert set(s["sources"]["computed_in_this_run"]) == {
        "tables",
        "cascades",
        "speed",
        "backbones",
        "response",
        "errata",
    }
    shipped = s["sources"]["shipped"]["reference"]
    assert shipped["provenance"]["rotbeam_version"] == prov["rotbeam_version"]
    assert shipped["provenance"]["digest_matches"] is True
    assert prov["command"] in shipped["source"]
    text = (run.out / "report.html").read_text()
    assert "Every number in this report was computed in this run, except" in text
    assert prov["command"] in text
    if any(r == "mixed" for r in _column(ADJUDICATION_TABLE, "reference_status")):
        assert "Reference status &#x27;mixed&#x27;" in text


def _column(path, name):
    import csv

    with open(path, newline="") as fh:
        return [r[name] for r in csv.DictReader(fh)]


def test_csv_axes_print_as_written(run):
    import csv

    with open(run.out / "data" / "fig07_speed_mode1.csv", newline="") as fh:
        speeds = [r["speed_ratio"] for r in csv.DictReader(fh)]
    assert "0.4" in speeds and "0.75" in speeds
    assert all(len(x) <= 17 for x in speeds)


# --- a long, slow beam; a stage that fails ------------------------------------------------
LONG_BEAM = "[beam]\nlength = 2.0\nflexural_rigidity = 75\nmass_per_length = 1.35\n" + (
    "[hub]\nradius = 0.05\nmass = 3.18\n"
)


def test_cascades_follow_the_beams_own_periods(tmp_path):
    """A 2 m beam (omega_n 25 times lower than Table 2's): the spin-ups last as many
    periods as Table 2's, so the cascades stage runs and finds the free-hub frequency."""
    from rotbeam.blade.beam import load_beam
    from rotbeam.studies.paper import run_study

    path = tmp_path / "long.toml"
    path.write_text(LONG_BEAM)
    beam = load_beam(path)
    short, long = PaperConfig.preset(quick=True), PaperConfig.preset(quick=True, beam=beam)
    assert long.cascade_duration() / short.cascade_duration() == pytest.approx(25.0, rel=1e-9)
    cfg = replace(long, modes=(1,), models=("PM",), cascade_speeds=(0.5, 1.0), workers=1)
    (res,) = run_study(tmp_path / "out", cfg, only=["cascades"])
    assert res.status == "ok", res.message
    pm = res.numbers["spin_up"]["PM"]["1"]
    assert pm["stable_runs"] == 2 and pm["max_deviation_from_free_linear"] < 0.02
    assert res.numbers["duration_s"] == pytest.approx(long.cascade_duration())


def test_a_failed_stage_is_reported_and_exits_non_zero(tmp_path, monkeypatch, capsys):
    import rotbeam.simulation.cascade

    def broken(*args, **kwargs):
        raise ValueError("duration: must exceed the pulse duration 1.9 s, got 1 s")

    monkeypatch.setattr(rotbeam.simulation.cascade, "cascade", broken)
    from rotbeam.studies.paper import study

    real = study.run_study

    def only_two(out, config, *, progress=None, only=None):
        return real(out, replace(config, workers=1), progress=progress, only=["tables", "cascades"])

    monkeypatch.setattr(paper_output, "run_study", only_two)
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exc:
        main(["paper", "--out", str(out), "--quick"])
    assert exc.value.code == 1
    err = capsys.readouterr().err
    assert "stage cascades failed: ValueError: duration: must exceed the pulse duration" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["failed"] == {
        "cascades": "ValueError: duration: must exceed the pulse duration 1.9 s, got 1 s"
    }
    assert [st["status"] for st in s["stages"]] == ["ok", "failed"]
    text = (out / "report.html").read_text()
    assert "Stages that failed in this run" in text
    assert "cascades</a> (Spin-up simulations and cascades (Figs. 3-6)): ValueError" in text


def test_paper_modules_depend_one_way():
    """stage <- stages_* <- study <- output: no module imports one above it (not lazily either)."""
    import ast

    order = [
        "stage",
        "findings",
        "stages_free",
        "stages_sim",
        "stages_errata",
        "study",
        "report",
        "output",
    ]
    root = Path(rotbeam.studies.paper.__file__).parent
    for i, name in enumerate(order):
        tree = ast.parse((root / f"{name}.py").read_text())
        imported = {
            node.module
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module
        } | {
            alias.name
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None
            for alias in node.names
        }
        above = set(order[i + 1 :])
        assert not imported & above, (name, imported & above)
    assert not (Path(rotbeam.__file__).parent / "response" / "paper.py").exists()


def test_full_run_reference_stage_draws_the_error_figure_and_names_its_sources(
    tmp_path, monkeypatch
):
    """The full (not quick) reference stage: figure, finding, and which point was live."""
    from rotbeam.studies.paper import run_study, stages_sim

    calls = []

    def live(ctx, rows):
        calls.append(len(rows))
        return "Computed in this run for mode 1 ...", {"live_frequency_ratio": 1.17214}

    monkeypatch.setattr(stages_sim, "_live_check", live)
    real = stages_sim.importlib.util.find_spec
    monkeypatch.setattr(  # as if Exudyn were installed: the live point is stubbed above
        stages_sim.importlib.util,
        "find_spec",
        lambda name, *a: object() if name == "exudyn" else real(name, *a),
    )
    (res,) = run_study(tmp_path, replace(PaperConfig.preset(), workers=1), only=["reference"])
    assert res.status == "ok" and calls == [27]
    (fig,) = res.figures
    assert (tmp_path / f"{fig.stem}.png").is_file()
    assert "This contradicts the paper's conclusion" in fig.comparison
    assert "computed in this run: one point (mode 1, Omega = 1, A = 0.1)" in res.source
    assert "rotbeam adjudicate --out DIR" in res.source
    assert res.numbers["live_frequency_ratio"] == 1.17214


def test_csv_writer_prints_grids_as_written(tmp_path):
    import csv

    import numpy as np

    from rotbeam.io import write_csv

    grid = np.linspace(0.0, 2.0, 21)  # holds 0.30000000000000004 and the like
    rng = np.random.default_rng(1)
    data = rng.normal(size=21) * 10.0 ** rng.integers(-12, 12, size=21)
    path = write_csv(tmp_path / "t.csv", ["x", "y", "z"], zip(grid, data, [-0.0] * 21))
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["x"] for r in rows[:5]] == ["0", "0.1", "0.2", "0.3", "0.4"]
    assert {r["z"] for r in rows} == {"0"}  # no "-0"
    back = np.array([float(r["y"]) for r in rows])
    assert np.max(np.abs(back / data - 1)) <= 5e-15  # 15 significant digits
