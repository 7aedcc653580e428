"""Options and output helpers shared by the subcommands."""

from __future__ import annotations

import functools
import inspect
import re
import sys
from collections.abc import Callable, Iterable
from typing import Any

import click

from .. import _validate
from ..blade.beam import TABLE2, load_beam
from ..blade.description import Blade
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
        type=ModelChoice(list(VARIANTS), case_sensitive=False),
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


def speed_ratio_option(text: str, *, default: float = 1.0) -> Callable[[Callable], Callable]:
    """``--speed-ratio OMEGA``: a held hub speed over omega_n, help ``text``."""
    return click.option(
        "--speed-ratio", "speed_ratio", type=float, default=default, show_default=True, help=text
    )


def speed_ratio(value: Any, name: str = "speed-ratio") -> float:
    """A hub speed ratio ``Omega`` checked against ``[0, MAX_SPEED_RATIO]``."""
    return _validate.real(name, value, minimum=0.0, strict=False, maximum=MAX_SPEED_RATIO)


def json_option(func: Callable) -> Callable:
    return click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(func)


def out_dir_option(
    text: str, *, required: bool = False, default: str | None = None
) -> Callable[[Callable], Callable]:
    """``--out DIR``: the folder a command writes its files to (parameter ``out_dir``).

    ``text`` is the option's help (what the command writes there); a ``default`` folder
    is shown in ``--help``.
    """
    shown: dict[str, Any] = {} if default is None else {"default": default, "show_default": True}
    return click.option(
        "--out",
        "out_dir",
        type=click.Path(file_okay=False),
        required=required,
        help=text,
        **shown,
    )


def resolve_beam(beam_file: str | None) -> Blade:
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


def echo_written(paths: Iterable[Any]) -> None:
    """One ``wrote PATH`` line on stdout per file written."""
    for path in paths:
        click.echo(f"wrote {path}")


def echo_notes(notes: Iterable[str]) -> None:
    """One ``rotbeam: note: ...`` line on stderr per note."""
    for text in notes:
        click.echo(f"rotbeam: note: {text}", err=True)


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


def parse_amplitudes(text: str) -> list[float]:
    """``--amplitudes``: tip amplitudes (tip deflection / l) in ``[0, 1]``, as
    :func:`parse_range` reads them."""
    amps = parse_range(text, "amplitudes")
    for a in amps:
        _validate.real("amplitudes", a, minimum=0.0, strict=False, maximum=1.0)
    return amps


class ModelChoice(click.Choice):
    """A case-insensitive choice whose ``--help`` shows the names as written
    (``[CM|PM|KM|KPM]``), not folded to lower case."""

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str:  # noqa: ARG002
        return "[" + "|".join(str(c) for c in self.choices) + "]"

    def get_invalid_choice_message(self, value: Any, ctx: click.Context | None) -> str:  # noqa: ARG002
        return f"{value!r} is not one of {', '.join(repr(c) for c in self.choices)}."


def format_seconds(seconds: float) -> str:
    """``4.2 s``, ``42 s``, ``3 min 05 s``: a duration for a progress line."""
    seconds = max(0.0, seconds)
    if seconds < 10:
        return f"{seconds:.1f} s"
    if seconds < 60:
        return f"{seconds:.0f} s"
    minutes, rest = divmod(int(round(seconds)), 60)
    return f"{minutes} min {rest:02d} s"


_TIMED = re.compile(r"\(\d+(\.\d+)? s\)$")  # a message that already gives its time


