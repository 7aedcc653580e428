r"""A blade's modes over a speed range as smooth, tracked functions of the rotor speed.

The Campbell sweep (:mod:`rotbeam.modes.campbell`) samples the modes at the speeds it
is given; the crossings with the excitation lines and the margins at the rated speed
are asked for at speeds between the samples. :class:`TrackedModes` answers them: each
evaluation is one eigen-solve of the problem the sweep solved (the reduced one, or the
full model with ``method="full"``), and the tracked mode is picked among the solutions
by its MAC with the same mode at the nearer sample.

**Reduced basis.** The stiffness is affine in :math:`\Omega^2`,
:math:`K = K_E + \Omega^2 (K_G - K_S)`, so the modes over a speed range live close to
the span of the modes at a few speeds. :class:`ReducedModel` solves the full model at the
range's ends, projects onto those modes (Rayleigh-Ritz), and checks the projection
against a full solve at the candidate speed farthest (in :math:`\Omega^2`) from every
basis speed, whose modes then join the basis; it stops when the check's largest relative
frequency difference is below the tolerance, or at the cap on full solves. The
candidates are the sampled speeds and a fixed grid of the range, so the basis holds
between the samples too, whatever their number. (A residual bound at every speed would
avoid the check solve, but on these stiff blades its round-off floor, about 1e-6, lies
far above the true error, about 1e-10.)

**Derivatives.** For mass-normalised modes
:math:`d\omega^2/d\Omega^2 = x^T (K_G - K_S) x` (the stiffness is linear in
:math:`\Omega^2` and the mass does not depend on it), so every solve also gives the
slope of each frequency, which the crossing search uses (:mod:`rotbeam.modes.crossings`).
"""

from __future__ import annotations

import math

import numpy as np

from .mac import track
from .rotating import RPM, BladeSolver

__all__ = ["CHECK_GRID", "REFINE_MAC", "REFINE_STEPS", "ReducedModel", "TrackedModes"]

CHECK_GRID = 9
"""Speeds, evenly spaced in :math:`\\Omega^2` over the sweep's range, that are candidates
for the reduced basis's check besides the sampled ones (so three samples and thirty give
a basis checked over the same range)."""


REFINE_MAC = 0.9
"""A match between consecutive samples below this MAC (a veering between them) is
tracked again through :data:`REFINE_STEPS` solves between the two samples, so the
labels do not depend on how coarsely the speeds were sampled."""

REFINE_STEPS = 16
"""Solves between two samples when their match is below :data:`REFINE_MAC`."""


