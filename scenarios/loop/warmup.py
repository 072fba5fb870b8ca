"""Compile every numba kernel once, so that later runs load them from the kernel cache.

Numba compiles on first use and caches the machine code in the per-user kernel cache
(:mod:`antpath._numba`); the first run of a version pays that cost (20-60 s on 2
cores), every later run does not. ``antpath warmup`` is optional: it pays the cost up front,
e.g. in a container build or before timing benchmarks; ``antpath run`` compiles what it needs
by itself.
"""

from __future__ import annotations

import time

import numpy as np

from antpath.planner.warmup import warm_up as warm_up_planner
from antpath.scenarios.config.loader import load_scenario


def warm_up() -> dict[str, float]:
    """Compile (or load) the planner, controller and simulator kernels.

    Returns
    -------
    dict of str to float
        Wall time in seconds per part (``planner``, ``closed_loop``) and ``total``.
    """
    t0 = time.perf_counter()
    planner_s = warm_up_planner()
    t1 = time.perf_counter()
    from antpath.scenarios.loop.closed_loop import drive
    from antpath.scenarios.loop.runner import rngs

    waypoints = np.array([[0.0, 0.0], [2.0, 2.0], [4.0, 2.0]])
    for corners in ("smooth", "stop-turn"):  # both pursuit kernels
        scenario = load_scenario("paper_table1", [f"controller.corners='{corners}'"])
        drive(scenario, waypoints, rngs(scenario.seed)[1])
    t2 = time.perf_counter()
    return {"planner": planner_s, "closed_loop": t2 - t1, "total": t2 - t0}
