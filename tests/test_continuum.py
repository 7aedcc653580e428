"""The independent rotating-cantilever solver against published tables and theory."""

from __future__ import annotations

import numpy as np
import pytest

from rotbeam.modes.cantilever import eigenvalue
from rotbeam.modes.continuum import rotating_cantilever_eigenvalues

# Flapwise omega/beta of a uniform cantilever, R = 0 (Wright, Smith, Thresher & Wang,
# J. Appl. Mech. 49 (1982) 197-202, Table 1; same values in Hodges & Rutkowski,
# AIAA J. 19 (1981) 1459-1466), quoted to 4 decimals.
PUBLISHED = {
    1.0: (3.6816, 22.1810, 61.8418),
    2.0: (4.1373, 22.6149, 62.2732),
    3.0: (4.7973, 23.3203, 62.9850),
    4.0: (5.5850, 24.2733, 63.9668),
    6.0: (7.3604, 26.8091, 66.6839),
    10.0: (11.2023, 33.6404, 74.6493),
    12.0: (13.1702, 37.6031, 79.6145),
}


@pytest.mark.parametrize("lam", sorted(PUBLISHED))
def test_published_flapwise_table(lam):
    mu = rotating_cantilever_eigenvalues(lam, 0.0, inplane=False, count=3).mu
    assert mu == pytest.approx(PUBLISHED[lam], abs=6e-5)


def test_nonrotating_is_cantilever():
    mu2 = rotating_cantilever_eigenvalues(0.0, 0.125, count=4).mu_squared
    assert mu2 == pytest.approx([eigenvalue(i) ** 4 for i in range(1, 5)], rel=1e-7)


@pytest.mark.parametrize("lam", [0.5, 3.0, 20.0])
def test_inplane_is_flapwise_minus_lambda_squared(lam):
    """The -rho Omega^2 v term shifts every eigenvalue by exactly lambda^2."""
    a = rotating_cantilever_eigenvalues(lam, 0.125, inplane=True, count=4).mu_squared
    b = rotating_cantilever_eigenvalues(lam, 0.125, inplane=False, count=4).mu_squared
    assert a == pytest.approx(b - lam**2, rel=2e-7, abs=1e-6)


def test_spectral_convergence_in_points():
    lam = 44.0
    vals = [
        rotating_cantilever_eigenvalues(lam, 0.125, points=p, count=3).mu[:3] for p in (24, 40, 64)
    ]
    assert np.max(np.abs(vals[1] - vals[2]) / vals[2]) < 1e-7
    assert np.max(np.abs(vals[0] - vals[2])) > np.max(np.abs(vals[1] - vals[2]))
