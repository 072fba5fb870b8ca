"""The Python API: load a scenario, plan it, run it - the same results the CLI prints.

Each function is a thin, typed entry to :mod:`antpath.scenarios.loop.runner` (the composition
root), so a script gets exactly what ``antpath plan`` and ``antpath run`` compute for the same
scenario, overrides and seed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from antpath.planner import PlanResult
    from antpath.scenarios.config.scenario import Scenario
    from antpath.scenarios.loop.runner import RunResult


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
    from antpath.scenarios.config.loader import load_scenario as _load

    if not isinstance(overrides, str | bytes) and isinstance(overrides, Iterable):
        overrides = tuple(overrides)  # anything else is refused by the loader, by name
    return _load(name_or_path, overrides=overrides, seed=seed)  # errors name the arguments


def _scenario(scenario: Scenario | str | Path) -> Scenario:
    """``scenario``, loaded if it names a file, with the fields a caller may have replaced
    (``dataclasses.replace``) checked as the loader checks them.

    Raises
    ------
    antpath.errors.ConfigError
        Naming the argument: not a scenario, or a ``seed`` or ``name`` the loader refuses.
    """
    import numbers
    import os

    from antpath.errors import ConfigError
    from antpath.scenarios.config.scenario import Scenario
    from antpath.scenarios.config.toml_text import check_name
    from antpath.scenarios.errors import ScenarioError, shown

    if isinstance(scenario, str | os.PathLike):
        return load_scenario(scenario)
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            "scenario",
            f"must be a Scenario (antpath.load_scenario), a scenario file or a bundled "
            f"scenario's name, got {shown(scenario)}",
        )
    seed = scenario.seed
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= seed < 2**63:
        raise ConfigError("scenario.seed", f"must be an integer in [0, 2**63), got {shown(seed)}")
    if not isinstance(scenario.name, str):
        raise ConfigError("scenario.name", f"must be a string, got {shown(scenario.name)}")
    try:
        check_name(scenario.name, "scenario")
    except ScenarioError as exc:
        raise ConfigError("scenario.name", exc.message) from None
    return scenario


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
    from antpath.scenarios.loop.runner import plan_scenario

    _, result = plan_scenario(_scenario(scenario))
    return result


def run(scenario: Scenario | str | Path, *, simulate: bool = True) -> RunResult:
    """Plan, smooth and drive the simulated robot along the plan, headless, as ``antpath run``.

    Nothing is written to disk; use :func:`antpath.scenarios.outputs.recording.write_recording` or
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
    from antpath.errors import ConfigError
    from antpath.scenarios.errors import shown
    from antpath.scenarios.loop.runner import run_scenario

    if not isinstance(simulate, bool):
        raise ConfigError("simulate", f"must be True or False, got {shown(simulate)}")
    return run_scenario(_scenario(scenario), simulate=simulate, snapshots=False)
