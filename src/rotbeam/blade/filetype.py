"""What a file is, before any reader parses it: so a wrong file gets a message that says
what it is and what to pass instead, never a parser's exception.

Recognised from content, not the suffix: rotbeam's TOML blade file, a BModes main file
and its section-properties file, an OpenFAST main file (``.fst``), an ElastoDyn main,
blade or tower file, a CSV table, and binary files (images, archives, documents).
"""

from __future__ import annotations

import re
from pathlib import Path

import tomllib

from ..errors import InputError

__all__ = ["KINDS_OF_FILE", "file_kind", "refuse"]

_BINARY = {
    b"\x89PNG": "a PNG image",
    b"%PDF": "a PDF document",
    b"PK\x03\x04": "a zip archive (or an office document)",
    b"\xff\xd8\xff": "a JPEG image",
    b"GIF8": "a GIF image",
    b"\x89HDF": "an HDF5 or NetCDF file",
    b"CDF\x01": "a NetCDF file",
    b"\x1f\x8b": "a gzip archive",
}

KINDS_OF_FILE: dict[str, str] = {
    "toml": "a rotbeam blade file (TOML)",
    "bmodes": "a BModes main input file",
    "bmodes_sections": "a BModes section-properties file",
    "openfast": "an OpenFAST main input file",
    "elastodyn": "an ElastoDyn main input file",
    "elastodyn_blade": "an ElastoDyn blade file",
    "elastodyn_tower": "an ElastoDyn tower file",
    "csv": "a CSV table",
    "binary": "a binary file",
    "text": "a text file of no format rotbeam reads",
}
"""Every kind :func:`file_kind` returns, and how messages name it."""


def _words(text: str) -> set[str]:
    return {w.lower() for w in re.findall(r"[A-Za-z_][A-Za-z0-9_()]*", text)}


def file_kind(path: Path) -> tuple[str, str]:
    """What ``path`` holds.

    Parameters
    ----------
    path : Path
        An existing file.

    Returns
    -------
    kind : str
        A key of :data:`KINDS_OF_FILE`.
    detail : str
        How a message names it (``"a PNG image"`` for a binary file).
    """
    try:
        head = path.read_bytes()[:65536]
    except OSError as exc:
        raise InputError(f"blade file {path}: {exc.strerror or exc}") from None
    for magic, what in _BINARY.items():
        if head.startswith(magic):
            return "binary", what
    if b"\x00" in head[:4096]:
        return "binary", "a binary file"
    text = head.decode("utf-8", errors="replace")
    lines = text.splitlines()
    first = lines[0].upper() if lines else ""
    if _is_toml_blade(text):  # before the words: its comments may name other tools' inputs
        return "toml", KINDS_OF_FILE["toml"]
    words = _words(text)
    top = _words("\n".join(lines[:30]))
    if "ELASTODYN" in first and "BLADE" in first or {"nblinpst", "blfract"} <= words:
        return "elastodyn_blade", KINDS_OF_FILE["elastodyn_blade"]
    if "ELASTODYN" in first and "TOWER" in first or {"ntwinpst", "htfract"} <= words:
        return "elastodyn_tower", KINDS_OF_FILE["elastodyn_tower"]
    if "ELASTODYN" in first or {"tiprad", "hubrad", "towerht"} <= words:
        return "elastodyn", KINDS_OF_FILE["elastodyn"]
    if "OPENFAST" in first or "FAST" in first.split() or {"edfile", "compelast"} <= words:
        return "openfast", KINDS_OF_FILE["openfast"]
    if {"beam_type", "hub_conn", "sec_props_file"} <= words:
        return "bmodes", KINDS_OF_FILE["bmodes"]
    if {"n_secs", "sec_loc"} <= top:
        return "bmodes_sections", KINDS_OF_FILE["bmodes_sections"]
    if re.search(r"^\s*\[(blade|stations|tip)\]", text, re.MULTILINE):
        return "toml", KINDS_OF_FILE["toml"]
    data = [line for line in lines[:20] if line.strip() and not line.startswith("#")]
    if data and all("," in line for line in data[:3]):
        return "csv", KINDS_OF_FILE["csv"]
    return "text", KINDS_OF_FILE["text"]


def _is_toml_blade(text: str) -> bool:
    if not re.search(r"^\s*\[(blade|stations|tip)\]", text, re.MULTILINE):
        return False
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return False
    return any(isinstance(table.get(key), dict) for key in ("blade", "stations"))


_INSTEAD = {
    "bmodes_sections": "pass the BModes main file (.bmi) that names it in sec_props_file",
    "elastodyn_blade": "pass the ElastoDyn main file that names it in BldFile1 (it gives "
    "TipRad and HubRad, the blade's length)",
    "elastodyn_tower": "pass the ElastoDyn main file that names it in TwrFile (it gives "
    "TowerHt and the tower-top mass)",
    "csv": "a section table is read through a TOML blade file: [stations] table = "
    '"<this file>" (columns named as the [stations] keys)',
    "binary": "pass a TOML blade file, a BModes .bmi file or an ElastoDyn main file",
    "text": "pass a TOML blade file, a BModes .bmi file, an ElastoDyn main file or an "
    "OpenFAST .fst file",
}


def refuse(path: Path, kind: str, detail: str) -> InputError:
    """The one-line error for a file that is not a beam input.

    Parameters
    ----------
    path : Path
        The file.
    kind, detail : str
        As :func:`file_kind` returned them.

    Returns
    -------
    InputError
        "blade file P: this is <what>; <what to pass instead>".
    """
    return InputError(f"blade file {path}: this is {detail}; {_INSTEAD[kind]}")
