"""Online re-planning while the robot drives: the supervisor of the closed loop's events.

Each control tick :meth:`Replanner.tick`

1. changes the physical world at each event's ``time`` (a post or a box appears, a post goes);
2. detects events: at ``time``, or with ``detect_range`` once the robot is that close;
3. on detection updates the known graph incrementally (:mod:`planner.replan`), predicts the
   pose at which the new plan will be ready (``replan.latency`` further along the current
   reference at the current speed), snaps it to a usable node with a clear link, and re-plans
   from there, warm-started from the current pheromone; the compute time is measured (wall
   clock) but the simulation charges the configured latency, so runs stay deterministic;
4. when the latency has elapsed, swaps in the joined reference: the current reference from the
   robot to the predicted pose, then the link to the node and the new plan (no jump in
   position; the heading follows the old reference up to the join);
5. when no path remains, swaps in the current reference cut short of the exclusion zone of
   the change (the safety radius of a threat, the robot's half diagonal around a block); the
   controller brakes onto its end and the run ends ``blocked``.

Events detected while a re-plan is in flight wait for it and are planned together next.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from antpath.controller.pursuit import TrackPath
from antpath.planner import Graph, PlanResult, plan
from antpath.planner.replan import (
    add_threats,
    block_cells,
    cells_under,
    map_pheromone,
    remove_threats,
    snap_start,
    with_start,
)
from antpath.planner.warmup import warm_up_replan
from antpath.scenarios.events import EventConfig, detection_distance
from antpath.scenarios.loader import Scenario
from numpy.typing import NDArray

#: Spacing (m) of the samples along a reference when looking for the exclusion zone.
STOP_STEP = 0.05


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
    plan: PlanResult | None = field(default=None, repr=False)
    pheromone_before: NDArray[np.float32] | None = field(default=None, repr=False)
    reference: NDArray[np.float64] | None = field(default=None, repr=False)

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
        }


@dataclass
class _InFlight:
    """A re-plan computed at detection, waiting for the latency to elapse."""

    ready_s: float
    records: list[EventRecord]
    s_join: float  # arc length of the predicted pose on the reference planned from
    join_xy: NDArray[np.float64]
    nodes_xy: NDArray[np.float64] | None  # None: no path (safe stop)
    reason: str = ""


def apply_event(graph: Graph, scenario: Scenario, ev: EventConfig) -> Graph:
    """``graph`` updated for event ``ev`` of ``scenario`` (:mod:`planner.replan`)."""
    if ev.add_threat is not None:
        return add_threats(graph, [ev.add_threat])
    if ev.remove_threat is not None:
        x, y = scenario.map.threats[ev.remove_threat]
        idx = np.flatnonzero(np.hypot(*(graph.problem.threats - (x, y)).T) < 1e-9)
        return remove_threats(graph, idx[:1])
    assert ev.block is not None
    return block_cells(graph, ev.block)


def point_at(path: TrackPath, s: float) -> tuple[NDArray[np.float64], float]:
    """Position (m) and heading (rad) at arc length ``s`` (m) on ``path``, clamped to it."""
    s = min(max(s, 0.0), float(path.cum[-1]))
    k = int(np.clip(np.searchsorted(path.cum, s, side="right") - 1, 0, len(path.heading) - 1))
    h = float(path.heading[k])
    return path.points[k] + (s - path.cum[k]) * np.array([math.cos(h), math.sin(h)]), h


def slice_path(path: TrackPath, s0: float, s1: float) -> NDArray[np.float64]:
    """The vertices of ``path`` between arc lengths ``s0 <= s1`` (m), end points included."""
    a, _ = point_at(path, s0)
    b, _ = point_at(path, s1)
    inner = path.points[(path.cum > s0) & (path.cum < s1)]
    return np.vstack([a, inner, b])


class Replanner:
    """The closed loop's supervisor for a scenario with ``[[events]]`` (module docstring).

    Parameters
    ----------
    scenario : Scenario
    graph : Graph
        The graph of the initial plan (the known world before any event).
    first : PlanResult
        The initial plan (its pheromone seeds the first warm start).
    rng : numpy.random.Generator
        Draws one seed per re-plan (warm and cold runs share it).
    """

    def __init__(
        self, scenario: Scenario, graph: Graph, first: PlanResult, rng: np.random.Generator
    ) -> None:
        self.scenario = scenario
        self.world = graph  # known world; its start stays the scenario's start
        self.pheromone = first.final_pheromone
        self.rng = rng
        self.records = [EventRecord(i, ev) for i, ev in enumerate(scenario.events)]
        self.order = sorted(range(len(scenario.events)), key=lambda i: scenario.events[i].time)
        self.physical: set[int] = set()
        self.detected: set[int] = set()
        self.queue: list[EventRecord] = []
        self.flight: _InFlight | None = None
        self.pieces: list[tuple[float, NDArray[np.float64]]] = []  # (arc length used, points)
        self.reason = ""
        self.stopped = False
        self.first_plan = first
        self.swaps: list[tuple[float, NDArray[np.float64]]] = []  # (time, new reference)
        self.warnings: list[str] = []
        warm_up_replan()  # so that the first re-plan's compute time is not kernel loading

    # -- the closed loop's hooks -------------------------------------------------------------

    @property
    def stopped_short(self) -> bool:
        """True once the robot was sent to a safe stop (no path)."""
        return self.stopped

    def executed(self, path: TrackPath) -> NDArray[np.float64]:
        """The joined reference: each replaced piece up to its swap, then ``path``."""
        parts = [pts for _, pts in self.pieces] + [path.points]
        return np.vstack(parts)

    def tick(
        self,
        t: float,
        pose: tuple[float, float, float],
        v: float,
        s_ref: float,
        path: TrackPath,
        sim: Any,
    ) -> NDArray[np.float64] | None:
        """One control tick (see the module docstring); a new reference or None."""
        evs = self.scenario.events
        for i in self.order:
            ev = evs[i]
            if ev.time > t:
                break
            if i not in self.physical:
                self.physical.add(i)
                self._change_world(ev, sim)
            if i not in self.detected and (
                ev.detect_range is None
                or detection_distance(ev, pose[0], pose[1]) <= ev.detect_range
            ):
                self.detected.add(i)
                self.records[i].detected_s = t
                self.queue.append(self.records[i])
        if self.flight is None and self.queue and not self.stopped:
            self._start(t, pose, v, s_ref, path)
        if self.flight is not None and t >= self.flight.ready_s - 1e-12:
            return self._swap(t, s_ref, path)
        return None

    # -- internals ---------------------------------------------------------------------------

    def _change_world(self, ev: EventConfig, sim: Any) -> None:
        m = self.scenario.map
        if ev.add_threat is not None:
            sim.add_post(ev.add_threat[0], ev.add_threat[1], m.threat_radius)
        elif ev.remove_threat is not None:
            x, y = m.threats[ev.remove_threat]
            sim.remove_post(x, y)
        elif ev.block is not None:
            for x0, y0, x1, y1 in self.block_boxes(ev.block):
                sim.add_box(x0, y0, x1, y1)

    def block_boxes(self, rect: tuple[float, float, float, float]) -> NDArray[np.float64]:
        """The blocked cells under ``rect`` as boxes ``(x0, y0, x1, y1)`` in metres."""
        p = self.world.problem
        r, c = np.nonzero(cells_under(self.world, rect))
        h = 0.5 * p.grid
        x, y = p.xmin + c * p.grid, p.ymin + r * p.grid
        return np.column_stack([x - h, y - h, x + h, y + h])

    def _update(self, ev: EventConfig) -> None:
        self.world = apply_event(self.world, self.scenario, ev)

    def _start(
        self, t: float, pose: tuple[float, float, float], v: float, s_ref: float, path: TrackPath
    ) -> None:
        """Plan for the queued events now; the result takes over after the latency."""
        records, self.queue = self.queue, []
        latency = self.scenario.replan.latency
        t0 = time.perf_counter()
        for rec in records:
            self._update(rec.event)
        s_join = min(s_ref + max(v, 0.0) * latency, float(path.cum[-1]))
        join_xy, heading = point_at(path, s_join)
        node, clear = snap_start(self.world, (float(join_xy[0]), float(join_xy[1]), heading))
        t_update = time.perf_counter() - t0
        last = records[-1]
        if self.pheromone is not None:
            p = self.world.problem
            per_node = self.pheromone.tau.sum(axis=1).reshape(p.ny, p.nx).astype(np.float32)
            last.pheromone_before = per_node
        if node < 0:
            reason = f"no usable node near the robot at ({join_xy[0]:.2f}, {join_xy[1]:.2f}) m"
            self._no_path(t, records, s_join, join_xy, t_update, reason)
            return
        graph = with_start(self.world, node)
        if graph.start == graph.goal:
            nodes_xy = graph.problem.node_xy([node])
            self.flight = _InFlight(t + latency, records, s_join, join_xy, nodes_xy)
            last.compute_s = t_update
            return
        cfg = self.scenario.planner
        seed = int(self.rng.integers(0, 2**63 - 1))
        warm = None
        if self.scenario.replan.warm_start and self.pheromone is not None:
            warm = map_pheromone(self.pheromone, graph)
        stall = self.scenario.replan.stall_iterations
        res = plan(graph.problem, cfg, np.random.default_rng(seed), graph=graph, warm=warm,
                   stall=stall)  # fmt: skip
        last.compute_s = t_update + res.time_s
        last.plan = res
        last.iterations = res.best_iteration
        last.optimal_cost = res.optimal_cost
        if not res.solved:
            self._no_path(t, records, s_join, join_xy, last.compute_s, res.message)
            return
        cold = plan(graph.problem, cfg, np.random.default_rng(seed), graph=graph, stall=stall)
        last.cost, last.gap = res.cost, res.gap
        last.cold_gap = cold.gap if cold.solved else math.inf
        self.pheromone = res.final_pheromone
        if last.compute_s > latency:
            self.warnings.append(
                f"event {last.index} ({last.event.kind} at t = {last.event.time:g} s): re-plan "
                f"took {1000 * last.compute_s:.1f} ms, more than replan.latency = "
                f"{1000 * latency:.0f} ms charged in the simulation"
            )
        if not clear:
            self.warnings.append(
                f"event {last.index}: the link from the robot to the new plan's first node "
                "crosses a safety zone or a blocked cell"
            )
        self.flight = _InFlight(t + latency, records, s_join, join_xy, res.waypoints)

    def _no_path(
        self,
        t: float,
        records: list[EventRecord],
        s_join: float,
        join_xy: NDArray[np.float64],
        compute_s: float,
        reason: str,
    ) -> None:
        records[-1].compute_s = compute_s
        latency = self.scenario.replan.latency
        self.flight = _InFlight(t + latency, records, s_join, join_xy, None, reason)

    def _swap(self, t: float, s_ref: float, path: TrackPath) -> NDArray[np.float64]:
        f = self.flight
        assert f is not None
        self.flight = None
        for rec in f.records:
            rec.swap_s = t
        self.pieces.append((s_ref, slice_path(path, 0.0, s_ref)[:-1]))
        if f.nodes_xy is None:
            new = self._stop_reference(s_ref, path, f)
            self.stopped = True
        else:
            head = slice_path(path, s_ref, max(f.s_join, s_ref))
            new = np.vstack([head, f.nodes_xy])
        keep = np.ones(len(new), bool)
        keep[1:] = np.hypot(*np.diff(new, axis=0).T) > 1e-9
        new = new[keep]
        if len(new) < 2:  # already on the goal / stop point: a stub straight ahead
            _, h = point_at(path, s_ref)
            new = np.vstack([new[:1], new[:1] + 1e-3 * np.array([math.cos(h), math.sin(h)])])
        f.records[-1].reference = new
        self.swaps.append((t, new))
        return new

    def _stop_reference(self, s_ref: float, path: TrackPath, f: _InFlight) -> NDArray[np.float64]:
        """The current reference cut short of the exclusion zone of the events in flight."""
        sc = self.scenario
        robot = sc.robot
        # around a block: the safety radius, and at least the robot's half diagonal
        margin = max(sc.map.safety_radius, 0.5 * math.hypot(robot.length, robot.width))
        s = np.arange(s_ref, float(path.cum[-1]) + STOP_STEP, STOP_STEP)
        xy = np.array([point_at(path, v)[0] for v in s])
        inside = np.zeros(len(s), bool)
        for rec in f.records:
            ev = rec.event
            if ev.add_threat is not None:
                d = np.hypot(*(xy - np.asarray(ev.add_threat)).T)
                inside |= d < sc.map.safety_radius + STOP_STEP
            elif ev.block is not None:
                for x0, y0, x1, y1 in self.block_boxes(ev.block):
                    dx = np.maximum.reduce([x0 - xy[:, 0], np.zeros(len(s)), xy[:, 0] - x1])
                    dy = np.maximum.reduce([y0 - xy[:, 1], np.zeros(len(s)), xy[:, 1] - y1])
                    inside |= np.hypot(dx, dy) < margin + STOP_STEP
        hit = np.flatnonzero(inside)
        ctrl = sc.controller
        v = ctrl.cruise_speed
        brake = v * v / (2.0 * ctrl.decel)
        if len(hit):
            s_stop = float(s[hit[0]]) - STOP_STEP
            why = f"{f.reason}; stopped {s_stop - s_ref:.2f} m ahead, outside the exclusion zone"
            if s_stop < s_ref + brake:
                why = (
                    f"{f.reason}; the exclusion zone is {s_stop - s_ref:.2f} m ahead, less than "
                    f"the braking distance {brake:.2f} m: stopping as soon as possible"
                )
        else:
            s_stop = s_ref + brake
            why = f"{f.reason}; stopping"
        self.reason = why
        return slice_path(path, s_ref, max(s_stop, s_ref))

    # -- after the run -----------------------------------------------------------------------

    def finish(
        self, t: NDArray[np.float64], xy: NDArray[np.float64], informed: list[float]
    ) -> None:
        """Fill the clearance and extra-distance figures from the driven trajectory.

        Parameters
        ----------
        t, xy : numpy.ndarray
            Sample times (s) and robot positions (m).
        informed : list of float
            Per event, the length (m) of the plan from the scenario's start with every event
            up to and including it known from the start (``nan`` when there is none).
        """
        m = self.scenario.map
        driven = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
        for rec, best in zip(self.records, informed, strict=True):
            ev = rec.event
            after = t >= ev.time
            if ev.add_threat is not None and after.any():
                d = np.hypot(*(xy[after] - np.asarray(ev.add_threat)).T)
                rec.min_clearance_m = float(d.min()) - m.threat_radius
            elif ev.block is not None and after.any():
                boxes = self.block_boxes(ev.block)
                p = xy[after]
                best_d = math.inf
                for x0, y0, x1, y1 in boxes:
                    dx = np.maximum(np.maximum(x0 - p[:, 0], 0.0), p[:, 0] - x1)
                    dy = np.maximum(np.maximum(y0 - p[:, 1], 0.0), p[:, 1] - y1)
                    best_d = min(best_d, float(np.hypot(dx, dy).min()))
                rec.min_clearance_m = best_d
            if rec.reference is not None and math.isfinite(rec.swap_s) and math.isfinite(best):
                k = int(np.searchsorted(t, rec.swap_s))
                k = min(k, len(driven) - 1)
                ref = rec.reference
                remaining = float(np.sum(np.hypot(*np.diff(ref, axis=0).T)))
                rec.extra_distance_m = driven[k] + remaining - best
