"""Refuse, before any work, a robot whose wheel loop cannot drive at the cruise speed.

The controller's wheel set-points stop at ``WHEEL_SPEED_FRACTION * robot.top_speed`` (the
rest is PI headroom, ``closed_loop.wheel_setpoints``), so a ``controller.cruise_speed``
above that is never reached whatever the motors: the run would crawl to its time limit.
That is a configuration error and is refused. A motor too weak to hold the cruise speed
under load (``faults.torque_scale``) is a fault scenario, not an error: the run times out
(exit 5), decided by the simulation's own rolling and tyre model.
"""

from __future__ import annotations

from antpath.scenarios.config.scenario import Scenario
from antpath.scenarios.errors import ScenarioError

#: Share of the top speed the wheel set-points may ask for (the rest is the PI's headroom).
WHEEL_SPEED_FRACTION = 0.9  # [-]


def check_drive(scenario: Scenario) -> None:
    """Raise :class:`ScenarioError` (naming the key and the numbers) when the wheel loop's
    set-points cannot reach ``controller.cruise_speed`` (module docstring)."""
    v = scenario.controller.cruise_speed
    reach = WHEEL_SPEED_FRACTION * scenario.robot.top_speed
    if v > reach:
        raise ScenarioError(
            str(scenario.source),
            "controller.cruise_speed",
            f"{v:g} m/s is beyond what the wheel loop reaches: its set-points stop at "
            f"{WHEEL_SPEED_FRACTION:g} x robot.top_speed = {reach:.3g} m/s; lower "
            "controller.cruise_speed or raise robot.top_speed",
        )
