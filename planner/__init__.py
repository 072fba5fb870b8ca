"""ACO path planning with a guidance factor on a threat grid, and its yardsticks.

Public API: :class:`Problem`, :class:`PlannerConfig`, :func:`build_graph`, :func:`plan`,
:class:`PlanResult`, the cost model in :mod:`planner.cost`, and the smoothing stage
(:func:`smooth`, :class:`SmoothingConfig`, :class:`Smoothed`) with the dense
:class:`Reference` a controller follows; re-planning when the world changes
(:mod:`planner.replan`: :func:`add_threats`, :func:`remove_threats`, :func:`block_cells`,
:func:`snap_start`, :func:`with_start`, :func:`map_pheromone`, :class:`Pheromone`).
"""

from antpath.planner.api import plan
from antpath.planner.config import ALGORITHMS, PlannerConfig
from antpath.planner.cost import edge_cost, node_threat, path_cost, segment_threat
from antpath.planner.dijkstra import ExactResult, solve_exact
from antpath.planner.errors import ConfigError, MapFormatError
from antpath.planner.graph import Graph, build_graph
from antpath.planner.movingai import load_map, parse_map
from antpath.planner.problem import Problem
from antpath.planner.reference import Reference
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
    "map_pheromone",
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
