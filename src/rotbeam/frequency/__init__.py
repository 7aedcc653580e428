"""Nonlinear natural frequencies of the held-speed equation (38), exact and approximate.

* :func:`period_integral_frequency` - the period integral, vectorised; exact for eq. (38) (no
  approximation beyond round-off).
* :func:`approximate_frequency` - the paper's time-transformation method (first and
  second order) and single-term harmonic balance, each in closed form.
* :func:`time_domain_frequency` - direct integration of eq. (38) with zero crossings,
  an independent check.
* :mod:`rotbeam.frequency.curves` - frequency versus speed (Figs. 7-9) and versus
  amplitude (Figs. 10-12).
"""

from __future__ import annotations

from .approximate import APPROXIMATIONS, approximate_frequency
from .period import STATUS, FrequencyResult, period_integral_frequency
from .timedomain import time_domain_frequency

__all__ = [
    "APPROXIMATIONS",
    "STATUS",
    "FrequencyResult",
    "approximate_frequency",
    "period_integral_frequency",
    "time_domain_frequency",
]
