"""Tracking-error metrics: pure functions on trajectory arrays and the planned polyline.

Definitions (issues 3 and 9; documented in docs/tracking.md):

* cross-track error ``e(t)``: distance from the robot centre to the nearest point of the
  path the controller followed (the smoothed reference, or the plan with stop-turn), at each
  control-rate sample from the start until the goal is reached;
* RMS and max of ``e``;
* steady-state error: mean ``|e|`` over the samples farther than one lookahead distance from
  every corner (a vertex where the heading changes);
* final position error: distance from the robot centre to the goal once it has stopped;
* time to goal, distance driven, electrical energy drawn by the motors, minimum clearance
  from the robot centre to the surface of any threat post, contacts, whether the goal was
  reached;
* speed deviation: largest ``|v - cruise| / cruise`` over the samples where the planned speed
  is cruise (after the start ramp, before the final braking, away from stops and from
  corners that had to be rounded tighter than the turn radius), from the first sample at
  which the robot has reached 99 % of cruise;
* plan deviation: largest distance of the driven path from the grid plan;
* corner overshoot: largest distance to the outside of a corner (away from its turn) within
  one lookahead of a corner vertex;
* time overhead: ``time_to_goal / (path_length / cruise) - 1``;
* min wall clearance: the smallest distance from the robot's body (its rectangle) to a
  blocked map cell or wall while it drove to the goal (measured by the closed loop on the
  map's clearance field; 0 when the body overlapped one).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from antpath.controller.pursuit import turn_angles

#: Smallest heading change (rad) that makes a vertex a corner.
CORNER_EPS = 1e-6
#: Largest spacing of the points that index a polyline for nearest-segment search, m.
INDEX_SPACING = 0.02
#: Nearest index points whose segments (and their neighbours) are measured exactly.
CANDIDATES = 8
#: Fraction of cruise the robot must have reached before its speed deviation counts.
RAMP_DONE = 0.99


def nearest_segment(
    xy: ArrayLike, polyline: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """Nearest point of a polyline to each point.

    Parameters
    ----------
    xy : array_like, shape (T, 2)
        Positions, metres.
    polyline : array_like, shape (N, 2)
        Vertices, metres (N >= 1).

    The polyline is indexed by points at most :data:`INDEX_SPACING` apart (a k-d tree); the
    segments of the :data:`CANDIDATES` nearest index points and their neighbours are measured
    exactly, so the distance is exact unless two far-apart parts of the path come within a
    few centimetres of each other.

    Returns
    -------
    distance : numpy.ndarray, shape (T,)
        m.
    segment : numpy.ndarray of int, shape (T,)
        Index of the nearest segment.
    lateral : numpy.ndarray, shape (T,)
        Signed distance, positive to the left of the segment's direction, m.
    """
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    v = np.asarray(polyline, dtype=float).reshape(-1, 2)
    if len(v) == 1:
        d = np.hypot(*(p - v[0]).T)
        return d, np.zeros(len(p), dtype=np.int64), d
    a, dv = v[:-1], np.diff(v, axis=0)
    seg_len = np.hypot(dv[:, 0], dv[:, 1])
    total = float(seg_len.sum())
    h = max(INDEX_SPACING, total / 200_000)
    n = np.maximum(1, np.ceil(seg_len / h).astype(np.int64))
    owner = np.repeat(np.arange(len(a)), n)
    frac = (np.arange(len(owner)) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
    pts = a[owner] + frac[:, None] * dv[owner]
    pts = np.vstack((pts, v[-1]))
    owner = np.append(owner, len(a) - 1)
    k = min(CANDIDATES, len(pts))
    _, idx = cKDTree(pts).query(p, k=k)
    idx = np.asarray(idx).reshape(len(p), k)
    cand = owner[idx]
    cand = np.clip(np.concatenate((cand - 1, cand, cand + 1), axis=1), 0, len(a) - 1)
    ca, cd = a[cand], dv[cand]
    ll = np.maximum(np.einsum("tkj,tkj->tk", cd, cd), 1e-300)
    q = p[:, None, :] - ca
    t = np.clip(np.einsum("tkj,tkj->tk", q, cd) / ll, 0.0, 1.0)
    r = q - t[..., None] * cd
    dist = np.hypot(r[..., 0], r[..., 1])
    j = np.argmin(dist, axis=1)
    rows = np.arange(len(p))
    best = cand[rows, j]
    cross = cd[rows, j, 0] * q[rows, j, 1] - cd[rows, j, 1] * q[rows, j, 0]
    lat = np.sign(cross) * dist[rows, j]
    return dist[rows, j], best.astype(np.int64), lat


def cross_track(xy: ArrayLike, polyline: ArrayLike) -> NDArray[np.float64]:
    """Distance (m) from each point to the nearest point of the polyline.

    Parameters
    ----------
    xy : array_like, shape (T, 2)
        Positions, metres.
    polyline : array_like, shape (N, 2)
        Vertices, metres (N >= 1).
    """
    return nearest_segment(xy, polyline)[0]


def corner_points(polyline: ArrayLike) -> NDArray[np.float64]:
    """Vertices where the heading changes by more than :data:`CORNER_EPS`, shape (K, 2)."""
    return _corners(polyline)[0]


def _corners(polyline: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Corner vertices and the sign of their turn (+1 left, -1 right)."""
    v = np.asarray(polyline, dtype=float).reshape(-1, 2)
    keep = np.ones(len(v), dtype=bool)
    keep[1:] = np.hypot(*np.diff(v, axis=0).T) > 1e-12
    v = v[keep]
    if len(v) < 3:
        return np.zeros((0, 2)), np.zeros(0)
    turn = turn_angles(v)
    c = np.abs(turn) > CORNER_EPS
    return v[c], np.sign(turn[c])


