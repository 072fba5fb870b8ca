"""The composition root: scenario -> planner (+ smoothing) -> closed loop -> metrics.

The runner plans with the scenario's seed, smooths the plan and hands the reference to
:func:`scenarios.loop.closed_loop.drive`, whose :class:`~scenarios.loop.closed_loop.ClosedLoop`
is the one place that builds the controller and the simulator; each library package stays
ignorant of the others' internals (the planner knows nothing of pymunk or rerun, the
controller sees robot states, not bodies).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath import planner
from antpath.planner import Graph, PlanResult, Reference, Smoothed, SmoothingConfig, smooth
from antpath.planner.smoothing.drivable import undrivable
from antpath.planner.smoothing.reference import wrap
from antpath.scenarios.config.budget import MAX_SNAPSHOTS, check_budget
from antpath.scenarios.config.events import EventConfig
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop import narrow_turns
from antpath.scenarios.loop.run_result import RunResult
from antpath.scenarios.loop.scenario_graph import build_scenario_graph

ProgressFn = Callable[[float, float], None]

#: Clearance kept beyond the robot's footprint (half its diagonal) by the smoothed path, m:
#: room for the tracking error.
FOOTPRINT_MARGIN = 0.05


def rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The run's two independent generators (planner, simulation) from the scenario seed."""
    plan_seq, sim_seq = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(plan_seq), np.random.default_rng(sim_seq)


def replan_rngs(seed: int) -> Callable[[], tuple[np.random.Generator, np.random.Generator]]:
    """The re-planner's generators: each call gives two generators seeded alike (a warm and a
    cold run of one re-plan), the seeds drawn from a third stream of the scenario seed (the
    first two, of :func:`rngs`, are unchanged by it)."""
    source = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[2])

    def pair() -> tuple[np.random.Generator, np.random.Generator]:
        s = int(source.integers(0, 2**63 - 1))
        return np.random.default_rng(s), np.random.default_rng(s)

    return pair


