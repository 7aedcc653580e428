"""The shipped adjudication table (``rotbeam/data/adjudication_table2.csv``) is reproducible.

``rotbeam paper`` reports this table instead of recomputing it (minutes of Exudyn
runs). Here rows of it are recomputed with the same function ``rotbeam adjudicate``
uses and compared; the slow set regenerates the whole table.

The default run also checks, on the recomputed rows, the claim behind "PM hardens the
wrong way": at a held speed the exact beam softens with amplitude while the paper's
PM hardens, and the 6-mode KM follows the exact beam's amplitude dependence. This is
the reduced form of the slow set's check, so a plain ``python -m pytest`` checks the
claim on every run; the slow set (which CI runs too, with ``ROTBEAM_FULL=1``) adds the
full 27-point regeneration (about 2 minutes on two cores).
"""

from __future__ import annotations

import math
from dataclasses import asdict

import pytest

from rotbeam.studies.paper.stages_sim import (
    ADJUDICATION_PROVENANCE,
    ADJUDICATION_TABLE,
    adjudication_provenance,
    adjudication_rows,
)

REFERENCE_RTOL = 1e-5
"""Recomputed exact-beam frequency against the table: deterministic runs agree to
round-off; 1e-5 leaves room for another Exudyn build and is 50 times smaller than
the amplitude effect checked below (-4.7e-4 for mode 1 at Omega = 1)."""
MODEL_RTOL = 1e-7


def _shipped(mode: int, speed: float, a1: float) -> dict:
    (row,) = [
        r
        for r in adjudication_rows()
        if r["mode"] == mode and r["speed_ratio"] == speed and r["mode1_amplitude"] == a1
    ]
    return row


def _compare(new: dict, old: dict, n: int) -> None:
    where = (new["mode"], new["speed_ratio"], new["mode1_amplitude"])
    assert new["reference_status"] == old["reference_status"], where
    assert new["reference"] == pytest.approx(old["reference"], rel=REFERENCE_RTOL), where
    assert new["tip_amplitude"] == pytest.approx(old["tip_amplitude"], rel=1e-12), where
    for m in ("CM", "PM", "KM", "KPM"):
        for key, col in ((f"{m}_1", f"{m}_1"), (f"{m}_N", f"{m}_{n}")):
            if math.isnan(old[col]):
                assert math.isnan(new[key]), (where, key)
            else:
                assert new[key] == pytest.approx(old[col], rel=MODEL_RTOL), (where, key)


def test_provenance_describes_the_shipped_table():
    from rotbeam.reference.adjudicate import AdjudicationOptions

    prov = adjudication_provenance()
    assert prov["digest_matches"], "the CSV is not the one rotbeam adjudicate wrote"
    assert prov["generator"] == "rotbeam adjudicate"
    assert prov["command"] == "rotbeam adjudicate --out DIR"
    defaults = {
        k: list(v) if isinstance(v, tuple) else v for k, v in asdict(AdjudicationOptions()).items()
    }
    assert {k: v for k, v in prov["options"].items() if k != "workers"} == {
        k: v for k, v in defaults.items() if k != "workers"
    }
    assert ADJUDICATION_TABLE.with_suffix(".json") == ADJUDICATION_PROVENANCE


def test_adjudicate_writes_its_provenance(tmp_path):
    """``rotbeam adjudicate`` stores version, command, options and the CSV's digest."""
    import hashlib
    from types import SimpleNamespace

    import rotbeam
    from rotbeam.cli.reference import provenance
    from rotbeam.reference.adjudicate import AdjudicationOptions

    (tmp_path / "adjudication.csv").write_text("mode\n1\n")
    opts = AdjudicationOptions(n_modes=4)
    info = provenance(SimpleNamespace(options=opts, wall_time=1.5), True, None, tmp_path)
    assert info["rotbeam_version"] == rotbeam.__version__
    assert info["command"] == "rotbeam adjudicate --out DIR --quick --n-modes 4"
    assert info["options"]["n_modes"] == 4 and info["beam"]["length"] == 0.4
    assert info["csv_sha256"] == hashlib.sha256(b"mode\n1\n").hexdigest()


@pytest.fixture(scope="module")
def recomputed():
    pytest.importorskip("exudyn")
    from rotbeam.reference.adjudicate import AdjudicationOptions, adjudicate

    opts = AdjudicationOptions(modes=(1, 2), speed_ratios=(1.0,), amplitudes=(0.01, 0.2))
    return adjudicate(opts)


def test_rows_of_modes_1_and_2_are_reproduced(recomputed):
    assert len(recomputed.rows) == 4
    for row in recomputed.rows:
        _compare(row, _shipped(row["mode"], row["speed_ratio"], row["mode1_amplitude"]), 6)


def test_pm_hardens_where_the_exact_beam_softens(recomputed):
    """The README's verdict, on rows computed in this run (held speed Omega = 1)."""
    for mode in (1, 2):
        small, large = sorted(
            (r for r in recomputed.rows if r["mode"] == mode), key=lambda r: r["tip_amplitude"]
        )
        exact = large["reference"] / small["reference"] - 1.0
        pm = large["PM_1"] / small["PM_1"] - 1.0
        km6 = large["KM_N"] / small["KM_N"] - 1.0
        assert exact < -3e-4, mode  # the exact beam softens (mode 1: -4.7e-4, mode 2: -1.0e-2)
        assert pm > 5e-3, mode  # the paper's PM hardens (mode 1: +1.9 %, mode 2: +0.8 %)
        assert km6 == pytest.approx(exact, abs=3e-4 if mode == 1 else 1e-3), mode


@pytest.mark.slow
def test_the_whole_table_is_reproduced():
    pytest.importorskip("exudyn")
    from rotbeam.reference.adjudicate import AdjudicationOptions, adjudicate

    result = adjudicate(AdjudicationOptions())
    assert len(result.rows) == len(adjudication_rows()) == 27
    for row in result.rows:
        _compare(row, _shipped(row["mode"], row["speed_ratio"], row["mode1_amplitude"]), 6)
