r"""ElastoDyn's mode-shape polynomials: the fit and their own Rayleigh frequency.

ElastoDyn (OpenFAST) describes each blade and tower mode by a polynomial in the span
fraction ``x`` with the terms ``x^2 .. x^6`` only, so that deflection and slope vanish
at the root, and coefficients summing to 1, so that the tip deflection is 1:

.. math:: \phi(x) = \sum_{k=2}^{6} c_k x^k, \qquad \sum_k c_k = 1.

**The fit** (:func:`fit_polynomial`) is the least-squares polynomial through samples
of a tip-normalised shape, with the constraint solved exactly (null space of
``sum c = 1``). The coefficients are ill-conditioned: shapes that agree to 1e-3 can
have coefficients that differ by tens, so compare shapes, never coefficients.

**Its frequency** (:class:`CoeffSums`) is computed as ElastoDyn's ``Coeff`` routine
computes it (``ElastoDyn.f90``): ``N`` equal elements (``BldNodes`` or ``TwrNodes``)
of length ``h = L/N``, properties interpolated linearly to the element midpoints
``x_j``, midpoint sums

.. math::
    M = m_\text{tip} + \sum_j m_j h\,\phi(x_j)^2, \qquad
    K = t \sum_j EI_j h\,\frac{\phi''(x_j)^2}{L^4}
      + \sum_j a_j \frac{\phi'(x_j)^2}{L^2}, \qquad
    f = \frac{1}{2\pi}\sqrt{K/M},

with the modal stiffness tuner ``t`` and the axial term ``a_j``: for a blade
``Omega^2 h F_j``, ``F_j`` the first moment about the rotor axis of everything
outboard of node ``j`` (half-elements lumped at the element ends, the tip mass at
``R + L``); for a tower ``-g h T_j``, ``T_j`` the mass above node ``j`` including the
tower-top mass. This is ElastoDyn's ``FreqBF(:,:,3)``, ``FreqBE(:,:,3)`` and
``FreqTFA(:,2)``: it has **no in-plane softening** ``-m Omega^2 v^2`` and no precone
factor, which the finite-element modes have (:mod:`.elastodyn_modes` compares like
with like). :meth:`CoeffSums.ritz` gives the polynomials at which these sums are
stationary (Rayleigh-Ritz on ``x^2..x^6``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from .rotating import RPM, ordinal

__all__ = ["TARGETS", "CoeffSums", "ShapePolynomial", "Target", "fit_polynomial"]

POWERS = np.arange(2, 7)
"""The exponents ElastoDyn keeps: ``x^0`` and ``x^1`` vanish at a clamped root."""
GRAVITY = 9.80665
"""ElastoDyn's default ``Gravity`` (m/s^2), for the tower's axial term."""
DEFAULT_NODES = {"blade": 50, "tower": 20}
"""``BldNodes`` and ``TwrNodes`` when no ElastoDyn main file gives them (the value of
the IEA reference decks; the NREL 5MW decks use 17 blade nodes)."""
Kind = Literal["blade", "tower"]
"""What an ElastoDyn file describes."""

FAMILY_COMPONENT = {"flap": 0, "edge": 1, "fore-aft": 0, "side-side": 1}
"""Shape component of each family: 0 out of the plane of rotation (``w``), 1 in it."""


@dataclass(frozen=True)
class Target:
    """One ElastoDyn mode-shape entry: its file name and the mode it must hold.

    Parameters
    ----------
    name : str
        The ElastoDyn input name, e.g. ``"BldFl2Sh"``.
    family : str
        ``"flap"``, ``"edge"``, ``"fore-aft"`` or ``"side-side"``.
    ordinal : int
        1 for the first mode of the family, 2 for the second.
    tuner : str or None
        The name of its modal stiffness tuner in the file (``FlStTunr(1)``), if any.
    """

    name: str
    family: str
    ordinal: int
    tuner: str | None = None

    @property
    def label(self) -> str:
        """The mode's label, e.g. ``"2nd flap"``, ``"1st side-side"``."""
        return f"{ordinal(self.ordinal)} {self.family}"

    @property
    def component(self) -> int:
        """0: out of the plane of rotation (flap, fore-aft); 1: in it (edge, side-side)."""
        return FAMILY_COMPONENT[self.family]


TARGETS: dict[str, tuple[Target, ...]] = {
    "blade": (
        Target("BldFl1Sh", "flap", 1, "FlStTunr(1)"),
        Target("BldFl2Sh", "flap", 2, "FlStTunr(2)"),
        Target("BldEdgSh", "edge", 1),
    ),
    "tower": (
        Target("TwFAM1Sh", "fore-aft", 1, "FAStTunr(1)"),
        Target("TwFAM2Sh", "fore-aft", 2, "FAStTunr(2)"),
        Target("TwSSM1Sh", "side-side", 1, "SSStTunr(1)"),
        Target("TwSSM2Sh", "side-side", 2, "SSStTunr(2)"),
    ),
}
"""The mode shapes an ElastoDyn blade or tower file holds, in file order."""


