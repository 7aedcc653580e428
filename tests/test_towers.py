"""Towers and roots: labels, supports (wires, springs, added mass, platforms), every root
condition, against exact solutions, identities and rigid-body limits."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from rotbeam import InputError
from rotbeam.blade import Blade, load_blade
from rotbeam.blade.support import Platform, SpanTable, TowerSupport, Wires
from rotbeam.modes.fem import Discretisation
from rotbeam.modes.rotating import RPM, blade_modes

DATA = Path(__file__).parent / "data" / "bmodes"
ONE = np.ones(2)
FINE = Discretisation(max_element=0.01)


def _tower(**kw) -> Blade:
    base = dict(
        span=[0.0, 1.0],
        mass_per_length=3000.0 * ONE,
        flap_stiffness=2.0e11 * ONE,
        edge_stiffness=2.0e11 * ONE,
        twist=0.0 * ONE,
        length=80.0,
        kind="tower",
    )
    base.update(kw)
    return Blade(**base)


def _cantilever(ei, m, length) -> np.ndarray:
    """Clamped-free beta_n L roots -> omega_n (rad/s) of a uniform beam."""
    k = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])
    return (k / length) ** 2 * math.sqrt(ei / m)


def test_tower_families_and_labels():
    t = load_blade(DATA / "Test03_tower.bmi", warn=False)
    m = blade_modes(t, n_modes=6)
    assert m.families == ("fore-aft", "side-side", "torsion")  # izx_tip couples the twist
    assert {"1st fore-aft", "1st side-side", "1st torsion"} <= set(m.labels)
    assert m.to_dict(shapes=False)["kind"] == "tower"
    with pytest.raises(InputError, match="rpm: a tower does not rotate"):
        blade_modes(t, 10.0)
    with pytest.raises(InputError, match="kind: a tower does not rotate or pitch"):
        t.replace(pitch=2.0)


def test_winkler_springs_and_added_mass_identities():
    """Springs k (N/m^2) along the whole tower add k/m to every bending omega^2; added mass
    m_a along it scales omega^2 by m/(m + m_a): the shapes do not change."""
    bare = blade_modes(_tower(), n_modes=6, discretisation=FINE)
    z = np.array([0.0, 80.0])
    k, ma = 4.0e5, 1500.0
    sprung = _tower(support=TowerSupport(springs=SpanTable(z, [k, k])))
    heavy = _tower(support=TowerSupport(added_mass=SpanTable(z, [ma, ma])))
    a = blade_modes(sprung, n_modes=6, discretisation=FINE).frequency_squared
    b = blade_modes(heavy, n_modes=6, discretisation=FINE).frequency_squared
    np.testing.assert_allclose(a, bare.frequency_squared + k / 3000.0, rtol=1e-9)  # round-off
    np.testing.assert_allclose(b, bare.frequency_squared * 3000.0 / 4500.0, rtol=1e-9)
    omega = _cantilever(2.0e11, 3000.0, 80.0)
    assert np.sqrt(bare.frequency_squared[::2][:3]) == pytest.approx(omega, rel=1e-7)  # h=0.01


def test_wire_spring_against_the_exact_solution():
    """Two wire sets at 40 % of the height: a lateral spring n k cos^2(angle) on the
    deflection there (a jump n k cos^2 w in the shear). Exact: the transfer matrix of the
    beam equation across both parts, free at the top."""
    ei, m, length = 2.0e11, 3000.0, 80.0
    wire = Wires(height=0.4 * length, count=3, stiffness=5.0e6, angle=30.0)
    k = wire.lateral_stiffness

    def det(omega: float) -> float:
        g = np.zeros((4, 4))
        g[0, 1] = g[1, 2] = g[2, 3] = 1.0
        g[3, 0] = omega * omega * m / ei
        lower, upper = (scipy.linalg.expm(g * length * f) for f in (0.4, 0.6))
        jump = np.eye(4)
        jump[3, 0] = -k / ei  # EI w'''' + k w delta = ...: EI w''' drops by k w
        y = upper @ jump @ lower
        return float(np.linalg.det(y[np.ix_([2, 3], [2, 3])]))

    grid = np.linspace(1.0, 400.0, 4000)
    values = np.array([det(x) for x in grid])
    exact = [
        brentq(det, grid[i], grid[i + 1], xtol=1e-13)
        for i in np.flatnonzero(values[:-1] * values[1:] < 0)
    ][:3]
    m_ = blade_modes(_tower(support=TowerSupport(wires=(wire,))), n_modes=6, discretisation=FINE)
    assert np.sqrt(m_.frequency_squared[::2][:3]) == pytest.approx(exact, rel=1e-7)  # h=0.01
    assert np.any(np.isclose(m_.matrices.nodes * length, wire.height, rtol=0, atol=1e-9))


def test_rigid_tower_on_a_platform_is_a_rigid_body():
    """A very stiff tower on a free root with a platform: its lowest modes are those of the
    rigid body (platform + tower + top mass) on the mooring and hydrostatic springs,
    computed here from the rigid-body kinematics alone: the transfer of the platform's
    matrices from its mass centre and reference point to the tower base, and the tower's
    and top mass's mass carried rigidly."""
    length, m, top = 60.0, 2000.0, 2.0e5
    mass = np.diag([5e6, 5e6, 5e6, 4e9, 4e9, 2e8])
    stiffness = np.diag([4e4, 4e4, 3e5, 2e9, 2e9, 1e8])
    added = np.zeros((6, 6))
    added[0, 0] = added[1, 1] = 3e6
    added[0, 4] = added[4, 0] = -2e7
    added[1, 3] = added[3, 1] = 2e7
    p = Platform(mass, -50.0, added, np.zeros((6, 6)), stiffness, -30.0)
    tower = _tower(
        mass_per_length=m * ONE,
        flap_stiffness=1e14 * ONE,
        edge_stiffness=1e14 * ONE,
        torsion_stiffness=1e14 * ONE,
        axial_stiffness=1e14 * ONE,
        flap_inertia=50.0 * ONE,
        edge_inertia=50.0 * ONE,
        length=length,
        root="free",
        tip_mass=top,
        tip_torsion_inertia=3e6,
        tip_flap_inertia=1e6,
        tip_edge_inertia=1e6,
        support=TowerSupport(platform=p),
    )
    ours = blade_modes(tower, n_modes=6).frequency_squared

    # rigid body about the base: a point at height z moves by T(z) q, q = (x, y, z, rx, ry, rz)
    m_rigid, k_rigid = p.base_matrices()
    zs, ws = np.polynomial.legendre.leggauss(20)
    zs, ws = 0.5 * length * (zs + 1), 0.5 * length * ws
    for z, w in zip(zs, ws):
        t = Platform.transfer(z)[:3]
        m_rigid += w * m * t.T @ t
    m_rigid[5, 5] += length * 100.0  # the sections' polar inertia (50 + 50 kg m)
    m_rigid[3, 3] += length * 50.0  # and their rotary inertia about the horizontal axes
    m_rigid[4, 4] += length * 50.0
    t = Platform.transfer(length)[:3]
    m_rigid += top * t.T @ t
    m_rigid[3:, 3:] += np.diag([1e6, 1e6, 3e6])
    exact = scipy.linalg.eigh(k_rigid, m_rigid, eigvals_only=True)
    # the tower's own flexibility (first bending omega^2 ~ 5e4 against ~0.5 here) and the
    # round-off of its stiffness (~1e13 against 4e4) bound the agreement near 1e-5
    assert ours == pytest.approx(np.sort(exact), rel=1e-4)


