"""Regenerate ``bmodes_reference.json``: BModes' element converged on the decks in ``bmodes/``.

Run from the repository root: ``python tests/data/make_bmodes_reference.py [BMODES_EXE]``.

The converged values of the blades and the land towers come from pyBmodes, which ports
BModes v3.00's element: on a station-aligned mesh it reproduces BModes itself to 8 digits
(checked at 4 elements per station interval on each of these decks, when ``BMODES_EXE``
is given: BModes v3.00 built from
its published source with gfortran, its frequency print widened to 16 digits and its
eigensolver's array bound raised so fine meshes fit; built so it reproduces its own
certification outputs to every printed digit). pyBmodes is used for the fine meshes
because BModes' dense non-symmetric eigensolver loses about 6e-6 to round-off at 2880
unknowns (Test01 at 16 elements per interval), where pyBmodes' symmetric solver does not.
The floating tower's come from BModes itself, whose platform pyBmodes does not reproduce.

Both sample the section properties at element midpoints; on a mesh with a node on every
station (and on every wire attachment) and each station interval split into ``k`` equal
elements that is the midpoint rule on properties linear between stations, so the
frequencies converge as ``k^-2``. The reference is the Richardson extrapolation of ``k``
and ``2k``; both raw results are recorded so a test can bound the extrapolation's error.
A wire attached at a node of the deck's mesh stays at that height on the refined mesh.

BModes reads a tip mass's ``cm_axial`` line into ``cm_loc`` (its lateral offset takes the
axial offset's value, the axial offset is zero); every case records those effective
inputs, which a comparison must give rotbeam to compare the same beam.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tempfile
import warnings
from importlib.metadata import version
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent / "bmodes"
N_MODES = 12
CASES = {
    # name: (deck, rpm or None for the deck's, splits, tool)
    "test01_60rpm": ("Test01_nonunif_blade.bmi", None, (16, 32), "pybmodes"),
    "test01_0rpm": ("Test01_nonunif_blade.bmi", 0.0, (16, 32), "pybmodes"),
    "test02_0rpm": ("Test02_blade_with_tip_mass.bmi", 0.0, (16, 32), "pybmodes"),
    "test02_60rpm": ("Test02_blade_with_tip_mass.bmi", None, (16, 32), "pybmodes"),
    "test03": ("Test03_tower.bmi", None, (16, 32), "pybmodes"),
    "test04": ("Test04_wires_supported_tower.bmi", None, (16, 32), "pybmodes"),
    # pyBmodes' floating platform differs from BModes' (by 4 % on the first tower bending
    # mode of this deck): BModes itself, whose solver is exact enough at these sizes
    "oc3hywind": ("OC3Hywind.bmi", None, (4, 8), "bmodes"),
}
"""The NREL 5MW monopile example (``CS_Monopile.bmi``) is not here: BModes v3.00 refuses it
("problem not +ve semi-definite") and pyBmodes' frequencies on it change by up to 50 %
between 8 and 16 elements per interval, so neither gives a converged value."""


def _model(deck: str):
    from pybmodes.io.bmi import read_bmi
    from pybmodes.models.blade import RotatingBlade
    from pybmodes.models.tower import Tower

    path = HERE / deck
    kind = RotatingBlade if read_bmi(path).beam_type == 1 else Tower
    return kind(path)


def _wires(bmi):
    s = bmi.support
    return getattr(s, "wires", None) if s is not None and not hasattr(s, "node_attach") else s


def _mesh(bmi, split: int) -> np.ndarray:
    """Station-aligned nodes split ``split`` times, plus the deck's wire nodes (remapped)."""
    from pybmodes.io.sec_props import read_sec_props

    span = np.unique(np.asarray(read_sec_props(bmi.resolve_sec_props_path()).span_loc, float))
    nodes = np.concatenate(
        [np.linspace(a, b, split, endpoint=False) for a, b in zip(span[:-1], span[1:])] + [[1.0]]
    )
    wires = _wires(bmi)
    if wires is not None and wires.n_attachments:
        at = np.asarray(bmi.el_loc)[np.asarray(wires.node_attach) - 1]
        nodes = np.unique(np.concatenate([nodes, at]))
        wires.node_attach = [int(np.argmin(np.abs(nodes - z))) + 1 for z in at]
    return nodes


