r"""The exact rod at a held rotor speed: assembled matrices, steady state and linear modes.

The rod is described in the rotating blade frame ``(E1, Ev, Ew)`` (blade axis, in the
plane of rotation -- positive in the lag direction --, out of it); the root sits at
``R_H E1`` and the blade axis leans out of the plane of rotation by the precone
``beta``, so the rotor axis is ``e_Z = sin(beta) E1 + cos(beta) Ew`` and the frame
turns with ``omega = -Omega e_Z`` (the blade moves towards ``-Ev``).

Positions are absolute nodal coordinates (:mod:`.kernels`), so in the rotating frame
the kinetic energy ``T = 1/2 int m |r_dot + omega x r|^2 ds`` is *quadratic with
constant coefficients*: the equations of motion are

.. math::
    M \ddot u + G \dot u - C (x_0 + u) + f(u) = f_{\rm ext},\qquad
    G = 2\int m S^T [\omega]_\times S,\quad C = \Omega^2 \int m S^T (I - e_Z e_Z^T) S,

with ``M`` the consistent mass (plus the bending rotary inertia of the sections,
``1/2 int r_dot'^T J r_dot'``, and the polar inertia of the torsion angle), ``x_0`` the
straight unstretched blade and ``f`` the elastic forces, the only nonlinear term.
Centrifugal stiffening, the in-plane ``-m Omega^2 v`` softening, precone and Coriolis
forces are all in ``C`` and ``G``; nothing is linearised. Two switches remove what the
blade's linear finite-element modes (and BModes) leave out, for validation only:
``coriolis=False`` drops ``G``; ``coning_load=False`` cancels the steady centrifugal load
normal to a preconed blade axis, so the straight blade stays an equilibrium.

The root is clamped: axis position, slope and torsion angle are held (the root strain
and twist rate are those of the first element's assumed strains, and stay free).
"""

from __future__ import annotations

import math

import numpy as np

from ... import status as STATUS
from .kernels import HALF_BAND, NDOF, assemble_internal, band_lu, band_matvec, band_solve
from .sections import RodSections

__all__ = ["Rod", "ROOT_FIXED", "lapack_band", "legendre_projection"]

ROOT_FIXED = (0, 1, 2, 3, 4, 5, 6, 7)
"""Clamped root coordinates: all eight. Holding the root node's ``u_1'`` and ``phi'`` does
not hold the root strain or twist rate, which are the assumed strains of the first
element (free); it removes the one zero-energy pattern the assumed strains would leave
(``u_1'`` or ``phi'`` equal at every node, with zero mean and moment in every element)."""
PROJECTION_DEGREE = 1
"""Degree of the assumed axial and torsional strains per element. The C1 Hermite axis
makes ``u_1'`` continuous: with degree 1 the two conditions per element (mean and first
moment of the projected strain) match the two coordinates per node, so a nearly
inextensible bent rod can have zero projected strain (no locking); degree 2 asks three
per element and locks mildly (the frequency then rises with ``EA``)."""
GYRO_TOLERANCE = 1e-9
"""Relative change of the frequency that ends the Rayleigh-functional iteration (its
round-off floor is about 3e-11: the stiffness spans the axial and the bending scales)."""
MAX_STATIC_ITERATIONS = 60
"""Newton cap of a static solve (it converges in 3-8 from the straight blade)."""


def lapack_band(band: np.ndarray) -> np.ndarray:
    """A band in the rod's row storage (``band[i, j - i + HALF_BAND]``) in LAPACK's
    diagonal storage (``ab[HALF_BAND + i - j, j]``), for :func:`scipy.linalg.solve_banded`.

    Parameters
    ----------
    band : ndarray
        ``(n, 2 HALF_BAND + 1)`` rows.

    Returns
    -------
    ndarray
        ``(2 HALF_BAND + 1, n)``.
    """
    n, width = band.shape
    ab = np.zeros((width, n), dtype=band.dtype)
    for c in range(width):  # column offset c - HALF_BAND = j - i
        off = c - HALF_BAND
        rows = np.arange(max(0, -off), min(n, n - off))
        ab[HALF_BAND - off, rows + off] = band[rows, c]
    return ab


