"""The obstacle-aware goal-distance field of the ``aco-gf`` guidance (``gf_guidance = "field"``).

:func:`goal_distance` is, for every free cell, an any-angle distance in metres to the goal
*over the free cells of the occupancy grid*: straight segments between cell centres that touch
no blocked cell and cut no blocked corner, chained round the walls (lazy Theta*, Nash, Koenig
and Tovey, AAAI 2010, run once from the goal over the whole grid). Where the goal is in sight
it is the straight-line distance ``d_jD`` of the paper's guidance factor, bit for bit, so on a
map without walls (Table I) the field guidance and the straight-line ``progress`` guidance are
the same; behind a wall it is the length round it instead of through it.

What it ignores: the threats, their safety radius, the critical value ``R`` and
``cost.weight``. It is a geometric guidance that knows where the walls are, not the cost-to-go
of the planning problem and not the exact solver (which it never calls): with threats and a
weight > 0 the cheapest path does not follow it, and finding that path is the colony's (and
its local search's) work. Without threats and with weight 0 it is close to the grid optimum's
length (any-angle, so up to ~8 % shorter than the 8-connected path), and the colony then mostly
follows it.

Computed once per graph (the graph fixes the goal): a binary heap and one line-of-sight test
per cell, O(1) where the box between a cell and its parent holds no blocked cell (summed-area
table); cached on the graph with the edge weights built from it (:func:`per_graph`).
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.planner.colony.window_reroute import heap_pop, heap_push
from antpath.planner.graph.build import Graph
from antpath.planner.graph.grid_steps import DC as _DC
from antpath.planner.graph.grid_steps import DR as _DR

_SQRT2 = np.sqrt(2.0)

#: Per-graph cache: ``graph -> {key: value}`` (weak: it goes with the graph).
_CACHE: weakref.WeakKeyDictionary[Graph, dict[Any, Any]] = weakref.WeakKeyDictionary()


@njit(cache=True, inline="always")
def _los(blocked, sat, c0, r0, c1, r1):  # pragma: no cover - compiled
    """True when the segment between the centres of two cells crosses only free cells.

    Walks every cell the segment touches; where it passes exactly through a cell corner both
    side cells must be free (the graph's no-corner-cutting rule). ``sat`` is the summed-area
    table of ``blocked``: a bounding box without a blocked cell needs no walk.
    """
    ca, cb = min(c0, c1), max(c0, c1)
    ra, rb = min(r0, r1), max(r0, r1)
    if sat[rb + 1, cb + 1] - sat[ra, cb + 1] - sat[rb + 1, ca] + sat[ra, ca] == 0:
        return True
    dx = abs(c1 - c0)
    dy = abs(r1 - r0)
    sx = 1 if c1 > c0 else -1
    sy = 1 if r1 > r0 else -1
    c = c0
    r = r0
    ix = 0
    iy = 0
    while ix < dx or iy < dy:
        dec = (1 + 2 * ix) * dy - (1 + 2 * iy) * dx
        if dec == 0:
            if blocked[r, c + sx] or blocked[r + sy, c]:
                return False
            c += sx
            r += sy
            ix += 1
            iy += 1
        elif dec < 0:
            c += sx
            ix += 1
        else:
            r += sy
            iy += 1
        if blocked[r, c]:
            return False
    return True


@njit(cache=True, inline="always")
def _step(blocked, c, r, k):  # pragma: no cover - compiled
    """The free cell one step from ``(c, r)`` in direction ``k`` (no corner cut), or -1."""
    ny, nx = blocked.shape
    c2 = c + _DC[k]
    r2 = r + _DR[k]
    if c2 < 0 or c2 >= nx or r2 < 0 or r2 >= ny or blocked[r2, c2]:
        return -1
    if _DC[k] != 0 and _DR[k] != 0 and (blocked[r, c2] or blocked[r2, c]):
        return -1
    return c2 + r2 * nx


@njit(cache=True)
def _field(blocked, goal, xmin, ymin, grid):  # pragma: no cover - compiled
    """Any-angle distance (m) from every free cell to ``goal``; inf where cut off.

    Lazy Theta* run from the goal over all cells (Nash, Koenig and Tovey, AAAI 2010): a cell
    relaxed from ``v`` takes ``v``'s parent as its own, priced by the straight segment, and the
    segment's line of sight is checked when the cell is expanded (if it is blocked, the cell
    falls back to its best expanded grid neighbour). Where the goal is in sight the value is
    the straight-line distance, computed as ``planner.colony.weights.edge_weights`` computes it.
    """
    ny, nx = blocked.shape
    n = nx * ny
    sat = np.zeros((ny + 1, nx + 1), dtype=np.int64)
    for r in range(ny):
        for c in range(nx):
            sat[r + 1, c + 1] = sat[r, c + 1] + sat[r + 1, c] - sat[r, c] + blocked[r, c]
    dist = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    done = np.zeros(n, dtype=np.bool_)
    cap = 1024
    hk = np.empty(cap)
    hv = np.empty(cap, dtype=np.int64)
    dist[goal] = 0.0
    parent[goal] = goal
    hk[0] = 0.0
    hv[0] = goal
    size = 1
    step = np.empty(8)
    for k in range(8):
        step[k] = grid * (_SQRT2 if _DC[k] != 0 and _DR[k] != 0 else 1.0)
    while size > 0:
        d, v, size = heap_pop(hk, hv, size)
        if done[v] or d > dist[v]:
            continue
        done[v] = True
        vc = v % nx
        vr = v // nx
        pv = parent[v]
        if pv != v and not _los(blocked, sat, pv % nx, pv // nx, vc, vr):
            # no line of sight to the assumed parent: the best expanded grid neighbour
            best = np.inf
            for k in range(8):
                w = _step(blocked, vc, vr, k)
                if w >= 0 and done[w] and dist[w] + step[k] < best:
                    best = dist[w] + step[k]
                    pv = w
            dist[v] = best
            parent[v] = pv
        pc = pv % nx
        pr = pv // nx
        px = xmin + pc * grid
        py = ymin + pr * grid
        for k in range(8):
            u = _step(blocked, vc, vr, k)
            if u < 0 or done[u]:
                continue
            c = u % nx
            r = u // nx
            # through v's parent along a straight segment (line of sight checked lazily)
            nd = dist[pv] + np.hypot(xmin + c * grid - px, ymin + r * grid - py)
            if nd < dist[u]:
                dist[u] = nd
                parent[u] = pv
                if size == cap:
                    cap *= 2
                    hk2 = np.empty(cap)
                    hv2 = np.empty(cap, dtype=np.int64)
                    hk2[:size] = hk[:size]
                    hv2[:size] = hv[:size]
                    hk = hk2
                    hv = hv2
                size = heap_push(hk, hv, size, nd, u)
    return dist


def goal_distance(graph: Graph) -> NDArray[np.float64]:
    """Obstacle-aware distance (m) from every node to the goal over free cells, shape (n,).

    Threats, safety radius, ``R`` and the cost weight are ignored (see the module notes);
    ``inf`` for cells with no free route to the goal (and for blocked cells). Cached per graph.
    """
    return per_graph(graph, "goal_distance", lambda: _goal_distance(graph))


def _goal_distance(graph: Graph) -> NDArray[np.float64]:
    p = graph.problem
    out = _field(np.ascontiguousarray(p.blocked), graph.goal, float(p.xmin), float(p.ymin),
                 float(p.grid))  # fmt: skip
    out.setflags(write=False)
    return out


def per_graph(graph: Graph, key: Any, make: Any) -> Any:
    """``make()`` computed once per ``(graph, key)`` and kept as long as the graph lives.

    At most 8 entries per graph (the oldest is dropped): the field, the edge bit mask and a few
    weight tables (one per guidance exponent and heuristic setting).
    """
    slot = _CACHE.setdefault(graph, {})
    if key not in slot:
        if len(slot) >= 8:
            slot.pop(next(iter(slot)))
        slot[key] = make()
    return slot[key]