class ProgressReporter:
    """``progress(stage, done, total, message)`` on stderr, the one progress display.

    The library reports progress through such a callback (it never prints): a stage
    starts with ``(stage, 0, 1, title)`` and ends with ``(stage, 1, 1, result)``; steps
    inside it come as ``(stage, done, total, message)`` with ``total > 1``.

    On a terminal the display is one line, rewritten in place, with the running step's
    counts and the time left at its rate so far; each finished stage stays as one line.
    Elsewhere (a log file, a pipe, CI) it writes exactly one line per stage, when it
    ends, with its title, result and time: no partial lines, no carriage returns.

    Parameters
    ----------
    stream : file, optional
        Where to write (default ``sys.stderr``).
    tty : bool, optional
        Force terminal behaviour on or off (default: ``stream.isatty()``).
    clock : callable
        Seconds (tests pass a fake clock).
    """

    def __init__(self, stream: Any = None, *, tty: bool | None = None, clock: Any = None) -> None:
        import time

        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(self.stream.isatty()) if tty is None else tty
        self.clock = clock or time.perf_counter
        self.start = self.clock()
        self.stage_start = self.start
        self.step_start = self.start
        self.step_key: tuple[str, int] | None = None
        self.titles: dict[str, str] = {}
        self.width = 0

    def _write(self, line: str, *, final: bool) -> None:
        if self.tty:
            pad = max(0, self.width - len(line))
            self.stream.write("\r" + line + " " * pad + ("\n" if final else ""))
            self.width = 0 if final else len(line)
        elif final:
            self.stream.write(line + "\n")
        self.stream.flush()

    def __call__(self, stage: str, done: int, total: int, message: str = "") -> None:
        now = self.clock()
        stamp = f"[{now - self.start:6.1f} s] {stage:<12}"
        if total <= 1:
            if done == 0:  # a stage starts
                self.stage_start = now
                self.titles[stage] = message
                if self.tty:
                    self._write(f"{stamp} {message}", final=False)
                return
            title = self.titles.pop(stage, "")
            head = f"{title}: " if title and title != message else ""
            took = "" if _TIMED.search(message) else f" ({format_seconds(now - self.stage_start)})"
            self._write(f"{stamp} {head}{message}{took}", final=True)
            return
        key = (stage, total)
        if done == 0 or key != self.step_key:
            self.step_key, self.step_start = key, now
        left = ""
        if 0 < done < total:
            rate = (now - self.step_start) / done
            left = f", about {format_seconds(rate * (total - done))} left"
        if self.tty:
            self._write(f"{stamp} {message} {done}/{total}{left}", final=False)


_COMPILE_NOTE: list[Any] = []  # the listener main() registered (one per process)


def compile_note(stream: Any = None) -> Any:
    """Say once on ``stream`` (stderr) when the numerical kernels compile on first use.

    Numba compiles rotbeam's kernels the first time they run and caches them; that first
    run takes seconds longer (15 s for the N-mode kernels) with nothing else to show. A
    listener on Numba's compile event prints one note at the first compilation (cache
    loads do not trigger it). Does nothing when Numba is not installed. Without a
    ``stream`` the note goes to the ``sys.stderr`` of the moment, and one listener serves
    every call in the process; a note that cannot be written is dropped (the
    compilation itself is never disturbed).

    Parameters
    ----------
    stream : file, optional
        Where to write (default ``sys.stderr`` when the note is written).

    Returns
    -------
    numba.core.event.Listener or None
        The listener registered (``numba.core.event.unregister`` removes it).
    """
    try:
        from numba.core import event
    except ImportError:  # pragma: no cover - numba is a dependency
        return None
    if stream is None and _COMPILE_NOTE:
        return _COMPILE_NOTE[0]

    class _FirstCompile(event.Listener):
        said = False

        def on_start(self, ev: Any) -> None:
            if self.said:
                return
            self.said = True
            out = stream if stream is not None else sys.stderr
            try:
                out.write(
                    "rotbeam: note: compiling the numerical kernels on first use (once; "
                    "later runs load them from the cache)\n"
                )
                out.flush()
            except (OSError, ValueError):  # a closed or broken stream: no note
                pass

        def on_end(self, ev: Any) -> None:
            pass

    listener = _FirstCompile()
    event.register("numba:compile", listener)
    if stream is None:
        _COMPILE_NOTE.append(listener)
    return listener
