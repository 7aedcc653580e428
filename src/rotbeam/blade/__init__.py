"""Beam and blade descriptions and their readers.

:mod:`.description` holds the one frozen :class:`Blade` (section properties at
stations, hub, precone, pitch, tip mass); :mod:`.beam` the paper's uniform beam on its
hub; :mod:`.readers` reads TOML, BModes (:mod:`.bmodes`) and ElastoDyn
(:mod:`.elastodyn`) inputs.
"""

from __future__ import annotations

from .beam import TABLE2, beam_toml, load_beam
from .description import Blade, IgnoredInput
from .readers import load_blade, read_blade_toml

__all__ = [
    "TABLE2",
    "Blade",
    "IgnoredInput",
    "beam_toml",
    "load_beam",
    "load_blade",
    "read_blade_toml",
]
