"""ACO path planning with a guidance factor on a threat grid, and its yardsticks.

Public API: :class:`Problem`, :class:`PlannerConfig`, :func:`build_graph`, :func:`plan`,
:class:`PlanResult`, and the cost model in :mod:`planner.cost`.
"""

from pathlib import Path as _Path

from planner.api import plan
from planner.config import ALGORITHMS, PlannerConfig
from planner.cost import edge_cost, node_threat, path_cost, segment_threat
from planner.dijkstra import ExactResult, solve_exact
from planner.errors import ConfigError, MapFormatError
from planner.graph import Graph, build_graph
from planner.kernel_cache import ensure_fresh_cache
from planner.movingai import load_map, parse_map
from planner.problem import Problem
from planner.result import NO_PATH, SOLVED, History, PheromoneSnapshots, PlanResult

# Before any compiled planner function is first called (numba loads its cache then, not at
# import): drop cached kernels compiled from other sources of this package.
ensure_fresh_cache([_Path(__file__).resolve().parent], "antpath-planner-kernels.sha256")

__all__ = [
    "ALGORITHMS",
    "NO_PATH",
    "SOLVED",
    "ConfigError",
    "ExactResult",
    "Graph",
    "History",
    "MapFormatError",
    "PheromoneSnapshots",
    "PlanResult",
    "PlannerConfig",
    "Problem",
    "build_graph",
    "edge_cost",
    "ensure_fresh_cache",
    "load_map",
    "node_threat",
    "parse_map",
    "path_cost",
    "plan",
    "segment_threat",
    "solve_exact",
]
