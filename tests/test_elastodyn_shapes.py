"""ElastoDyn mode shapes: ElastoDyn's own frequency sums, the fit, the pick, the files.

Physics pinned: the ``Coeff`` sums against closed forms (``phi = x^2`` on a uniform
rotating blade with hub radius and tip mass, a tower under gravity) and their order-2
convergence on the exact cantilever mode; ElastoDyn's sums over the finite-element
shape against the rotating beam's exact flapwise frequency, and the identity that
they have no in-plane softening; the whole chain on the uniform beam against the
closed-form cantilever modes, on towers against the static tip-load shape, and on the
NREL 5MW and IEA-15 decks against pyBmodes converged. Names by content: a blade whose
2nd flap is above its 1st edge, one whose edge is below its flap, and one where a
coupled mode sits between.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from rotbeam import InputError
from rotbeam.blade import Blade, load_blade
from rotbeam.blade.elastodyn_files import (
    SHAPE_NAMES,
    ElastoDynTemplate,
    blade_file_text,
    main_file_entries,
    tower_file_text,
    write_file,
)
from rotbeam.cli import cli
from rotbeam.modes.cantilever import cantilever_mode
from rotbeam.modes.continuum import rotating_cantilever_eigenvalues
from rotbeam.modes.elastodyn_modes import (
    ElastoDynOptions,
    elastodyn_practice,
    elastodyn_shapes,
)
from rotbeam.modes.mac import mac_matrix
from rotbeam.modes.polynomial import TARGETS, CoeffSums, ShapePolynomial, fit_polynomial
from rotbeam.modes.rotating import RPM, blade_modes

DATA = Path(__file__).parent / "data"
X2 = ShapePolynomial(np.array([1.0, 0.0, 0.0, 0.0, 0.0]))


def _decks() -> Path:
    pybmodes = pytest.importorskip("pybmodes")
    return Path(pybmodes.__file__).parent / "_examples"


def _nrel5mw_main() -> Path:
    return _decks() / "reference_decks/nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"


def _uniform(**kw) -> Blade:
    args = dict(
        span=[0.0, 1.0],
        mass_per_length=[50.0, 50.0],
        flap_stiffness=[2e7, 2e7],
        edge_stiffness=[2e7, 2e7],
        twist=[0.0, 0.0],
        length=30.0,
    )
    return Blade(**{**args, **kw})


def _tower(**kw) -> Blade:
    """A uniform cantilever tower (stiffer fore-aft than side-side), as a Blade."""
    return _uniform(
        mass_per_length=[100.0, 100.0],
        flap_stiffness=[3e10, 3e10],
        edge_stiffness=[2e10, 2e10],
        length=80.0,
        **kw,
    )


def _principal(w: np.ndarray, v: np.ndarray, theta: np.ndarray) -> tuple:
    """Rotor-plane (w, v) -> principal (flap, edge) displacements."""
    c, s = np.cos(theta), np.sin(theta)
    return w * c + v * s, v * c - w * s


def _order(errors: np.ndarray, n: np.ndarray) -> float:
    return -float(np.polyfit(np.log(n), np.log(errors), 1)[0])


# --- the polynomial and its fit ----------------------------------------------------------


def test_fit_recovers_a_polynomial_and_keeps_the_tip_at_one():
    x = np.linspace(0.0, 1.0, 201)
    c = np.array([0.4, 2.5, -6.0, 7.0, -2.9])  # sums to 1
    p, rms = fit_polynomial(x, ShapePolynomial(c)(x))
    np.testing.assert_allclose(p.coefficients, c, atol=1e-9)
    assert rms < 1e-12
    noisy, _ = fit_polynomial(x, np.sin(2.0 * x) / math.sin(2.0))  # no exact polynomial
    assert noisy.tip == pytest.approx(1.0, abs=1e-15)
    # derivatives are those of the polynomial (checked by differences)
    h = 1e-5
    for k in (1, 2):
        fd = (p(0.6 + h, k - 1) - p(0.6 - h, k - 1)) / (2 * h)
        assert float(p(0.6, k)) == pytest.approx(float(fd), rel=1e-7)
    with pytest.raises(InputError, match="samples"):
        fit_polynomial(x[:3], x[:3])


# --- ElastoDyn's Coeff sums ------------------------------------------------------------


def test_blade_sums_of_x_squared_match_the_closed_form_at_order_two():
    """phi = x^2 on a uniform blade, hub radius R, tip mass Mt, rotor speed Omega:
    K = 4 EI/L^3 + Omega^2 [m (R/3 + 4L/15) + 4 Mt (R + L)/(3L)], M = m L/5 + Mt.
    The centrifugal term checks ElastoDyn's lumping of the first moment (tip mass at
    TipRad); the midpoint sums converge as N^-2."""
    m, ei, L, R, mt, rpm = 50.0, 2e7, 30.0, 1.5, 120.0, 20.0
    blade = _uniform(hub_radius=R, tip_mass=mt)
    om = rpm * RPM
    k = 4 * ei / L**3 + om**2 * (m * (R / 3 + 4 * L / 15) + 4 * mt * (R + L) / (3 * L))
    exact = math.sqrt(k / (m * L / 5 + mt)) / (2 * math.pi)
    n = np.array([8, 16, 32, 64])
    f = np.array([CoeffSums.of(blade, rpm, nodes=int(i)).polynomial_frequency_hz(0, X2) for i in n])
    assert f[-1] == pytest.approx(exact, rel=2e-4)
    assert CoeffSums.of(blade, rpm, nodes=4000).polynomial_frequency_hz(0, X2) == pytest.approx(
        exact, rel=1e-7
    )
    assert _order(np.abs(f / exact - 1), n) == pytest.approx(2.0, abs=0.1)


def test_tower_sums_include_gravity_and_the_top_mass():
    """phi = x^2 on a uniform tower with top mass Mt: the axial term is
    -g (m/3 + 4 Mt/(3L)) (ElastoDyn's FreqTFA(:,2)); without gravity only EI."""
    m, ei, L, mt, g = 400.0, 3e10, 80.0, 2e5, 9.80665
    tower = _uniform(mass_per_length=[m, m], flap_stiffness=[ei, ei], length=L, tip_mass=mt)
    k = 4 * ei / L**3 - g * (m / 3 + 4 * mt / (3 * L))
    exact = math.sqrt(k / (m * L / 5 + mt)) / (2 * math.pi)
    sums = CoeffSums.of(tower, 0.0, kind="tower", nodes=4000)
    assert sums.polynomial_frequency_hz(0, X2) == pytest.approx(exact, rel=1e-7)
    bare = CoeffSums.of(tower, 0.0, kind="tower", nodes=4000, gravity=0.0)
    no_g = math.sqrt(4 * ei / L**3 / (m * L / 5 + mt)) / (2 * math.pi)
    assert bare.polynomial_frequency_hz(0, X2) == pytest.approx(no_g, rel=1e-7)


@pytest.mark.parametrize("index", [1, 2, 3])
def test_sums_are_exact_for_the_uniform_cantilever_modes(index):
    """An identity: ElastoDyn's midpoint sums give the exact k_n^2 sqrt(EI/(m L^4)) of a
    uniform cantilever's closed-form modes for any BldNodes. With a = cosh - s sinh and
    b = cos - s sin (s = sigma), phi = a - b and phi''/k^2 = a + b, so the sums' error is
    4 k^4 sum(a b), a sum of exponentials exp((+-1 +- i) k x) that cancels on any
    midpoint grid as its integral does."""
    blade = _uniform()
    phi = cantilever_mode(index)
    exact = phi.k**2 * math.sqrt(2e7 / (50.0 * 30.0**4)) / (2 * math.pi)
    for n in (3, 17, 50):
        s = CoeffSums.of(blade, 0.0, nodes=n)
        f = s.frequency_hz(0, phi(s.x), phi(s.x, 1), phi(s.x, 2))
        assert f == pytest.approx(exact, rel=1e-12)


def test_sums_of_a_tapered_blade_converge_to_the_fe_frequency():
    """Flap modes of a tapered blade with tip mass (no precone): ElastoDyn's sums over the
    finite-element shape tend to its finite-element frequency as N^-2 (the FE frequency
    is that shape's exact Rayleigh quotient); the edge mode's tend to a value 0.45 %
    above it, the in-plane softening the sums lack."""
    blade = Blade(
        span=[0.0, 0.3, 1.0],
        mass_per_length=[300.0, 180.0, 40.0],
        flap_stiffness=[4e9, 1e9, 2e7],
        edge_stiffness=[9e9, 3e9, 8e7],
        twist=[0.0, 0.0, 0.0],
        length=40.0,
        hub_radius=2.0,
        tip_mass=30.0,
    )
    n = np.array([200, 400, 800])
    ratios = []
    for i in n:
        r = elastodyn_shapes(blade, 15.0, options=ElastoDynOptions(nodes=int(i)))
        ratios.append([m.shape_rayleigh_frequency_hz / m.frequency_hz - 1 for m in r.modes])
    ratios = np.array(ratios)
    for k in (0, 1):  # the flap modes
        assert abs(ratios[-1, k]) < 2e-6  # measured 4e-7 and 1.1e-6 at N = 800
        assert _order(np.abs(ratios[:, k]), n) == pytest.approx(2.0, abs=0.05)
    assert ratios[-1, 2] == pytest.approx(0.00445, abs=2e-5)
    assert np.ptp(ratios[:, 2]) < 1e-5


def test_sums_of_the_fe_shape_give_the_flapwise_frequency_and_no_softening():
    """A uniform rotating blade (EI flap = edge, no precone or tip mass): ElastoDyn's sums
    over the finite-element flap shape give the exact rotating-beam flapwise frequency
    (Chebyshev collocation); over the edge shape they give the same, because ElastoDyn's
    Coeff has no in-plane softening: f_sums^2 = f_edge^2 + (Omega/2 pi)^2."""
    blade = _uniform(hub_radius=3.0)
    rpm = 40.0
    r = elastodyn_shapes(blade, rpm, options=ElastoDynOptions(nodes=4000))
    assert r.status == "ok", r.message
    beta = math.sqrt(2e7 / (50.0 * 30.0**4))
    exact = rotating_cantilever_eigenvalues(rpm * RPM / beta, 3.0 / 30.0, inplane=False)
    f_flap = float(exact.mu[0]) * beta / (2 * math.pi)
    flap1, _, edge1 = r.modes
    assert flap1.frequency_hz == pytest.approx(f_flap, rel=1e-6)
    assert flap1.shape_rayleigh_frequency_hz == pytest.approx(f_flap, rel=1e-6)
    spin = rpm * RPM / (2 * math.pi)
    assert edge1.frequency_hz**2 + spin**2 == pytest.approx(f_flap**2, rel=1e-6)
    assert edge1.shape_rayleigh_frequency_hz == pytest.approx(f_flap, rel=1e-6)


def test_ritz_polynomials_are_stationary():
    """Rayleigh-Ritz on x^2..x^6: each Ritz polynomial's own sums give its Ritz frequency,
    and the first is no higher than any other polynomial's (here the least-squares fit)."""
    blade = load_blade(_nrel5mw_main(), warn=False)
    pure, _ = elastodyn_practice(blade)
    sums = CoeffSums.of(pure, 12.1, nodes=17)
    freqs, polys = sums.ritz(0)
    for f, p in zip(freqs[:3], polys[:3]):
        assert sums.polynomial_frequency_hz(0, p) == pytest.approx(f, rel=1e-9)
    ls = elastodyn_shapes(blade, 12.1, options=ElastoDynOptions(nodes=17)).modes[0]
    assert freqs[0] <= ls.rayleigh_frequency_hz


# OpenFAST's regression tests (r-test),
# glue-codes/openfast/5MW_Baseline/NRELOffshrBsline5MW_Blade.dat:
# name -> (rank among the family's Ritz polynomials, coefficients of x^2..x^6)
PUBLISHED_NREL5MW = {
    "BldFl1Sh": (0, [0.0622, 1.7254, -3.2452, 4.7131, -2.2555]),
    "BldFl2Sh": (1, [-0.5809, 1.2067, -15.5349, 29.7347, -13.8255]),
    "BldEdgSh": (0, [0.3627, 2.5337, -3.5772, 2.376, -0.6952]),
}


def test_published_nrel5mw_shapes_are_the_ritz_polynomials():
    """The NREL 5MW reference blade's published ElastoDyn shapes are, to their printed
    four decimals, the Rayleigh-Ritz polynomials of ElastoDyn's own sums at 12.1 rpm
    (mass adjusted by AdjBlMs, sums converged): ElastoDyn's frequency of each published
    polynomial equals the Ritz frequency to 3e-5, and the shapes agree to 4e-3. An
    independent check of the sums, the tip mass and centrifugal terms and the Ritz
    solve against published data."""
    blade, _ = elastodyn_practice(load_blade(_nrel5mw_main(), warn=False))
    sums = CoeffSums.of(blade, 12.1, nodes=1000)
    x = np.linspace(0.0, 1.0, 501)
    for name, (rank, coefficients) in PUBLISHED_NREL5MW.items():
        component = 1 if name == "BldEdgSh" else 0
        published = ShapePolynomial(np.array(coefficients))
        freqs, polys = sums.ritz(component)
        assert sums.polynomial_frequency_hz(component, published) == pytest.approx(
            freqs[rank], rel=3e-5
        ), name
        assert np.max(np.abs(polys[rank](x) - published(x))) < 4e-3, name


# --- the whole chain against independent shapes ----------------------------------------


@pytest.mark.parametrize("fit", ["least_squares", "ritz"])
def test_uniform_beam_shapes_are_the_closed_form_cantilever_modes(fit):
    """The non-rotating uniform beam: BldFl1Sh and BldEdgSh are cantilever mode 1, BldFl2Sh
    mode 2 (closed form), to the sextic's own error; ElastoDyn's frequency of each is the
    exact k_n^2 to that error too."""
    blade = _uniform(edge_stiffness=[5e7, 5e7])
    r = elastodyn_shapes(blade, 0.0, options=ElastoDynOptions(fit=fit, nodes=2000))
    assert r.status == "ok" and not r.warnings
    x = np.linspace(0.0, 1.0, 501)
    for m, index, ei, tol in zip(r.modes, (1, 2, 1), (2e7, 2e7, 5e7), (1e-5, 1e-3, 1e-5)):
        mode = cantilever_mode(index)
        assert np.max(np.abs(m.polynomial(x) - mode(x))) < tol, m.target.name
        exact = mode.k**2 * math.sqrt(ei / (50.0 * 30.0**4)) / (2 * math.pi)
        assert m.rayleigh_frequency_hz == pytest.approx(exact, rel=1e-4)


def test_tower_first_mode_tends_to_the_static_tip_load_shape():
    """A uniform cantilever tower (a Blade until towers have their own description): as
    the top mass grows, the 1st fore-aft and side-side modes tend to the deflection under
    a tip load, (3x^2 - x^3)/2, the error falling as the mass ratio."""
    x = np.linspace(0.0, 1.0, 501)
    static = (3 * x**2 - x**3) / 2
    errors = []
    for ratio in (10.0, 30.0):
        tower = _tower(tip_mass=ratio * 100.0 * 80.0)
        r = elastodyn_shapes(tower, 0.0, kind="tower")
        assert r.status == "ok", r.message
        assert [m.target.name for m in r.modes] == list(SHAPE_NAMES["tower"])
        assert [m.target.label for m in r.modes][::2] == ["1st fore-aft", "1st side-side"]
        fa1, fa2, ss1, ss2 = r.modes
        assert fa1.frequency_hz > ss1.frequency_hz  # the stiffer direction
        assert fa2.frequency_hz > 10 * fa1.frequency_hz
        errors.append(max(np.max(np.abs(m.polynomial(x) - static)) for m in (fa1, ss1)))
        # gravity lowers ElastoDyn's frequency below the gravity-free finite elements
        assert fa1.shape_rayleigh_frequency_hz < fa1.frequency_hz
    assert errors[0] < 1e-3 and errors[1] < errors[0] / 2.5
    with pytest.raises(InputError, match="rpm: a tower does not rotate"):
        elastodyn_shapes(tower, 5.0, kind="tower")


def _peer_cases():
    return [
        (name, i)
        for name, deck in json.loads((DATA / "pybmodes_reference.json").read_text())[
            "decks"
        ].items()
        for i in range(len(deck["cases"]))
    ]


@pytest.mark.parametrize("name, i", _peer_cases())
def test_shapes_agree_with_pybmodes_converged(name, i):
    """The blade as given (twist kept), without precone (pyBmodes has none): each picked
    mode's principal component agrees with pyBmodes converged to 5e-5, and the polynomial
    with both to the fit's own error (measured at most 6.7e-3, the NREL 5MW 2nd flap)."""
    ref = json.loads((DATA / "pybmodes_reference.json").read_text())["decks"][name]
    case = ref["cases"][i]
    root = _decks() / "sample_inputs/reference_turbines"
    blade = load_blade(root / ref["deck"], warn=False).replace(precone=0.0)
    r = elastodyn_shapes(blade, case["rpm"], options=ElastoDynOptions(practice="as_given"))
    assert r.status == "ok", r.message
    for m in r.modes:
        assert case["labels"][m.mode] == m.target.label
        shape = case["shapes"][m.mode]
        s = np.array(shape["span"])
        th = np.radians(blade.at(s, "twist") + blade.pitch)
        w, v = np.array(shape["flap"]), np.array(shape["lag"])
        peer = _principal(w, v, th)[m.target.component]
        peer = peer / peer[-1]
        ours = _principal(*r.fe.shape(s)[m.mode], th)[m.target.component]
        assert np.max(np.abs(ours / ours[-1] - peer)) < 5e-5
        assert np.max(np.abs(m.polynomial(s) - peer)) < 7e-3
        assert m.fit_rms < 5e-3


# --- names by content, never by order ------------------------------------------------


def test_nrel5mw_second_flap_above_first_edge():
    """The NREL 5MW blade at 12.1 rpm: 1st flap, 1st edge, 2nd flap in frequency order;
    the names follow the content. The least-squares sextic of the 2nd flap moves
    ElastoDyn's frequency by several percent (a warning); the Ritz polynomial by less."""
    blade = load_blade(_nrel5mw_main(), warn=False)
    r = elastodyn_shapes(blade, 12.1, options=ElastoDynOptions(nodes=17))
    assert r.status == "ok"
    by_name = {m.target.name: m for m in r.modes}
    assert [by_name[n].mode for n in ("BldFl1Sh", "BldEdgSh", "BldFl2Sh")] == [0, 1, 2]
    assert by_name["BldEdgSh"].frequency_hz < by_name["BldFl2Sh"].frequency_hz
    assert {d.name for d in r.dropped} >= {"twist"}
    assert by_name["BldFl2Sh"].shift > 0.03  # measured +5.9 % with ElastoDyn's 17 nodes
    assert len(r.warnings) == 1 and r.warnings[0].startswith("BldFl2Sh (2nd flap)")
    ritz = elastodyn_shapes(blade, 12.1, options=ElastoDynOptions(nodes=17, fit="ritz"))
    assert abs(ritz.modes[1].shift) < by_name["BldFl2Sh"].shift / 3  # measured +1.2 %
    # shapes, not coefficients: the two fits differ by tens in a coefficient, not in shape
    x = np.linspace(0, 1, 201)
    a, b = by_name["BldFl2Sh"].polynomial, ritz.modes[1].polynomial
    assert np.max(np.abs(a.coefficients - b.coefficients)) > 10
    assert mac_matrix(a(x), b(x))[0, 0] > 0.999


def test_edge_below_flap():
    """Edge stiffness below flap: the 1st edge mode is the lowest, still BldEdgSh."""
    r = elastodyn_shapes(_uniform(edge_stiffness=[6e6, 6e6]), 10.0)
    assert [m.mode for m in r.modes] == [1, 3, 0]  # 1st edge, 1st flap, 2nd edge, 2nd flap
    assert all(m.reference_mac == pytest.approx(1.0, abs=1e-9) for m in r.modes)


def test_a_coupled_mode_between_is_named_by_content():
    """A twisted blade as given, its 1st edge near its 2nd flap: the pair veers into two
    half-and-half modes (flap share 0.51 and 0.64) below the 2nd edge mode. Counting
    flap-dominant modes would call them 2nd and 3rd flap and take the 2nd edge mode for
    BldEdgSh. The MACs with the pure (untwisted) shapes are energy shares (they sum to
    1); the names go to the largest total, and the coupling is a warning."""
    blade = _uniform(
        mass_per_length=[100.0, 100.0],
        flap_stiffness=[1e7, 1e7],
        edge_stiffness=[3.8e8, 3.8e8],
        twist=[40.0, 0.0],
        length=20.0,
    )
    fe = blade_modes(blade, 0.0, n_modes=12)
    assert fe.labels[:3] == ("1st flap", "2nd flap", "3rd flap")  # by energy, in order
    edge_by_order = fe.labels.index("1st edge")
    r = elastodyn_shapes(blade, 0.0, options=ElastoDynOptions(practice="as_given"))
    assert r.status == "ok", r.message
    names = {m.target.name: m for m in r.modes}
    assert (names["BldFl1Sh"].mode, names["BldFl2Sh"].mode, names["BldEdgSh"].mode) == (0, 2, 1)
    assert edge_by_order > 2 and names["BldEdgSh"].reference_mac < 0.5
    assert any(w.startswith("BldEdgSh (1st edge): finite-element mode 2") for w in r.warnings)
    pure = blade_modes(elastodyn_practice(blade)[0], 0.0, n_modes=12)
    x = np.linspace(0, 1, 401)
    theta = np.radians(blade.at(x, "twist"))
    w, v = fe.shape(x)[:, 0], fe.shape(x)[:, 1]
    principal = np.concatenate(_principal(w, v, theta), axis=1)
    macs = mac_matrix(principal[:6], pure.shape(x).reshape(12, -1))
    np.testing.assert_allclose(macs.sum(axis=1), 1.0, atol=5e-3)


def test_too_few_modes_is_a_status_not_an_exception():
    r = elastodyn_shapes(_uniform(), 0.0, options=ElastoDynOptions(n_modes=2))
    assert r.status == "mode_not_found" and "BldFl2Sh" in r.message and not r.modes


def test_file_names_are_the_targets():
    for kind, names in SHAPE_NAMES.items():
        assert tuple(t.name for t in TARGETS[kind]) == names


# --- files ---------------------------------------------------------------------------


def test_template_keeps_every_other_byte(tmp_path):
    """A CRLF copy of the NREL 5MW blade file with a UTF-8 comment: only the 15 values
    change, every other byte (labels, comments, spacing, line ends) is kept, and
    openfast-io reads back exactly the coefficients written."""
    reader = pytest.importorskip("openfast_io.FAST_reader")
    src = main_file_entries(_nrel5mw_main())["BldFile(1)"]
    raw = Path(src).read_bytes().replace(b"\r\n", b"\n").replace(b"\n", b"\r\n")
    raw = raw.replace(b"input properties.", "input properties (\u00e9).".encode(), 1)
    (tmp_path / "in.dat").write_bytes(raw)
    template = ElastoDynTemplate.read(tmp_path / "in.dat")
    assert template.kind == "blade" and template.value("AdjBlMs") == 1.04536
    blade = load_blade(_nrel5mw_main(), warn=False)
    shapes = elastodyn_shapes(blade, 12.1).coefficients()
    out = template.with_shapes(shapes)
    old, new = raw.split(b"\r\n"), out.split(b"\r\n")
    assert len(old) == len(new)
    changed = [i for i, (a, b) in enumerate(zip(old, new)) if a != b]
    assert len(changed) == 15
    for i in changed:
        assert old[i].split(maxsplit=1)[1] == new[i].split(maxsplit=1)[1]  # label and comment
        assert (
            old[i][: len(old[i]) - len(old[i].lstrip())]
            == new[i][: len(new[i]) - len(new[i].lstrip())]
        )
    write_file(tmp_path / "out.dat", out)
    r = reader.InputReader_OpenFAST()
    r.read_ElastoDynBlade(str(tmp_path / "out.dat"), 0)
    for name, values in shapes.items():
        assert r.fst_vt["ElastoDynBlade"][0][name] == values
        assert sum(values) == pytest.approx(1.0, abs=1e-12)
    assert not list(tmp_path.glob(".*.part"))  # written atomically


def test_template_errors_name_the_line(tmp_path):
    path = tmp_path / "b.dat"
    src = main_file_entries(_nrel5mw_main())["BldFile(1)"]
    text = Path(src).read_text(encoding="latin-1")
    path.write_text(text.replace("BldFl2Sh(4)", "BldFl2Sh_4"), encoding="latin-1")
    with pytest.raises(InputError, match=r"BldFl2Sh\(4\): missing"):
        ElastoDynTemplate.read(path)
    path.write_text("just text\n", encoding="latin-1")
    with pytest.raises(InputError, match="not an ElastoDyn blade or tower file"):
        ElastoDynTemplate.read(path)
    with pytest.raises(InputError, match="exists; give --force"):
        write_file(path, b"")


def test_fresh_files_read_back_with_openfast_io(tmp_path):
    reader = pytest.importorskip("openfast_io.FAST_reader")
    blade = load_blade(_nrel5mw_main(), warn=False)
    shapes = elastodyn_shapes(blade, 12.1).coefficients()
    (tmp_path / "b.dat").write_text(blade_file_text(blade, shapes, title="t"), encoding="latin-1")
    r = reader.InputReader_OpenFAST()
    r.read_ElastoDynBlade(str(tmp_path / "b.dat"), 0)
    got = r.fst_vt["ElastoDynBlade"][0]
    assert got["NBlInpSt"] == blade.n_stations
    for key, values in {
        "BlFract": blade.span,
        "StrcTwst": blade.twist,
        "BMassDen": blade.mass_per_length,
        "FlpStff": blade.flap_stiffness,
        "EdgStff": blade.edge_stiffness,
    }.items():
        assert np.array_equal(got[key], values), key
    for name, values in shapes.items():
        assert got[name] == values
    tower = _tower(tip_mass=8e4)
    tshapes = elastodyn_shapes(tower, 0.0, kind="tower").coefficients()
    (tmp_path / "t.dat").write_text(tower_file_text(tower, tshapes, title="t"), encoding="latin-1")
    r.read_ElastoDynTower(str(tmp_path / "t.dat"))
    got = r.fst_vt["ElastoDynTower"]
    assert np.array_equal(got["TwFAStif"], tower.flap_stiffness)
    for name, values in tshapes.items():
        assert got[name] == values
    assert ElastoDynTemplate.read(tmp_path / "t.dat").kind == "tower"


# --- the command ---------------------------------------------------------------------


def test_cli_json_file_and_warning(tmp_path):
    """The ElastoDyn main file gives the blade file (template) and BldNodes = 17; the JSON
    holds what the file holds; one warning line on stderr, for the 2nd flap."""
    out = tmp_path / "blade.dat"
    result = CliRunner().invoke(
        cli, ["elastodyn", str(_nrel5mw_main()), "--out", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["status"] == "ok" and data["nodes"] == 17 and data["rpm"] == 12.1
    assert [m["name"] for m in data["modes"]] == ["BldFl1Sh", "BldFl2Sh", "BldEdgSh"]
    assert [m["label"] for m in data["modes"]] == ["1st flap", "2nd flap", "1st edge"]
    for m in data["modes"]:
        assert {"frequency_hz", "coefficients", "fit_rms", "rayleigh_frequency_hz"} <= set(m)
    assert data["warnings"] == [w for w in data["warnings"] if w.startswith("BldFl2Sh")]
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rotbeam: warning: BldFl2Sh (2nd flap)")
    template = ElastoDynTemplate.read(out)
    for m in data["modes"]:
        assert [template.value(f"{m['name']}({k})") for k in range(2, 7)] == m["coefficients"]
    again = CliRunner().invoke(cli, ["elastodyn", str(_nrel5mw_main()), "--out", str(out)])
    assert again.exit_code == 2 and "give --force" in again.stderr


def test_cli_tower_from_a_template(tmp_path):
    """A tower description with an ElastoDyn tower file as template: the four tower
    shapes replace the template's; the tower does not rotate."""
    toml = tmp_path / "tower.toml"
    toml.write_text(
        '[blade]\nname = "tower"\nlength = 87.6\nhub_radius = 0.0\n[tip]\nmass = 3.5e5\n'
        "[stations]\nspan = [0.0, 1.0]\nmass_per_length = [5590.0, 2536.0]\n"
        "flap_stiffness = [6.1e11, 1.16e11]\nedge_stiffness = [6.0e11, 1.15e11]\n"
        "twist = [0.0, 0.0]\n"
    )
    tower_file = main_file_entries(_nrel5mw_main())["TwrFile"]
    args = ["elastodyn", str(toml), "--template", tower_file, "--out", str(tmp_path / "t.dat")]
    result = CliRunner().invoke(cli, [*args, "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["kind"] == "tower" and data["nodes"] == 20
    assert [m["name"] for m in data["modes"]] == list(SHAPE_NAMES["tower"])
    bad = CliRunner().invoke(cli, [*args, "--rpm", "5", "--force"])
    assert bad.exit_code == 2 and "rpm: a tower does not rotate" in bad.stderr


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--rpm", "-1"], "--rpm"),
        (["--nodes", "0"], "--nodes"),
        (["--template", "/nonexistent.dat"], "template /nonexistent.dat"),
        (["--rpm", "2e6"], "rpm: must be in [0, 1e+06] rpm"),
        (["--deck", "junk.txt"], "of no format rotbeam reads"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(tmp_path, args, needle):
    deck = tmp_path / "deck.toml"
    shutil.copy(Path(__file__).parents[1] / "examples" / "nrel5mw_blade.toml", deck)
    shutil.copy(Path(__file__).parents[1] / "examples" / "nrel5mw_blade_sections.csv", tmp_path)
    if args[0] == "--deck":  # not a blade file of any kind
        deck = tmp_path / args[1]
        deck.write_text("hello\n")
        args = []
    cmd = [sys.executable, "-m", "rotbeam", "elastodyn", str(deck), "--out", f"{tmp_path}/o.dat"]
    out = subprocess.run([*cmd, *args], capture_output=True, text=True, timeout=120)
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2 and len(lines) == 1 and needle in lines[0], out.stderr
    assert not (tmp_path / "o.dat").exists()
