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
from antpath.scenarios.config.loader import Scenario, load_scenario

#: The drive that loads (or compiles) the closed loop's kernels: three waypoints, one corner.
WARM_UP_WAYPOINTS = np.array([[0.0, 0.0], [2.0, 2.0], [4.0, 2.0]])  # [m]


def warm_up_drive(scenario: Scenario) -> None:
    """Drive ``scenario``'s robot along :data:`WARM_UP_WAYPOINTS` (the result is discarded),
    so that the controller and simulator kernels of its settings are loaded or compiled."""
    from antpath.scenarios.loop.closed_loop import drive
    from antpath.scenarios.loop.runner import rngs

    drive(scenario, WARM_UP_WAYPOINTS, rngs(scenario.seed)[1])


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
    for corners in ("smooth", "stop-turn"):  # both pursuit kernels
        warm_up_drive(load_scenario("paper_table1", [f"controller.corners='{corners}'"]))
    t2 = time.perf_counter()
    return {"planner": planner_s, "closed_loop": t2 - t1, "total": t2 - t0}
