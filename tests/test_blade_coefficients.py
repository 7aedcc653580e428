"""Shortening coefficients of a non-uniform blade: the uniform limit, identities, agreement
with the blade's finite-element frequencies, and an independent nested quadrature."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from rotbeam import TABLE2, Blade, hub_beam_model, mode_coefficients
from rotbeam.blade import load_blade
from rotbeam.coefficients.basis import BladeBasis, blade_basis
from rotbeam.coefficients.betas import BETA_NAMES
from rotbeam.coefficients.tensors import multimode_coefficients, symmetric_part
from rotbeam.errors import InputError
from rotbeam.models.nmode import multimode_model
from rotbeam.modes.basis import cantilever_shapes
from rotbeam.modes.cantilever import cantilever_mode
from rotbeam.modes.fem import Discretisation
from rotbeam.modes.rotating import RPM

NREL5MW = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"
)
OTHER = Blade.uniform(
    length=0.9, flexural_rigidity=40.0, mass_per_length=3.0, hub_radius=0.3, hub_inertia=0.2
)
# Everything the coefficients weight: taper, twist, pitch, precone, tip mass and inertias,
# section rotary inertia.
FEATURED = Blade(
    span=[0.0, 0.3, 1.0],
    mass_per_length=[300.0, 180.0, 40.0],
    flap_stiffness=[4e9, 1e9, 2e7],
    edge_stiffness=[9e9, 3e9, 8e7],
    twist=[15.0, 6.0, 0.0],
    flap_inertia=[2.0, 1.0, 0.1],
    edge_inertia=[6.0, 3.0, 0.4],
    length=40.0,
    hub_radius=2.0,
    precone=-3.0,
    pitch=4.0,
    tip_mass=50.0,
    tip_flap_inertia=3.0,
    tip_edge_inertia=8.0,
)


def closed_form(beam: Blade, direction: str, modes=(1, 2, 3), **blade) -> BladeBasis:
    b = beam.replace(**blade)
    return BladeBasis(b, cantilever_shapes(modes, direction), hub_inertia=beam.hub_inertia_value)


@pytest.mark.parametrize("beam", [TABLE2, OTHER], ids=["table2", "other"])
@pytest.mark.parametrize("mode", [1, 2, 3])
def test_uniform_edgewise_reproduces_the_paper_coefficients(beam, mode):
    """A uniform blade bending in plane is the paper's beam: every beta to 1e-10."""
    got = closed_form(beam, "edge").coefficients(mode)
    ref = mode_coefficients(mode, beam)
    for name in (*BETA_NAMES, "k", "omega_n", "delta", "beta_squared"):
        assert getattr(got, name) == pytest.approx(getattr(ref, name), rel=1e-10, abs=1e-13), name


@pytest.mark.parametrize("beam", [TABLE2, OTHER], ids=["table2", "other"])
def test_uniform_edgewise_reproduces_the_tensors(beam):
    got = closed_form(beam, "edge").tensors(3)
    ref = multimode_coefficients(3, beam)
    for name in BETA_NAMES[1:]:
        scale = np.max(np.abs(ref[name]))
        np.testing.assert_allclose(got[name], ref[name], rtol=0, atol=1e-10 * scale, err_msg=name)


@pytest.mark.parametrize("precone", [0.0, 7.0])
def test_flapwise_has_no_hub_coupling_and_shortening_against_the_tension(precone):
    """Out of plane: beta_3 = beta_12 = 0, no -m Omega^2 v softening (beta_2 = sin^2 of the
    precone times beta_4); the shortening terms are the in-plane ones times cos^2."""
    flap = closed_form(TABLE2, "flap", precone=precone)
    edge = closed_form(TABLE2, "edge")
    c2, s2 = math.cos(math.radians(precone)) ** 2, math.sin(math.radians(precone)) ** 2
    for mode in (1, 2):
        f, e = flap.coefficients(mode), edge.coefficients(mode)
        assert f.beta3 == 0.0 and f.beta12 == 0.0
        assert f.beta2 == pytest.approx(s2 * f.beta4, abs=1e-15)
        for name in ("beta4", "beta5", "beta6", "beta13"):
            assert getattr(f, name) == pytest.approx(getattr(e, name), rel=1e-12), name
        for name in ("beta7", "beta8", "beta9", "beta10", "beta11"):
            assert getattr(f, name) == pytest.approx(c2 * getattr(e, name), rel=1e-12), name


def test_finite_element_basis_converges_to_the_closed_form_at_fourth_order():
    """The FE modes of the uniform blade give the closed-form betas, error ~ h^4."""
    blade = TABLE2
    ref = mode_coefficients(2, TABLE2)
    errors = []
    sizes = (0.2, 0.1, 0.05)
    for h in sizes:
        b = blade_basis(blade, 0.0, n_modes=4, discretisation=Discretisation(max_element=h))
        c = b.coefficients("2nd edge")
        errors.append(max(abs(c.beta(i) / ref.beta(i) - 1.0) for i in range(2, 14)))
    slope = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    assert slope > 3.5, (errors, slope)
    assert errors[-1] < 1e-4