def test_pinned_root_rigid_flap_mode_is_the_rotor_speed():
    """Hinged at the rotation axis, a uniform blade flaps rigidly at exactly the rotor
    speed whatever its stiffness (``w = s`` solves ``EI w'''' - (N w')' = omega^2 m w``
    with ``omega = Omega``); in the plane that rigid mode has zero frequency."""
    for ei in (1e4, 1e6):
        b = Blade(
            span=[0.0, 1.0],
            mass_per_length=10.0 * ONE,
            flap_stiffness=ei * ONE,
            edge_stiffness=3 * ei * ONE,
            twist=0.0 * ONE,
            length=10.0,
            root="pinned",
        )
        for rpm in (30.0, 60.0):
            m = blade_modes(b, rpm, n_modes=4)
            f = dict(zip(m.labels, m.frequencies_hz * 2 * math.pi / (rpm * RPM)))
            assert f["1st flap"] == pytest.approx(1.0, rel=1e-8)  # round-off: 1.3e-9
            assert f["1st edge"] == pytest.approx(0.0, abs=1e-6) and m.status == "ok"


def test_pinned_string_limit():
    """A rotating pinned-free string (the bending stiffness negligible) flaps at
    ``Omega sqrt(k (2k - 1))``, the Legendre-polynomial solution (``EI / (m Omega^2 L^4)``
    = 1e-7 here, as in pyBmodes' cable example)."""
    b = Blade(
        span=[0.0, 1.0],
        mass_per_length=100.0 * ONE,
        flap_stiffness=1e3 * ONE,
        edge_stiffness=1e9 * ONE,
        twist=0.0 * ONE,
        length=31.623,
        root="pinned",
    )
    m = blade_modes(b, 10.0 / RPM, n_modes=6, discretisation=Discretisation(max_element=0.005))
    flap = [f * 2 * math.pi / 10.0 for f, l in zip(m.frequencies_hz, m.labels) if "flap" in l]
    assert flap[:3] == pytest.approx([math.sqrt(k * (2 * k - 1)) for k in (1, 2, 3)], rel=2e-4)


