"""Shared fixtures and the ``slow`` marker.

Tests marked ``slow`` are exhaustive versions of checks that also run in a reduced,
unmarked form; they are skipped unless ``ROTBEAM_FULL=1`` (CI runs the reduced forms).
"""

from __future__ import annotations

import os

import pytest

import rotbeam

FULL = os.environ.get("ROTBEAM_FULL") == "1"


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if FULL:
        return
    skip = pytest.mark.skip(reason="exhaustive check: set ROTBEAM_FULL=1 to run")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def table2() -> rotbeam.BeamHub:
    return rotbeam.TABLE2
