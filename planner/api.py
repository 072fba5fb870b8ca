"""``plan``: run one planner on a problem and price its path against the exact optimum."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from antpath.planner.body.passage import unreachable_reason
from antpath.planner.colony.run import ColonyOutcome, run_colony
from antpath.planner.config import PlannerConfig
from antpath.planner.cost import path_cost
from antpath.planner.exact.dijkstra import EXACT_UNREACHABLE, ExactResult, solve_exact
from antpath.planner.graph.build import Graph, build_graph
from antpath.planner.problem import Problem
from antpath.planner.result import NO_PATH, SOLVED, History, Pheromone, PlanResult

#: Relative tolerance between ``path_cost`` and the sum of the graph's edge costs.
_PRICE_RTOL = 1e-9


def _empty_history() -> History:
    z = np.zeros(0)
    return History(z, z.copy(), z.copy())


def _priced(graph: Graph, nodes: np.ndarray, edge_sum: float) -> tuple[float, float, float]:
    """Price ``nodes`` with :func:`planner.cost.path_cost` and check it against the graph."""
    p = graph.problem
    cost, length, threat = path_cost(graph.path_xy(nodes), p.threats, p.weight)
    if not math.isclose(cost, edge_sum, rel_tol=_PRICE_RTOL, abs_tol=1e-12):
        raise RuntimeError(
            f"internal error: path_cost gives {cost!r} but the graph's edges sum to {edge_sum!r}"
        )
    return cost, length, threat


def _path_fields(graph: Graph, nodes: np.ndarray, edge_sum: float) -> dict[str, Any]:
    """The ``PlanResult`` fields of a found path, priced by :func:`_priced`."""
    cost, length, threat = _priced(graph, nodes, edge_sum)
    return {"status": SOLVED, "nodes": nodes, "waypoints": graph.path_xy(nodes), "cost": cost,
            "length": length, "threat_cost": threat}  # fmt: skip


def _no_path_fields(message: str) -> dict[str, Any]:
    """The ``PlanResult`` fields when there is no path, with the reason."""
    return {"status": NO_PATH, "nodes": np.zeros(0, np.int64), "waypoints": np.zeros((0, 2)),
            "cost": math.inf, "length": math.inf, "threat_cost": math.inf, "gap": math.inf,
            "best_iteration": 0, "message": message}  # fmt: skip


def _gap(cost: float, optimum: float) -> float:
    """``cost / optimum - 1``, never negative.

    A colony's path obeys the same node and length limits as the exact optimum, so it cannot
    be cheaper; a gap in ``[-_PRICE_RTOL, 0)`` is the rounding of two sums of the same edge
    costs (added in a different order) and is reported as 0.0. Anything below that is a
    bug and raises.
    """
    if not (math.isfinite(cost) and math.isfinite(optimum)):
        return math.inf
    if optimum == 0.0:
        return 0.0 if cost == 0.0 else math.inf
    gap = cost / optimum - 1.0
    if gap < -_PRICE_RTOL:
        raise RuntimeError(
            f"internal error: a path of cost {cost!r} beats the exact optimum {optimum!r}"
        )
    return max(gap, 0.0)


def plan(
    problem: Problem,
    config: PlannerConfig,
    rng: np.random.Generator,
    *,
    graph: Graph | None = None,
    snapshot_every: int = 0,
    progress: Callable[[int, int], None] | None = None,
    warm: Pheromone | None = None,
    stall: int = 0,
) -> PlanResult:
    """Plan a path with the algorithm named by ``config.algorithm``.

    Parameters
    ----------
    problem : Problem
        Grid, threats, start, goal and weight.
    config : PlannerConfig
        Planner parameters.
    rng : numpy.random.Generator
        Randomness of the colony (one 63-bit seed is drawn; unused by ``dijkstra``).
    graph : Graph, optional
        A graph already built from ``problem`` with ``config.r_critical`` (built if omitted).
    snapshot_every : int
        Record per-node pheromone every k-th iteration (0 = never; colonies only).
    progress : callable, optional
        ``progress(done_iterations, total)``, called between chunks of iterations.
    warm : Pheromone, optional
        Warm start of a colony from this pheromone, already on ``graph``'s edges
        (:func:`planner.replan.map_pheromone`); ignored by ``dijkstra``.
    stall : int
        Colonies stop after this many iterations without a better path (0: the full budget;
        see :func:`planner.colony.run.run_colony`). ``aco-gf`` also stops by
        ``config.gf_stall_steps`` (a stall counted in ant steps), whichever comes first.

    Returns
    -------
    PlanResult
        Status ``"solved"`` or ``"no_path"`` (with a message); ``optimal_cost`` is always the
        exact optimum of :func:`planner.exact.dijkstra.solve_exact` under ``max_nodes``.

    Raises
    ------
    ConfigError
        If the start or goal node is not usable, or ``snapshot_every`` is negative.
    """
    from antpath.planner.errors import ConfigError

    if (
        isinstance(snapshot_every, bool)
        or int(snapshot_every) != snapshot_every
        or (snapshot_every < 0)
    ):
        raise ConfigError("snapshot_every", f"must be an integer >= 0, got {snapshot_every!r}")
    if graph is None:
        graph = build_graph(problem, config.r_critical)
    elif graph.problem is not problem or graph.r_critical != config.r_critical:
        raise ValueError("graph was not built from this problem with config.r_critical")
    t0 = time.perf_counter()
    exact = solve_exact(graph, config.max_nodes, config.max_length)
    if exact.status == EXACT_UNREACHABLE and graph.body is not None:
        exact = replace(exact, message=unreachable_reason(graph, exact.message))
    exact_time = time.perf_counter() - t0
    optimum = exact.cost if exact.status in ("solved", "max_length_exceeded") else math.inf
    if config.algorithm == "dijkstra":
        return _from_exact(graph, config, exact, optimum, exact_time)

    out = run_colony(
        graph, config, rng, snapshot_every=snapshot_every, progress=progress, warm=warm,
        stall=stall,
    )  # fmt: skip
    return _from_colony(graph, config, exact, optimum, out)


def _from_colony(
    graph: Graph, config: PlannerConfig, exact: ExactResult, optimum: float, out: ColonyOutcome
) -> PlanResult:
    """The ``PlanResult`` of a colony's run: its path priced and checked, or no path (the
    exact solver's reason, or that no ant arrived although a path exists)."""
    extra = {
        "ant_steps": out.ant_steps,
        "walked_fraction": out.walked_fraction,
        "window_searches": out.window_searches,
        "window_expanded": out.window_expanded,
        "window_improved": out.window_improved,
        "window_reused": out.window_reused,
        "exact_status": exact.status,
        "exact_nodes": len(exact.nodes),
        "best_paths": [(it, graph.path_xy(nodes)) for it, nodes in out.improvements],
    }
    common = dict(
        algorithm=config.algorithm,
        optimal_cost=optimum,
        arrival_rate=out.arrival_rate,
        history=out.history,
        time_s=out.time_s,
        pheromone=out.pheromone,
        final_pheromone=out.final,
        extra=extra,
    )
    if len(out.nodes) == 0:
        why = (
            exact.message
            if not exact.solved
            else (
                f"no ant reached the goal in {config.iterations} iterations of {config.ants} ants "
                f"(arrival rate 0), although a path exists (optimum {exact.cost:.6g} with "
                f"{len(exact.nodes)} nodes)"
            )
        )
        return PlanResult(**_no_path_fields(why), **common)
    problem_ = graph.check_path(out.nodes, config.max_nodes)
    if problem_ is not None:
        raise RuntimeError(f"internal error: the colony's path {problem_}")
    found = _path_fields(graph, out.nodes, out.edge_cost)
    return PlanResult(
        **found, gap=_gap(found["cost"], optimum), best_iteration=out.best_iteration, **common
    )


def _from_exact(
    graph: Graph, config: PlannerConfig, exact: ExactResult, optimum: float, elapsed: float
) -> PlanResult:
    extra = {"unconstrained_nodes": exact.unconstrained_nodes, "exact_status": exact.status}
    common = dict(algorithm="dijkstra", optimal_cost=optimum, history=_empty_history(),
                  time_s=elapsed, extra=extra)  # fmt: skip
    if not exact.solved:
        return PlanResult(**_no_path_fields(exact.message), arrival_rate=0.0, **common)
    return PlanResult(
        **_path_fields(graph, exact.nodes, exact.cost), gap=0.0, arrival_rate=1.0,
        best_iteration=0, **common,
    )  # fmt: skip