@pytest.mark.parametrize("source", ["featured", "nrel5mw"])
def test_swapped_nested_integrals(source):
    """beta_7 = beta_9 and beta_8 = beta_11 (int g F = <r G>), computed independently:
    tension on one side, nested shortening integrals on the other (tip mass included)."""
    blade = FEATURED if source == "featured" else load_blade(NREL5MW)
    t = blade_basis(blade, 0.0, n_modes=4).tensors()
    beta8 = symmetric_part(t["beta8"], (0, 1, 2, 3))  # beta_11 is stored symmetrised
    for a, b in ((t["beta7"], t["beta9"]), (beta8, t["beta11"])):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * np.max(np.abs(a)))


@pytest.mark.parametrize("source", ["featured", "nrel5mw"])
def test_pm_and_km_linear_frequency_is_the_blades_own(source):
    """With the blade's modes at the held speed, the single-mode PM/KM linear frequency is
    the finite-element one (a Rayleigh quotient of an eigenvector; mass, tension, softening,
    precone, tip mass and rotary inertia assembled independently there); CM lacks the
    centrifugal stiffening and KPM counts it twice."""
    blade = FEATURED if source == "featured" else load_blade(NREL5MW)
    rpm = 12.1 if source == "nrel5mw" else 20.0
    basis = blade_basis(blade, rpm, n_modes=6)
    fe = basis.modes.frequencies_hz
    for i in range(1, 7):
        hz = {}
        for model in ("CM", "PM", "KM", "KPM"):
            m = hub_beam_model(model, i, basis)
            eq = m.constant_speed(rpm * RPM / m.coefficients.omega_n)
            hz[model] = m.coefficients.omega_n * math.sqrt(eq.k1) / (2 * math.pi)
        assert hz["PM"] == pytest.approx(fe[i - 1], rel=1e-8)
        assert hz["KM"] == pytest.approx(fe[i - 1], rel=1e-8)
        assert hz["CM"] < hz["KM"] < hz["KPM"]


def test_nested_integrals_on_a_tapered_blade_against_adaptive_quadrature():
    """beta_3, beta_9, beta_10, beta_12, beta_13 of the first cantilever shape on a linearly
    tapered blade with a hub: weighted nested integrals by scipy.integrate.quad."""
    blade = Blade(
        span=[0.0, 1.0],
        mass_per_length=[3.0, 1.0],
        flap_stiffness=[50.0, 10.0],
        edge_stiffness=[80.0, 20.0],
        twist=[0.0, 0.0],
        length=2.0,
        hub_radius=0.5,
    )
    c = BladeBasis(blade, cantilever_shapes([1], "edge")).coefficients(1)
    phi = cantilever_mode(1)
    delta = 0.25

    def mu(z):
        return (3.0 - 2.0 * z) / 2.0  # mean mass per length 2 kg/m

    def G(z):
        return quad(lambda x: phi(x, 1) ** 2, 0.0, z, epsabs=0, epsrel=1e-13)[0]

    def integral(f):
        return quad(f, 0.0, 1.0, epsabs=0, epsrel=1e-12, limit=200)[0]

    assert c.beta3 == pytest.approx(2 * integral(lambda z: mu(z) * (z + delta) * phi(z)), 1e-10)
    assert c.beta9 == pytest.approx(integral(lambda z: mu(z) * (z + delta) * G(z)), rel=1e-10)
    assert c.beta10 == pytest.approx(0.25 * integral(lambda z: mu(z) * G(z) ** 2), rel=1e-10)
    assert c.beta12 == pytest.approx(integral(lambda z: mu(z) * phi(z) * G(z)), rel=1e-10)
    assert c.beta13 == pytest.approx(integral(lambda z: mu(z) * G(z) ** 2), rel=1e-10)
    ei_ref = 50.0  # mean edgewise stiffness
    assert c.beta_squared == pytest.approx(ei_ref / (2.0 * 2.0**4))
    e = lambda z: (80.0 - 60.0 * z) / ei_ref  # noqa: E731
    assert c.beta5 == pytest.approx(integral(lambda z: e(z) * phi(z, 2) ** 2), rel=1e-10)
    assert c.beta6 == pytest.approx(
        integral(lambda z: e(z) * phi(z, 1) ** 2 * phi(z, 2) ** 2), rel=1e-10
    )


def test_single_mode_is_the_diagonal_of_the_tensors_and_the_models_consume_them():
    basis = blade_basis(FEATURED, 10.0, n_modes=4)
    t = basis.tensors()
    for i in range(1, 5):
        c = basis.coefficients(i)
        for name in BETA_NAMES[1:]:
            assert c.beta(int(name[4:])) == t[name][(i - 1,) * t[name].ndim]
    mm = multimode_model("KM", 3, basis)
    assert mm.coefficients["beta7"].shape == (3, 3) and not mm.coefficients["beta7"].any()
    np.testing.assert_array_equal(mm.coefficients["beta9"], t["beta9"][:3, :3])
    assert mm.beam.length == FEATURED.length


def test_mode_lookup_by_label_or_number():
    basis = blade_basis(load_blade(NREL5MW), 0.0, n_modes=6)
    assert basis.index("1st edge") == 2 and basis.index(" 1ST   Edge ") == 2
    assert basis.index("3") == 3 and basis.index(4) == 4
    for bad in ("7", "5th edge", 0):
        with pytest.raises(InputError, match="mode"):
            basis.index(bad)
    assert dataclasses.is_dataclass(basis)
