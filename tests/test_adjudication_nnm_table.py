"""The shipped NNM adjudication table (``rotbeam/data/adjudication_nnm_table2.csv``).

``rotbeam adjudicate --start nnm`` wrote it: the exact beam started on the 12-mode KM
NNM, each N-mode model's value its own NNM frequency. The default run recomputes one
row (the one the single-shape release flags ``mixed`` at mode 2) and checks the
provenance and that docs/nnm.md shows the table with the verdicts its numbers give;
the slow set regenerates the whole table.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict
from pathlib import Path
from types import SimpleNamespace

import pytest

from rotbeam.blade.beam import TABLE2
from rotbeam.reference.adjudicate import AdjudicationOptions
from rotbeam.reference.nnm_adjudication import (
    NNM_PROVENANCE,
    NNM_TABLE,
    nnm_markdown,
    table_rows,
)

REFERENCE_RTOL = 1e-5  # deterministic Exudyn runs; room for another build
MODEL_RTOL = 1e-7  # NNM backbones by HB converge to 1e-12
DOCS = Path(__file__).resolve().parents[1] / "docs" / "nnm.md"


def _shipped(mode, speed, a1):
    (row,) = [
        r
        for r in table_rows()
        if (r["mode"], r["speed_ratio"], r["mode1_amplitude"]) == (mode, speed, a1)
    ]
    return row


def _compare(new: dict, old: dict, n: int) -> None:
    where = (new["mode"], new["speed_ratio"], new["mode1_amplitude"])
    assert new["reference_status"] == old["reference_status"], where
    assert new["reference"] == pytest.approx(old["reference"], rel=REFERENCE_RTOL), where
    assert new["reference_mixing"] == pytest.approx(old["reference_mixing"], abs=1e-3), where
    for m in ("CM", "PM", "KM", "KPM"):
        for key, col in ((f"{m}_1", f"{m}_1"), (f"{m}_N", f"{m}_{n}")):
            if math.isnan(old[col]):
                assert math.isnan(new[key]), (where, key)
            else:
                assert new[key] == pytest.approx(old[col], rel=MODEL_RTOL), (where, key)
    assert new["KM_N_status"] == old[f"KM_{n}_status"], where
    _same_branch_points(new["nnm_branch_points"], old["nnm_branch_points"], where)


def _same_branch_points(new: str, old: str, where) -> None:
    """Same internal resonances (ratio, partner) at amplitudes equal to the 4 digits
    written: the amplitude is interpolated between backbone points and depends on the
    fastest mode's multiplier phase, not reproducible to more than that."""
    a, b = (
        [x.split(" at A = ") for x in new.split("; ") if x],
        [x.split(" at A = ") for x in old.split("; ") if x],
    )
    assert [x[0] for x in a] == [x[0] for x in b], where
    for (_, x), (_, y) in zip(a, b):
        assert float(x) == pytest.approx(float(y), rel=2e-3), where


def test_provenance_describes_the_shipped_table():
    prov = json.loads(NNM_PROVENANCE.read_text(encoding="utf-8"))
    assert prov["csv_sha256"] == hashlib.sha256(NNM_TABLE.read_bytes()).hexdigest()
    assert prov["command"] == "rotbeam adjudicate --out DIR --start nnm"
    defaults = {
        k: list(v) if isinstance(v, tuple) else v for k, v in asdict(AdjudicationOptions()).items()
    }
    assert {k: v for k, v in prov["options"].items() if k != "workers"} == {
        k: v for k, v in defaults.items() if k != "workers"
    }
    assert len(table_rows()) == len(AdjudicationOptions().grid())


def test_provenance_records_the_start(tmp_path):
    from rotbeam.cli.reference import provenance

    (tmp_path / "adjudication.csv").write_text("mode\n1\n", encoding="utf-8")
    result = SimpleNamespace(options=AdjudicationOptions(), wall_time=1.0)
    assert provenance(result, False, None, tmp_path, "nnm")["command"].endswith("--start nnm")
    assert "--start" not in provenance(result, False, None, tmp_path)["command"]


def test_one_row_recomputed():
    """Mode 2, theta_dot = omega_2, the largest amplitude: released from the linear
    shape the exact beam is 'mixed' (16 % other lines); started on the NNM it is clean."""
    pytest.importorskip("exudyn")
    from rotbeam.reference.nnm_adjudication import _point

    opts = AdjudicationOptions()
    (g,) = [p for p in opts.grid() if p[:3] == (2, 1.0, 0.2)]
    new = _point((g, opts, TABLE2))
    old = _shipped(2, 1.0, 0.2)
    _compare(new, old, opts.n_modes)
    assert new["reference_status"] == "ok" and new["reference_mixing"] < 0.02


def test_docs_show_the_table_and_its_verdicts():
    text = DOCS.read_text(encoding="utf-8")
    begin, end = "<!-- nnm-adjudication:begin -->\n", "<!-- nnm-adjudication:end -->"
    assert begin in text and end in text
    shown = text.split(begin, 1)[1].split(end, 1)[0]
    assert shown == nnm_markdown(), (
        "regenerate with rotbeam.reference.nnm_adjudication.nnm_markdown()"
    )


@pytest.mark.slow
def test_whole_table_regenerates():
    pytest.importorskip("exudyn")
    from rotbeam.reference.nnm_adjudication import adjudicate_nnm

    opts = AdjudicationOptions()
    result = adjudicate_nnm(opts)
    old = {(r["mode"], r["speed_ratio"], r["mode1_amplitude"]): r for r in table_rows()}
    for r in result.rows:
        _compare(r, old[(r["mode"], r["speed_ratio"], r["mode1_amplitude"])], opts.n_modes)
