"""Local improvement of a grid path: shortcuts (drop a node) and one-node re-routes.

Used by ``aco-gf`` on each iteration-best path before it deposits (``gf_local_search``); it
moves only along usable grid edges, keeps the path simple, and never looks at the exact
solver.  Compiled with numba and called from :mod:`planner.colony_kernel`.
"""

from __future__ import annotations

from numba import njit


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
