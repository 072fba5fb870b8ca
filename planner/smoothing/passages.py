"""Straight runs through the narrow passages of a plan made with narrow turns.

On a graph with :attr:`~planner.body.footprint.Footprint.narrow_turns` a plan may zigzag
through a passage narrower than the robot's turning disc: the body cannot turn at those
nodes. The robot can take such a passage only driving straight along it, from a point where
it can turn in place to another. :func:`through_passages` replaces each stretch of the plan
between two *wide* nodes (where the body can turn) that is not already one straight run by
such a straight, a *portal* ``P -> Q``:

* the centre line of ``P -> Q`` at least ``inscribed`` clear and the body clear at both ends
  along its heading (:meth:`planner.smoothing.free_space.FreeSpace.segment_ok`, exact);
* ``P`` and ``Q`` at least ``turning`` clear (the body turns in place there), each joined by a
  straight that keeps the body clear to a wide node within ``2 G``;
* ``P``'s wide node joined to the stretch's first wide node, and ``Q``'s to its last, through
  wide nodes (where the body moves at any heading), by the shortest such route.

When no single straight does (on a coarse grid a stretch of narrow nodes may hold several
passages and the corners between them), the stretch becomes the shortest chain of straights,
each checked the same way, that turns only at *spots*: points within ``G / sqrt(2)`` of its
nodes where the body can turn in place. Its first straight may start at any wide node within
``2 G`` of a spot that the stretch's first wide node reaches through wide nodes (the corner
into a passage is often cut by the wide node the grid path left from), and its last likewise.

Portals are searched on lines through a few nodes of the stretch (pivots) and beside them
(:func:`planner.smoothing.portals.candidates`); the candidates are checked exactly, shortest
route first. Where the two wide nodes are joined through wide
nodes anyway, that route is a candidate too. A stretch without a portal is left as it is (the
check of the smoothed reference, :func:`planner.smoothing.drivable.undrivable`, then refuses
the plan).
"""

from __future__ import annotations

import heapq
import math

import numpy as np
from numpy.typing import NDArray

from antpath.planner.graph.build import Graph
from antpath.planner.smoothing.free_space import FreeSpace
from antpath.planner.smoothing.portals import candidates, centred, evenly

#: Most pivots (nodes of a stretch, evenly spaced) that lines are searched through.
MAX_PIVOTS = 12
#: How far beyond the stretch's ends a portal may reach, m.
PORTAL_REACH = 2.0
#: Most candidate portals checked exactly per stretch.
MAX_CANDIDATES = 64
#: Most spots (points where the body turns) a chain of straights through a stretch may use.
MAX_SPOTS = 40


class _WideNodes:
    """The subgraph of usable wide nodes: its components and shortest routes in it."""

    def __init__(self, graph: Graph) -> None:
        from scipy.sparse import csr_matrix  # here: planning without narrow turns needs no scipy
        from scipy.sparse.csgraph import connected_components

        body = graph.body
        assert body is not None
        wide = body.wide & graph.usable
        src, k = np.nonzero(graph.nbr[:, :4] >= 0)
        dst = graph.nbr[src, k].astype(np.int64)
        keep = wide[src] & wide[dst]
        src, dst, length = src[keep], dst[keep], graph.length[src[keep], k[keep]]
        n = graph.problem.n
        self.matrix = csr_matrix((length, (src, dst)), shape=(n, n))
        _, labels = connected_components(self.matrix, directed=False)
        self.label = np.where(wide, labels, -1)

    def tree(self, a: int, limit: float) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
        """Shortest distances (m; inf beyond ``limit``) from ``a`` through wide nodes, and
        each node's predecessor on its route."""
        from scipy.sparse.csgraph import dijkstra

        return dijkstra(  # type: ignore[no-any-return]
            self.matrix, directed=False, indices=a, return_predecessors=True, limit=limit
        )

    def route(self, a: int, b: int, limit: float) -> NDArray[np.int64] | None:
        """Nodes of the shortest route from ``a`` to ``b`` through wide nodes no longer than
        ``limit`` (m), both ends included; None when there is none."""
        if a == b:
            return np.array([a], dtype=np.int64)
        dist, pred = self.tree(a, limit)
        return _unwind(pred, a, b) if np.isfinite(dist[b]) else None


def _unwind(pred: NDArray[np.int32], a: int, b: int) -> NDArray[np.int64]:
    """The route from ``a`` to ``b`` in a predecessor array (``b`` reached), both included."""
    out = [b]
    while out[-1] != a:
        out.append(int(pred[out[-1]]))
    return np.array(out[::-1], dtype=np.int64)


def _straight(points: NDArray[np.float64]) -> bool:
    d = np.diff(points, axis=0)
    cross = d[0, 0] * d[:, 1] - d[0, 1] * d[:, 0]
    return bool(np.all(np.abs(cross) <= 1e-9) and np.all(d @ d[0] > 0.0))


