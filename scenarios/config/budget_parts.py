"""Counts of the budget beyond the grid and the colony: smoothing, events, the clearance field.

* **Smoothing** (:mod:`planner.smoothing.smooth`) checks the path at points ``h`` apart
  (:class:`planner.smoothing.free_space.FreeSpace`: ``h = min(G / 4, 0.05 m, res / 2)``) and
  writes a reference sample every :data:`REFERENCE_SPACING`; its memory grows with the path length,
  whatever the number of nodes (an 11 x 11 grid 1e8 m apart asked for 24 GB). Every point is
  compared with every threat.
* **Events**: each ``[[events]]`` table re-plans and re-smooths (its informed comparison,
  even when it never fires), so the plan's work is done ``1 + events`` times.
* **The clearance field** (:mod:`planner.body.clearance`) of a raster map of ``H x W`` cells is a
  float32 array of ``(2H + 1) x (2W + 1)`` points, computed by a Euclidean distance transform
  whose working set is about three float64 arrays of the lattice
  (:func:`planner.body.clearance.field_bytes`).
"""

from __future__ import annotations

import math

from antpath.planner.body.clearance import field_bytes
from antpath.planner.smoothing.free_space import MAX_CHECK_SPACING
from antpath.planner.smoothing.smooth import SmoothingConfig
from antpath.scenarios.config.scenario import Scenario
from antpath.scenarios.errors import ScenarioError

#: Spacing of the smoothed reference's samples, m.
REFERENCE_SPACING = SmoothingConfig.spacing
#: Bytes per smoothing check point (positions, headings, distances, the reference's five
#: channels and their temporaries; 3.5 GB were measured for 2.8e7 points).
BYTES_PER_SMOOTH_POINT = 128.0
#: Largest number of smoothing points of one path (250 km checked and sampled every 5 cm).
MAX_SMOOTH_POINTS = 1e7
#: Largest number of ``[[events]]`` tables (each re-plans and re-smooths).
MAX_EVENTS = 100


def check_spacing(scenario: Scenario) -> float:
    """Spacing ``h`` of the smoothing checks, m (``FreeSpace.h``)."""
    m = scenario.map
    h = min(0.25 * m.grid, MAX_CHECK_SPACING)
    occ = scenario.occupancy
    if occ is not None:
        res = occ.resolution if occ.resolution is not None else (m.resolution or m.grid)
        h = min(h, 0.5 * float(res))
    return h


def smooth_points(scenario: Scenario, length: float) -> float:
    """Check points (and reference samples) of smoothing a path of ``length`` m once."""
    return length / check_spacing(scenario) + length / REFERENCE_SPACING


def plans(scenario: Scenario) -> float:
    """How many times the plan's work is done: once, and once more per event."""
    return 1.0 + len(scenario.events)


def clearance_bytes(scenario: Scenario) -> float:
    """Memory of computing the clearance field of a raster map, bytes (0 without one)."""
    occ = scenario.occupancy
    if occ is None:
        return 0.0
    h, w = occ.blocked.shape
    return field_bytes(h, w)


def straight_length(scenario: Scenario) -> float:
    """The straight start-goal distance, m: a lower bound of every path's length."""
    (x0, y0), (x1, y1) = scenario.map.start, scenario.map.goal
    return math.hypot(x1 - x0, y1 - y0)


def check_events(scenario: Scenario) -> None:
    """Refuse more than :data:`MAX_EVENTS` events (one line, :class:`ScenarioError`)."""
    events = len(scenario.events)
    if events > MAX_EVENTS:
        raise ScenarioError(
            str(scenario.source),
            "events",
            f"{events:,} [[events]] tables, each re-planned and re-smoothed; at most "
            f"{MAX_EVENTS} are accepted",
        )


def check_smoothing(scenario: Scenario, length: float, points: float) -> None:
    """Refuse a path whose smoothing takes more than :data:`MAX_SMOOTH_POINTS` points.

    Parameters
    ----------
    scenario : Scenario
    length : float
        Length of the path the estimate assumes, m (before planning the straight start-goal
        distance, a lower bound).
    points : float
        :func:`smooth_points` of that length.

    Raises
    ------
    ScenarioError
        Naming the key to change, the count and the limit (one line).
    """
    if not points <= MAX_SMOOTH_POINTS:
        raise ScenarioError(
            str(scenario.source),
            "map.goal",
            f"smoothing a path of {length:.3g} m (checked every {check_spacing(scenario):.3g} m, "
            f"sampled every {REFERENCE_SPACING:g} m) takes {points:.3g} points, more than the "
            f"limit of {MAX_SMOOTH_POINTS:.3g}; bring map.start and map.goal closer",
        )
