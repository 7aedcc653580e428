"""Options and output helpers shared by the subcommands."""

from __future__ import annotations

import functools
import inspect
import sys
from collections.abc import Callable
from typing import Any

import click

from .. import _validate
from ..blade.beam import TABLE2, BeamHub, load_beam
from ..errors import InputError
from ..io import json_text
from ..limits import MAX_MODE, MAX_SPEED_RATIO
from ..models.variants import VARIANTS


def fail(message: str) -> None:
    """Print one error line and exit with status 2 (bad input)."""
    one_line = " ".join(str(message).split())  # one line, whatever the message holds
    click.echo(f"rotbeam: error: {one_line}", err=True)
    sys.exit(2)


def handle_input_errors(func: Callable) -> Callable:
    """Turn :class:`InputError` into one line on stderr and exit status 2."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except InputError as exc:
            fail(str(exc))

    return wrapper


def beam_option(func: Callable) -> Callable:
    """``--beam FILE``: a beam-hub TOML file (default: the paper's Table 2)."""
    return click.option(
        "--beam",
        "beam_file",
        type=click.Path(dir_okay=False),
        default=None,
        help="Beam-hub TOML file (default: the paper's Table 2).",
    )(func)


def model_option(func: Callable) -> Callable:
    return click.option(
        "--model",
        type=click.Choice(list(VARIANTS), case_sensitive=False),
        default="PM",
        show_default=True,
        help="Axial-shortening model.",
    )(func)


def mode_option(func: Callable) -> Callable:
    return click.option(
        "--mode",
        type=click.IntRange(min=1, max=MAX_MODE),
        default=1,
        show_default=True,
        help=f"Cantilever mode index, 1 to {MAX_MODE} (higher modes are outside the "
        "Euler-Bernoulli model and the coefficients' accuracy).",
    )(func)


def speed_ratio(value: Any, name: str = "speed-ratio") -> float:
    """A hub speed ratio ``Omega`` checked against ``[0, MAX_SPEED_RATIO]``."""
    return _validate.real(name, value, minimum=0.0, strict=False, maximum=MAX_SPEED_RATIO)


def json_option(func: Callable) -> Callable:
    return click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(func)


def resolve_beam(beam_file: str | None) -> BeamHub:
    return TABLE2 if beam_file is None else load_beam(beam_file)


def library_default(target: Callable[..., Any], name: str) -> Any:
    """The default of parameter ``name`` of ``target`` (a function or a dataclass).

    Every CLI default that the library also has is read from the library, so the two
    cannot drift apart; ``--help`` shows the library's value.
    """
    value = inspect.signature(target).parameters[name].default
    if value is inspect.Parameter.empty:
        raise LookupError(f"{target.__qualname__}({name}) has no default")
    return value


def range_text(values: Any) -> str:
    """``START:STOP:COUNT`` of an evenly spaced default grid (see :func:`parse_range`)."""
    values = [float(x) for x in values]
    return f"{values[0]:g}:{values[-1]:g}:{len(values)}"


def echo_json(payload: dict) -> None:
    click.echo(json_text(payload))


MAX_RANGE_COUNT = 10_000
"""Most values a ``START:STOP:COUNT`` or comma list may give (a typo guard: a grid of
1e4 points per command is already minutes of work for the time-domain analyses)."""


def parse_range(text: str, name: str) -> list[float]:
    """``"start:stop:count"`` (inclusive, like linspace) or a comma list of finite numbers.

    At most :data:`MAX_RANGE_COUNT` values, checked before any list is built.
    """
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            n = int(count)
            if n < 1:
                raise ValueError
            if n > MAX_RANGE_COUNT:
                raise InputError(f"{name}: at most {MAX_RANGE_COUNT} values, got {n}")
            a = _validate.real(f"{name} start", float(start))
            b = _validate.real(f"{name} stop", float(stop))
            if n == 1:
                return [a]
            return [a + (b - a) * i / (n - 1) for i in range(n)]
        items = text.split(",")
        if len(items) > MAX_RANGE_COUNT:
            raise InputError(f"{name}: at most {MAX_RANGE_COUNT} values, got {len(items)}")
        return [_validate.real(name, float(x)) for x in items]
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(
            f"{name}: expected START:STOP:COUNT (COUNT >= 1) or a comma "
            f"list of numbers, got {text!r}"
        ) from None
