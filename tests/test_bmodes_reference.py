"""Against BModes' element converged, on NREL's certification decks and its floating example.

The reference (``tests/data/bmodes_reference.json``, made by
``python tests/data/make_bmodes_reference.py [BMODES_EXE]``) is BModes v3.00's element on
station-aligned meshes of ``k`` and ``2k`` elements per interval, Richardson-extrapolated
(pyBmodes for the blades and land towers: it reproduces BModes to 3e-9 at the same mesh,
recorded per case; BModes itself for the floating tower). rotbeam is given the decks as
BModes reads them (its ``cm_loc`` takes ``cm_axial``'s value) and BModes' conventions
(:meth:`ModelOptions.bmodes`). Where BModes is wrong, the test pins the difference and
its cause.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rotbeam.blade import load_blade
from rotbeam.modes.fem import Discretisation, ModelOptions
from rotbeam.modes.rotating import BladeSolver

DATA = Path(__file__).parent / "data"
REFERENCE = json.loads((DATA / "bmodes_reference.json").read_text(encoding="utf-8"))
CASES = REFERENCE["cases"]
MESH = Discretisation(max_element=1.0, refine=8)


def _ours(name: str, model: ModelOptions = ModelOptions.bmodes(), **changes):
    case = CASES[name]
    blade = load_blade(DATA / "bmodes" / case["deck"], warn=False)
    blade = blade.replace(**{**case["bmodes_reads"], **changes})
    rpm = case["rpm"] if case["rpm"] is not None else (blade.rotor_speed or 0.0)
    modes = BladeSolver(blade, MESH, model).modes(rpm, REFERENCE["n_modes"])
    return modes, np.array(case["frequencies_hz"])


def _uncertainty(name: str) -> float:
    """Half the last Richardson step: a bound on the reference's own error."""
    case = CASES[name]
    raw = np.array(list(case["raw_hz"].values()))
    return float(np.max(np.abs(raw[1] / np.array(case["frequencies_hz"]) - 1.0)) / 3.0)


@pytest.mark.parametrize(
    "name, tolerance",
    [
        ("test01_60rpm", 1e-5),
        ("test01_0rpm", 1e-5),
        ("test02_0rpm", 1e-5),
        ("test03", 1e-5),
        ("test04", 1e-5),
        ("oc3hywind", 5e-5),
    ],
)
def test_agrees_with_converged_bmodes(name, tolerance):
    """Certification blade with its offsets and twist (at rest and at 60 rpm), with a tip
    mass at rest, the tower with its top mass and product of inertia, the tower held by
    wires, and the floating spar: every one of 12 modes. Measured: <= 2.1e-6 (blades),
    <= 2e-7 (land towers), 2.8e-5 (spar, whose reference is uncertain to 1.9e-5)."""
    assert _uncertainty(name) < tolerance
    modes, ref = _ours(name)
    assert modes.frequencies_hz == pytest.approx(ref, rel=tolerance)
    if CASES[name].get("bmodes_vs_pybmodes_at_4") is not None and CASES[name]["tool"] == "pybmodes":
        assert CASES[name]["bmodes_vs_pybmodes_at_4"] < 1e-8  # pyBmodes is BModes here


def test_certification_blade_labels_and_torsion():
    """Test01's torsion modes sit between bending modes: the first between the 3rd flap and
    the 3rd edge, as the issue's BModes run says."""
    modes, _ = _ours("test01_60rpm")
    labels = list(modes.labels)
    assert labels[:7] == [
        "1st flap",
        "1st edge",
        "2nd flap",
        "2nd edge",
        "3rd flap",
        "1st torsion",
        "3rd edge",
    ]
    assert sum("torsion" in label for label in labels) == 3
    assert modes.families == ("flap", "edge", "torsion", "axial")


def test_offsets_and_torsion_lower_the_bending_frequencies():
    """Rigid sections without offsets over-predict Test01's coupled bending modes (by up to
    3.5 % at 60 rpm); coupled, rotbeam reproduces BModes."""
    coupled, ref = _ours("test01_60rpm")
    rigid, _ = _ours(
        "test01_60rpm",
        ModelOptions(torsion=False, axial=False, rotary_inertia=False),
    )
    bending = [i for i, label in enumerate(coupled.labels) if "torsion" not in label][:8]
    rigid_by_label = dict(zip(rigid.labels, rigid.frequencies_hz))
    excess = np.array(
        [rigid_by_label[coupled.labels[i]] / coupled.frequencies_hz[i] - 1 for i in bending]
    )
    assert np.all(excess > -1e-3) and excess.max() > 0.03


def test_bmodes_misses_the_tip_mass_pull():
    """At 60 rpm the 40 kg tip mass of Test02 pulls on the blade; BModes starts its tension
    from zero at the tip, so its flap modes come out too soft (by 4 to 6 % here). rotbeam's
    pull is checked against the exact rotating-beam equation in test_sections.py. Without
    the tip mass both agree (test01 cases), so the tip tension is the whole difference."""
    modes, ref = _ours("test02_60rpm")
    ratio = modes.frequencies_hz / ref
    assert np.all(ratio > 1 - 1e-5)
    assert 0.04 < ratio.max() - 1 < 0.07


def test_shear_centre_twist_axis_differs_from_bmodes_convention():
    """rotbeam's default twists the sections about the shear centre (the answer then does
    not depend on where the reference axis is drawn, test_sections.py); BModes twists them
    about the reference axis. On the certification blade, whose shear centre lies up to
    0.1 m off its reference axis, the two differ by up to ~2 % (5th flap)."""
    bmodes, ref = _ours("test01_60rpm")
    ours, _ = _ours(
        "test01_60rpm",
        ModelOptions(
            torsion=True,
            axial=True,
            rotary_inertia=False,
            twist_axis="shear_centre",
            inertia_interpolation="gyration",
        ),
    )
    change = np.abs(ours.frequencies_hz / bmodes.frequencies_hz - 1)
    assert 5e-3 < change.max() < 3e-2


def test_campbell_of_the_certification_blade_tracks_its_torsion_modes():
    """The coupled blade through the Campbell diagram, 0 to 60 rpm: the torsion modes keep
    their label at every speed (their twist share stays the largest), the shares have a
    column per family, and the reduced sweep gives the full solution at the last speed."""
    from rotbeam.modes.campbell import campbell

    blade = load_blade(DATA / "bmodes" / CASES["test01_60rpm"]["deck"], warn=False)
    rpm = np.linspace(0.0, 60.0, 31)
    result = campbell(blade, rpm, n_modes=10)
    assert result.status == "ok" and result.families == ("flap", "edge", "torsion", "axial")
    np.testing.assert_allclose(result.participation.sum(axis=-1), 1.0, rtol=1e-12)
    torsion = [i for i, label in enumerate(result.labels) if label.endswith("torsion")]
    assert [result.labels[i] for i in torsion] == ["1st torsion", "2nd torsion"]
    assert np.all(result.participation[torsion, :, 2] > 0.5)
    full = BladeSolver(blade).modes(60.0, 10).frequencies_hz
    np.testing.assert_allclose(np.sort(result.frequencies_hz[:, -1]), full, rtol=1e-8)
