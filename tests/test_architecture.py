"""Dependencies run one way: description -> modes -> coefficients -> models -> analyses ->
sweeps -> figures -> studies -> command line. Read from the source (every import,
including the lazy ones inside functions), so a cycle held together by a lazy import is
caught too."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import rotbeam

PACKAGE = Path(rotbeam.__file__).parent

LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    (
        "foundation",
        ("errors", "limits", "_validate", "_typing", "quadrature", "status", "io", "results"),
    ),
    ("description", ("blade",)),  # beam and blade descriptions and their readers
    ("modes", ("modes",)),  # closed-form and finite-element modes, MAC, Campbell
    ("coefficients", ("coefficients",)),  # betas and tensors from any modal basis
    ("models", ("models",)),  # Table 1 as data, the generalized model, linear frequencies
    ("analyses", ("simulation", "frequency", "response", "nnm", "reference")),
    ("sweeps", ("sweep",)),  # many analyses over a grid, labelled results
    ("figures", ("plots",)),
    ("studies", ("studies",)),  # the paper and a blade: compute, draw, report
    ("command line", ("cli", "__main__")),
)
"""Layer name and the modules or packages in it (relative to ``rotbeam``); a module
belongs to the longest listed prefix of its name. A new module must be placed here."""


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        out[".".join(parts)] = (path, is_package)
    return out


MODULES = _modules()


def _imports(name: str) -> set[str]:
    """The rotbeam modules ``name`` imports (relative to ``rotbeam``; "" is the root)."""
    path, is_package = MODULES[name]
    here = ["rotbeam", *name.split(".")] if name else ["rotbeam"]
    package = here if is_package else here[:-1]
    found = set()

    def add(target: str) -> bool:
        rel = target.removeprefix("rotbeam").removeprefix(".")
        if target.split(".")[0] == "rotbeam" and rel in MODULES:
            found.add(rel)
            return True
        return False

    tree = ast.parse(path.read_text(encoding="utf-8"))
    enclosing = {}  # import node -> innermost function around it
    for func in ast.walk(tree):
        if isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in ast.walk(func):
                enclosing[id(inner)] = func.name
    for node in ast.walk(tree):
        if _plots_itself(node, enclosing.get(id(node)), package):
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                target = ".".join(base + (node.module.split(".") if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                # ``from pkg import sub`` imports the submodule when there is one
                if not add(f"{target}.{alias.name}"):
                    add(target)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
    found.discard(name)
    return found


def _plots_itself(node: ast.AST, function: str | None, package: list[str]) -> bool:
    """A result's own ``plot`` method importing the figure code on use.

    The one sanctioned upward import: results that plot themselves (as the style
    guide asks) keep the figure code in ``plots/`` and import it only inside a
    method named ``plot``, so the analysis never loads Matplotlib.
    """
    if function != "plot" or not isinstance(node, ast.ImportFrom):
        return False
    if node.level:
        base = package[: len(package) - (node.level - 1)]
        target = ".".join(base + (node.module.split(".") if node.module else []))
    else:
        target = node.module or ""
    return target == "rotbeam.plots" or target.startswith("rotbeam.plots.")


GRAPH = {name: _imports(name) for name in MODULES}


def _layer(name: str) -> int | None:
    best, level = -1, None
    for i, (_, members) in enumerate(LAYERS):
        for m in members:
            if (name == m or name.startswith(m + ".")) and len(m) > best:
                best, level = len(m), i
    return level


def _unit(name: str) -> str:
    return name.split(".")[0]


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_every_module_has_a_layer():
    missing = [m for m in MODULES if m and _layer(m) is None]
    assert not missing, f"place these modules in LAYERS: {missing}"


def test_no_module_imports_a_higher_layer():
    bad = [
        f"{m} ({LAYERS[_layer(m)][0]}) imports {d} ({LAYERS[_layer(d)][0]})"
        for m, deps in GRAPH.items()
        if m  # the root package is the facade: it re-exports from every layer
        for d in sorted(deps)
        if d and _layer(m) is not None and _layer(d) is not None and _layer(d) > _layer(m)
    ]
    assert not bad, "\n".join(bad)


def test_no_cycles_among_subpackages():
    units = {}
    for m, deps in GRAPH.items():
        if m:
            units.setdefault(_unit(m), set()).update(_unit(d) for d in deps if d)
    for u, deps in units.items():
        deps.discard(u)
    assert _cycles(units) == []


def test_no_cycles_among_modules():
    """Not even inside a package (a lazy import inside a function counts)."""
    assert _cycles({m: {d for d in deps if d} for m, deps in GRAPH.items() if m}) == []


def test_the_checker_sees_imports():
    """The parser finds a lazy import, a relative import of a submodule and a package
    import, so the tests above cannot pass by seeing nothing."""
    assert "reference.signal" in GRAPH["reference.free_vibration"]
    assert "simulation._kernel" in GRAPH["simulation.spinup"]  # from . import _kernel
    assert "response" in GRAPH["frequency.curves"]  # lazy, inside a function
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _layer("simulation._kernel") == _layer("simulation") > _layer("models")
    plot_method = ast.parse("def plot(self):\n    from ..plots.x import f\n").body[0].body[0]
    assert _plots_itself(plot_method, "plot", ["rotbeam", "blade"])
    assert not _plots_itself(plot_method, "spin_up", ["rotbeam", "blade"])


@pytest.mark.parametrize("name", sorted(rotbeam._LAZY))
def test_lazy_exports_resolve(name):
    """Every name ``rotbeam`` exports lazily exists where the table says."""
    module = importlib.import_module(f"rotbeam.{rotbeam._LAZY[name]}")
    assert hasattr(module, name)


ANALYSES = ("simulation", "frequency", "response", "nnm", "reference")

ANALYSIS_USES: dict[tuple[str, str], str] = {
    ("frequency", "response"): "the 'hb' backbone of eq. (38) is the harmonic balance's",
    ("frequency", "nnm"): "a blade's N-mode nonlinear frequency is its nonlinear normal mode",
    ("nnm", "response"): "NNMs are solved with the harmonic balance, continuation and Floquet "
    "machinery of the forced response (one implementation)",
    ("reference", "simulation"): "the exact beam is timed like the models (spectra) and driven "
    "by the same prescribed spin-up",
    ("reference", "frequency"): "the adjudication compares the exact beam with the models' "
    "nonlinear frequencies",
    ("reference", "nnm"): "the adjudication on nonlinear normal modes starts the exact beam on "
    "the models' NNM",
    ("reference", "response"): "the initial state of the exact beam takes the HB orbit's shape",
}
"""The only places one analysis package builds on another, each with its reason; any other
import between analyses is a layering error."""


def test_analyses_stack_only_where_a_reason_is_written():
    found = set()
    for m, deps in GRAPH.items():
        if _unit(m) in ANALYSES:
            for d in deps:
                if d and _unit(d) in ANALYSES and _unit(d) != _unit(m):
                    found.add((_unit(m), _unit(d)))
    unexplained = sorted(found - set(ANALYSIS_USES))
    assert not unexplained, f"analysis imports without a written reason: {unexplained}"
    stale = sorted(set(ANALYSIS_USES) - found)
    assert not stale, f"reasons for imports that no longer exist: {stale}"


def _private_imports() -> list[str]:
    """``from rotbeam.x import _name`` where ``_name`` is not a module: a private name
    reached from another module."""
    out = []
    for name, (path, is_package) in MODULES.items():
        here = ["rotbeam", *name.split(".")] if name else ["rotbeam"]
        package = here if is_package else here[:-1]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.ImportFrom):
                continue
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                target = ".".join(base + (node.module.split(".") if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "rotbeam":
                continue
            rel = target.removeprefix("rotbeam").removeprefix(".")
            for alias in node.names:
                sub = f"{rel}.{alias.name}" if rel else alias.name
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    if sub not in MODULES:
                        out.append(f"{name} imports {alias.name} from {rel}")
    return out


def test_no_private_name_is_imported_across_modules():
    assert _private_imports() == []


@pytest.mark.parametrize("name", sorted(m for m in MODULES if m and m != "__main__"))
def test_every_module_imports_by_its_own_name(name):
    """``import rotbeam.x.y`` gives that module, and ``rotbeam.x`` keeps the submodule
    ``y`` under its own name (no function or class bound over a submodule)."""
    module = importlib.import_module(f"rotbeam.{name}")
    assert module.__name__ == f"rotbeam.{name}"
    parent_name, _, last = f"rotbeam.{name}".rpartition(".")
    parent = importlib.import_module(parent_name)
    assert getattr(parent, last) is module


def test_models_layer_imports_without_numba():
    """``import rotbeam`` and every module up to the models layer load no Numba (compiled
    code belongs to the analyses), so the description-to-models pipeline starts fast."""
    import subprocess
    import sys

    light = [m for m in MODULES if m and _layer(m) <= _layer("models")]
    code = (
        "import sys, importlib\n"
        f"for m in {light!r}: importlib.import_module('rotbeam.' + m)\n"
        "import rotbeam\n"
        "print('numba' in sys.modules, 'matplotlib' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"], out.stdout + out.stderr
