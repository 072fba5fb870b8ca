"""The Python API: load a scenario, plan it, run it - the same results the CLI prints.

Each function is a thin, typed entry to :mod:`antpath.scenarios.runner` (the composition
root), so a script gets exactly what ``antpath plan`` and ``antpath run`` compute for the same
scenario, overrides and seed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from antpath.planner import PlanResult
    from antpath.scenarios.loader import Scenario
    from antpath.scenarios.runner import RunResult


def load_scenario(
    name_or_path: str | Path,
    overrides: Sequence[str] = (),
    seed: int | None = None,
) -> Scenario:
    """Read, override and validate a scenario file (or a bundled scenario by name).

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A TOML file, or the name of a bundled scenario (``antpath list``).
    overrides : sequence of str
        ``key=value`` strings as for ``--set``, e.g. ``"cost.weight=0.99"``.
    seed : int, optional
        Replaces the scenario's ``seed``.

    Returns
    -------
    Scenario
        The validated, frozen scenario.

    Raises
    ------
    antpath.scenarios.ScenarioError
        For anything invalid, naming the file and the key (a ``ValueError``).
    """
    from antpath.scenarios.loader import load_scenario as _load

    if not isinstance(overrides, str | bytes) and isinstance(overrides, Iterable):
        overrides = tuple(overrides)  # anything else is refused by the loader, by name
    return _load(name_or_path, overrides=overrides, seed=seed)


def _scenario(scenario: Scenario | str | Path) -> Scenario:
    from antpath.scenarios.loader import Scenario

    return scenario if isinstance(scenario, Scenario) else load_scenario(scenario)


def plan(scenario: Scenario | str | Path) -> PlanResult:
    """Plan a scenario with its own seed, as ``antpath plan`` does.

    Parameters
    ----------
    scenario : Scenario, str or pathlib.Path
        A loaded scenario, or anything :func:`load_scenario` accepts.

    Returns
    -------
    PlanResult
        ``status`` (``"solved"`` or ``"no_path"``), ``waypoints`` (N x 2, metres), ``cost``,
        ``length`` (m), ``optimal_cost`` (the exact solver's), ``history`` and more.
    """
    from antpath.scenarios.runner import plan_scenario

    _, result = plan_scenario(_scenario(scenario))
    return result


def run(scenario: Scenario | str | Path, *, simulate: bool = True) -> RunResult:
    """Plan, smooth and drive the simulated robot along the plan, headless, as ``antpath run``.

    Nothing is written to disk; use :func:`antpath.scenarios.recording.write_recording` or
    ``RunResult.to_dict()`` for outputs.

    Parameters
    ----------
    scenario : Scenario, str or pathlib.Path
        A loaded scenario, or anything :func:`load_scenario` accepts.
    simulate : bool
        Drive the robot (default); False plans only.

    Returns
    -------
    RunResult
        ``plan`` (PlanResult, the grid plan of record), ``smoothed`` (the smoothed path:
        ``reference``, ``length``, ``cost``, corner counts), ``drive`` (the closed-loop result
        with ``metrics``: tracking errors in metres, to the reference the robot followed) and
        ``to_dict()`` (the JSON the CLI writes).
    """
    from antpath.scenarios.runner import run_scenario

    return run_scenario(_scenario(scenario), simulate=simulate, snapshots=False)
