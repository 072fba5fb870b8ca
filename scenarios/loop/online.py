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
   the change (:func:`scenarios.loop.safe_stop.stop_reference`); the controller brakes onto its
   end and the run ends ``blocked``;
6. when the change leaves no clear link from the robot to any node (a post dropped within
   its safety radius), or the new plan turns at a join point without a stub while the
   braking run past it enters a safety zone (a post just beyond), escapes: the robot brakes at
   once (:func:`scenarios.loop.safe_stop.brake_reference`), and the plan made meanwhile starts from
   the stop with a turn in place and a straight away from the post to the nearest usable node
   (:func:`planner.replan.escape_node`); a note says so (``events[i].escape``, stderr).
   Without any way out the run ends ``blocked`` where the robot stops.
Events detected while a re-plan is in flight wait for it and are planned together next.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.planner import Graph, PlanResult, Reference, plan
from antpath.planner.cost import point_segment_distance
from antpath.planner.replan import (
    cells_under,
    escape_node,
    map_pheromone,
    snap_start,
    with_start,
)
from antpath.planner.warmup import warm_up_replan
from antpath.scenarios.config.events import EventConfig, detection_distance
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop.event_record import EventRecord, fill_outcomes
from antpath.scenarios.loop.safe_stop import Pinned, brake_reference, stop_reference, unpin
from antpath.scenarios.loop.stub import straight_ok, stub_head
from antpath.scenarios.loop.supervisor import Swap
from antpath.scenarios.loop.world import apply_event

#: Why a re-plan on a guide graph is a safe stop (``make_reference`` returned None).
NOT_DRIVABLE = (
    "the re-plan's smoothed reference does not keep the robot's body clear (a plan that "
    "turns inside passages narrower than its turning disc, or a turn at the join; not "
    "planned again)"
)


@dataclass
class _InFlight:
    """A re-plan computed at detection, waiting for the latency to elapse."""

    ready_s: float
    records: list[EventRecord]
    s_join: float  # arc length of the predicted pose on the reference planned from
    join_xy: NDArray[np.float64]
    nodes_xy: NDArray[np.float64] | None  # the new polyline from the join point
    reason: str = ""  # why there is no path
    new_ref: Reference | None = None  # None: no path (safe stop)
    braking: bool = False  # the robot was sent to a stop at the join point at detection
    graph: Graph | None = None  # the graph the new plan was made on


#: ``make_reference(graph, head, plan, start_heading) -> Reference | None``: how a new plan
#: (``plan``, its grid waypoints from the snapped node) joined from ``head`` (the join point
#: and a stub, fixed) becomes what the controller follows (smoothed, or with stop-turn
#: corners); None when the robot's body cannot drive it (no path, in effect).
MakeReference = Callable[[Graph, NDArray[np.float64], NDArray[np.float64], float], Reference | None]


def tail(ref: Reference, s: float) -> tuple[Reference, float]:
    """The part of ``ref`` from the sample at or before arc length ``s`` (m) to its end, and
    that sample's arc length (the offset of the tail on ``ref``)."""
    i = ref.index_at(s)
    stops = ref.stops[ref.stops > i] - i
    part = Reference(ref.x[i:], ref.y[i:], ref.heading[i:], ref.curvature[i:],
                     ref.s[i:] - ref.s[i], stops)  # fmt: skip
    return part, float(ref.s[i])


