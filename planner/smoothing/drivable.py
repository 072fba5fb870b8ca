"""Turns inside passages narrower than the turning disc, checked on the smoothed reference.

The graph's default rules (:mod:`planner.body.footprint`) let a path turn only at *wide*
nodes, where the body can turn in place; through narrow nodes it runs straight along one
axis. A passage wide enough for the body but narrower than its turning disc that does not lie
along an axis of the grid (a gap between two pieces of furniture at an angle, a door in a
slanted wall) then holds no path at all.

With :attr:`~planner.body.footprint.Footprint.narrow_turns` a narrow node keeps the edges of
every axis, so a grid path may zigzag through such a passage. That grid path is not drivable
as it stands (its zigzag turns in place where the body cannot); the smoothing replaces each
such stretch by a straight along the passage where it finds one
(:mod:`planner.smoothing.passages`), and :func:`undrivable` checks the result: every
straight of the reference keeps the body clear along its heading
(:meth:`~planner.smoothing.free_space.FreeSpace.segment_ok`: the centre line at the
inscribed clearance and the body at both ends) and every sharp corner left, and the turn
onto the reference at its start when it has one (turns in place), has room for the body's
sweep between its two headings. Curves are checked sample by sample
while smoothing (:func:`planner.smoothing.smooth.smooth`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from antpath.planner.body.clearance import ClearanceField
from antpath.planner.body.footprint import Footprint
from antpath.planner.graph.build import Graph
from antpath.planner.problem import Problem
from antpath.planner.smoothing.free_space import FreeSpace
from antpath.planner.smoothing.smooth import Smoothed

#: Largest heading step of the poses checked along a turn in place, rad.
TURN_STEP = math.radians(2.0)


def with_narrow_turns(problem: Problem) -> Problem:
    """The guide problem: ``problem`` whose footprint has
    :attr:`~planner.body.footprint.Footprint.narrow_turns`, whose nodes are blocked only
    inside a blocked cell (not for an occupied cell somewhere in their square: on a coarse
    grid that would close a passage whose middle no node lies in; the clearance field keeps
    every usable node and edge off blocked cells)."""
    fp = problem.footprint
    if fp is None:
        raise ValueError("the problem has no footprint")
    field = problem.field()  # made before the node occupancy it may come from changes
    xy = problem.node_xy(np.arange(problem.n, dtype=np.int64))
    inside = (field.distance(xy, 0.0) <= 0.0).reshape(problem.blocked.shape)
    body = replace(fp, narrow_turns=True)
    return replace(problem, blocked=problem.blocked & inside, clearance=field, footprint=body)


def turn_clear(
    field: ClearanceField, fp: Footprint, xy: NDArray[np.float64], h0: float, h1: float
) -> bool:
    """Whether the body turning in place at ``xy`` (m) from heading ``h0`` to ``h1`` (rad, the
    shorter way round) keeps its margin from every blocked cell, wall and box.

    True at once where the whole turning disc is clear (exactly); else poses at most
    :data:`TURN_STEP` apart on the body's disc cover (conservative), each asked for the slack
    the body's corners move between two poses (the chord of half a step at the
    half-diagonal), so nothing hides between them.
    """
    if field.clear(np.asarray(xy, dtype=np.float64).reshape(1, 2), fp.turning)[0]:
        return True  # the whole turning disc is clear (exact): any turn fits
    turn = math.remainder(h1 - h0, 2.0 * math.pi)
    n = max(1, math.ceil(abs(turn) / TURN_STEP))
    heads = h0 + turn * np.arange(n + 1) / n
    slack = math.hypot(fp.length, fp.width) * math.sin(0.25 * abs(turn) / n)
    pts = np.repeat(np.asarray(xy, dtype=np.float64).reshape(1, 2), n + 1, axis=0)
    return bool(np.all(fp.body_clear(field, pts, heads, slack)))


def undrivable(graph: Graph, smoothed: Smoothed) -> list[str]:
    """Where a smoothed reference does not keep the robot's body clear (empty: nowhere).

    Parameters
    ----------
    graph : Graph
        The graph the reference was smoothed on (its problem has the footprint).
    smoothed : Smoothed
        The reference and its straight-line skeleton (``waypoints``).

    Returns
    -------
    list of str
        One line per straight or turn in place that does not fit, e.g. ``"a turn in place
        at (3.100, 2.400)"``.
    """
    fp = graph.problem.footprint
    if fp is None:
        return []
    field = graph.problem.field()
    space = FreeSpace(graph)
    w = smoothed.waypoints
    out = [
        f"the straight from ({a[0]:.3f}, {a[1]:.3f}) to ({b[0]:.3f}, {b[1]:.3f})"
        for a, b in itertools.pairwise(w)
        if not space.segment_ok(a, b)
    ]
    ref = smoothed.reference
    for s in ref.stops:
        s = int(s)
        if s < len(ref.x) - 1:  # the heading changes there (at 0: onto the reference)
            xy = np.array([ref.x[s], ref.y[s]])
            if not turn_clear(field, fp, xy, float(ref.heading[s]), float(ref.heading[s + 1])):
                out.append(f"a turn in place at ({xy[0]:.3f}, {xy[1]:.3f})")
    return out
