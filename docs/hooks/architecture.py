"""MkDocs hook: the architecture page's layer table and import graph, read from the code.

``docs/architecture.md`` holds two placeholders, ``<!-- layers -->`` and
``<!-- import-graph -->``. When the site is built they become tables computed from the
source as it is: the layers of ``tests/test_architecture.py`` (the one definition, which
the test suite enforces) with each package's modules and lines, and the packages each
package imports (every import, lazy ones too). The page can therefore never describe a
layout the code does not have.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any

_ROOT = Path(__file__).resolve().parents[2]


def _architecture() -> Any:
    spec = importlib.util.spec_from_file_location(
        "rotbeam_architecture", _ROOT / "tests" / "test_architecture.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _lines(path: Path) -> int:
    return sum(1 for _ in path.open(encoding="utf-8"))


def layer_table(arch: Any) -> str:
    """Markdown: layer, its packages and modules, and their source lines."""
    rows = ["| layer | package or module | modules | lines |", "|---|---|---|---|"]
    for layer, members in arch.LAYERS:
        for member in members:
            files = [
                path
                for name, (path, _) in arch.MODULES.items()
                if name == member or name.startswith(member + ".")
            ]
            if not files:
                continue
            label = f"`{member}/`" if any(p.name == "__init__.py" for p in files) else f"`{member}`"
            rows.append(f"| {layer} | {label} | {len(files)} | {sum(map(_lines, files))} |")
    total = sum(_lines(path) for path, _ in arch.MODULES.values())
    rows.append(f"| | **all of `src/rotbeam`** | {len(arch.MODULES)} | {total} |")
    return "\n".join(rows)


def import_table(arch: Any) -> str:
    """Markdown: each top-level package and the packages it imports, in layer order."""
    units: dict[str, set[str]] = {}
    for module, deps in arch.GRAPH.items():
        if not module:
            continue
        unit = arch._unit(module)
        units.setdefault(unit, set()).update(arch._unit(d) for d in deps if d)
    order = [m for _, members in arch.LAYERS for m in members if m in units]
    rows = ["| package | layer | imports |", "|---|---|---|"]
    for unit in order:
        deps = sorted(units[unit] - {unit}, key=lambda d: (arch._layer(d) or 0, d))
        layer = arch.LAYERS[arch._layer(unit)][0]
        rows.append(f"| `{unit}` | {layer} | {', '.join(f'`{d}`' for d in deps) or '-'} |")
    return "\n".join(rows)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """Fill the architecture page's placeholders (other pages pass through)."""
    if "<!-- layers -->" not in markdown and "<!-- import-graph -->" not in markdown:
        return markdown
    arch = _architecture()
    return markdown.replace("<!-- layers -->", layer_table(arch)).replace(
        "<!-- import-graph -->", import_table(arch)
    )
