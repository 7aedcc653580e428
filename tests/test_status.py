"""One status vocabulary: every status rotbeam produces is a name of :mod:`rotbeam.status`."""

from __future__ import annotations

import ast
import typing
from pathlib import Path

import numpy as np
import pytest

import rotbeam
from rotbeam import status as vocabulary
from rotbeam.frequency import STATUS, period_integral_frequency, time_domain_frequency
from rotbeam.reference import signal
from rotbeam.reference.free_vibration import single_mode_free_vibration
from rotbeam.simulation.results import Status
from rotbeam.sweep import QUANTITIES

PACKAGE = Path(rotbeam.__file__).parent


def test_meanings_are_one_line_each_and_check_refuses_others():
    assert len(set(vocabulary.STATUSES)) == len(vocabulary.STATUSES)
    for name, meaning in vocabulary.MEANINGS.items():
        assert name == name.lower() and "-" not in name and " " not in name
        assert meaning and "\n" not in meaning
        assert vocabulary.describe(name) == meaning
    assert vocabulary.USABLE <= set(vocabulary.STATUSES)
    with pytest.raises(ValueError, match="solver-failed"):
        vocabulary.check("solver-failed")


def test_declared_status_sets_are_in_the_vocabulary():
    declared = {"frequency": STATUS, "simulation": typing.get_args(Status)}
    declared |= {f"sweep {q.name}": q.statuses for q in QUANTITIES.values()}
    for where, names in declared.items():
        assert set(names) <= set(vocabulary.STATUSES), where
    for q in QUANTITIES.values():
        assert q.valued <= set(q.statuses), q.name


def _is_status(node: ast.AST) -> bool:
    name = node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", "")
    return name == "status" or name.endswith("_status")


def _strings(node: ast.AST) -> list[str]:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return [node.value]
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return [s for e in node.elts for s in _strings(e)]
    return []


def _status_literals(tree: ast.AST) -> list[tuple[int, str]]:
    """String literals the code assigns to, passes as, or compares with a status."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign):
            for target in node.targets:
                if _is_status(target):
                    found += [(node.lineno, s) for s in _strings(node.value)]
                elif isinstance(target, ast.Tuple) and isinstance(node.value, ast.Tuple):
                    for t, v in zip(target.elts, node.value.elts):
                        if _is_status(t):
                            found += [(node.lineno, s) for s in _strings(v)]
        elif isinstance(node, ast.keyword) and node.arg == "status":
            found += [(node.value.lineno, s) for s in _strings(node.value)]
        elif isinstance(node, ast.Compare) and _is_status(node.left):
            for comp in node.comparators:
                found += [(node.lineno, s) for s in _strings(comp)]
    return found


def test_every_status_literal_in_the_code_is_in_the_vocabulary():
    """Read from the source: a status spelled outside the vocabulary anywhere fails."""
    bad, seen = [], set()
    for path in sorted(PACKAGE.rglob("*.py")):
        for line, value in _status_literals(ast.parse(path.read_text(encoding="utf-8"))):
            seen.add(value)
            if value not in vocabulary.MEANINGS:
                bad.append(f"{path.relative_to(PACKAGE)}:{line} {value!r}")
    assert not bad, "\n".join(bad)
    assert {"ok", "failed", "mixed", "missing"} <= seen  # the scan sees them


def test_the_scan_catches_a_stray_status():
    tree = ast.parse("status = 'solver-failed'\nif r.status in ('ok', 'unstable'): f(status='x')")
    assert sorted(v for _, v in _status_literals(tree)) == ["ok", "solver-failed", "unstable", "x"]


# --- failures produce vocabulary statuses (each result also checks it on construction)
T = np.linspace(0.0, 20.0, 2001)


def test_measurement_statuses():
    tone = np.cos(3.0 * T)
    assert signal.measure_frequency(T, tone, expected=3.0).status == vocabulary.OK
    short = signal.measure_frequency(T[:50], tone[:50], expected=3.0)
    assert short.status == vocabulary.TOO_FEW_CROSSINGS
    far = signal.measure_frequency(T, tone, expected=30.0)
    assert far.status == vocabulary.FIT_FAILED
    bad = signal.measure_frequency(T, np.where(T > 5, np.nan, tone), expected=3.0)
    assert bad.status == vocabulary.FAILED and not bad.success


def test_an_unconverged_fit_is_reported_not_used(monkeypatch):
    """least_squares stopping at its evaluation cap gives ``not_converged`` and no value."""
    monkeypatch.setattr(signal, "_MAX_NFEV", 1)
    two_tones = np.cos(3.0 * T) + 0.4 * np.cos(7.1 * T)
    m = signal.measure_frequency(T, two_tones, expected=3.05)
    assert m.status == vocabulary.NOT_CONVERGED and not m.success
    assert np.isnan(m.omega) and "not converged" in m.message


def test_frequency_statuses_are_named():
    r = period_integral_frequency([1.0, 1.0, -1.0], [0.0, -4.0, 0.0], 0.0, [0.1, 0.6, 0.1])
    assert list(r.status) == ["ok", "no_periodic_orbit", "statically_unstable"]
    eq = rotbeam.constant_speed_equation("PM", 1, speed_ratio=1.0)
    td = time_domain_frequency(eq, 0.1, periods=6, rtol=1e-13)
    assert str(td.status) == vocabulary.OK


def test_free_vibration_statuses():
    cm = single_mode_free_vibration("CM", mode=1, speed_ratio=1.5, amplitude=0.1)
    assert cm.status == vocabulary.STATICALLY_UNSTABLE
    km = single_mode_free_vibration("KM", mode=1, speed_ratio=1.0, amplitude=0.1)
    assert km.status == vocabulary.OK


def test_results_refuse_a_status_outside_the_vocabulary():
    with pytest.raises(ValueError, match="unstable"):
        signal.MeasuredFrequency(np.nan, 0, np.nan, 0.0, np.nan, "unstable", "")