class Replanner:
    """The closed loop's supervisor for a scenario with ``[[events]]`` (module docstring).

    Parameters
    ----------
    scenario : Scenario
    graph : Graph
        The graph of the initial plan (the known world before any event).
    first : PlanResult
        The initial plan (its pheromone seeds the first warm start).
    rng_pair : callable
        ``rng_pair() -> (warm, cold)``: two generators seeded alike for each re-plan (the
        runner's, the only place that seeds; warm and cold runs share the seed).
    make_reference : callable
        ``make_reference(graph, head, plan, start_heading) -> Reference | None`` (see
        :data:`MakeReference`; the runner's smoothing or stop-turn corners).
    """

    def __init__(
        self,
        scenario: Scenario,
        graph: Graph,
        first: PlanResult,
        rng_pair: Callable[[], tuple[np.random.Generator, np.random.Generator]],
        make_reference: MakeReference,
    ) -> None:
        self.scenario = scenario
        self.world = graph  # known world; its start stays the scenario's start
        self.pheromone = first.final_pheromone
        self.rng_pair = rng_pair
        self.make_reference = make_reference
        self.records = [EventRecord(i, ev) for i, ev in enumerate(scenario.events)]
        self.order = sorted(range(len(scenario.events)), key=lambda i: scenario.events[i].time)
        self.physical: set[int] = set()
        self.detected: set[int] = set()
        self.queue: list[EventRecord] = []
        self.flight: _InFlight | None = None
        self.grid = np.asarray(first.waypoints, dtype=float)
        self.reason = ""
        self.stopped = False
        self.first_reference: NDArray[np.float64] | None = None
        self.swaps: list[tuple[float, NDArray[np.float64]]] = []  # (time, new full reference)
        self.warnings: list[str] = []
        self.notes: list[str] = []  # escapes taken (one line each)
        self.pinned: Pinned | None = None  # an escape driven, watched until the robot is off
        self.footprint = 0.5 * math.hypot(scenario.robot.length, scenario.robot.width)  # m
        #: standard deviation of the x and y the supervisor is given, m (sensing and faults)
        self.noise = math.hypot(
            scenario.sensing.values().position_noise, scenario.faults.position_noise
        )
        warm_up_replan()  # so that the first re-plan's compute time is not kernel loading

    # -- the closed loop's hooks -------------------------------------------------------------

    @property
    def stopped_short(self) -> bool:
        """True once the robot was sent to a safe stop (no path)."""
        return self.stopped

    @property
    def holding(self) -> bool:
        """True while the robot brakes onto the stop an escape in flight starts from."""
        return self.flight is not None and self.flight.braking

    def grid_plan(self) -> NDArray[np.float64]:
        """The grid plans followed, joined at each re-plan's join point (m)."""
        return self.grid

    def tick(
        self,
        t: float,
        pose: tuple[float, float, float],
        v: float,
        s_ref: float,
        ref: Reference,
        sim: Any,
    ) -> Swap | None:
        """One control tick (see the module docstring); a :class:`Swap` or None."""
        if self.first_reference is None:
            self.first_reference = ref.points
        evs = self.scenario.events
        for i in self.order:
            ev = evs[i]
            if ev.time > t:
                break
            if i not in self.physical:
                self.physical.add(i)
                self._change_world(ev, sim)
            near = ev.detect_range is None or (
                detection_distance(ev, pose[0], pose[1]) <= ev.detect_range
            )
            if i not in self.detected and near:
                self.detected.add(i)
                self.records[i].detected_s = t
                self.queue.append(self.records[i])
        if self.pinned is not None and self.flight is None:
            dt = 1.0 / self.scenario.controller.control_rate
            swap, done = unpin(self.pinned, self.world, pose, v, dt, s_ref, ref,
                               self.make_reference, self.footprint, self.noise)  # fmt: skip
            self.pinned = None if done else self.pinned
            if swap is not None:
                self.swaps.append((t, swap.full.points))
                self.notes.append(f"t = {t:.2f} s: the robot came to rest at ({pose[0]:.2f}, "
                                  f"{pose[1]:.2f}) m, off the escape's start (it could not stop "
                                  "there): escaping from where it stands")  # fmt: skip
                return swap
        brake = None
        if self.flight is None and self.queue and not self.stopped:
            brake = self._start(t, v, s_ref, ref)
            if brake is not None:
                ref = brake.full
        if self.flight is not None and t >= self.flight.ready_s - 1e-12:
            return self._swap(t, s_ref, ref)
        return brake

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

    def _start(self, t: float, v: float, s_ref: float, ref: Reference) -> Swap | None:
        """Plan for the queued events now; the result takes over after the latency. Returns
        the swap to a stop when the robot escapes (module docstring, 6.)."""
        records, self.queue = self.queue, []
        self.pinned = None  # the new plan supersedes an escape being driven
        latency = self.scenario.replan.latency
        t0 = time.perf_counter()
        for rec in records:
            self.world = apply_event(self.world, self.scenario, rec.event)
        s_join = min(s_ref + max(v, 0.0) * latency, ref.length)
        x, y, heading, _ = ref.pose_at(s_join)
        join_xy = np.array([x, y])
        head = stub_head(self.world, self.scenario, self.footprint, join_xy, heading)
        node, clear = snap_start(self.world, (head[-1, 0], head[-1, 1], heading))
        if clear and len(head) == 1:  # no stub: the new plan turns at the join point, which
            # the robot reaches at speed v; its braking run on from there must be clear too
            ctrl = self.scenario.controller
            run = max(v, 0.0) ** 2 / (2.0 * ctrl.decel)
            clear = run <= 1e-9 or straight_ok(self.world, 0.0, join_xy, heading, run, disc=False)
        brake = None
        if not clear:  # inside a safety zone, boxed in or sliding into one: stop now, way out
            stop = brake_reference(self.scenario, ref, s_ref, v, self.world.problem.threats)
            brake = Swap(stop, *tail(stop, s_ref))
            self.swaps.append((t, stop.points))
            s_join = stop.length
            x, y, heading, _ = stop.pose_at(s_join)
            join_xy = np.array([x, y])
            head = join_xy[None, :]
            node = escape_node(self.world, (x, y, heading), footprint=self.footprint)
        last = records[-1]
        if self.pheromone is not None:
            p = self.world.problem
            last.pheromone_before = (
                self.pheromone.tau.sum(axis=1).reshape(p.ny, p.nx).astype(np.float32)
            )
        f = _InFlight(t + latency, records, s_join, join_xy, None, braking=brake is not None)
        self.flight = f
        if node < 0:
            last.compute_s = time.perf_counter() - t0
            f.reason = f"no usable node near the robot at ({x:.2f}, {y:.2f}) m"
            if brake is not None:
                f.reason = (
                    f"no way out for the robot stopping at ({x:.2f}, {y:.2f}) m: no usable node "
                    "nearby is reached along a straight leading away from the safety zone "
                    "without crossing a blocked cell or another safety zone"
                )
            return brake
        graph = with_start(self.world, node)
        cfg, stall = self.scenario.planner, self.scenario.replan.stall_iterations
        rng_warm, rng_cold = self.rng_pair()
        warm = None
        if self.scenario.replan.warm_start and self.pheromone is not None:
            warm = map_pheromone(self.pheromone, graph)
        t_update = time.perf_counter() - t0
        if graph.start == graph.goal:
            res = None
        else:
            res = plan(graph.problem, cfg, rng_warm, graph=graph, warm=warm, stall=stall)
        t1 = time.perf_counter()
        if res is not None and not res.solved:
            last.compute_s = t_update + res.time_s
            last.plan, last.iterations = res, res.best_iteration
            f.reason = f"no path remains to the goal: {res.message}"
            return brake
        nodes_xy = graph.problem.node_xy([node]).reshape(-1, 2) if res is None else res.waypoints
        new_ref = self.make_reference(graph, head, nodes_xy, heading)
        polyline = np.vstack([head, nodes_xy])
        last.smooth_s = time.perf_counter() - t1
        last.compute_s = t_update + (0.0 if res is None else res.time_s) + last.smooth_s
        if new_ref is None:
            last.plan, last.iterations = res, 0 if res is None else res.best_iteration
            f.reason = NOT_DRIVABLE
            return brake
        f.nodes_xy, f.new_ref, f.graph = polyline, new_ref, graph
        if res is not None:
            cold = plan(graph.problem, cfg, rng_cold, graph=graph, stall=stall)
            last.plan, last.iterations, last.plan_graph = res, res.best_iteration, graph
            last.cost, last.optimal_cost, last.gap = res.cost, res.optimal_cost, res.gap
            last.cold_gap = cold.gap if cold.solved else math.inf
            last.cold_plan = cold
            self.pheromone = res.final_pheromone
        if last.compute_s > latency:
            self.warnings.append(
                f"event {last.index} ({last.event.kind} at t = {last.event.time:g} s): re-plan "
                f"took {1000 * last.compute_s:.1f} ms, more than replan.latency = "
                f"{1000 * latency:.0f} ms charged in the simulation"
            )
        if brake is not None:
            nx_, ny_ = graph.problem.node_xy(node)
            last.escape = (
                f"escape: braked at once to a stop at ({x:.2f}, {y:.2f}) m, then a turn in place "
                f"and a straight leading away from the change to node ({nx_:g}, {ny_:g}), "
                "re-planned from there"
            )
            self.notes.append(f"event {last.index} ({last.event.kind} at t = "
                              f"{last.event.time:g} s): {last.escape}")  # fmt: skip
        return brake

    def _swap(self, t: float, s_ref: float, ref: Reference) -> Swap:
        f = self.flight
        assert f is not None
        self.flight = None
        for rec in f.records:
            rec.swap_s = t
        if f.new_ref is None:
            last = f.records[-1]
            what = (f"event {last.index} ({last.event.kind} at t = {last.event.time:g} s): "
                    f"{f.reason}")  # fmt: skip
            if f.braking:  # already braking onto the stop point
                full, self.reason = ref, f"{what}; braked at once: stopped there"
            else:
                full, self.reason = stop_reference(self.scenario, f.records, self.block_boxes,
                                                   what, s_ref, ref)  # fmt: skip
            self.stopped = True
        else:
            full = ref.splice(f.s_join, f.new_ref) if f.s_join > 0.0 else f.new_ref
            d = point_segment_distance(f.join_xy, self.grid[:-1], self.grid[1:])
            i = int(np.argmin(d)) if len(d) else 0
            self.grid = np.vstack([self.grid[: i + 1], f.nodes_xy])
            if f.braking and f.graph is not None:
                self.pinned = Pinned(f.s_join, f.join_xy, f.graph, f.nodes_xy[1:])
        part, offset = tail(full, s_ref)
        f.records[-1].remaining_m = full.length - s_ref
        self.swaps.append((t, full.points))
        return Swap(full, part, offset)

    # -- after the run -----------------------------------------------------------------------

    def finish(
        self, t: NDArray[np.float64], xy: NDArray[np.float64], informed: list[float]
    ) -> None:
        """Fill the clearance and extra-distance figures from the driven trajectory
        (:func:`scenarios.loop.event_record.fill_outcomes`)."""
        fill_outcomes(self.records, self.scenario.map, self.block_boxes, t, xy, informed,
                      self.stopped)  # fmt: skip
