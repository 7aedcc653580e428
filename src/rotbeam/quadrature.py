"""Gauss-Legendre rules on [0, 1], including the nested integrals of eq. (30).

The nested integrands ``G(zeta) = int_0^zeta phi'^2`` are evaluated at every outer
node by an inner Gauss-Legendre rule on ``[0, zeta]`` (not by a cumulative
trapezoid), so both levels converge exponentially for these entire integrands.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["Rule", "gauss_rule", "nodes_for_wavenumber"]


@dataclass(frozen=True)
class Rule:
    """An ``n``-point quadrature rule on [0, 1].

    Parameters
    ----------
    x : ndarray
        Nodes.
    w : ndarray
        Weights.
    """

    x: np.ndarray
    w: np.ndarray

    def integrate(self, values: np.ndarray) -> np.ndarray:
        """``int_0^1 f`` from ``f`` sampled at the nodes.

        Parameters
        ----------
        values : ndarray
            ``f`` at the nodes, along the last axis.

        Returns
        -------
        ndarray
            The integrals (the last axis contracted).
        """
        return values @ self.w

    def running(self, f: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """``int_0^{x_j} f`` at every node ``x_j``: an inner rule on each ``[0, x_j]``.

        Parameters
        ----------
        f : callable
            Vectorised integrand on [0, 1].

        Returns
        -------
        ndarray
            The running integral at each node.
        """
        inner = np.multiply.outer(self.x, self.x)  # (outer node, inner node)
        return (f(inner) @ self.w) * self.x


@lru_cache(maxsize=64)
def gauss_rule(n: int) -> Rule:
    """The ``n``-point Gauss-Legendre rule mapped to [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(n)
    rule = Rule(0.5 * (x + 1.0), 0.5 * w)
    rule.x.flags.writeable = False
    rule.w.flags.writeable = False
    return rule


def nodes_for_wavenumber(k: float, *, power: int = 4) -> int:
    """Nodes that integrate a product of ``power`` modes of wavenumber ``k`` to round-off.

    A product of ``power`` shapes oscillates with wavenumber up to ``power * k``;
    Gauss-Legendre is exact to round-off once ``2n`` exceeds that by a margin
    (checked against doubled rules in ``tests/test_coefficients.py``).

    Parameters
    ----------
    k : float
        Wavenumber of the mode (its eigenvalue ``k_i``).
    power : int
        Number of mode factors in the integrand.

    Returns
    -------
    int
        Gauss-Legendre nodes.
    """
    return int(40 + math.ceil(0.5 * power * k + 4.0 * math.sqrt(power * k)))
