"""What a blade is called in figures and reports, and what its source file says about it.

A BModes deck's second line is its title, an ElastoDyn main file's second line its
description; both name the turbine better than the file's stem, which is all the readers
keep as the blade's name. A TOML blade names itself (``[blade] name``).
"""

from __future__ import annotations

import re
from pathlib import Path

from ...blade.description import Blade

__all__ = ["MAX_TITLE", "blade_title", "deck_mesh_elements"]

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
