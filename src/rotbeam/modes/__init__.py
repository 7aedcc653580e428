"""Linear modes: closed-form cantilever modes, rotating finite-element modes, MAC, Campbell.

One way: :mod:`.cantilever` (the uniform beam's closed form: the fast path and the test
oracle) and :mod:`.fem` (finite-element matrices of a blade) -> :mod:`.rotating` (modes at
a held rotor speed: frequencies, labels, shapes) -> :mod:`.mac` (tracking) ->
:mod:`.campbell` (modes over rotor speed; its function is :func:`rotbeam.campbell`, so the
submodule keeps its name). :mod:`.basis` puts either kind of mode behind one interface,
the basis the coefficients are integrated over. :mod:`.continuum` gives the exact linear
frequencies of the rotating uniform beam (Chebyshev collocation), an independent check.
"""

from __future__ import annotations

from .basis import ModeShapes, cantilever_shapes, mode_shapes
from .campbell import CampbellOptions, CampbellResult
from .cantilever import CantileverMode, cantilever_mode
from .fem import Discretisation, ModelOptions
from .mac import mac_matrix, track
from .rotating import BladeModes, BladeSolver, blade_modes

__all__ = [
    "BladeModes",
    "BladeSolver",
    "CampbellOptions",
    "CampbellResult",
    "CantileverMode",
    "Discretisation",
    "ModelOptions",
    "ModeShapes",
    "blade_modes",
    "cantilever_shapes",
    "cantilever_mode",
    "mac_matrix",
    "mode_shapes",
    "track",
]
