"""Shared fixtures. Slow exhaustive checks run reduced unless ROTBEAM_FULL=1."""

from __future__ import annotations

import os

import pytest

import rotbeam

FULL = os.environ.get("ROTBEAM_FULL") == "1"


@pytest.fixture(scope="session")
def table2() -> rotbeam.BeamHub:
    return rotbeam.TABLE2
