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


def _imported_modules(path: Path) -> set[str]:
    """Dotted names of the modules a file imports (absolute imports; ``from antpath import
    planner`` counts as ``antpath.planner``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "antpath":  # from antpath import planner
                names |= {f"antpath.{a.name}" for a in node.names}
            else:
                names.add(node.module)
    return names


def _imports(path: Path) -> set[str]:
    """The packages a file imports (``antpath.planner.cost`` -> ``planner``)."""
    return {_top(m) for m in _imported_modules(path)}


def _top(module: str) -> str:
    """The package an import names: ``antpath.planner.cost`` -> ``planner``."""
    parts = module.split(".")
    return parts[1] if parts[0] == "antpath" and len(parts) > 1 else parts[0]


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_nothing_downstream(package: str) -> None:
    files = sorted((ROOT / package).rglob("*.py"))  # subpackages (planner/colony/, ...) too
    assert files
    for path in files:
        bad = _imports(path) & FORBIDDEN[package]
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_the_architecture_check_can_fail(tmp_path: Path) -> None:
    bad = tmp_path / "x.py"
    bad.write_text(
        "import pymunk\nfrom rerun import log\n"
        "from antpath.sim import x\nfrom antpath import planner\n"
    )
    assert _imports(bad) == {"pymunk", "rerun", "sim", "planner"}


def test_every_import_goes_through_the_antpath_namespace() -> None:
    # Installed, the packages exist only as antpath.<name>; a bare `import sim` would pick up
    # whatever else is called `sim` (or, from a clone, the folder by accident).
    bare = {"planner", "sim", "controller", "scenarios"}
    for path in sorted(ROOT.glob("*/**/*.py")):
        if ".venv" in path.parts or "build" in path.parts:
            continue
        for mod in _imported_modules(path):
            assert mod.split(".")[0] not in bare, f"{path.relative_to(ROOT)} imports {mod}"


#: Modules of scenarios/ that may create random generators: the runner (``rngs(seed)``) only.
MAY_SEED = {"loop/runner.py"}
_SEEDING = {"default_rng", "SeedSequence", "RandomState", "Generator", "seed", "PCG64"}


def _calls(path: Path, names: set[str]) -> set[str]:
    """Which of ``names`` a file calls (``f(...)`` or ``x.f(...)``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    called = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            if name in names:
                called.add(name)
    return called


def _seeding_calls(path: Path) -> set[str]:
    return _calls(path, _SEEDING)


def test_only_the_runner_creates_generators(tmp_path: Path) -> None:
    # The closed loop and the tuning take the generator they are given; they never seed one.
    files = sorted((ROOT / "scenarios").rglob("*.py"))
    assert any(f.relative_to(ROOT / "scenarios").as_posix() in MAY_SEED for f in files)
    for path in files:
        name = path.relative_to(ROOT / "scenarios").as_posix()
        if name not in MAY_SEED and not name.startswith("data/"):
            assert not _seeding_calls(path), f"{name} creates a generator"
    bad = tmp_path / "x.py"
    bad.write_text("import numpy as np\nrng = np.random.default_rng(3)\n")
    assert _seeding_calls(bad) == {"default_rng"}  # the check can fail


#: The module of scenarios/ that builds the controller, the simulator, the wheel PI, the pose
#: sensor and the latency compensator of a run (``ClosedLoop``, and ``WheelDrive`` for tuning).
MAY_BUILD = {"loop/closed_loop.py"}
_LOOP_PARTS = {"Simulator", "PurePursuit", "WheelPI", "PoseSensor", "LatencyCompensator"}


def test_only_the_closed_loop_builds_controller_and_simulator(tmp_path: Path) -> None:
    files = sorted((ROOT / "scenarios").rglob("*.py"))
    assert any(f.relative_to(ROOT / "scenarios").as_posix() in MAY_BUILD for f in files)
    for path in files:
        name = path.relative_to(ROOT / "scenarios").as_posix()
        if name not in MAY_BUILD:
            assert not _calls(path, _LOOP_PARTS), f"{name} builds {_calls(path, _LOOP_PARTS)}"
    bad = tmp_path / "x.py"
    bad.write_text("from antpath import sim\ns = sim.Simulator(r, g, f, p)\n")
    assert _calls(bad, _LOOP_PARTS) == {"Simulator"}  # the check can fail


def test_one_range_check_serves_every_config() -> None:
    """The configs share antpath.errors.check_range (controller and sim had a copy each)."""
    import math

    from antpath.controller.config import ControllerConfig
    from antpath.errors import ConfigError
    from antpath.planner.smoothing.smooth import SmoothingConfig
    from antpath.sim.config import RobotConfig

    copies = [
        f"{path.relative_to(ROOT)}:{node.lineno}"
        for package in ("planner", "controller", "sim")
        for path in sorted((ROOT / package).rglob("*.py"))
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
        if isinstance(node, ast.FunctionDef) and node.name == "_check"
    ]
    assert copies == []
    for build, key in (
        (lambda: ControllerConfig(cruise_speed=math.nan), "controller.cruise_speed"),
        (lambda: RobotConfig(mass=math.inf), "robot.mass"),
        (lambda: SmoothingConfig(spacing=0.0), "smoothing.spacing"),
    ):
        allowed = r"must be (.*in [\[(]|a finite number [>=]+ 0)"
        with pytest.raises(ConfigError, match=allowed) as err:
            build()
        assert err.value.field == key


#: The subpackages of ``scenarios``, lowest first: each imports only those before it (and the
#: shared ``scenarios.errors`` and ``scenarios.progress``). ``cli`` wires them all.
SCENARIO_LAYERS = ("bags", "config", "loop", "outputs", "report", "sweep", "cli")


#: The subpackages of ``planner``, lowest first, as for ``scenarios``; they share the modules
#: of the problem (``errors``, ``config``, ``cost``, ``problem``, ``result``), and the top-level
#: ``api``, ``replan`` and ``warmup`` use them all. ``exact``, ``colony`` and ``smoothing``
#: import none of each other.
PLANNER_LAYERS = ("body", "maps", "graph", "exact", "colony", "smoothing")
PLANNER_SHARED = {"errors", "config", "cost", "problem", "result"}


def _layer_imports(path: Path, package: str = "scenarios") -> set[str]:
    """The ``package`` subpackages or modules a module imports (``antpath.<package>.<sub>``)."""
    parts = (m.split(".") for m in _imported_modules(path))
    return {p[2] for p in parts if p[:2] == ["antpath", package] and len(p) > 2}


@pytest.mark.parametrize("layer", SCENARIO_LAYERS)
def test_scenario_subpackages_import_only_lower_layers(layer: str) -> None:
    allowed = {"errors", "progress", layer, *SCENARIO_LAYERS[: SCENARIO_LAYERS.index(layer)]}
    folder = ROOT / "scenarios" / layer
    bad = {
        f"{path.relative_to(ROOT)} imports scenarios.{sub}"
        for path in sorted(folder.rglob("*.py"))
        for sub in _layer_imports(path) - allowed
    }
    assert folder.is_dir() and not bad, sorted(bad)


def test_every_scenarios_module_lives_in_a_layer() -> None:
    top = {p.name for p in (ROOT / "scenarios").glob("*.py")}
    assert top == {"__init__.py", "errors.py", "progress.py"}
    subs = {p.name for p in (ROOT / "scenarios").iterdir() if p.is_dir()} - {"data", "__pycache__"}
    assert subs == set(SCENARIO_LAYERS)


@pytest.mark.parametrize("layer", PLANNER_LAYERS)
def test_planner_subpackages_import_only_lower_layers(layer: str) -> None:
    earlier = PLANNER_LAYERS[: PLANNER_LAYERS.index(layer)]
    if layer in ("colony", "smoothing"):  # siblings of exact: the graph and below
        earlier = PLANNER_LAYERS[: PLANNER_LAYERS.index("exact")]
    allowed = PLANNER_SHARED | {layer, *earlier}
    folder = ROOT / "planner" / layer
    bad = {
        f"{path.relative_to(ROOT)} imports planner.{sub}"
        for path in sorted(folder.rglob("*.py"))
        for sub in _layer_imports(path, "planner") - allowed
    }
    assert folder.is_dir() and not bad, sorted(bad)


def test_every_planner_module_is_shared_top_level_or_in_a_layer() -> None:
    top = {p.stem for p in (ROOT / "planner").glob("*.py")}
    assert top == PLANNER_SHARED | {"__init__", "api", "replan", "warmup"}
    subs = {p.name for p in (ROOT / "planner").iterdir() if p.is_dir()} - {"__pycache__"}
    assert subs == set(PLANNER_LAYERS)


#: Longest function outside the numba kernels, lines (its ``def`` line to its last line).
MAX_FUNCTION_LINES = 99
#: Longest module of the antpath packages, lines.
MAX_MODULE_LINES = 400


def _is_kernel(node: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    """A numba kernel: decorated with ``njit`` (``@njit``, ``@njit(...)``, ``@numba.njit``)."""
    for deco in node.decorator_list:
        target = deco.func if isinstance(deco, ast.Call) else deco
        name = target.attr if isinstance(target, ast.Attribute) else getattr(target, "id", "")
        if name == "njit":
            return True
    return False


def _oversized(path: Path, name: str) -> list[str]:
    """``name`` (and ``name:function``) with the module's or a function's length, for a module
    over :data:`MAX_MODULE_LINES` lines and every function (methods and nested functions
    too) over :data:`MAX_FUNCTION_LINES` lines that is not a numba kernel."""
    text = path.read_text(encoding="utf-8")
    out = []
    if (n := len(text.splitlines())) > MAX_MODULE_LINES:
        out.append(f"{name} ({n} lines)")
    for node in ast.walk(ast.parse(text, filename=str(path))):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and not _is_kernel(node):
            if (n := node.end_lineno - node.lineno + 1) > MAX_FUNCTION_LINES:
                out.append(f"{name}:{node.name} ({n} lines)")
    return out


def test_no_module_over_400_lines_and_no_function_of_100_outside_kernels(tmp_path: Path) -> None:
    found = [
        item
        for package in ("planner", "sim", "controller", "scenarios", "antpath")
        for path in sorted((ROOT / package).rglob("*.py"))
        for item in _oversized(path, path.relative_to(ROOT).as_posix())
    ]
    assert not found, "split these by idea: " + "; ".join(sorted(found))
    big = tmp_path / "x.py"  # the check can fail, and leaves kernels alone
    body = "".join(f"    x{i} = {i}\n" for i in range(99))
    big.write_text(f"def f():\n{body}\n@njit(cache=True)\ndef k():\n{body}\n" + "#\n" * 200)
    assert _oversized(big, "x.py") == ["x.py (403 lines)", "x.py:f (100 lines)"]
