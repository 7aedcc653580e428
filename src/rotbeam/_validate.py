"""Small validators shared by every input dataclass; each names the field."""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from .errors import InputError
from .limits import Range

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def real(
    name: str,
    value: Any,
    *,
    minimum: float | None = None,
    strict: bool = True,
    maximum: float | None = None,
    unit: str = "",
) -> float:
    """Return ``value`` as a finite float within bounds, or raise :class:`InputError`.

    ``strict`` makes ``minimum`` exclusive (``value > minimum``); otherwise inclusive.
    ``unit`` (e.g. ``"m"``) is named after the bounds and the value in the message.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise InputError(f"{name}: expected a number, got {value!r}") from None
    try:
        value = float(value)
    except OverflowError:  # an int beyond double range
        raise InputError(
            f"{name}: must be finite, got an integer of {len(str(value))} digits"
        ) from None
    if maximum is None and minimum is None:
        bound = ""
    elif maximum is None:
        bound = f"{'>' if strict else '>='} {minimum:g}"
    elif minimum is None:
        bound = f"<= {maximum:g}"
    else:
        bound = f"in {'(' if strict else '['}{minimum:g}, {maximum:g}]"
    if not math.isfinite(value):
        also = f" and {bound}" if bound else ""
        raise InputError(f"{name}: must be finite{also}, got {value!r}")
    low_bad = minimum is not None and (value <= minimum if strict else value < minimum)
    if low_bad or (maximum is not None and value > maximum):
        u = f" {unit}" if unit else ""
        raise InputError(f"{name}: must be {bound}{u}, got {value:g}{u}")
    return value


def in_range(name: str, value: Any, bounds: Range) -> float:
    """Return ``value`` as a finite float inside ``bounds`` (inclusive), or raise
    :class:`InputError` naming ``name`` and the range."""
    try:
        x = real(name, value)
    except InputError:
        raise InputError(
            f"{name}: must be a finite number in {bounds.text()}, got {value!r}"
        ) from None
    if not bounds.low <= x <= bounds.high:
        raise InputError(f"{name}: must be in {bounds.text()}, got {x:g}")
    return x


def integer(name: str, value: Any, *, minimum: int = 1, maximum: int | None = None) -> int:
    """Return ``value`` as an int within ``[minimum, maximum]``, or raise."""
    if (
        isinstance(value, bool)
        or not isinstance(value, (int,))
        and not (isinstance(value, float) and value.is_integer())
    ):
        raise InputError(f"{name}: expected an integer, got {value!r}")
    value = int(value)
    if value < minimum or (maximum is not None and value > maximum):
        bound = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise InputError(f"{name}: must be {bound}, got {value}")
    return value


def no_unknown_keys(section: str, table: Mapping[str, Any], allowed: Iterable[str]) -> None:
    """Raise if ``table`` has a key outside ``allowed`` (typos must not pass silently)."""
    allowed = set(allowed)
    unknown = sorted(set(table) - allowed)
    if unknown:
        where = f"{section}." if section else ""
        raise InputError(
            f"{where}{unknown[0]}: unknown key (allowed: {', '.join(sorted(allowed))})"
        )


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """Parse a TOML file; a missing file or bad syntax is an :class:`InputError` naming
    ``what`` (e.g. "beam file") and the path."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{what} {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{what} {path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset "
            f"{exc.start}); TOML files are UTF-8"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{what} {path}: invalid TOML ({exc})") from None
