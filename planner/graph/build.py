"""The 8-connected graph every planner searches, with usable nodes, edges and their costs.

Rules (fixed, so that results of different algorithms are comparable):

* a node is usable when it is free, its heuristic ``eta = 1 / eps`` (Eq. 5) is not below the
  critical value ``R``, and it is at least ``safety_radius`` from every threat;
* an edge joins 8-neighbours; it is usable when both ends are, the segment stays at least
  ``safety_radius`` from every threat (and never through a threat point, where the threat
  integral is infinite), and a diagonal does not cut the corner of a blocked cell;
* edge cost is Eq. 1 with the exact threat integral (:mod:`planner.cost`);
* with the robot's body (``problem.footprint``), a node is usable only where the body fits and
  edges keep to the rules of :mod:`planner.body.footprint` (narrow nodes: one axis only).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath.planner.body.footprint import BodyRules, edges_clear, node_rules
from antpath.planner.cost import edge_cost_table, node_threat
from antpath.planner.errors import ConfigError
from antpath.planner.graph.directions import DIRECTIONS, OPPOSITE
from antpath.planner.graph.kernels import edge_geometry, edge_geometry_serial
from antpath.planner.problem import Problem

#: Below this many (edge, threat) pairs per direction the edge geometry runs on one thread
#: (same results bit for bit): waking the thread pool costs more than such work, tens of
#: milliseconds on a loaded machine.
SERIAL_PAIRS = 2_000_000


def _below(value: float, bound: float) -> str:
    """``value`` with 3 significant digits, more when needed to show it below ``bound`` (not
    "eta = 4 < planner.r_critical = 4" for 3.9936)."""
    for digits in range(3, 18):
        text = f"{value:.{digits}g}"
        if float(text) < float(f"{bound:g}"):
            return text
    return f"{value!r}"


@dataclass(frozen=True, eq=False)
class Graph:
    """Usable nodes and edges of a :class:`~planner.problem.Problem`.

    Attributes
    ----------
    problem : Problem
        The problem the graph was built from.
    r_critical : float
        Critical heuristic value ``R``; nodes with ``eta < R`` are excluded.
    eps : numpy.ndarray, shape (n,)
        Node threat cost of Eq. 5 in m^-4.
    usable : numpy.ndarray of bool, shape (n,)
        Usable nodes.
    nbr : numpy.ndarray of int32, shape (n, 8)
        Neighbour node across each direction of :data:`DIRECTIONS`, -1 when the edge is not
        usable.
    length, cost : numpy.ndarray, shape (n, 8)
        Edge length (m) and Eq. 1 cost; ``inf`` where there is no usable edge.
    threat_table : numpy.ndarray, shape (n, 8), or None
        Exact threat integral of each edge (m^-3), ``inf`` where there is no usable edge; None
        on a map without threats, where it is 0 on every usable edge (:attr:`threat` gives
        the table either way; a 1.6 M-node graph saves 100 MB).
    start, goal : int
        Node numbers of the start and the goal.
    body : BodyRules or None
        What the robot's body allows at each node (None for a point robot).
    """

    problem: Problem
    r_critical: float
    eps: NDArray[np.float64]
    usable: NDArray[np.bool_]
    nbr: NDArray[np.int32]
    length: NDArray[np.float64]
    threat_table: NDArray[np.float64] | None
    cost: NDArray[np.float64]
    start: int
    goal: int
    body: BodyRules | None = None

    @property
    def threat(self) -> NDArray[np.float64]:
        """Exact threat integral of each edge (m^-3), shape (n, 8), ``inf`` where there is no
        usable edge (read-only; made anew on each call on a map without threats)."""
        if self.threat_table is not None:
            return self.threat_table
        out = np.where(self.nbr >= 0, 0.0, np.inf)
        out.setflags(write=False)
        return out

    @property
    def n(self) -> int:
        """Number of nodes (usable or not)."""
        return self.problem.n

    def node_issue(self, node: int) -> str | None:
        """Why ``node`` cannot be a start or a goal (not usable, or, with the robot's body, not
        wide enough to turn in place), or None when it can."""
        p = self.problem
        c, r = node % p.nx, node // p.nx
        xy = p.node_xy(node)
        if p.blocked[r, c]:
            if self.body is not None and p.footprint is not None:
                return "lies on a blocked cell" + nearest_fit(p, self.body, xy)
            return "lies on a blocked cell"
        if self.body is not None and p.footprint is not None and not self.body.wide[node]:
            return body_issue(p, float(self.body.clearance[node]), self.body, xy)
        if len(p.threats):
            d = np.hypot(*(p.threats - xy).T)
            i = int(np.argmin(d))
            where = f"map.threats[{i}] at ({p.threats[i, 0]:g}, {p.threats[i, 1]:g})"
            if d[i] < p.safety_radius:
                return (
                    f"is {_below(d[i], p.safety_radius)} m from {where}, inside "
                    f"map.safety_radius = {p.safety_radius:g} m"
                )
            eta = 1.0 / self.eps[node] if self.eps[node] > 0 else np.inf
            if eta < self.r_critical:
                return (
                    f"has heuristic eta = {_below(eta, self.r_critical)} < planner.r_critical = "
                    f"{self.r_critical:g} "
                    f"(nearest is {where}, {d[i]:.3g} m away)"
                )
        return None

    def point_issue(self, point: tuple[float, float]) -> str | None:
        """Why the robot's body cannot turn in place at a start or goal ``point`` (m) as given,
        whichever node it snaps to (a coarse grid's node may lie farther from a wall than the
        point: the verdict must not depend on ``G``); None when it can, or without a body."""
        p = self.problem
        fp = p.footprint
        if fp is None or self.body is None:
            return None
        xy = np.asarray(point, dtype=np.float64).reshape(1, 2)
        clear = float(p.field().distance(xy, fp.turning)[0])  # exact up to the turning radius
        if clear >= fp.turning:
            return None
        where = f"({xy[0, 0]:g}, {xy[0, 1]:g})"
        return where + " " + body_issue(p, max(clear, 0.0), self.body, xy[0])

    def edge_index(self, a: int, b: int) -> int:
        """Direction index of the usable edge a -> b, or -1 when there is none."""
        hits = np.flatnonzero(self.nbr[a] == b)
        return int(hits[0]) if len(hits) else -1

    def check_path(self, nodes: NDArray[np.int64] | list[int], max_nodes: int = 0) -> str | None:
        """Why a node sequence is not a valid path from start to goal, or None when it is.

        A valid path starts at the start, ends at the goal, visits distinct usable nodes joined
        by usable edges and, when ``max_nodes > 0``, has at most ``max_nodes`` nodes.
        """
        nodes = [int(v) for v in nodes]
        if not nodes or nodes[0] != self.start or nodes[-1] != self.goal:
            return "does not run from start to goal"
        if len(set(nodes)) != len(nodes):
            return "visits a node twice"
        if max_nodes and len(nodes) > max_nodes:
            return f"has {len(nodes)} nodes, more than max_nodes = {max_nodes}"
        for a, b in itertools.pairwise(nodes):
            if self.edge_index(a, b) < 0:
                return f"uses the unusable edge {a} -> {b}"
        return None

    def path_xy(self, nodes: NDArray[np.int64] | list[int]) -> NDArray[np.float64]:
        """Waypoints in metres of a node sequence, shape ``(N, 2)``."""
        return self.problem.node_xy(np.asarray(nodes, dtype=np.int64)).reshape(-1, 2)


def body_issue(p: Problem, clear: float, body: BodyRules, xy: NDArray[np.float64]) -> str:
    """Why the robot cannot stand (and turn) at ``xy``, with the nearest node where it can."""
    fp = p.footprint
    assert fp is not None
    text = (
        f"is {clear:.3g} m from the nearest wall or blocked cell; the robot "
        f"({fp.length:g} x {fp.width:g} m, robot.clearance = {fp.margin:g} m) needs "
        f"{fp.turning:.3g} m to turn in place there"
    )
    return text + nearest_fit(p, body, xy)


def nearest_fit(p: Problem, body: BodyRules, xy: NDArray[np.float64]) -> str:
    """``"; the nearest point where the robot fits is (x, y)"``: the nearest node where it can
    turn in place (or that it fits nowhere)."""
    ok = np.flatnonzero(body.wide & ~p.blocked.reshape(-1))
    if not len(ok):
        return "; the robot fits nowhere on this map"
    d = np.hypot(*(p.node_xy(ok) - xy).T)
    x, y = p.node_xy(int(ok[np.argmin(d)]))
    return f"; the nearest point where the robot fits is ({x:g}, {y:g})"


def apply_body(
    p: Problem,
    usable: NDArray[np.bool_],
    nbr: NDArray[np.int32],
    arrays: tuple[NDArray[np.float64], ...],
    xy: NDArray[np.float64] | None = None,
) -> BodyRules:
    """Restrict a point robot's usable nodes and edges to where the body fits, in place
    (``xy``: the nodes' positions, m, when the caller has them already)."""
    fp, field = p.footprint, p.field()
    assert fp is not None
    if xy is None:
        xy = p.node_xy(np.arange(p.n, dtype=np.int64))
    rules = node_rules(field, fp, xy, p.grid, (p.ny, p.nx))
    usable &= rules.usable
    for k in range(4):
        src = np.flatnonzero(nbr[:, k] >= 0)
        dst = nbr[src, k].astype(np.int64)
        keep = usable[src] & usable[dst]
        bit = np.uint8(1 << k)
        keep &= (rules.wide[src] | (rules.axes[src] & bit > 0)) & (
            rules.wide[dst] | (rules.axes[dst] & bit > 0)
        )
        idx = np.flatnonzero(keep)
        keep[idx] = edges_clear(field, fp.usable_clearance(p.grid), xy[src[idx]], xy[dst[idx]])
        drop, kr = src[~keep], OPPOSITE[k]
        back = nbr[drop, k].astype(np.int64)
        nbr[drop, k] = -1
        nbr[back, kr] = -1
        for arr in arrays:
            arr[drop, k] = np.inf
            arr[back, kr] = np.inf
    return rules


def _point_edges(
    p: Problem, usable: NDArray[np.bool_], xy: NDArray[np.float64]
) -> tuple[NDArray[np.int32], NDArray[np.float64], NDArray[np.float64] | None]:
    """The point robot's edge tables ``nbr``, ``length``, ``threat`` (see :class:`Graph`;
    ``threat`` None without threats).

    Direction by direction, on 2-D slices of the lattice (the edges of one direction join a
    block of nodes to the same block shifted by one step): an edge joins usable nodes, does
    not cut the corner of a blocked cell, has a finite threat integral and, with a safety
    radius, keeps it from every threat. Lengths are ``hypot`` of the node coordinates'
    differences, as :meth:`Problem.node_xy` gives them; the threat kernel runs on the kept
    edges in node order (without threats their integral is 0, their clearance infinite).
    """
    nx, ny, n = p.nx, p.ny, p.n
    nbr = np.full((n, 8), -1, dtype=np.int32)
    length = np.full((n, 8), np.inf)
    threats = np.ascontiguousarray(p.threats, dtype=np.float64).reshape(-1, 2)
    threat = np.full((n, 8), np.inf) if len(threats) else None
    nbr3, len3 = nbr.reshape(ny, nx, 8), length.reshape(ny, nx, 8)
    tables = [len3] if threat is None else [len3, threat.reshape(ny, nx, 8)]
    free = usable.reshape(ny, nx)
    blocked = p.blocked
    ids = np.arange(n, dtype=np.int32).reshape(ny, nx)
    xs = p.xmin + np.arange(nx, dtype=np.int64) * p.grid  # as node_xy computes them
    ys = p.ymin + np.arange(ny, dtype=np.int64) * p.grid
    for k in range(4):  # E, NE, N, NW; the reverse directions mirror them
        dc, dr = (int(v) for v in DIRECTIONS[k])
        c0, c1 = max(0, -dc), nx - max(0, dc)  # source columns; rows 0 .. ny - dr
        if c1 <= c0 or ny - dr <= 0:
            continue
        src = (slice(0, ny - dr), slice(c0, c1))
        dst = (slice(dr, ny), slice(c0 + dc, c1 + dc))
        keep = free[src] & free[dst]
        if dc != 0 and dr != 0:  # no corner cutting past a blocked cell
            keep &= ~blocked[src[0], dst[1]] & ~blocked[dst[0], src[1]]
        seg_threat = np.zeros(keep.shape)
        if len(threats):
            a, b = ids[src][keep], ids[dst][keep]
            a, b = xy[a.astype(np.int64)], xy[b.astype(np.int64)]
            small = len(a) * len(threats) < SERIAL_PAIRS
            st, clearance = (edge_geometry_serial if small else edge_geometry)(a, b, threats)
            # a segment through a threat point has an infinite threat integral: never usable
            # (this also keeps 0 * inf out of the cost when the weight is 0)
            clear = np.isfinite(st)
            if p.safety_radius > 0.0:
                clear &= clearance >= p.safety_radius
            seg_threat[keep] = st
            keep[keep] = clear
        dx = xs[c0 + dc : c1 + dc] - xs[c0:c1]
        dy = ys[dr:ny] - ys[0 : ny - dr]
        seg_len = np.hypot(dx[None, :], dy[:, None])
        kr = int(OPPOSITE[k])
        nbr3[(*src, k)] = np.where(keep, ids[dst], -1)
        nbr3[(*dst, kr)] = np.where(keep, ids[src], -1)
        for table, value in zip(tables, (seg_len, seg_threat), strict=False):
            v = np.where(keep, value, np.inf)
            table[(*src, k)] = v
            table[(*dst, kr)] = v
    return nbr, length, threat


def build_graph(problem: Problem, r_critical: float = 0.0, check_ends: bool = True) -> Graph:
    """Build the usable graph of a problem.

    Parameters
    ----------
    problem : Problem
        Grid, occupancy, threats, start, goal and weight.
    r_critical : float
        Critical value ``R`` of the heuristic ``eta = 1 / eps`` (m^4); nodes with ``eta < R``
        are excluded. 0 keeps every node.
    check_ends : bool
        Refuse an unusable start or goal (default); False builds the graph whatever they are
        (an update while the robot drives: check ``usable`` yourself).

    Returns
    -------
    Graph

    Raises
    ------
    ConfigError
        If the start or the goal node is not usable; the message says why.
    """
    if not np.isfinite(r_critical) or r_critical < 0:
        raise ConfigError("planner.r_critical", f"must be a finite number >= 0, got {r_critical!r}")
    p = problem
    xy = p.node_xy(np.arange(p.n, dtype=np.int64))
    eps = node_threat(xy, p.threats)
    with np.errstate(divide="ignore"):
        eta = np.where(eps > 0.0, 1.0 / eps, np.inf)
    usable = ~p.blocked.reshape(-1) & (eta >= r_critical)
    if len(p.threats) and p.safety_radius > 0.0:
        for tx, ty in p.threats:
            usable &= np.hypot(xy[:, 0] - tx, xy[:, 1] - ty) >= p.safety_radius

    nbr, length, threat = _point_edges(p, usable, xy)
    del eta
    tables = (length,) if threat is None else (length, threat)
    body = apply_body(p, usable, nbr, tables, xy) if p.footprint is not None else None
    del xy
    cost = edge_cost_table(length, threat, p.weight, nbr >= 0)

    g = Graph(
        problem=p,
        r_critical=float(r_critical),
        eps=eps,
        usable=usable,
        nbr=nbr,
        length=length,
        threat_table=threat,
        cost=cost,
        start=p.end_node(p.start),
        goal=p.end_node(p.goal),
        body=body,
    )
    for name, node in (("start", g.start), ("goal", g.goal)) if check_ends else ():
        issue = g.point_issue(p.start if name == "start" else p.goal)
        if issue is not None:  # the point as given first: the verdict must not depend on G
            raise ConfigError(f"map.{name}", f"the {name} {issue}")
        issue = g.node_issue(node)
        if issue is not None:
            x, y = p.node_xy(node)
            raise ConfigError(f"map.{name}", f"the {name} node ({x:g}, {y:g}) {issue}")
    if check_ends and g.start == g.goal:
        raise ConfigError("map.goal", "start and goal snap to the same grid node")
    for arr in (eps, usable, nbr, length, cost, *(() if threat is None else (threat,))):
        arr.setflags(write=False)
    return g