def legendre_projection(xi: np.ndarray, w: np.ndarray, degree: int) -> np.ndarray:
    """``(point, point)`` matrix of the L2 projection on polynomials of ``degree``.

    Parameters
    ----------
    xi, w : ndarray
        Gauss points on [0, 1] and weights summing to 1.
    degree : int
        Highest polynomial degree kept.

    Returns
    -------
    ndarray
        ``P`` with ``(P @ f)`` the projected values of the point values ``f``.
    """
    x = 2.0 * xi - 1.0
    out = np.zeros((xi.size, xi.size))
    for k in range(degree + 1):
        pk = np.polynomial.legendre.Legendre.basis(k)(x)
        out += (2 * k + 1) * np.outer(pk, pk * w)
    return out


class Rod:
    """One blade on one mesh at one held rotor speed (module docstring).

    Parameters
    ----------
    sections : RodSections
        Section description.
    nodes : ndarray
        Node positions ``r/L`` (-), every station among them.
    rotor_speed : float
        Held ``Omega`` (rad/s), >= 0.
    coriolis : bool
        Keep the Coriolis forces (``G``).
    coning_load : bool
        Keep the steady centrifugal load normal to a preconed axis.
    gauss : int
        Gauss points per element.
    """

    def __init__(
        self,
        sections: RodSections,
        nodes: np.ndarray,
        rotor_speed: float,
        *,
        coriolis: bool = True,
        coning_load: bool = True,
        gauss: int = 6,
    ) -> None:
        self.sections = sec = sections
        self.nodes = z = np.asarray(nodes, dtype=float)
        self.rotor_speed = omega = float(rotor_speed)
        self.coriolis, self.coning_load = coriolis, coning_load
        L = sec.length
        self.n_elements = ne = z.size - 1
        self.size = n = NDOF * (ne + 1)
        self.lengths = np.diff(z) * L
        xg, wg = np.polynomial.legendre.leggauss(gauss)
        self.xi, self.w = 0.5 * (xg + 1.0), 0.5 * wg
        self.proj = legendre_projection(self.xi, self.w, PROJECTION_DEGREE)
        zg = z[:-1, None] + np.diff(z)[:, None] * self.xi[None, :]  # (element, point)
        self.zeta_gauss = zg
        self.theta0 = np.ascontiguousarray(sec.at(zg, "angle"))
        self.stiff = np.ascontiguousarray(sec.at(zg, "stiffness"))
        beta = sec.precone
        self.axis = np.array([math.sin(beta), 0.0, math.cos(beta)])  # e_Z in (E1, Ev, Ew)
        self.omega_vector = -omega * self.axis
        fixed = np.zeros(n, dtype=bool)
        fixed[list(ROOT_FIXED)] = True
        self.fixed = fixed
        self.mass, self.gyro, self.centrifugal = self._constant_matrices(zg)
        x0 = np.zeros(n)
        x0[0::NDOF] = sec.hub_radius + z * L
        x0[3::NDOF] = 1.0
        self.reference = x0
        load = np.empty(n)
        band_matvec(self.centrifugal, x0, load)
        if not coning_load:  # remove the steady load normal to the blade axis
            for k in (1, 2, 4, 5):
                load[k::NDOF] = 0.0
        load[fixed] = 0.0
        self.load = load
        self.massless = np.zeros(n, dtype=bool)
        self.massless[~fixed] = np.abs(self.mass[~fixed, HALF_BAND]) == 0.0

    # --- constant matrices ------------------------------------------------------------
    def _constant_matrices(self, zg: np.ndarray):
        from .kernels import dof_index, hermite

        sec, ne, n = self.sections, self.n_elements, self.size
        m = sec.at(zg, "mass_per_length")
        jf, je = sec.at(zg, "flap_inertia"), sec.at(zg, "edge_inertia")
        ti = sec.at(zg, "inertia_angle")
        width = 2 * HALF_BAND + 1
        mass, half_gyro, cent = (np.zeros((n, width)) for _ in range(3))
        wz = self.omega_vector
        skew = np.array([[0.0, -wz[2], wz[1]], [wz[2], 0.0, -wz[0]], [-wz[1], wz[0], 0.0]])
        proj = self.rotor_speed**2 * (np.eye(3) - np.outer(self.axis, self.axis))
        for el in range(ne):
            le = self.lengths[el]
            me = np.zeros((16, 16))
            be = np.zeros((16, 16))
            ce = np.zeros((16, 16))
            for g in range(self.xi.size):
                fn, fd, _ = hermite(self.xi[g], le)
                wl = self.w[g] * le
                s, c = math.sin(ti[el, g]), math.cos(ti[el, g])
                ef, ee = np.array([0.0, s, c]), np.array([0.0, c, -s])
                jmat = jf[el, g] * np.outer(ef, ef) + je[el, g] * np.outer(ee, ee)
                for a in range(4):
                    for b in range(4):
                        nn = wl * fn[a] * fn[b]
                        for k in range(3):
                            ia = dof_index(k, a)
                            for kk in range(3):
                                ib = dof_index(kk, b)
                                me[ia, ib] += wl * fd[a] * fd[b] * jmat[k, kk]
                                be[ia, ib] += nn * m[el, g] * skew[k, kk]
                                ce[ia, ib] += nn * m[el, g] * proj[k, kk]
                            me[ia, dof_index(k, b)] += nn * m[el, g]
                        me[dof_index(3, a), dof_index(3, b)] += nn * (jf[el, g] + je[el, g])
            base = NDOF * el
            for a in range(16):
                for b in range(16):
                    col = b - a + HALF_BAND
                    mass[base + a, col] += me[a, b]
                    half_gyro[base + a, col] += be[a, b]
                    cent[base + a, col] += ce[a, b]
        tip = NDOF * ne
        for k in range(3):
            for kk in range(3):
                col = kk - k + HALF_BAND
                mass[tip + k, col] += sec.tip_mass * (k == kk)
                half_gyro[tip + k, col] += sec.tip_mass * skew[k, kk]
                cent[tip + k, col] += sec.tip_mass * proj[k, kk]
        s, c = math.sin(sec.angle[-1]), math.cos(sec.angle[-1])
        ef, ee = np.array([0.0, s, c]), np.array([0.0, c, -s])
        jt = sec.tip_flap_inertia * np.outer(ef, ef) + sec.tip_edge_inertia * np.outer(ee, ee)
        for k in range(3):
            for kk in range(3):
                mass[tip + 3 + k, kk - k + HALF_BAND] += jt[k, kk]
        gyro = 2.0 * half_gyro if self.coriolis else np.zeros_like(half_gyro)
        for band in (mass, gyro, cent):
            self._clamp(band, 0.0)
        return mass, gyro, cent

    def _clamp(self, band: np.ndarray, diagonal: float) -> None:
        """Zero the rows and columns of the clamped coordinates (``diagonal`` on them)."""
        for i in np.flatnonzero(self.fixed):
            band[i, :] = 0.0
            for j in range(max(0, i - HALF_BAND), min(self.size, i + HALF_BAND + 1)):
                band[j, i - j + HALF_BAND] = 0.0
            band[i, HALF_BAND] = diagonal

    # --- forces --------------------------------------------------------------------
    def internal(self, u: np.ndarray, tangent: bool = False):
        """Elastic forces (and tangent band) at ``u``; returns ``(energy, f, band)``.

        Parameters
        ----------
        u : ndarray
            Coordinates (displacements from the straight unstretched blade).
        tangent : bool
            Also the tangent ``df/du`` (banded), else ``None``.

        Returns
        -------
        tuple
            Strain energy (J), force (N or N m per coordinate), band or ``None``.
        """
        f = np.empty(self.size)
        band = np.zeros((self.size, 2 * HALF_BAND + 1)) if tangent else np.zeros((1, 1))
        energy = assemble_internal(
            u,
            self.lengths,
            self.xi,
            self.w,
            self.theta0,
            self.stiff,
            self.proj,
            2 if tangent else 0,
            f,
            band,
        )
        f[self.fixed] = 0.0
        return energy, f, (band if tangent else None)

    def static_residual(self, u: np.ndarray) -> np.ndarray:
        """``f(u) - C (x_0 + u) + f_ext`` on the free coordinates (N)."""
        _, f, _ = self.internal(u)
        cu = np.empty(self.size)
        band_matvec(self.centrifugal, u, cu)
        r = f - cu - self.load
        r[self.fixed] = 0.0
        return r

    def stiffness_band(self, u: np.ndarray) -> np.ndarray:
        """Tangent ``df/du - C`` (banded), clamped coordinates on the identity."""
        _, _, band = self.internal(u, tangent=True)
        band = band - self.centrifugal
        self._clamp(band, 1.0)
        return band

    def static(
        self, u0: np.ndarray | None = None, *, hold: np.ndarray | None = None, tol: float = 1e-12
    ) -> tuple[np.ndarray, str, str]:
        """Steady state: ``f(u) - C (x_0 + u) = f_ext`` by Newton from ``u0``.

        Parameters
        ----------
        u0 : ndarray, optional
            Start (default the straight unstretched blade).
        hold : ndarray of bool, optional
            Coordinates kept at their ``u0`` values (the release shape's transverse
            deflection); the others are solved for.
        tol : float
            Convergence on the increment, relative to the blade length.

        Returns
        -------
        tuple
            ``(u, status, message)``; status ``"ok"`` or ``"not_converged"``.
        """
        u = np.zeros(self.size) if u0 is None else np.array(u0, dtype=float)
        held = self.fixed | (hold if hold is not None else False)
        scale = self.sections.length
        for it in range(MAX_STATIC_ITERATIONS):
            r = self.static_residual(u)
            r[held] = 0.0
            band = self.stiffness_band(u)
            for i in np.flatnonzero(held & ~self.fixed):
                band[i, :] = 0.0
                for j in range(max(0, i - HALF_BAND), min(self.size, i + HALF_BAND + 1)):
                    band[j, i - j + HALF_BAND] = 0.0
                band[i, HALF_BAND] = 1.0
            if not band_lu(band):
                return u, STATUS.FAILED, "singular tangent in the static solve"
            du = -r
            band_solve(band, du)
            u += du
            if np.max(np.abs(du)) <= tol * scale:
                return u, STATUS.OK, f"static: {it + 1} Newton iterations"
        return u, STATUS.NOT_CONVERGED, f"static: no convergence in {MAX_STATIC_ITERATIONS}"

    # --- dense forms for the linear analysis ----------------------------------------
    def free(self) -> np.ndarray:
        """Indices of the free coordinates."""
        return np.flatnonzero(~self.fixed)

    def dense(self, band: np.ndarray) -> np.ndarray:
        """A band as a dense matrix on the free coordinates."""
        n = self.size
        full = np.zeros((n, n))
        for i in range(n):
            lo, hi = max(0, i - HALF_BAND), min(n, i + HALF_BAND + 1)
            full[i, lo:hi] = band[i, lo - i + HALF_BAND : hi - i + HALF_BAND]
        idx = self.free()
        return full[np.ix_(idx, idx)]

    def linear_modes(self, u_static: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Undamped modes about the steady state (Coriolis left out, as in the blade's
        finite-element modes): ``omega^2`` (rad^2/s^2, ascending) and full-coordinate
        vectors ``(mode, coordinate)``, mass-normalised.

        Parameters
        ----------
        u_static : ndarray
            The steady state.
        count : int
            Lowest modes wanted.

        Returns
        -------
        tuple
            ``(omega2, vectors)``.
        """
        import scipy.linalg

        k = self.dense(self.stiffness_band(u_static))
        m = self.dense(self.mass)
        n = k.shape[0]
        count = min(count, n)
        mu, x = scipy.linalg.eigh(m, k, subset_by_index=[n - count, n - 1])
        lam, x = 1.0 / mu[::-1], x[:, ::-1]
        x = x / np.sqrt(np.sum(x * (m @ x), axis=0))
        full = np.zeros((count, self.size))
        full[:, self.free()] = x.T
        return lam, full

    def mode_near(
        self, u_static: np.ndarray, omega_guess: float, guess: np.ndarray, *, iterations: int = 30
    ) -> tuple[float, np.ndarray, str]:
        """The undamped linear mode nearest ``omega_guess`` about the steady state.

        Inverse iteration with the shift ``omega_guess^2`` from the vector ``guess``, on
        the banded matrices (Coriolis forces left out, as in the blade's linear modes).

        Parameters
        ----------
        u_static : ndarray
            The steady state.
        omega_guess : float
            Estimate of the frequency (rad/s), e.g. the blade's finite-element value.
        guess : ndarray
            Starting coordinates (e.g. that mode's shape).
        iterations : int
            Cap on the iterations (they converge in a few: the shift is within 1e-5 of
            the eigenvalue, far closer than to any other).

        Returns
        -------
        tuple
            ``(omega2, vector, status)``: the eigenvalue (rad^2/s^2), the mass-normalised
            coordinates and ``"ok"`` or ``"not_converged"``.
        """
        from scipy.linalg import solve_banded

        k = self.stiffness_band(u_static)
        m = self.mass
        # a shift a hair below the guess: never exactly singular when the guess is exact
        shifted = lapack_band(k - (1.0 - 1e-9) * omega_guess**2 * m)
        x = np.asarray(guess, dtype=float).copy()
        x[self.fixed] = 0.0
        lam_old = math.inf
        mx = np.empty(self.size)
        kx = np.empty(self.size)
        for _ in range(iterations):
            band_matvec(m, x, mx)
            try:
                y = solve_banded((HALF_BAND, HALF_BAND), shifted, mx, check_finite=False)
            except np.linalg.LinAlgError:
                return math.nan, x, STATUS.NOT_CONVERGED
            y[self.fixed] = 0.0
            band_matvec(m, y, mx)
            x = y / math.sqrt(float(y @ mx))
            band_matvec(k, x, kx)
            lam = float(x @ kx)
            if abs(lam - lam_old) <= 1e-13 * abs(lam):
                return lam, x, STATUS.OK
            lam_old = lam
        return lam, x, STATUS.NOT_CONVERGED

    def gyroscopic_frequency(
        self, u_static: np.ndarray, omega0: float, shape: np.ndarray, *, iterations: int = 40
    ) -> tuple[float, np.ndarray, str]:
        """The linear frequency with the Coriolis forces, by Rayleigh-functional iteration
        on ``(K - w^2 M + i w G) x = 0`` from the undamped mode ``(omega0, shape)``.

        ``K``, ``M`` symmetric and ``G`` skew make ``K - w^2 M + i w G`` Hermitian for real
        ``w``, so the Rayleigh functional ``x^H (K - w^2 M + i w G) x = 0`` has one positive
        root per ``x`` and the iteration converges fast (capped at ``iterations``).

        Parameters
        ----------
        u_static : ndarray
            The steady state.
        omega0 : float
            Undamped frequency of the mode (rad/s).
        shape : ndarray
            Its coordinates.
        iterations : int
            Cap on the iterations.

        Returns
        -------
        tuple
            ``(w, x, status)``: the frequency (rad/s), the complex mode (all coordinates)
            and ``"ok"`` or ``"not_converged"``.
        """
        from scipy.linalg import solve_banded

        k = self.stiffness_band(u_static)
        m, g = self.mass, self.gyro
        x = np.asarray(shape, dtype=complex).copy()
        w = omega0
        if not np.any(g):
            return w, x, STATUS.OK

        def apply(band: np.ndarray, z: np.ndarray) -> np.ndarray:
            re, im = np.empty(self.size), np.empty(self.size)
            band_matvec(band, np.ascontiguousarray(z.real), re)
            band_matvec(band, np.ascontiguousarray(z.imag), im)
            return re + 1j * im

        for _ in range(iterations):
            a = lapack_band(k - w * w * m) + 1j * w * lapack_band(g)
            try:
                y = solve_banded((HALF_BAND, HALF_BAND), a, apply(m, x), check_finite=False)
            except np.linalg.LinAlgError:  # w is an eigenvalue to round-off: converged
                return w, x, STATUS.OK
            y[self.fixed] = 0.0
            x = y / np.linalg.norm(y)
            mm = float(np.real(np.vdot(x, apply(m, x))))
            kk = float(np.real(np.vdot(x, apply(k, x))))
            gg = float(np.real(np.vdot(x, 1j * apply(g, x))))  # x^H (i G) x, real
            new = (gg + math.sqrt(gg * gg + 4.0 * mm * kk)) / (2.0 * mm)
            change, w = abs(new - w) / new, new
            if change <= GYRO_TOLERANCE:
                return w, x, STATUS.OK
        return w, x, STATUS.NOT_CONVERGED

    # --- bookkeeping ------------------------------------------------------------------
    @property
    def tip(self) -> int:
        """Index of the tip node's first coordinate."""
        return NDOF * self.n_elements
