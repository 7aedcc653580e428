"""Regenerate ``bmodes_reference.json``: BModes v3.00 converged on the decks in ``bmodes/``.

Run from the repository root: ``python tests/data/make_bmodes_reference.py BMODES_EXE``.

``BMODES_EXE`` is BModes v3.00 built from its published source (gfortran, double
precision) with two changes that alter no number it computes: the frequency in the
``.out`` file printed with 16 digits instead of 5 (``es25.16e3`` for ``e12.5`` in
``BldVib.f90``) and the eigensolver's array bound ``NMAX`` raised from 1000 to 4000
(``eigsolver.f``) so that fine meshes fit. Built so, it reproduces the certification
outputs shipped with BModes to every printed digit.

BModes samples the section properties at element midpoints; on a mesh with a node on
every station and each station interval split into ``k`` equal elements that is the
midpoint rule on properties linear between stations, so its frequencies converge as
``k^-2``. The reference is the Richardson extrapolation of ``k`` and ``2k``; both raw
results are recorded so a test can bound the extrapolation's error.

Decks in the later dialect of the tower-support block (``tow_support`` 1 followed by a
platform) are rewritten to BModes v3.00's (``tow_support`` 2, no wires block after the
platform), which this BModes reads. Each case records the inputs as BModes takes them
where they differ from the file (its ``cm_loc`` takes the value of ``cm_axial``).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent / "bmodes"
N_MODES = 12
CASES = {
    # name: (deck, rpm or None for the deck's, splits)
    "test01_60rpm": ("Test01_nonunif_blade.bmi", None, (8, 16)),
    "test01_0rpm": ("Test01_nonunif_blade.bmi", 0.0, (4, 8)),
    "test02_0rpm": ("Test02_blade_with_tip_mass.bmi", 0.0, (4, 8)),
    "test02_60rpm": ("Test02_blade_with_tip_mass.bmi", None, (4, 8)),
    "test03": ("Test03_tower.bmi", None, (8, 16)),
    "test04": ("Test04_wires_supported_tower.bmi", None, (8, 16)),
    "cs_monopile": ("CS_Monopile.bmi", None, (4, 8)),
    "oc3hywind": ("OC3Hywind.bmi", None, (8, 16)),
}


def _lines(text: str) -> list[str]:
    return text.splitlines()


def _set(lines: list[str], label: str, value: str) -> None:
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == label:
            lines[i] = f"{value}  {line.split(None, 1)[1]}"
            return
    raise KeyError(label)


def _stations(section: Path) -> np.ndarray:
    rows = section.read_text(encoding="utf-8").splitlines()
    n = int(rows[1].split()[0])
    return np.array([float(r.split()[0]) for r in rows[5 : 5 + n]])


def _mesh(lines: list[str], nodes: np.ndarray) -> None:
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == "nselt":
            lines[i] = f"{nodes.size - 1}  {line.split(None, 1)[1]}"
            lines[i + 2] = " ".join(f"{x:.15g}" for x in nodes)
            return
    raise KeyError("nselt")


def _v300_dialect(lines: list[str]) -> list[str]:
    """``tow_support 1`` + platform (the later dialect) -> ``tow_support 2``, no wires."""
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1].rstrip(":") == "tow_support" and parts[0] == "1":
            nxt = next(x for x in lines[i + 1 :] if x.strip())
            try:
                float(nxt.split()[0])
            except ValueError:
                return lines  # wires: already BModes v3.00's meaning
            lines[i] = "2  " + line.split(None, 1)[1]
            end = next(k for k in range(i, len(lines)) if lines[k].startswith("Tension wires"))
            return lines[: end - 1]
    return lines


def run(exe: str, deck: str, rpm: float | None, split: int) -> list[float]:
    """BModes frequencies (Hz) of ``deck`` on a station-aligned mesh split ``split`` times."""
    src = HERE / deck
    lines = _lines(src.read_text(encoding="utf-8"))
    section = next(
        HERE / x.split()[0].strip("'\"")
        for x in lines
        if len(x.split()) > 1 and "sec_props_file" in x.split()[1:3]
    )
    span = np.unique(_stations(section))
    nodes = np.concatenate(
        [np.linspace(a, b, split, endpoint=False) for a, b in zip(span[:-1], span[1:])] + [[1.0]]
    )
    _mesh(lines, nodes)
    _set(lines, "modepr", str(N_MODES))
    if rpm is not None:
        label = next(k for k in ("rot_rpm", "romg") if any(f" {k}" in x for x in lines))
        _set(lines, label, repr(rpm))
    lines = _v300_dialect(lines)
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(section, Path(tmp) / section.name)
        (Path(tmp) / "deck.bmi").write_text("\n".join(lines) + "\n", encoding="utf-8")
        subprocess.run([exe, "deck.bmi"], cwd=tmp, check=True, capture_output=True)
        out = (Path(tmp) / "deck.out").read_text(encoding="utf-8")
    freqs = [float(x) for x in re.findall(r"freq =\s*([-+0-9.Ee]+) Hz", out)]
    if len(freqs) < N_MODES:
        raise RuntimeError(f"{deck}: BModes printed {len(freqs)} modes")
    return freqs[:N_MODES]


def main() -> None:
    exe = sys.argv[1]
    out: dict = {
        "bmodes": "v3.00.00 built from its published source (frequency print widened, NMAX "
        "raised); see the module docstring",
        "command": "python tests/data/make_bmodes_reference.py BMODES_EXE",
        "n_modes": N_MODES,
        "cases": {},
    }
    for name, (deck, rpm, (k1, k2)) in CASES.items():
        f1, f2 = (np.array(run(exe, deck, rpm, k)) for k in (k1, k2))
        out["cases"][name] = {
            "deck": deck,
            "rpm": rpm,
            "splits": [k1, k2],
            "frequencies_hz": ((4.0 * f2 - f1) / 3.0).tolist(),
            "raw_hz": {str(k1): f1.tolist(), str(k2): f2.tolist()},
        }
        print(name, out["cases"][name]["frequencies_hz"][:6], file=sys.stderr, flush=True)
    target = Path(__file__).with_name("bmodes_reference.json")
    target.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