def steady_state_mask(xy: ArrayLike, polyline: ArrayLike, lookahead: float) -> NDArray[np.bool_]:
    """Samples farther than ``lookahead`` (m) from every corner vertex."""
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    c, _ = _corners(polyline)
    if len(c) == 0:
        return np.ones(len(p), dtype=bool)
    d, _ = cKDTree(c).query(p, k=1)
    return np.asarray(d) > lookahead


def corner_overshoot(xy: ArrayLike, polyline: ArrayLike, lookahead: float) -> float:
    """Largest distance (m) to the outside of a corner within ``lookahead`` of its vertex.

    The outside is the side away from the turn of the nearest corner vertex; 0 when the
    robot never leaves the inside (or the path has no corner).
    """
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    c, sign = _corners(polyline)
    if len(c) == 0 or len(p) == 0:
        return 0.0
    d, i = cKDTree(c).query(p, k=1)
    near = np.asarray(d) <= lookahead
    if not near.any():
        return 0.0
    _, _, lat = nearest_segment(p[near], polyline)
    return float(max(0.0, np.max(-sign[np.asarray(i)[near]] * lat)))


def min_clearance(xy: ArrayLike, posts: ArrayLike, radius: float) -> float:
    """Least distance (m) from the robot centre to a post surface; ``inf`` without posts."""
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    c = np.asarray(posts, dtype=float).reshape(-1, 2)
    if len(c) == 0 or len(p) == 0:
        return math.inf
    d = min(float(np.min(np.hypot(p[:, 0] - cx, p[:, 1] - cy))) for cx, cy in c)
    return d - radius


def path_length(xy: ArrayLike) -> float:
    """Length (m) of a sampled trajectory or a polyline."""
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T))) if len(p) > 1 else 0.0


@dataclass(frozen=True)
class TrackingMetrics:
    """Tracking figures of one run (SI units; see the module docstring)."""

    rms_m: float
    max_m: float
    steady_state_m: float
    final_error_m: float
    time_to_goal_s: float
    distance_m: float
    energy_j: float
    min_clearance_m: float
    contacts: int
    reached_goal: bool
    speed_deviation: float = math.nan
    plan_deviation_max_m: float = math.nan
    corner_overshoot_m: float = math.nan
    time_overhead: float = math.nan
    min_wall_clearance_m: float = math.nan

    def to_dict(self) -> dict[str, Any]:
        """The figures under the keys of ``antpath run --json`` (``tracking``)."""
        return asdict(self)