def snapshot_interval(iterations: int, most: int = MAX_SNAPSHOTS) -> int:
    """Every how many iterations to keep a pheromone snapshot so at most ``most`` are kept."""
    return max(1, -(-iterations // most))


def load_kernels(scenario: Scenario, snapshots: bool = True, drive: bool = False) -> float:
    """Load (or, on a version's first use, compile) the kernels this scenario's plan calls.

    :func:`plan_scenario` calls it before planning, so a plan's ``time_s`` never includes
    numba's compile or cache load; call it first yourself to learn how long that took.

    Parameters
    ----------
    scenario : Scenario
        Its ``planner`` table selects the kernels.
    snapshots : bool
        Also those of a plan keeping pheromone snapshots (for a recording).
    drive : bool
        On a first use (the colony's kernels compiling in a second process, see
        :mod:`antpath._compile_jobs`), also compile the closed loop's kernels meanwhile (a
        drive along three waypoints); otherwise the drive loads them when it starts.

    Returns
    -------
    float
        Seconds spent now (0.0 when this process has already loaded them).
    """
    from antpath.planner.warmup import load_kernels as load
    from antpath.scenarios.loop.warmup import warm_up_drive

    meanwhile = (lambda: warm_up_drive(scenario)) if drive else None
    return load(scenario.planner, snapshots, meanwhile=meanwhile)


def plan_scenario(
    scenario: Scenario,
    *,
    graph: Graph | None = None,
    snapshots: bool = False,
    progress: ProgressFn | None = None,
) -> tuple[Graph, PlanResult]:
    """Plan a scenario with its own seed.

    Parameters
    ----------
    scenario : Scenario
        A validated scenario.
    graph : Graph, optional
        A graph already built for this scenario.
    snapshots : bool
        Keep pheromone snapshots (at most :data:`MAX_SNAPSHOTS`) for a recording.
    progress : callable, optional
        ``progress(done_iterations, total)``.

    Returns
    -------
    graph : Graph
    plan : PlanResult
    """
    check_budget(scenario, snapshots=snapshots)
    load_kernels(scenario, snapshots)
    graph = graph if graph is not None else build_scenario_graph(scenario)
    plan_rng, _ = rngs(scenario.seed)
    every = snapshot_interval(scenario.planner.iterations) if snapshots else 0

    def plan_on(g: Graph, rng: np.random.Generator) -> PlanResult:
        return planner.plan(g.problem, scenario.planner, rng, graph=g, snapshot_every=every,
                            progress=progress)  # fmt: skip

    result = plan_on(graph, plan_rng)
    smooth_corners = scenario.controller.corners == "smooth"  # stop-turn drives the grid plan
    if smooth_corners and narrow_turns.wanted(graph, result):  # no path by the body's rules
        return narrow_turns.plan_with_narrow_turns(
            graph, result, lambda g: plan_on(g, rngs(scenario.seed)[0]), smoothing_config(scenario)
        )
    return graph, result


def smoothing_config(scenario: Scenario) -> SmoothingConfig:
    """Smoothing for a scenario's robot: its turn radius and footprint (+ a margin)."""
    r = scenario.robot
    return SmoothingConfig(
        min_turn_radius=scenario.controller.min_turn_radius,
        footprint_radius=0.5 * math.hypot(r.length, r.width) + FOOTPRINT_MARGIN,
    )


def smooth_plan(scenario: Scenario, graph: Graph, plan: PlanResult) -> Smoothed | None:
    """The smoothed plan (None without a path); the budget is checked with its length first."""
    if not plan.solved:
        return None
    check_budget(scenario, path_length=plan.length)
    return smooth(graph, plan.waypoints, smoothing_config(scenario))


def reference_for(scenario: Scenario, plan: PlanResult, smoothed: Smoothed | None) -> Reference:
    """What the controller follows: the smoothed reference, or the plan with stop-turn."""
    if scenario.controller.corners == "smooth" and smoothed is not None:
        return smoothed.reference
    return Reference.from_polyline(plan.waypoints)


def replan_reference(
    scenario: Scenario,
    graph: Graph,
    head: NDArray[np.float64],
    nodes: NDArray[np.float64],
    heading: float,
) -> Reference | None:
    """What the controller follows after a re-plan; None when the graph lets the body turn
    inside narrow passages (the scenario's first plan needed that) and the smoothed reference
    does not keep the body clear (:func:`planner.smoothing.drivable.undrivable`): the robot
    cannot drive that plan, as if there were none.

    Parameters
    ----------
    scenario : Scenario
    graph : Graph
        The updated graph the re-plan was made on.
    head : numpy.ndarray, shape (1 or 2, 2)
        The join point and, optionally, the end of a straight stub along the robot's heading
        (m), from which the new plan starts; the stub is kept as it is, so that the
        reference leaves the join along that heading.
    nodes : numpy.ndarray, shape (N, 2)
        The new plan's grid waypoints from the node snapped to the stub's end (m).
    heading : float
        The robot's heading at the join (rad); a reference leaving the join in another
        direction starts with a turn in place.

    Returns
    -------
    Reference or None
        Smoothed (the plan shortcut from the stub's end, then the stub and that polyline with
        its corners rounded), or with ``corners = "stop-turn"`` the polyline with stop-turn
        corners; None on a guide graph when the smoothed one does not keep the body clear.
    """
    polyline = np.vstack([head, nodes])
    if scenario.controller.corners == "smooth":
        cfg = smoothing_config(scenario)
        # shortcut from the stub's end over the plan, then round every corner (the stub kept)
        w = smooth(graph, polyline[len(head) - 1 :], cfg).waypoints
        pts = np.vstack([head[:-1], w])
        rounded = replace(cfg, shortcut=False)
        sm = smooth(graph, pts, rounded, start_heading=heading)
        fp = graph.problem.footprint
        if fp is not None and fp.narrow_turns and undrivable(graph, sm):
            return None
        return sm.reference
    r = Reference.from_polyline(polyline, stop_angle=scenario.controller.corner_angle)
    if abs(float(wrap(r.heading[0] - heading))) <= 1e-6:
        return r
    hs = np.array(r.heading)
    hs[0] = heading  # the heading of arrival at the join; a turn in place onto the path
    return Reference(r.x, r.y, hs, r.curvature, r.s, np.append(0, r.stops))


def run_scenario(
    scenario: Scenario,
    *,
    simulate: bool = True,
    snapshots: bool = True,
    graph: Graph | None = None,
    plan_progress: ProgressFn | None = None,
    drive_progress: ProgressFn | None = None,
) -> RunResult:
    """Plan and (when a path exists) drive the robot along it, headless.

    The budget is checked before planning (the smoothing and the drive estimated from the
    straight start-goal distance) and again before smoothing, from the planned path's length.
    """
    check_budget(scenario, snapshots=snapshots, simulate=simulate)
    graph, result = plan_scenario(
        scenario, graph=graph, snapshots=snapshots, progress=plan_progress
    )
    if simulate and result.solved:  # before smoothing, which checks without the drive
        check_budget(scenario, snapshots=snapshots, simulate=True, path_length=result.length)
    smoothed = smooth_plan(scenario, graph, result)
    drive = sup = None
    if simulate and result.solved:
        if scenario.events:
            from antpath.scenarios.loop.online import Replanner

            def make(g: Graph, hd: NDArray, w: NDArray, h: float) -> Reference | None:
                return replan_reference(scenario, g, hd, w, h)

            sup = Replanner(scenario, graph, result, replan_rngs(scenario.seed), make)
        drive = drive_plan(scenario, result, smoothed, progress=drive_progress, supervisor=sup)
        if sup is not None:
            traj = drive.trajectory
            sup.finish(traj.t, np.column_stack([traj.x, traj.y]), informed_lengths(scenario, graph))
            sup.warnings += never_fired(scenario.events, drive.time_limit_s)
    return RunResult(scenario=scenario, graph=graph, plan=result, drive=drive, smoothed=smoothed,
                     replanner=sup)  # fmt: skip


def never_fired(events: tuple[EventConfig, ...], limit_s: float) -> list[str]:
    """A warning line for each event timed after the drive's time limit ``limit_s`` (s)."""
    return [
        f"events[{i}].time = {ev.time:g} s is after the run's time limit of {limit_s:.1f} s "
        "(controller.time_limit_factor): the event never fired"
        for i, ev in enumerate(events)
        if ev.time > limit_s
    ]


def drive_plan(
    scenario: Scenario,
    plan: PlanResult,
    smoothed: Smoothed | None,
    progress: ProgressFn | None = None,
    supervisor: Any = None,
) -> Any:
    """Drive the robot along a solved plan (smoothed or stop-turn) with the simulation seed.

    ``supervisor`` (a :class:`scenarios.loop.online.Replanner`) changes the world and the
    reference while the robot drives.
    """
    from antpath.scenarios.loop.closed_loop import drive as drive_fn

    _, sim_rng = rngs(scenario.seed)
    ref = reference_for(scenario, plan, smoothed)
    return drive_fn(
        scenario, ref, sim_rng, progress=progress, plan=plan.waypoints, supervisor=supervisor
    )


def informed_lengths(scenario: Scenario, graph: Graph) -> list[float]:
    """Per event, the length (m) of the reference the robot would have driven had it known
    every event up to that one from the start: the same planner, budget and seed, smoothed
    like the run's own plan (``nan`` without a path).

    Parameters
    ----------
    scenario : Scenario
        A scenario with ``[[events]]``.
    graph : Graph
        Its initial graph.
    """
    from antpath.scenarios.loop.world import apply_event

    order = sorted(range(len(scenario.events)), key=lambda i: scenario.events[i].time)
    lengths: dict[int, float] = {}
    g = graph
    for i in order:
        g = apply_event(g, scenario, scenario.events[i])
        res = planner.plan(g.problem, scenario.planner, rngs(scenario.seed)[0], graph=g)
        lengths[i] = math.nan
        if res.solved and g.usable[g.start]:
            lengths[i] = reference_for(scenario, res, smooth_plan(scenario, g, res)).length
    return [lengths[i] for i in range(len(scenario.events))]
