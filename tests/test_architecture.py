"""Data flows one way: scenario -> planner -> controller + sim -> metrics -> recording.

The library packages must not import what sits downstream of them: the planner knows nothing
of pymunk, rerun or the simulator; the controller sees robot states, never pymunk bodies; the
simulator knows no controller, planner or recorder; only ``scenarios`` wires them together.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

FORBIDDEN = {
    "planner": {"pymunk", "rerun", "sim", "controller", "scenarios", "matplotlib"},
    "controller": {"pymunk", "rerun", "sim", "planner", "scenarios", "matplotlib"},
    "sim": {"rerun", "controller", "planner", "scenarios", "matplotlib"},
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_nothing_downstream(package: str) -> None:
    files = sorted((ROOT / package).glob("*.py"))
    assert files
    for path in files:
        bad = _imports(path) & FORBIDDEN[package]
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_the_architecture_check_can_fail(tmp_path: Path) -> None:
    bad = tmp_path / "x.py"
    bad.write_text("import pymunk\nfrom rerun import log\n")
    assert _imports(bad) == {"pymunk", "rerun"}
