"""Real blades: the description, its readers, rotating modes, MAC and tracking.

Layers, one way: :mod:`.description` (one frozen :class:`Blade`) and its readers
(:mod:`.readers`, :mod:`.bmodes`, :mod:`.elastodyn`) -> :mod:`.fem` (finite-element
matrices) -> :mod:`.modes` (rotating modes, labels, shapes) -> :mod:`.mac`.
The Campbell diagram is :mod:`rotbeam.campbell`.
"""

from __future__ import annotations

from .description import Blade, IgnoredInput, blade_from_beam
from .readers import load_blade, read_blade_toml

__all__ = ["Blade", "IgnoredInput", "blade_from_beam", "load_blade", "read_blade_toml"]
