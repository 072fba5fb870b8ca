"""Tracking-error metrics: pure functions on trajectory arrays and the planned polyline.

Definitions (issue 3; documented in docs/tracking.md):

* cross-track error ``e(t)``: distance from the robot centre to the nearest point of the
  planned polyline, at each control-rate sample from the start until the goal is reached;
* RMS and max of ``e``;
* steady-state error: mean ``|e|`` over the samples farther than one lookahead distance from
  every corner (a vertex where the heading changes);
* final position error: distance from the robot centre to the goal once it has stopped;
* time to goal, distance driven, electrical energy drawn by the motors, minimum clearance
  from the robot centre to the surface of any threat post, contacts, whether the goal was
  reached.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from antpath.controller.pursuit import turn_angles
from numpy.typing import ArrayLike, NDArray

#: Smallest heading change (rad) that makes a vertex a corner.
CORNER_EPS = 1e-6


def cross_track(xy: ArrayLike, polyline: ArrayLike, chunk: int = 4096) -> NDArray[np.float64]:
    """Distance (m) from each point to the nearest point of the polyline.

    Parameters
    ----------
    xy : array_like, shape (T, 2)
        Positions, metres.
    polyline : array_like, shape (N, 2)
        Vertices, metres (N >= 1).
    chunk : int
        Points processed at once (memory bound).
    """
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    v = np.asarray(polyline, dtype=float).reshape(-1, 2)
    if len(v) == 1:
        return np.hypot(*(p - v[0]).T)
    a, d = v[:-1], np.diff(v, axis=0)
    ll = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    out = np.empty(len(p))
    for i in range(0, len(p), chunk):
        q = p[i : i + chunk, None, :] - a[None, :, :]
        t = np.clip(np.einsum("tij,ij->ti", q, d) / ll, 0.0, 1.0)
        r = q - t[..., None] * d[None, :, :]
        out[i : i + chunk] = np.sqrt(np.min(np.einsum("tij,tij->ti", r, r), axis=1))
    return out


def corner_points(polyline: ArrayLike) -> NDArray[np.float64]:
    """Vertices where the heading changes by more than :data:`CORNER_EPS`, shape (K, 2)."""
    v = np.asarray(polyline, dtype=float).reshape(-1, 2)
    keep = np.ones(len(v), dtype=bool)
    keep[1:] = np.hypot(*np.diff(v, axis=0).T) > 1e-12
    v = v[keep]
    if len(v) < 3:
        return np.zeros((0, 2))
    return v[np.abs(turn_angles(v)) > CORNER_EPS]


def steady_state_mask(xy: ArrayLike, polyline: ArrayLike, lookahead: float) -> NDArray[np.bool_]:
    """Samples farther than ``lookahead`` (m) from every corner vertex."""
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    c = corner_points(polyline)
    if len(c) == 0:
        return np.ones(len(p), dtype=bool)
    mask = np.ones(len(p), dtype=bool)
    for cx, cy in c:
        mask &= np.hypot(p[:, 0] - cx, p[:, 1] - cy) > lookahead
    return mask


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

    def to_dict(self) -> dict[str, Any]:
        """The figures under the keys of ``antpath run --json`` (``tracking``)."""
        return asdict(self)


def tracking_metrics(
    t: ArrayLike,
    xy: ArrayLike,
    energy: ArrayLike,
    polyline: ArrayLike,
    lookahead: float,
    end: int,
    reached_goal: bool,
    contacts: int,
    posts: ArrayLike = (),
    post_radius: float = 0.0,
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
    polyline : array_like, shape (N, 2)
        The planned path, m; its last vertex is the goal.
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
    """
    tt = np.asarray(t, dtype=float)
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    poly = np.asarray(polyline, dtype=float).reshape(-1, 2)
    seg = p[: end + 1]
    e = cross_track(seg, poly)
    ss = steady_state_mask(seg, poly, lookahead)
    return TrackingMetrics(
        rms_m=float(np.sqrt(np.mean(e**2))),
        max_m=float(np.max(e)),
        steady_state_m=float(np.mean(e[ss])) if np.any(ss) else math.nan,
        final_error_m=float(np.hypot(*(p[-1] - poly[-1]))),
        time_to_goal_s=float(tt[end] - tt[0]) if reached_goal else math.nan,
        distance_m=path_length(p),
        energy_j=float(np.asarray(energy, dtype=float)[end]),
        min_clearance_m=min_clearance(p, posts, post_radius),
        contacts=int(contacts),
        reached_goal=bool(reached_goal),
    )
