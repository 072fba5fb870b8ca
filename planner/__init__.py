"""ACO path planning with a guidance factor on a threat grid, and its yardsticks.

Public API: :class:`Problem`, :class:`PlannerConfig`, :func:`build_graph`, :func:`plan`,
:class:`PlanResult`, the cost model in :mod:`planner.cost`, the map readers
(:func:`load_occupancy`: Moving AI, ROS map_server YAML, PGM / PNG; :func:`node_grid`), and
the smoothing stage (:func:`smooth`, :class:`SmoothingConfig`, :class:`Smoothed`) with the
dense :class:`Reference` a controller follows, and re-planning when the world changes
(:mod:`planner.replan`: :func:`add_threats`, :func:`remove_threats`, :func:`block_cells`,
:func:`snap_start`, :func:`with_start`, :func:`map_pheromone`, :class:`Pheromone`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.planner.api import plan
    from antpath.planner.config import ALGORITHMS, PlannerConfig
    from antpath.planner.cost import edge_cost, node_threat, path_cost, segment_threat
    from antpath.planner.errors import ConfigError, MapFormatError
    from antpath.planner.exact.dijkstra import ExactResult, solve_exact
    from antpath.planner.graph.build import Graph, build_graph
    from antpath.planner.maps.movingai import load_map, parse_map
    from antpath.planner.maps.occupancy import NodeGrid, OccupancyMap, load_occupancy, node_grid
    from antpath.planner.problem import Problem
    from antpath.planner.replan import (
        add_threats,
        block_cells,
        map_pheromone,
        remove_threats,
        snap_start,
        with_start,
    )
    from antpath.planner.result import (
        NO_PATH,
        SOLVED,
        History,
        Pheromone,
        PheromoneSnapshots,
        PlanResult,
    )
    from antpath.planner.smoothing.reference import Reference
    from antpath.planner.smoothing.smooth import Smoothed, SmoothingConfig, smooth

__all__ = [
    "ALGORITHMS",
    "NO_PATH",
    "SOLVED",
    "ConfigError",
    "ExactResult",
    "Graph",
    "History",
    "MapFormatError",
    "NodeGrid",
    "OccupancyMap",
    "Pheromone",
    "PheromoneSnapshots",
    "PlanResult",
    "PlannerConfig",
    "Problem",
    "Reference",
    "Smoothed",
    "SmoothingConfig",
    "add_threats",
    "block_cells",
    "build_graph",
    "edge_cost",
    "load_map",
    "load_occupancy",
    "map_pheromone",
    "node_grid",
    "node_threat",
    "parse_map",
    "path_cost",
    "plan",
    "remove_threats",
    "segment_threat",
    "smooth",
    "snap_start",
    "solve_exact",
    "with_start",
]

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "ALGORITHMS": "config",
    "NO_PATH": "result",
    "SOLVED": "result",
    "ConfigError": "errors",
    "ExactResult": "exact.dijkstra",
    "Graph": "graph.build",
    "History": "result",
    "MapFormatError": "errors",
    "Pheromone": "result",
    "PheromoneSnapshots": "result",
    "PlanResult": "result",
    "PlannerConfig": "config",
    "Problem": "problem",
    "Reference": "smoothing.reference",
    "Smoothed": "smoothing.smooth",
    "SmoothingConfig": "smoothing.smooth",
    "build_graph": "graph.build",
    "edge_cost": "cost",
    "load_map": "maps.movingai",
    "load_occupancy": "maps.occupancy",
    "node_grid": "maps.occupancy",
    "NodeGrid": "maps.occupancy",
    "OccupancyMap": "maps.occupancy",
    "node_threat": "cost",
    "parse_map": "maps.movingai",
    "path_cost": "cost",
    "plan": "api",
    "segment_threat": "cost",
    "smooth": "smoothing.smooth",
    "solve_exact": "exact.dijkstra",
    "add_threats": "replan",
    "block_cells": "replan",
    "map_pheromone": "replan",
    "remove_threats": "replan",
    "snap_start": "replan",
    "with_start": "replan",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