class ReducedModel:
    """Rayleigh-Ritz on the span of full modes at a few speeds.

    Parameters
    ----------
    solver : BladeSolver
        The blade on its mesh.
    count : int
        Full modes taken at each basis speed.
    """

    def __init__(self, solver: BladeSolver, count: int) -> None:
        self.solver, self.count = solver, count
        self.vectors: list[np.ndarray] = []
        self.speeds: list[float] = []
        self.basis = np.zeros((solver.matrices.size, 0))
        self.k0 = self.k2 = np.zeros((0, 0))

    def add(self, rpm: float) -> np.ndarray:
        """Full modes at ``rpm`` join the basis.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm).

        Returns
        -------
        ndarray
            The full model's ``omega^2`` there (rad^2/s^2), ascending.
        """
        lam, x = self.solver.eigen(rpm, self.count)
        self.vectors.append(x)
        self.speeds.append(rpm)
        mat = self.solver.matrices
        basis = np.concatenate(self.vectors).T  # (dof, r)
        # M-orthonormal basis, dropping directions the speeds share (tiny eigenvalues)
        gram = basis.T @ mat.mass @ basis
        g, u = np.linalg.eigh(gram)
        keep = g > 1e-12 * g.max()
        self.basis = basis @ (u[:, keep] / np.sqrt(g[keep]))
        self.k0 = self.basis.T @ mat.stiffness @ self.basis
        self.k2 = self.basis.T @ (mat.geometric - mat.softening) @ self.basis
        return lam

    def solve(self, rpm: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Ritz values and reduced coordinates at all speeds at once.

        Parameters
        ----------
        rpm : ndarray
            Rotor speeds (rpm).
        n : int
            Lowest modes kept.

        Returns
        -------
        omega2 : ndarray
            ``(speed, n)`` (rad^2/s^2).
        coords : ndarray
            ``(speed, n, r)`` orthonormal reduced coordinates (``basis @ y`` is the
            M-orthonormal mode).
        """
        w2 = (np.asarray(rpm, dtype=float) * RPM) ** 2
        lam, y = np.linalg.eigh(self.k0[None] + w2[:, None, None] * self.k2[None])
        return lam[:, :n], np.swapaxes(y[:, :, :n], 1, 2)

    def build(self, speeds: np.ndarray, n: int, tolerance: float, cap: int) -> float:
        """Grow the basis over ``speeds``' range until its check passes (module docstring).

        Parameters
        ----------
        speeds : ndarray
            The sampled rotor speeds (rpm), increasing.
        n : int
            Modes whose frequencies are checked.
        tolerance : float
            Largest relative frequency difference, reduced against full (-).
        cap : int
            Most basis speeds (full solves).

        Returns
        -------
        float
            The last check's largest relative frequency difference.
        """
        lo, hi = float(speeds[0]), float(speeds[-1])
        grid = np.sqrt(np.linspace(lo * lo, hi * hi, CHECK_GRID))
        candidates = np.union1d(speeds, grid)
        for r in (lo, hi):
            self.add(r)
        error = math.inf
        # stops: the check passes, or the cap on full solves (its error is reported)
        for _ in range(cap):
            gap = np.min(np.abs(candidates[:, None] ** 2 - np.array(self.speeds) ** 2), axis=1)
            check = float(candidates[int(np.argmax(gap))])
            approx = self.solve(np.array([check]), n)[0][0]
            exact = self.add(check)[:n]
            error = float(np.max(np.abs(np.sqrt(approx / exact) - 1.0)))
            if error <= tolerance or len(self.speeds) >= cap:
                break
        return error


class TrackedModes:
    """The tracked modes of a sweep, evaluated at any speed in its range.

    Parameters
    ----------
    solver : BladeSolver
        The blade on its mesh.
    reduced : ReducedModel or None
        The reduced model the sweep used; ``None``: full solves.
    rpm : ndarray
        The sampled speeds (rpm), increasing.
    omega2 : ndarray
        ``(speed, count)`` eigenvalues at the samples (rad^2/s^2), ascending.
    coords : ndarray
        ``(speed, count, r)`` their coordinates (reduced, or full-dof vectors).
    n : int
        Modes tracked (the lowest ``n`` at the first speed).
    """

    def __init__(
        self,
        solver: BladeSolver,
        reduced: ReducedModel | None,
        rpm: np.ndarray,
        omega2: np.ndarray,
        coords: np.ndarray,
        n: int,
    ) -> None:
        self.solver, self.reduced, self.rpm = solver, reduced, rpm
        mat = solver.matrices
        self.count = omega2.shape[1]
        # inner product of the coordinates and the Omega^2 part of the stiffness
        self.weight = None if reduced is not None else mat.mass
        self.k2 = reduced.k2 if reduced is not None else mat.geometric - mat.softening
        order = np.empty((rpm.size, n), dtype=int)
        mac = np.ones((n, rpm.size))
        order[0] = np.arange(n)
        self.evaluations = 0
        # speeds whose tracked shapes an evaluation is matched with: the samples and the
        # solves that followed a veering between two of them
        self._anchors: list[tuple[float, np.ndarray]] = [(float(rpm[0]), coords[0][order[0]])]
        for j in range(1, rpm.size):
            previous = coords[j - 1][order[j - 1]]
            index, m = track(previous, coords[j], self.weight)
            if m.min() < REFINE_MAC:  # a veering between the samples: follow it closely
                index, m = self._track_between(previous, rpm[j - 1], rpm[j], coords[j])
            order[j], mac[:, j] = index, m
            self._anchors.append((float(rpm[j]), coords[j][index]))
        self._anchor_rpm = np.array([a for a, _ in self._anchors])
        self.order, self.mac = order, mac
        rows = np.arange(rpm.size)[:, None]
        self.omega2 = omega2[rows, order].T  # (mode, speed)
        self.coords = coords[rows, order]  # (speed, mode, r)
        self.slope2 = np.einsum("smi,ij,smj->ms", self.coords, self.k2, self.coords)

    def _track_between(
        self, previous: np.ndarray, a: float, b: float, target: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Track from speed ``a`` to ``b`` through :data:`REFINE_STEPS` solves between.

        Returns the index into ``target`` and the smallest MAC along the way."""
        current, worst = previous, np.ones(previous.shape[0])
        for r in np.linspace(a, b, REFINE_STEPS + 2)[1:-1]:
            _, x = self._solve(float(r))
            index, m = track(current, x, self.weight)
            current, worst = x[index], np.minimum(worst, m)
            self._anchors.append((float(r), current))
        index, m = track(current, target, self.weight)
        return index, np.minimum(worst, m)

    @property
    def vectors(self) -> np.ndarray:
        """``(speed, mode, dof)`` M-orthonormal full-dof vectors of the tracked modes."""
        if self.reduced is None:
            return self.coords
        return np.matmul(self.coords, self.reduced.basis.T)

    def frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """Frequencies and their slopes at the samples.

        Returns
        -------
        f : ndarray
            ``(mode, speed)`` (Hz); 0 where statically unstable.
        df : ndarray
            ``(mode, speed)`` ``df/d rpm`` (Hz/rpm).
        """
        return _hz(self.omega2, self.slope2, self.rpm[None, :])

    def _solve(self, rpm: float) -> tuple[np.ndarray, np.ndarray]:
        self.evaluations += 1
        if self.reduced is not None:
            lam, y = self.reduced.solve(np.array([rpm]), self.count)
            return lam[0], y[0]
        return self.solver.eigen(rpm, self.count)

    def at(self, mode: int, rpm: float) -> tuple[float, float, float]:
        """Frequency and slope of tracked ``mode`` at ``rpm``: one eigen-solve.

        Parameters
        ----------
        mode : int
            Index of the tracked mode.
        rpm : float
            Rotor speed (rpm) inside the sampled range.

        Returns
        -------
        f : float
            Frequency (Hz).
        df : float
            ``df/d rpm`` (Hz/rpm).
        mac : float
            MAC of the solution picked with the mode at the nearest sample or solve
            that tracked it.
        """
        j = int(np.argmin(np.abs(self._anchor_rpm - rpm)))
        lam, x = self._solve(rpm)
        ref = self._anchors[j][1][mode]
        wx = x if self.weight is None else x @ self.weight
        cross = (wx @ ref) ** 2 / np.einsum("ij,ij->i", wx, x) / float(ref @ ref)
        k = int(np.argmax(cross))
        s2 = float(x[k] @ self.k2 @ x[k]) / float(wx[k] @ x[k])
        f, df = _hz(np.array(lam[k]), np.array(s2), np.array(rpm))
        return float(f), float(df), float(cross[k])


def _hz(omega2: np.ndarray, slope2: np.ndarray, rpm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``f`` (Hz) and ``df/d rpm`` from ``omega^2`` and ``d omega^2 / d Omega^2``."""
    lam = np.maximum(omega2, 0.0)
    f = np.sqrt(lam) / (2.0 * math.pi)
    # d omega^2 / d rpm = slope2 * 2 rpm RPM^2; df = d omega^2 / (8 pi^2 f)
    with np.errstate(divide="ignore", invalid="ignore"):
        df = np.where(f > 0, slope2 * 2.0 * rpm * RPM**2 / (8.0 * math.pi**2 * f), 0.0)
    return f, df
