"""The command line explains itself: every command and option has help text, and
``rotbeam --help`` shows each command's whole one-line summary."""

from __future__ import annotations

import re

import click
import pytest
from click.testing import CliRunner

from rotbeam.cli import COMMANDS, cli
from rotbeam.response.harmonic import MAX_HARMONICS


def _commands() -> dict[str, click.Command]:
    ctx = click.Context(cli)
    return {name: cli.get_command(ctx, name) for name in COMMANDS}


def test_every_option_and_argument_is_documented():
    missing = []
    for name, cmd in {"rotbeam": cli, **_commands()}.items():
        if not (cmd.help or "").strip():
            missing.append(f"{name}: no description")
        for p in cmd.params:
            if isinstance(p, click.Option) and not p.hidden and not (p.help or "").strip():
                missing.append(f"{name} {'/'.join(p.opts)}: no help text")
            if isinstance(p, click.Argument) and p.human_readable_name not in (cmd.help or ""):
                missing.append(f"{name} {p.human_readable_name}: argument not described")
    assert not missing, "\n".join(missing)


def test_top_level_help_shows_whole_summaries():
    out = CliRunner().invoke(cli, ["--help"], terminal_width=80)
    assert out.exit_code == 0
    listing = out.output.split("Commands:\n", 1)[1]
    entries: dict[str, str] = {}
    for line in listing.splitlines():
        m = re.match(r"^  (\S+)\s+(.*)$", line)
        if m:
            name = m[1]
            entries[name] = m[2]
        elif line.strip():
            entries[name] += " " + line.strip()  # a wrapped summary
    commands = _commands()
    assert sorted(entries) == sorted(commands)
    for name, cmd in commands.items():
        # an explicit summary: click's own stops at the first period ("Figs.", "eq.")
        assert cmd.short_help, f"{name}: no short_help"
        assert entries[name] == " ".join(cmd.short_help.split()), name
        assert entries[name].endswith("."), f"{name}: summary cut: {entries[name]!r}"
        assert not entries[name].endswith("..."), f"{name}: summary cut: {entries[name]!r}"
        assert max(len(x) for x in out.output.splitlines()) <= 80


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_command_help(name):
    out = CliRunner().invoke(cli, [name, "--help"], terminal_width=80)
    assert out.exit_code == 0, out.output
    assert out.output.startswith(f"Usage: rotbeam {name} ")
    assert cmd_help_first_line(name) in " ".join(out.output.split())


def cmd_help_first_line(name: str) -> str:
    return " ".join(_commands()[name].help.split("\n\n")[0].split())


def test_harmonics_cap_is_one_constant():
    caps = {}
    for name, cmd in _commands().items():
        for p in cmd.params:
            if p.name == "harmonics":
                caps[name] = getattr(p.type, "max", None)
    assert {"frequency", "response"} <= set(caps)
    for name, cap in caps.items():  # a click range, if any, is the library's cap
        assert cap in (None, MAX_HARMONICS), (name, cap)
    for name in caps:  # the value past the cap is refused with exit 2, naming the option
        out = CliRunner().invoke(cli, [name, "--harmonics", str(MAX_HARMONICS + 1)])
        assert out.exit_code == 2, (name, out.output)
        assert "harmonics" in out.output and str(MAX_HARMONICS) in out.output, out.output


def test_backbone_lists_every_file_it_writes(tmp_path):
    out = CliRunner().invoke(
        cli,
        ["backbone", "--amplitudes", "0.05,0.1", "--methods", "exact", "--out", str(tmp_path)],
    )
    assert out.exit_code == 0, out.output
    written = sorted(p.name for p in tmp_path.iterdir())
    assert {"backbone_PM_mode1.json", "backbone_PM_mode1.csv"} <= set(written)
    for name in written:
        assert name in out.output, f"{name} written but not listed: {out.output!r}"
    help_text = CliRunner().invoke(cli, ["backbone", "--help"], terminal_width=200).output
    for ext in {p.suffix for p in tmp_path.iterdir()}:
        assert ext in help_text, f"backbone --out help does not mention {ext}"
