r"""Where a tracked mode's frequency meets a line through the origin, found by root-finding.

A Campbell diagram's excitation line ``h P`` is :math:`f = h\,\mathrm{rpm}/60`, and the
edges of an exclusion band of :math:`\pm x` around it are the lines of slope
:math:`(1 \pm x)\,h/60`. For one tracked mode the difference
:math:`g(\mathrm{rpm}) = f(\mathrm{rpm}) - s\,\mathrm{rpm}` is smooth (the stiffness is
affine in :math:`\Omega^2`) and every eigen-solve gives :math:`g` and its slope
:math:`g'` (:mod:`rotbeam.modes.tracked`), so:

* between two samples where :math:`g` changes sign, the crossing is found by a
  safeguarded Newton iteration (bisection whenever a step would leave the bracket),
  started from the root of the cubic Hermite interpolant of the two samples' values and
  slopes, to :data:`TOLERANCE`; on finely sampled sweeps that start is already so
  close that one eigen-solve confirms it;
* between two samples where :math:`g` keeps its sign but its slope turns towards zero
  and away again (an extremum of :math:`g` inside), the extremum is located (a secant
  search on :math:`g'`, bracketed) and, if :math:`g` changes sign there, the two
  crossings on either side are found as above: a double crossing (or a tangency) the
  samples miss is not lost. The search stops early once, after an eigen-solve inside,
  the tangents at the bracket's ends meet on the far side of zero from the samples
  (for the convex :math:`g` around an extremum, a bound that :math:`g` cannot pass).

So the crossings do not depend on how finely the speeds were sampled, only on the
solver's accuracy. Each search is capped at :data:`MAX_ITERATIONS` eigen-solves; one that
stops at the cap returns its best estimate with ``converged=False``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Crossing", "MAX_ITERATIONS", "TOLERANCE", "hermite_root", "line_crossings"]

TOLERANCE = 1e-7
"""Speed tolerance of a crossing (rpm): three decades below the 1e-4 rpm the crossings
are reported to."""

MAX_ITERATIONS = 60
"""Cap on the eigen-solves of one root or extremum search (bisection alone would reach
:data:`TOLERANCE` on a 100 rpm interval in 30)."""

Evaluate = Callable[[float], tuple[float, float]]
"""``evaluate(rpm) -> (g, dg/drpm)``: one eigen-solve."""


@dataclass(frozen=True)
class Crossing:
    """One zero of ``g`` (rpm) and how it was found.

    Parameters
    ----------
    rpm : float
        Where ``g`` is zero (rpm).
    converged : bool
        ``False`` when the search stopped at :data:`MAX_ITERATIONS`.
    evaluations : int
        Eigen-solves it took.
    """

    rpm: float
    converged: bool = True
    evaluations: int = 0


def _cubic(a: float, b: float, ga: float, gb: float, da: float, db: float):
    """The cubic Hermite interpolant on ``[a, b]`` and its derivative, in ``t in [0, 1]``."""
    h = b - a
    c0, c1 = ga, da * h
    c2 = 3.0 * (gb - ga) - (2.0 * da + db) * h
    c3 = 2.0 * (ga - gb) + (da + db) * h
    return (
        lambda t: ((c3 * t + c2) * t + c1) * t + c0,
        lambda t: (3.0 * c3 * t + 2.0 * c2) * t + c1,
        (c1, c2, c3),
    )


def hermite_root(a: float, b: float, ga: float, gb: float, da: float, db: float) -> float:
    """Root in ``[a, b]`` of the cubic Hermite interpolant of ``g`` (``ga * gb < 0``).

    Parameters
    ----------
    a, b : float
        The bracket (rpm).
    ga, gb : float
        ``g`` at its ends (opposite signs).
    da, db : float
        ``dg/drpm`` at its ends.

    Returns
    -------
    float
        The cubic's root (rpm), found by bisection on the polynomial (no eigen-solve).

    Examples
    --------
    >>> round(hermite_root(0.0, 2.0, -1.0, 3.0, 0.0, 4.0), 12)  # g = x^2 - 1
    1.0
    """
    p, _, _ = _cubic(a, b, ga, gb, da, db)
    lo, hi, plo = 0.0, 1.0, ga
    for _ in range(60):  # 2^-60: the polynomial's root to round-off
        mid = 0.5 * (lo + hi)
        pm = p(mid)
        if pm == 0.0:
            lo = hi = mid
            break
        if (pm > 0) == (plo > 0):
            lo, plo = mid, pm
        else:
            hi = mid
    return a + 0.5 * (lo + hi) * (b - a)


def _root(
    evaluate: Evaluate,
    a: float,
    b: float,
    ga: float,
    gb: float,
    da: float,
    db: float,
    tol: float,
) -> Crossing:
    """Safeguarded Newton inside the bracket ``[a, b]`` (``ga * gb < 0``)."""
    x = hermite_root(a, b, ga, gb, da, db)
    for k in range(1, MAX_ITERATIONS + 1):
        gx, dx = evaluate(x)
        if gx == 0.0:
            return Crossing(x, True, k)
        if (gx > 0) == (ga > 0):
            a, ga = x, gx
        else:
            b = x
        step = -gx / dx if dx != 0.0 else math.inf
        nxt = x + step
        if not a < nxt < b:
            nxt = 0.5 * (a + b)
        if abs(nxt - x) <= tol or b - a <= tol:
            return Crossing(nxt, True, k)
        x = nxt
    return Crossing(x, False, MAX_ITERATIONS)


def _dip(
    evaluate: Evaluate,
    a: float,
    b: float,
    ga: float,
    gb: float,
    da: float,
    db: float,
    tol: float,
) -> tuple[float, float, float, int] | None:
    """A point of ``(a, b)`` where ``g`` has the other sign than at the ends, or ``None``.

    ``g`` has one sign at both ends and its slope points to zero at ``a`` and away at
    ``b``: the extremum in between is located by a bracketed secant search on ``g'``,
    stopping as soon as ``g`` changes sign there.
    """
    sign = 1.0 if ga > 0 else -1.0
    _, dp, (c1, c2, c3) = _cubic(a, b, ga, gb, da, db)
    # start: the Hermite cubic's extremum (root of its derivative) inside (0, 1)
    roots = np.roots([3.0 * c3, 2.0 * c2, c1]) if abs(c3) + abs(c2) > 0 else np.array([])
    inside = [float(t.real) for t in np.atleast_1d(roots) if abs(t.imag) < 1e-12 and 0 < t.real < 1]
    t0 = inside[0] if inside else 0.5
    x = a + t0 * (b - a)
    for k in range(1, MAX_ITERATIONS + 1):
        gx, dx = evaluate(x)
        if sign * gx <= 0.0:
            return x, gx, dx, k
        if sign * dx < 0:
            a, ga, da = x, gx, dx
        else:
            b, gb, db = x, gx, dx
        if b - a <= tol:
            return None
        # the tangents at both ends meet below a convex g: above zero, g stays off zero
        t = (gb - ga + da * a - db * b) / (da - db)
        if sign * (ga + da * (t - a)) > 0.0:
            return None
        nxt = a - da * (b - a) / (db - da) if db != da else 0.5 * (a + b)
        if not a < nxt < b or min(nxt - a, b - nxt) < 0.01 * (b - a):
            nxt = 0.5 * (a + b)
        x = nxt
    return None


def line_crossings(
    evaluate: Evaluate,
    rpm: Sequence[float] | np.ndarray,
    g: Sequence[float] | np.ndarray,
    dg: Sequence[float] | np.ndarray,
    *,
    tol: float = TOLERANCE,
) -> list[Crossing]:
    """Zeros of a smooth ``g(rpm)`` between and at its samples (module docstring).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(rpm) -> (g, dg/drpm)`` at any speed inside the samples' range.
    rpm : sequence of float
        Sampled speeds (rpm), increasing.
    g, dg : sequence of float
        ``g`` and ``dg/drpm`` at the samples.
    tol : float
        Speed tolerance (rpm).

    Returns
    -------
    list of Crossing
        In increasing speed.
    """
    r = np.asarray(rpm, dtype=float)
    gv, dv = np.asarray(g, dtype=float), np.asarray(dg, dtype=float)
    out: list[Crossing] = []
    if r.size < 2:
        return out
    # only the intervals that can hold a zero are visited (a sweep has hundreds)
    ga, gb, da, db = gv[:-1], gv[1:], dv[:-1], dv[1:]
    side = np.where(ga > 0, 1.0, -1.0)
    turned = (ga * gb > 0) & (side * da < 0) & (side * db > 0)
    candidates = np.flatnonzero((ga * gb <= 0) | turned)
    for j in candidates:
        a, b = float(r[j]), float(r[j + 1])
        ga_, gb_, da_, db_ = float(ga[j]), float(gb[j]), float(da[j]), float(db[j])
        if ga_ == 0.0:
            if j == 0:
                out.append(Crossing(a))
            continue  # a sample on the line: counted as the end of the previous interval
        if gb_ == 0.0:
            out.append(Crossing(b))
            continue
        if (ga_ > 0) != (gb_ > 0):
            out.append(_root(evaluate, a, b, ga_, gb_, da_, db_, tol))
            continue
        # an extremum inside, turned towards zero
        found = _dip(evaluate, a, b, ga_, gb_, da_, db_, tol)
        if found is not None:
            x, gx, dx, k = found
            if gx == 0.0:  # a tangency, met exactly
                out.append(Crossing(x, True, k))
                continue
            first = _root(evaluate, a, x, ga_, gx, da_, dx, tol)
            second = _root(evaluate, x, b, gx, gb_, dx, db_, tol)
            out += [Crossing(first.rpm, first.converged, first.evaluations + k), second]
    return out
