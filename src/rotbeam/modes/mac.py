r"""Modal assurance criterion and mode tracking across a parameter (rotor speed).

.. math:: \mathrm{MAC}_{ij} = \frac{(a_i^T W b_j)^2}{(a_i^T W a_i)(b_j^T W b_j)}

with ``W`` the mass matrix (or the identity for sampled shapes). MAC is 1 for
parallel shapes and 0 for ``W``-orthogonal ones; a mode is followed from one speed
to the next by the assignment of largest total MAC, so a label stays with one
physical shape through a veering instead of with a frequency rank.
"""

from __future__ import annotations

import numpy as np

__all__ = ["mac_matrix", "track"]


def mac_matrix(a: np.ndarray, b: np.ndarray, weight: np.ndarray | None = None) -> np.ndarray:
    """MAC between the rows of ``a`` ``(m, n)`` and of ``b`` ``(k, n)``.

    Parameters
    ----------
    a, b : ndarray
        Shapes as rows, ``(m, n)`` and ``(k, n)``.
    weight : ndarray or None
        ``(n, n)`` symmetric inner-product matrix (the mass matrix), or ``None`` for the
        identity (sampled shapes).

    Returns
    -------
    ndarray
        ``(m, k)`` MAC values in [0, 1].

    Examples
    --------
    >>> mac_matrix(np.array([[1.0, 0.0]]), np.array([[2.0, 0.0], [1.0, 1.0]]))
    array([[1. , 0.5]])
    """
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    wb = b if weight is None else b @ weight  # weight is symmetric
    wa = a if weight is None else a @ weight
    cross = a @ wb.T
    return cross**2 / np.outer(np.einsum("ij,ij->i", a, wa), np.einsum("ij,ij->i", b, wb))


def track(
    previous: np.ndarray, current: np.ndarray, weight: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Match each previous mode to a distinct current one by largest total MAC.

    Parameters
    ----------
    previous : ndarray
        ``(m, n)`` shapes being followed.
    current : ndarray
        ``(k, n)`` candidate shapes, ``k >= m``.
    weight : ndarray or None
        ``(n, n)`` inner-product matrix (mass), or ``None`` for the identity.

    Returns
    -------
    index : ndarray of int
        ``(m,)``: row of ``current`` that continues each previous mode.
    mac : ndarray
        ``(m,)``: the MAC of each match.
    """
    from scipy.optimize import linear_sum_assignment

    table = mac_matrix(previous, current, weight)
    rows, cols = linear_sum_assignment(table, maximize=True)
    index = np.empty(table.shape[0], dtype=int)
    index[rows] = cols
    return index, table[np.arange(table.shape[0]), index]
