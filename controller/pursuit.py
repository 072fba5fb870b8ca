"""Regulated pure pursuit as one typed object: ``PurePursuit(reference, config).step(pose)``.

Two ways of taking corners (``controller.corners``):

* ``"smooth"`` (default): the robot follows a dense smoothed reference (position, tangent
  heading, curvature, arc length; :class:`ReferencePath`) at cruise speed. Each tick the
  carrot sits ``L = clamp(lookahead_time * v, lookahead_min, lookahead_max)`` ahead on the
  reference and the commanded curvature is ``kappa_pp(robot) - kappa_pp(reference pose) +
  kappa_ref(s + v * curvature_preview)``: on the reference, exactly its curvature (pure
  pursuit alone cuts a changing curvature), off it the pure-pursuit correction
  ``2 sin(alpha) / d`` towards the carrot. Speed: cruise, limited to ``cruise / (|kappa|
  min_turn_radius)`` where the reference is tighter than ``min_turn_radius`` (corners that
  could not be rounded wide enough), with braking ``sqrt(v^2 + 2 decel s)`` ahead of such
  stretches and of stops, and by ``accel``. The reference's stops are turned in place.
* ``"stop-turn"``: pure pursuit on the polyline of the reference's samples, braking onto
  every corner of at least ``corner_angle`` and turning in place there (the tracker of issue
  3; gentler corners are slowed to ``cruise * (1 - turn / corner_angle)``).

The array kernels are private (:mod:`controller._pursuit_kernels`); this module is the seam.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from antpath._polyline import distinct_points
from antpath.controller import _pursuit_kernels as _k
from antpath.controller._pursuit_kernels import curvature
from antpath.controller.config import ControllerConfig

__all__ = [
    "Command",
    "Pose",
    "PurePursuit",
    "ReferencePath",
    "TrackPath",
    "curvature",
    "speed_profile",
    "turn_angles",
    "wheel_setpoints",
]


class Pose(NamedTuple):
    """Where the controller believes the robot is: ``x``, ``y`` (m), ``heading`` (rad)."""

    x: float
    y: float
    heading: float


class Command(NamedTuple):
    """One tick's output.

    Attributes
    ----------
    v : float
        Forward speed, m/s.
    omega : float
        Yaw rate, rad/s (counter-clockwise positive).
    carrot_x, carrot_y : float
        The lookahead point, m (the stop vertex while turning in place).
    lookahead : float
        Lookahead distance used, m.
    s : float
        Arc length of the robot's projection on the path, m.
    """

    v: float
    omega: float
    carrot_x: float
    carrot_y: float
    lookahead: float
    s: float


class ReferencePath(Protocol):
    """What :class:`PurePursuit` follows (``antpath.planner.Reference`` is one).

    Attributes ``x``, ``y`` (m), ``heading`` (rad), ``curvature`` (1/m), ``s`` (m): arrays of
    one length M >= 2; ``stops``: sample indices to turn in place at (the goal excluded).
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    heading: NDArray[np.float64]
    curvature: NDArray[np.float64]
    s: NDArray[np.float64]
    stops: NDArray[np.int64]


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
    """A polyline prepared for stop-and-turn tracking.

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
        p = distinct_points(waypoints)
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
        return cls(p, cum, np.arctan2(d[:, 1], d[:, 0]), turn, vlim, stops.astype(np.int64))


def speed_profile(
    s: NDArray[np.float64],
    kappa: NDArray[np.float64],
    stops: NDArray[np.int64],
    cfg: ControllerConfig,
    ramps: bool = False,
) -> NDArray[np.float64]:
    """Speed limit per reference sample, m/s (module docstring).

    ``cruise / max(1, |kappa| min_turn_radius)`` with braking at ``decel`` ahead of every
    slower sample; with ``ramps`` also 0 at the stops and the goal and the ``accel`` ramp
    after the start and each stop (the speed the robot is *planned* to have: the
    ``speed_deviation`` metric is taken where this equals cruise).

    Parameters
    ----------
    s : numpy.ndarray, shape (M,)
        Arc length of the samples, m.
    kappa : numpy.ndarray, shape (M,)
        Curvature of the samples, 1/m.
    stops : numpy.ndarray of int
        Sample indices of turns in place (used with ``ramps``).
    cfg : ControllerConfig
        Cruise speed, turn radius, accel and decel.
    ramps : bool
        Include the stops, the goal and the acceleration ramps.
    """
    v = np.full(len(s), cfg.cruise_speed)
    if cfg.min_turn_radius > 0.0:
        v = v / np.maximum(1.0, np.abs(kappa) * cfg.min_turn_radius)
    ds = np.diff(s)
    if ramps:
        v[np.asarray(stops, dtype=np.int64)] = 0.0
        v[0] = v[-1] = 0.0
        for i in range(1, len(v)):
            v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2.0 * cfg.accel * ds[i - 1]))
    for i in range(len(v) - 2, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * cfg.decel * ds[i]))
    return v


#: Largest arc-length step of :meth:`PurePursuit.planned_speed`, m.
PLAN_SPACING = 0.05


class PurePursuit:
    """Regulated pure pursuit along a reference (module docstring).

    Parameters
    ----------
    reference : ReferencePath
        The path; with ``corners = "stop-turn"`` only its positions are used (as a polyline).
    config : ControllerConfig
    dt : float, optional
        Control period in s (default ``1 / config.control_rate``).

    Examples
    --------
    >>> pp = PurePursuit(reference, ControllerConfig())          # doctest: +SKIP
    >>> cmd = pp.step(Pose(0.0, 0.0, 0.0)); cmd.v, cmd.omega     # doctest: +SKIP
    """

    def __init__(
        self, reference: ReferencePath, config: ControllerConfig, dt: float | None = None
    ) -> None:
        self.config = config
        self.dt = 1.0 / config.control_rate if dt is None else float(dt)
        self._prm = _k.params(config, self.dt)
        self._st = np.zeros(5)
        self._out = np.zeros(6)
        pts = np.column_stack((reference.x, reference.y)).astype(np.float64)
        self.smooth = config.corners == "smooth"
        if self.smooth:
            self._s = np.ascontiguousarray(reference.s, dtype=np.float64)
            self._kappa = np.ascontiguousarray(reference.curvature, dtype=np.float64)
            stops = np.asarray(reference.stops, dtype=np.int64).reshape(-1)
            self._stops = np.append(stops[stops < len(pts) - 1], len(pts) - 1).astype(np.int64)
            self._args = (pts, self._s, np.ascontiguousarray(reference.heading, dtype=np.float64),
                          self._kappa, speed_profile(self._s, self._kappa, self._stops, config),
                          self._stops)  # fmt: skip
            self.points = pts
        else:
            path = TrackPath.from_waypoints(pts, config)
            self._s, self._stops = path.cum, path.stops
            self._args = (path.points, path.cum, path.heading, path.vlim, path.stops)
            self.points = path.points

    @property
    def length(self) -> float:
        """Arc length of the path followed, m."""
        return float(self._s[-1])

    @property
    def n_stops(self) -> int:
        """Turns in place on the way (the goal not counted)."""
        return len(self._stops) - 1

    @property
    def done(self) -> bool:
        """True once the robot has stopped at the goal."""
        return self._st[_k.T_PHASE] == _k.DONE

    def planned_speed(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Arc length (m) and planned speed (m/s, :func:`speed_profile` with ramps).

        Sampled at most :data:`PLAN_SPACING` apart (a polyline's long segments are split).
        """
        s = self._s
        n = np.maximum(1, np.ceil(np.diff(s) / PLAN_SPACING).astype(np.int64))
        start = np.repeat(s[:-1], n)
        step = np.repeat(np.diff(s) / n, n)
        dense = np.append(start + step * (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)),
                          s[-1])  # fmt: skip
        kappa = np.interp(dense, s, self._kappa) if self.smooth else np.zeros(len(dense))
        stops = np.searchsorted(dense, s[self._stops[:-1]] - 1e-9)
        return dense, speed_profile(dense, kappa, stops, self.config, True)

    def carry_speed(self, other: PurePursuit) -> PurePursuit:
        """Start from ``other``'s last commanded speed and yaw rate (a reference swapped in
        while the robot drives keeps its speed ramp); returns ``self``."""
        self._st[_k.T_V], self._st[_k.T_W] = other._st[_k.T_V], other._st[_k.T_W]
        return self

    def step(self, pose: Pose) -> Command:
        """One control tick from the believed pose; returns the command."""
        x, y, h = pose
        if self.smooth:
            _k.reference_step(*self._args, self._st, x, y, h, self._prm, self._out)
        else:
            _k.polyline_step(*self._args, self._st, x, y, h, self._prm, self._out)
        o = self._out
        return Command(o[0], o[1], o[2], o[3], o[4], o[5])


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
