"""Hop-limited re-route of a path window: the fallback of the window re-routing.

The window re-routing of :mod:`planner.colony.window_reroute` replaces a window of the path by the
cheapest route between its end nodes (an A* over the walked nodes of the window's box).  When
the node limit ``max_nodes`` binds, that cheapest route can need more nodes than the path may
gain, and it used to be refused outright: with ``cost.weight = 1`` (no length term) the
cheapest route is a long detour round the threats, so on the paper's Table I scenario, whose
unconstrained optimum has 41 nodes against ``max_nodes = 30``, about nine re-routes in ten
were refused and the path stayed where the ants left it.  :func:`hop_route` then finds the
cheapest route with at most the allowed number of edges over the same nodes, by Bellman-Ford
iterations over the hop count, ``D_h(v) = min(D_{h-1}(v), min_u D_{h-1}(u) + c(u, v))``: the
same recurrence as the exact solver's (:mod:`planner.exact.dijkstra`), restricted to the box, to
walked nodes off the rest of the path, and to nodes from which the window's end is still
reachable in the hops left (Chebyshev distance) within the cost to beat (octile bound).

The route read back from the hop layer where the end node last improved is simple: a walk
with a repeated node would contain a cycle of cost >= 0 whose removal gives a walk with fewer
edges at no higher cost, found in an earlier layer.  Rounding could in principle break that
argument, so the read-back also checks it and gives up on a repeated node.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit
from antpath.planner.graph.grid_steps import DC as _DC
from antpath.planner.graph.grid_steps import DR as _DR
from antpath.planner.graph.grid_steps import octile


@njit(cache=True)
def hop_route(
    src, dst, hops, box, g, seen, onpath, stamp, bound, seg, pdk, mark, tag, stats
):  # pragma: no cover - compiled
    """Cheapest route ``src -> dst`` with at most ``hops`` edges, cheaper than ``bound``.

    Parameters
    ----------
    src, dst : the window's end nodes.  hops : most edges of the route (>= 1).
    box : ``(c0, c1, r0, r1)`` cell box (inclusive) the route stays in.
    g : ``(cost, length, nbr, nx, lb, emask)`` as in ``window_reroute._reroute`` (``lb`` a lower
        bound of the cost of one straight grid step, >= 0).
    seen, onpath, stamp : only nodes with ``seen`` set and ``onpath != stamp`` (or ``dst``)
        are used; ``src`` is on the path, so it is never re-entered.
    bound : the route must cost strictly less than this.
    seg, pdk : output, as the A* of ``_reroute`` leaves them: ``seg[:ns]`` the route's nodes
        from ``dst`` back to (without) ``src``, ``pdk[v]`` the direction of the edge into
        ``v``.  mark, tag : (n,) int64 scratch with no entry equal to ``tag`` (``_reroute``
        passes its ``lab`` and a new ``lcount``); the read-back marks the route's nodes.
    stats : ``stats[1]`` counts the nodes relaxed from (as the A*'s expansions).

    Returns
    -------
    ns : int
        Nodes of the route without ``src`` (0: no route within ``hops`` edges cheaper than
        ``bound``, or it does not fit ``seg``).
    cost : float
        Its cost, summed from ``src`` in path order (``inf`` when ``ns == 0``).
    seg_len : float
        Its length in metres (0 when ``ns == 0``).
    """
    cost, length, nbr, nx, lb, emask = g
    c0, c1, r0, r1 = box
    ny = nbr.shape[0] // nx
    c0 = max(c0, 0)
    c1 = min(c1, nx - 1)
    r0 = max(r0, 0)
    r1 = min(r1, ny - 1)
    bw = c1 - c0 + 1
    area = bw * (r1 - r0 + 1)
    hops = min(hops, area - 1, seg.shape[0])
    if hops < 1:
        return 0, np.inf, 0.0
    prev = np.full(area, np.inf)  # D_{h-1}
    cur = np.full(area, np.inf)  # D_h
    step = np.full((hops + 1, area), -1, dtype=np.int8)  # direction into v at hop h, -1: same
    layer = np.zeros(area, np.int64)  # the last hop at which a cell joined the frontier
    front = np.empty(area, np.int64)
    nxt = np.empty(area, np.int64)
    dc0 = dst % nx
    dr0 = dst // nx
    ls = (src // nx - r0) * bw + (src % nx - c0)
    prev[ls] = 0.0
    cur[ls] = 0.0
    front[0] = src
    nf = 1
    for h in range(1, hops + 1):
        nn = 0
        for t in range(nf):
            u = front[t]
            if u == dst:
                continue
            uc = u % nx
            ur = u // nx
            du = prev[(ur - r0) * bw + (uc - c0)]
            stats[1] += 1
            em = emask[u]
            for k in range(8):
                c = uc + _DC[k]
                r = ur + _DR[k]
                if c < c0 or c > c1 or r < r0 or r > r1 or not (em >> k) & 1:
                    continue
                w = r * nx + c
                if seen[w] == 0 or (onpath[w] == stamp and w != dst):
                    continue
                ac = abs(c - dc0)
                ar = abs(r - dr0)
                if h + max(ac, ar) > hops:
                    continue  # dst is out of reach in the hops left
                nd = du + cost[u, k]
                if nd + octile(ac, ar, lb) >= bound:
                    continue
                lw = (r - r0) * bw + (c - c0)
                if nd < cur[lw]:
                    cur[lw] = nd
                    step[h, lw] = k
                    if layer[lw] != h:
                        layer[lw] = h
                        nxt[nn] = w
                        nn += 1
        if nn == 0:
            break
        for t in range(nn):
            w = nxt[t]
            lw = (w // nx - r0) * bw + (w % nx - c0)
            prev[lw] = cur[lw]
        front, nxt = nxt, front
        nf = nn
    ld = (dr0 - r0) * bw + (dc0 - c0)
    total = cur[ld]
    if not total < bound:
        return 0, np.inf, 0.0
    ns = 0
    seg_len = 0.0
    v = dst
    h = hops
    while v != src:
        lv = (v // nx - r0) * bw + (v % nx - c0)
        while h > 0 and step[h, lv] < 0:
            h -= 1
        if h == 0 or ns >= hops or mark[v] == tag:
            return 0, np.inf, 0.0  # cannot happen (see the module notes); refuse rather than loop
        mark[v] = tag
        k = step[h, lv]
        seg[ns] = v
        pdk[v] = k
        ns += 1
        v = v - _DC[k] - _DR[k] * nx
        seg_len += length[v, k]
        h -= 1
    return ns, total, seg_len
