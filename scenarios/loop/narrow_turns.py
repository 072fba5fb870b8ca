"""A second plan, with turns inside narrow passages, when the body's rules found no path.

:func:`plan_with_narrow_turns` runs when the robot fits through (the no-path reason is the
body's, :func:`antpath.planner.body.passage.unreachable_reason`) but no route of the graph
runs straight through a passage narrower than its turning disc. It plans again on the graph
whose narrow nodes keep the edges of every axis
(:func:`antpath.planner.smoothing.drivable.with_narrow_turns`) and keeps that plan only when
its smoothed reference, with straights through the passages
(:mod:`antpath.planner.smoothing.passages`), keeps the body clear everywhere
(:func:`antpath.planner.smoothing.drivable.undrivable`); else the first no-path result
stands, its message saying what was tried.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from antpath import planner
from antpath.planner import Graph, PlanResult, smooth
from antpath.planner.body.passage import DOES_NOT_FIT
from antpath.planner.exact.dijkstra import EXACT_UNREACHABLE, solve_exact
from antpath.planner.graph.build import build_graph
from antpath.planner.problem import BYTES_PER_NODE, MAX_MEMORY_BYTES
from antpath.planner.smoothing.drivable import undrivable, with_narrow_turns
from antpath.planner.smoothing.passages import passages

#: Most plans on the guide graph (each try closes the passages no straight runs through).
MAX_TRIES = 3


def wanted(graph: Graph, result: PlanResult) -> bool:
    """Whether a plan with narrow turns may find what ``result`` did not: no path on a graph
    with the default rules of the body, where a point robot would pass (the widest passage
    is measured at the nodes: on a coarse grid it may look narrower than it is)."""
    fp = graph.problem.footprint
    return (
        not result.solved
        and fp is not None
        and not fp.narrow_turns
        and result.message.startswith(DOES_NOT_FIT)
    )


def plan_with_narrow_turns(
    graph: Graph,
    result: PlanResult,
    plan: Callable[[Graph], PlanResult],
    smoothing: planner.SmoothingConfig,
) -> tuple[Graph, PlanResult]:
    """The plan on the guide graph with narrow turns when its smoothed reference is drivable,
    else ``(graph, result)`` with a message that says what was tried.

    A passage the guide's plan takes but no straight runs through (a gap narrower than the
    body that the guide's lower clearance let in) is closed and the guide planned again, at
    most :data:`MAX_TRIES` times in all.

    Parameters
    ----------
    graph, result : Graph, PlanResult
        The first graph (default rules) and its no-path result.
    plan : callable
        ``plan(graph) -> PlanResult``: the scenario's planner with its own seed.
    smoothing : SmoothingConfig
        The scenario's smoothing (the reference that is checked is the one driven).
    """
    need = 2 * graph.problem.n * BYTES_PER_NODE  # the first graph stays alive beside the guide
    if need > MAX_MEMORY_BYTES:
        return graph, _tried(result, f"a second plan that may turn inside narrow passages was "
                             f"not tried: with the first graph it would need about "
                             f"{need / 1024**3:.1f} GiB (limit {MAX_MEMORY_BYTES / 1024**3:.0f} "
                             "GiB)")  # fmt: skip
    problem = with_narrow_turns(graph.problem)
    closed = 0
    for _ in range(MAX_TRIES):
        guide = build_graph(problem, graph.r_critical)
        if solve_exact(guide).status == EXACT_UNREACHABLE:  # no need to run a colony to see it
            return graph, _tried(result, "a plan that may turn inside narrow passages finds no "
                                 "route either" + (f" once the {closed} passage(s) that no "
                                 "straight runs through are closed" if closed else ""))  # fmt: skip
        second = plan(guide)
        if not second.solved:
            return graph, result
        _, failed = passages(guide, second.waypoints)
        if failed:
            problem = replace(problem, blocked=_closed(guide, problem.blocked, failed))
            closed += len(failed)
            continue
        bad = undrivable(guide, smooth(guide, second.waypoints, smoothing))
        if bad:
            more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
            return graph, _tried(result, "a path that turns inside the narrow passage was found, "
                                 f"but its smoothed reference does not keep the robot clear at "
                                 f"{bad[0]}{more}")  # fmt: skip
        extra = {**second.extra, "narrow_turns": True, "default_rules_message": result.message}
        return guide, replace(second, extra=extra)
    return graph, _tried(result, f"no straight runs through the passages of {MAX_TRIES} plans "
                         "that may turn inside narrow passages")  # fmt: skip


def _closed(guide: Graph, blocked: np.ndarray, failed: list[np.ndarray]) -> np.ndarray:
    """``blocked`` with the passages no straight runs through closed: in each failed
    stretch the nodes nearer a wall than the body's half-width and margin (those only the
    guide's lower clearance let in), or the whole stretch when it has none."""
    assert guide.body is not None and guide.problem.footprint is not None
    need = guide.problem.footprint.inscribed
    out = np.array(blocked)
    for nodes in failed:
        tight = nodes[guide.body.clearance[nodes] < need]
        out.flat[tight if len(tight) else nodes] = True
    return out


def _tried(result: PlanResult, what: str) -> PlanResult:
    return replace(result, message=f"{result.message}; {what}")


def note(result: PlanResult) -> str | None:
    """The line a command prints on stderr when its plan turns inside a narrow passage."""
    if not result.extra.get("narrow_turns"):
        return None
    return (
        "no path keeps the default rules of the robot's body (turns only where it can turn in "
        "place); this plan turns inside a passage narrower than the turning disc, and its "
        "smoothed reference was checked to keep the body clear"
    )