@dataclass(frozen=True, eq=False)
class ShapePolynomial:
    """``phi(x) = sum_k c_k x^k`` for ``k = 2..6`` (ElastoDyn's ``SHP``).

    Parameters
    ----------
    coefficients : ndarray
        ``(c_2, .., c_6)`` (-); they sum to the tip deflection.
    """

    coefficients: np.ndarray

    def __call__(self, x: np.ndarray | float, derivative: int = 0) -> np.ndarray:
        """``d^n phi / dx^n`` at span fractions ``x`` (per unit tip deflection).

        Parameters
        ----------
        x : float or ndarray
            Span fractions in [0, 1].
        derivative : int
            0, 1 or 2.

        Returns
        -------
        ndarray
            The values, shaped like ``x``.
        """
        return _basis(np.asarray(x, dtype=float), derivative) @ self.coefficients

    @property
    def tip(self) -> float:
        """``phi(1) = sum c_k`` (-)."""
        return float(np.sum(self.coefficients))


def _basis(x: np.ndarray, derivative: int) -> np.ndarray:
    """``d^n x^k / dx^n`` for k = 2..6, shape ``x.shape + (5,)``."""
    n = v.integer("derivative", derivative, minimum=0, maximum=2)
    factor = np.ones(POWERS.size)
    for i in range(n):
        factor = factor * (POWERS - i)
    return factor * np.asarray(x)[..., None] ** (POWERS - n)


