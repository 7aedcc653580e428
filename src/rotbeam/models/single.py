r"""One generalized hub-beam model; CM, PM, KM and KPM are rows of Table 1.

Every variant's Lagrangian (paper eqs. 8, 23, 29, 33, corrected per errata E1-E6)
has the same form, in units of ``m_b l^2 / 2``:

.. math::
    L = a(q)\dot\theta^2 + b(q)\dot\theta\dot q + m(q)\dot q^2 - V(q),

    a = \beta_1 + c_2 q^2 + c_4 q^4,\quad b = \beta_3 + \beta_{12} q^2,\quad
    m = \beta_4 + \beta_{13} q^2,\quad V = \beta^2(\beta_5 q^2 + \beta_6 q^4),

    c_2 = \beta_2 - \beta_7 - \beta_9,\qquad c_4 = \beta_{10} - \beta_8 - \beta_{11}.

A variant only says which betas vanish (Table 1); :func:`effective` applies that
once, and everything downstream works on the generalized form. Lagrange's
equations give eq. (36) with a *symmetric* mass matrix (errata E5):

.. math::
    \begin{bmatrix} 2a & b \\ b & 2m \end{bmatrix}
    \begin{Bmatrix}\ddot\theta\\ \ddot q\end{Bmatrix} +
    \begin{Bmatrix} 2a'\dot\theta\dot q + b'\dot q^2 \\
                    m'\dot q^2 - a'\dot\theta^2 + V' \end{Bmatrix}
    = \begin{Bmatrix} 2T/(m_b l^2) \\ 0 \end{Bmatrix}.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from .._typing import FloatOrArray
from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..coefficients.betas import Coefficients, mode_coefficients
from .scales import Scales
from .variants import Variant, effective, variant

__all__ = [
    "CoefficientSource",
    "ConstantSpeedEquation",
    "HubBeamModel",
    "constant_speed_equation",
    "hub_beam_model",
    "rest_basis",
]


@dataclass(frozen=True)
class HubBeamModel:
    """The coupled (theta, q) system of eq. (36) for one variant and one mode.

    Time is in seconds, ``theta`` in rad, ``q`` = tip deflection / l. Forces are
    those of the Lagrangian in units of ``m_b l^2 / 2``; the torque enters as
    ``2 T / (m_b l^2)``. Build it with :func:`hub_beam_model`.

    Parameters
    ----------
    variant : Variant
        The axial-shortening model (row of Table 1).
    coefficients : Coefficients
        The *effective* coefficients: the variant's vanishing betas are already zero
        (:func:`effective`).
    beam : Blade
        Beam and hub properties (SI units).
    """

    variant: Variant
    coefficients: Coefficients  # effective: the variant's vanishing betas are zero
    beam: Blade

    @property
    def scales(self) -> Scales:
        """The mode's ``omega_n`` and the beam's length: ratios to rpm, Hz and metres."""
        return Scales(self.coefficients.omega_n, self.beam.length)

    # --- the generalized Lagrangian's functions of q -----------------------------
    @property
    def c2(self) -> float:
        """``beta_2 - beta_7 - beta_9``: the theta_dot^2 q^2 coefficient of L."""
        c = self.coefficients
        return c.beta2 - c.beta7 - c.beta9

    @property
    def c4(self) -> float:
        """``beta_10 - beta_8 - beta_11``: the theta_dot^2 q^4 coefficient of L."""
        c = self.coefficients
        return c.beta10 - c.beta8 - c.beta11

    def inertia_terms(self, q: FloatOrArray) -> tuple[FloatOrArray, ...]:
        """The inertia functions of the Lagrangian and their derivatives in ``q``.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate ``q`` = tip deflection / l (-); arrays broadcast.

        Returns
        -------
        tuple of float or ndarray
            ``(a, a', b, b', m, m')`` (units of ``m_b l^2 / 2``; primes are d/dq).
        """
        c = self.coefficients
        q2 = q * q
        a = c.beta1 + self.c2 * q2 + self.c4 * q2 * q2
        da = 2.0 * self.c2 * q + 4.0 * self.c4 * q2 * q
        b = c.beta3 + c.beta12 * q2
        db = 2.0 * c.beta12 * q
        m = c.beta4 + c.beta13 * q2
        dm = 2.0 * c.beta13 * q
        return a, da, b, db, m, dm

    def potential(self, q: FloatOrArray) -> FloatOrArray:
        """Elastic potential ``V(q) = beta^2 (beta_5 q^2 + beta_6 q^4)`` (eqs. 15, 24).

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate ``q`` = tip deflection / l (-); arrays broadcast.

        Returns
        -------
        float or ndarray
            ``V`` in units of ``m_b l^2 / 2`` times s^-2.
        """
        c = self.coefficients
        q2 = q * q
        return c.beta_squared * (c.beta5 * q2 + c.beta6 * q2 * q2)

    def potential_gradient(self, q: FloatOrArray) -> FloatOrArray:
        """``V'(q) = beta^2 (2 beta_5 q + 4 beta_6 q^3)``.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate ``q`` = tip deflection / l (-); arrays broadcast.

        Returns
        -------
        float or ndarray
            ``dV/dq`` in the units of :meth:`potential`.
        """
        c = self.coefficients
        return c.beta_squared * (2.0 * c.beta5 * q + 4.0 * c.beta6 * q**3)

    # --- eq. (36) ------------------------------------------------------------------
    def mass_matrix(self, q: float) -> np.ndarray:
        """The symmetric 2x2 mass matrix of eq. (36) at ``q`` (errata E5).

        Parameters
        ----------
        q : float
            Modal coordinate (-).

        Returns
        -------
        ndarray, shape (2, 2)
            ``[[2a, b], [b, 2m]]`` (units of ``m_b l^2 / 2``).
        """
        a, _, b, _, m, _ = self.inertia_terms(q)
        return np.array([[2.0 * a, b], [b, 2.0 * m]])

    def velocity_forces(self, q: float, q_dot: float, theta_dot: float) -> np.ndarray:
        """Gyroscopic and centrifugal terms of eq. (36): the vector beside M x''.

        Parameters
        ----------
        q : float
            Modal coordinate (-).
        q_dot : float
            Its rate (1/s).
        theta_dot : float
            Hub speed (rad/s).

        Returns
        -------
        ndarray, shape (2,)
            ``(2a' theta_dot q_dot + b' q_dot^2, m' q_dot^2 - a' theta_dot^2)`` (s^-2).
        """
        _, da, _, db, _, dm = self.inertia_terms(q)
        return np.array(
            [2.0 * da * theta_dot * q_dot + db * q_dot**2, dm * q_dot**2 - da * theta_dot**2]
        )

    def elastic_forces(self, q: float) -> np.ndarray:
        """``(0, V'(q))``: the bending stiffness forces of eq. (36).

        Parameters
        ----------
        q : float
            Modal coordinate (-).

        Returns
        -------
        ndarray, shape (2,)
            The theta and q rows (s^-2).
        """
        return np.array([0.0, self.potential_gradient(q)])

    def mass_definite_limit(self) -> float | None:
        """Smallest ``|q|`` at which the mass matrix of eq. (36) stops being positive definite.

        ``det M = 4 a m - b^2`` is a cubic in ``q^2``. For the shortening models the
        ``theta_dot^2 q^2`` terms enter ``a(q)`` with negative coefficients, so at large
        amplitude (PM mode 3: ``|q|`` about 0.27) the coupled system loses its kinetic
        energy's definiteness and eq. (36) is no longer solvable for the accelerations.

        Returns
        -------
        float or None
            The amplitude ``|q|`` (-), or ``None`` if the matrix stays definite.
        """
        c = self.coefficients
        a = np.array([c.beta1, self.c2, self.c4])  # in powers of s = q^2
        m = np.array([c.beta4, c.beta13])
        b = np.array([c.beta3, c.beta12])
        det = 4.0 * np.convolve(a, m)
        det[:3] -= np.convolve(b, b)
        roots = np.roots(det[::-1]) if np.any(det[1:]) else np.array([])
        real = [r.real for r in roots if abs(r.imag) <= 1e-12 * abs(r) and r.real > 0]
        return float(np.sqrt(min(real))) if real else None

    def torque_scale(self) -> float:
        """The factor of the torque in eq. (36).

        Returns
        -------
        float
            ``2 / (m_b l^2)`` (1/(kg m^2)).
        """
        return 2.0 / self.beam.inertia_scale

    def accelerations(
        self,
        q: FloatOrArray,
        q_dot: FloatOrArray,
        theta_dot: FloatOrArray,
        torque: FloatOrArray = 0.0,
    ) -> tuple[FloatOrArray, FloatOrArray]:
        """Solve eq. (36) for the accelerations.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).
        q_dot : float or ndarray
            Its rate (1/s).
        theta_dot : float or ndarray
            Hub speed (rad/s).
        torque : float or ndarray
            Hub torque ``T`` (N m).

        Returns
        -------
        tuple of float or ndarray
            ``(theta_ddot, q_ddot)`` (rad/s^2, 1/s^2).
        """
        a, da, b, db, m, dm = self.inertia_terms(q)
        r1 = self.torque_scale() * torque - (2.0 * da * theta_dot * q_dot + db * q_dot**2)
        r2 = -(dm * q_dot**2 - da * theta_dot**2 + self.potential_gradient(q))
        det = 4.0 * a * m - b * b
        return (2.0 * m * r1 - b * r2) / det, (2.0 * a * r2 - b * r1) / det

    def energy(self, q: FloatOrArray, q_dot: FloatOrArray, theta_dot: FloatOrArray) -> FloatOrArray:
        """Jacobi integral ``sum p x_dot - L``; conserved when the torque is zero.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).
        q_dot : float or ndarray
            Its rate (1/s).
        theta_dot : float or ndarray
            Hub speed (rad/s).

        Returns
        -------
        float or ndarray
            The energy (J).
        """
        a, _, b, _, m, _ = self.inertia_terms(q)
        half = 0.5 * self.beam.inertia_scale
        return half * (a * theta_dot**2 + b * theta_dot * q_dot + m * q_dot**2 + self.potential(q))

    def angular_momentum(
        self, q: FloatOrArray, q_dot: FloatOrArray, theta_dot: FloatOrArray
    ) -> FloatOrArray:
        """``p_theta = dL/d theta_dot``; conserved when the torque is zero.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).
        q_dot : float or ndarray
            Its rate (1/s).
        theta_dot : float or ndarray
            Hub speed (rad/s).

        Returns
        -------
        float or ndarray
            Angular momentum of hub and beam about the axis (kg m^2/s).
        """
        a, _, b, _, _, _ = self.inertia_terms(q)
        return 0.5 * self.beam.inertia_scale * (2.0 * a * theta_dot + b * q_dot)

    def constant_speed(self, speed_ratio: float = 0.0) -> ConstantSpeedEquation:
        """The reduced single-DOF equation (38) at a held hub speed.

        Parameters
        ----------
        speed_ratio : float
            ``Omega = theta_dot / omega_n`` (-).

        Returns
        -------
        ConstantSpeedEquation
            Eq. (38) with eq. (39)'s coefficients (eq. 37 corrected, errata E8).
        """
        c = self.coefficients
        return ConstantSpeedEquation(
            eps1=self.c2 / c.beta4,
            eps2=2.0 * self.c4 / c.beta4,
            eps3=c.beta13 / c.beta4,
            eps4=2.0 * c.beta6 / c.beta5,
            speed_ratio=float(speed_ratio),
        )


@dataclass(frozen=True)
class ConstantSpeedEquation:
    r"""Eq. (38): the beam at a held hub speed, in the time ``t* = omega_n t``.

    .. math:: (1 + \varepsilon_3 q^2) q'' + \varepsilon_3 q q'^2 + k_1 q + k_3 q^3 = f(t^*),

    with :math:`k_1 = 1 - \varepsilon_1\Omega^2`, :math:`k_3 = \varepsilon_4 - \varepsilon_2
    \Omega^2` (eq. 39). It is conservative with mass :math:`m(q) = 1 + \varepsilon_3 q^2`
    and potential :math:`V = k_1 q^2/2 + k_3 q^4/4`.

    Parameters
    ----------
    eps1 : float
        ``c_2 / beta_4``: centrifugal linear stiffening (-).
    eps2 : float
        ``2 c_4 / beta_4``: centrifugal cubic term (-).
    eps3 : float
        ``beta_13 / beta_4``: nonlinear inertia (-).
    eps4 : float
        ``2 beta_6 / beta_5``: nonlinear bending stiffness (-).
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).
    """

    eps1: float
    eps2: float
    eps3: float
    eps4: float
    speed_ratio: float

    @property
    def k1(self) -> float:
        """Linear stiffness ``1 - eps_1 Omega^2``; <= 0 means statically unstable."""
        return 1.0 - self.eps1 * self.speed_ratio**2

    @property
    def k3(self) -> float:
        """Cubic stiffness ``eps_4 - eps_2 Omega^2``."""
        return self.eps4 - self.eps2 * self.speed_ratio**2

    def at_speed(self, speed_ratio: float) -> ConstantSpeedEquation:
        """The same model at another speed ratio.

        Parameters
        ----------
        speed_ratio : float
            ``Omega = theta_dot / omega_n`` (-).

        Returns
        -------
        ConstantSpeedEquation
            A copy with the new speed.
        """
        return replace(self, speed_ratio=float(speed_ratio))

    def potential(self, q: FloatOrArray) -> FloatOrArray:
        """``V(q) = k_1 q^2/2 + k_3 q^4/4``.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).

        Returns
        -------
        float or ndarray
            The potential (dimensionless, time ``t* = omega_n t``).
        """
        return 0.5 * self.k1 * q**2 + 0.25 * self.k3 * q**4

    def mass(self, q: FloatOrArray) -> FloatOrArray:
        """``m(q) = 1 + eps_3 q^2``.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).

        Returns
        -------
        float or ndarray
            The position-dependent mass (-).
        """
        return 1.0 + self.eps3 * q**2

    def energy(self, q: FloatOrArray, q_dot: FloatOrArray) -> FloatOrArray:
        """``m(q) q'^2 / 2 + V(q)``: conserved without forcing and damping.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).
        q_dot : float or ndarray
            ``dq/dt*`` (-).

        Returns
        -------
        float or ndarray
            The energy (dimensionless).
        """
        return 0.5 * self.mass(q) * q_dot**2 + self.potential(q)

    def acceleration(
        self, q: FloatOrArray, q_dot: FloatOrArray, force: FloatOrArray = 0.0
    ) -> FloatOrArray:
        """``q''`` of eq. (38), or of eq. (40) with an external force.

        Parameters
        ----------
        q : float or ndarray
            Modal coordinate (-).
        q_dot : float or ndarray
            ``dq/dt*`` (-).
        force : float or ndarray
            External force ``f(t*)`` on the right of eq. (38) (dimensionless).

        Returns
        -------
        float or ndarray
            ``d^2q/dt*^2`` (-).
        """
        return (force - self.eps3 * q * q_dot**2 - self.k1 * q - self.k3 * q**3) / self.mass(q)


class CoefficientSource(Protocol):
    """Where a model's betas come from when the beam is not the uniform one.

    :class:`rotbeam.coefficients.basis.BladeBasis` is one: a blade's own modes,
    integrals weighted by ``m(x)`` and ``EI(x)``. ``reference_beam`` is the reference uniform
    beam whose ``m_b l^2`` and ``beta^2`` the betas are made dimensionless with.
    """

    @property
    def reference_beam(self) -> Blade: ...

    def coefficients(self, mode: int | str = 1) -> Coefficients:
        """beta_1 ... beta_13 of one mode.

        Parameters
        ----------
        mode : int or str
            Mode number (1-based) or the source's label for it.

        Returns
        -------
        Coefficients
            The mode's betas and frequency scales.
        """
        ...


def hub_beam_model(
    model: str | Variant = "PM", mode: int | str = 1, beam: Blade | CoefficientSource = TABLE2
) -> HubBeamModel:
    """The coupled model of eq. (36) for one variant and one mode.

    ``beam`` is the uniform beam (closed-form cantilever modes) or a
    :class:`CoefficientSource` such as a blade's modal basis (``mode`` may then be a
    label, "1st edge"); the model code is the same.

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"`` (Table 1).
    mode : int or str
        Mode index, >= 1 (clamped-free cantilever mode of the uniform beam), or a
        coefficient source's label.
    beam : Blade or CoefficientSource
        Beam and hub (default the paper's Table 2), or a coefficient source.

    Returns
    -------
    HubBeamModel
        The model with its effective coefficients (errata E1-E4 applied).

    Examples
    --------
    >>> m = hub_beam_model("PM", 1)
    >>> round(m.constant_speed(1.0).k1, 4)
    1.3897
    """
    var = variant(model)
    if isinstance(beam, Blade) and beam.is_uniform:  # the closed-form cantilever modes
        return HubBeamModel(var, effective(mode_coefficients(mode, beam), var), beam)
    source = rest_basis(beam, mode) if isinstance(beam, Blade) else beam
    return HubBeamModel(var, effective(source.coefficients(mode), var), source.reference_beam)


def rest_basis(blade: Blade, mode: int | str = 1) -> CoefficientSource:
    """A non-uniform blade's own modes at rest as its basis (the paper's choice of the
    nonrotating modes, from the finite elements instead of the closed form).

    Parameters
    ----------
    blade : Blade
        The description.
    mode : int or str
        The mode the basis must hold (a number: that many modes at least).

    Returns
    -------
    CoefficientSource
        :func:`rotbeam.blade_basis` at 0 rpm.
    """
    from ..coefficients.basis import blade_basis
    from ..modes.rotating import DEFAULT_MODES

    n = max(DEFAULT_MODES, mode if isinstance(mode, int) else 0)
    return blade_basis(blade, 0.0, n_modes=n)


def constant_speed_equation(
    model: str | Variant = "PM",
    mode: int | str = 1,
    speed_ratio: float = 0.0,
    beam: Blade | CoefficientSource = TABLE2,
) -> ConstantSpeedEquation:
    """Eq. (38) for one variant, mode and held hub speed.

    Shortcut for ``hub_beam_model(model, mode, beam).constant_speed(speed_ratio)``.

    Parameters
    ----------
    model : str or Variant
        ``"CM"``, ``"PM"``, ``"KM"`` or ``"KPM"``.
    mode : int
        Cantilever mode index, >= 1.
    speed_ratio : float
        ``Omega = theta_dot / omega_n`` (-).
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    ConstantSpeedEquation
        Eq. (38) with eq. (39)'s coefficients.
    """
    return hub_beam_model(model, mode, beam).constant_speed(speed_ratio)
