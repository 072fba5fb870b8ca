"""Smoothing: a grid plan turned into a dense, curvature-continuous reference for the robot.

Two stages (issue 9); the grid plan stays the plan of record:

1. **Shortcut.** On a guide graph with narrow turns, each stretch through narrow nodes is
   first replaced by a straight along its passage (:mod:`planner.smoothing.passages`; the
   costs below are then those of that polyline). Collinear vertices are dropped, then,
   greedily from the start, the run of vertices ``i .. j`` is replaced by the straight
   segment ``i -> j`` for the farthest ``j`` (giving up after :data:`PATIENCE` failures in a
   row) whose segment is usable (:class:`~planner.smoothing.free_space.FreeSpace`) and whose
   exact Eq. 1 cost (the closed-form threat integral) is not above the cost of the grid
   sub-path it replaces.
2. **Corner rounding.** Each remaining corner becomes a symmetric clothoid pair
   (:mod:`planner.smoothing.clothoid`; heading and curvature continuous) of peak curvature
   ``1 / min_turn_radius`` where it fits: its tangent length within its share of the two
   adjacent segments, its samples usable, and the Eq. 1 cost of its chords not above the
   cost saved so far (the shortcut saving plus earlier corners). Otherwise the peak
   curvature is raised by 1.5x at a time (the robot slows for such a corner, counted as
   ``slowed``) down to a radius of ``min_radius``; a corner that fits at none is kept sharp
   (a stop-and-turn, counted as ``sharp``).

So the smoothed path's Eq. 1 cost (of the reference's chords) is never above the plan's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from antpath.errors import check_range
from antpath.planner.cost import edge_cost, path_cost, segment_threat
from antpath.planner.graph.build import Graph
from antpath.planner.smoothing.clothoid import clothoid_pair, unit_tangent_length
from antpath.planner.smoothing.free_space import FreeSpace
from antpath.planner.smoothing.passages import through_passages
from antpath.planner.smoothing.reference import Reference, wrap

#: Consecutive failed shortcut candidates after which the search from a vertex stops.
PATIENCE = 8
#: Corners turning more than this (rad) are kept sharp (a clothoid pair needs ever more room).
MAX_ROUND_ANGLE = 0.9 * math.pi
#: Factor by which the peak curvature of a corner that does not fit is raised per attempt.
TIGHTEN = 1.5


@dataclass(frozen=True)
class SmoothingConfig:
    """Parameters of :func:`smooth`.

    Parameters
    ----------
    min_turn_radius : float
        Radius the corners are rounded with where they fit, m (0: as large as fits).
    footprint_radius : float
        For a point-robot problem, the disc that must stay clear of blocked cells and walls,
        m; a problem with the robot's body (``problem.footprint``) checks the body instead.
    spacing : float
        Largest arc length between reference samples, m.
    min_radius : float
        Tightest rounding tried before a corner is kept sharp, m.
    shortcut : bool
        Run stage 1; False rounds the plan's own corners only (its shape kept).
    """

    min_turn_radius: float = 1.0
    footprint_radius: float = 0.37
    spacing: float = 0.05
    min_radius: float = 0.05
    shortcut: bool = True

    def __post_init__(self) -> None:
        for name in ("min_turn_radius", "footprint_radius"):
            check_range(f"smoothing.{name}", getattr(self, name), 0.0, math.inf)
        for name in ("spacing", "min_radius"):
            check_range(f"smoothing.{name}", getattr(self, name), 0.0, math.inf, lo_open=True)


@dataclass(frozen=True, eq=False)
class Smoothed:
    """A smoothed plan.

    Attributes
    ----------
    reference : Reference
        The dense reference (position, heading, curvature, arc length, stops).
    waypoints : numpy.ndarray, shape (K, 2)
        The shortcut polyline whose corners were rounded, m.
    cost, length, threat_cost : float
        Eq. 1 cost, length (m) and threat integral (m^-3) of the reference's chords.
    plan_cost : float
        Eq. 1 cost of the grid plan it came from.
    corners : int
        Corners of the shortcut polyline.
    slowed : int
        Corners rounded tighter than ``min_turn_radius`` (no room): the robot slows there.
    sharp : int
        Corners kept sharp (no rounding fitted): stop-and-turn.
    """

    reference: Reference
    waypoints: NDArray[np.float64]
    cost: float
    length: float
    threat_cost: float
    plan_cost: float
    corners: int
    slowed: int
    sharp: int


def simplify(points: ArrayLike) -> NDArray[np.float64]:
    """The polyline without repeated and collinear interior vertices, shape (K, 2)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.hypot(*np.diff(p, axis=0).T) > 1e-9
    p = p[keep]
    if len(p) < 3:
        return p
    d = np.diff(p, axis=0)
    cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot = np.einsum("ij,ij->i", d[:-1], d[1:])
    straight = (np.abs(cross) <= 1e-12 * np.hypot(*d[:-1].T) * np.hypot(*d[1:].T)) & (dot > 0)
    return p[np.concatenate(([True], ~straight, [True]))]


