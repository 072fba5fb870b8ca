"""The three colonies on the planning graph: ``paper``, ``ant-system`` and ``aco-gf``.

All three share the compiled loop of :mod:`planner.colony.kernel`; they differ in the static
edge weight ``hw = heuristic^beta x guidance^gamma`` of each candidate edge ``i -> j`` and in
the pheromone rules:

``paper`` (Eq. 6-8 as written)
    ``eta_j = 1 / eps_j`` (Eq. 5), ``delta_j = 1 / d_jD``, exponents ``beta``/``gamma``; tabu
    list; an ant next to the goal steps onto it (``delta -> inf``); an ant in a dead end or
    past ``max_nodes`` is abandoned; ``tau(0) = tau0``; only the iteration-best ant deposits
    ``Q / L_best``; ``tau <- rho tau + (1 - rho) dtau`` with ``rho`` as written (kept
    fraction); ``tau`` clipped to ``[tau_min, tau_max]``.
``ant-system`` (the classical baseline)
    ``eta_j = 1 / eps_j``, no guidance; every arriving ant deposits ``Q / L_k``;
    ``tau <- rho tau + sum_k dtau_k``; no bounds.
``aco-gf`` (the product; keys ``gf_*`` of :class:`~planner.config.PlannerConfig`)
    ``eta = 1 / c_e`` (edge cost of Eq. 1) and a scale-free progress guidance
    ``exp(gf_gamma cos theta)`` along the obstacle-aware distance field of
    :mod:`planner.colony.guidance` (straight-line where the goal is in sight; threats and the weight
    ignored; built once per graph and cached with the weight tables); backtracking out of dead
    ends with a hop/length lookahead;
    MAX-MIN bounds ``tau_max = q / best``, ``tau_min = gf_tau_ratio tau_max``; kept fraction
    ``gf_rho``; the iteration-best path is improved by a local search before it deposits
    (shortcuts, one-node re-routes, then re-routing of windows of ``WINDOW`` path nodes over
    the nodes the ants have walked); a share ``gf_explore_fraction`` of each iteration's ants
    walk with the weaker guidance exponent ``gf_explore_gamma``, so that other corridors are
    walked and available to that re-routing.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import get_type_hints

import numpy as np
from numpy.typing import NDArray

from antpath.planner.colony import kernel as ck
from antpath.planner.colony.kernel_args import (
    F_BEST,
    I_ARRIVALS,
    I_BEST_IT,
    I_BEST_N,
    I_NIMP,
    I_STAMP,
    I_STEPS,
    ColonyGraph,
    ColonyRules,
    ColonyState,
    Workspace,
)
from antpath.planner.colony.polish import final_pass
from antpath.planner.colony.prepare import colony_graph, colony_state, workspace
from antpath.planner.colony.warm_start import final_pheromone, stalled, steps_stall
from antpath.planner.config import PlannerConfig
from antpath.planner.graph.build import Graph
from antpath.planner.result import History, Pheromone, PheromoneSnapshots

#: Path nodes per window of the ``aco-gf`` window re-routing (see ``docs/planner.md``).
WINDOW = 64


@dataclass(frozen=True, eq=False)
class ColonyOutcome:
    """Raw outcome of a colony: best node sequence (empty if none arrived) and its record.

    ``time_s`` is the whole call (weights, buffers, kernel, this outcome; ``final``'s table is
    built when first read); ``kernel_s`` the compiled loop.
    ``improvements`` lists ``(iteration, nodes)`` each time the best path improved (the last
    one is ``nodes``). ``walked_fraction`` is the share of usable nodes any ant of the run
    stepped on: the subgraph the window re-routing may search; ``window_searches`` counts the
    window re-routes run and ``window_expanded`` the nodes they expanded; ``window_reused``
    the re-routes skipped by the memo of :mod:`planner.colony.window_reroute` (not in
    ``window_searches``).
    """

    nodes: NDArray[np.int64]
    edge_cost: float
    history: History
    arrival_rate: float
    best_iteration: int
    time_s: float
    kernel_s: float
    ant_steps: int
    walked_fraction: float
    window_searches: int
    window_expanded: int
    window_improved: int
    window_reused: int
    pheromone: PheromoneSnapshots | None
    improvements: list[tuple[int, NDArray[np.int64]]]
    final: Pheromone | None = None


def explorers(config: PlannerConfig) -> int:
    """Ants per iteration that walk with ``gf_explore_gamma`` (``aco-gf``; 0 otherwise)."""
    if config.algorithm != "aco-gf" or config.gf_explore_fraction <= 0.0:
        return 0
    return min(config.ants, max(1, round(config.gf_explore_fraction * config.ants)))


def colony_rules(config: PlannerConfig, seed: int) -> ColonyRules:
    """The pheromone and walking rules of ``config.algorithm``, each of its declared type.

    Parameters
    ----------
    config : PlannerConfig
        The colony's parameters.
    seed : int
        The run's 63-bit seed.

    Returns
    -------
    ColonyRules
        Floats, ints and bools as :class:`~planner.colony.kernel_args.ColonyRules` declares
        them (a ``1`` given for a float is ``1.0``), so the kernel compiles once.
    """
    c = config
    common = dict(alpha=c.alpha, q=c.q, ants=c.ants, seed=seed, max_nodes=c.max_nodes,
                  max_length=c.max_length, explorers=explorers(c))  # fmt: skip
    off = dict(backtrack=False, lookahead=False, local_search=False, mmas=False, tau_ratio=1.0,
               window=0)  # fmt: skip
    if c.algorithm == "paper":
        rules = ColonyRules(
            rho=c.rho, dep_coef=1.0 - c.rho, deposit_all=False, goal_greedy=True, tau0=c.tau0,
            tau_min=c.tau_min, tau_max=c.tau_max, **off, **common,
        )  # fmt: skip
    elif c.algorithm == "ant-system":
        rules = ColonyRules(
            rho=c.rho, dep_coef=1.0, deposit_all=True, goal_greedy=False, tau0=c.tau0,
            tau_min=0.0, tau_max=np.inf, **off, **common,
        )  # fmt: skip
    elif c.algorithm == "aco-gf":
        rules = ColonyRules(
            rho=c.gf_rho, dep_coef=1.0 - c.gf_rho, deposit_all=False,
            backtrack=c.gf_dead_end == "backtrack", lookahead=c.gf_lookahead, goal_greedy=True,
            local_search=c.gf_local_search, mmas=True, tau_ratio=c.gf_tau_ratio, tau0=1.0,
            tau_min=0.0, tau_max=np.inf, window=WINDOW if c.gf_local_search else 0, **common,
        )  # fmt: skip
    else:
        raise ValueError(f"{config.algorithm!r} is not a colony")
    return ColonyRules(*(t(v) for t, v in zip(_rule_types(), rules, strict=True)))


@functools.cache
def _rule_types() -> tuple[type, ...]:
    """The declared type (float, int or bool) of each field of ``ColonyRules``."""
    return tuple(get_type_hints(ColonyRules).values())


@dataclass
class _Colony:
    """One run's kernel arguments, its path room and the iterations run so far."""

    graph: ColonyGraph
    rules: ColonyRules
    state: ColonyState
    work: Workspace
    cap: int
    done: int = 0
    kernel_s: float = 0.0


