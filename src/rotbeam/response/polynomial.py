"""Generalised forces of spanwise loads on the cantilever basis (forced response).

The equations the harmonic balance solves are :class:`rotbeam.models.equations.PolynomialSystem`
(built from the model); this module turns a spanwise load shape into its force vector.
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from ..errors import InputError

__all__ = ["LOADS", "load_vector"]

LOADS = ("mode", "uniform", "linear", "tip")
"""Spanwise load shapes for :func:`load_vector`."""


def load_vector(n_modes: int, load: str | int, *, mode: int) -> np.ndarray:
    r"""Generalised-force shape of a spanwise load ``g(zeta)``, normalised per mode.

    ``f_i = int g phi_i dzeta / int phi_i^2 dzeta``, so that ``g = phi_m`` (``load =
    "mode"``, or an integer mode number) puts a unit force on mode ``m`` alone
    (orthogonality), as eq. (40) does for one mode. ``"uniform"``: ``g = 1``;
    ``"linear"``: ``g = zeta``; ``"tip"``: a point load at the tip.
    """
    from ..modes.cantilever import cantilever_mode
    from ..quadrature import gauss_rule, nodes_for_wavenumber

    if isinstance(load, int) and not isinstance(load, bool):
        target = _validate.integer("load mode", load, minimum=1, maximum=n_modes)
        return np.eye(n_modes)[target - 1]
    if load == "mode":
        return np.eye(n_modes)[mode - 1]
    if load not in LOADS:
        raise InputError(f"load: must be one of {', '.join(LOADS)} or a mode number, got {load!r}")
    shapes = [cantilever_mode(i) for i in range(1, n_modes + 1)]
    rule = gauss_rule(nodes_for_wavenumber(shapes[-1].k))
    phi = np.array([s(rule.x) for s in shapes])
    norm = phi**2 @ rule.w
    if load == "tip":
        return np.array([s(np.array([1.0]))[0] for s in shapes]) / norm
    g = np.ones_like(rule.x) if load == "uniform" else rule.x
    return (phi * g) @ rule.w / norm