def _segment_cost(a: NDArray[np.float64], b: NDArray[np.float64], threats, weight: float) -> float:
    return float(edge_cost(math.hypot(*(b - a)), segment_threat(a, b, threats), weight))


def shortcut(points: NDArray[np.float64], graph: Graph, space: FreeSpace) -> NDArray[np.float64]:
    """Stage 1 (module docstring): the shortcut polyline of ``points`` (already simplified)."""
    p = graph.problem
    w = points
    if len(w) < 3:
        return w
    seg = edge_cost(np.hypot(*np.diff(w, axis=0).T), segment_threat(w[:-1], w[1:], p.threats),
                    p.weight)  # fmt: skip
    cum = np.concatenate(([0.0], np.cumsum(seg)))
    out, i = [0], 0
    while i < len(w) - 1:
        best, fails = i + 1, 0
        for j in range(i + 2, len(w)):
            # past an infinite segment (a threat point on the path) cum is inf: sum the part
            budget = cum[j] - cum[i] if math.isfinite(cum[i]) else float(seg[i:j].sum())
            ok = _segment_cost(w[i], w[j], p.threats, p.weight) <= budget
            if ok and space.segment_ok(w[i], w[j]):
                best, fails = j, 0
            else:
                fails += 1
                if fails >= PATIENCE:
                    break
        out.append(best)
        i = best
    return simplify(w[out])


class _Builder:
    """Accumulates reference samples piece by piece (straights, curves, sharp corners)."""

    def __init__(self, start: NDArray[np.float64], heading: float, spacing: float) -> None:
        self.xy = [start[None, :]]
        self.h = [np.array([heading])]
        self.k = [np.zeros(1)]
        self.stops: list[int] = []
        self.n = 1
        self.last = start
        self.heading = heading
        self.spacing = spacing

    def straight(self, to: NDArray[np.float64]) -> None:
        d = math.hypot(*(to - self.last))
        if d <= 1e-9:
            return
        n = max(1, math.ceil(d / self.spacing))
        t = np.arange(1, n + 1)[:, None] / n
        self.add(self.last + t * (to - self.last), np.full(n, self.heading), np.zeros(n))

    def add(self, xy: NDArray[np.float64], h: NDArray[np.float64], k: NDArray[np.float64]) -> None:
        self.xy.append(xy)
        self.h.append(h)
        self.k.append(k)
        self.n += len(xy)
        self.last = xy[-1]
        self.heading = float(h[-1])

    def reference(self) -> Reference:
        xy = np.concatenate(self.xy)
        s = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))))
        return Reference(xy[:, 0], xy[:, 1], np.concatenate(self.h), np.concatenate(self.k), s,
                         np.array(self.stops, dtype=np.int64))  # fmt: skip


