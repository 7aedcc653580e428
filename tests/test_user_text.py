"""User-facing text speaks of the physics and the commands: no tracker items, no files
outside the repository.

The help, docs, docstrings, examples and report text cite the paper (its equation, figure
and table numbers) and ``docs/errata.md``; an internal issue number or a path to the
project's private notes means nothing to a user of the package.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCANNED = ("src", "docs", "examples", "benchmarks", "tests", "README.md", "mkdocs.yml")
SUFFIXES = {".py", ".md", ".toml", ".yml", ".yaml", ".txt", ".csv", ".json", ".html", ".cfg"}
FORBIDDEN = re.compile(
    r"\bissues?\s*#?\s*\d+"  # "issue 3", "issues 4", "issue #6"
    r"|\bPAPER-NOTES\b|\bBLADE-NOTES\b"  # the project's private notes
    r"|\bshared/",  # the folder that holds them, outside the repository
    re.IGNORECASE,
)


def _files():
    for entry in SCANNED:
        path = ROOT / entry
        paths = [path] if path.is_file() else sorted(path.rglob("*"))
        for p in paths:
            if p.is_file() and p.suffix in SUFFIXES and "__pycache__" not in p.parts:
                if p.resolve() != Path(__file__).resolve():
                    yield p


def test_the_scan_sees_the_user_facing_files():
    names = {p.relative_to(ROOT).as_posix() for p in _files()}
    for must in ("README.md", "docs/theory.md", "src/rotbeam/cli/simulation.py"):
        assert must in names
    assert FORBIDDEN.search("the smooth spin-up of Issue 3")
    assert FORBIDDEN.search("see shared/PAPER-NOTES.md")
    assert not FORBIDDEN.search("eq. (36), Figs. 3-6, errata E4, tissue 3")


def test_no_tracker_items_or_outside_files_cited():
    hits = []
    for path in _files():
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            for match in FORBIDDEN.finditer(line):
                hits.append(f"{path.relative_to(ROOT)}:{n}: {match[0]!r} in {line.strip()!r}")
    assert not hits, "cite the paper or docs/errata.md instead:\n" + "\n".join(hits)
