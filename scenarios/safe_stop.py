"""Where the robot stops when a change leaves it no plan, or pins it: the re-planner's brakes.

* :func:`stop_reference`: no path remains after a change; the current reference is cut short
  of the change's exclusion zone (the safety radius of a threat, around a block at least the
  robot's half diagonal) and the controller brakes onto its end.
* :func:`brake_reference`: a change puts the robot inside a safety zone (a post dropped next
  to it): a stop needs no plan, so the reference is cut at once where the robot can stop,
  ``v**2 / (2 decel)`` ahead, and the way out (:func:`planner.replan.escape_node`) is planned
  from there while the robot brakes.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from antpath.planner import Reference
from antpath.scenarios.event_record import EventRecord, box_distance
from antpath.scenarios.loader import Scenario
from numpy.typing import NDArray

#: Spacing (m) of the samples along a reference when looking for the exclusion zone.
STOP_STEP = 0.05
#: Shortest reference kept ahead of the robot by a cut (m).
MIN_AHEAD = 1e-3


def samples(ref: Reference, s0: float, step: float) -> tuple[NDArray[np.float64], NDArray]:
    """Arc lengths from ``s0`` to the end every ``step`` m and the positions there."""
    s = np.arange(s0, ref.length + step, step)
    s = np.minimum(s, ref.length)
    return s, np.column_stack([np.interp(s, ref.s, ref.x), np.interp(s, ref.s, ref.y)])


def brake_reference(scenario: Scenario, ref: Reference, s_ref: float, v: float) -> Reference:
    """``ref`` cut where the robot, at arc length ``s_ref`` (m) and speed ``v`` (m/s), stops
    braking at ``controller.decel``: ``v**2 / (2 decel)`` ahead (at least :data:`MIN_AHEAD`,
    at most the end of ``ref``)."""
    ahead = max(v, 0.0) ** 2 / (2.0 * scenario.controller.decel)
    return ref.head(min(s_ref + max(ahead, MIN_AHEAD), ref.length))


def stop_reference(
    scenario: Scenario,
    records: Sequence[EventRecord],
    boxes_of: Callable[[tuple[float, float, float, float]], NDArray[np.float64]],
    what: str,
    s_ref: float,
    ref: Reference,
) -> tuple[Reference, str]:
    """The current reference cut short of the exclusion zone of the changes ``records``, and
    the reason line (``what``: the event and why no path remains).

    Parameters
    ----------
    scenario : Scenario
    records : sequence of EventRecord
        The events in flight.
    boxes_of : callable
        ``boxes_of(rect)``: the blocked cells under a block as boxes ``(x0, y0, x1, y1)``, m.
    what : str
        The start of the reason line.
    s_ref : float
        The robot's arc length on ``ref``, m.
    ref : Reference
        The current (full) reference.
    """
    sc = scenario
    robot = sc.robot
    # around a block: the safety radius, and at least the robot's half diagonal
    margin = max(sc.map.safety_radius, 0.5 * math.hypot(robot.length, robot.width))
    s, xy = samples(ref, s_ref, STOP_STEP)
    inside = np.zeros(len(s), bool)
    for rec in records:
        ev = rec.event
        if ev.add_threat is not None:
            d = np.hypot(*(xy - np.asarray(ev.add_threat)).T)
            inside |= d < sc.map.safety_radius + STOP_STEP
        elif ev.block is not None:
            inside |= box_distance(xy, boxes_of(ev.block)) < margin + STOP_STEP
    hit = np.flatnonzero(inside)
    ctrl = sc.controller
    brake = ctrl.cruise_speed**2 / (2.0 * ctrl.decel)
    if len(hit):
        s_stop = float(s[hit[0]]) - STOP_STEP
        reason = (
            f"{what}; stopped {s_stop - s_ref:.2f} m further along the path (from where the "
            f"re-plan ended), outside the exclusion zone"
        )
        if s_stop < s_ref + brake:
            reason = (
                f"{what}; the exclusion zone is {s_stop - s_ref:.2f} m ahead, less than the "
                f"braking distance {brake:.2f} m: stopping as soon as possible"
            )
    else:
        s_stop = s_ref + brake
        reason = f"{what}; stopping"
    return ref.head(min(max(s_stop, s_ref + MIN_AHEAD), ref.length)), reason
