"""The kernel arguments of a colony run, prepared from the graph and the configuration.

:func:`colony_graph` is the graph as the ants see it (with the run's edge weights),
:func:`colony_state` the state before the first iteration and :func:`workspace` the buffers
every iteration reuses (:mod:`planner.colony.kernel_args` describes each field).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath.planner.colony.guidance import per_graph
from antpath.planner.colony.kernel_args import ColonyGraph, ColonyRules, ColonyState, Workspace
from antpath.planner.colony.warm_start import initial_state
from antpath.planner.colony.weights import weight_tables
from antpath.planner.colony.window_reroute import new_memo, new_scratch
from antpath.planner.config import PlannerConfig
from antpath.planner.graph.build import Graph
from antpath.planner.graph.grid_steps import edge_bits
from antpath.planner.result import Pheromone


def edge_mask(graph: Graph) -> NDArray[np.uint8]:
    """Bit ``k`` of entry ``v`` set when edge ``k`` of node ``v`` is usable, shape (n,)."""
    return edge_bits(graph.nbr)


def colony_graph(graph: Graph, config: PlannerConfig, explorers: int) -> ColonyGraph:
    """The kernel's view of ``graph``: its edge arrays and the run's static edge weights.

    Parameters
    ----------
    graph : Graph
        The usable graph.
    config : PlannerConfig
        The colony's parameters (the weights' exponents and heuristic).
    explorers : int
        Explorer ants per iteration (``planner.colony.run.explorers``; with none both weight
        tables are the ants').

    Returns
    -------
    ColonyGraph
    """
    hw, hw_explore = weight_tables(graph, config, explorers)
    p = graph.problem
    return ColonyGraph(
        neighbours=np.ascontiguousarray(graph.nbr),
        edge_bits=per_graph(graph, "emask", lambda: edge_mask(graph)),
        edge_cost=np.ascontiguousarray(graph.cost),
        edge_length=np.ascontiguousarray(graph.length),
        weight=hw,
        explore_weight=hw_explore,
        nx=int(p.nx),
        grid=float(p.grid),
        start=int(graph.start),
        goal=int(graph.goal),
        step_cost_bound=float((1.0 - p.weight) * p.grid * (1.0 - 1e-12)),
    )


def colony_state(
    n: int, iterations: int, cap: int, rules: ColonyRules, warm: Pheromone | None
) -> ColonyState:
    """A colony's state before its first iteration: no best path, empty histories.

    Parameters
    ----------
    n : int
        Graph nodes.
    iterations : int
        Iterations of the run (the histories' length).
    cap : int
        Room of a path, nodes (the node limit or ``n``, plus one).
    rules : ColonyRules
        The initial pheromone and its bounds.
    warm : Pheromone or None
        Pheromone to start from (:func:`planner.colony.warm_start.initial_state`).

    Returns
    -------
    ColonyState
    """
    tau, dep, fstate, istate = initial_state(n, rules.tau0, rules.tau_min, rules.tau_max,
                                             rules.mmas, warm)  # fmt: skip
    return ColonyState(
        pheromone=tau,
        deposited=dep,
        floats=fstate,
        ints=istate,
        best_path=np.zeros(cap, np.int64),
        best_cost=np.full(iterations, np.inf),
        iteration_cost=np.full(iterations, np.inf),
        arrival_rate=np.zeros(iterations),
        walked=np.zeros(n, np.uint8),
        improvement_log=np.zeros((iterations, 3), np.int64),
        improvement_nodes=np.empty(2 * cap, np.int64),  # grown on demand
    )


def workspace(graph: Graph, rules: ColonyRules, cap: int) -> Workspace:
    """The buffers of a colony run on ``graph`` (the deposit and re-routing ones one entry
    long when ``rules`` uses none).

    Parameters
    ----------
    graph : Graph
        The usable graph.
    rules : ColonyRules
        Whether every ant deposits, the re-routing window.
    cap : int
        Room of a path, nodes (the node limit or ``n``, plus one).

    Returns
    -------
    Workspace
    """
    n, nx, ny = graph.n, graph.problem.nx, graph.problem.ny
    edges = n * 8 if rules.deposit_all else 1
    reroute = new_scratch(n, cap, rules.window, nx, ny)
    room = len(reroute.segment)
    return Workspace(
        visited=np.zeros(n, np.uint8),
        on_path=np.zeros(n, np.int32),
        path=np.zeros(cap, np.int64),
        path_dir=np.zeros(cap, np.int64),
        path_length=np.zeros(cap),
        best_path=np.zeros(cap, np.int64),
        best_dir=np.zeros(cap, np.int64),
        refined_path=np.empty(room, np.int64),
        refined_dir=np.empty(room, np.int64),
        deposit=np.zeros(edges),
        deposit_stamp=np.zeros(edges, np.int64),
        touched=np.zeros(min(n * 8, rules.ants * cap) if rules.deposit_all else 1, np.int64),
        reroute=reroute,
        memo=new_memo(nx, ny),
    )
