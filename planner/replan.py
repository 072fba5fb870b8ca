"""Re-planning when the world changes: update the graph, move the start, carry the pheromone.

The paper's case for ACO is that a new threat needs no roadmap rebuild. These functions make
that cheap and exact:

* :func:`add_threats` updates a :class:`~planner.graph.build.Graph` for new threat points in
  ``O(edges)`` per threat: the node threat ``eps`` and every edge's threat integral gain the
  new threat's term (the same operations, in the same order, as :func:`build_graph`, so the
  result is bit-for-bit the rebuilt graph), and nodes or edges that now violate the safety
  radius or ``R`` are dropped;
* :func:`block_cells` blocks the cells under a rectangle, dropping their nodes and edges and
  the diagonals that would cut their corners;
* :func:`remove_threats` rebuilds (a removed threat can make any far node usable again; the
  rebuild is exact and removal is not on the time-critical path);
* :func:`snap_start` finds the usable node nearest a pose whose straight link from the pose
  is clear (the robot's position when the new plan is ready), :func:`escape_node` the one a
  robot inside a safety zone can leave it for, :func:`with_start` re-roots the graph there;
* :func:`map_pheromone` carries a run's pheromone onto the updated graph for a warm start.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from antpath.planner.cost import edge_cost, point_segment_distance
from antpath.planner.graph.build import DIRECTIONS, OPPOSITE, Graph, build_graph
from antpath.planner.graph.kernels import add_threat_inplace
from antpath.planner.problem import Problem
from antpath.planner.result import Pheromone
from antpath.planner.smoothing.free_space import FreeSpace


def _frozen(
    graph: Graph,
    problem: Problem,
    eps: NDArray[np.float64],
    usable: NDArray[np.bool_],
    nbr: NDArray[np.int32],
    length: NDArray[np.float64],
    threat: NDArray[np.float64],
    cost: NDArray[np.float64] | None = None,
) -> Graph:
    """A graph from updated arrays (costs recomputed unless given; arrays frozen)."""
    p = problem
    if cost is None:
        cost = np.where(nbr >= 0, edge_cost(length, threat, p.weight), np.inf)
    for arr in (eps, usable, nbr, length, threat, cost):
        arr.setflags(write=False)
    return replace(graph, problem=p, eps=eps, usable=usable, nbr=nbr, length=length,
                   threat_table=threat, cost=cost)  # fmt: skip


def _drop_edges(
    arrays: tuple[NDArray, ...], nbr: NDArray[np.int32], v: NDArray[np.int64], k: NDArray[np.int64]
) -> None:
    """Remove edges ``(v[i], k[i])`` (usable ones) and their reverse edges, in place."""
    ok = nbr[v, k] >= 0
    v, k = v[ok], k[ok]
    j = nbr[v, k].astype(np.int64)
    kr = OPPOSITE[k]
    for arr in arrays:
        arr[v, k] = np.inf
        arr[j, kr] = np.inf
    nbr[v, k] = -1
    nbr[j, kr] = -1


def add_threats(graph: Graph, points: ArrayLike) -> Graph:
    """The graph of ``graph.problem`` with threat points appended (equal to a rebuild).

    Parameters
    ----------
    graph : Graph
        The current graph.
    points : array_like, shape (K, 2)
        New threat points in metres.

    Returns
    -------
    Graph
        ``build_graph(problem with the threats appended, graph.r_critical)`` with the same
        start and goal nodes (which may now be unusable: check ``usable``).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = graph.problem
    problem = replace(p, threats=np.vstack([p.threats, pts]))
    xy = p.node_xy(np.arange(p.n, dtype=np.int64))
    eps, usable = np.array(graph.eps), np.array(graph.usable)
    nbr, length, threat = np.array(graph.nbr), np.array(graph.length), np.array(graph.threat)
    cost = np.array(graph.cost)
    for tx, ty in pts:
        add_threat_inplace(
            xy, eps, usable, nbr, length, threat, cost, float(tx), float(ty),
            float(p.safety_radius), float(graph.r_critical), float(p.weight),
        )  # fmt: skip
    return _frozen(graph, problem, eps, usable, nbr, length, threat, cost)


