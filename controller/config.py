"""Controller parameters: the ``[controller]`` table of a scenario."""

from __future__ import annotations

import math
from dataclasses import dataclass

from antpath.controller.errors import ConfigError
from antpath.errors import check_range

#: Values of ``controller.corners``.
CORNERS = ("smooth", "stop-turn")


@dataclass(frozen=True)
class ControllerConfig:
    """Regulated pure pursuit and wheel-PI parameters, the ``[controller]`` table.

    Parameters
    ----------
    cruise_speed : float
        Speed on straight stretches, m/s, (0, 5].
    control_rate : float
        Pure-pursuit rate in Hz, [5, 1000]; the wheel PI runs at the physics rate.
    lookahead_time : float
        Lookahead distance per unit speed, s, [0, 10]: ``L = clamp(t * |v|, min, max)``.
    lookahead_min, lookahead_max : float
        Bounds of the lookahead distance, m; ``0 < min <= max <= 20``.
    min_turn_radius : float
        Corners are rounded with this radius where they fit; on tighter curvature (the
        reference's, or pure pursuit's with stop-turn) the speed is scaled by
        ``radius / min_turn_radius``, m, [0, 100].
    corner_angle : float
        With ``corners = "stop-turn"``, corners turning at least this much (rad) are taken
        stop-and-turn: the robot slows onto the vertex, turns in place and goes on; gentler
        corners are only slowed to ``cruise * (1 - turn / corner_angle)``. (0, pi].
    accel, decel : float
        Longitudinal acceleration and braking used by the speed profile, m/s^2, (0, 20].
    creep_speed : float
        Least speed while approaching a stop (corner or goal), m/s, (0, 1].
    goal_tolerance : float
        Along-path distance to a stop vertex at which the robot stops, m, (0, 1].
    max_yaw_rate : float
        Largest commanded yaw rate, rad/s, (0, 20].
    yaw_accel : float
        Angular acceleration of the turn-in-place profile, rad/s^2, (0, 100].
    heading_tolerance : float
        Turn-in-place ends when the heading error is below this, rad, (0, 0.5].
    wheel_phase_margin : float
        Phase margin the wheel-PI design aims for, degrees, [30, 85].
    wheel_kp, wheel_ki : float
        Explicit PI gains (duty per rad/s, duty per rad); 0 and 0 use the design.
    time_limit_factor : float
        The run ends unfinished after ``factor * (length / cruise + stops * 2 s) + 10 s``,
        [1, 100].
    corners : str
        ``"smooth"``: follow the smoothed reference at constant speed (corners rounded by the
        planner's smoothing stage); ``"stop-turn"``: follow the grid plan, braking onto every
        corner of at least ``corner_angle`` and turning in place.
    curvature_preview : float
        How far ahead (s, times the speed) the reference curvature is fed forward, covering
        the lag of the wheel loop, [0, 1].
    """

    cruise_speed: float = 1.0  # [m/s]
    control_rate: float = 60.0  # [Hz]
    lookahead_time: float = 0.5  # [s]
    lookahead_min: float = 0.25  # [m]
    lookahead_max: float = 0.8  # [m]
    min_turn_radius: float = 1.0  # [m]
    corner_angle: float = 0.35  # [rad] about 20 degrees
    accel: float = 1.0  # [m/s^2]
    decel: float = 1.0  # [m/s^2]
    creep_speed: float = 0.04  # [m/s]
    goal_tolerance: float = 0.004  # [m]
    max_yaw_rate: float = 2.5  # [rad/s]
    yaw_accel: float = 6.0  # [rad/s^2]
    heading_tolerance: float = 0.01  # [rad]
    wheel_phase_margin: float = 70.0  # [deg]
    wheel_kp: float = 0.0  # [duty s/rad] 0 -> designed
    wheel_ki: float = 0.0  # [duty/rad] 0 -> designed
    time_limit_factor: float = 3.0  # [-]
    corners: str = "smooth"
    curvature_preview: float = 0.05  # [s]

    def __post_init__(self) -> None:
        check_range("controller.cruise_speed", self.cruise_speed, 0.0, 5.0, lo_open=True)
        check_range("controller.control_rate", self.control_rate, 5.0, 1000.0)
        check_range("controller.lookahead_time", self.lookahead_time, 0.0, 10.0)
        check_range("controller.lookahead_min", self.lookahead_min, 0.0, 20.0, lo_open=True)
        check_range("controller.lookahead_max", self.lookahead_max, self.lookahead_min, 20.0)
        check_range("controller.min_turn_radius", self.min_turn_radius, 0.0, 100.0)
        check_range("controller.corner_angle", self.corner_angle, 0.0, math.pi, lo_open=True)
        check_range("controller.accel", self.accel, 0.0, 20.0, lo_open=True)
        check_range("controller.decel", self.decel, 0.0, 20.0, lo_open=True)
        check_range("controller.creep_speed", self.creep_speed, 0.0, 1.0, lo_open=True)
        check_range("controller.goal_tolerance", self.goal_tolerance, 0.0, 1.0, lo_open=True)
        check_range("controller.max_yaw_rate", self.max_yaw_rate, 0.0, 20.0, lo_open=True)
        check_range("controller.yaw_accel", self.yaw_accel, 0.0, 100.0, lo_open=True)
        check_range("controller.heading_tolerance", self.heading_tolerance, 0.0, 0.5, lo_open=True)
        check_range("controller.wheel_phase_margin", self.wheel_phase_margin, 30.0, 85.0)
        check_range("controller.wheel_kp", self.wheel_kp, 0.0, 1e3)
        check_range("controller.wheel_ki", self.wheel_ki, 0.0, 1e5)
        if (self.wheel_kp == 0.0) != (self.wheel_ki == 0.0):
            raise ConfigError(  # both dotted: an override of either is named
                "controller.wheel_kp",
                "give both controller.wheel_kp and controller.wheel_ki, or neither",
            )
        check_range("controller.time_limit_factor", self.time_limit_factor, 1.0, 100.0)
        if self.corners not in CORNERS:
            raise ConfigError(
                "controller.corners",
                f"must be one of {', '.join(map(repr, CORNERS))}, got {self.corners!r}",
            )
        check_range("controller.curvature_preview", self.curvature_preview, 0.0, 1.0)

    def lookahead(self, speed: float) -> float:
        """Lookahead distance in metres at ``speed`` (m/s)."""
        return min(max(self.lookahead_time * abs(speed), self.lookahead_min), self.lookahead_max)
