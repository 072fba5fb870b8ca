"""Local improvement of a grid path: shortcuts, one-node re-routes, window re-routing.

Used by ``aco-gf`` on each iteration-best path before it deposits (``gf_local_search``).
:func:`local_search` drops nodes and re-routes single nodes;
:func:`planner.colony.window_reroute.window_search` replaces
windows of the path by their cheapest route *through nodes the ants have walked* inside the
window's bounding box (a large-neighbourhood move: the colony's exploration decides which
corridors are available, the search only straightens what the ants found).  Moves go along
usable grid edges, keep the path simple and within the node and length limits, and never look
at the exact solver or a cost-to-go.  Compiled with numba and called from
:mod:`planner.colony.kernel`.

The window re-routing (its A* and its memo) is :mod:`planner.colony.window_reroute`.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit


@njit(cache=True, inline="always")
def dir_to(a, b, nx, nbr):  # pragma: no cover - compiled
    """Direction index of the usable edge a -> b, or -1 (no integer division)."""
    d = b - a
    # E, NE, N, NW, W, SW, S, SE as in planner.graph.build.DIRECTIONS
    if d == 1:
        k = 0
    elif d == nx + 1:
        k = 1
    elif d == nx:
        k = 2
    elif d == nx - 1:
        k = 3
    elif d == -1:
        k = 4
    elif d == -nx - 1:
        k = 5
    elif d == -nx:
        k = 6
    elif d == -nx + 1:
        k = 7
    else:
        return -1
    return k if nbr[a, k] == b else -1


@njit(cache=True)
def local_search(p, d, m, cost, length, nbr, nx, onpath, stamp, max_length):  # pragma: no cover
    """Improve a path in place by shortcuts (drop a node) and one-node re-routes.

    ``p[:m]`` are the nodes, ``d[i]`` the direction used from ``p[i-1]`` to ``p[i]``.  Moves
    keep the path simple, on usable edges and within ``max_length`` (> 0).  Returns the new
    node count.

    One pass walks the triples ``(a, mid, b)`` of consecutive nodes from the start: a shortcut
    drops ``mid`` and looks at ``(a, b, next)``, a re-route replaces ``mid`` by ``c`` and moves
    on to ``(c, b, next)``; passes repeat until one changes nothing.  A pass streams the path
    through a write index that never overtakes the read index, so it costs O(m) however many
    nodes it drops (shifting the tail at every shortcut made long ant paths O(m^2)).  Nodes
    dropped stay marked in ``onpath`` (a re-route never uses them).

    Without a length cap (``max_length <= 0``) a pass after the first looks only at triples
    with an edge made by this pass or the one before: a triple of older edges found no move
    then, and finds none now (edge costs are fixed and ``onpath`` only gains nodes, so the
    candidate moves only shrink); skipping it gives the same path as looking.  With a length
    cap the path's length, and with it what is allowed, changes with every move, and every
    triple is looked at.
    """
    total_len = 0.0
    for i in range(1, m):
        total_len += length[p[i - 1], d[i]]
    for i in range(m):
        onpath[p[i]] = stamp
    born = np.zeros(m, np.int64)  # the pass that made the edge into each path position
    npass = 0
    changed = True
    while changed and m >= 3:
        changed = False
        npass += 1
        a = p[0]
        mid = p[1]
        dm = d[1]
        bm = born[1]
        b = p[2]
        db = d[2]
        bb = born[2]
        w = 0  # p[:w + 1] is the output so far, ending at a
        r = 3  # next node to read
        while True:
            move = -2  # -2 none (keep mid), -1 shortcut, k >= 0: re-route through nbr[a, k]
            k2 = kab = -1
            cur_len = 0.0
            # without a length cap, a triple of edges older than the last pass is not looked at
            if max_length > 0.0 or npass == 1 or max(bm, bb) >= npass - 1:
                cur = cost[a, dm] + cost[mid, db]
                cur_len = length[a, dm] + length[mid, db]
                best = cur * (1.0 - 1e-12)
                kab = dir_to(a, b, nx, nbr)
                if kab >= 0 and cost[a, kab] < best:
                    if max_length <= 0.0 or total_len - cur_len + length[a, kab] <= max_length:
                        best = cost[a, kab]
                        move = -1
                for k in range(8):
                    c = nbr[a, k]
                    if c < 0 or c == mid or onpath[c] == stamp:
                        continue
                    kcb = dir_to(c, b, nx, nbr)
                    if kcb < 0:
                        continue
                    alt = cost[a, k] + cost[c, kcb]
                    if alt < best:
                        alt_len = length[a, k] + length[c, kcb]
                        if max_length <= 0.0 or total_len - cur_len + alt_len <= max_length:
                            best = alt
                            move = k
                            k2 = kcb
            if move == -1:  # drop mid: (a, b, next)
                total_len += length[a, kab] - cur_len
                mid = b
                dm = kab
                bm = npass
                changed = True
            else:
                if move >= 0:  # mid becomes c (new edges a -> c -> b), kept below
                    c = nbr[a, move]
                    total_len += length[a, move] + length[c, k2] - cur_len
                    onpath[c] = stamp
                    mid = c
                    dm = move
                    bm = npass
                    db = k2
                    bb = npass
                    changed = True
                # keep mid, then (mid, b, next)
                w += 1
                p[w] = mid
                d[w] = dm
                born[w] = bm
                a = mid
                mid = b
                dm = db
                bm = bb
            if r >= m:
                break
            b = p[r]
            db = d[r]
            bb = born[r]
            r += 1
        w += 1
        p[w] = mid
        d[w] = dm
        born[w] = bm
        m = w + 1
    return m


@njit(cache=True)
def edge_sum(p, d, lo, hi, w):  # pragma: no cover - compiled
    """Sum of the edge values ``w[p[t - 1], d[t]]`` for ``t`` in ``lo + 1 .. hi``."""
    s = 0.0
    for t in range(lo + 1, hi + 1):
        s += w[p[t - 1], d[t]]
    return s
