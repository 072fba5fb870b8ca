"""The planning graph of a scenario, its start and goal checked, errors named by file and key.

An unusable start or goal is reported with the inputs it was checked against (the nearest
threat and the safety radius or ``R``, the map file, the other end), as the scenario's file
writes them, so that a ``--set`` of one of them is said to conflict with the file's others
(:func:`scenarios.errors.from_override`).
"""

from __future__ import annotations

import numpy as np

from antpath import planner
from antpath.planner import ConfigError, Graph, build_graph
from antpath.scenarios.config.budget import check_budget
from antpath.scenarios.config.loader import Scenario, file_value
from antpath.scenarios.errors import ScenarioError


def _check_threats_off_ends(scenario: Scenario, problem: planner.Problem) -> None:
    """Refuse a threat exactly on the start or goal node (every edge from it is unusable).

    With ``safety_radius > 0`` the graph already refuses such a node; with 0 the node stays
    usable but no path can leave it, which would read as "no path" instead of naming the
    threat.
    """
    if not len(problem.threats):
        return
    for name, point in (("start", problem.start), ("goal", problem.goal)):
        x, y = problem.node_xy(problem.end_node(point))
        d = np.hypot(problem.threats[:, 0] - x, problem.threats[:, 1] - y)
        i = int(np.argmin(d))
        if d[i] <= 1e-9 * problem.grid:
            key = f"map.threats[{i}]"
            raise ScenarioError(
                str(scenario.source),
                key,
                f"map.threats[{i}] at ({problem.threats[i, 0]:g}, {problem.threats[i, 1]:g}) lies "
                f"on the {name} node ({x:g}, {y:g}); move the threat or map.{name}",
                file_value(scenario, key),
                _given(scenario, [f"map.{name}"]),
            )


def _given(scenario: Scenario, keys: list[str]) -> list[tuple[str, str]]:
    """``(key, value)`` of each of ``keys`` with a value, as the scenario's file writes it."""
    return [(k, v) for k in keys if (v := file_value(scenario, k)) is not None]


def _end_inputs(scenario: Scenario, problem: planner.Problem, key: str) -> list[str]:
    """The keys an unusable start or goal (``key``: ``map.start`` or ``map.goal``) was checked
    against (:meth:`planner.Graph.node_issue`): the map file for a blocked cell, else the
    nearest threat and the safety radius or ``R`` (the goal for a shared node)."""
    if key == "map.goal" and problem.end_node(problem.start) == problem.end_node(problem.goal):
        return ["map.start"]
    node = problem.end_node(problem.start if key == "map.start" else problem.goal)
    c, r = node % problem.nx, node // problem.nx
    if problem.blocked[r, c]:
        return ["map.occupancy"] if scenario.map.occupancy is not None else []
    fp = scenario.footprint
    if scenario.clearance.distance(problem.node_xy(node)[None, :], fp.turning)[0] < fp.turning:
        keys = ["robot.length", "robot.width", "robot.clearance"]
        return keys + (["map.occupancy"] if scenario.map.occupancy is not None else [])
    if not len(problem.threats):
        return []
    d = np.hypot(*(problem.threats - problem.node_xy(node)).T)
    i = int(np.argmin(d))
    limit = "map.safety_radius" if d[i] < problem.safety_radius else "planner.r_critical"
    return [f"map.threats[{i}]", limit]


def build_scenario_graph(scenario: Scenario) -> Graph:
    """The planning graph of a scenario, with graph errors named by file and key.

    The budget (:func:`~antpath.scenarios.config.budget.check_budget`) is checked first.
    """
    check_budget(scenario)
    problem = scenario.problem()
    _check_threats_off_ends(scenario, problem)
    try:
        return build_graph(problem, scenario.planner.r_critical)
    except ConfigError as exc:
        against = []
        if exc.field in ("map.start", "map.goal"):  # the node checks: name the other inputs
            against = _given(scenario, _end_inputs(scenario, problem, exc.field))
        raise ScenarioError(str(scenario.source), exc.field, exc.message,
                            file_value(scenario, exc.field), against) from None  # fmt: skip
