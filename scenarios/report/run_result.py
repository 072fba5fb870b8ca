"""The ``antpath run`` result ``antpath plot --run`` draws: its JSON and trajectory CSV read,
and checked to be a run of the same scenario, seed, settings and plan.

Every refusal is a :class:`~antpath.scenarios.errors.ScenarioError` naming ``--run``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray


def _bad_run(path: Path, msg: str) -> Exception:
    from antpath.scenarios.errors import ScenarioError

    return ScenarioError("--run", "", f"{path}: {msg}")


#: Tracking figures of a run JSON the title shows: numbers or null.
TRACKED = ("rms_m", "final_error_m")


#: Largest tracking error a run JSON may give, m (as the trajectory CSV's coordinates).
MAX_TRACKED_M = 1e9


def _number_or_none(v: Any) -> bool:
    """True for null or a distance in [0, ``MAX_TRACKED_M``] m (the title shows it in mm)."""
    if v is None:
        return True
    return isinstance(v, int | float) and not isinstance(v, bool) and 0 <= v <= MAX_TRACKED_M


def read_run(path: Path, scenario: Any) -> tuple[dict[str, Any], NDArray[np.float64]]:
    """Read an ``antpath run`` JSON of ``scenario`` and the trajectory CSV it names.

    Parameters
    ----------
    path : pathlib.Path
        The JSON.
    scenario : Scenario
        Its scenario and seed must match the run's.

    Returns
    -------
    data : dict
        The JSON.
    driven : numpy.ndarray, shape (T, 3) or (T, 2)
        Driven positions in metres and headings in radians (when the CSV has them).

    Raises
    ------
    ScenarioError
        ``--run``: unreadable, of another scenario or seed, or without a trajectory CSV.
    """
    from antpath.inputs import InputError, read_input
    from antpath.scenarios.errors import ScenarioError, shown
    from antpath.scenarios.outputs.exports import read_csv_columns
    from antpath.scenarios.outputs.run_outputs import SETTINGS_KEY, settings_digest

    try:
        data = json.loads(read_input(path, what="run result"))
    except InputError as exc:
        raise ScenarioError("--run", "", str(exc)) from None
    except (ValueError, UnicodeDecodeError, RecursionError):  # RecursionError: [[[[...
        raise _bad_run(path, "not a JSON file") from None
    if not isinstance(data, dict) or not isinstance(data.get("scenario"), dict):
        raise _bad_run(path, "not the JSON of 'antpath run' (no scenario block)")
    sc = data["scenario"]
    if sc.get("name") != scenario.name or sc.get("seed") != scenario.seed:
        raise _bad_run(
            path,
            f"is a run of {shown(sc.get('name'))} seed {shown(sc.get('seed'))}, not of "
            f"{scenario.name!r} seed {scenario.seed}; give the same scenario, --seed and --set",
        )
    if sc.get(SETTINGS_KEY) != settings_digest(scenario):
        raise _bad_run(
            path,
            "was run with other settings than this scenario with these --set overrides"
            if isinstance(sc.get(SETTINGS_KEY), str)
            else f"records no {SETTINGS_KEY} (written by an older antpath); run it again",
        )
    files, tracking = data.get("files"), data.get("tracking")
    rel = files.get("trajectory_csv") if isinstance(files, dict) else None
    if tracking is not None and not (
        isinstance(tracking, dict) and all(_number_or_none(tracking.get(k)) for k in TRACKED)
    ):
        raise _bad_run(
            path,
            f"not the JSON of 'antpath run' (tracking: {', '.join(TRACKED)} must be null or "
            f"metres in [0, {MAX_TRACKED_M:g}])",
        )
    if not isinstance(rel, str):
        raise _bad_run(path, "names no trajectory_csv (written before run exported it); rerun")
    own = f"{scenario.name}_trajectory.csv"
    if "\0" in rel or Path(rel).name != own:  # only the run's own CSV is ever opened
        raise _bad_run(path, f"files.trajectory_csv must name the run's own {own}")
    csv = Path(path).parent / rel
    try:
        try:
            cols = read_csv_columns(csv, ("x_m", "y_m", "heading_rad"))
        except ValueError as exc:  # headings only draw the body: without them, positions
            if "'heading_rad'" not in str(exc):
                raise
            cols = read_csv_columns(csv, ("x_m", "y_m"))
    except ValueError as exc:
        raise ScenarioError("--run", "", str(exc)) from None
    return data, np.column_stack([cols[k] for k in ("x_m", "y_m", "heading_rad") if k in cols])


def check_run_plan(path: Path, data: dict[str, Any], plan: Any) -> None:
    """Refuse a run whose planned waypoints differ from ``plan``'s (other ``--set``)."""
    block = data.get("plan")
    wp = block.get("waypoints") if isinstance(block, dict) else None
    try:  # a ragged or non-numeric list is another plan too
        wp = None if wp is None else np.asarray(wp, dtype=float)
    except (TypeError, ValueError):
        wp = None
    if wp is None or wp.shape != plan.waypoints.shape or not np.allclose(wp, plan.waypoints):
        raise _bad_run(path, "its plan differs from this scenario's plan; give the same --set")


def load_run(path: Path, scenario: Any, plan: Any) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """The driven positions and tracking metrics of a run of ``scenario`` with ``plan``.

    Parameters
    ----------
    path : pathlib.Path
        The ``antpath run`` JSON.
    scenario : Scenario
    plan : PlanResult
        The plan the run must have driven.
    """
    data, driven = read_run(path, scenario)
    check_run_plan(path, data, plan)
    return driven, data.get("tracking") or {}