def cells_under(graph: Graph, rect: tuple[float, float, float, float]) -> NDArray[np.bool_]:
    """Mask (ny, nx) of the cells (squares of side ``grid`` centred on the nodes) that overlap
    the interior of ``rect = (xmin, ymin, xmax, ymax)`` in metres."""
    p = graph.problem
    h = 0.5 * p.grid
    cx = p.xmin + np.arange(p.nx) * p.grid
    cy = p.ymin + np.arange(p.ny) * p.grid
    x0, y0, x1, y1 = rect
    colmask = (cx + h > x0) & (cx - h < x1)
    rowmask = (cy + h > y0) & (cy - h < y1)
    return rowmask[:, None] & colmask[None, :]


def covered_rect(
    problem: Problem, rect: tuple[float, float, float, float]
) -> tuple[float, float, float, float] | None:
    """The union of the node squares that ``rect`` (m) overlaps, ``(x0, y0, x1, y1)`` in metres
    (what a block event blocks), or None when it overlaps none."""
    h = 0.5 * problem.grid
    cx = problem.xmin + np.arange(problem.nx) * problem.grid
    cy = problem.ymin + np.arange(problem.ny) * problem.grid
    x0, y0, x1, y1 = rect
    cols = np.flatnonzero((cx + h > x0) & (cx - h < x1))
    rows = np.flatnonzero((cy + h > y0) & (cy - h < y1))
    if not len(cols) or not len(rows):
        return None
    return (float(cx[cols[0]] - h), float(cy[rows[0]] - h), float(cx[cols[-1]] + h),
            float(cy[rows[-1]] + h))  # fmt: skip


def block_cells(graph: Graph, rect: tuple[float, float, float, float]) -> Graph:
    """The graph with the cells under ``rect`` blocked (equal to a rebuild).

    Only the nodes of the newly blocked cells and their 8-neighbours are visited: the edges
    touching those cells and the diagonals that would cut their corners are removed.

    Parameters
    ----------
    graph : Graph
    rect : tuple of float
        ``(xmin, ymin, xmax, ymax)`` in metres; every cell overlapping it is blocked.

    Returns
    -------
    Graph
    """
    p = graph.problem
    new = cells_under(graph, rect) & ~p.blocked
    blocked = p.blocked | new
    if p.footprint is not None:  # the body's rules reach further than the cells' neighbours
        box = covered_rect(p, rect)
        if box is None:
            return graph
        field = p.field().with_box(box)
        rebuilt = build_graph(replace(p, blocked=blocked, clearance=field), graph.r_critical,
                              check_ends=False)  # fmt: skip
        return replace(rebuilt, start=graph.start, goal=graph.goal)
    problem = replace(p, blocked=blocked)
    usable = np.array(graph.usable) & ~new.reshape(-1)
    nbr, length, threat = np.array(graph.nbr), np.array(graph.length), np.array(graph.threat)
    cost = np.array(graph.cost)
    rows, cols = np.nonzero(new)
    if len(rows):
        r = np.arange(max(rows.min() - 1, 0), min(rows.max() + 1, p.ny - 1) + 1)
        c = np.arange(max(cols.min() - 1, 0), min(cols.max() + 1, p.nx - 1) + 1)
        rr, cc = np.meshgrid(r, c, indexing="ij")
        v = (cc + rr * p.nx).reshape(-1)
        col, row = cc.reshape(-1), rr.reshape(-1)
        drop = np.zeros((len(v), 8), bool)
        sub = nbr[v]
        ok = sub >= 0
        drop |= ~usable[v][:, None] | (ok & ~usable[np.where(ok, sub, 0)])
        for k in (1, 3, 5, 7):  # diagonals: no corner cutting past a blocked cell
            dc, dr = DIRECTIONS[k]
            e = ok[:, k]
            drop[e, k] |= blocked[row[e], col[e] + dc] | blocked[row[e] + dr, col[e]]
        vi, ki = np.nonzero(drop)
        _drop_edges((length, threat, cost), nbr, v[vi], ki)
    return _frozen(graph, problem, np.array(graph.eps), usable, nbr, length, threat, cost)


def remove_threats(graph: Graph, indices: ArrayLike) -> Graph:
    """The graph with some threats removed (rebuilt: exact, and not time-critical).

    Parameters
    ----------
    graph : Graph
    indices : array_like of int
        Indices into ``graph.problem.threats``.

    Returns
    -------
    Graph
        With the same start and goal nodes (a removal cannot make them unusable).
    """
    p = graph.problem
    keep = np.ones(len(p.threats), bool)
    keep[np.asarray(indices, dtype=np.int64)] = False
    problem = replace(p, threats=p.threats[keep])
    g = build_graph(problem, graph.r_critical, check_ends=False)
    return replace(g, start=graph.start, goal=graph.goal)


