"""What the ``antpath`` commands share: loading, output checks, paths as printed, kernels.

Only light modules at the top (see :mod:`scenarios.cli.main`); the heavy ones are imported by the
function that needs them.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from antpath.scenarios.errors import safe_text
from antpath.scenarios.outputs.files import is_stdout

if TYPE_CHECKING:  # pragma: no cover
    from antpath.scenarios.config.scenario import Scenario


def inputs_of(scenario: Scenario) -> list[tuple[str, Path]]:
    """The run's input files, which no output may overwrite."""
    out = [("scenario file", scenario.source)]
    if scenario.map_file is not None:
        out.append(("occupancy map", scenario.map_file))
    image = None if scenario.occupancy is None else scenario.occupancy.image
    if image is not None and scenario.map_file is not None:  # a map_server YAML's image
        out.append(("map image", Path(image)))
    return out


def say_to(args: argparse.Namespace) -> Any:
    """Where the human-readable report goes: stderr when the JSON goes to stdout."""
    return sys.stderr if is_stdout(getattr(args, "json", None)) else sys.stdout


def scenario_of(args: argparse.Namespace) -> Scenario:
    """The scenario a command names, with its ``--set`` overrides and ``--seed``."""
    from antpath.scenarios.config.loader import load_scenario

    return load_scenario(args.scenario, args.overrides, seed=getattr(args, "seed", None), cli=True)


def display(path: Path) -> str:
    """``path`` as printed: relative to the working folder when below it, escaped."""
    if is_stdout(path):
        return "standard output"
    try:
        return safe_text(str(path.resolve().relative_to(Path.cwd())))
    except ValueError:
        return safe_text(str(path))


def rerun_command() -> str:
    """How to call the rerun viewer: ``rerun`` when on PATH, else the one beside Python."""
    if shutil.which("rerun"):
        return "rerun"
    beside = Path(sys.executable).parent / "rerun"
    return display(beside) if beside.exists() else "rerun"


def load_kernels(scenario: Scenario, snapshots: bool = True, drive: bool = False) -> None:
    """Load (or compile) the planner kernels before the plan's timer starts; say if compiled.

    ``snapshots``: also the kernel of pheromone snapshots; ``drive``: on a first use also the
    closed loop's (see :func:`runner.load_kernels`).
    """
    from antpath import _numba
    from antpath.scenarios.loop import runner

    before = _numba.compiles()
    seconds = runner.load_kernels(scenario, snapshots, drive)
    if _numba.compiles() > before:
        print(
            f"antpath: kernels compiled in {seconds:.1f} s (once per version; not in time_ms)",
            file=sys.stderr,
        )


def print_grid(scenario: Scenario, problem: object, say: Any) -> None:
    """The lattice and where start and goal went (to ``say``); a warning line for each change."""
    from antpath.scenarios.config.lattice import grid_report

    report = grid_report(scenario, problem)  # type: ignore[arg-type]  (None: built here)
    for line in report.warnings():
        print(f"antpath: warning: {line}", file=sys.stderr)
    print("\n".join(report.summary()), file=say)