def tracking_metrics(
    t: ArrayLike,
    xy: ArrayLike,
    energy: ArrayLike,
    polyline: ArrayLike | Sequence[ArrayLike],
    lookahead: float,
    end: int,
    reached_goal: bool,
    contacts: int,
    posts: ArrayLike = (),
    post_radius: float = 0.0,
    *,
    speed: ArrayLike | None = None,
    cruise_expected: ArrayLike | None = None,
    cruise: float = 0.0,
    plan: ArrayLike | None = None,
    path_index: ArrayLike | None = None,
) -> TrackingMetrics:
    """All figures of a run.

    Parameters
    ----------
    t : array_like, shape (T,)
        Sample times, s.
    xy : array_like, shape (T, 2)
        Robot-centre positions, m; the last sample is the stopped robot.
    energy : array_like, shape (T,)
        Cumulative electrical energy drawn, J.
    polyline : array_like, shape (N, 2), or a sequence of them
        The planned path, m; its last vertex is the goal. With ``path_index``, the paths in
        force one after another (a recorded run that re-planned).
    lookahead : float
        Lookahead distance that bounds the corner transients, m.
    end : int
        Index of the sample at which the goal was reached (samples ``0..end`` count); the last
        sample when it was not.
    reached_goal : bool
    contacts : int
        Contacts begun with posts, boxes or walls.
    posts : array_like, shape (P, 2)
        Threat-post centres, m.
    post_radius : float
        Post radius, m.
    speed : array_like, shape (T,), optional
        Forward speed, m/s (with ``cruise_expected`` and ``cruise``: the speed deviation).
    cruise_expected : array_like of bool, shape (T,), optional
        Samples at which the planned speed is cruise.
    cruise : float
        Cruise speed, m/s (> 0 for the speed deviation and the time overhead).
    plan : array_like, shape (K, 2), optional
        The grid plan (for the plan deviation); default ``polyline``.
    path_index : array_like of int, shape (T,), optional
        With a sequence of paths: the path each sample is measured against (cross-track
        error, corners, overshoot); the goal is the last vertex of the last sample's path.
    """
    tt = np.asarray(t, dtype=float)
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    paths = [polyline] if path_index is None else list(polyline)  # type: ignore[arg-type]
    polys = [np.asarray(q, dtype=float).reshape(-1, 2) for q in paths]
    which = np.zeros(len(p), np.int64) if path_index is None else np.asarray(path_index)
    poly = polys[int(which[-1])]
    seg = p[: end + 1]
    e, ss, overshoot = np.empty(len(seg)), np.empty(len(seg), dtype=bool), 0.0
    for i in np.unique(which[: end + 1]):
        g = which[: end + 1] == i
        e[g] = cross_track(seg[g], polys[i])
        ss[g] = steady_state_mask(seg[g], polys[i], lookahead)
        overshoot = max(overshoot, corner_overshoot(seg[g], polys[i], lookahead))
    speed_dev = math.nan
    if speed is not None and cruise_expected is not None and cruise > 0.0:
        v = np.asarray(speed, dtype=float)[: end + 1]
        ok = np.asarray(cruise_expected, dtype=bool)[: end + 1]
        up = np.flatnonzero(v >= RAMP_DONE * cruise)
        if len(up):
            ok = ok & (np.arange(len(v)) >= up[0])
            if ok.any():
                speed_dev = float(np.max(np.abs(v[ok] - cruise)) / cruise)
    t_goal = float(tt[end] - tt[0]) if reached_goal else math.nan
    ideal = path_length(poly) / cruise if cruise > 0.0 else math.nan
    return TrackingMetrics(
        rms_m=float(np.sqrt(np.mean(e**2))),
        max_m=float(np.max(e)),
        steady_state_m=float(np.mean(e[ss])) if np.any(ss) else math.nan,
        final_error_m=float(np.hypot(*(p[-1] - poly[-1]))),
        time_to_goal_s=t_goal,
        distance_m=path_length(p),
        energy_j=float(np.asarray(energy, dtype=float)[end]),
        min_clearance_m=min_clearance(p, posts, post_radius),
        contacts=int(contacts),
        reached_goal=bool(reached_goal),
        speed_deviation=speed_dev,
        plan_deviation_max_m=float(np.max(e if plan is None else cross_track(seg, plan))),
        corner_overshoot_m=overshoot,
        time_overhead=t_goal / ideal - 1.0 if ideal > 0 else math.nan,
    )
