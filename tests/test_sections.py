"""Coupled sections: bending, twist and stretch against exact solutions, identities and the
convergence order of each family.

The exact solutions integrate the beam equations as first-order systems (the matrix
exponential of a constant-coefficient system, exact to round-off), an independent
method from the finite elements.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from rotbeam.blade import Blade
from rotbeam.modes.fem import Discretisation, ModelOptions, assemble
from rotbeam.modes.mac import mac_matrix
from rotbeam.modes.rotating import RPM, BladeSolver, blade_modes
from rotbeam.modes.sections import second_moments

ONE = np.ones(2)
FINE = Discretisation(max_element=0.01)


def _uniform(**kw) -> Blade:
    base = dict(
        span=[0.0, 1.0],
        mass_per_length=35.75 * ONE,
        flap_stiffness=9.75e6 * ONE,
        edge_stiffness=4.0e8 * ONE,
        twist=0.0 * ONE,
        length=6.0,
        torsion_stiffness=9.88e5 * ONE,
        flap_inertia=2.0 * ONE,
        edge_inertia=6.64 * ONE,
    )
    base.update(kw)
    return Blade(**base)


def _roots(det, lo: float, hi: float, count: int, n: int = 4000) -> list[float]:
    grid = np.linspace(lo, hi, n)
    values = np.array([det(x) for x in grid])
    found = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        found.append(brentq(det, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14))
    return found[:count]


def _bending_torsion_exact(ei, gj, m, jp, e, length, count):
    """Cantilever, flap bending coupled to twist by a mass-centre offset ``e``:
    ``EI w'''' = omega^2 m (w + e phi)``, ``GJ phi'' = -omega^2 (J phi + m e w)``;
    clamped ``w = w' = phi = 0``, free ``w'' = w''' = phi' = 0``."""

    def det(omega: float) -> float:
        o2 = omega * omega
        a = np.zeros((6, 6))
        a[0, 1] = a[1, 2] = a[2, 3] = a[4, 5] = 1.0
        a[3, 0], a[3, 4] = o2 * m / ei, o2 * m * e / ei
        a[5, 4], a[5, 0] = -o2 * jp / gj, -o2 * m * e / gj
        t = scipy.linalg.expm(a * length)
        free = t[np.ix_([2, 3, 5], [2, 3, 5])]  # unknown w''(0), w'''(0), phi'(0)
        return float(np.linalg.det(free))

    return _roots(det, 1.0, 700.0, count)


def test_bending_torsion_coupling_against_the_exact_solution():
    """A uniform cantilever with its mass centre 0.18 m off the elastic axis (the wing of
    Banerjee's coupled bending-torsion dynamic-stiffness example: EI 9.75e6 N m^2,
    GJ 9.88e5 N m^2, 35.75 kg/m, 8.64 kg m, 6 m): the frequencies of the exact equations."""
    e = 0.18
    blade = _uniform(mass_centre_offset=e * ONE)
    exact = _bending_torsion_exact(9.75e6, 9.88e5, 35.75, 8.64, e, 6.0, 5)
    m = blade_modes(
        blade, 0.0, n_modes=8, discretisation=FINE, model=ModelOptions(rotary_inertia=False)
    )
    coupled = [m.frequency_squared[i] for i, l in enumerate(m.labels) if "edge" not in l]
    assert np.sqrt(coupled[:5]) == pytest.approx(exact, rel=1e-7)  # FE error at h = 0.01: 2.4e-8
    assert any("torsion" in label for label in m.labels)
    # without the offset the families separate and the coupling is gone
    plain = blade_modes(
        _uniform(mass_centre_offset=0.0 * ONE),
        0.0,
        n_modes=8,
        discretisation=FINE,
        model=ModelOptions(rotary_inertia=False, torsion=True),
    )
    assert np.all(np.max(plain.participation, axis=1) > 1 - 1e-12)
    assert np.min(np.max(m.participation, axis=1)) < 0.99


