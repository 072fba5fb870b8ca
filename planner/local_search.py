"""Local improvement of a grid path: shortcuts, one-node re-routes, window re-routing.

Used by ``aco-gf`` on each iteration-best path before it deposits (``gf_local_search``).
:func:`local_search` drops nodes and re-routes single nodes; :func:`window_search` replaces
windows of the path by their cheapest route *through nodes the ants have walked* inside the
window's bounding box (a large-neighbourhood move: the colony's exploration decides which
corridors are available, the search only straightens what the ants found).  Moves go along
usable grid edges, keep the path simple and within the node and length limits, and never look
at the exact solver or a cost-to-go.  Compiled with numba and called from
:mod:`planner.colony_kernel`.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit


@njit(cache=True, inline="always")
def dir_to(a, b, nx, nbr):  # pragma: no cover - compiled
    """Direction index of the usable edge a -> b, or -1 (no integer division)."""
    d = b - a
    # E, NE, N, NW, W, SW, S, SE as in planner.graph.DIRECTIONS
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
    """
    total_len = 0.0
    for i in range(1, m):
        total_len += length[p[i - 1], d[i]]
    for i in range(m):
        onpath[p[i]] = stamp
    changed = True
    while changed:
        changed = False
        i = 0
        while i + 2 < m:
            a = p[i]
            mid = p[i + 1]
            b = p[i + 2]
            cur = cost[a, d[i + 1]] + cost[mid, d[i + 2]]
            cur_len = length[a, d[i + 1]] + length[mid, d[i + 2]]
            best = cur * (1.0 - 1e-12)
            move = -2  # -2 none, -1 shortcut, k >= 0: re-route through nbr[a, k]
            k2 = -1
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
            if move == -1:
                total_len += length[a, kab] - cur_len
                for t in range(i + 1, m - 1):
                    p[t] = p[t + 1]
                    d[t] = d[t + 1]
                d[i + 1] = kab
                m -= 1
                changed = True
            elif move >= 0:
                c = nbr[a, move]
                total_len += length[a, move] + length[c, k2] - cur_len
                p[i + 1] = c
                d[i + 1] = move
                d[i + 2] = k2
                onpath[c] = stamp
                changed = True
                i += 1
            else:
                i += 1
    return m


@njit(cache=True)
def _heap_push(hk, hv, size, key, val):  # pragma: no cover - compiled
    i = size
    hk[i] = key
    hv[i] = val
    while i > 0:
        par = (i - 1) >> 1
        if hk[par] <= hk[i]:
            break
        hk[i], hk[par] = hk[par], hk[i]
        hv[i], hv[par] = hv[par], hv[i]
        i = par
    return size + 1


@njit(cache=True)
def _heap_pop(hk, hv, size):  # pragma: no cover - compiled
    key = hk[0]
    val = hv[0]
    size -= 1
    hk[0] = hk[size]
    hv[0] = hv[size]
    i = 0
    while True:
        lo = 2 * i + 1
        if lo >= size:
            break
        if lo + 1 < size and hk[lo + 1] < hk[lo]:
            lo += 1
        if hk[i] <= hk[lo]:
            break
        hk[i], hk[lo] = hk[lo], hk[i]
        hv[i], hv[lo] = hv[lo], hv[i]
        i = lo
    return key, val, size


@njit(cache=True)
def edge_sum(p, d, lo, hi, w):  # pragma: no cover - compiled
    """Sum of the edge values ``w[p[t - 1], d[t]]`` for ``t`` in ``lo + 1 .. hi``."""
    s = 0.0
    for t in range(lo + 1, hi + 1):
        s += w[p[t - 1], d[t]]
    return s


