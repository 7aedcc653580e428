"""The docstring examples of the installed package run and give what they show."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import rotbeam

MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(rotbeam.__path__, prefix="rotbeam.")
    if ".cli" not in m.name and m.name != "rotbeam.__main__"
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"
