r"""Internal resonances of an NNM branch from its Floquet multipliers.

Along the branch of NNM ``m`` with frequency ``w``, the other ``N - 1`` pairs of
Floquet multipliers are :math:`e^{\pm 2\pi i\nu_j/w}`, where :math:`\nu_j` is the
frequency of partner mode ``j`` linearised about the orbit (at ``A = 0`` the linear
frequency of mode ``j``). A multiplier fixes :math:`\nu_j` only modulo ``w``; the
integer is recovered by continuity from the linear limit, pairing the multipliers of
successive points with those predicted (optimal assignment). The branch meets a
``k:1`` internal resonance where :math:`\nu_j/w` crosses the integer ``k`` (there a
multiplier pair passes through +1 and a tongue of coupled orbits branches off), and a
``1:k`` one where :math:`w/\nu_j` crosses ``k``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["BranchPoint", "branch_points", "partner_frequencies"]


@dataclass(frozen=True)
class BranchPoint:
    """An internal resonance of an NNM branch.

    Parameters
    ----------
    amplitude : float
        Tip deflection / l where the ratio crosses the integer (linear interpolation).
    frequency_ratio : float
        NNM frequency there, over omega_{n,mode}.
    partner_mode : int
        The other mode (1-based, by ascending linear frequency).
    ratio : str
        ``"k:1"``: partner frequency = k x NNM frequency; ``"1:k"``: NNM = k x partner.
    """

    amplitude: float
    frequency_ratio: float
    partner_mode: int
    ratio: str

    def as_dict(self) -> dict:
        """The branch point as a plain dict.

        Returns
        -------
        dict
            ``amplitude``, ``frequency_ratio``, ``partner_mode``, ``ratio``.
        """
        return asdict(self)


def partner_frequencies(
    amplitude: np.ndarray,
    frequency: np.ndarray,
    multipliers: np.ndarray,
    linear: np.ndarray,
    mode: int,
    converged: np.ndarray,
    *,
    order: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Floquet frequencies ``nu_j`` ``(P, N)`` of every mode (``nu_m = w``) and stability.

    Returns ``(nu, modulus)``: ``modulus`` ``(P,)`` is the largest modulus among the
    non-trivial multipliers. The trivial pair (the orbit's own direction and its energy
    neighbour, a Jordan block at +1) is excluded: it splits by the square root of any
    truncation error and says nothing about stability. NaN where not converged.
    ``order``: the points' order along the branch (default: by amplitude; a branch
    continued past a fold in amplitude gives its arc-length order).
    """
    P, N = multipliers.shape[0], linear.size
    out = np.full((P, N), np.nan)
    modulus = np.full(P, np.nan)
    pred = np.array(linear, dtype=float)
    for i in _order(amplitude, order):
        if not converged[i]:
            continue
        w = float(frequency[i])
        pred[mode - 1] = w
        pairs: list[complex] = []
        for j in range(N):
            phase = 0.0 if j == mode - 1 else 2.0 * np.pi * pred[j] / w
            pairs += [np.exp(1j * phase), np.exp(-1j * phase)]
        targets = np.array(pairs)
        mu = multipliers[i]
        cost = np.abs(mu[:, None] - targets[None, :])
        rows, cols = linear_sum_assignment(cost)
        assigned = np.empty(2 * N, dtype=complex)
        assigned[cols] = mu[rows]
        others = np.delete(assigned, [2 * (mode - 1), 2 * (mode - 1) + 1])
        modulus[i] = float(np.max(np.abs(others))) if others.size else 1.0
        for j in range(N):
            if j == mode - 1:
                out[i, j] = w
                continue
            alpha = float(np.angle(assigned[2 * j]))
            turns = round(pred[j] / w - alpha / (2.0 * np.pi))
            out[i, j] = w * (turns + alpha / (2.0 * np.pi))
        pred = out[i].copy()
    return out, modulus


def _order(amplitude: np.ndarray, order: np.ndarray | None) -> np.ndarray:
    return np.argsort(amplitude, kind="stable") if order is None else np.asarray(order)


def branch_points(
    amplitude: np.ndarray,
    frequency: np.ndarray,
    partners: np.ndarray,
    mode: int,
    converged: np.ndarray,
    *,
    order: np.ndarray | None = None,
) -> list[BranchPoint]:
    """Integer crossings of ``nu_j / w`` (or ``w / nu_j``) between consecutive points
    (consecutive in ``order``, default by amplitude)."""
    idx = [int(i) for i in _order(amplitude, order) if converged[i]]
    out: list[BranchPoint] = []
    for a, b in zip(idx[:-1], idx[1:]):
        for j in range(partners.shape[1]):
            if j == mode - 1 or not (partners[a, j] > 0 and partners[b, j] > 0):
                continue
            above = partners[a, j] >= frequency[a]
            if above:
                ra, rb = partners[a, j] / frequency[a], partners[b, j] / frequency[b]
            else:
                ra, rb = frequency[a] / partners[a, j], frequency[b] / partners[b, j]
            lo, hi = min(ra, rb), max(ra, rb)
            for k in range(max(1, math.ceil(lo)), math.floor(hi) + 1):
                if ra == k:  # already reported at the previous interval
                    continue
                if not above and k == 1:
                    continue
                f = (k - ra) / (rb - ra) if rb != ra else 0.0
                out.append(
                    BranchPoint(
                        float(amplitude[a] + f * (amplitude[b] - amplitude[a])),
                        float(frequency[a] + f * (frequency[b] - frequency[a])),
                        j + 1,
                        f"{k}:1" if above else f"1:{k}",
                    )
                )
    return out
