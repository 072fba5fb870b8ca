"""The composition root: scenario -> planner -> controller + sim -> metrics -> outputs.

This is the only module that wires the packages together; each library package stays
ignorant of the others' internals (the planner knows nothing of pymunk or rerun, the
controller sees robot states, not bodies).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from antpath.planner import ConfigError, Graph, PlanResult, build_graph
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loader import Scenario

from antpath import planner

ProgressFn = Callable[[float, float], None]

#: Most pheromone snapshots a run keeps for its recording.
MAX_SNAPSHOTS = 100


def rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The run's two independent generators (planner, simulation) from the scenario seed."""
    plan_seq, sim_seq = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(plan_seq), np.random.default_rng(sim_seq)


def replan_rng(seed: int) -> np.random.Generator:
    """The re-planner's generator: a third stream of the scenario seed (the first two, of
    :func:`rngs`, are unchanged by it)."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[2])


def snapshot_interval(iterations: int, most: int = MAX_SNAPSHOTS) -> int:
    """Every how many iterations to keep a pheromone snapshot so at most ``most`` are kept."""
    return max(1, -(-iterations // most))


def build_scenario_graph(scenario: Scenario) -> Graph:
    """The planning graph of a scenario, with graph errors named by file and key."""
    problem = scenario.problem()
    try:
        return build_graph(problem, scenario.planner.r_critical)
    except ConfigError as exc:
        raise ScenarioError(str(scenario.source), exc.field, exc.message) from None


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
    graph = graph if graph is not None else build_scenario_graph(scenario)
    plan_rng, _ = rngs(scenario.seed)
    every = snapshot_interval(scenario.planner.iterations) if snapshots else 0
    result = planner.plan(
        graph.problem,
        scenario.planner,
        plan_rng,
        graph=graph,
        snapshot_every=every,
        progress=progress,
    )
    return graph, result


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything one run produced.

    Attributes
    ----------
    scenario : Scenario
    graph : Graph
    plan : PlanResult
    drive : DriveResult or None
        The closed-loop simulation (None when the plan has no path or simulation was off).
    """

    scenario: Scenario
    graph: Graph
    plan: PlanResult
    drive: Any = None
    replanner: Any = None

    @property
    def status(self) -> str:
        """``"reached"``, ``"blocked"`` (a safe stop: no path remained) or ``"timeout"``."""
        if self.replanner is not None and self.replanner.stopped_short:
            return "blocked"
        return (
            "reached" if self.drive is not None and self.drive.metrics.reached_goal else "timeout"
        )

    @property
    def reason(self) -> str:
        """Why the run is ``blocked`` (empty otherwise)."""
        return self.replanner.reason if self.status == "blocked" else ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: scenario identification, plan, tracking figures and events."""
        s = self.scenario
        out: dict[str, Any] = {
            "scenario": {"name": s.name, "seed": s.seed, "source": str(s.source)},
            "plan": self.plan.to_dict(),
        }
        if self.drive is not None:
            out["tracking"] = {
                **self.drive.metrics.to_dict(),
                "status": self.status,
                "reason": self.reason,
            }
        if self.replanner is not None:
            out["events"] = [r.to_dict() for r in self.replanner.records]
            out["replan_warnings"] = list(self.replanner.warnings)
        return out


def run_scenario(
    scenario: Scenario,
    *,
    simulate: bool = True,
    snapshots: bool = True,
    plan_progress: ProgressFn | None = None,
    drive_progress: ProgressFn | None = None,
) -> RunResult:
    """Plan and (when a path exists) drive the robot along it, headless."""
    graph, result = plan_scenario(scenario, snapshots=snapshots, progress=plan_progress)
    drive = sup = None
    if simulate and result.solved:
        from antpath.scenarios.closed_loop import drive as drive_fn

        _, sim_rng = rngs(scenario.seed)
        if scenario.events:
            from antpath.scenarios.online import Replanner

            sup = Replanner(scenario, graph, result, replan_rng(scenario.seed))
        drive = drive_fn(
            scenario, result.waypoints, sim_rng, progress=drive_progress, supervisor=sup
        )
        if sup is not None:
            traj = drive.trajectory
            sup.finish(traj.t, np.column_stack([traj.x, traj.y]), informed_lengths(scenario, graph))
    return RunResult(scenario=scenario, graph=graph, plan=result, drive=drive, replanner=sup)


def informed_lengths(scenario: Scenario, graph: Graph) -> list[float]:
    """Per event, the length (m) of the plan the robot would have driven had it known every
    event up to that one from the start (same planner, budget and seed; ``nan`` without a
    path).

    Parameters
    ----------
    scenario : Scenario
        A scenario with ``[[events]]``.
    graph : Graph
        Its initial graph.
    """
    from antpath.scenarios.online import apply_event

    out: list[float] = []
    order = sorted(range(len(scenario.events)), key=lambda i: scenario.events[i].time)
    lengths: dict[int, float] = {}
    g = graph
    for i in order:
        g = apply_event(g, scenario, scenario.events[i])
        res = planner.plan(g.problem, scenario.planner, rngs(scenario.seed)[0], graph=g)
        lengths[i] = res.length if res.solved else math.nan
    out = [lengths[i] for i in range(len(scenario.events))]
    return out
