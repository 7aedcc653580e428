"""The adjudication: one tiny grid point end to end (reference, eq. 38 exactly, N modes)."""

from __future__ import annotations

import math

import pytest

from rotbeam.reference.adjudicate import (
    MODE1_SLOPE,
    AdjudicationOptions,
    adjudicate,
    amplitude_for_slope,
)


def test_equal_slope_amplitudes():
    assert amplitude_for_slope(1, 0.2 * MODE1_SLOPE) == pytest.approx(0.2, rel=1e-4)
    grid = AdjudicationOptions(modes=(3,), speed_ratios=(0.0,), amplitudes=(0.2,)).grid()
    assert grid[0][3] == pytest.approx(0.03508, rel=1e-3)  # 0.2 l in mode 3 = slope 1.57


def test_one_point_table_and_markdown():
    pytest.importorskip("exudyn")
    from rotbeam.cli.reference import markdown_table

    res = adjudicate(
        AdjudicationOptions(
            modes=(1,),
            speed_ratios=(0.0,),
            amplitudes=(0.01,),
            n_modes=2,
            models=("PM", "KM"),
            elements=4,
            steps_per_period=100,
            workers=1,
        )
    )
    head, rows = res.table()
    assert len(rows) == 1 and len(head) == len(rows[0])
    row = dict(zip(head, rows[0]))
    assert row["reference_status"] == "ok"
    assert row["reference"] == pytest.approx(1.0, abs=1e-3)
    for key in ("PM_1_error", "KM_1_error", "PM_2_error", "KM_2_error"):
        assert math.isfinite(row[key]) and abs(row[key]) < 1e-3
    assert "PM_2_error" in markdown_table(head, rows)
