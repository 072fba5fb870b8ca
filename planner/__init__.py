"""ACO path planning with a guidance factor on a threat grid, and its yardsticks.

Public API: :class:`Problem`, :class:`PlannerConfig`, :func:`build_graph`, :func:`plan`,
:class:`PlanResult`, the cost model in :mod:`planner.cost`, the map readers
(:func:`load_occupancy`: Moving AI, ROS map_server YAML, PGM / PNG; :func:`node_grid`), and
the smoothing stage (:func:`smooth`, :class:`SmoothingConfig`, :class:`Smoothed`) with the
dense :class:`Reference` a controller follows.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.planner.api import plan
    from antpath.planner.config import ALGORITHMS, PlannerConfig
    from antpath.planner.cost import edge_cost, node_threat, path_cost, segment_threat
    from antpath.planner.dijkstra import ExactResult, solve_exact
    from antpath.planner.errors import ConfigError, MapFormatError
    from antpath.planner.graph import Graph, build_graph
    from antpath.planner.movingai import load_map, parse_map
    from antpath.planner.occupancy import NodeGrid, OccupancyMap, load_occupancy, node_grid
    from antpath.planner.problem import Problem
    from antpath.planner.reference import Reference
    from antpath.planner.result import NO_PATH, SOLVED, History, PheromoneSnapshots, PlanResult
    from antpath.planner.smoothing import Smoothed, SmoothingConfig, smooth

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
    "PheromoneSnapshots",
    "PlanResult",
    "PlannerConfig",
    "Problem",
    "Reference",
    "Smoothed",
    "SmoothingConfig",
    "build_graph",
    "edge_cost",
    "load_map",
    "load_occupancy",
    "node_grid",
    "node_threat",
    "parse_map",
    "path_cost",
    "plan",
    "segment_threat",
    "smooth",
    "solve_exact",
]

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "ALGORITHMS": "config",
    "NO_PATH": "result",
    "SOLVED": "result",
    "ConfigError": "errors",
    "ExactResult": "dijkstra",
    "Graph": "graph",
    "History": "result",
    "MapFormatError": "errors",
    "PheromoneSnapshots": "result",
    "PlanResult": "result",
    "PlannerConfig": "config",
    "Problem": "problem",
    "Reference": "reference",
    "Smoothed": "smoothing",
    "SmoothingConfig": "smoothing",
    "build_graph": "graph",
    "edge_cost": "cost",
    "load_map": "movingai",
    "load_occupancy": "occupancy",
    "node_grid": "occupancy",
    "NodeGrid": "occupancy",
    "OccupancyMap": "occupancy",
    "node_threat": "cost",
    "parse_map": "movingai",
    "path_cost": "cost",
    "plan": "api",
    "segment_threat": "cost",
    "smooth": "smoothing",
    "solve_exact": "dijkstra",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
