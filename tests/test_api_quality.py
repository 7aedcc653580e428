"""The public API: a clean namespace, numpydoc docstrings and type hints.

"Public" is what a user can import by its documented name: ``rotbeam.__all__`` and the
``__all__`` of every subpackage and top-level module (computed here, so a new one is
checked as soon as it exists; the CLI is documented by its help text, see
test_cli_help.py), with the public methods of those classes. Each function, class and method
needs a numpydoc docstring whose Parameters section matches its signature and, if it
returns a value, a Returns section (checked by ``numpydoc.validate``), and type hints on
every parameter and the return value. mypy checks the whole package against those hints
(configuration: ``[tool.mypy]`` in pyproject.toml). numpydoc and mypy come with the
``test`` extra; each check is skipped with the reason when its tool is missing.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import subprocess
import sys
import types
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

import rotbeam

ROOT = Path(__file__).resolve().parents[1]

# numpydoc.validate codes checked (numpydoc's documentation lists them all):
CHECKS = {
    "GL08": "no docstring",
    "SS01": "no summary line",
    "PR01": "a parameter of the signature is not documented",
    "PR02": "a documented parameter is not in the signature",
    "PR03": "parameters documented in another order than the signature",
    "PR04": "a parameter has no type",
    "PR07": "a parameter has no description",
    "RT01": "returns a value but has no Returns section",
    "RT03": "the return value has no description",
}


def _packages() -> Iterator[types.ModuleType]:
    yield rotbeam
    for info in pkgutil.iter_modules(rotbeam.__path__, "rotbeam."):
        name = info.name.rsplit(".", 1)[1]
        if not name.startswith("_") and name not in ("cli", "__main__"):
            yield importlib.import_module(info.name)


def _public() -> dict[str, Callable]:
    """Import path -> object, for every public function, class and method."""
    found: dict[str, Callable] = {}
    for package in _packages():
        for name in getattr(package, "__all__", ()):
            obj = getattr(package, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue  # constants and tables are data, documented where defined
            if not getattr(obj, "__module__", "").startswith("rotbeam"):
                continue
            path = f"{obj.__module__}.{obj.__qualname__}"
            found.setdefault(path, obj)
            if inspect.isclass(obj):
                for attr, value in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if isinstance(value, (classmethod, staticmethod)):
                        value = value.__func__
                    if inspect.isfunction(value):
                        found.setdefault(f"{path}.{attr}", value)
    return found


def test_package_namespace_is_the_public_surface():
    """``dir(rotbeam)`` lists the public names and the loaded submodules, nothing else."""
    assert not hasattr(rotbeam, "annotations")  # no leaked ``from __future__`` binding
    public = {n for n in dir(rotbeam) if not n.startswith("_")}
    stray = {
        n
        for n in public - set(rotbeam.__all__)
        if not isinstance(getattr(rotbeam, n), types.ModuleType)
    }
    assert not stray, f"names in dir(rotbeam) that are not in rotbeam.__all__: {sorted(stray)}"
    assert set(rotbeam.__all__) <= public


def test_public_set_is_complete():
    public = _public()
    for path in (
        "rotbeam.models.single.hub_beam_model",
        "rotbeam.models.single.HubBeamModel.accelerations",
        "rotbeam.simulation.spinup.spin_up_many",
        "rotbeam.response.forced.frequency_response",
    ):
        assert path in public, path
    assert len(public) > 100


def test_public_api_has_numpydoc_docstrings():
    validate = pytest.importorskip(
        "numpydoc.validate", reason="numpydoc not installed (pip install '.[test]')"
    ).validate
    problems = []
    for path, obj in sorted(_public().items()):
        # a Protocol has no constructor to document: its signature is (*args, **kwargs)
        protocol = inspect.isclass(obj) and getattr(obj, "_is_protocol", False)
        for code, message in validate(path)["errors"]:
            if code in CHECKS and not (protocol and code in ("PR01", "PR02")):
                problems.append(f"{path}: {code} {message}")
    assert not problems, (
        f"{len(problems)} numpydoc problems in the public API "
        f"(checks: {', '.join(sorted(CHECKS))}):\n" + "\n".join(problems)
    )


def test_public_api_has_type_hints():
    problems = []
    for path, obj in sorted(_public().items()):
        if inspect.isclass(obj):
            continue  # a dataclass's fields are annotated by construction; methods are listed
        sig = inspect.signature(obj)
        for name, p in sig.parameters.items():
            if name in ("self", "cls") and p.annotation is inspect.Parameter.empty:
                continue
            if p.annotation is inspect.Parameter.empty:
                problems.append(f"{path}: parameter {name!r} has no type hint")
        if sig.return_annotation is inspect.Signature.empty:
            problems.append(f"{path}: no return type hint")
    assert not problems, "\n".join(problems)


def test_mypy_is_clean():
    pytest.importorskip("mypy", reason="mypy not installed (pip install '.[test]')")
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
