"""Refuse, before any work, a robot whose wheel loop cannot drive at the cruise speed.

Three steady-state conditions at ``controller.cruise_speed`` on level ground, from the robot
model of :class:`~antpath.sim.RobotConfig` (``g`` = 9.81 m/s^2, each wheel carries half the
weight):

* the wheel set-points reach it: ``cruise_speed <= WHEEL_SPEED_FRACTION * top_speed`` (the
  controller keeps the rest as PI headroom, ``closed_loop.wheel_setpoints``);
* the motors roll the robot there: the torque at full duty, ``stall_torque (1 - v / top_speed)``
  clamped to ``torque_limit`` and scaled by ``faults.torque_scale``, exceeds the rolling
  resistance ``rolling_resistance * mass * g / 2 * wheel_radius`` per wheel;
* the tyres hold that force: ``mu * faults.grip_scale > rolling_resistance``.

Without this check such a robot crawls until the drive's time limit and the run "times out"
after minutes of simulation, or a degenerate motor model fails deep inside the run.
"""

from __future__ import annotations

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loader import Scenario

#: Gravity, m/s^2 (as the simulator's normal loads).
GRAVITY = 9.81


def check_drive(scenario: Scenario) -> None:
    """Raise :class:`ScenarioError` (naming the key and the numbers) when the robot cannot
    hold ``controller.cruise_speed`` (module docstring)."""
    from antpath.scenarios.closed_loop import WHEEL_SPEED_FRACTION

    r, c, f = scenario.robot, scenario.controller, scenario.faults
    src, v = str(scenario.source), c.cruise_speed
    reach = WHEEL_SPEED_FRACTION * r.top_speed
    if v > reach:
        raise ScenarioError(
            src,
            "controller.cruise_speed",
            f"{v:g} m/s is beyond what the wheel loop reaches: its set-points stop at "
            f"{WHEEL_SPEED_FRACTION:g} x robot.top_speed = {reach:.3g} m/s; lower "
            "controller.cruise_speed or raise robot.top_speed",
        )
    torque = min(r.torque_limit, r.stall_torque * (1.0 - v / r.top_speed)) * f.torque_scale
    needed = r.rolling_resistance * r.mass * GRAVITY / 2.0 * r.wheel_radius
    if torque <= needed:
        raise ScenarioError(
            src,
            "controller.cruise_speed",
            f"at {v:g} m/s each motor gives at most {torque:.3g} N m, less than the "
            f"{needed:.3g} N m that rolling resistance takes (robot.mass, "
            "robot.rolling_resistance, robot.wheel_radius): lower controller.cruise_speed "
            "or raise robot.stall_torque / robot.torque_limit",
        )
    if r.mu * f.grip_scale <= r.rolling_resistance:
        raise ScenarioError(
            src,
            "robot.mu",
            f"tyre grip {r.mu * f.grip_scale:.3g} (robot.mu x faults.grip_scale) does not "
            f"exceed robot.rolling_resistance = {r.rolling_resistance:g}: the wheels would "
            "spin in place",
        )