def test_stretch_coupled_by_the_tension_centre_against_the_exact_solution():
    """A uniform cantilever whose tension centre sits ``d`` from the shear centre along the
    chord: ``U = EA u'^2 + 2 EA d u' v'' + EI v''^2`` (halved); exact first-order system,
    clamped ``u = v = v' = 0``, free ``N = M = M' = 0``."""
    ea, ei, m, d, length = 5.0e7, 4.0e6, 20.0, 0.15, 8.0

    def det(omega: float) -> float:
        o2 = omega * omega
        # state (u, u', v, v', v'', v'''); v'''' = o2 m (v + d u') / (EI - EA d^2)
        a = np.zeros((6, 6))
        a[0, 1] = a[2, 3] = a[3, 4] = a[4, 5] = 1.0
        k = o2 * m / (ei - ea * d * d)
        a[5, 2], a[5, 1] = k, k * d
        a[1, 0], a[1, 5] = -o2 * m / ea, -d  # u'' = -o2 m u / EA - d v'''
        t = scipy.linalg.expm(a * length)
        y = t[:, [1, 4, 5]]  # unknown u'(0), v''(0), v'''(0)
        n = ea * (y[1] + d * y[4])
        mom = ei * y[4] + ea * d * y[1]
        # M' = EI v''' + EA d u''
        shear = ei * y[5] + ea * d * (a[1] @ y)
        return float(np.linalg.det(np.stack([n / ea, mom / ei, shear / ei])))

    exact = _roots(det, 1.0, 2000.0, 4)
    blade = Blade(
        span=[0.0, 1.0],
        mass_per_length=m * ONE,
        flap_stiffness=1e9 * ONE,
        edge_stiffness=ei * ONE,
        twist=0.0 * ONE,
        length=length,
        axial_stiffness=ea * ONE,
        tension_centre_offset=d * ONE,
    )
    modes = blade_modes(blade, 0.0, n_modes=6, discretisation=FINE)
    assert modes.matrices.axial and not modes.matrices.torsion  # automatic: coupled
    ours = [math.sqrt(x) for x, l in zip(modes.frequency_squared, modes.labels) if "flap" not in l]
    assert ours[:4] == pytest.approx(exact, rel=1e-7)  # FE error at h = 0.01: 2.6e-8


def test_tip_mass_beyond_the_tip_against_the_exact_solution():
    """A point mass ``a`` beyond the tip of a uniform cantilever, with its own inertia:
    ``EI w''' + omega^2 M (w + a w') = 0``, ``EI w'' = omega^2 [M a (w + a w') + J w']``."""
    ei, m, length, mass, a, j = 2.0e6, 15.0, 5.0, 30.0, 0.4, 2.5

    def det(omega: float) -> float:
        o2 = omega * omega
        g = np.zeros((4, 4))
        g[0, 1] = g[1, 2] = g[2, 3] = 1.0
        g[3, 0] = o2 * m / ei
        y = scipy.linalg.expm(g * length)[:, [2, 3]]
        tip = y[0] + a * y[1]
        shear = ei * y[3] + o2 * mass * tip
        moment = ei * y[2] - o2 * (mass * a * tip + j * y[1])
        return float(np.linalg.det(np.stack([shear / ei, moment / ei])))

    exact = _roots(det, 1.0, 3000.0, 4)
    blade = _uniform(
        mass_per_length=m * ONE,
        flap_stiffness=ei * ONE,
        length=length,
        tip_mass=mass,
        tip_axial_offset=a,
        tip_flap_inertia=j,
    )
    modes = blade_modes(
        blade, 0.0, n_modes=8, discretisation=FINE, model=ModelOptions(rotary_inertia=False)
    )
    flap = [math.sqrt(x) for x, l in zip(modes.frequency_squared, modes.labels) if "flap" in l]
    assert flap[:4] == pytest.approx(exact, rel=1e-7)  # FE error at h = 0.01: 4.3e-8


@pytest.mark.parametrize("lam", [2.0, 5.0])
def test_propeller_moment_identity(lam):
    """Uniform, untwisted, no offsets: the twist obeys ``-GJ phi'' + Omega^2 (J_e - J_f)
    phi = omega^2 J_p phi``, so every torsion mode's ``omega^2`` rises by exactly
    ``Omega^2 (J_e - J_f) / J_p`` from rest, whatever the hub radius; at rest they are the
    clamped-free shaft's ``((2n - 1) pi / 2L)^2 GJ / J_p``."""
    blade = _uniform(hub_radius=3.0)
    omega = lam * 2 * math.pi
    model = ModelOptions(torsion=True)

    def torsion(rpm: float) -> np.ndarray:
        m = blade_modes(blade, rpm, n_modes=10, discretisation=FINE, model=model)
        return np.array([x for x, l in zip(m.frequency_squared, m.labels) if "torsion" in l])

    rest, spun = torsion(0.0), torsion(omega / RPM)
    k = np.array([(2 * n - 1) * math.pi / (2 * 6.0) for n in range(1, 4)])
    assert rest[:3] == pytest.approx(k * k * 9.88e5 / 8.64, rel=1e-7)  # FE error, h = 0.01
    shift = omega**2 * (6.64 - 2.0) / 8.64
    np.testing.assert_allclose(spun - rest, shift, rtol=1e-9, atol=1e-9 * spun.max())