def _near_wide(graph: Graph, wide: _WideNodes, xy: NDArray[np.float64]) -> NDArray[np.int64]:
    """The usable wide nodes within ``2 G`` of ``xy`` (m), nearest first."""
    p = graph.problem
    r0, c0 = divmod(p.node_of(tuple(xy)), p.nx)
    cs = np.arange(max(c0 - 2, 0), min(c0 + 3, p.nx))
    rs = np.arange(max(r0 - 2, 0), min(r0 + 3, p.ny))
    nodes = (cs[None, :] + rs[:, None] * p.nx).ravel()
    d = np.hypot(*(p.node_xy(nodes) - xy).T)
    keep = (wide.label[nodes] >= 0) & (d <= 2.0 * p.grid)
    return nodes[keep][np.argsort(d[keep], kind="stable")]


def _link(
    graph: Graph, space: FreeSpace, wide: _WideNodes, xy: NDArray[np.float64], label: int
) -> int | None:
    """The nearest wide node of component ``label`` within ``2 G`` of ``xy`` (a point where
    the body turns) joined to it by a straight that keeps the body clear; None if none is."""
    p = graph.problem
    for n in _near_wide(graph, wide, xy):
        if wide.label[n] == label and space.segment_ok(p.node_xy(n), xy):
            return int(n)
    return None


