"""The straight stub a re-planned reference starts with (:mod:`scenarios.loop.online`)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from antpath.planner import Graph
from antpath.planner.replan import link_leaves
from antpath.planner.smoothing.free_space import FreeSpace
from antpath.scenarios.config.loader import Scenario

#: Length of the straight stub a re-planned reference starts with, in turn radii
#: (``controller.min_turn_radius``): room to round the turn onto the new plan.
STUB_TURN_RADII = 1.5

__all__ = ["STUB_TURN_RADII", "straight_ok", "stub_head"]


def stub_head(
    world: Graph,
    scenario: Scenario,
    footprint: float,
    join_xy: NDArray[np.float64],
    heading: float,
) -> NDArray[np.float64]:
    """The join point, then a straight stub along the robot's heading there (rad): the new
    plan starts at the stub's end, so the turn onto it is rounded ahead of the join instead
    of taken in place.

    The stub is :data:`STUB_TURN_RADII` turn radii long (at least one cell), shortened to a
    half and a quarter unless the robot's ``footprint`` disc (radius, m) along it stays clear
    of blocked cells and walls, outside the safety radii and above ``R``
    (:func:`straight_ok`); on a ``world`` graph that lets the body turn inside narrow
    passages, also unless the body can turn in place at its end and at the node nearest it
    (a stub into a passage would leave it no room to line up with the new plan). Shape
    (2, 2) in m, or (1, 2) without a stub.
    """
    p = world.problem
    d = max(STUB_TURN_RADII * scenario.controller.min_turn_radius, p.grid)
    u = np.array([math.cos(heading), math.sin(heading)])
    fp, body = p.footprint, world.body
    for f in (1.0, 0.5, 0.25):
        end = join_xy + f * d * u
        if fp is not None and fp.narrow_turns and body is not None:
            # the body turns at the stub's end, and the passages of the new plan are found
            # from its node (planner.smoothing.passages): both must allow turning
            node = p.node_of((float(end[0]), float(end[1])))
            if not (p.field().clear(end[None], fp.turning)[0] and body.wide[node]):
                continue
        if straight_ok(world, footprint, join_xy, heading, f * d):
            return np.vstack([join_xy, end])
    return join_xy[None, :]


def straight_ok(
    world: Graph,
    footprint: float,
    xy: NDArray[np.float64],
    heading: float,
    d: float,
    disc: bool = True,
) -> bool:
    """True when the straight of ``d`` m from ``xy`` (m) along ``heading`` (rad) ends inside
    the bounds and the robot's ``footprint`` disc (radius, m) along it is usable
    (:class:`~planner.smoothing.free_space.FreeSpace`); with ``disc`` False its centre line
    only (:func:`~planner.replan.link_leaves`, as the grid plan keeps it: for a braking run,
    which near the walls of a fine grid the footprint rule refuses)."""
    end = xy + d * np.array([math.cos(heading), math.sin(heading)])
    xmin, ymin, xmax, ymax = world.problem.bounds
    if not (xmin <= end[0] <= xmax and ymin <= end[1] <= ymax):
        return False
    if not disc:
        return link_leaves(world, xy, end)
    return FreeSpace(world, footprint, None).segment_ok(xy, end)
