"""The window re-routing of ``aco-gf``'s paths: a small A* per window, and its memo.

:func:`window_search` replaces windows of a path by their cheapest route *through nodes the
ants have walked* inside the window's bounding box (see :mod:`planner.colony.local_search` for the
moves around it); :func:`planner.colony.polish.final_pass` runs it once more with wide windows when
the iterations end. Compiled with numba and called from :mod:`planner.colony.kernel`.

Re-route memo.  A window re-route is a small A*; most of them (about two thirds on the 256 x
256 benchmark maps) search a segment that an earlier iteration already searched, between the
same end nodes at the same cost, and found nothing cheaper.  The memo (:func:`new_memo`, one
direct-mapped entry per ``(start node, end node)`` hash: the segment cost and the iteration of
the search and the box of the nodes it expanded) skips such a search while no cell next to
those nodes has been walked for the first time since.  Why that suffices: the A* expanded
every node it could reach with an estimate below the segment's cost, so a cheaper route now
needs a newly walked node, and the first one along it is next to an expanded node.  The walk
stamps each ``2**MEMO_SHIFT``-cell square block with the iteration in which an ant first
stepped on one of its cells; the skip needs every block of the expanded box, grown by one
cell, to be older than the entry.  What it does not check is the rest of the path (whose
nodes a re-route may not use), which may differ from the earlier search's.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit
from antpath.planner.colony.hop_route import hop_route
from antpath.planner.colony.kernel_args import RerouteMemo, RerouteScratch
from antpath.planner.colony.local_search import edge_sum
from antpath.planner.graph.grid_steps import DC as _DC
from antpath.planner.graph.grid_steps import DR as _DR
from antpath.planner.graph.grid_steps import octile

#: log2 of the side (cells) of the blocks of the re-route memo's first-walk record.
MEMO_SHIFT = 3
#: Entries of the re-route memo (a power of two).
MEMO_SIZE = 4096
#: Relative tilt of the re-routing A*'s heuristic, so that of nodes whose estimates tie the
#: one nearer the window's end is expanded first.  Where step costs are uniform (no threats,
#: or weight 0) many nodes tie and the search used to expand most of them: 5x fewer
#: expansions on the open 512 x 512 map.  It is far above the rounding of the costs' sums
#: (~1e-14) and leaves every route the search returns within 1e-9 (relative) of the cheapest.
TIE_TILT = 1e-9


def new_memo(nx: int, ny: int) -> RerouteMemo:
    """An empty re-route memo for an ``nx`` x ``ny`` grid (see the module notes).

    Returns
    -------
    RerouteMemo
        Keys -1 (empty); ``block_walked`` 0 (the colony's walk keeps it).
    """
    nbx = (nx + (1 << MEMO_SHIFT) - 1) >> MEMO_SHIFT
    nby = (ny + (1 << MEMO_SHIFT) - 1) >> MEMO_SHIFT
    return RerouteMemo(np.full(MEMO_SIZE, -1, np.int64), np.zeros(MEMO_SIZE),
                       np.zeros(MEMO_SIZE, np.int64), np.zeros((MEMO_SIZE, 4), np.int64),
                       np.zeros(nbx * nby, np.int32), nbx)  # fmt: skip


def new_scratch(n: int, cap: int, window: int, nx: int, ny: int) -> RerouteScratch:
    """The re-routing scratch of a colony run on ``n`` nodes (one entry each when
    ``window`` is 0: no re-routing).

    Parameters
    ----------
    n : int
        Graph nodes.
    cap : int
        Room of a path, nodes (the node limit or ``n``, plus one).
    window : int
        Path nodes per window (0: none); sizes the heap (:func:`heap_entries`).
    nx, ny : int
        Grid size in nodes.

    Returns
    -------
    RerouteScratch
        Zeroed labels and statistics, the rest uninitialised.
    """
    size = n if window > 0 else 1
    heap = heap_entries(window, nx, ny) if window else 1
    return RerouteScratch(
        np.zeros(size, np.int64), np.zeros(1, np.int64), np.empty(size),
        np.empty(size, np.int64), np.empty(size, np.int64),
        np.empty(cap if window > 0 else 1, np.int64), np.empty(heap), np.empty(heap, np.int64),
        np.zeros(4, np.int64),
    )  # fmt: skip


@njit(cache=True, inline="always")
def heap_push(hk, hv, size, key, val):  # pragma: no cover - compiled
    """Push ``(key, val)`` onto the binary min-heap ``hk[:size]``, ``hv[:size]``; new size.

    Sift-up moves the hole, not the entry (the same final order as swapping, fewer stores).
    """
    i = size
    while i > 0:
        par = (i - 1) >> 1
        if hk[par] <= key:
            break
        hk[i] = hk[par]
        hv[i] = hv[par]
        i = par
    hk[i] = key
    hv[i] = val
    return size + 1


@njit(cache=True, inline="always")
def heap_pop(hk, hv, size):  # pragma: no cover - compiled
    """Pop the smallest ``(key, val)`` of the heap; returns ``(key, val, new size)``.

    Sift-down moves the hole, not the last entry (the same final order as swapping).
    """
    key = hk[0]
    val = hv[0]
    size -= 1
    lk = hk[size]
    lv = hv[size]
    i = 0
    while True:
        lo = 2 * i + 1
        if lo >= size:
            break
        # the smaller child, without a branch (hk[size] is still in the array; measured
        # about 6 % less window time on 512 x 512)
        lo += (lo + 1 < size) & (hk[lo + 1] < hk[lo])
        if lk <= hk[lo]:
            break
        hk[i] = hk[lo]
        hv[i] = hv[lo]
        i = lo
    hk[i] = lk
    hv[i] = lv
    return key, val, size


@njit(cache=True)
def _walked_since(bwalk, nbx, box, since):  # pragma: no cover - compiled
    """True when a block of the cell ``box = (c0, c1, r0, r1)``, grown by one cell, had a cell
    walked for the first time after iteration ``since`` (``bwalk``: see :func:`new_memo`)."""
    nby = bwalk.shape[0] // nbx
    bc0 = max(box[0] - 1, 0) >> MEMO_SHIFT
    bc1 = min((box[1] + 1) >> MEMO_SHIFT, nbx - 1)
    for br in range(max(box[2] - 1, 0) >> MEMO_SHIFT, min((box[3] + 1) >> MEMO_SHIFT, nby - 1) + 1):
        for bc in range(bc0, bc1 + 1):
            if bwalk[br * nbx + bc] > since:
                return True
    return False


@njit(cache=True)
def _reroute(
    p, d, m, i, j, g, seen, onpath, stamp, margin, cap, max_length, ws, memo, now
):  # pragma: no cover
    """Cheapest re-route of ``p[i..j]`` inside its bounding box (+ ``margin`` cells).

    ``g = (cost, length, nbr, nx, lb, emask)``: ``lb`` a lower bound of the cost per grid
    step (``(1 - weight) grid``: the search is A* towards the window's end node with the
    octile distance, which only prunes; tilted by :data:`TIE_TILT`, so a route it returns
    is within that of the box's cheapest), ``emask`` the graph's edge bits
    (:func:`planner.graph.grid_steps.edge_bits`; the search reads no row of ``nbr``).
    ``ws`` is the scratch (a :class:`~planner.colony.kernel_args.RerouteScratch`, or a tuple
    in its field order; its heap is allocated here when the box needs more than it holds),
    ``memo`` a :func:`new_memo` and ``now`` the current iteration (1-based).
    Only nodes some ant has walked (``seen``) and not elsewhere on the path are used.  The
    segment is replaced in place when strictly cheaper and the path stays within ``cap``
    nodes and ``max_length``; when the cheapest route has too many nodes for ``cap``, the
    cheapest one with few enough (:func:`planner.colony.hop_route.hop_route`, same box and nodes)
    is taken instead, and leaves no memo entry (its result depends on the path's node
    count, which the memo does not record).  Returns the new node count.
    """
    cost, length, nbr, nx, lb, emask = g
    lab, lcount, dist, par, pdk, seg, hk, hv, stats = ws
    lbt = lb * (1.0 + TIE_TILT)  # the heuristic's bound, tilted: ties go towards dst
    c = c0 = c1 = p[i] % nx
    r = r0 = r1 = p[i] // nx
    for t in range(i + 1, j + 1):  # cells stepped along the directions: no division
        c += _DC[d[t]]
        r += _DR[d[t]]
        c0 = min(c0, c)
        c1 = max(c1, c)
        r0 = min(r0, r)
        r1 = max(r1, r)
    # the box, clipped to the grid (no node lies outside it; keeps a wide window's box small)
    ny = nbr.shape[0] // nx
    c0, c1 = max(c0 - margin, 0), min(c1 + margin, nx - 1)
    r0, r1 = max(r0 - margin, 0), min(r1 + margin, ny - 1)
    old = edge_sum(p, d, i, j, cost)
    src = p[i]
    dst = p[j]
    mkey, mcost, mit, mbox, bwalk, nbx = memo
    mk = src * nbr.shape[0] + dst
    h = ((src * 40503) ^ (dst * 2654435761)) & (mkey.shape[0] - 1)
    # the same search as entry h, and no cell next to its expanded nodes newly walked since
    if mkey[h] == mk and mcost[h] == old and not _walked_since(bwalk, nbx, mbox[h], mit[h]):
        stats[3] += 1
        return m
    for t in range(i + 1, j):
        onpath[p[t]] = stamp - 1  # the segment's own nodes are free to reuse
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
    size = heap_push(hk, hv, 0, octile(src % nx - dc0, src // nx - dr0, lbt), src)
    found = False
    ec0 = ec1 = src % nx  # the box of the expanded nodes
    er0 = er1 = src // nx
    while size > 0:
        key, v, size = heap_pop(hk, hv, size)
        if key >= old * (1.0 - 1e-12):
            break  # no route through the rest can be accepted (strictly cheaper by 1e-12)
        vc = v % nx  # the only divisions of an expansion: neighbours step from (vc, vr)
        vr = v // nx
        if key > dist[v] + octile(vc - dc0, vr - dr0, lbt):
            continue  # stale entry
        if v == dst:
            found = True
            break
        stats[1] += 1
        ec0 = min(ec0, vc)
        ec1 = max(ec1, vc)
        er0 = min(er0, vr)
        er1 = max(er1, vr)
        dv = dist[v]
        em = emask[v]
        for k in range(8):
            c = vc + _DC[k]
            r = vr + _DR[k]
            # written out, not a shared helper: as an inlined function (with the box as a
            # tuple) this filter made long plans about 20 % slower, measured
            if c < c0 or c > c1 or r < r0 or r > r1 or not (em >> k) & 1:
                continue
            w = r * nx + c  # the edge's head, from the edge mask: no row of nbr is read
            if seen[w] == 0 or (onpath[w] == stamp and w != dst):
                continue
            nd = dv + cost[v, k]
            if lab[w] != ls or nd < dist[w]:
                lab[w] = ls
                dist[w] = nd
                par[w] = v
                pdk[w] = k
                size = heap_push(hk, hv, size, nd + octile(c - dc0, r - dr0, lbt), w)
    ns = 0
    new_len = 0.0
    improved = found and dist[dst] < old * (1.0 - 1e-12)
    new_cost = dist[dst]
    hop = False  # the route is hop-limited: no memo entry (it depends on the path's node count)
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
        if not improved:
            # too many nodes: the cheapest route with at most ``room`` edges instead
            lcount[0] += 1
            ns, new_cost, new_len = hop_route(
                src, dst, room, (c0, c1, r0, r1), g, seen, onpath, stamp, old * (1.0 - 1e-12),
                seg, pdk, lab, lcount[0], stats,
            )  # fmt: skip
            improved = ns > 0
            hop = True
        if improved and max_length > 0.0:
            total = edge_sum(p, d, 0, m - 1, length)
            improved = total - edge_sum(p, d, i, j, length) + new_len <= max_length
    mkey[h] = mk if (improved and not hop) or not found else -1  # (refused/hop-limited: none)
    mit[h] = now
    mbox[h, 0] = ec0
    mbox[h, 1] = ec1
    mbox[h, 2] = er0
    mbox[h, 3] = er1
    if not improved:
        mcost[h] = old
        for t in range(i + 1, j):
            onpath[p[t]] = stamp
        return m
    mcost[h] = new_cost  # the new segment's cost, summed in the order edge_sum sums it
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


def heap_entries(window: int, nx: int, ny: int) -> int:
    """Entries of an A* heap that holds every push of :func:`window_search`'s largest box.

    Parameters
    ----------
    window : int
        Path nodes per window (> 0); the box is the window's bounding box grown by
        ``max(2, window // 4)`` cells, the margin :func:`window_search` uses.
    nx, ny : int
        Grid size in nodes (the box is no larger than the grid).

    Returns
    -------
    int
        Eight pushes per node of the box, and room for the first.
    """
    margin = max(2, window // 4)
    side = min(max(nx, ny), window + 2 * margin + 1)
    return 8 * side * side + 8


@njit(cache=True)
def window_search(
    p, d, m, g, seen, onpath, stamp, window, cap, max_length, ws, memo, now
):  # pragma: no cover
    """Iterated window re-routing of a path over the nodes the ants have walked.

    Windows of ``window`` path nodes, half-overlapping, are each replaced by the cheapest
    route between their end nodes inside their bounding box grown by ``window // 4`` cells,
    through nodes marked in ``seen`` and off the rest of the path; passes repeat until one
    changes nothing (at most 4), and a pass after the first re-routes only the windows that
    overlap the span of path indices changed by the pass before (the others would search the
    same segment in the same box again).  ``g = (cost, length, nbr, nx, lb, emask)``; ``ws`` the
    scratch of :func:`_reroute` (``label <= label_count[0]`` everywhere), ``memo`` and ``now`` its
    re-route memo and the current iteration.  ``onpath`` must hold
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
                m = _reroute(
                    p, d, m, i, j, g, seen, onpath, stamp, margin, cap, max_length, ws, memo, now
                )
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