@dataclass
class _Stops:
    """Where the kernel stops between iterations: at the points of each grid in use.

    Snapshots or progress (outputs) and each stall rule's checks. A stall is checked on its
    own grid only, so where a run stops does not depend on its snapshots or progress bar.
    """

    iterations: int
    out_every: int
    stall: int
    stall_every: int
    stall_steps: int
    steps_every: int

    @classmethod
    def of(cls, config: PlannerConfig, snapshot_every: int, progress: bool, stall: int) -> _Stops:
        """The grids of a run of ``config`` (see :func:`run_colony`)."""
        iters = config.iterations
        if snapshot_every > 0:
            out_every = snapshot_every
        else:
            out_every = max(1, -(-iters // 20)) if progress else 0
        # gf_stall_steps: the first iteration measures the walk, then a quarter of the stall
        stall_steps = config.gf_stall_steps if config.algorithm == "aco-gf" else 0
        return cls(iters, out_every, stall, max(1, stall // 4) if stall > 0 else 0,
                   stall_steps, 1 if stall_steps > 0 else 0)  # fmt: skip

    def next(self, done: int) -> int:
        """The next grid point after ``done`` iterations (or the last iteration)."""
        grids = (self.out_every, self.stall_every, self.steps_every)
        return min([self.iterations] + [(done // e + 1) * e for e in grids if e])

    def stalled(self, best_cost: NDArray[np.float64], done: int, steps: int) -> bool:
        """Whether a stall rule stops the run after ``done`` iterations and ``steps`` ant
        steps (the step rule first; it sets its next check from the step rate)."""
        if self.steps_every and done % self.steps_every == 0:
            by_steps = steps_stall(self.stall_steps, steps, done)
            self.steps_every = max(1, by_steps // 4)
            if stalled(best_cost, done, by_steps):
                return True
        every = self.stall_every
        return bool(every and done % every == 0 and stalled(best_cost, done, self.stall))


@dataclass
class _Snapshots:
    """Per-node pheromone after every ``every``-th iteration (0: none kept)."""

    graph: Graph
    every: int
    iterations: list[int] = field(default_factory=list)
    values: list[NDArray[np.float32]] = field(default_factory=list)

    def take(self, run: _Colony) -> None:
        """Keep the pheromone of ``run`` when its iteration is on the grid."""
        if self.every > 0 and run.done % self.every == 0:
            s = run.state
            tau = final_pheromone(self.graph, s.pheromone, s.deposited, s.floats).tau
            p = self.graph.problem
            self.iterations.append(run.done)
            self.values.append(tau.sum(axis=1).reshape(p.ny, p.nx).astype(np.float32))

    def result(self) -> PheromoneSnapshots | None:
        """The snapshots kept, or None when none were asked for."""
        if self.every <= 0:
            return None
        p = self.graph.problem
        values = np.stack(self.values) if self.values else np.zeros((0, p.ny, p.nx), np.float32)
        return PheromoneSnapshots(np.asarray(self.iterations, dtype=np.int64), values)


def _iterate(
    run: _Colony,
    stops: _Stops,
    snapshots: _Snapshots,
    progress: Callable[[int, int], None] | None,
) -> None:
    """Run the kernel from grid point to grid point until the last iteration or a stall."""
    while run.done < stops.iterations:
        # the next grid point (after a full improvement log the kernel stops early: it
        # resumes from there towards the same point)
        upto = stops.next(run.done)
        tk = time.perf_counter()
        reached = ck.run_iterations(run.graph, run.rules, run.state, run.work, run.done, upto)
        run.kernel_s += time.perf_counter() - tk
        if reached < upto:  # the improvement log is full
            nodes = run.state.improvement_nodes
            grown = np.concatenate([nodes, np.empty(len(nodes) + run.cap, np.int64)])
            run.state = run.state._replace(improvement_nodes=grown)
        run.done = reached
        if run.done < upto:
            continue
        if stops.stalled(run.state.best_cost, run.done, int(run.state.ints[I_STEPS])):
            break
        snapshots.take(run)
        if progress is not None:
            progress(run.done, stops.iterations)


def _improvements(state: ColonyState) -> list[tuple[int, NDArray[np.int64]]]:
    """``(iteration, nodes)`` of each improvement of the best path, from the kernel's log."""
    log = state.improvement_log[: state.ints[I_NIMP]]
    return [(int(it), state.improvement_nodes[at : at + k].copy()) for it, at, k in log]


def _polish(
    run: _Colony,
    graph: Graph,
    config: PlannerConfig,
    improvements: list[tuple[int, NDArray[np.int64]]],
) -> None:
    """The last, wide re-routing pass (:mod:`planner.colony.polish`), when ``aco-gf``
    re-routes and found a path; a cheaper path counts as found in the last iteration."""
    istate, fstate, best = run.state.ints, run.state.floats, run.state.best_path
    if run.rules.window <= 0 or config.gf_final_window <= 0 or istate[I_BEST_N] <= 0:
        return
    istate[I_STAMP] += 1
    g, shape = run.graph, (graph.problem.nx, graph.problem.ny)
    m, c = final_pass(best, int(istate[I_BEST_N]),
                      (g.edge_cost, g.edge_length, g.neighbours, shape[0], g.step_cost_bound,
                       g.edge_bits), run.state.walked, run.work.on_path, int(istate[I_STAMP]),
                      run.cap - 1, float(config.max_length), run.work.reroute, shape,
                      config.gf_final_window)  # fmt: skip
    if c < fstate[F_BEST]:
        istate[I_BEST_N], fstate[F_BEST], istate[I_BEST_IT] = m, c, run.done
        run.state.best_cost[run.done - 1] = c
        improvements.append((run.done, best[:m].copy()))


def _outcome(
    run: _Colony,
    graph: Graph,
    improvements: list[tuple[int, NDArray[np.int64]]],
    pheromone: PheromoneSnapshots | None,
    t0: float,
) -> ColonyOutcome:
    """The run's outcome from its final state (``t0``: when the call started)."""
    state, done, ints, stats = run.state, run.done, run.state.ints, run.work.reroute.stats
    walked = float(state.walked.sum()) / max(int(graph.usable.sum()), 1)
    final = final_pheromone(graph, state.pheromone, state.deposited, state.floats)  # lazy
    elapsed = time.perf_counter() - t0  # the whole call
    return ColonyOutcome(
        nodes=state.best_path[: ints[I_BEST_N]].copy(),
        edge_cost=float(state.floats[F_BEST]),
        history=History(
            state.best_cost[:done], state.iteration_cost[:done], state.arrival_rate[:done]
        ),
        arrival_rate=float(ints[I_ARRIVALS]) / (run.rules.ants * max(done, 1)),
        best_iteration=int(ints[I_BEST_IT]),
        time_s=elapsed,
        kernel_s=run.kernel_s,
        ant_steps=int(ints[I_STEPS]),
        walked_fraction=walked,
        window_searches=int(stats[0]),
        window_expanded=int(stats[1]),
        window_improved=int(stats[2]),
        window_reused=int(stats[3]),
        pheromone=pheromone,
        improvements=improvements,
        final=final,
    )


def run_colony(
    graph: Graph,
    config: PlannerConfig,
    rng: np.random.Generator,
    *,
    snapshot_every: int = 0,
    progress: Callable[[int, int], None] | None = None,
    warm: Pheromone | None = None,
    stall: int = 0,
) -> ColonyOutcome:
    """Run the colony named by ``config.algorithm`` on ``graph``.

    Parameters
    ----------
    graph : Graph
        The usable graph.
    config : PlannerConfig
        Colony parameters; ``config.algorithm`` is ``"paper"``, ``"ant-system"`` or
        ``"aco-gf"``.
    rng : numpy.random.Generator
        Source of the run's single 63-bit seed (one draw).
    snapshot_every : int
        Record per-node pheromone after every k-th iteration (0 = never).
    progress : callable, optional
        ``progress(done, total)`` called between chunks of iterations.
    warm : Pheromone, optional
        Start from this pheromone (already mapped onto ``graph``, see
        :func:`planner.replan.map_pheromone`) and its bounds instead of ``tau0``; with MAX-MIN
        bounds (``aco-gf``) it is rescaled to the new ``tau_max`` at the first improvement.
    stall : int
        Stop when the best path is less than ``planner.colony.warm_start.STALL_RTOL`` cheaper than
        ``stall`` iterations earlier (checked every ``stall // 4`` iterations; 0: run all
        ``config.iterations``). Before the first arrival the colony runs on. The history then
        covers the iterations run. ``aco-gf`` also stops after ``config.gf_stall_steps`` ant
        steps without improvement (:func:`planner.colony.warm_start.steps_stall`: checked after the
        first iteration, which the step rate is read from, then every quarter of that
        stall), whichever stall comes first. Each rule is checked on its own iterations
        only, so the iteration a run stops at does not depend on ``snapshot_every`` or
        ``progress``.

    Returns
    -------
    ColonyOutcome
    """
    t0 = time.perf_counter()
    rules = colony_rules(config, int(rng.integers(0, 2**63 - 1)))
    cap = (config.max_nodes if config.max_nodes > 0 else graph.n) + 1
    run = _Colony(
        colony_graph(graph, config, rules.explorers),
        rules,
        colony_state(graph.n, config.iterations, cap, rules, warm),
        workspace(graph, rules, cap),
        cap,
    )
    snapshots = _Snapshots(graph, snapshot_every)
    stops = _Stops.of(config, snapshot_every, progress is not None, stall)
    _iterate(run, stops, snapshots, progress)
    improvements = _improvements(run.state)
    _polish(run, graph, config, improvements)
    return _outcome(run, graph, improvements, snapshots.result(), t0)
