"""Regulated pure pursuit on a polyline, with stop-and-turn at sharp corners.

After R. C. Coulter, "Implementation of the pure pursuit path tracking algorithm" (CMU-RI-TR-
92-01, 1992) and S. Macenski et al., "Regulated pure pursuit for robot path tracking"
(Autonomous Robots, 2023; Nav2's RPP). Each control tick:

1. project the robot onto the polyline, searching forward from the last segment and never
   past the next *stop* vertex (a corner turning at least ``corner_angle``, or the goal);
2. lookahead ``L = clamp(lookahead_time * v, lookahead_min, lookahead_max)``; the carrot is
   the path point ``L`` further along, or, beyond a stop vertex, the extension of the segment
   that ends there (so the robot drives straight onto the vertex);
3. curvature ``kappa = 2 sin(alpha) / d`` with ``alpha`` the carrot bearing in the robot frame
   and ``d`` its distance;
4. speed: cruise, scaled down when the radius ``1 / kappa`` is below ``min_turn_radius``, limited
   by braking profiles ``sqrt(v_c^2 + 2 decel s)`` to each gentle corner (``v_c`` shrinks with
   the turn) and ``sqrt(2 decel s)`` (at least ``creep_speed``) to the stop vertex, and by the
   acceleration limit;
5. within ``goal_tolerance`` of a stop vertex: at a corner turn in place onto the next segment
   (trapezoidal yaw profile), at the goal stop for good.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from antpath.controller.config import ControllerConfig
from numpy.typing import NDArray

from antpath._numba import njit

TRACK, ROTATE, DONE = 0.0, 1.0, 2.0  # phases
# Parameter vector layout.
(
    K_CRUISE,
    K_LT,
    K_LMIN,
    K_LMAX,
    K_RMIN,
    K_ACC,
    K_DEC,
    K_CREEP,
    K_TOL,
    K_YAW,
    K_YACC,
    K_HTOL,
    K_DT,
) = range(13)
N_PRM = 13
# State vector layout: segment, stop index, phase, last v, last omega.
T_SEG, T_STOP, T_PHASE, T_V, T_W = range(5)
# Output vector layout: v, omega, carrot x, carrot y, lookahead, arc length of the robot.
O_V, O_W, O_LX, O_LY, O_L, O_S = range(6)


def turn_angles(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed heading change at each vertex in rad (0 at both ends), shape ``(N,)``."""
    d = np.diff(points, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.zeros(len(points))
    if len(h) > 1:
        turn[1:-1] = (np.diff(h) + np.pi) % (2.0 * np.pi) - np.pi
    return turn


@dataclass(frozen=True, eq=False)
class TrackPath:
    """A polyline prepared for :func:`pursue`.

    Attributes
    ----------
    points : numpy.ndarray, shape (N, 2)
        Vertices in metres, consecutive duplicates removed.
    cum : numpy.ndarray, shape (N,)
        Arc length at each vertex, m.
    heading : numpy.ndarray, shape (N - 1,)
        Heading of each segment, rad.
    turn : numpy.ndarray, shape (N,)
        Heading change at each vertex, rad.
    vlim : numpy.ndarray, shape (N,)
        Speed limit at each gentle corner, m/s (``inf`` elsewhere).
    stops : numpy.ndarray of int, shape (K,)
        Stop vertices (sharp corners, then the goal).
    """

    points: NDArray[np.float64]
    cum: NDArray[np.float64]
    heading: NDArray[np.float64]
    turn: NDArray[np.float64]
    vlim: NDArray[np.float64]
    stops: NDArray[np.int64]

    @classmethod
    def from_waypoints(cls, waypoints: NDArray[np.float64], cfg: ControllerConfig) -> TrackPath:
        """Prepare ``waypoints`` (N, 2) in metres; needs two distinct points."""
        p = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        keep = np.ones(len(p), dtype=bool)
        keep[1:] = np.hypot(*np.diff(p, axis=0).T) > 1e-9
        p = p[keep]
        if len(p) < 2:
            raise ValueError("the path needs at least two distinct waypoints")
        d = np.diff(p, axis=0)
        cum = np.concatenate(([0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))))
        turn = turn_angles(p)
        a = np.abs(turn)
        sharp = a >= cfg.corner_angle
        vlim = np.full(len(p), np.inf)
        gentle = (a > 1e-9) & ~sharp
        vlim[gentle] = cfg.cruise_speed * np.maximum(1.0 - a[gentle] / cfg.corner_angle, 0.2)
        stops = np.flatnonzero(sharp)
        stops = np.append(stops[(stops > 0) & (stops < len(p) - 1)], len(p) - 1)
        return cls(
            points=p,
            cum=cum,
            heading=np.arctan2(d[:, 1], d[:, 0]),
            turn=turn,
            vlim=vlim,
            stops=stops.astype(np.int64),
        )


