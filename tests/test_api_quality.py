"""The public API: a clean namespace, numpydoc docstrings and type hints (checked by
numpydoc's validator and mypy)."""

from __future__ import annotations

import types

import rotbeam


def test_package_namespace_is_the_public_surface():
    """``dir(rotbeam)`` lists the public names and the loaded submodules, nothing else."""
    assert not hasattr(rotbeam, "annotations")  # no leaked ``from __future__`` binding
    public = {n for n in dir(rotbeam) if not n.startswith("_")}
    stray = {
        n
        for n in public - set(rotbeam.__all__)
        if not isinstance(getattr(rotbeam, n), types.ModuleType)
    }
    assert not stray, f"names in dir(rotbeam) that are not in rotbeam.__all__: {sorted(stray)}"
    assert set(rotbeam.__all__) <= public
