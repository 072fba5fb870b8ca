"""Compile (or load from the kernel cache) the planner kernels before any timing starts.

Numba compiles a kernel on its first call in a process, or loads it from the per-user cache
(:mod:`antpath._numba`): about a minute on 2 cores once per version, then some tens of
milliseconds per process. :func:`load_kernels` pays that on a 5 x 5 problem with the caller's
configuration, so that a plan's ``time_s`` measures the planner only; :func:`warm_up` does it
for every algorithm (``antpath warmup``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import replace

import numpy as np

from antpath.planner.api import plan
from antpath.planner.config import ALGORITHMS, PlannerConfig
from antpath.planner.problem import Problem

#: (configuration, snapshots) pairs whose kernels this process has loaded (a cache, so a
#: second call is free).
_LOADED: set[tuple[PlannerConfig, bool]] = set()


def _tiny_problem() -> Problem:
    return Problem.from_bounds(
        (0, 0, 4, 4), 1.0, threats=np.array([[2.0, 2.5]]), start=(0, 0), goal=(4, 4),
        weight=0.5, safety_radius=0.2,
    )  # fmt: skip


def load_kernels(
    config: PlannerConfig,
    snapshots: bool = True,
    parallel: bool = True,
    meanwhile: Callable[[], object] | None = None,
) -> float:
    """Load (or compile) every kernel a plan with ``config`` calls, once per process.

    Parameters
    ----------
    config : PlannerConfig
        The configuration to be timed; the same algorithm and options are run with two ants
        for two iterations on a 5 x 5 problem (``r_critical`` 0, so no node is excluded).
    snapshots : bool
        Also load the kernel of pheromone snapshots (a second plan of the 5 x 5 problem, with
        ``snapshot_every=1``); a plan keeping none, as ``antpath plan``'s, never calls it.
    parallel : bool
        On a first use, compile the colony's kernels in a second process meanwhile
        (:mod:`antpath._compile_jobs`; only when the cache has none of them yet).
    meanwhile : callable, optional
        More kernels to compile (e.g. the closed loop's) when that second process started:
        called before the warm-up plan, so that their compile overlaps the other process's.

    Returns
    -------
    float
        Wall time spent now, in seconds: most of a minute when the kernels are compiled (first use
        of a version), a few tens of milliseconds when loaded from the cache, 0.0 when this
        process has already loaded them for such a configuration.
    """
    key = replace(config, ants=2, iterations=2, r_critical=0.0)
    if (key, True) in _LOADED or (key, snapshots) in _LOADED:
        return 0.0
    from antpath import _compile_jobs

    t0 = time.perf_counter()
    jobs = _compile_jobs.compiling_colony(key, snapshots) if parallel else nullcontext(False)
    with jobs as started:
        if started and meanwhile is not None:
            meanwhile()
        plan(_tiny_problem(), key, np.random.default_rng(0))
        if snapshots:
            plan(_tiny_problem(), key, np.random.default_rng(0), snapshot_every=1)
    _LOADED.add((key, snapshots))
    return time.perf_counter() - t0


def warm_up() -> float:
    """Run every algorithm once on a 5 x 5 problem so that later calls pay no JIT cost.

    Returns
    -------
    float
        Wall time in seconds: about a minute on the first run of a version (numba compiles and
        writes the cache), a fraction of a second afterwards.
    """
    t0 = time.perf_counter()
    for algo in ALGORITHMS:
        for max_nodes in (0, 5):
            load_kernels(PlannerConfig(algorithm=algo, max_nodes=max_nodes))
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
    from antpath.planner.graph.build import build_graph
    from antpath.planner.replan import add_threats, block_cells, map_pheromone, with_start

    t0 = time.perf_counter()
    p = _tiny_problem()
    cfg = PlannerConfig(ants=2, iterations=4, r_critical=0.0)
    g = build_graph(p, 0.0)
    first = plan(p, cfg, np.random.default_rng(0), graph=g)
    g = with_start(block_cells(add_threats(g, [(2.5, 0.5)]), (3.5, 3.5, 3.6, 3.6)), 1)
    assert first.final_pheromone is not None
    warm = map_pheromone(first.final_pheromone, g)
    plan(g.problem, cfg, np.random.default_rng(0), graph=g, warm=warm, stall=1)
    return time.perf_counter() - t0
