"""OpenFAST ElastoDyn input: the main file and the blade file it names (``BldFile1``).

Parsing is ``openfast-io``'s (``InputReader_OpenFAST.read_ElastoDyn`` and
``read_ElastoDynBlade``; the ``openfast`` extra). Those readers go line by line in
the file's fixed order, so we count the lines they consume: a failure names the
line it happened on. From the main file we take ``TipRad``, ``HubRad``,
``PreCone(1)``, ``BlPitch(1)``, ``TipMass(1)`` and ``RotSpeed``; from the blade
file the station table (``BlFract``, ``StrcTwst``, ``BMassDen``, ``FlpStff``,
``EdgStff``) with the adjustment factors ``AdjBlMs``, ``AdjFlSt``, ``AdjEdSt``
applied, as ElastoDyn applies them. The polynomial mode shapes are ElastoDyn's own
approximation of the modes that rotbeam computes, so they are not inputs here.
"""

from __future__ import annotations

import builtins
import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from .description import Blade, IgnoredInput

__all__ = ["read_elastodyn"]


class _CountingFile:
    """A text file that remembers how many lines were read (for error messages)."""

    def __init__(self, path: str) -> None:
        self._fh = builtins.open(path, encoding="utf-8", errors="replace")  # noqa: SIM115
        self.line = 0

    def readline(self) -> str:
        self.line += 1
        return self._fh.readline()

    def __iter__(self) -> Iterator[str]:
        for text in self._fh:
            self.line += 1
            yield text

    def __enter__(self) -> _CountingFile:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        self._fh.close()


@contextlib.contextmanager
def _counting_open(module: Any) -> Iterator[list[_CountingFile]]:
    """Make ``module``'s ``open`` return counting files; yield the files opened."""
    opened: list[_CountingFile] = []

    def fake_open(path: Any, *args: Any, **kwargs: Any) -> _CountingFile:
        f = _CountingFile(str(path))
        opened.append(f)
        return f

    had = "open" in vars(module)
    previous = vars(module).get("open")
    module.open = fake_open
    try:
        yield opened
    finally:
        if had:
            module.open = previous
        else:
            del module.open


def _read(reader: Any, method: str, path: Path, what: str, *args: Any) -> None:
    from openfast_io import FAST_reader

    with _counting_open(FAST_reader) as opened:
        try:
            getattr(reader, method)(str(path), *args)
        except OSError as exc:
            raise InputError(f"{what} {path}: {exc.strerror or exc}") from None
        except Exception as exc:  # openfast-io raises ValueError/IndexError on bad lines
            line = opened[-1].line if opened else 0
            raise InputError(
                f"{what} {path} line {line}: not readable as ElastoDyn input "
                f"({type(exc).__name__}: {exc})"
            ) from None
        finally:
            for f in opened:
                f.close()


def read_elastodyn(path: str | Path) -> Blade:
    """Read a blade from an ElastoDyn main file and the blade file it names.

    Raises
    ------
    InputError
        If ``openfast-io`` is missing (install ``rotbeam[openfast]``), a file is
        missing or unreadable (the message names the file and line), or a value is out
        of range.
    """
    path = Path(path)
    try:
        from openfast_io.FAST_reader import InputReader_OpenFAST
    except ImportError:
        raise InputError(
            f"blade file {path}: reading ElastoDyn files needs openfast-io "
            "(pip install 'rotbeam[openfast]')"
        ) from None
    reader = InputReader_OpenFAST()
    _read(reader, "read_ElastoDyn", path, "ElastoDyn file")
    ed = reader.fst_vt["ElastoDyn"]
    blade_name = str(ed.get("BldFile1", "")).strip().strip("\"'")
    if not blade_name:
        raise InputError(f"ElastoDyn file {path}: BldFile(1): missing blade file name")
    blade_path = path.parent / blade_name
    _read(reader, "read_ElastoDynBlade", blade_path, "ElastoDyn blade file", 0)
    bl = reader.fst_vt["ElastoDynBlade"][0]

    def scalar(table: dict, key: str, where: Path) -> float:
        value = table.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"ElastoDyn file {where}: {key}: expected a number, got {value!r}")
        return float(value)

    tip_rad = scalar(ed, "TipRad", path)
    hub_rad = scalar(ed, "HubRad", path)
    if tip_rad <= hub_rad:
        raise InputError(
            f"ElastoDyn file {path}: TipRad: must exceed HubRad ({hub_rad:g} m), got {tip_rad:g}"
        )
    adj = {key: scalar(bl, key, blade_path) for key in ("AdjBlMs", "AdjFlSt", "AdjEdSt")}
    table = {
        key: np.array(bl[key], dtype=float)
        for key in ("BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
    }
    ignored = (
        IgnoredInput(
            "BldFl1Sh/BldFl2Sh/BldEdgSh",
            0.0,
            "ElastoDyn's polynomial mode shapes are replaced by the computed modes",
            warn=False,
        ),
    )
    try:
        return Blade(
            span=table["BlFract"],
            mass_per_length=table["BMassDen"] * adj["AdjBlMs"],
            flap_stiffness=table["FlpStff"] * adj["AdjFlSt"],
            edge_stiffness=table["EdgStff"] * adj["AdjEdSt"],
            twist=table["StrcTwst"],
            length=tip_rad - hub_rad,
            hub_radius=hub_rad,
            precone=scalar(ed, "PreCone(1)", path),
            pitch=scalar(ed, "BlPitch1", path),
            tip_mass=scalar(ed, "TipMass(1)", path),
            rotor_speed=scalar(ed, "RotSpeed", path),
            name=path.stem,
            source=str(path),
            ignored=ignored,
        )
    except InputError as exc:
        raise InputError(f"ElastoDyn blade file {blade_path}: {exc}") from None
