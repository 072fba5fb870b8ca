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

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath.planner.colony import kernel as ck
from antpath.planner.colony import window_reroute as reroute
from antpath.planner.colony.guidance import per_graph
from antpath.planner.colony.polish import final_pass
from antpath.planner.colony.warm_start import final_pheromone, initial_state, stalled, steps_stall
from antpath.planner.colony.weights import weight_tables
from antpath.planner.config import PlannerConfig
from antpath.planner.graph.build import Graph
from antpath.planner.graph.grid_steps import edge_bits
from antpath.planner.result import History, Pheromone, PheromoneSnapshots

#: Path nodes per window of the ``aco-gf`` window re-routing (see ``docs/planner.md``).
WINDOW = 64


@dataclass(frozen=True)
class ColonyRules:
    """Switches and constants of one colony run (see ``colony.kernel.run_iterations``)."""

    alpha: float
    rho: float
    q: float
    dep_coef: float
    deposit_all: bool
    backtrack: bool
    lookahead: bool
    goal_greedy: bool
    local_search: bool
    mmas: bool
    tau_ratio: float
    tau0: float
    tau_min: float
    tau_max: float
    window: int = 0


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


def edge_mask(graph: Graph) -> NDArray[np.uint8]:
    """Bit ``k`` of entry ``v`` set when edge ``k`` of node ``v`` is usable, shape (n,)."""
    return edge_bits(graph.nbr)


def explorers(config: PlannerConfig) -> int:
    """Ants per iteration that walk with ``gf_explore_gamma`` (``aco-gf``; 0 otherwise)."""
    if config.algorithm != "aco-gf" or config.gf_explore_fraction <= 0.0:
        return 0
    return min(config.ants, max(1, round(config.gf_explore_fraction * config.ants)))


def colony_rules(config: PlannerConfig) -> ColonyRules:
    """The pheromone and walking rules of ``config.algorithm``."""
    c = config
    off = dict(backtrack=False, lookahead=False, local_search=False, mmas=False, tau_ratio=1.0)
    if c.algorithm == "paper":
        return ColonyRules(
            alpha=c.alpha, rho=c.rho, q=c.q, dep_coef=1.0 - c.rho, deposit_all=False,
            goal_greedy=True, tau0=c.tau0, tau_min=c.tau_min, tau_max=c.tau_max, **off,
        )  # fmt: skip
    if c.algorithm == "ant-system":
        return ColonyRules(
            alpha=c.alpha, rho=c.rho, q=c.q, dep_coef=1.0, deposit_all=True,
            goal_greedy=False, tau0=c.tau0, tau_min=0.0, tau_max=np.inf, **off,
        )  # fmt: skip
    if c.algorithm == "aco-gf":
        return ColonyRules(
            alpha=c.alpha, rho=c.gf_rho, q=c.q, dep_coef=1.0 - c.gf_rho, deposit_all=False,
            backtrack=c.gf_dead_end == "backtrack", lookahead=c.gf_lookahead, goal_greedy=True,
            local_search=c.gf_local_search, mmas=True, tau_ratio=c.gf_tau_ratio, tau0=1.0,
            tau_min=0.0, tau_max=np.inf, window=WINDOW if c.gf_local_search else 0,
        )  # fmt: skip
    raise ValueError(f"{config.algorithm!r} is not a colony")


