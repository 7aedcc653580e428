"""The ``rotbeam`` command line: the only place that writes to the terminal.

Subcommands live in their own modules and are imported only when used, so
``rotbeam --help`` and simple commands stay fast.
"""

from __future__ import annotations

import importlib
import logging
import sys

import click

# command name -> "module:function" under rotbeam.cli
COMMANDS: dict[str, str] = {
    "coefficients": "core:coefficients_cmd",
    "linear": "core:linear_cmd",
    "simulate": "simulation:simulate_cmd",
    "cascade": "simulation:cascade_cmd",
    "frequency": "frequency:frequency_cmd",
    "backbone": "frequency:backbone_cmd",
    "response": "response:response_cmd",
    "nnm": "nnm:nnm_cmd",
    "reference": "reference:reference_cmd",
    "adjudicate": "reference:adjudicate_cmd",
    "paper": "paper:paper_cmd",
    "sweep": "sweep:sweep_cmd",
    "plot": "sweep:plot_cmd",
    "campbell": "blade:campbell_cmd",
    "modes": "blade:modes_cmd",
    "blade": "blade_report:blade_cmd",
    "elastodyn": "elastodyn:elastodyn_cmd",
}


class _LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        target = COMMANDS.get(name)
        if target is None:
            return None
        module, attr = target.split(":")
        return getattr(importlib.import_module(f"{__name__}.{module}"), attr)


@click.group("rotbeam", cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rotbeam")
@click.option("-v", "--verbose", count=True, help="More log output (-v info, -vv debug).")
def cli(verbose: int) -> None:
    """rotbeam: nonlinear dynamics of rotating flexible beams on a rigid hub."""
    level = logging.WARNING - 10 * min(verbose, 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")


COMPILING = frozenset(
    {"simulate", "cascade", "nnm", "response", "paper", "adjudicate", "reference", "sweep", "blade"}
)
"""Commands that run Numba-compiled kernels: their first use says it compiles."""


def _command(argv: list[str]) -> str | None:
    """The subcommand named in ``argv`` (the first word that is not an option)."""
    words = [a for a in argv if not a.startswith("-")]
    return words[0] if words else None


def main(argv: list[str] | None = None) -> None:
    """Console entry point: usage errors are one line on stderr and exit status 2."""
    if _command(sys.argv[1:] if argv is None else argv) in COMPILING:
        from ._common import compile_note

        compile_note()
    try:
        cli.main(args=argv, prog_name="rotbeam", standalone_mode=False)
    except click.exceptions.UsageError as exc:
        # command_path is "rotbeam" for the group and "rotbeam linear" for a subcommand
        hint = f" (see '{exc.ctx.command_path} --help')" if exc.ctx else ""
        click.echo(f"rotbeam: error: {exc.format_message()}{hint}", err=True)
        sys.exit(2)
    except click.exceptions.Abort:
        click.echo("rotbeam: aborted", err=True)
        sys.exit(130)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