def _shifted(b: Blade, d: float) -> Blade:
    """The same physical blade with its reference axis drawn ``d`` metres along the chord
    (every offset grows by ``d``; the inertias move to the new axis, parallel axes)."""
    th = np.radians(b.twist + b.pitch)
    chord = np.stack([-np.sin(th), np.cos(th)], axis=-1)
    first = b.mass_per_length[:, None] * (-b.mass_centre_offset[:, None] * chord)
    sig = second_moments(b.flap_inertia, b.edge_inertia, np.radians(b.inertia_twist + b.pitch))
    r0 = d * chord
    sig = (
        sig
        - first[:, :, None] * r0[:, None, :]
        - r0[:, :, None] * first[:, None, :]
        + b.mass_per_length[:, None, None] * r0[:, :, None] * r0[:, None, :]
    )
    flap, edge, angle = [], [], []
    for a in sig:
        t = 0.5 * math.atan2(2 * a[0, 1], a[0, 0] - a[1, 1])
        n, c = np.array([math.cos(t), math.sin(t)]), np.array([-math.sin(t), math.cos(t)])
        flap.append(n @ a @ n)
        edge.append(c @ a @ c)
        angle.append(math.degrees(t) - b.pitch)
    return b.replace(
        mass_centre_offset=b.mass_centre_offset + d,
        shear_centre_offset=b.shear_centre_offset + d,
        tension_centre_offset=b.tension_centre_offset + d,
        flap_inertia=np.array(flap),
        edge_inertia=np.array(edge),
        inertia_twist=np.array(angle),
    )


OFFSET_BLADE = Blade(
    span=[0.0, 1.0],
    mass_per_length=100 * ONE,
    flap_stiffness=2e8 * ONE,
    edge_stiffness=1e9 * ONE,
    twist=8 * ONE,
    length=30.0,
    hub_radius=1.5,
    torsion_stiffness=5e7 * ONE,
    axial_stiffness=2e9 * ONE,
    flap_inertia=3 * ONE,
    edge_inertia=20 * ONE,
    inertia_twist=8 * ONE,
    mass_centre_offset=0.2 * ONE,
    shear_centre_offset=0.05 * ONE,
    tension_centre_offset=0.1 * ONE,
)


def test_the_reference_axis_is_bookkeeping():
    """Drawing the reference axis elsewhere on the chord changes no frequency when the
    sections twist about their shear centre (to round-off); BModes' convention (twist
    about the reference axis, mass-centre offset from it) changes them by 1.6 %."""
    moved = _shifted(OFFSET_BLADE, 0.1)
    for axis, bound in (("shear_centre", 1e-11), ("reference", None)):
        model = ModelOptions(torsion=True, axial=True, twist_axis=axis)
        a = blade_modes(OFFSET_BLADE, 0.0, n_modes=10, model=model).frequencies_hz
        b = blade_modes(moved, 0.0, n_modes=10, model=model).frequencies_hz
        change = np.max(np.abs(b / a - 1))
        if bound is None:
            assert change > 1e-2
        else:
            assert change < bound


def test_matrices_are_symmetric_and_modes_orthogonal():
    blade = OFFSET_BLADE.replace(
        precone=-4.0,
        pitch=6.0,
        tip_mass=40.0,
        tip_offset=0.1,
        tip_axial_offset=0.2,
        tip_flap_inertia=2.0,
        tip_edge_inertia=3.0,
        tip_torsion_inertia=1.0,
        tip_torsion_edge_product=0.3,
    )
    mat = assemble(blade, Discretisation(), ModelOptions(torsion=True, axial=True))
    for a in (mat.stiffness, mat.geometric, mat.softening, mat.mass):
        np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-9 * np.max(np.abs(a)))
    m = blade_modes(blade, 20.0, n_modes=10, model=ModelOptions(torsion=True, axial=True))
    np.testing.assert_allclose(mac_matrix(m.vectors, m.vectors, mat.mass), np.eye(10), atol=1e-10)
    np.testing.assert_allclose(m.participation.sum(axis=1), 1.0, rtol=1e-13)
    assert m.families == ("flap", "edge", "torsion", "axial")


