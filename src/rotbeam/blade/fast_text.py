"""The text of OpenFAST input files: ``value  Label  - description`` lines and tables.

OpenFAST modules read their files by position, but the layouts changed between
versions (lines added, a column dropped), so rotbeam reads them **by label and by
column name**: a value is found by its label wherever it sits, a table's columns by
the names in its header row. Each value remembers its line for messages.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["FastFile", "Table"]

_LABEL = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(\(\d+\))?$")


@dataclass(frozen=True)
class Entry:
    """One ``value label`` line: the value's text and its 1-based line number."""

    text: str
    line: int


@dataclass(frozen=True, eq=False)
class Table:
    """A table read by its header row: column name -> values, with the first data line."""

    columns: dict[str, np.ndarray]
    names: tuple[str, ...]
    line: int


class FastFile:
    """One OpenFAST-style input file, its entries indexed by label (case-insensitive).

    Parameters
    ----------
    path : Path
        The file.
    what : str
        How messages name it (``"ElastoDyn file"``).
    """

    def __init__(self, path: Path, what: str) -> None:
        self.path, self.what = path, what
        try:
            self.lines = path.read_bytes().decode("utf-8", errors="replace").splitlines()
        except OSError as exc:
            raise InputError(f"{what} {path}: {exc.strerror or exc}") from None
        self.entries: dict[str, Entry] = {}
        for number, line in enumerate(self.lines, start=1):
            tokens = _split(line)
            for k in range(1, min(len(tokens), 40)):
                if _LABEL.match(tokens[k]) and not _is_value(tokens[k]):
                    key = tokens[k].lower()
                    if key not in self.entries:
                        self.entries[key] = Entry(" ".join(tokens[:k]), number)
                    break

    @property
    def title(self) -> str:
        """The first line (the format banner)."""
        return self.lines[0] if self.lines else ""

    def has(self, *labels: str) -> bool:
        """Whether any of ``labels`` is present."""
        return any(label.lower() in self.entries for label in labels)

    def entry(self, *labels: str) -> Entry:
        """The entry of the first of ``labels`` present (``BldFile1`` or ``BldFile(1)``)."""
        for label in labels:
            if label.lower() in self.entries:
                return self.entries[label.lower()]
        raise InputError(f"{self.what} {self.path}: {labels[0]}: missing entry")

    def real(self, *labels: str, default: float | None = None) -> float:
        """A number by label (``default`` if absent and given)."""
        if default is not None and not self.has(*labels):
            return default
        e = self.entry(*labels)
        first = e.text.split()[0] if e.text.split() else ""
        try:
            value = float(first.replace("d", "e").replace("D", "e"))
        except ValueError:
            raise InputError(
                f"{self.what} {self.path} line {e.line}: {labels[0]}: expected a number, "
                f"got {e.text!r}"
            ) from None
        if not np.isfinite(value):
            raise InputError(f"{self.what} {self.path} line {e.line}: {labels[0]}: must be finite")
        return value

    def text(self, *labels: str) -> str:
        """A string by label (quotes removed)."""
        return self.entry(*labels).text.strip().strip("\"'")

    def table(self, first: str, required: tuple[str, ...], rows: int) -> Table:
        """The table whose header row starts with column ``first``.

        Parameters
        ----------
        first : str
            Name of the first column (``"BlFract"``).
        required : tuple of str
            Columns that must be present.
        rows : int
            Number of data rows (the file's station count); the units row after the
            header is skipped.

        Returns
        -------
        Table
            The columns by their header names.
        """
        number, names = 0, []
        for number, line in enumerate(self.lines, start=1):  # noqa: B007 (used below)
            names = line.split()
            if names and names[0].lower() == first.lower():
                break
        else:
            raise InputError(f"{self.what} {self.path}: no table with a {first} column")
        missing = [c for c in required if c.lower() not in (n.lower() for n in names)]
        if missing:
            raise InputError(
                f"{self.what} {self.path} line {number}: the table has no {missing[0]} "
                f"column (columns: {' '.join(names)})"
            )
        data = []
        start = number + 2  # header, units, then data (1-based line numbers)
        for k in range(rows):
            i = start + k
            if i > len(self.lines):
                raise InputError(
                    f"{self.what} {self.path}: {rows} stations announced, the table ends after {k}"
                )
            cells = self.lines[i - 1].split()
            if len(cells) != len(names):  # a row that does not fit its header: refuse
                raise InputError(
                    f"{self.what} {self.path} line {i}: expected {len(names)} values "
                    f"({' '.join(names)}), got {len(cells)}"
                )
            try:
                data.append(
                    [float(c.replace("D", "e").replace("d", "e")) for c in cells[: len(names)]]
                )
            except ValueError:
                raise InputError(
                    f"{self.what} {self.path} line {i}: expected {len(names)} numbers "
                    f"({' '.join(names)})"
                ) from None
        table = np.array(data)
        if not np.all(np.isfinite(table)):
            raise InputError(f"{self.what} {self.path}: the table holds a non-finite value")
        columns = {name: table[:, j] for j, name in enumerate(names)}
        return Table(columns, tuple(names), start)


def _split(line: str) -> list[str]:
    """Whitespace tokens, a quoted string kept whole."""
    return [m.group(0) for m in re.finditer(r'"[^"]*"|\'[^\']*\'|\S+', line)]


def _is_value(token: str) -> bool:
    if token.lower() in ("true", "false", "default", "none", "unused"):
        return True
    try:
        float(token)
    except ValueError:
        return False
    return True