def _snapshot(
    graph: Graph, tau: NDArray[np.float64], dep: NDArray[np.uint8], fstate: NDArray[np.float64]
) -> NDArray:
    per_node = final_pheromone(graph, tau, dep, fstate).tau.sum(axis=1)
    return per_node.reshape(graph.problem.ny, graph.problem.nx).astype(np.float32)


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
    rules = colony_rules(config)
    seed = int(rng.integers(0, 2**63 - 1))
    n_explore = explorers(config)
    hw, hw_explore = weight_tables(graph, config, n_explore)
    n = graph.n
    iters = config.iterations
    cap = (config.max_nodes if config.max_nodes > 0 else n) + 1
    tau, dep, fstate, istate = initial_state(n, rules.tau0, rules.tau_min, rules.tau_max,
                                        rules.mmas, warm)  # fmt: skip
    hist = [np.full(iters, np.inf), np.full(iters, np.inf), np.zeros(iters)]
    ints = [np.zeros(n, np.uint8), np.zeros(n, np.int32)]  # tabu marks, local-search stamps
    bufs = [np.zeros(cap, np.int64) for _ in range(5)]
    path, pdir, ipath, idir, best = bufs
    cumlen = np.zeros(cap)
    m_dep = min(n * 8, config.ants * cap) if rules.deposit_all else 1
    dtau = np.zeros(n * 8 if rules.deposit_all else 1)
    dstamp = np.zeros(n * 8 if rules.deposit_all else 1, np.int64)
    touched = np.zeros(m_dep, np.int64)
    seen = np.zeros(n, np.uint8)
    lab = np.zeros(n if rules.window > 0 else 1, np.int64)
    lcount = np.zeros(1, np.int64)
    dist = np.empty(len(lab))
    par = np.empty(len(lab), np.int64)
    pdk = np.empty(len(lab), np.int64)
    seg = np.empty(cap if rules.window > 0 else 1, np.int64)
    heap = (
        reroute.heap_entries(rules.window, graph.problem.nx, graph.problem.ny)
        if rules.window
        else 1
    )
    hk, hv = np.empty(heap), np.empty(heap, np.int64)
    stats = np.zeros(4, np.int64)
    memo = reroute.new_memo(graph.problem.nx, graph.problem.ny)
    rpath = np.empty(len(seg), np.int64)
    rdir = np.empty(len(seg), np.int64)
    imp_log = np.zeros((iters, 3), np.int64)
    imp_nodes = np.empty(2 * cap, np.int64)  # grown on demand
    # The kernel stops between iterations at the points of each grid in use: snapshots or
    # progress (outputs), and each stall rule's checks. A stall is checked on its own grid
    # only, so where a run stops does not depend on its snapshots or progress bar.
    if snapshot_every > 0:
        out_every = snapshot_every
    else:
        out_every = max(1, -(-iters // 20)) if progress is not None else 0
    stall_every = max(1, stall // 4) if stall > 0 else 0
    # gf_stall_steps: the first iteration measures the walk, then a quarter of the stall
    stall_steps = config.gf_stall_steps if config.algorithm == "aco-gf" else 0
    steps_every = 1 if stall_steps > 0 else 0
    snaps_it: list[int] = []
    snaps: list[NDArray[np.float32]] = []
    nbr = np.ascontiguousarray(graph.nbr)
    emask = per_graph(graph, "emask", lambda: edge_mask(graph))
    cost = np.ascontiguousarray(graph.cost)
    length = np.ascontiguousarray(graph.length)
    lb = (1.0 - graph.problem.weight) * graph.problem.grid * (1.0 - 1e-12)
    ws = (lab, lcount, dist, par, pdk, seg, hk, hv, stats)
    done = 0
    kernel_s = 0.0
    while done < iters:
        # the next grid point (after a full improvement log the kernel stops early: it
        # resumes from there towards the same point)
        upto = min(
            [iters] + [(done // e + 1) * e for e in (out_every, stall_every, steps_every) if e]
        )
        tk = time.perf_counter()
        reached = ck.run_iterations(
            nbr,
            emask,
            cost,
            length,
            hw,
            graph.problem.nx,
            graph.problem.grid,
            graph.start,
            graph.goal,
            config.ants,
            done,
            upto,
            seed,
            float(rules.alpha),
            float(rules.rho),
            float(rules.q),
            float(rules.dep_coef),
            rules.deposit_all,
            rules.backtrack,
            rules.lookahead,
            rules.goal_greedy,
            rules.local_search,
            rules.mmas,
            float(rules.tau_ratio),
            config.max_nodes,
            float(config.max_length),
            tau,
            dep,
            fstate,
            istate,
            best,
            hist[0],
            hist[1],
            hist[2],
            ints[0],
            ints[1],
            path,
            pdir,
            cumlen,
            ipath,
            idir,
            dtau,
            dstamp,
            touched,
            rules.window,
            seen,
            lb,
            ws,
            rpath,
            rdir,
            imp_log,
            imp_nodes,
            hw_explore,
            n_explore,
            memo,
        )
        kernel_s += time.perf_counter() - tk
        if reached < upto:  # the improvement log is full
            imp_nodes = np.concatenate([imp_nodes, np.empty(len(imp_nodes) + cap, np.int64)])
        done = reached
        if done < upto:
            continue
        if steps_every and done % steps_every == 0:
            by_steps = steps_stall(stall_steps, int(istate[ck.I_STEPS]), done)
            steps_every = max(1, by_steps // 4)
            if stalled(hist[0], done, by_steps):
                break
        if stall_every and done % stall_every == 0 and stalled(hist[0], done, stall):
            break
        if snapshot_every > 0 and done % snapshot_every == 0:
            snaps_it.append(done)
            snaps.append(_snapshot(graph, tau, dep, fstate))
        if progress is not None:
            progress(done, iters)
    improvements = [
        (int(it), imp_nodes[at : at + k].copy()) for it, at, k in imp_log[: istate[ck.I_NIMP]]
    ]
    if rules.window > 0 and config.gf_final_window > 0 and istate[ck.I_BEST_N] > 0:
        # the last, wide re-routing pass (planner.colony.polish)
        istate[ck.I_STAMP] += 1
        shape = (graph.problem.nx, graph.problem.ny)
        m, c = final_pass(best, int(istate[ck.I_BEST_N]), (cost, length, nbr, shape[0], lb, emask),
                          seen, ints[1], int(istate[ck.I_STAMP]), cap - 1, float(config.max_length),
                          ws, shape, config.gf_final_window)  # fmt: skip
        if c < fstate[ck.F_BEST]:  # counted as found in the last iteration
            istate[ck.I_BEST_N], fstate[ck.F_BEST], istate[ck.I_BEST_IT] = m, c, done
            hist[0][done - 1] = c
            improvements.append((done, best[:m].copy()))
    nodes = best[: istate[ck.I_BEST_N]].copy()
    pher = None
    if snapshot_every > 0:
        values = (
            np.stack(snaps)
            if snaps
            else np.zeros((0, graph.problem.ny, graph.problem.nx), np.float32)
        )
        pher = PheromoneSnapshots(np.asarray(snaps_it, dtype=np.int64), values)
    walked = float(seen.sum()) / max(int(graph.usable.sum()), 1)
    final = final_pheromone(graph, tau, dep, fstate)  # its table is built when first read
    elapsed = time.perf_counter() - t0  # the whole call
    return ColonyOutcome(
        nodes=nodes,
        edge_cost=float(fstate[ck.F_BEST]),
        history=History(hist[0][:done], hist[1][:done], hist[2][:done]),
        arrival_rate=float(istate[ck.I_ARRIVALS]) / (config.ants * max(done, 1)),
        best_iteration=int(istate[ck.I_BEST_IT]),
        time_s=elapsed,
        kernel_s=kernel_s,
        ant_steps=int(istate[ck.I_STEPS]),
        walked_fraction=walked,
        window_searches=int(stats[0]),
        window_expanded=int(stats[1]),
        window_improved=int(stats[2]),
        window_reused=int(stats[3]),
        pheromone=pher,
        improvements=improvements,
        final=final,
    )
