"""The exact optimum on the planning graph: the yardstick every colony is measured against.

The cost of Eq. 1 is additive over grid edges, so the cheapest path on the graph of
:mod:`planner.graph.build` is a shortest-path problem:

* without a node limit (``max_nodes = 0``, or when the unconstrained optimum has few enough
  nodes) Dijkstra's algorithm with a binary heap solves it; ties in cost are broken towards
  fewer hops, so zero-cost edges cannot make the returned path longer than needed;
* when the unconstrained optimum has more than ``max_nodes`` nodes, the hop-limited problem
  (at most ``max_nodes - 1`` edges) is solved exactly by Bellman-Ford iterations over the hop
  count, ``D_h(v) = min(D_{h-1}(v), min_u D_{h-1}(u) + c(u, v))``.

Why the hop-limited optimum is a simple path: every edge cost is positive (length > 0 and
the threat integral >= 0, with weight < 1; with weight = 1 the integral of a positive density
is positive).  A walk with at most ``H`` edges that visits a node twice contains a cycle of
positive cost; cutting the cycle leaves a walk with fewer edges, so still at most ``H``, that
is strictly cheaper.  Hence no optimal walk repeats a node, and the walk read back from the
predecessor table (whose cost equals ``D_H(goal)`` exactly) is a simple path.
``tests/planner/test_dijkstra.py`` checks this against brute-force enumeration.

``max_length`` (Eq. 2) is a feasibility filter here, kept simple on purpose: the solver
returns the cost-optimal path and reports ``no_path`` when that path is longer than the cap.
(A cheaper-but-longer/costlier-but-shorter trade-off would be a resource-constrained shortest
path, which the colonies do not solve either: for them the cap only discards ants.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.planner.graph.build import Graph

#: ``ExactResult.status`` values.
EXACT_SOLVED = "solved"
EXACT_UNREACHABLE = "unreachable"
EXACT_TOO_FEW_NODES = "max_nodes_too_small"
EXACT_TOO_LONG = "max_length_exceeded"


@dataclass(frozen=True, eq=False)
class ExactResult:
    """The exact optimum of a graph under the node and length limits.

    Attributes
    ----------
    status : str
        ``"solved"``, ``"unreachable"`` (no path at all), ``"max_nodes_too_small"`` (paths
        exist but every one has more than ``max_nodes`` nodes) or ``"max_length_exceeded"``
        (the cost-optimal path is longer than ``max_length``).
    nodes : numpy.ndarray of int64, shape (N,)
        The optimal path (start ... goal), also given for ``"max_length_exceeded"``; empty
        otherwise.
    cost : float
        Sum of the graph's edge costs along ``nodes``; ``inf`` without a path.
    length : float
        Path length in metres; ``inf`` without a path.
    unconstrained_nodes : int
        Node count of the optimum without a node limit (0 when the goal is unreachable).
    message : str
        A sentence a user can act on when ``status`` is not ``"solved"``.
    """

    status: str
    nodes: NDArray[np.int64]
    cost: float
    length: float
    unconstrained_nodes: int
    message: str = ""

    @property
    def solved(self) -> bool:
        """True when a feasible optimum exists."""
        return self.status == EXACT_SOLVED


@njit(cache=True)
def _dijkstra(nbr, cost, start, goal):  # pragma: no cover - compiled
    """Single-source Dijkstra with (cost, hops) keys; returns dist, hops and predecessors."""
    n = nbr.shape[0]
    dist = np.full(n, np.inf)
    hops = np.full(n, np.iinfo(np.int64).max)
    pred = np.full(n, -1, dtype=np.int64)
    done = np.zeros(n, dtype=np.bool_)
    cap = 16
    hk = np.empty(cap, dtype=np.float64)
    hh = np.empty(cap, dtype=np.int64)
    hv = np.empty(cap, dtype=np.int64)
    size = 0
    dist[start] = 0.0
    hops[start] = 0
    hk[0], hh[0], hv[0] = 0.0, 0, start
    size = 1
    while size > 0:
        # pop the root
        kd, kh, v = hk[0], hh[0], hv[0]
        size -= 1
        if size > 0:
            lk, lh, lv = hk[size], hh[size], hv[size]
            i = 0
            while True:
                c = 2 * i + 1
                if c >= size:
                    break
                if c + 1 < size and (
                    hk[c + 1] < hk[c] or (hk[c + 1] == hk[c] and hh[c + 1] < hh[c])
                ):
                    c += 1
                if hk[c] < lk or (hk[c] == lk and hh[c] < lh):
                    hk[i], hh[i], hv[i] = hk[c], hh[c], hv[c]
                    i = c
                else:
                    break
            hk[i], hh[i], hv[i] = lk, lh, lv
        if done[v] or kd > dist[v] or (kd == dist[v] and kh > hops[v]):
            continue
        done[v] = True
        if v == goal:
            break
        for k in range(8):
            u = nbr[v, k]
            if u < 0 or done[u]:
                continue
            nd = kd + cost[v, k]
            nh = kh + 1
            if nd < dist[u] or (nd == dist[u] and nh < hops[u]):
                dist[u] = nd
                hops[u] = nh
                pred[u] = v
                if size == cap:
                    cap *= 2
                    hk2 = np.empty(cap, dtype=np.float64)
                    hh2 = np.empty(cap, dtype=np.int64)
                    hv2 = np.empty(cap, dtype=np.int64)
                    hk2[:size] = hk[:size]
                    hh2[:size] = hh[:size]
                    hv2[:size] = hv[:size]
                    hk, hh, hv = hk2, hh2, hv2
                i = size
                size += 1
                while i > 0:
                    p = (i - 1) // 2
                    if nd < hk[p] or (nd == hk[p] and nh < hh[p]):
                        hk[i], hh[i], hv[i] = hk[p], hh[p], hv[p]
                        i = p
                    else:
                        break
                hk[i], hh[i], hv[i] = nd, nh, u
    return dist, hops, pred


@njit(cache=True)
def _hop_limited(nbr, cost, start, goal, max_edges):  # pragma: no cover - compiled
    """Bellman-Ford over hop counts: cheapest start-goal walk with at most max_edges edges.

    Returns the node sequence (empty when the goal cannot be reached in max_edges edges).
    The predecessor of node v at hop h is stored as a direction (int8), -1 = "same as h-1".
    """
    n = nbr.shape[0]
    prev = np.full(n, np.inf)
    prev[start] = 0.0
    cur = np.empty(n)
    step = np.full((max_edges + 1, n), -1, dtype=np.int8)
    for h in range(1, max_edges + 1):
        for v in range(n):
            best = prev[v]
            arg = -1
            for k in range(8):
                u = nbr[v, k]
                if u >= 0:
                    du = prev[u]
                    if du < np.inf:
                        # costs are symmetric: c(u, v) == c(v, u) == cost[v, k]
                        d = du + cost[v, k]
                        if d < best:
                            best = d
                            arg = k
            cur[v] = best
            step[h, v] = arg
        prev, cur = cur, prev
    if prev[goal] == np.inf:
        return np.empty(0, dtype=np.int64)
    out = np.empty(max_edges + 1, dtype=np.int64)
    m = 0
    v = goal
    h = max_edges
    out[m] = v
    m += 1
    while v != start:
        while step[h, v] < 0:
            h -= 1
        v = nbr[v, step[h, v]]
        h -= 1
        out[m] = v
        m += 1
    return out[:m][::-1].copy()


def _walk_back(pred: NDArray[np.int64], goal: int) -> NDArray[np.int64]:
    path = [goal]
    while pred[path[-1]] >= 0:
        path.append(int(pred[path[-1]]))
    return np.asarray(path[::-1], dtype=np.int64)


def path_edge_sums(graph: Graph, nodes: NDArray[np.int64]) -> tuple[float, float]:
    """Sum of the graph's edge costs and lengths (m) along a node sequence.

    Raises
    ------
    ValueError
        If two consecutive nodes are not joined by a usable edge.
    """
    nodes = np.asarray(nodes, dtype=np.int64)
    if len(nodes) < 2:
        return 0.0, 0.0
    a, b = nodes[:-1], nodes[1:]
    hit = graph.nbr[a] == b[:, None]
    if not np.all(hit.any(axis=1)):
        raise ValueError("the node sequence uses an edge that is not in the graph")
    k = hit.argmax(axis=1)
    return float(graph.cost[a, k].sum()), float(graph.length[a, k].sum())


def solve_exact(graph: Graph, max_nodes: int = 0, max_length: float = 0.0) -> ExactResult:
    """Cheapest path from start to goal with at most ``max_nodes`` nodes.

    Parameters
    ----------
    graph : Graph
        The usable graph (edge costs ``graph.cost``).
    max_nodes : int
        Most nodes the path may have, start and goal included; 0 = no limit.
    max_length : float
        Eq. 2 cap in metres (0 = none): when the cost-optimal path is longer, the status is
        ``"max_length_exceeded"`` (see the module notes).

    Returns
    -------
    ExactResult
        Never raises for an unreachable goal: the status and message say why.
    """
    nbr = np.ascontiguousarray(graph.nbr)
    cost = np.ascontiguousarray(graph.cost)
    dist, _, pred = _dijkstra(nbr, cost, graph.start, graph.goal)
    empty = np.empty(0, dtype=np.int64)
    if not np.isfinite(dist[graph.goal]):
        return ExactResult(
            EXACT_UNREACHABLE,
            empty,
            np.inf,
            np.inf,
            0,
            "the goal cannot be reached from the start on the usable graph (blocked cells, "
            "threat safety radius or planner.r_critical cut every route)",
        )
    nodes = _walk_back(pred, graph.goal)
    need = len(nodes)
    if max_nodes and need > max_nodes:
        nodes = _hop_limited(nbr, cost, graph.start, graph.goal, max_nodes - 1)
        if len(nodes) == 0:
            # fewest possible nodes: hop-count BFS is Dijkstra on unit costs
            _, fewest, _ = _dijkstra(nbr, np.ones_like(cost), graph.start, graph.goal)
            return ExactResult(
                EXACT_TOO_FEW_NODES,
                empty,
                np.inf,
                np.inf,
                need,
                f"every path needs more than planner.max_nodes = {max_nodes} nodes (the "
                f"fewest possible is {int(fewest[graph.goal]) + 1}, the unconstrained optimum "
                f"has {need}); raise planner.max_nodes or set it to 0",
            )
    cost_sum, length = path_edge_sums(graph, nodes)
    if max_length > 0.0 and length > max_length:
        return ExactResult(
            EXACT_TOO_LONG,
            nodes,
            cost_sum,
            length,
            need,
            f"the cost-optimal path is {length:.4g} m long, more than planner.max_length = "
            f"{max_length:g} m; raise planner.max_length or set it to 0",
        )
    return ExactResult(EXACT_SOLVED, nodes, cost_sum, length, need)