@njit(cache=True, inline="always")
def _octile(v, gc, gr, nx, lb):  # pragma: no cover - compiled
    """``lb`` x the octile step distance from node ``v`` to cell ``(gc, gr)``."""
    dc = abs(v % nx - gc)
    dr = abs(v // nx - gr)
    return lb * (max(dc, dr) + 0.41421356237309503 * min(dc, dr))


@njit(cache=True)
def _reroute(
    p, d, m, i, j, g, seen, onpath, stamp, margin, cap, max_length, ws
):  # pragma: no cover
    """Cheapest re-route of ``p[i..j]`` inside its bounding box (+ ``margin`` cells).

    ``g = (cost, length, nbr, nx, lb)``, ``lb`` a lower bound of the cost per grid step
    (``(1 - weight) grid``: the search is A* towards the window's end node with the octile
    distance, which only prunes); ``ws = (lab, lcount, dist, par, pdk, seg, hk, hv, stats)`` is
    scratch (``hk``, ``hv``: the heap, allocated here when the box needs more than it holds;
    ``stats[0]`` counts the searches, ``stats[1]`` the nodes they expanded, ``stats[2]`` the
    re-routes taken).
    Only nodes some ant has walked (``seen``) and not elsewhere on the path are used.  The
    segment is replaced in place when strictly cheaper and the path stays within ``cap``
    nodes and ``max_length``.  Returns the new node count.
    """
    cost, length, nbr, nx, lb = g
    lab, lcount, dist, par, pdk, seg, hk, hv, stats = ws
    c0 = c1 = p[i] % nx
    r0 = r1 = p[i] // nx
    for t in range(i + 1, j + 1):
        c0 = min(c0, p[t] % nx)
        c1 = max(c1, p[t] % nx)
        r0 = min(r0, p[t] // nx)
        r1 = max(r1, p[t] // nx)
    c0, c1, r0, r1 = c0 - margin, c1 + margin, r0 - margin, r1 + margin
    old = edge_sum(p, d, i, j, cost)
    for t in range(i + 1, j):
        onpath[p[t]] = stamp - 1  # the segment's own nodes are free to reuse
    src = p[i]
    dst = p[j]
    lcount[0] += 1
    ls = lcount[0]
    area = (c1 - c0 + 1) * (r1 - r0 + 1)
    if hk.shape[0] < 8 * area + 8:
        hk = np.empty(8 * area + 8)
        hv = np.empty(8 * area + 8, dtype=np.int64)
    stats[0] += 1
    lab[src] = ls
    dist[src] = 0.0
    par[src] = -1
    dc0 = dst % nx
    dr0 = dst // nx
    size = _heap_push(hk, hv, 0, _octile(src, dc0, dr0, nx, lb), src)
    found = False
    while size > 0:
        key, v, size = _heap_pop(hk, hv, size)
        if key >= old * (1.0 - 1e-12):
            break  # no route through the rest can be accepted (strictly cheaper by 1e-12)
        if key > dist[v] + _octile(v, dc0, dr0, nx, lb):
            continue  # stale entry
        if v == dst:
            found = True
            break
        stats[1] += 1
        for k in range(8):
            w = nbr[v, k]
            if w < 0 or seen[w] == 0 or (onpath[w] == stamp and w != dst):
                continue
            c = w % nx
            r = w // nx
            if c < c0 or c > c1 or r < r0 or r > r1:
                continue
            nd = dist[v] + cost[v, k]
            if lab[w] != ls or nd < dist[w]:
                lab[w] = ls
                dist[w] = nd
                par[w] = v
                pdk[w] = k
                size = _heap_push(hk, hv, size, nd + _octile(w, dc0, dr0, nx, lb), w)
    ns = 0
    new_len = 0.0
    improved = found and dist[dst] < old * (1.0 - 1e-12)
    if improved:
        # the new segment may hold at most this many nodes (the path stays within cap nodes,
        # and seg has room for it); a longer cheaper route is refused, not written past seg
        room = min(cap - (m - (j - i)), seg.shape[0])
        v = dst
        while v != src:
            if ns >= room:
                improved = False
                break
            seg[ns] = v
            new_len += length[par[v], pdk[v]]
            ns += 1
            v = par[v]
        if improved and max_length > 0.0:
            total = edge_sum(p, d, 0, m - 1, length)
            improved = total - edge_sum(p, d, i, j, length) + new_len <= max_length
    if not improved:
        for t in range(i + 1, j):
            onpath[p[t]] = stamp
        return m
    stats[2] += 1
    shift = ns - (j - i)
    if shift > 0:
        for t in range(m - 1, j, -1):
            p[t + shift] = p[t]
            d[t + shift] = d[t]
    elif shift < 0:
        for t in range(j + 1, m):
            p[t + shift] = p[t]
            d[t + shift] = d[t]
    for s in range(ns):
        v = seg[ns - 1 - s]
        p[i + 1 + s] = v
        d[i + 1 + s] = pdk[v]
        onpath[v] = stamp
    return m + shift


@njit(cache=True)
def window_search(p, d, m, g, seen, onpath, stamp, window, cap, max_length, ws):  # pragma: no cover
    """Iterated window re-routing of a path over the nodes the ants have walked.

    Windows of ``window`` path nodes, half-overlapping, are each replaced by the cheapest
    route between their end nodes inside their bounding box grown by ``window // 4`` cells,
    through nodes marked in ``seen`` and off the rest of the path; passes repeat until one
    changes nothing (at most 4), and a pass after the first re-routes only the windows that
    overlap the span of path indices changed by the pass before (the others would search the
    same segment in the same box again).  ``g = (cost, length, nbr, nx, lb)``; ``ws`` the
    scratch of :func:`_reroute` (``lab <= lcount[0]`` everywhere).  ``onpath`` must hold
    ``stamp`` for the path's nodes and less for all others.  Returns the new node count.
    """
    margin = max(2, window // 4)
    lo = 0
    hi = m
    for _ in range(4):
        before = edge_sum(p, d, 0, m - 1, g[0])
        new_lo = m + 1
        new_hi = -1
        i = 0
        while i + 2 <= m - 1:
            j = min(i + window, m - 1)
            if j >= lo and i <= hi:
                m0 = m
                c0 = edge_sum(p, d, i, j, g[0])
                m = _reroute(p, d, m, i, j, g, seen, onpath, stamp, margin, cap, max_length, ws)
                shift = m - m0
                if shift != 0 or edge_sum(p, d, i, j + shift, g[0]) != c0:
                    if hi > j:
                        hi += shift
                    if new_hi > j:
                        new_hi += shift
                    new_lo = min(new_lo, i)
                    new_hi = max(new_hi, j + shift)
            i += max(1, window // 2)
        if not edge_sum(p, d, 0, m - 1, g[0]) < before * (1.0 - 1e-12):
            break
        lo = new_lo
        hi = new_hi
    return m
