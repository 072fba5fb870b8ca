"""What a run reports per event (the run JSON's ``events``), and how it is measured."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.planner import Graph, PlanResult
from antpath.scenarios.config.events import EventConfig


@dataclass
class EventRecord:
    """What happened to one event (the run JSON's ``events`` entry, see :meth:`to_dict`)."""

    index: int
    event: EventConfig
    detected_s: float = math.nan
    compute_s: float = math.nan
    iterations: int = 0
    cost: float = math.nan
    optimal_cost: float = math.nan
    gap: float = math.nan
    cold_gap: float = math.nan
    extra_distance_m: float = math.nan
    min_clearance_m: float = math.nan
    swap_s: float = math.nan
    remaining_m: float = math.nan  # length of the joined reference ahead of the robot at swap
    smooth_s: float = math.nan  # part of compute_s spent turning the plan into a reference
    escape: str = ""  # the note on an escape from a safety zone (scenarios.loop.online), if any
    plan: PlanResult | None = field(default=None, repr=False)
    cold_plan: PlanResult | None = field(default=None, repr=False)
    plan_graph: Graph | None = field(default=None, repr=False)  # the re-plan's graph
    pheromone_before: NDArray[np.float32] | None = field(default=None, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The issue's keys, SI units; ``None`` for what does not apply."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        return {
            "time_s": float(self.event.time),
            "kind": self.event.kind,
            "detected_s": num(self.detected_s),
            "compute_s": num(self.compute_s),
            "iterations": int(self.iterations),
            "cost": num(self.cost),
            "optimal_cost": num(self.optimal_cost),
            "gap": num(self.gap),
            "cold_gap": num(self.cold_gap),
            "extra_distance_m": num(self.extra_distance_m),
            "min_clearance_m": num(self.min_clearance_m),
            "escape": self.escape or None,
        }


def box_distance(xy: NDArray[np.float64], boxes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Distance (m) from each point ``xy`` (P, 2) to the nearest box ``(x0, y0, x1, y1)``
    (0 inside one; ``inf`` without boxes)."""
    best = np.full(len(xy), np.inf)
    for x0, y0, x1, y1 in boxes:
        dx = np.maximum(np.maximum(x0 - xy[:, 0], 0.0), xy[:, 0] - x1)
        dy = np.maximum(np.maximum(y0 - xy[:, 1], 0.0), xy[:, 1] - y1)
        best = np.minimum(best, np.hypot(dx, dy))
    return best


def fill_outcomes(
    records: list[EventRecord],
    map_config: Any,
    boxes_of: Callable[[tuple[float, float, float, float]], NDArray[np.float64]],
    t: NDArray[np.float64],
    xy: NDArray[np.float64],
    informed: list[float],
    stopped: bool,
) -> None:
    """Fill each record's clearance and extra distance from the driven trajectory.

    Parameters
    ----------
    records : list of EventRecord
        In event order.
    map_config : MapConfig
        ``threat_radius`` of the posts.
    boxes_of : callable
        The blocked-cell boxes (m) of a ``block`` rectangle.
    t, xy : numpy.ndarray
        Sample times (s) and robot positions (m).
    informed : list of float
        Per event, the length (m) of the reference from the scenario's start with every
        event up to and including it known from the start (``nan`` when there is none).
    stopped : bool
        The run ended at a safe stop (no extra distance then).
    """
    driven = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    for rec, best in zip(records, informed, strict=True):
        ev = rec.event
        after = t >= ev.time
        if ev.add_threat is not None and after.any():
            d = np.hypot(*(xy[after] - np.asarray(ev.add_threat)).T)
            rec.min_clearance_m = float(d.min()) - map_config.threat_radius
        elif ev.block is not None and after.any():
            rec.min_clearance_m = float(box_distance(xy[after], boxes_of(ev.block)).min())
        if math.isfinite(rec.remaining_m) and math.isfinite(best) and not stopped:
            k = min(int(np.searchsorted(t, rec.swap_s)), len(driven) - 1)
            rec.extra_distance_m = driven[k] + rec.remaining_m - best


def post_clearance(
    map_config: Any, events: tuple[EventConfig, ...], t: NDArray, xy: NDArray
) -> float:
    """Least distance (m) from the robot centre to the surface of any post while it stands.

    The posts are ``map.threats`` (until an event removes one) and those events add (from
    their ``time``); ``inf`` when there is none.

    Parameters
    ----------
    map_config : MapConfig
        ``threats`` and ``threat_radius``.
    events : tuple of EventConfig
    t, xy : numpy.ndarray
        Sample times (s) and robot positions (m).
    """
    posts = [(x, y, 0.0, math.inf) for x, y in map_config.threats]
    for ev in events:
        if ev.remove_threat is not None:
            x, y, on, _ = posts[ev.remove_threat]
            posts[ev.remove_threat] = (x, y, on, ev.time)
        elif ev.add_threat is not None:
            posts.append((*ev.add_threat, ev.time, math.inf))
    best = math.inf
    for x, y, on, off in posts:
        standing = (t >= on) & (t < off)
        if standing.any():
            best = min(best, float(np.hypot(xy[standing, 0] - x, xy[standing, 1] - y).min()))
    return best - map_config.threat_radius