def _crosses_blocked(graph: Graph, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    """True when the segment ``a -> b`` (m) crosses a blocked cell (sampled at a quarter cell)."""
    p = graph.problem
    n = max(2, math.ceil(4.0 * float(np.hypot(*(b - a))) / p.grid) + 1)
    s = np.linspace(0.0, 1.0, n)[:, None]
    q = a + s * (b - a)
    c = np.clip(np.rint((q[:, 0] - p.xmin) / p.grid).astype(np.int64), 0, p.nx - 1)
    r = np.clip(np.rint((q[:, 1] - p.ymin) / p.grid).astype(np.int64), 0, p.ny - 1)
    return bool(p.blocked[r, c].any())


def link_clear(graph: Graph, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    """True when the segment ``a -> b`` (m) crosses no blocked cell (sampled at a quarter
    cell) and keeps ``safety_radius`` from every threat."""
    p = graph.problem
    if len(p.threats) and p.safety_radius > 0.0:
        d = point_segment_distance(p.threats, a, b)
        if float(np.min(d)) < p.safety_radius:
            return False
    return not _crosses_blocked(graph, a, b)


def link_leaves(
    graph: Graph, a: NDArray[np.float64], b: NDArray[np.float64], footprint: float = 0.0
) -> bool:
    """True when the segment ``a -> b`` (m) is a way out for a robot at ``a``: it crosses no
    blocked cell, keeps ``safety_radius`` from every threat ``a`` is outside of, and leads
    away from every threat ``a`` is inside of (its distance to it never decreases along the
    segment: ``(b - a) . (a - threat) >= 0``).

    With ``footprint`` (m, the radius of the disc the robot sweeps: half its diagonal), the
    disc along the segment, not only its centre, stays clear of every blocked cell square and
    wall and out of the safety zone of every threat ``a`` is outside of; where an end of the
    segment is already closer than ``footprint`` to one, the segment may come that close to
    it and no closer (it cannot do better at its ends). The walls and cells are checked at
    the points of :meth:`planner.smoothing.free_space.FreeSpace.sample`, ``h`` apart, with ``h / 2``
    added (down to the ends' own clearance); the threats exactly.
    """
    p = graph.problem
    if len(p.threats) and p.safety_radius > 0.0:
        inside = np.hypot(*(p.threats - a).T) < p.safety_radius
        out = p.threats[~inside]
        d = point_segment_distance(out, a, b)
        ends = np.minimum(np.hypot(*(out - a).T), np.hypot(*(out - b).T))
        need = np.maximum(np.minimum(p.safety_radius + max(footprint, 0.0), ends - 1e-9),
                          p.safety_radius)  # fmt: skip
        if len(d) and np.any(d < need):
            return False
        if np.any((p.threats[inside] - a) @ (b - a) > 0.0):
            return False
    if _crosses_blocked(graph, a, b):
        return False
    if footprint <= 0.0:
        return True
    space = FreeSpace(graph, footprint, None)
    clear = space.wall_clearance(space.sample(np.stack((a, b))))
    need = min(footprint + 0.5 * space.h, float(clear[0]), float(clear[-1]))
    return bool(np.all(clear >= need))


def _near_nodes(
    graph: Graph, pose: tuple[float, float, float], radius_cells: int
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Usable nodes within ``radius_cells`` cells of the pose's nearest node: their numbers,
    positions (m), distances (m) and scores ``distance + grid (1 - cos bearing)``."""
    p = graph.problem
    x, y, h = pose
    c0 = round((x - p.xmin) / p.grid)
    r0 = round((y - p.ymin) / p.grid)
    cs = np.arange(max(c0 - radius_cells, 0), min(c0 + radius_cells, p.nx - 1) + 1)
    rs = np.arange(max(r0 - radius_cells, 0), min(r0 + radius_cells, p.ny - 1) + 1)
    cand = (cs[None, :] + rs[:, None] * p.nx).reshape(-1).astype(np.int64)
    cand = cand[graph.usable[cand]]
    xy = p.node_xy(cand).reshape(-1, 2)
    d = np.hypot(xy[:, 0] - x, xy[:, 1] - y)
    with np.errstate(invalid="ignore", divide="ignore"):
        cosb = np.where(
            d > 1e-9, ((xy[:, 0] - x) * math.cos(h) + (xy[:, 1] - y) * math.sin(h)) / d, 1.0
        )
    return cand, xy, d, d + p.grid * (1.0 - cosb)


def snap_start(
    graph: Graph, pose: tuple[float, float, float], radius_cells: int = 2
) -> tuple[int, bool]:
    """The usable node to start a new plan from, for a robot at ``pose``.

    Among usable nodes within ``radius_cells`` cells whose straight link from the pose is clear
    (:func:`link_clear`), the one minimising ``distance + grid * (1 - cos bearing)`` (ahead of
    the robot is preferred over behind it); without any clear link, the nearest usable node.

    Parameters
    ----------
    graph : Graph
        The updated graph.
    pose : tuple of float
        ``(x, y, heading)`` of the robot in metres and radians.
    radius_cells : int
        Search radius in cells around the pose's nearest node.

    Returns
    -------
    node : int
        -1 when no usable node lies within the radius.
    clear : bool
        Whether the link from the pose to the node is clear.
    """
    cand, xy, d, score = _near_nodes(graph, pose, radius_cells)
    if len(cand) == 0:
        return -1, False
    here = np.array([pose[0], pose[1]])
    for i in np.argsort(score, kind="stable"):
        if link_clear(graph, here, xy[i]):
            return int(cand[i]), True
    return int(cand[int(np.argmin(d))]), False


def escape_node(
    graph: Graph, pose: tuple[float, float, float], radius_cells: int = 3, footprint: float = 0.0
) -> int:
    """The usable node a robot at ``pose`` inside an exclusion zone can leave it for.

    Among usable nodes within ``radius_cells`` cells reached by a straight way out
    (:func:`link_leaves`: no blocked cell, no other safety zone entered, leading away from
    every threat the robot is inside of; for the robot's ``footprint`` disc), the one minimising
    ``distance + grid * (1 - cos bearing)`` as in :func:`snap_start`.

    Parameters
    ----------
    graph : Graph
        The updated graph.
    pose : tuple of float
        ``(x, y, heading)`` of the robot in metres and radians.
    radius_cells : int
        Search radius in cells around the pose's nearest node.
    footprint : float
        Radius of the disc the robot sweeps along the straight, m (0: its centre line only).

    Returns
    -------
    int
        The node, or -1 when there is no way out within the radius.
    """
    cand, xy, _, score = _near_nodes(graph, pose, radius_cells)
    here = np.array([pose[0], pose[1]])
    for i in np.argsort(score, kind="stable"):
        if link_leaves(graph, here, xy[i], footprint):
            return int(cand[i])
    return -1


def with_start(graph: Graph, node: int) -> Graph:
    """``graph`` re-rooted at ``node``.

    Parameters
    ----------
    graph : Graph
    node : int
        A usable node number; the problem's ``start`` moves onto its coordinates.

    Returns
    -------
    Graph
        Sharing every array with ``graph``.
    """
    p = graph.problem
    x, y = p.node_xy(node)
    return replace(graph, problem=replace(p, start=(float(x), float(y))), start=int(node))


def map_pheromone(old: Pheromone, graph: Graph) -> Pheromone:
    """A run's pheromone carried onto an updated graph of the same lattice.

    Parameters
    ----------
    old : Pheromone
        ``PlanResult.final_pheromone`` of the run to continue.
    graph : Graph
        The updated graph (same lattice).

    The node numbering is the lattice's, so the same ``(node, direction)`` entry is the same
    edge; entries of edges the new graph lacks are dropped (0) and the rest clipped to the
    old bounds (the colony rescales them to its own bounds at its first improvement).

    Raises
    ------
    ValueError
        If the graphs' lattices differ.
    """
    if old.tau.shape != graph.nbr.shape:
        raise ValueError(
            f"pheromone of shape {old.tau.shape} cannot map onto a graph of {graph.nbr.shape}"
        )
    tau = np.clip(old.tau, old.tau_min, old.tau_max)
    return Pheromone(np.where(graph.nbr >= 0, tau, 0.0), old.tau_min, old.tau_max)