def _curve(v, h_in: float, turn: float, kappa: float, spacing: float):
    """World-frame samples of the pair rounding vertex ``v`` (without its first sample)."""
    t = unit_tangent_length(abs(turn)) / kappa
    x, y, h, k = clothoid_pair(abs(turn), kappa, spacing)
    sgn = 1.0 if turn > 0 else -1.0
    y, h, k = sgn * y, sgn * h, sgn * k
    c, s = math.cos(h_in), math.sin(h_in)
    ax, ay = v[0] - t * c, v[1] - t * s
    xy = np.column_stack((ax + c * x - s * y, ay + s * x + c * y))
    return t, xy[1:], h_in + h[1:], k[1:]


def allocate(seg_len: NDArray[np.float64], unit_t: NDArray[np.float64], kappa: float):
    """Tangent length for each corner: as wanted at ``kappa`` where the segments allow.

    ``unit_t[i]`` is corner ``i``'s tangent length at curvature 1 (0: not rounded), between
    segments ``i`` and ``i + 1``. Starts from each segment split in proportion to its two
    corners' needs (feasible), then lets each corner take what its neighbours leave, up to
    ``unit_t / kappa`` (no limit for ``kappa = 0``), sweeping until nothing grows.
    """
    n = len(unit_t)
    want = np.where(unit_t > 0, unit_t / kappa if kappa > 0 else np.inf, 0.0)
    ends = np.concatenate(([0.0], unit_t, [0.0]))
    share = seg_len / np.maximum(ends[:-1] + ends[1:], 1e-300)
    t = np.minimum(unit_t * np.minimum(share[:-1], share[1:]), want)
    for _ in range(50):
        grew = False
        for i in np.flatnonzero(unit_t > 0):
            left = seg_len[i] - (t[i - 1] if i > 0 else 0.0)
            right = seg_len[i + 1] - (t[i + 1] if i + 1 < n else 0.0)
            new = min(want[i], left, right)
            if new > t[i] * (1.0 + 1e-12):
                t[i], grew = new, True
        if not grew:
            break
    return t


def _departure(start, heading: float, target, kappa: float, spacing: float):
    """A curve from ``(start, heading)`` whose end tangent points at ``target``, or None.

    Fixed-point iteration on the turn angle (the curve's end moves with it); None when it
    does not converge or would turn more than :data:`MAX_ROUND_ANGLE`.
    """
    d = target - start
    turn = float(wrap(math.atan2(d[1], d[0]) - heading))
    sgn, theta = (1.0 if turn > 0 else -1.0), abs(turn)
    c, s = math.cos(heading), math.sin(heading)
    for _ in range(60):
        if not 1e-9 < theta < MAX_ROUND_ANGLE:
            return None
        x, y, h, k = clothoid_pair(theta, kappa, spacing)
        y = sgn * y
        xy = np.column_stack((start[0] + c * x - s * y, start[1] + s * x + c * y))
        e = target - xy[-1]
        if math.hypot(*e) <= spacing:
            return None
        new = float(wrap(math.atan2(e[1], e[0]) - heading)) * sgn
        if abs(new - theta) < 1e-12:
            return xy[1:], heading + sgn * h[1:], sgn * k[1:]
        theta = new
    return None