def pursuit_params(cfg: ControllerConfig) -> NDArray[np.float64]:
    """Parameter vector of :func:`pursue`."""
    p = np.zeros(N_PRM)
    p[K_CRUISE], p[K_LT] = cfg.cruise_speed, cfg.lookahead_time
    p[K_LMIN], p[K_LMAX], p[K_RMIN] = cfg.lookahead_min, cfg.lookahead_max, cfg.min_turn_radius
    p[K_ACC], p[K_DEC], p[K_CREEP] = cfg.accel, cfg.decel, cfg.creep_speed
    p[K_TOL], p[K_YAW], p[K_YACC] = cfg.goal_tolerance, cfg.max_yaw_rate, cfg.yaw_accel
    p[K_HTOL], p[K_DT] = cfg.heading_tolerance, 1.0 / cfg.control_rate
    return p


@njit(cache=True)
def curvature(x: float, y: float, heading: float, tx: float, ty: float) -> float:
    """Pure-pursuit curvature ``2 sin(alpha) / d`` towards target ``(tx, ty)``, 1/m."""
    dx, dy = tx - x, ty - y
    d2 = dx * dx + dy * dy
    if d2 < 1e-18:
        return 0.0
    lat = -math.sin(heading) * dx + math.cos(heading) * dy  # = d sin(alpha)
    return 2.0 * lat / d2


@njit(cache=True)
def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _rotate(err: float, w_prev: float, p: NDArray[np.float64]) -> float:
    """Yaw-rate command of the turn-in-place profile for heading error ``err``."""
    mag = min(p[K_YAW], math.sqrt(2.0 * p[K_YACC] * abs(err)), 6.0 * abs(err))
    w = math.copysign(max(mag, 0.05), err)
    step = p[K_YACC] * p[K_DT]
    return min(max(w, w_prev - step), w_prev + step)


