"""What a blade's source file says about it: its name, its own mesh, the inputs unused.

A BModes deck's second line is its title, an ElastoDyn main file's second line its
description; both name the turbine better than the file's stem, which is all the readers
keep as the blade's name. A TOML blade names itself (``[blade] name``). A BModes deck
also sets the mesh BModes solves it on (``nselt``), and every file has inputs the bending
model does not use, each with an effect on the answer stated from the file's numbers
(:func:`ignored_effects`).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from ...blade.description import Blade
from ...modes.rotating import unused_inputs

__all__ = ["MAX_TITLE", "blade_title", "deck_mesh_elements", "ignored_effects"]

_OFFSETS = ("cg_offst", "sc_offst", "tc_offst")

MAX_TITLE = 120
"""Longest title kept (characters); a longer description is cut at a word."""


def _second_line(path: Path) -> str:
    try:
        with path.open(encoding="utf-8", errors="replace") as fh:
            fh.readline()
            return fh.readline().strip()
    except OSError:
        return ""


def blade_title(blade: Blade) -> str:
    """The blade's name for a title: its file's title line when the name is the file stem.

    Parameters
    ----------
    blade : Blade
        A blade (read from a file or built in code).

    Returns
    -------
    str
        The BModes deck's title or the ElastoDyn file's description (its first sentence,
        at most :data:`MAX_TITLE` characters), else ``blade.name``.
    """
    if not blade.source or Path(blade.source).suffix.lower() == ".toml":
        return blade.name
    path = Path(blade.source)
    if blade.name != path.stem:
        return blade.name
    line = _second_line(path)
    line = re.split(r"(?<=[a-z0-9)])\. ", line, maxsplit=1)[0].rstrip(".;, ")
    if not line:
        return blade.name
    if len(line) > MAX_TITLE:
        line = line[:MAX_TITLE].rsplit(" ", 1)[0] + " ..."
    return line


def deck_mesh_elements(blade: Blade) -> int | None:
    """The element count a BModes deck sets for its own solution (``nselt``), if any.

    Parameters
    ----------
    blade : Blade
        A blade read from a BModes ``.bmi`` deck.

    Returns
    -------
    int or None
        ``nselt`` as the deck gives it; ``None`` for other files or when absent.
    """
    path = Path(blade.source) if blade.source else None
    if path is None or path.suffix.lower() != ".bmi":
        return None
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    for line in lines:
        parts = line.split()
        if len(parts) >= 2 and parts[1].rstrip(":") == "nselt":
            try:
                return int(float(parts[0]))
            except ValueError:
                return None
    return None


def ignored_effects(blade: Blade, rpm: float) -> list[dict[str, Any]]:
    """The inputs the bending model does not use, and what leaving each out does.

    Each effect is stated from the file's own numbers: an offset that is zero everywhere
    changes nothing; the torsional stiffness does not enter the bending modes while every
    offset is zero (nothing couples torsion to bending then), only the torsion modes are
    missing; the axial stiffness enters through the root strain ``N / EA`` it allows.

    Parameters
    ----------
    blade : Blade
        The blade.
    rpm : float
        Held rotor speed (rpm), for the centrifugal root tension.

    Returns
    -------
    list of dict
        ``name``, ``max_abs``, ``reason``, ``warning`` and ``effect`` (a sentence) and
        ``changes_answer`` (``True``, ``False`` or ``None`` when not known).
    """
    from ...modes.fem import tension_per_omega2
    from ...modes.rotating import RPM

    items = unused_inputs(blade)
    offsets = [i for i in items if i.name in _OFFSETS]
    coupled = [i.name for i in offsets if i.nonzero]
    out = []
    for item in items:
        changes: bool | None
        if item.name in ("tor_stff", "torsion_stiffness"):
            if coupled:
                effect = f"changes the answer: {', '.join(coupled)} couple torsion to bending"
                changes = True
            elif offsets:
                effect = (
                    "none on the bending modes: every offset is zero in the file, so nothing "
                    "couples torsion to bending; the torsion modes themselves are not computed"
                )
                changes = False
            else:
                effect = (
                    "none on the bending modes while the sections' mass, shear and tension "
                    "centres lie on the elastic axis (the file gives no offsets); the torsion "
                    "modes themselves are not computed"
                )
                changes = None
        elif item.name in ("axial_stff", "axial_stiffness") and item.max_abs > 0:
            tension = (rpm * RPM) ** 2 * float(tension_per_omega2(blade, np.array([0.0]))[0])
            strain = tension / item.max_abs
            effect = (
                f"none on the linear modes: the root strain N/EA it allows is {strain:.2g} at "
                f"{rpm:g} rpm (root tension {tension:.3g} N, the largest EA {item.max_abs:.3g} N)"
            )
            changes = False
        elif not item.nonzero:
            effect, changes = "none: zero everywhere in the file", False
        elif item.warn:
            effect = f"changes the answer: up to {item.max_abs:g} in the file, not modelled"
            changes = True
        else:
            effect, changes = f"not assessed ({item.reason})", None
        out.append({**item.to_dict(), "effect": effect, "changes_answer": changes})
    return out
