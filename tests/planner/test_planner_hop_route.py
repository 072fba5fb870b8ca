"""The hop-limited window re-route of ``planner.colony.hop_route``: the fallback under a
node cap."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from antpath.planner import Problem, build_graph
from antpath.planner.colony.hop_route import hop_route
from antpath.planner.exact.dijkstra import solve_exact
from antpath.planner.graph.grid_steps import edge_bits


def _route(g, hops, lb=0.0, seen=None):
    """``hop_route`` over the whole grid from the start to the goal: (nodes, cost)."""
    p = g.problem
    seen = np.ones(g.n, np.uint8) if seen is None else seen
    onpath = np.zeros(g.n, np.int64)
    onpath[g.start] = 3
    seg = np.empty(g.n, np.int64)
    pdk = np.empty(g.n, np.int64)
    mark = np.zeros(g.n, np.int64)
    stats = np.zeros(4, np.int64)
    args = (np.ascontiguousarray(g.cost), np.ascontiguousarray(g.length),
            np.ascontiguousarray(g.nbr), p.nx, lb, edge_bits(g.nbr))  # fmt: skip
    box = (0, p.nx - 1, 0, p.ny - 1)
    ns, cost, seg_len = hop_route(g.start, g.goal, hops, box, args, seen, onpath, 3, math.inf, seg,
                         pdk, mark, 1, stats)  # fmt: skip
    nodes = [g.start, *seg[:ns][::-1].tolist()]
    if ns:
        assert math.isclose(
            seg_len,
            sum(g.length[a, g.edge_index(a, b)] for a, b in itertools.pairwise(nodes)),
            rel_tol=1e-12,
        )
    return nodes, cost


@pytest.mark.parametrize("weight", [1.0, 0.999])
def test_hop_route_equals_the_exact_hop_limited_optimum(weight: float) -> None:
    rng = np.random.default_rng(3)
    threats = rng.uniform(3, 17, size=(5, 2))
    p = Problem.from_bounds((0, 0, 20, 20), 1.0, threats=threats, start=(0, 0), goal=(20, 20),
                            weight=weight, safety_radius=1.0)  # fmt: skip
    g = build_graph(p, 0.0)
    free = solve_exact(g, 0)
    assert len(free.nodes) > 24  # the threat-only optimum detours: the caps below bind
    lb = (1.0 - weight) * p.grid * (1.0 - 1e-12)
    for max_nodes in (21, 22, 24, len(free.nodes) - 1, len(free.nodes)):
        exact = solve_exact(g, max_nodes)
        nodes, cost = _route(g, max_nodes - 1, lb)
        assert g.check_path(nodes, max_nodes) is None, max_nodes
        assert math.isclose(cost, exact.cost, rel_tol=1e-12), max_nodes
        edge_sum = sum(g.cost[a, g.edge_index(a, b)] for a, b in itertools.pairwise(nodes))
        assert math.isclose(cost, edge_sum, rel_tol=1e-12)


def test_hop_route_uses_walked_nodes_only_and_respects_the_bound() -> None:
    threats = np.array([[10.0, 10.0]])
    p = Problem.from_bounds((0, 0, 20, 20), 1.0, threats=threats, start=(0, 0), goal=(20, 20),
                            weight=1.0, safety_radius=1.0)  # fmt: skip
    g = build_graph(p, 0.0)
    seen = np.zeros(g.n, np.uint8)
    xy = p.node_xy(np.arange(g.n))
    seen[(xy[:, 1] <= 1.0) | (xy[:, 0] >= 19.0)] = 1  # the bottom and right border strips
    nodes, cost = _route(g, 40, seen=seen)
    assert all(seen[v] for v in nodes)
    assert len(nodes) <= 41 and np.isfinite(cost)
    assert _route(g, 19, seen=seen)[1] == math.inf  # the goal is 20 diagonal hops away


def test_colony_reaches_the_capped_optimum_of_paper_table1_at_weight_one() -> None:
    # At cost.weight = 1 the threat-only optimum of Table I has 41 nodes, more than
    # planner.max_nodes = 30: the window re-route's cheapest route used to be refused for its
    # node count (gaps 43 %, 0.7 %, 0.8 %, 0.03 %, 22 % on these seeds); the hop-limited
    # fallback finds the capped optimum.
    from antpath.scenarios.config.loader import load_scenario
    from antpath.scenarios.loop.runner import plan_scenario

    for seed in range(5):
        sc = load_scenario("paper_table1", ["cost.weight=1.0"], seed=seed)
        graph, result = plan_scenario(sc)
        assert result.extra["exact_nodes"] == 30 < len(solve_exact(graph, 0).nodes) == 41
        assert result.gap == 0.0, seed
