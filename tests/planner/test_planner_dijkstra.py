"""The exact solver against brute-force enumeration of simple paths on tiny maps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.planner import Problem, build_graph, solve_exact
from antpath.planner.exact.dijkstra import (
    EXACT_TOO_FEW_NODES,
    EXACT_TOO_LONG,
    EXACT_UNREACHABLE,
    path_edge_sums,
)


def _brute_force(graph, max_nodes: int = 0) -> tuple[float, list[int]]:
    """Cheapest simple path by depth-first enumeration of every simple path."""
    best = [math.inf, []]
    limit = max_nodes or graph.n

    def dfs(v: int, path: list[int], seen: set[int], cost: float) -> None:
        if cost >= best[0]:
            return
        if v == graph.goal:
            best[0], best[1] = cost, list(path)
            return
        if len(path) >= limit:
            return
        for k in range(8):
            u = int(graph.nbr[v, k])
            if u >= 0 and u not in seen:
                seen.add(u)
                path.append(u)
                dfs(u, path, seen, cost + graph.cost[v, k])
                path.pop()
                seen.remove(u)

    dfs(graph.start, [graph.start], {graph.start}, 0.0)
    return best[0], best[1]


def _tiny(seed: int, weight: float = 0.9) -> Problem:
    rng = np.random.default_rng(seed)
    blocked = rng.random((4, 4)) < 0.2
    blocked[0, 0] = blocked[3, 3] = False
    threats = rng.uniform(0.0, 3.0, size=(2, 2))
    return Problem(
        xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=threats,
        start=(0.0, 0.0), goal=(3.0, 3.0), weight=weight, safety_radius=0.0,
    )  # fmt: skip


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("max_nodes", [0, 4, 5, 6])
def test_matches_brute_force(seed: int, max_nodes: int) -> None:
    try:
        graph = build_graph(_tiny(seed))
    except ValueError:
        pytest.skip("start or goal unusable for this random map")
    want, want_path = _brute_force(graph, max_nodes)
    got = solve_exact(graph, max_nodes)
    if not math.isfinite(want):
        assert got.status in (EXACT_UNREACHABLE, EXACT_TOO_FEW_NODES)
        assert len(got.nodes) == 0
        return
    assert got.solved, got.message
    assert got.cost == pytest.approx(want, rel=1e-12)
    assert graph.check_path(got.nodes, max_nodes) is None
    assert len(set(got.nodes.tolist())) == len(got.nodes)  # a simple path
    assert path_edge_sums(graph, got.nodes)[0] == pytest.approx(got.cost, rel=1e-12)
    assert want_path[0] == graph.start


def test_hop_limit_binds_and_reports_need() -> None:
    # a high threat weight makes the optimum bend round a threat near the diagonal
    p = Problem.from_bounds(
        (0, 0, 5, 5), 1.0, threats=np.array([[2.5, 2.7]]), start=(0, 0), goal=(5, 5),
        weight=0.99,
    )  # fmt: skip
    g = build_graph(p)
    free = solve_exact(g)
    assert len(free.nodes) == 10
    for limit in (6, 7, 9):
        limited = solve_exact(g, max_nodes=limit)
        assert limited.solved and len(limited.nodes) <= limit
        assert limited.cost > free.cost
        assert _brute_force(g, limit)[0] == pytest.approx(limited.cost, rel=1e-12)
    assert len(solve_exact(g, max_nodes=6).nodes) == 6  # only the straight diagonal fits
    too_few = solve_exact(g, max_nodes=5)
    assert too_few.status == EXACT_TOO_FEW_NODES
    assert too_few.unconstrained_nodes == 10
    assert "fewest possible is 6" in too_few.message


def test_unreachable_goal_is_a_status() -> None:
    blocked = np.zeros((5, 5), bool)
    blocked[:, 2] = True  # a wall cuts the map in two
    p = Problem(
        xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=np.zeros((0, 2)),
        start=(0.0, 0.0), goal=(4.0, 4.0),
    )  # fmt: skip
    res = solve_exact(build_graph(p))
    assert res.status == EXACT_UNREACHABLE
    assert not res.solved and "cannot be reached" in res.message


def test_max_length_filter() -> None:
    p = Problem.from_bounds((0, 0, 4, 1), 1.0, threats=np.zeros((0, 2)), start=(0, 0), goal=(4, 0))
    g = build_graph(p)
    assert solve_exact(g, max_length=4.0).solved
    res = solve_exact(g, max_length=3.9)
    assert res.status == EXACT_TOO_LONG and "max_length" in res.message
