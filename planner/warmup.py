"""Compile (or load from numba's on-disk cache) every planner kernel before timing starts."""

from __future__ import annotations

import time

import numpy as np
from antpath.planner.api import plan
from antpath.planner.config import ALGORITHMS, PlannerConfig
from antpath.planner.problem import Problem


def warm_up() -> float:
    """Run every algorithm once on a 5 x 5 problem so that later calls pay no JIT cost.

    Returns
    -------
    float
        Wall time in seconds: a few seconds on the first run after a code change (numba
        compiles and writes its cache), a fraction of a second afterwards.
    """
    t0 = time.perf_counter()
    p = Problem.from_bounds(
        (0, 0, 4, 4), 1.0, threats=np.array([[2.0, 2.5]]), start=(0, 0), goal=(4, 4),
        weight=0.5, safety_radius=0.2,
    )  # fmt: skip
    for algo in ALGORITHMS:
        for max_nodes in (0, 5):
            cfg = PlannerConfig(algorithm=algo, ants=2, iterations=2, r_critical=0.0,
                                max_nodes=max_nodes)  # fmt: skip
            plan(p, cfg, np.random.default_rng(0))
    warm_up_replan()
    return time.perf_counter() - t0


def warm_up_replan() -> float:
    """Load the re-planning kernels (graph updates, warm start) on a 5 x 5 problem.

    The re-planner calls this before a run with events, so that the compute time it reports
    for the first re-plan is planning, not loading machine code.

    Returns
    -------
    float
        Wall time in seconds.
    """
    from antpath.planner.graph import build_graph
    from antpath.planner.replan import add_threats, block_cells, map_pheromone, with_start

    t0 = time.perf_counter()
    p = Problem.from_bounds(
        (0, 0, 4, 4), 1.0, threats=np.array([[2.0, 2.5]]), start=(0, 0), goal=(4, 4),
        weight=0.5, safety_radius=0.2,
    )  # fmt: skip
    cfg = PlannerConfig(ants=2, iterations=4, r_critical=0.0)
    g = build_graph(p, 0.0)
    first = plan(p, cfg, np.random.default_rng(0), graph=g)
    g = with_start(block_cells(add_threats(g, [(2.5, 0.5)]), (3.5, 3.5, 3.6, 3.6)), 1)
    assert first.final_pheromone is not None
    warm = map_pheromone(first.final_pheromone, g)
    plan(g.problem, cfg, np.random.default_rng(0), graph=g, warm=warm, stall=1)
    return time.perf_counter() - t0