def run_pybmodes(deck: str, rpm: float | None, split: int) -> list[float]:
    """pyBmodes frequencies (Hz) of ``deck`` on a station-aligned mesh."""
    model = _model(deck)
    bmi = model._bmi
    nodes = _mesh(bmi, split)
    bmi.el_loc, bmi.n_elements = nodes, nodes.size - 1
    if rpm is not None:
        bmi.rot_rpm, bmi.rpm_mult = rpm, 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = model.run(n_modes=N_MODES)
    return [float(f) for f in result.frequencies[:N_MODES]]


def run_bmodes(exe: str, deck: str, rpm: float | None, split: int) -> list[float]:
    """BModes' own frequencies (Hz) on the same mesh (decks in the later support dialect are
    rewritten to BModes v3.00's: ``tow_support`` 2, no wires block after the platform)."""
    model = _model(deck)
    bmi = model._bmi
    nodes = _mesh(bmi, split)
    wires = _wires(bmi)
    lines = (HERE / deck).read_text(encoding="utf-8").splitlines()

    def put(label: str, value: str) -> None:
        for i, line in enumerate(lines):
            parts = line.split()
            if len(parts) > 1 and parts[1].rstrip(":") == label:
                lines[i] = f"{value}  {line.split(None, 1)[1]}"
                return
        raise KeyError(label)

    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == "nselt":
            lines[i] = f"{nodes.size - 1}  {line.split(None, 1)[1]}"
            lines[i + 2] = " ".join(f"{x:.15g}" for x in nodes)
    put("modepr", str(N_MODES))
    if rpm is not None:
        put(next(k for k in ("rot_rpm", "romg") if any(f" {k}" in x for x in lines)), repr(rpm))
    if wires is not None and wires.n_attachments:
        i = next(k for k, x in enumerate(lines) if re.search(r"\snode_attach\b", x))
        label = lines[i][lines[i].index("node_attach") :]
        lines[i] = " ".join(str(n) for n in wires.node_attach) + "  " + label
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == "tow_support" and parts[0] == "1":
            nxt = next(x for x in lines[i + 1 :] if x.strip())
            if re.match(r"^\s*[-+0-9.]", nxt):
                lines[i] = "2  " + line.split(None, 1)[1]
                end = next(k for k in range(i, len(lines)) if lines[k].startswith("Tension wires"))
                lines = lines[: end - 1]
            break
    section = Path(bmi.resolve_sec_props_path())
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(section, Path(tmp) / section.name)
        (Path(tmp) / "deck.bmi").write_text("\n".join(lines) + "\n", encoding="utf-8")
        subprocess.run([exe, "deck.bmi"], cwd=tmp, check=True, capture_output=True)
        out = (Path(tmp) / "deck.out").read_text(encoding="utf-8")
    return [float(x) for x in re.findall(r"freq =\s*([-+0-9.Ee]+) Hz", out)][:N_MODES]


def main() -> None:
    exe = sys.argv[1] if len(sys.argv) > 1 else None
    out: dict = {
        "source": "pyBmodes "
        + version("pybmodes")
        + ", BModes v3.00's element on station-aligned meshes, Richardson-extrapolated",
        "command": "python tests/data/make_bmodes_reference.py [BMODES_EXE]",
        "n_modes": N_MODES,
        "cases": {},
    }
    for name, (deck, rpm, (k1, k2), tool) in CASES.items():
        if tool == "bmodes" and not exe:
            raise SystemExit(f"{name}: needs the BModes executable (first argument)")
        model = _model(deck)
        tip = model._bmi.tip_mass

        def freqs(k: int, tool: str = tool, deck: str = deck, rpm=rpm) -> np.ndarray:
            if tool == "bmodes":
                return np.array(run_bmodes(exe, deck, rpm, k))  # type: ignore[arg-type]
            return np.array(run_pybmodes(deck, rpm, k))

        f1, f2 = freqs(k1), freqs(k2)
        case = {
            "deck": deck,
            "rpm": rpm,
            "tool": tool,
            "splits": [k1, k2],
            "frequencies_hz": ((4.0 * f2 - f1) / 3.0).tolist(),
            "raw_hz": {str(k1): f1.tolist(), str(k2): f2.tolist()},
            "bmodes_reads": {"tip_offset": tip.cm_axial, "tip_axial_offset": 0.0},
        }
        if exe:
            same = freqs(4, "bmodes") / freqs(4, "pybmodes")
            case["bmodes_vs_pybmodes_at_4"] = float(np.max(np.abs(same - 1.0)))
        out["cases"][name] = case
        print(name, case["frequencies_hz"][:6], case.get("bmodes_vs_pybmodes_at_4"), flush=True)
    target = Path(__file__).with_name("bmodes_reference.json")
    target.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
