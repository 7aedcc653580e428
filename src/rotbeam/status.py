"""The one vocabulary of result statuses, shared by every analysis, file and report.

A numerical failure is data, not an exception: each result carries one of these
names (snake case) and a human-readable message. Results, JSON, NetCDF
``flag_meanings`` and the report all use these names; :data:`MEANINGS` gives the
one-line explanation the report and the NetCDF attributes print. Compact arrays
(the frequency results) hold these names in NumPy string arrays
(:data:`STATUS_DTYPE`); only files store a compact code, the NetCDF ``flag_values`` of the
sweep datasets with ``flag_meanings`` naming them.
"""

from __future__ import annotations

__all__ = [
    "FAILED",
    "FIT_FAILED",
    "IRREGULAR",
    "MAX_POINTS",
    "MEANINGS",
    "MISSING",
    "MIXED",
    "MODE_NOT_FOUND",
    "NOT_CONVERGED",
    "NO_PERIODIC_ORBIT",
    "OK",
    "SKIPPED",
    "SOLVER_FAILED",
    "STATICALLY_UNSTABLE",
    "STATUSES",
    "STATUS_DTYPE",
    "TOO_FEW_CROSSINGS",
    "TRACKING_LOST",
    "UNBOUNDED",
    "USABLE",
    "check",
    "describe",
]

OK = "ok"
STATICALLY_UNSTABLE = "statically_unstable"
NO_PERIODIC_ORBIT = "no_periodic_orbit"
NOT_CONVERGED = "not_converged"
FAILED = "failed"
SOLVER_FAILED = "solver_failed"
MIXED = "mixed"
IRREGULAR = "irregular"
TOO_FEW_CROSSINGS = "too_few_crossings"
FIT_FAILED = "fit_failed"
MAX_POINTS = "max_points"
UNBOUNDED = "unbounded"
SKIPPED = "skipped"
MISSING = "missing"
TRACKING_LOST = "tracking_lost"
MODE_NOT_FOUND = "mode_not_found"

MEANINGS: dict[str, str] = {
    OK: "computed; the value is valid",
    STATICALLY_UNSTABLE: "the straight beam is statically unstable at this speed "
    "(linear stiffness <= 0, e.g. CM above its critical speed); no vibration about it",
    NO_PERIODIC_ORBIT: "no periodic orbit of this amplitude (it would cross the "
    "potential barrier of a softening model)",
    NOT_CONVERGED: "an iteration reached its cap before its tolerance (near a "
    "separatrix, or a fit that did not settle); no value",
    FAILED: "the computation broke down (integrator step too small, singular "
    "mass matrix, non-finite state or Newton failure); the message says which",
    SOLVER_FAILED: "the external solver (Exudyn or SciPy's integrator) stopped with an error",
    MIXED: "other modes are mixed into the free vibration; the frequency comes from "
    "a harmonic fit near the mode, usable but flagged",
    IRREGULAR: "other modes are mixed in and no expected frequency was given, so the "
    "zero-crossing value is unreliable",
    TOO_FEW_CROSSINGS: "the record has fewer than three zero crossings; too short to time",
    FIT_FAILED: "no spectral line near the expected frequency; the harmonic fit found nothing",
    MAX_POINTS: "the continuation stopped at its point cap before leaving the range; "
    "the points it has are valid",
    UNBOUNDED: "the response grew past the amplitude cap (no bounded steady state found)",
    SKIPPED: "not computed, because an earlier point of the same run failed",
    MISSING: "not computed: an optional dependency is not installed",
    TRACKING_LOST: "mode tracking lost: two speeds' mode shapes match below the MAC "
    "threshold; sample the speeds more finely",
    MODE_NOT_FOUND: "the model of the blade has no mode of that name (e.g. the rotor-plane "
    "reference keeps only one bending direction per run)",
}
"""Status name -> one-line meaning."""

STATUSES: tuple[str, ...] = tuple(MEANINGS)
"""Every status name, in a fixed order."""

STATUS_DTYPE = f"<U{max(len(s) for s in STATUSES)}"
"""NumPy dtype of per-point status arrays: the names themselves, wide enough for any."""

USABLE = frozenset({OK, MIXED, MAX_POINTS})
"""Statuses whose value can be used (``mixed`` flagged, ``max_points`` truncated)."""


def check(status: str) -> str:
    """``status`` itself if it belongs to the vocabulary; else ``ValueError``.

    A status outside :data:`STATUSES` is a programming error in rotbeam, not bad
    user input, hence ``ValueError`` rather than :class:`rotbeam.InputError`.

    Parameters
    ----------
    status : str
        A status name.

    Returns
    -------
    str
        ``status``.
    """
    if status not in MEANINGS:
        raise ValueError(f"status {status!r} is not one of {', '.join(STATUSES)}")
    return status


def describe(status: str) -> str:
    """The one-line meaning of a status.

    Parameters
    ----------
    status : str
        A status name of :data:`STATUSES`.

    Returns
    -------
    str
        Its meaning (:data:`MEANINGS`).
    """
    return MEANINGS[check(status)]