def test_convergence_order_of_every_family():
    """Hermite cubics for bending and cubic Lagrange for twist and stretch: bending and
    coupled modes converge as h^4 (fitted log-log slope of successive refinements), twist
    and stretch on their own as h^6, on a tapered, twisted, spinning blade. Measured: the
    stretch-dominated mode coupled by the offsets reaches only h^3.3 on this strongly
    tapered blade (h^4 on a uniform one), asserted as such."""
    blade = Blade(
        span=[0.0, 0.3, 1.0],
        mass_per_length=[300.0, 180.0, 40.0],
        flap_stiffness=[4e9, 1e9, 2e7],
        edge_stiffness=[9e9, 3e9, 8e7],
        twist=[15.0, 6.0, 0.0],
        length=40.0,
        hub_radius=2.0,
        torsion_stiffness=[2e9, 8e8, 2e8],
        axial_stiffness=[8e9, 4e9, 1e9],
        flap_inertia=[8.0, 4.0, 1.5],
        edge_inertia=[60.0, 35.0, 15.0],
        inertia_twist=[15.0, 6.0, 0.0],
    )
    offsets = dict(
        mass_centre_offset=[0.1, 0.2, 0.15],
        shear_centre_offset=[0.0, 0.05, 0.08],
        tension_centre_offset=[0.05, 0.1, 0.1],
    )
    model = ModelOptions(torsion=True, axial=True)
    splits = np.array([6, 12, 24])  # elements per station interval

    def slopes(b: Blade) -> dict[str, float]:
        runs = [
            BladeSolver(b, Discretisation(max_element=1.0, refine=int(k)), model).modes(20.0, 14)
            for k in np.append(splits, 48)
        ]
        by_label = [dict(zip(r.labels, r.frequencies_hz)) for r in runs]
        out = {}
        for label in runs[-1].labels:
            if all(label in b for b in by_label):
                f = np.array([b[label] for b in by_label])
                change = np.abs(np.diff(f)) / f[-1]  # successive refinements: C h^p each
                out[label] = np.polyfit(np.log(1.0 / splits), np.log(change), 1)[0]
        return out

    coupled = slopes(blade.replace(**offsets))
    assert {"flap", "edge", "torsion", "axial"} <= {label.split()[1] for label in coupled}
    for label, slope in coupled.items():
        low = 3.0 if "axial" in label else 3.7
        assert low < slope < 4.5, (label, slope)
    for label, slope in slopes(blade).items():
        if "torsion" in label or "axial" in label:
            assert 5.3 < slope < 6.5, (label, slope)
        else:
            assert 3.7 < slope < 4.5, (label, slope)


def test_rotating_tip_mass_stiffens_as_the_exact_equation_says():
    """A uniform blade with a tip mass ``M`` at ``R + L``, flapping at rotor speed
    ``Omega``: ``EI w'''' - (N w')' = omega^2 m w`` with ``N = Omega^2 [m (R (L - x) +
    (L^2 - x^2) / 2) + M (R + L)]``; at the tip ``EI w'' = 0`` and
    ``EI w''' - N w' + omega^2 M w = 0``. Integrated by a high-order ODE solver (an
    independent method). The tip mass's pull stiffens every flap mode; BModes, which
    starts the tension from zero at the tip, leaves it out."""
    from scipy.integrate import solve_ivp

    ei, m, length, radius, mass = 2.0e6, 15.0, 10.0, 1.0, 40.0
    omega_rotor = 4.0  # rad/s

    def tension(x: float) -> float:
        return omega_rotor**2 * (
            m * (radius * (length - x) + 0.5 * (length**2 - x * x)) + mass * (radius + length)
        )

    def det(omega: float) -> float:
        def rhs(x, y):
            dn = -(omega_rotor**2) * m * (radius + x)
            return [
                y[1],
                y[2],
                y[3],
                (omega * omega * m * y[0] + dn * y[1] + tension(x) * y[2]) / ei,
            ]

        ends = []
        for start in ([0, 0, 1, 0], [0, 0, 0, 1]):
            sol = solve_ivp(rhs, (0, length), start, rtol=1e-12, atol=1e-14, method="DOP853")
            y = sol.y[:, -1]
            ends.append(
                [ei * y[2], ei * y[3] - tension(length) * y[1] + omega * omega * mass * y[0]]
            )
        return float(np.linalg.det(np.array(ends).T)) / ei**2

    exact = _roots(det, 1.0, 400.0, 3, n=200)
    blade = _uniform(
        mass_per_length=m * ONE,
        flap_stiffness=ei * ONE,
        length=length,
        hub_radius=radius,
        tip_mass=mass,
        flap_inertia=None,
        edge_inertia=None,
    )
    modes = blade_modes(blade, omega_rotor / RPM, n_modes=8, discretisation=FINE)
    flap = [math.sqrt(x) for x, l in zip(modes.frequency_squared, modes.labels) if "flap" in l]
    assert flap[:3] == pytest.approx(exact, rel=1e-7)  # FE error at h = 0.01
