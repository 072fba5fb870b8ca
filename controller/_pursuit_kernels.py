"""Private numba kernels behind :class:`controller.pursuit.PurePursuit` (one tick each).

Nothing outside :mod:`controller.pursuit` uses these names: the vectors below are the
kernels' calling convention, not an API. ``polyline_step`` is the stop-and-turn tracker on a
polyline; ``reference_step`` follows a dense smoothed reference with curvature feedforward.

Stop-and-turn on a polyline:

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

import numpy as np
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
    K_PREVIEW,
) = range(14)
N_PRM = 14
# State vector layout: segment, stop index, phase, last v, last omega.
T_SEG, T_STOP, T_PHASE, T_V, T_W = range(5)
# Output vector layout: v, omega, carrot x, carrot y, lookahead, arc length of the robot.
O_V, O_W, O_LX, O_LY, O_L, O_S = range(6)


def params(cfg, dt: float) -> NDArray[np.float64]:
    """Parameter vector of both kernels for ``cfg`` (a ``ControllerConfig``) at step ``dt``."""
    p = np.zeros(N_PRM)
    p[K_CRUISE], p[K_LT] = cfg.cruise_speed, cfg.lookahead_time
    p[K_LMIN], p[K_LMAX], p[K_RMIN] = cfg.lookahead_min, cfg.lookahead_max, cfg.min_turn_radius
    p[K_ACC], p[K_DEC], p[K_CREEP] = cfg.accel, cfg.decel, cfg.creep_speed
    p[K_TOL], p[K_YAW], p[K_YACC] = cfg.goal_tolerance, cfg.max_yaw_rate, cfg.yaw_accel
    p[K_HTOL], p[K_DT] = cfg.heading_tolerance, dt
    p[K_PREVIEW] = cfg.curvature_preview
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
def _locate(
    pts: NDArray[np.float64],
    cum: NDArray[np.float64],
    hdg: NDArray[np.float64],
    off: int,
    stops: NDArray[np.int64],
    st: NDArray[np.float64],
    x: float,
    y: float,
    th: float,
    p: NDArray[np.float64],
    out: NDArray[np.float64],
) -> tuple[bool, int, float, float, int, float]:
    """Projection, stop arrival and turn in place, shared by both kernels.

    Projects the robot onto the path forward from the last segment and never past the next
    stop; at a stop turns in place onto ``hdg[stop + off]`` (``off`` 0: per-segment headings
    of a polyline, 1: per-sample headings of a reference), at the goal stops for good.

    Returns
    -------
    tracking, segment, fraction along it, arc length, stop index, distance to the stop
        ``tracking`` False when the command in ``out`` is final (turning, or done).
    """
    out[O_LX], out[O_LY] = x, y
    if st[T_PHASE] == DONE:
        out[O_V] = out[O_W] = 0.0
        st[T_V] = st[T_W] = 0.0
        return False, 0, 0.0, 0.0, 0, 0.0
    vs = stops[int(st[T_STOP])]
    seg = int(st[T_SEG])
    best, best_d, best_t = seg, 1e300, 0.0
    j = seg
    while j < vs:
        ax, ay = pts[j, 0], pts[j, 1]
        ex, ey = pts[j + 1, 0] - ax, pts[j + 1, 1] - ay
        t = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)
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
        if vs == len(cum) - 1:
            st[T_PHASE] = DONE
            out[O_V] = out[O_W] = 0.0
            st[T_V] = st[T_W] = 0.0
            return False, seg, best_t, s_r, vs, d_stop
        st[T_PHASE] = ROTATE
    if st[T_PHASE] == ROTATE:
        err = _wrap(hdg[vs + off] - th)
        if abs(err) >= p[K_HTOL]:
            w = _rotate(err, st[T_W], p)
            out[O_V], out[O_W] = 0.0, w
            out[O_LX], out[O_LY] = pts[vs, 0], pts[vs, 1]
            st[T_V], st[T_W] = 0.0, w
            return False, seg, best_t, s_r, vs, d_stop
        st[T_PHASE] = TRACK
        st[T_STOP] += 1.0
        st[T_SEG] = seg = vs
        best_t = 0.0
        vs = stops[int(st[T_STOP])]
        d_stop = cum[vs] - s_r
    return True, seg, best_t, s_r, vs, d_stop


@njit(cache=True)
def polyline_step(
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
        The fields of a ``TrackPath`` (``controller.pursuit``).
    st : numpy.ndarray, shape (5,)
        Tracker state (segment, stop index, phase, last v, last omega), updated.
    x, y, th : float
        Pose the controller believes, metres and rad.
    p : numpy.ndarray
        From :func:`params`.
    out : numpy.ndarray, shape (6,)
        Receives v (m/s), omega (rad/s), carrot x and y (m), lookahead (m), arc length (m).
    """
    tracking, seg, _, s_r, vs, d_stop = _locate(pts, cum, hdg, 0, stops, st, x, y, th, p, out)
    if not tracking:
        return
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


