"""The scenario's world: its map as the simulator's geometry, its events applied to the known
graph, and the body's clearance to that world along a drive."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath.planner import Graph
from antpath.planner.body.footprint import closest_pose
from antpath.planner.replan import add_threats, block_cells, covered_rect, remove_threats
from antpath.scenarios.config.events import EventConfig
from antpath.scenarios.config.loader import Scenario
from antpath.sim import WorldGeometry, world_geometry


def scenario_geometry(scenario: Scenario) -> WorldGeometry:
    """Posts, merged occupancy boxes and walls of a scenario's map: its blocked cells at the
    map's own resolution inside the map's outer edges (whatever grid plans on it); without a
    map, the walls half a cell beyond the outer nodes."""
    m = scenario.map
    field = scenario.clearance
    posts = np.array(m.threats, dtype=float).reshape(-1, 2)
    if field.blocked is not None or scenario.occupancy is not None:
        x0, y0, x1, y1 = field.extent
        if field.blocked is not None:
            cells, res = field.blocked, field.res
        else:  # a map without a blocked cell
            cells, res = np.zeros((1, 1), dtype=bool), min(x1 - x0, y1 - y0)
        return world_geometry(
            grid=res,
            origin=(x0 + 0.5 * res, y0 + 0.5 * res),
            shape=cells.shape,
            posts=posts,
            post_radius=m.threat_radius,
            blocked=cells,
            extent=field.extent,
        )
    problem = scenario.problem()
    return world_geometry(
        grid=m.grid,
        origin=(problem.xmin, problem.ymin),
        shape=(problem.ny, problem.nx),
        posts=posts,
        post_radius=m.threat_radius,
        blocked=None,
    )


def apply_event(graph: Graph, scenario: Scenario, ev: EventConfig) -> Graph:
    """``graph`` updated for event ``ev`` of ``scenario`` (:mod:`planner.replan`)."""
    if ev.add_threat is not None:
        return add_threats(graph, [ev.add_threat])
    if ev.remove_threat is not None:
        x, y = scenario.map.threats[ev.remove_threat]
        idx = np.flatnonzero(np.hypot(*(graph.problem.threats - (x, y)).T) < 1e-9)
        return remove_threats(graph, idx[:1])
    assert ev.block is not None
    return block_cells(graph, ev.block)


def wall_clearance_along(
    scenario: Scenario,
    t: NDArray[np.float64],
    xy: NDArray[np.float64],
    heading: NDArray[np.float64],
) -> float:
    """The body's smallest clearance to the map's blocked cells and walls along a drive, m
    (blocks that events add counted from their time on)."""
    r = scenario.robot
    field = scenario.clearance
    best = closest_pose(field, r.length, r.width, xy, heading)[1]
    problem = None
    for ev in sorted(scenario.events, key=lambda e: e.time):
        if ev.block is None:
            continue
        problem = problem or scenario.problem()
        box = covered_rect(problem, ev.block)
        if box is None:
            continue
        field = field.with_box(box)
        later = t >= ev.time
        if later.any():
            best = min(best, closest_pose(field, r.length, r.width, xy[later], heading[later])[1])
    return best
