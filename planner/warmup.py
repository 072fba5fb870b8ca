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
    return time.perf_counter() - t0