@njit(cache=True)
def reference_step(
    pts: NDArray[np.float64],
    sa: NDArray[np.float64],
    hdg: NDArray[np.float64],
    kap: NDArray[np.float64],
    vprof: NDArray[np.float64],
    stops: NDArray[np.int64],
    st: NDArray[np.float64],
    x: float,
    y: float,
    th: float,
    p: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """One tick on a dense reference: pure pursuit plus curvature feedforward.

    ``pts`` (M, 2), arc length ``sa``, tangent heading ``hdg``, curvature ``kap`` and the speed
    limit ``vprof`` per sample; ``stops`` are sample indices (turn in place there), the last
    one the goal. The commanded curvature is ``kappa_pp(robot) - kappa_pp(reference pose) +
    kappa_ref(s + v * preview)``: on the reference it is the reference's own curvature, off it
    the pure-pursuit correction towards the carrot. State and output as :func:`polyline_step`.
    """
    tracking, seg, best_t, s_r, vs, d_stop = _locate(pts, sa, hdg, 1, stops, st, x, y, th, p,
                                                     out)  # fmt: skip
    if not tracking:
        return
    # lookahead and carrot
    v_prev = st[T_V]
    L = min(max(p[K_LT] * abs(v_prev), p[K_LMIN]), p[K_LMAX])
    out[O_L] = L
    s_t = s_r + L
    k = seg
    while k < vs - 1 and sa[k + 1] < s_t:
        k += 1
    ex, ey = pts[k + 1, 0] - pts[k, 0], pts[k + 1, 1] - pts[k, 1]
    f = (s_t - sa[k]) / (sa[k + 1] - sa[k])
    tx, ty = pts[k, 0] + f * ex, pts[k, 1] + f * ey
    out[O_LX], out[O_LY] = tx, ty
    # reference pose at s_r and the feedforward curvature ahead
    ex, ey = pts[seg + 1, 0] - pts[seg, 0], pts[seg + 1, 1] - pts[seg, 1]
    rx, ry = pts[seg, 0] + best_t * ex, pts[seg, 1] + best_t * ey
    if kap[seg] == 0.0 and kap[seg + 1] == 0.0:
        rh = math.atan2(ey, ex)
    else:
        rh = hdg[seg] + min(best_t, 1.0) * (hdg[seg + 1] - hdg[seg])
    s_f = min(s_r + p[K_PREVIEW] * abs(v_prev), sa[vs])
    k = seg
    while k < vs - 1 and sa[k + 1] < s_f:
        k += 1
    g = min(max((s_f - sa[k]) / (sa[k + 1] - sa[k]), 0.0), 1.0)
    k_ref = kap[k] + g * (kap[k + 1] - kap[k])
    kappa = curvature(x, y, th, tx, ty) - curvature(rx, ry, rh, tx, ty) + k_ref
    # speed: the reference's limit here, the stop ahead, the acceleration limit
    h = min(best_t, 1.0)
    v = vprof[seg] + h * (vprof[seg + 1] - vprof[seg])
    v = min(v, max(p[K_CREEP], math.sqrt(2.0 * p[K_DEC] * max(d_stop, 0.0))))
    v = min(v, v_prev + p[K_ACC] * p[K_DT])
    w = v * kappa
    if abs(w) > p[K_YAW]:
        w = math.copysign(p[K_YAW], w)
        v = w / kappa
    out[O_V], out[O_W] = v, w
    st[T_V], st[T_W] = v, w
