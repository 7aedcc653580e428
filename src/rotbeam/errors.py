"""Exceptions that rotbeam raises on bad input.

Numerical failures (divergence, non-convergence, static instability) are *not*
exceptions: every analysis returns them as a status on its result object.
"""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(ValueError):
    """A user-supplied value is missing, unknown or outside its allowed range.

    The message always names the offending field and the allowed range, so the
    CLI can print it as one line and exit with status 2.
    """
