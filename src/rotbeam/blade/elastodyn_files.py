"""Writing ElastoDyn blade and tower input files with their mode-shape polynomials.

Two ways:

- **Into an existing file** (:class:`ElastoDynTemplate`): only the value of each
  mode-shape line (``BldFl1Sh(2)`` .. ``BldEdgSh(6)`` or ``TwFAM1Sh(2)`` ..
  ``TwSSM2Sh(6)``) changes; every other byte of the file, including its comments,
  spacing and line endings, is kept. Lines are found by their label, as ElastoDyn
  reads them, never by position.
- **A fresh file** from a description (:func:`blade_file_text`,
  :func:`tower_file_text`), in ElastoDyn's v1.00 layout (the five-column blade table
  without ``PitchAxis``, which every ElastoDyn reader accepts).

Numbers are written as the shortest decimal that reads back as the same double, so a
coefficient read back is exactly the one computed. Reading blades from ElastoDyn files
is :mod:`.elastodyn`'s.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io import atomic_path
from .description import Blade

__all__ = [
    "SHAPE_NAMES",
    "ElastoDynTemplate",
    "blade_file_text",
    "main_file_entries",
    "tower_file_text",
    "write_file",
]

SHAPE_NAMES: dict[str, tuple[str, ...]] = {
    "blade": ("BldFl1Sh", "BldFl2Sh", "BldEdgSh"),
    "tower": ("TwFAM1Sh", "TwFAM2Sh", "TwSSM1Sh", "TwSSM2Sh"),
}
"""The mode-shape entries of an ElastoDyn blade and tower file, in file order."""
POWERS = range(2, 7)
DAMPING_PERCENT = 1.0
"""Structural damping (% of critical) of every mode in a fresh file: rotbeam has no
damping model, so this is a placeholder to set from measurements."""
ENCODING = "latin-1"
"""Files are decoded byte for byte (any byte is a character), so a file in any
ASCII-compatible encoding is written back unchanged outside the edited values."""

_LINE = re.compile(r"^(?P<lead>\s*)(?P<value>\S+)(?P<gap>\s+)(?P<label>\S+)(?P<rest>.*)$", re.S)
_SHAPE = re.compile(r"^(?P<name>[A-Za-z0-9]+)\((?P<power>[2-6])\)$")
_DESCRIPTION = {
    "BldFl1Sh": "Flap mode 1",
    "BldFl2Sh": "Flap mode 2",
    "BldEdgSh": "Edge mode 1",
    "TwFAM1Sh": "Mode 1",
    "TwFAM2Sh": "Mode 2",
    "TwSSM1Sh": "Mode 1",
    "TwSSM2Sh": "Mode 2",
}


def _number(x: float) -> str:
    """The shortest text that reads back as the same double (Fortran reads it too)."""
    return repr(float(x) + 0.0)  # + 0.0: -0.0 -> 0.0


def _labelled(text: str) -> dict[str, str]:
    """Label -> value token of every ``value label ...`` line (first occurrence)."""
    out: dict[str, str] = {}
    for line in text.splitlines():
        m = _LINE.match(line)
        if m:
            out.setdefault(m["label"], m["value"])
    return out


def _check_shapes(kind: str, shapes: Mapping[str, Sequence[float]]) -> None:
    for name in SHAPE_NAMES[kind]:
        if name not in shapes:
            raise InputError(f"{name}: no coefficients given for this {kind} file")
        if len(shapes[name]) != len(POWERS):
            raise InputError(f"{name}: expected 5 coefficients (x^2..x^6), got {len(shapes[name])}")


@dataclass(frozen=True)
class ElastoDynTemplate:
    """An existing ElastoDyn blade or tower file whose mode shapes are to be replaced.

    Parameters
    ----------
    path : Path
        The file.
    text : str
        Its content, decoded byte for byte (:data:`ENCODING`).
    kind : str
        ``"blade"`` or ``"tower"``, from the mode-shape labels it holds.
    """

    path: Path
    text: str
    kind: str

    @classmethod
    def read(cls, path: str | Path) -> ElastoDynTemplate:
        """Read a blade or tower file and find which it is.

        Parameters
        ----------
        path : str or Path
            The ElastoDyn blade or tower input file.

        Returns
        -------
        ElastoDynTemplate
            The file, its text and its kind.

        Raises
        ------
        InputError
            If the file is missing or holds neither all blade nor all tower mode-shape
            lines (one line naming the first missing label).
        """
        path = Path(path)
        try:
            text = path.read_bytes().decode(ENCODING)
        except OSError as exc:
            raise InputError(f"template {path}: {exc.strerror or exc}") from None
        labels = _labelled(text)
        for kind, names in SHAPE_NAMES.items():
            if f"{names[0]}(2)" in labels:
                for name in names:
                    for k in POWERS:
                        if f"{name}({k})" not in labels:
                            raise InputError(
                                f"template {path}: {name}({k}): missing from the {kind} file"
                            )
                return cls(path, text, kind)
        raise InputError(
            f"template {path}: not an ElastoDyn blade or tower file "
            "(no BldFl1Sh(2) or TwFAM1Sh(2) line)"
        )

    def value(self, label: str) -> float | None:
        """The number on the line labelled ``label`` (e.g. ``"FlStTunr(1)"``), if any.

        Parameters
        ----------
        label : str
            The input's name as the file spells it.

        Returns
        -------
        float or None
            Its value; ``None`` if the file has no such line or it is not a number.
        """
        token = _labelled(self.text).get(label)
        try:
            return None if token is None else float(token)
        except ValueError:
            return None

    def with_shapes(self, shapes: Mapping[str, Sequence[float]]) -> bytes:
        """The file with each mode-shape value replaced, every other byte unchanged.

        Parameters
        ----------
        shapes : mapping
            ElastoDyn name -> ``[c2, .., c6]`` for every shape of the file's kind.

        Returns
        -------
        bytes
            The new file content.
        """
        _check_shapes(self.kind, shapes)
        lines = self.text.splitlines(keepends=True)
        done: set[str] = set()
        for i, line in enumerate(lines):
            m = _LINE.match(line)
            s = _SHAPE.match(m["label"]) if m else None
            if m is None or s is None or s["name"] not in SHAPE_NAMES[self.kind]:
                continue
            if m["label"] in done:
                raise InputError(f"template {self.path}: {m['label']}: given twice")
            value = shapes[s["name"]][int(s["power"]) - 2]
            lines[i] = m["lead"] + _number(value) + m["gap"] + m["label"] + m["rest"]
            done.add(m["label"])
        return "".join(lines).encode(ENCODING)


def main_file_entries(path: str | Path) -> dict[str, str]:
    """The entries of an ElastoDyn main file that locate and discretise its blade.

    Parameters
    ----------
    path : str or Path
        The ElastoDyn main input file.

    Returns
    -------
    dict
        ``BldFile(1)`` (the blade file's path, resolved beside the main file),
        ``BldNodes``, ``TwrFile`` and ``TwrNodes`` as found (labels read, never
        positions; absent entries are left out).
    """
    path = Path(path)
    try:
        labels = _labelled(path.read_bytes().decode(ENCODING))
    except OSError as exc:
        raise InputError(f"ElastoDyn file {path}: {exc.strerror or exc}") from None
    out: dict[str, str] = {}
    for key, spellings in {
        "BldFile(1)": ("BldFile(1)", "BldFile1"),
        "BldNodes": ("BldNodes",),
        "TwrFile": ("TwrFile",),
        "TwrNodes": ("TwrNodes",),
    }.items():
        for spelling in spellings:
            if spelling in labels:
                value = labels[spelling].strip("\"'")
                out[key] = str(path.parent / value) if "File" in key else value
                break
    return out


def _lines(rows: Sequence[tuple[object, str, str]]) -> list[str]:
    out = []
    for value, label, text in rows:
        shown = _number(value) if isinstance(value, float) else str(value)
        out.append(f"{shown:>22}   {label:<12}- {text}")
    return out


def _shape_lines(name: str, coefficients: Sequence[float]) -> list[str]:
    return _lines(
        [
            (
                float(c),
                f"{name}({k})",
                f"{_DESCRIPTION[name] if k == 2 else '':<11}, coeff of x^{k}",
            )
            for k, c in zip(POWERS, coefficients)
        ]
    )


def _heading(text: str) -> str:
    return f"---------------------- {text} ".ljust(80, "-")


def _table(header: Sequence[str], units: Sequence[str], columns: Sequence[np.ndarray]) -> list:
    out = ["".join(f"{h:>24}" for h in header), "".join(f"{u:>24}" for u in units)]
    for row in zip(*columns):
        out.append("".join(f"{_number(x):>24}" for x in row))
    return out


def blade_file_text(blade: Blade, shapes: Mapping[str, Sequence[float]], *, title: str) -> str:
    """A fresh ElastoDyn blade file (v1.00 layout) of ``blade`` with ``shapes``.

    The station table is the description's (``BlFract``, ``StrcTwst``, ``BMassDen``,
    ``FlpStff``, ``EdgStff``); the adjustment factors and tuners are 1, the damping
    :data:`DAMPING_PERCENT`. The blade length, hub radius, precone, pitch and tip mass
    belong in the ElastoDyn main file (``TipRad``, ``HubRad``, ``PreCone``,
    ``BlPitch``, ``TipMass``).

    Parameters
    ----------
    blade : Blade
        The description.
    shapes : mapping
        ``BldFl1Sh``, ``BldFl2Sh``, ``BldEdgSh`` -> ``[c2, .., c6]``.
    title : str
        The file's second (comment) line.

    Returns
    -------
    str
        The file text.
    """
    _check_shapes("blade", shapes)
    d = DAMPING_PERCENT
    lines = ["------- ELASTODYN V1.00.* INDIVIDUAL BLADE INPUT FILE ".ljust(80, "-")]
    lines += [" ".join(title.split()), _heading("BLADE PARAMETERS")]
    lines += _lines(
        [
            (blade.n_stations, "NBlInpSt", "Number of blade input stations (-)"),
            (d, "BldFlDmp(1)", "Blade flap mode #1 structural damping in percent of critical (%)"),
            (d, "BldFlDmp(2)", "Blade flap mode #2 structural damping in percent of critical (%)"),
            (d, "BldEdDmp(1)", "Blade edge mode #1 structural damping in percent of critical (%)"),
        ]
    )
    lines.append(_heading("BLADE ADJUSTMENT FACTORS"))
    lines += _lines(
        [
            (1.0, "FlStTunr(1)", "Blade flapwise modal stiffness tuner, 1st mode (-)"),
            (1.0, "FlStTunr(2)", "Blade flapwise modal stiffness tuner, 2nd mode (-)"),
            (1.0, "AdjBlMs", "Factor to adjust blade mass density (-)"),
            (1.0, "AdjFlSt", "Factor to adjust blade flap stiffness (-)"),
            (1.0, "AdjEdSt", "Factor to adjust blade edge stiffness (-)"),
        ]
    )
    lines.append(_heading("DISTRIBUTED BLADE PROPERTIES"))
    lines += _table(
        ("BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff"),
        ("(-)", "(deg)", "(kg/m)", "(Nm^2)", "(Nm^2)"),
        (
            blade.span,
            blade.twist,
            blade.mass_per_length,
            blade.flap_stiffness,
            blade.edge_stiffness,
        ),
    )
    lines.append(_heading("BLADE MODE SHAPES"))
    for name in SHAPE_NAMES["blade"]:
        lines += _shape_lines(name, shapes[name])
    return "\n".join(lines) + "\n"


def tower_file_text(tower: Blade, shapes: Mapping[str, Sequence[float]], *, title: str) -> str:
    """A fresh ElastoDyn tower file (v1.00 layout) of ``tower`` with ``shapes``.

    ``HtFract`` is the span, ``TwFAStif`` the out-of-plane (flap) stiffness and
    ``TwSSStif`` the in-plane (edge) one; tuners and adjustment factors are 1, the
    damping :data:`DAMPING_PERCENT`. The height and the tower-top masses belong in the
    ElastoDyn main file.

    Parameters
    ----------
    tower : Blade
        The description of the tower.
    shapes : mapping
        ``TwFAM1Sh``, ``TwFAM2Sh``, ``TwSSM1Sh``, ``TwSSM2Sh`` -> ``[c2, .., c6]``.
    title : str
        The file's second (comment) line.

    Returns
    -------
    str
        The file text.
    """
    _check_shapes("tower", shapes)
    d = DAMPING_PERCENT
    lines = ["------- ELASTODYN V1.00.* TOWER INPUT FILE ".ljust(80, "-")]
    lines += [" ".join(title.split()), _heading("TOWER PARAMETERS")]
    lines += _lines(
        [
            (tower.n_stations, "NTwInpSt", "Number of input stations to specify tower geometry"),
            (d, "TwrFADmp(1)", "Tower 1st fore-aft mode structural damping ratio (%)"),
            (d, "TwrFADmp(2)", "Tower 2nd fore-aft mode structural damping ratio (%)"),
            (d, "TwrSSDmp(1)", "Tower 1st side-to-side mode structural damping ratio (%)"),
            (d, "TwrSSDmp(2)", "Tower 2nd side-to-side mode structural damping ratio (%)"),
        ]
    )
    lines.append(_heading("TOWER ADJUSTMENT FACTORS"))
    lines += _lines(
        [
            (1.0, "FAStTunr(1)", "Tower fore-aft modal stiffness tuner, 1st mode (-)"),
            (1.0, "FAStTunr(2)", "Tower fore-aft modal stiffness tuner, 2nd mode (-)"),
            (1.0, "SSStTunr(1)", "Tower side-to-side stiffness tuner, 1st mode (-)"),
            (1.0, "SSStTunr(2)", "Tower side-to-side stiffness tuner, 2nd mode (-)"),
            (1.0, "AdjTwMa", "Factor to adjust tower mass density (-)"),
            (1.0, "AdjFASt", "Factor to adjust tower fore-aft stiffness (-)"),
            (1.0, "AdjSSSt", "Factor to adjust tower side-to-side stiffness (-)"),
        ]
    )
    lines.append(_heading("DISTRIBUTED TOWER PROPERTIES"))
    lines += _table(
        ("HtFract", "TMassDen", "TwFAStif", "TwSSStif"),
        ("(-)", "(kg/m)", "(Nm^2)", "(Nm^2)"),
        (tower.span, tower.mass_per_length, tower.flap_stiffness, tower.edge_stiffness),
    )
    lines.append(_heading("TOWER FORE-AFT MODE SHAPES"))
    for name in SHAPE_NAMES["tower"][:2]:
        lines += _shape_lines(name, shapes[name])
    lines.append(_heading("TOWER SIDE-TO-SIDE MODE SHAPES"))
    for name in SHAPE_NAMES["tower"][2:]:
        lines += _shape_lines(name, shapes[name])
    return "\n".join(lines) + "\n"


def write_file(path: str | Path, content: bytes, *, overwrite: bool = False) -> Path:
    """Write ``content`` to ``path`` atomically, refusing to replace a file by default.

    Parameters
    ----------
    path : str or Path
        The target file.
    content : bytes
        What to write.
    overwrite : bool
        Replace an existing file.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If ``path`` exists and ``overwrite`` is false, or is a folder.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"out: {path} is a folder; give a file name")
    if path.exists() and not overwrite:
        raise InputError(f"out: {path} exists; give --force to replace it")
    with atomic_path(path) as tmp:
        tmp.write_bytes(content)
    return path
