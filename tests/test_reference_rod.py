"""The exact rod: strains, tangent, linear limit, convergence, integrator and release.

Physics pinned: the strains are the curvature and twist of the deformed axis's material
frame (against finite differences of the directors); the tangent is the derivative of
the forces; with the Coriolis forces and the coning load switched off -- what the
blade's linear finite-element modes leave out -- the rod's small-amplitude limit is those
modes (twist, pitch, precone, flap-edge coupling) to 1e-6; the uniform beam obeys
``omega_flap^2 - omega_edge^2 = Omega^2`` and converges to the continuum as ``h^4``; the
time integration of a tiny vibration, mapped back through the scheme's dispersion, is the
eigenvalue; the release is a static state under the mode's inertia load.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotbeam import TABLE2
from rotbeam.blade import load_blade
from rotbeam.modes.rotating import RPM
from rotbeam.reference.blade import BladeReferenceOptions, resolve_blade_mode
from rotbeam.reference.blade_options import default_axial_stiffness, rod_mesh
from rotbeam.reference.blade_point import linear_rod
from rotbeam.reference.rod import kernels
from rotbeam.reference.rod.integrate import continuous_frequency, discrete_frequency
from rotbeam.reference.rod.model import Rod
from rotbeam.reference.rod.release import free_vibration, release_state
from rotbeam.reference.rod.sections import rod_sections

NREL = "examples/nrel5mw_blade.toml"
FE_LIKE = BladeReferenceOptions(coriolis=False, coning_load=False)


@pytest.fixture(scope="module")
def nrel():
    return load_blade(NREL, warn=False)


def _frame(s, u, theta):
    """Tangent and material directors (flap, edge) of the axis ``E1 s + u(s)``."""
    e1 = np.array([1.0, 0.0, 0.0])
    h = 1e-5
    g = e1 + (u(s + h) - u(s - h)) / (2 * h)
    t = g / np.linalg.norm(g)

    def turned(a):  # the smallest rotation taking E1 to t, applied to a (a . E1 = 0)
        return a - (t @ a) / (1.0 + t[0]) * (e1 + t)

    th = theta(s)
    return (
        t,
        turned(np.array([0.0, math.sin(th), math.cos(th)])),
        turned(np.array([0.0, math.cos(th), -math.sin(th)])),
    )


def test_strains_are_the_material_frame_curvature_and_twist():
    def u(s):
        return np.array(
            [0.02 * math.sin(s) + 0.01 * s**2, 0.1 * math.sin(1.3 * s), 0.08 * math.cos(0.7 * s)]
        )

    def phi(s):
        return 0.05 * math.sin(2 * s)

    def theta(s):
        return 0.4 - 0.3 * s + phi(s)

    s0, h = 0.7, 1e-4
    up = (u(s0 + h) - u(s0 - h)) / (2 * h)
    upp = (u(s0 + h) - 2 * u(s0) + u(s0 - h)) / h**2
    x = np.array([*up, *upp, phi(s0), (phi(s0 + h) - phi(s0 - h)) / (2 * h)])
    e = np.empty(4)
    kernels.strains(x, 0.4 - 0.3 * s0, e)
    t, d_f, d_e = _frame(s0, u, theta)
    tp = (_frame(s0 + h, u, theta)[0] - _frame(s0 - h, u, theta)[0]) / (2 * h)
    dep = (_frame(s0 + h, u, theta)[2] - _frame(s0 - h, u, theta)[2]) / (2 * h)
    assert e[0] == pytest.approx(np.linalg.norm(np.array([1.0, 0, 0]) + up) - 1.0, rel=1e-12)
    assert e[2] == pytest.approx(tp @ d_f, rel=1e-6)  # flapwise curvature
    assert e[3] == pytest.approx(tp @ d_e, rel=1e-6)  # edgewise curvature
    # twist of the material frame beyond the reference pretwist (d theta_0 / ds = -0.3)
    assert e[1] == pytest.approx(-(dep @ d_f) - (-0.3), rel=1e-6)


def test_strain_jacobian_and_hessian_are_exact():
    rng = np.random.default_rng(1)
    x, th, h = 0.1 * rng.normal(size=8), 0.3, 1e-6
    e, jac = np.empty(4), np.empty((4, 8))
    kernels.strain_jacobian(x, th, e, jac)
    sigma = rng.normal(size=4)
    hess = np.empty((8, 8))
    kernels.weighted_hessian(x, th, sigma, hess)
    for k in range(8):
        xp, xm = x.copy(), x.copy()
        xp[k] += h
        xm[k] -= h
        ep, em, jp, jm = np.empty(4), np.empty(4), np.empty((4, 8)), np.empty((4, 8))
        kernels.strain_jacobian(xp, th, ep, jp)
        kernels.strain_jacobian(xm, th, em, jm)
        np.testing.assert_allclose(jac[:, k], (ep - em) / (2 * h), atol=1e-9)
        np.testing.assert_allclose(hess[:, k], sigma @ (jp - jm) / (2 * h), atol=1e-8)


def test_tangent_is_the_derivative_of_the_forces(nrel):
    blade = nrel.replace(pitch=10.0)
    rod = Rod(rod_sections(blade, axial_stiffness=1e12), rod_mesh(blade, 4), 12.1 * RPM)
    u = 1e-2 * np.random.default_rng(0).normal(size=rod.size)
    u[rod.fixed] = 0.0
    _, _, band = rod.internal(u, tangent=True)
    hb = kernels.HALF_BAND
    for j in (9, 14, 30, 77, rod.size - 3):
        up, um = u.copy(), u.copy()
        up[j] += 1e-7
        um[j] -= 1e-7
        fd = (rod.internal(up)[1] - rod.internal(um)[1]) / 2e-7
        col = np.zeros(rod.size)
        for i in range(max(0, j - hb), min(rod.size, j + hb + 1)):
            col[i] = band[i, j - i + hb]
        col[rod.fixed] = 0.0
        assert np.max(np.abs(fd - col)) < 1e-7 * np.max(np.abs(col))


@pytest.mark.parametrize("rpm", [0.0, 12.1])
@pytest.mark.parametrize("pitch", [0.0, 15.0])
def test_linear_limit_is_the_coupled_finite_element_modes(nrel, rpm, pitch):
    """Twist, pitch, precone and the flap-edge coupling: the rod without what the linear
    modes leave out (Coriolis forces, coning load) has their frequencies to 1e-6 (measured
    <= 4e-7 on NREL 5MW and IEA 15 MW, modes 1-4, 0 to twice rated speed)."""
    blade = nrel.replace(pitch=pitch)
    ea = default_axial_stiffness(blade, rpm, FE_LIKE)
    for label in ("1st flap", "1st edge", "2nd flap", "2nd edge"):
        _, _, fe = resolve_blade_mode(blade, label, rpm, discretisation=FE_LIKE.modes_mesh)
        i = fe.labels.index(label)
        main, fine, stiff = (
            linear_rod(blade, fe, i, rpm, k * ea, FE_LIKE, refine=r)
            for k, r in ((1, 1), (1, 2), (10, 1))
        )
        assert main.mac > 0.9999
        best = fine.omega * (1.0 + (stiff.omega / main.omega - 1.0) * 10.0 / 9.0)
        assert best / (2 * math.pi * fe.frequencies_hz[i]) == pytest.approx(1.0, abs=1e-6)


def test_coriolis_forces_of_a_preconed_blade_split_flap_and_edge(nrel):
    """With precone the flapwise velocity has a Coriolis force in the plane of rotation:
    the gyroscopic coupling pushes the first flap and edge frequencies apart (NREL 5MW,
    -2.5 deg, rated: -1.1e-4 and +1.7e-4); without precone it has no linear effect."""
    rpm = 12.1
    for blade, preconed in ((nrel, True), (nrel.replace(precone=0.0), False)):
        opts = BladeReferenceOptions(coning_load=False)
        ea = default_axial_stiffness(blade, rpm, opts)
        shifts = []
        for label in ("1st flap", "1st edge"):
            _, _, fe = resolve_blade_mode(blade, label, rpm)
            i = fe.labels.index(label)
            lin = linear_rod(blade, fe, i, rpm, ea, opts)
            shifts.append(lin.omega / (2 * math.pi * fe.frequencies_hz[i]) - 1.0)
        if preconed:
            assert 5e-5 < -shifts[0] < 5e-4 and 5e-5 < shifts[1] < 5e-4
        else:  # the main mesh's own error (1e-6) and the axial Coriolis coupling
            assert abs(shifts[0]) < 2e-6 and abs(shifts[1]) < 2e-6


def test_uniform_beam_flap_and_edge_obey_the_softening_identity():
    """``omega_flap^2 - omega_edge^2 = Omega^2`` (the in-plane ``-m Omega^2 v`` softening);
    from the rod's eigenvalues, to the rod's mesh accuracy."""
    blade = TABLE2
    rpm = 120.0
    ea = default_axial_stiffness(blade, rpm, FE_LIKE)
    w = []
    for label in ("1st flap", "1st edge"):
        _, _, fe = resolve_blade_mode(blade, label, rpm)
        w.append(linear_rod(blade, fe, fe.labels.index(label), rpm, ea, FE_LIKE).omega)
    assert (w[0] ** 2 - w[1] ** 2) / (rpm * RPM) ** 2 == pytest.approx(1.0, abs=1e-4)


def test_mesh_convergence_is_fourth_order():
    """Cubic Hermite elements with exact sections: the linear frequency's error falls as
    ``h^4`` (fitted slope) towards a mesh 16 times finer."""
    from rotbeam.modes.fem import Discretisation

    blade = TABLE2
    rpm = 120.0
    _, _, fe = resolve_blade_mode(blade, "2nd edge", rpm, discretisation=Discretisation(refine=64))
    i = fe.labels.index("2nd edge")
    ea = default_axial_stiffness(blade, rpm, FE_LIKE)

    def omega(elements: int) -> float:
        opts = BladeReferenceOptions(coriolis=False, coning_load=False, elements=elements)
        return linear_rod(blade, fe, i, rpm, ea, opts).omega

    n = np.array([4, 8, 16])
    w = [omega(int(k)) for k in n]
    exact = omega(128)
    err = np.abs(np.array(w) / exact - 1.0)
    slope = np.polyfit(np.log(n), np.log(err), 1)[0]
    assert slope == pytest.approx(-4.0, abs=0.3)


@pytest.mark.parametrize("rho", [0.5, 0.9, 1.0])
def test_dispersion_of_the_integrator(rho):
    """The scheme's discrete frequency: the trapezoidal rule's ``(2/dt) atan(w dt / 2)`` at
    ``rho = 1``, below the true one otherwise, and inverted exactly."""
    w, dt = 3.0, 0.02
    wd = discrete_frequency(w, dt, rho)
    if rho == 1.0:
        assert wd == pytest.approx(2.0 / dt * math.atan(w * dt / 2.0), rel=1e-12)
    assert wd < w
    assert continuous_frequency(wd, dt, rho) == pytest.approx(w, rel=1e-12)


def test_a_tiny_vibration_has_the_linear_frequency():
    """Integrated and timed at a tiny tip deflection, then mapped back through the
    scheme's dispersion: the eigenvalue of the same rod, to 1e-8 (Coriolis forces on)."""
    blade = TABLE2
    rpm = 120.0
    opts = BladeReferenceOptions(elements=6)
    _, _, fe = resolve_blade_mode(blade, "1st edge", rpm)
    lin = linear_rod(blade, fe, fe.labels.index("1st edge"), rpm, 1e7, opts)
    r = free_vibration(
        lin.rod,
        lin.static,
        lin.complex_mode,
        1e-6 * blade.length,
        omega_linear=lin.omega,
        periods=8.0,
        steps_per_period=100,
        rho=0.9,
        tol=1e-10,
    )
    assert r.status == "ok"
    assert r.frequency / lin.omega == pytest.approx(1.0, abs=1e-8)
    assert abs(r.measured / lin.omega - 1.0) > 1e-4  # the correction was needed