@njit(cache=True)
def pursue(
    pts: NDArray[np.float64],
    cum: NDArray[np.float64],
    hdg: NDArray[np.float64],
    vlim: NDArray[np.float64],
    stops: NDArray[np.int64],
    st: NDArray[np.float64],
    x: float,
    y: float,
    th: float,
    p: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """One regulated-pure-pursuit tick (see the module docstring).

    Parameters
    ----------
    pts, cum, hdg, vlim, stops : numpy.ndarray
        The fields of a :class:`TrackPath`.
    st : numpy.ndarray, shape (5,)
        Tracker state (segment, stop index, phase, last v, last omega), updated.
    x, y, th : float
        Pose the controller believes, metres and rad.
    p : numpy.ndarray
        From :func:`pursuit_params`.
    out : numpy.ndarray, shape (6,)
        Receives v (m/s), omega (rad/s), carrot x and y (m), lookahead (m), arc length (m).
    """
    out[O_LX], out[O_LY] = x, y
    if st[T_PHASE] == DONE:
        out[O_V] = out[O_W] = 0.0
        st[T_V] = st[T_W] = 0.0
        return
    vs = stops[int(st[T_STOP])]
    seg = int(st[T_SEG])
    # 1. projection, forward from seg and not past the stop vertex
    best, best_d, best_t = seg, 1e300, 0.0
    j = seg
    while j < vs:
        ax, ay = pts[j, 0], pts[j, 1]
        ex, ey = pts[j + 1, 0] - ax, pts[j + 1, 1] - ay
        ll = ex * ex + ey * ey
        t = ((x - ax) * ex + (y - ay) * ey) / ll
        tc = min(max(t, 0.0), 1.0)
        if j == vs - 1:
            tc = max(t, 0.0)  # past the stop vertex counts as negative distance to go
        dx, dy = x - ax - tc * ex, y - ay - tc * ey
        d = dx * dx + dy * dy
        if d < best_d:
            best, best_d, best_t = j, d, tc
        if cum[j] > cum[seg] + 2.0 * p[K_LMAX] + 1.0:
            break
        j += 1
    seg = best
    st[T_SEG] = seg
    s_r = cum[seg] + best_t * (cum[seg + 1] - cum[seg])
    out[O_S] = s_r
    d_stop = cum[vs] - s_r
    if st[T_PHASE] == TRACK and d_stop <= p[K_TOL]:
        if vs == len(pts) - 1:
            st[T_PHASE] = DONE
            out[O_V] = out[O_W] = 0.0
            st[T_V] = st[T_W] = 0.0
            return
        st[T_PHASE] = ROTATE
    if st[T_PHASE] == ROTATE:
        err = _wrap(hdg[vs] - th)
        if abs(err) < p[K_HTOL]:
            st[T_PHASE] = TRACK
            st[T_STOP] += 1.0
            st[T_SEG] = seg = vs
        else:
            w = _rotate(err, st[T_W], p)
            out[O_V], out[O_W] = 0.0, w
            out[O_LX], out[O_LY] = pts[vs, 0], pts[vs, 1]
            st[T_V], st[T_W] = 0.0, w
            return
        vs = stops[int(st[T_STOP])]
        d_stop = cum[vs] - s_r
    # 2. lookahead and carrot
    v_prev = st[T_V]
    L = min(max(p[K_LT] * abs(v_prev), p[K_LMIN]), p[K_LMAX])
    out[O_L] = L
    s_t = s_r + L
    if s_t >= cum[vs]:
        k = vs - 1
    else:
        k = seg
        while cum[k + 1] < s_t:
            k += 1
    f = s_t - cum[k]
    tx = pts[k, 0] + f * math.cos(hdg[k])
    ty = pts[k, 1] + f * math.sin(hdg[k])
    out[O_LX], out[O_LY] = tx, ty
    # 3. curvature
    kappa = curvature(x, y, th, tx, ty)
    # 4. speed
    v = p[K_CRUISE]
    if p[K_RMIN] > 0.0 and abs(kappa) * p[K_RMIN] > 1.0:
        v /= abs(kappa) * p[K_RMIN]
    horizon = p[K_CRUISE] ** 2 / (2.0 * p[K_DEC]) + p[K_LMAX]
    j = seg
    while j < vs and cum[j] < s_r + horizon:
        if j > 0 and vlim[j] < 1e300:
            ds = cum[j] - s_r
            if ds > 0.0:
                v = min(v, math.sqrt(vlim[j] ** 2 + 2.0 * p[K_DEC] * ds))
            elif ds > -L:
                v = min(v, vlim[j])
        j += 1
    v = min(v, max(p[K_CREEP], math.sqrt(2.0 * p[K_DEC] * max(d_stop, 0.0))))
    v = min(v, v_prev + p[K_ACC] * p[K_DT])
    w = v * kappa
    if abs(w) > p[K_YAW]:
        w = math.copysign(p[K_YAW], w)
        v = w / kappa
    out[O_V], out[O_W] = v, w
    st[T_V], st[T_W] = v, w


def tracker_state() -> NDArray[np.float64]:
    """A fresh tracker state for :func:`pursue` (first segment, tracking)."""
    return np.zeros(5)


def wheel_setpoints(
    v: float, omega: float, half_track: float, radius: float, v_wheel_max: float
) -> tuple[float, float]:
    """Wheel-speed set-points (rad/s) for body speed ``v`` (m/s) and yaw rate ``omega``.

    Both are scaled down together when a rim speed ``v -+ omega * half_track`` would exceed
    ``v_wheel_max`` (m/s), so the curvature is kept.

    Parameters
    ----------
    v : float
        Body forward speed in m/s.
    omega : float
        Yaw rate in rad/s (positive counter-clockwise).
    half_track : float
        Half the distance between the wheels in metres.
    radius : float
        Wheel radius in metres.
    v_wheel_max : float
        Largest rim speed allowed in m/s.

    Returns
    -------
    tuple of float
        Left and right wheel speeds in rad/s.
    """
    vl, vr = v - omega * half_track, v + omega * half_track
    peak = max(abs(vl), abs(vr))
    if peak > v_wheel_max:
        vl, vr = vl * v_wheel_max / peak, vr * v_wheel_max / peak
    return vl / radius, vr / radius