def _portal(
    graph: Graph,
    space: FreeSpace,
    wide: _WideNodes,
    a: int,
    b: int,
    inner: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """The points replacing the stretch strictly between wide nodes ``a`` and ``b`` (its
    inner points ``inner``, m), or None when no portal is found."""
    p = graph.problem
    xa, xb = p.node_xy(a), p.node_xy(b)
    reach = float(np.max(np.hypot(*(inner - xa).T))) + float(np.max(np.hypot(*(inner - xb).T)))
    reach = min(reach, float(np.hypot(*(xb - xa)))) + PORTAL_REACH
    limit = 3.0 * reach + 2.0
    best: list[tuple[float, NDArray[np.float64] | None, NDArray[np.float64] | None]] = []
    if wide.label[a] == wide.label[b]:
        best.append((0.0, None, None))  # a route through wide nodes, priced below
    la, lb = wide.label[a], wide.label[b]
    for pp, qq in candidates(graph, centred(graph, evenly(inner, MAX_PIVOTS)), reach):
        near_p, near_q = _near_wide(graph, wide, pp), _near_wide(graph, wide, qq)
        if not (la in wide.label[near_p] and lb in wide.label[near_q]):
            if la in wide.label[near_q] and lb in wide.label[near_p]:
                pp, qq = qq, pp
            else:
                continue
        cost = math.dist(xa, pp) + math.dist(pp, qq) + math.dist(qq, xb)
        best.append((cost, pp, qq))
    best.sort(key=lambda c: c[0])
    for _, pp, qq in best[:MAX_CANDIDATES]:
        if pp is None or qq is None:
            route = wide.route(a, b, limit)
            if route is not None:
                return p.node_xy(route[1:-1])
            continue
        if not space.segment_ok(pp, qq):
            continue
        np_, nq = _link(graph, space, wide, pp, la), _link(graph, space, wide, qq, lb)
        if np_ is None or nq is None:
            continue
        head, tail = wide.route(a, np_, limit), wide.route(nq, b, limit)
        if head is None or tail is None:
            continue
        return np.vstack((p.node_xy(head[1:]), pp, qq, p.node_xy(tail[:-1])))
    return _chain(graph, space, wide, (a, b), inner, limit)


def _entries(
    graph: Graph,
    space: FreeSpace,
    wide: _WideNodes,
    tree: tuple[int, NDArray[np.float64]],
    spots: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """For each spot, the cheapest way in from a route tree's root (``tree``: the root and
    the distances from it, m): a straight from the root itself, or through wide nodes to a
    wide node within ``2 G`` of the spot and a straight from there, that keeps the body
    clear. Its cost (m; inf where there is none) and the node the straight leaves (-1)."""
    p = graph.problem
    root, dist = tree
    cost = np.full(len(spots), np.inf)
    node = np.full(len(spots), -1, dtype=np.int64)
    for i, s in enumerate(spots):
        near = np.unique(np.append(_near_wide(graph, wide, s), root))
        near = near[np.isfinite(dist[near])]
        total = dist[near] + np.hypot(*(p.node_xy(near) - s).T)
        for j in np.argsort(total, kind="stable"):
            if space.segment_ok(p.node_xy(near[j]), s):
                cost[i], node[i] = total[j], near[j]
                break
    return cost, node


def _chain(
    graph: Graph,
    space: FreeSpace,
    wide: _WideNodes,
    ends: tuple[int, int],
    inner: NDArray[np.float64],
    limit: float,
) -> NDArray[np.float64] | None:
    """Straights from wide node ``a`` to wide node ``b`` (``ends``) that turn only at *spots*,
    points near the stretch's nodes where the body can turn in place (a coarse grid's narrow
    stretch may hold several passages and corners, with room to turn between them off the
    nodes). The first straight starts at ``a`` or at a wide node within ``2 G`` of its spot
    reached from ``a`` through wide nodes (within ``limit``, m), the last ends likewise at
    ``b``; a single straight from ``a`` to ``b`` is taken as it is. The shortest
    such chain by A* over at most :data:`MAX_SPOTS` spots, each straight checked by
    :meth:`FreeSpace.segment_ok` when first reached. None when there is none."""
    p = graph.problem
    fp = p.footprint
    assert fp is not None
    a, b = ends
    if space.segment_ok(p.node_xy(a), p.node_xy(b)):
        return np.empty((0, 2))  # one straight between the two wide nodes
    spots = centred(graph, evenly(inner, MAX_SPOTS))
    spots = spots[p.field().clear(spots, fp.turning)]
    if not len(spots):
        return None
    tree_a, tree_b = wide.tree(a, limit), wide.tree(b, limit)
    enter, via_a = _entries(graph, space, wide, (a, tree_a[0]), spots)
    leave, via_b = _entries(graph, space, wide, (b, tree_b[0]), spots)
    k = len(spots)
    h = np.append(np.hypot(*(spots - p.node_xy(b)).T), 0.0)  # index k: the goal
    best = np.append(enter, np.inf)
    back = np.full(k + 1, -1)
    heap = [(best[i] + h[i], i) for i in np.flatnonzero(np.isfinite(enter))]
    heapq.heapify(heap)
    done = np.zeros(k + 1, dtype=bool)
    while heap:
        _, u = heapq.heappop(heap)
        if done[u]:
            continue
        if u == k:
            used = _walk_back(back, k)
            head = _unwind(tree_a[1], a, int(via_a[used[0]]))
            tail = _unwind(tree_b[1], b, int(via_b[used[-1]]))[::-1]
            return np.vstack((p.node_xy(head[1:]), spots[used], p.node_xy(tail[:-1])))
        done[u] = True
        if best[u] + leave[u] < best[k]:
            best[k], back[k] = best[u] + leave[u], u
            heapq.heappush(heap, (best[k], k))
        for v in np.flatnonzero(~done[:k]):
            g = best[u] + math.dist(spots[u], spots[v])
            if g < best[v] and space.segment_ok(spots[u], spots[v]):
                best[v], back[v] = g, u
                heapq.heappush(heap, (g + h[v], int(v)))
    return None


def _walk_back(back: NDArray[np.int64], goal: int) -> list[int]:
    """The spots of a chain, first to last, from each one's predecessor (-1: an entry)."""
    used, v = [], int(back[goal])
    while v >= 0:
        used.append(v)
        v = int(back[v])
    return used[::-1]


def through_passages(graph: Graph, waypoints: NDArray[np.float64]) -> NDArray[np.float64]:
    """The plan with each stretch through narrow nodes replaced by a straight through the
    passage (module docstring); the plan itself when it has none or the graph's body rules
    do not allow narrow turns. See :func:`passages`."""
    return passages(graph, waypoints)[0]


def passages(
    graph: Graph, waypoints: NDArray[np.float64]
) -> tuple[NDArray[np.float64], list[NDArray[np.int64]]]:
    """:func:`through_passages`, and the inner nodes of each stretch it found no portal for.

    Parameters
    ----------
    graph : Graph
        The graph the plan was made on.
    waypoints : numpy.ndarray, shape (N, 2)
        The grid plan (node positions), m.

    Returns
    -------
    polyline : numpy.ndarray, shape (M, 2)
        The polyline to smooth, m.
    failed : list of numpy.ndarray of int
        For each stretch left as it was (no portal found), its nodes between the two wide
        ones.
    """
    p = graph.problem
    fp = p.footprint
    w = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    failed: list[NDArray[np.int64]] = []
    if fp is None or not fp.narrow_turns or graph.body is None or len(w) < 3:
        return w, failed
    nodes = np.array([p.node_of(tuple(x)) for x in w], dtype=np.int64)
    is_wide = graph.body.wide[nodes]
    if is_wide.all() or not (is_wide[0] and is_wide[-1]):
        return w, failed
    space = FreeSpace(graph)
    wide: _WideNodes | None = None
    out = [w[0]]
    i = 1
    while i < len(w):
        if is_wide[i]:
            out.append(w[i])
            i += 1
            continue
        a, b = i - 1, i + int(np.argmax(is_wide[i:]))
        if _straight(w[a : b + 1]) and space.segment_ok(w[a], w[b]):
            out.extend(w[i:b])
        else:
            wide = wide if wide is not None else _WideNodes(graph)
            piece = _portal(graph, space, wide, int(nodes[a]), int(nodes[b]), w[a + 1 : b])
            if piece is None:
                failed.append(nodes[a + 1 : b])
            out.extend(w[i:b] if piece is None else piece)
        i = b
    return np.array(out, dtype=np.float64).reshape(-1, 2), failed