def smooth(
    graph: Graph,
    waypoints: ArrayLike,
    config: SmoothingConfig | None = None,
    start_heading: float | None = None,
) -> Smoothed:
    """Shortcut and round a grid plan into a dense reference (module docstring).

    Parameters
    ----------
    graph : Graph
        The graph the plan was made on (occupancy, threats, safety radius, ``R``, weight).
    waypoints : array_like, shape (N, 2)
        The plan, m, from its start to its goal (N >= 2 distinct points).
    config : SmoothingConfig, optional
    start_heading : float, optional
        Heading of the robot at the first waypoint, rad. When it differs from the first
        segment (by more than 1e-6 rad) the reference starts with a curve from that heading
        onto a straight towards the second vertex (radius as for corners, the same usability
        and cost budget); when none fits, with a turn in place (stop 0).

    Returns
    -------
    Smoothed
    """
    cfg = config if config is not None else SmoothingConfig()
    p = graph.problem
    plan = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    if cfg.shortcut:  # a guide graph's passages as straights (planner.smoothing.passages)
        plan = through_passages(graph, plan)
    plan_cost = path_cost(plan, p.threats, p.weight)[0]
    pts = simplify(plan)
    if len(pts) < 2:
        raise ValueError("the path needs at least two distinct waypoints")
    space = FreeSpace(graph, cfg.footprint_radius, plan)
    w = shortcut(pts, graph, space) if cfg.shortcut else pts
    slack = plan_cost - path_cost(w, p.threats, p.weight)[0]
    k_nominal = 1.0 / cfg.min_turn_radius if cfg.min_turn_radius > 0.0 else 0.0
    k_cap = 1.0 / cfg.min_radius
    start = w[0]
    h_first = math.atan2(*(w[1] - w[0])[::-1])
    off = 0.0 if start_heading is None else float(wrap(start_heading - h_first))
    b = _Builder(start, h_first + off, cfg.spacing)
    if abs(off) > 1e-6:
        kappa = max(k_nominal, 4.0 / math.hypot(*(w[1] - w[0])))
        while kappa <= k_cap * (1.0 + 1e-12):
            dep = _departure(start, h_first + off, w[1], kappa, cfg.spacing)
            if dep is not None:
                xy, hs, ks = dep
                old = path_cost(w[:2], p.threats, p.weight)[0]
                new = path_cost(np.vstack((start, xy, w[1])), p.threats, p.weight)[0]
                if (new - old <= slack and space.points_ok(xy, heading=hs)
                        and space.segment_ok(xy[-1], w[1])):  # fmt: skip
                    b.add(xy, hs, ks)
                    w = np.vstack((xy[-1], w[1:]))
                    slack -= new - old
                    break
            kappa *= TIGHTEN
        else:
            b.stops.append(0)
    d = np.diff(w, axis=0)
    seg_len = np.hypot(d[:, 0], d[:, 1])
    seg_h = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    seg_h += 2.0 * math.pi * round((b.heading - seg_h[0]) / (2.0 * math.pi))
    if b.stops:
        b.heading = float(seg_h[0])
    turns = wrap(np.diff(seg_h))
    unit_t = np.array([unit_tangent_length(abs(a)) if 1e-9 < abs(a) < MAX_ROUND_ANGLE else 0.0
                       for a in turns])  # fmt: skip
    room = allocate(seg_len, unit_t, k_nominal)
    slowed = sharp = 0
    for i, turn in enumerate(turns):
        v, h_in = w[i + 1], float(seg_h[i])
        done = False
        if unit_t[i] > 0.0:
            kappa = max(k_nominal, unit_t[i] / room[i])
            while kappa <= k_cap * (1.0 + 1e-12) and not done:
                t, xy, hs, ks = _curve(v, h_in, float(turn), kappa, cfg.spacing)
                a = v - t * np.array([math.cos(h_in), math.sin(h_in)])
                bb = xy[-1]
                corner = path_cost(np.stack((a, v, bb)), p.threats, p.weight)[0]
                delta = path_cost(np.vstack((a, xy)), p.threats, p.weight)[0] - corner
                if delta <= slack and space.points_ok(xy, heading=hs):
                    b.straight(a)
                    b.add(xy, hs, ks)
                    slack -= delta
                    slowed += int(kappa > k_nominal * (1.0 + 1e-9))
                    done = True
                else:
                    kappa *= TIGHTEN
        if not done:
            b.straight(v)
            b.stops.append(b.n - 1)
            b.heading = h_in + float(turn)
            sharp += 1
    b.straight(w[-1])
    ref = b.reference()
    cost, length, threat = path_cost(ref.points, p.threats, p.weight)
    return Smoothed(ref, w, cost, length, threat, plan_cost, len(turns), slowed, sharp)