def fit_polynomial(x: np.ndarray, y: np.ndarray) -> tuple[ShapePolynomial, float]:
    """Least-squares ``x^2..x^6`` polynomial with ``phi(1) = 1`` through samples.

    Parameters
    ----------
    x : ndarray
        Span fractions (-), at least 5 distinct values in [0, 1].
    y : ndarray
        The shape at ``x``, tip-normalised (m per m of tip deflection).

    Returns
    -------
    polynomial : ShapePolynomial
        The fit; its coefficients sum to 1 to rounding.
    rms : float
        Root-mean-square of ``phi(x) - y`` over the samples (-).

    Examples
    --------
    >>> x = np.linspace(0, 1, 11)
    >>> p, rms = fit_polynomial(x, 0.25 * x**2 + 0.75 * x**6)
    >>> [round(float(c), 12) + 0.0 for c in p.coefficients], rms < 1e-14
    ([0.25, 0.0, 0.0, 0.0, 0.75], True)
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or np.unique(x).size < POWERS.size:
        raise InputError(f"samples: need at least {POWERS.size} distinct span fractions")
    a = _basis(x, 0)
    # c = 1/5 + Z d with Z an orthonormal basis of {sum c = 0}: the constraint is exact
    q, _ = np.linalg.qr(np.ones((POWERS.size, 1)), mode="complete")
    z, c0 = q[:, 1:], np.full(POWERS.size, 1.0 / POWERS.size)
    d, *_ = np.linalg.lstsq(a @ z, y - a @ c0, rcond=None)
    c = c0 + z @ d
    c[-1] += 1.0 - c.sum()  # the round-off of Z (1e-14 on coefficients of tens)
    return ShapePolynomial(c), float(np.sqrt(np.mean((a @ c - y) ** 2)))


@dataclass(frozen=True, eq=False)
class CoeffSums:
    """ElastoDyn's ``Coeff`` sums for one blade or tower on its analysis nodes.

    Build with :meth:`of`. Arrays are per element ``j`` (midpoint ``x_j``).

    Parameters
    ----------
    kind : str
        ``"blade"`` or ``"tower"``.
    x : ndarray
        Element midpoints ``x_j`` (-).
    length : float
        Flexible length ``L`` (m): ``TipRad - HubRad`` or ``TowerHt - TowerBsHt``.
    element_mass : ndarray
        ``m_j h`` (kg).
    element_stiffness : ndarray
        ``(2, N)``: ``EI_j h`` (N m^3) out of the plane (flap, fore-aft) and in it.
    axial : ndarray
        ``a_j`` (N m): ``Omega^2 h F_j`` (blade) or ``-g h T_j`` (tower).
    tip_mass : float
        Blade tip mass or tower-top mass (kg).
    """

    kind: str
    x: np.ndarray
    length: float
    element_mass: np.ndarray
    element_stiffness: np.ndarray
    axial: np.ndarray
    tip_mass: float

    @classmethod
    def of(
        cls,
        blade: Blade,
        rpm: float,
        *,
        kind: Kind = "blade",
        nodes: int | None = None,
        gravity: float = GRAVITY,
    ) -> CoeffSums:
        """The sums of ``blade`` (a tower when ``kind="tower"``) as ElastoDyn forms them.

        Parameters
        ----------
        blade : Blade
            The description; for a tower, ``length`` is the flexible height and
            ``tip_mass`` the tower-top mass.
        rpm : float
            Rotor speed (rpm) of the centrifugal term (blades; ignored for towers).
        kind : str
            ``"blade"`` or ``"tower"``.
        nodes : int or None
            ``BldNodes`` / ``TwrNodes``, in [1, 10000]; ``None``: :data:`DEFAULT_NODES`.
        gravity : float
            ``g`` (m/s^2) of the tower's axial term, >= 0.

        Returns
        -------
        CoeffSums
            Element masses, stiffnesses and axial terms.
        """
        n = DEFAULT_NODES[kind] if nodes is None else v.integer("nodes", nodes, maximum=10_000)
        length, h = blade.length, blade.length / n
        x = (np.arange(n) + 0.5) / n
        em = blade.at(x, "mass_per_length") * h
        stiff = np.stack([blade.at(x, "flap_stiffness"), blade.at(x, "edge_stiffness")]) * h
        above = np.empty(n)  # F_j (kg m, blade) or T_j (kg, tower), outermost first
        if kind == "blade":
            r = blade.hub_radius + x * length
            above[-1] = 0.5 * em[-1] * (r[-1] + 0.5 * h) + blade.tip_mass * blade.tip_radius
            for j in range(n - 2, -1, -1):  # n - 1 steps, one per element boundary
                outer = 0.5 * em[j + 1] * (r[j + 1] - 0.5 * h)
                above[j] = 0.5 * em[j] * (r[j] + 0.5 * h) + above[j + 1] + outer
            omega = v.real("rpm", rpm, minimum=0.0, strict=False) * RPM
            axial = omega * omega * h * above
        else:
            above[-1] = 0.5 * em[-1] + blade.tip_mass
            for j in range(n - 2, -1, -1):  # n - 1 steps, one per element boundary
                above[j] = 0.5 * em[j + 1] + 0.5 * em[j] + above[j + 1]
            axial = -v.real("gravity", gravity, minimum=0.0, strict=False) * h * above
        return cls(kind, x, length, em, stiff, axial, blade.tip_mass)

    def frequency_hz(
        self,
        component: int,
        values: np.ndarray,
        slopes: np.ndarray,
        curvatures: np.ndarray,
        *,
        tuner: float = 1.0,
    ) -> float:
        """``sqrt(K/M) / 2 pi`` of a shape given at the nodes ``x`` (d/dx derivatives).

        Parameters
        ----------
        component : int
            0: out-of-plane stiffness (flap, fore-aft); 1: in-plane (edge, side-side).
        values, slopes, curvatures : ndarray
            ``phi``, ``d phi/dx`` and ``d^2 phi/dx^2`` at ``x`` (-), tip deflection 1.
        tuner : float
            ElastoDyn's modal stiffness tuner (-).

        Returns
        -------
        float
            The Rayleigh frequency (Hz); 0 when ``K <= 0`` (no stable vibration).
        """
        mass = self.tip_mass + self.element_mass @ (values * values)
        stiffness = tuner * (self.element_stiffness[component] @ (curvatures * curvatures))
        stiffness = stiffness / self.length**4 + self.axial @ (slopes * slopes) / self.length**2
        return math.sqrt(max(stiffness, 0.0) / mass) / (2.0 * math.pi)

    def polynomial_frequency_hz(
        self, component: int, polynomial: ShapePolynomial, *, tuner: float = 1.0
    ) -> float:
        """:meth:`frequency_hz` of a polynomial (ElastoDyn's frequency of that shape).

        Parameters
        ----------
        component : int
            0: out-of-plane stiffness; 1: in-plane.
        polynomial : ShapePolynomial
            The shape.
        tuner : float
            ElastoDyn's modal stiffness tuner (-).

        Returns
        -------
        float
            The Rayleigh frequency (Hz).
        """
        d = [polynomial(self.x, k) / polynomial.tip for k in range(3)]
        return self.frequency_hz(component, *d, tuner=tuner)

    def ritz(self, component: int) -> tuple[np.ndarray, list[ShapePolynomial]]:
        """Stationary polynomials of these sums: Rayleigh-Ritz on ``x^2..x^6``.

        Parameters
        ----------
        component : int
            0: out-of-plane stiffness; 1: in-plane.

        Returns
        -------
        frequencies : ndarray
            The five Ritz frequencies (Hz), ascending (0 where ``K`` is not positive).
        polynomials : list of ShapePolynomial
            Their shapes, scaled to ``phi(1) = 1`` (a vanishing tip is left as is).
        """
        import scipy.linalg  # on use

        b0, b1, b2 = (_basis(self.x, k) for k in range(3))
        mass = self.tip_mass + b0.T @ (self.element_mass[:, None] * b0)
        stiff = b2.T @ (self.element_stiffness[component][:, None] * b2) / self.length**4
        stiff = stiff + b1.T @ (self.axial[:, None] * b1) / self.length**2
        lam, vec = scipy.linalg.eigh(stiff, mass)
        tips = vec.sum(axis=0)
        scale = np.where(np.abs(tips) > 1e-9 * np.abs(vec).max(axis=0), tips, 1.0)
        freqs = np.sqrt(np.maximum(lam, 0.0)) / (2.0 * math.pi)
        return freqs, [ShapePolynomial(vec[:, i] / scale[i]) for i in range(POWERS.size)]
