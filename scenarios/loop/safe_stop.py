"""Where the robot stops when a change leaves it no plan, or pins it: the re-planner's brakes.

* :func:`stop_reference`: no path remains after a change; the current reference is cut short
  of the change's exclusion zone (the safety radius of a threat, around a block at least the
  robot's half diagonal) and the controller brakes onto its end.
* :func:`brake_reference`: a change puts the robot inside a safety zone (a post dropped next
  to it): a stop needs no plan, so the reference is cut at once where the robot can stop,
  ``v**2 / (2 decel)`` ahead (nearer when a post would leave no room to turn in place there),
  and the way out (:func:`planner.replan.escape_node`) is planned from there while the robot
  brakes;
* :func:`unpin`: should the robot stop short of that stop point (against the post: it was too
  close to stop in time), the escape starts again where the robot stands.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath.planner import Graph, Reference
from antpath.planner.replan import link_leaves
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop.event_record import EventRecord, box_distance
from antpath.scenarios.loop.supervisor import Swap

#: Spacing (m) of the samples along a reference when looking for the exclusion zone.
STOP_STEP = 0.05
#: Shortest reference kept ahead of the robot by a cut (m).
MIN_AHEAD = 1e-3
#: A robot slower than STALL_SPEED (m/s) for STALL_TIME (s), more than STALL_DISTANCE (m) short
#: of an escape's start, stopped against something (:func:`unpin`); once LEFT_DISTANCE (m) from
#: the start it is on its way.
STALL_SPEED, STALL_TIME, STALL_DISTANCE, LEFT_DISTANCE = 0.01, 0.25, 0.01, 0.5
#: With pose noise of standard deviation sigma (m, per axis) on the pose the supervisor sees,
#: the robot is short of the start only beyond STALL_DISTANCE + STALL_SIGMAS * sigma: a robot
#: turning in place a few mm off its start read 15-30 mm away under 1 cm noise. The margin is
#: capped at half of LEFT_DISTANCE (:func:`stall_distance`), or noise above 0.16 m would turn
#: the watch off.
STALL_SIGMAS = 3.0
#: Gap (m) kept between the robot's footprint (turning in place) and a post at a stop point.
CONTACT_MARGIN = 0.02


def stall_distance(noise: float) -> float:
    """Distance (m) from an escape's start beyond which a slow robot counts as stalled short
    of it, for pose noise of standard deviation ``noise`` (m, per axis): ``STALL_DISTANCE +
    STALL_SIGMAS * noise``, at most ``LEFT_DISTANCE / 2``."""
    return min(STALL_DISTANCE + STALL_SIGMAS * max(noise, 0.0), 0.5 * LEFT_DISTANCE)


def samples(ref: Reference, s0: float, step: float) -> tuple[NDArray[np.float64], NDArray]:
    """Arc lengths from ``s0`` to the end every ``step`` m and the positions there."""
    s = np.arange(s0, ref.length + step, step)
    s = np.minimum(s, ref.length)
    return s, np.column_stack([np.interp(s, ref.s, ref.x), np.interp(s, ref.s, ref.y)])


def brake_reference(
    scenario: Scenario, ref: Reference, s_ref: float, v: float, posts: NDArray[np.float64]
) -> Reference:
    """``ref`` cut where the robot, at arc length ``s_ref`` (m) and speed ``v`` (m/s), stops
    braking at ``controller.decel``: ``v**2 / (2 decel)`` ahead (at least :data:`MIN_AHEAD`,
    at most the end of ``ref``), and not beyond where it could no longer turn in place clear
    of one of ``posts`` (K, 2), m (centre within ``threat_radius`` + half its diagonal +
    :data:`CONTACT_MARGIN`): closer, the controller brakes harder than ``decel``, and a stop
    point the robot cannot reach would leave it pushing against the post."""
    ahead = max(v, 0.0) ** 2 / (2.0 * scenario.controller.decel)
    s_stop = min(s_ref + max(ahead, MIN_AHEAD), ref.length)
    if len(posts):
        s, xy = samples(ref, s_ref, 0.1 * STOP_STEP)
        robot = scenario.robot
        reach = scenario.map.threat_radius + 0.5 * math.hypot(robot.length, robot.width)
        reach += CONTACT_MARGIN
        d = np.min(np.hypot(*(xy[:, None, :] - posts[None, :, :]).transpose(2, 0, 1)), axis=1)
        hit = np.flatnonzero((d < reach) & (s <= s_stop))
        if len(hit):
            s_stop = min(max(float(s[hit[0]]) - 0.1 * STOP_STEP, s_ref + MIN_AHEAD), ref.length)
    return ref.head(s_stop)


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


@dataclass
class Pinned:
    """An escape being driven (:mod:`scenarios.loop.online`): where it starts and how it goes on,
    to start it again where the robot is should the robot stop short of its start."""

    s_join: float  # arc length of the escape's start (the stop point) on the full reference
    join_xy: NDArray[np.float64]
    graph: Graph  # the graph the plan from the escape node was made on
    nodes_xy: NDArray[np.float64]  # the escape node, then the plan from it, m
    stalled_s: float = 0.0  # how long the robot has stood short of the start, s


def unpin(
    pinned: Pinned,
    world: Graph,
    pose: tuple[float, float, float],
    v: float,
    dt: float,
    s_ref: float,
    ref: Reference,
    make_reference: Callable[[Graph, NDArray, NDArray, float], Reference | None],
    footprint: float = 0.0,
    noise: float = 0.0,
) -> tuple[Swap | None, bool]:
    """The escape started again where the robot stands, when it stopped short of the
    escape's start (braking harder than it can, into a post): after :data:`STALL_TIME` s below
    :data:`STALL_SPEED` more than :data:`STALL_DISTANCE` (+ :data:`STALL_SIGMAS` x ``noise``,
    the standard deviation in m of the x and y in ``pose``) from the start, a reference from the
    robot's pose (a turn in place, the straight to the escape node, the plan) is swapped in,
    when that straight is a way out for the robot's ``footprint`` disc (radius, m; see
    :func:`planner.replan.link_leaves`).

    Returns
    -------
    swap : Swap or None
        None also when ``make_reference`` finds the escape from here not drivable by the body.
    done : bool
        True when ``pinned`` needs no more watching (the robot got on, or it was unpinned, or
        the escape from here is not drivable).
    """
    here = np.array(pose[:2])
    away = float(np.hypot(*(here - pinned.join_xy)))
    if away <= stall_distance(noise) or abs(v) >= STALL_SPEED:
        pinned.stalled_s = 0.0
        return None, away > LEFT_DISTANCE
    pinned.stalled_s += dt
    if pinned.stalled_s < STALL_TIME:
        return None, False
    if not link_leaves(world, here, pinned.nodes_xy[0], footprint):
        return None, True
    new = make_reference(pinned.graph, here[None, :], pinned.nodes_xy, pose[2])
    if new is None:  # the body cannot drive the escape from here: no swap, stop watching
        return None, True
    x0, y0, _, _ = ref.pose_at(s_ref)
    gap = float(np.hypot(here[0] - x0, here[1] - y0))
    if gap > 1e-6:  # off the reference (past its stop point, or beside it): a bridge to here
        new_full = Reference.from_polyline([[x0, y0], here]).splice(gap, new, heading_tol=math.pi)
    else:
        gap, new_full = 0.0, new
    full = ref.splice(s_ref, new_full, heading_tol=math.pi) if s_ref > 0.0 else new_full
    return Swap(full, new, s_ref + gap), True