def test_release_is_static_under_the_mode_inertia_load(nrel):
    rpm = 12.1
    opts = BladeReferenceOptions()
    _, _, fe = resolve_blade_mode(nrel, "1st flap", rpm)
    lin = linear_rod(nrel, fe, fe.labels.index("1st flap"), rpm, 1e12, opts)
    tip = 0.1 * nrel.length
    u0, v0, status, _ = release_state(lin.rod, lin.static, lin.complex_mode, tip, omega=lin.omega)
    assert status == "ok"
    rod = lin.rod
    from rotbeam.reference.rod.release import tip_direction

    d, _ = tip_direction(rod, lin.complex_mode)
    assert d @ (u0 - lin.static)[rod.tip + 1 : rod.tip + 3] == pytest.approx(tip, rel=1e-12)
    r = rod.static_residual(u0)
    x = lin.complex_mode / complex(d @ lin.complex_mode[rod.tip + 1 : rod.tip + 3])
    load = np.empty(rod.size)
    kernels.band_matvec(rod.mass, np.ascontiguousarray(x.real), load)
    gim = np.empty(rod.size)
    kernels.band_matvec(rod.gyro, np.ascontiguousarray(x.imag), gim)
    load += gim / lin.omega
    lam = (r @ load) / (load @ load)
    assert np.max(np.abs(r - lam * load)) < 1e-7 * np.max(np.abs(r))  # the load's shape
    np.testing.assert_allclose(v0, -tip * lin.omega * x.imag * (~rod.fixed), atol=1e-12)


def test_the_fe_like_switches_do_not_matter_without_precone():
    blade = TABLE2
    rpm = 120.0
    _, _, fe = resolve_blade_mode(blade, "1st flap", rpm)
    i = fe.labels.index("1st flap")
    a = linear_rod(blade, fe, i, rpm, 1e7, FE_LIKE).omega
    b = linear_rod(blade, fe, i, rpm, 1e7, BladeReferenceOptions()).omega
    assert a == pytest.approx(b, rel=1e-9)
