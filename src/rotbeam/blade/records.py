"""Read a Fortran input file the way list-directed ``READ`` statements read it.

BModes (and the NWTC library it uses) reads its decks by position: a *comment* read
consumes exactly one line, whatever it holds; a *value* read skips blank lines, takes
the first items of the next line (continuing on the following lines if it needs more)
and discards the rest of the line. The text after the values is a label only humans
read. :class:`RecordReader` does the same, remembers line numbers for messages, and
compares each label with the name the position stands for, so a deck whose lines are
shifted is reported instead of silently misread.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Iterable
from pathlib import Path

from ..errors import InputError

__all__ = ["RecordReader"]

_log = logging.getLogger(__name__)
_REPEAT = re.compile(r"^(\d+)\*(.*)$")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_()]*")


def _tokens(line: str) -> list[str]:
    """List-directed items of a line: blanks and commas separate, ``/`` ends the record,
    ``r*c`` repeats ``c`` ``r`` times, a quoted string is one item."""
    out: list[str] = []
    for m in re.finditer(r"'[^']*'|\"[^\"]*\"|[^\s,]+", line):
        token = m.group(0)
        if token.startswith("/"):
            break
        rep = _REPEAT.match(token)
        if rep and rep.group(2):
            out += [rep.group(2)] * int(rep.group(1))
        else:
            out.append(token)
    return out


def number(text: str) -> float:
    """A Fortran real (``1.d3``, ``2.``, ``-4.5E+02``) as a finite float; ``ValueError`` (from
    ``float``) if it is not a number, ``nan`` if it is not finite."""
    value = float(text.replace("d", "e").replace("D", "e"))
    return value if math.isfinite(value) else math.nan


class RecordReader:
    """Positional reader over one text file.

    Parameters
    ----------
    path : Path
        The file.
    what : str
        How messages name it (``"BModes file"``).
    synonyms : dict
        Name -> other labels that mean the same (``"rot_rpm": ("romg",)``): no warning.
    known : iterable of str
        Every label the format has; a line labelled with one of them at a position that
        stands for another is warned about (the deck is shifted).
    """

    def __init__(
        self,
        path: Path,
        what: str,
        *,
        synonyms: dict[str, tuple[str, ...]] | None = None,
        known: Iterable[str] = (),
    ) -> None:
        self.path, self.what = path, what
        try:
            raw = path.read_bytes()
        except OSError as exc:
            raise InputError(f"{what} {path}: {exc.strerror or exc}") from None
        self.lines = raw.decode("utf-8", errors="replace").splitlines()
        self.next = 0  # index of the next unread line
        self.synonyms = synonyms or {}
        self.known = {k.lower() for k in known}
        self.mismatches: list[str] = []

    def where(self, line: int | None = None) -> str:
        """``"<what> <path> line <n>"`` for messages (1-based line)."""
        n = self.next if line is None else line
        return f"{self.what} {self.path} line {n}"

    def fail(self, name: str, message: str, line: int | None = None) -> InputError:
        """An :class:`InputError` naming the file, the line and the entry."""
        return InputError(f"{self.where(line)}: {name}: {message}")

    def comment(self, name: str) -> str:
        """Consume one line, whatever it holds (``ReadCom``)."""
        if self.next >= len(self.lines):
            raise InputError(f"{self.what} {self.path}: ends before the {name} line")
        self.next += 1
        return self.lines[self.next - 1]

    def peek(self) -> str | None:
        """The first item of the next non-blank line, without consuming it."""
        for line in self.lines[self.next :]:
            items = _tokens(line)
            if items:
                return items[0]
        return None

    def items(self, name: str, count: int) -> list[str]:
        """``count`` list-directed items from the next records; the rest of the last record
        is discarded. ``count = 0`` consumes one record (a Fortran ``READ`` with an empty
        list still advances a line)."""
        if count == 0:
            self.comment(name)
            return []
        got: list[str] = []
        first = None
        while len(got) < count:
            if self.next >= len(self.lines):
                raise self.fail(
                    name,
                    f"expected {count} value{'s' * (count > 1)}, the file ends after {len(got)}",
                    len(self.lines),
                )
            line = self.lines[self.next]
            self.next += 1
            items = _tokens(line)
            if not items:
                continue
            first = self.next if first is None else first
            need = count - len(got)
            got += items[:need]
            rest = items[need:]
        self._check_label(name, rest)
        return got

    def _check_label(self, name: str, rest: list[str]) -> None:
        for token in rest:
            word = token.strip(":'\"").lower()
            if not word or not _WORD.fullmatch(word):
                if word and not word[0].isalpha():
                    return  # a number or a symbol: no label on this line
                continue
            accepted = {name.lower(), *(s.lower() for s in self.synonyms.get(name, ()))}
            if word not in accepted and word in self.known:
                text = (
                    f"{self.where()}: read as {name} (BModes reads by position), but the "
                    f"line is labelled {token.strip(':')!r}"
                )
                self.mismatches.append(text)
                _log.warning("%s", text)
            return

    def real(self, name: str) -> float:
        """One real number (``ReadVar``)."""
        return self.reals(name, 1)[0]

    def reals(self, name: str, count: int) -> list[float]:
        """``count`` real numbers (``ReadAry``)."""
        start = self.next
        values = []
        for text in self.items(name, count):
            try:
                value = number(text)
            except ValueError:
                value = math.nan
            if math.isnan(value):
                raise self.fail(
                    name, f"expected a finite number, got {text!r}", self._line_of(start, text)
                )
            values.append(value)
        return values

    def integer(self, name: str) -> int:
        """One integer (``ReadVar`` into an integer)."""
        return self.integers(name, 1)[0]

    def integers(self, name: str, count: int) -> list[int]:
        """``count`` integers."""
        start = self.next
        out = []
        for text in self.items(name, count):
            try:
                out.append(int(text))
            except ValueError:
                raise self.fail(
                    name, f"expected an integer, got {text!r}", self._line_of(start, text)
                ) from None
        return out

    def flag(self, name: str) -> bool:
        """One logical (``T``, ``.false.``, ``true``: Fortran's first letter decides)."""
        text = self.items(name, 1)[0]
        letter = text.lstrip(".")[:1].lower()
        if letter not in ("t", "f"):
            raise self.fail(name, f"expected true or false, got {text!r}")
        return letter == "t"

    def text(self, name: str) -> str:
        """One string item (quotes removed)."""
        return self.items(name, 1)[0].strip("'\"")

    def _line_of(self, start: int, text: str) -> int:
        for k in range(start, self.next):
            if text in _tokens(self.lines[k]):
                return k + 1
        return self.next