def test_free_root_has_rigid_body_modes():
    """Free-free: two rigid-body modes per plane at 0 Hz, then the free-free beam's
    ``(4.730041 / L)^2 sqrt(EI / m)``."""
    b = _tower(root="free")
    m = blade_modes(b, n_modes=6, discretisation=FINE)
    assert np.count_nonzero(m.frequency_squared == 0.0) == 4 and m.status == "ok"
    omega = (4.730040744862704 / 80.0) ** 2 * math.sqrt(2.0e11 / 3000.0)
    assert math.sqrt(m.frequency_squared[4]) == pytest.approx(omega, rel=1e-8)


def test_axial_torsion_root_on_a_foundation_matches_the_clamp_when_stiff():
    """``hub_conn`` 3 (stretch and twist fixed, lateral motion and rocking free) on a
    foundation matrix tends to the clamped tower as the foundation stiffens."""
    clamp = blade_modes(_tower(), n_modes=4).frequencies_hz
    soft, stiff = (
        _tower(
            root="axial_torsion",
            support=TowerSupport(
                platform=Platform(
                    np.zeros((6, 6)),
                    0.0,
                    np.zeros((6, 6)),
                    np.zeros((6, 6)),
                    np.diag([k, k, 0.0, 100 * k, 100 * k, 0.0]),
                    0.0,
                )
            ),
        )
        for k in (1e8, 1e14)
    )
    f_soft = blade_modes(soft, n_modes=4).frequencies_hz
    f_stiff = blade_modes(stiff, n_modes=4).frequencies_hz
    assert np.all(f_soft < clamp)
    assert f_stiff == pytest.approx(clamp, rel=1e-4)


def test_foundation_springs_against_the_exact_solution():
    """A uniform tower on a foundation matrix at its base (root ``axial_torsion``: lateral
    motion and rocking free, held by ``kx``, ``k_rock`` and their coupling ``kxr``):
    at the base ``EI w''' + kx w + kxr w' = 0`` and ``EI w'' = kxr w + k_rock w'``; free at
    the top. Exact transfer matrix, both directions alike."""
    ei, m, length = 5.0e11, 6000.0, 90.0
    kx, k_rock, kxr = 2.0e9, 2.0e11, -1.5e10
    mooring = np.zeros((6, 6))
    mooring[0, 0] = mooring[1, 1] = kx
    mooring[3, 3] = mooring[4, 4] = k_rock
    mooring[0, 4] = mooring[4, 0] = kxr  # surge-pitch
    mooring[1, 3] = mooring[3, 1] = -kxr  # sway-roll (roll = -v')
    support = TowerSupport(
        platform=Platform(np.zeros((6, 6)), 0.0, np.zeros((6, 6)), np.zeros((6, 6)), mooring, 0.0)
    )
    tower = _tower(
        mass_per_length=m * ONE,
        flap_stiffness=ei * ONE,
        edge_stiffness=ei * ONE,
        length=length,
        root="axial_torsion",
        support=support,
    )

    def det(omega: float) -> float:
        g = np.zeros((4, 4))
        g[0, 1] = g[1, 2] = g[2, 3] = 1.0
        g[3, 0] = omega * omega * m / ei
        # base state (w, w', w'', w''') from the two unknowns w(0), w'(0)
        base = np.array([[1.0, 0.0], [0.0, 1.0], [kxr / ei, k_rock / ei], [-kx / ei, -kxr / ei]])
        top = scipy.linalg.expm(g * length) @ base
        return float(np.linalg.det(top[2:]))

    grid = np.linspace(0.5, 200.0, 3000)
    values = np.array([det(x) for x in grid])
    exact = [
        brentq(det, grid[i], grid[i + 1], xtol=1e-13)
        for i in np.flatnonzero(values[:-1] * values[1:] < 0)
    ][:3]
    m_ = blade_modes(tower, n_modes=6, discretisation=FINE)
    assert np.sqrt(m_.frequency_squared[::2][:3]) == pytest.approx(exact, rel=1e-7)  # h = 0.01
    np.testing.assert_allclose(m_.frequency_squared[::2], m_.frequency_squared[1::2], rtol=1e-8)
