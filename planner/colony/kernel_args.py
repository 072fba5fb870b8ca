"""The colony kernel's arguments, grouped: the graph the ants walk, the rules, the state, the
scratch (:func:`planner.colony.kernel.run_iterations` takes one of each).

Each group is a :class:`typing.NamedTuple` of arrays and scalars, which numba passes as one
argument and whose fields it reads at fixed positions; the field types must not vary between
runs (ints, floats and bools as the builders in :mod:`planner.colony.run` make them), so each
kernel compiles once. A field's position is compiled into the kernels: this module holds the
state-vector indices the kernels import, so it counts among the kernel sources
(:func:`antpath._numba.kernel_sources`) and an edit here gives a new kernel cache folder.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

#: Indices into the float state vector ``ColonyState.floats``: the stored pheromone's
#: scale, its bounds ``tau_min`` and ``tau_max``, the best path's cost, the cost of the last
#: path refined by the window re-routing, and the stored value of never-deposited edges.
F_SCALE, F_TMIN, F_TMAX, F_BEST, F_LAST_IN, F_BASE = 0, 1, 2, 3, 4, 5
#: ``ints[I_INIT]`` of a warm start (pheromone given): the first improvement rescales the
#: given pheromone by ``new tau_max / given tau_max`` instead of resetting it to ``tau_max``.
WARM = 2
#: Indices into the integer state vector ``ColonyState.ints``: the best path's node count
#: and iteration, the ant steps walked, the arrivals, the local search's stamp, the MAX-MIN
#: start (0 cold, 1 done, :data:`WARM`), the node counts of the last path refined and of its
#: refinement, the improvements logged and their nodes, the tabu stamp.
I_BEST_N, I_BEST_IT, I_STEPS, I_ARRIVALS, I_STAMP, I_INIT = 0, 1, 2, 3, 4, 5
I_LAST_N, I_REF_N, I_NIMP, I_IMPLEN, I_VSTAMP = 6, 7, 8, 9, 10
#: Smallest path cost a deposit divides by: with ``cost.weight = 1`` and no threats every
#: path costs 0, and ``Q / L`` would divide by zero (the deposit is then just very large).
COST_FLOOR = 1e-12


class ColonyGraph(NamedTuple):
    """The graph as the ants see it (``planner.graph.build.Graph`` plus the run's weights).

    Attributes
    ----------
    neighbours : numpy.ndarray of int32, shape (n, 8)
        Head node of edge ``k`` of each node, -1 where there is none.
    edge_bits : numpy.ndarray of uint8, shape (n,)
        Bit ``k`` set when edge ``k`` of the node is usable.
    edge_cost : numpy.ndarray of float64, shape (n, 8)
        Eq. 1 cost of each edge (dimensionless).
    edge_length : numpy.ndarray of float64, shape (n, 8)
        Length of each edge, m.
    weight : numpy.ndarray of float32, shape (n, 8)
        Static weight of each edge (heuristic^beta x guidance^gamma).
    explore_weight : numpy.ndarray of float32, shape (n, 8)
        The explorer ants' static weights (weaker guidance).
    nx : int
        Nodes per grid row.
    grid : float
        Grid spacing, m.
    start, goal : int
        Start and goal nodes.
    step_cost_bound : float
        Lower bound of the cost of one straight grid step (``(1 - weight) grid`` shrunk by
        1e-12), the window re-routing's A* estimate per step.
    """

    neighbours: NDArray[np.int32]
    edge_bits: NDArray[np.uint8]
    edge_cost: NDArray[np.float64]
    edge_length: NDArray[np.float64]
    weight: NDArray[np.float32]
    explore_weight: NDArray[np.float32]
    nx: int
    grid: float
    start: int
    goal: int
    step_cost_bound: float


class ColonyRules(NamedTuple):
    """Switches and constants of one colony run (built by ``planner.colony.run.colony_rules``).

    Attributes
    ----------
    alpha : float
        Pheromone exponent.
    rho : float
        Kept fraction of the pheromone per iteration.
    q : float
        Deposit intensity.
    dep_coef : float
        Factor of the deposit in the update (``1 - rho`` for Eq. 7, 1 for the AS).
    deposit_all : bool
        Every arriving ant deposits (AS) instead of the iteration-best only.
    backtrack : bool
        An ant in a dead end steps back (its dead node stays tabu) instead of dying.
    lookahead : bool
        Refuse steps after which the goal is out of reach of ``max_nodes`` (grid Chebyshev
        hop bound) or ``max_length`` (straight-line bound).
    goal_greedy : bool
        An ant next to the goal steps onto it (the limit of ``1 / d_jD``).
    local_search : bool
        Improve the iteration-best path (shortcuts and one-node re-routes).
    mmas : bool
        ``tau_max = q / best cost``, ``tau_min = tau_ratio * tau_max`` (else fixed bounds).
    tau_ratio : float
        ``tau_min / tau_max`` of the MAX-MIN bounds.
    tau0, tau_min, tau_max : float
        Initial pheromone and fixed bounds (read in Python, by
        :func:`planner.colony.warm_start.initial_state`).
    window : int
        Path nodes per window of the window re-routing after the local search (0 = none).
    ants : int
        Ants per iteration.
    seed : int
        The run's 63-bit seed of the ants' random streams.
    max_nodes : int
        Most nodes of a path (0 = number of graph nodes).
    max_length : float
        Longest path, m (0 = none).
    explorers : int
        The first ``explorers`` ants of each iteration walk with
        ``ColonyGraph.explore_weight`` (0 = none).
    """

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
    window: int
    ants: int
    seed: int
    max_nodes: int
    max_length: float
    explorers: int


class ColonyState(NamedTuple):
    """What a colony run carries from one iteration to the next, and reports.

    Attributes
    ----------
    pheromone : numpy.ndarray of float64, shape (n, 8)
        Stored pheromone (true value ``clip(stored * floats[F_SCALE], tau_min, tau_max)``).
    deposited : numpy.ndarray of uint8, shape (n,)
        0 where every edge of the node holds the common value ``floats[F_BASE]`` (never
        deposited on since the last reset): the walk then reads that value, and the node's
        row of ``pheromone`` is neither kept up to date nor read.
    floats : numpy.ndarray of float64, shape (6,)
        Float state, indexed by the ``F_*`` constants.
    ints : numpy.ndarray of int64, shape (11,)
        Integer state, indexed by the ``I_*`` constants.
    best_path : numpy.ndarray of int64, shape (cap,)
        Nodes of the best path so far (its first ``ints[I_BEST_N]``).
    best_cost : numpy.ndarray of float64, shape (iterations,)
        Best path cost after each iteration.
    iteration_cost : numpy.ndarray of float64, shape (iterations,)
        Cost of each iteration's best path.
    arrival_rate : numpy.ndarray of float64, shape (iterations,)
        Share of each iteration's ants that reached the goal.
    walked : numpy.ndarray of uint8, shape (n,)
        1 for every node an ant has walked (the window re-routing uses only those).
    improvement_log : numpy.ndarray of int64, shape (iterations, 3)
        One row ``(iteration, offset, node count)`` per improvement of the best path.
    improvement_nodes : numpy.ndarray of int64
        The improved paths' nodes, ``[offset : offset + count]`` of each row; when fewer
        than ``cap + 1`` entries are free the kernel returns early (grown by the caller).
    """

    pheromone: NDArray[np.float64]
    deposited: NDArray[np.uint8]
    floats: NDArray[np.float64]
    ints: NDArray[np.int64]
    best_path: NDArray[np.int64]
    best_cost: NDArray[np.float64]
    iteration_cost: NDArray[np.float64]
    arrival_rate: NDArray[np.float64]
    walked: NDArray[np.uint8]
    improvement_log: NDArray[np.int64]
    improvement_nodes: NDArray[np.int64]


class RerouteScratch(NamedTuple):
    """Scratch of the window re-routing's A* (``window_reroute._reroute``); one entry per
    array (the heap and statistics aside) when the run does not re-route.

    Attributes
    ----------
    label : numpy.ndarray of int64, shape (n,)
        Search label of each node (``label_count[0]`` marks this search's nodes).
    label_count : numpy.ndarray of int64, shape (1,)
        The last label used.
    dist : numpy.ndarray of float64, shape (n,)
        Cost from the window's first node (dimensionless).
    parent, parent_dir : numpy.ndarray of int64, shape (n,)
        Each reached node's predecessor and the direction of the edge from it.
    segment : numpy.ndarray of int64, shape (cap,)
        The new segment's nodes, last first.
    heap_keys : numpy.ndarray of float64
        The heap's keys (estimated route costs).
    heap_nodes : numpy.ndarray of int64
        The heap's nodes.
    stats : numpy.ndarray of int64, shape (4,)
        Searches run, nodes expanded, re-routes taken, searches skipped by the memo.
    """

    label: NDArray[np.int64]
    label_count: NDArray[np.int64]
    dist: NDArray[np.float64]
    parent: NDArray[np.int64]
    parent_dir: NDArray[np.int64]
    segment: NDArray[np.int64]
    heap_keys: NDArray[np.float64]
    heap_nodes: NDArray[np.int64]
    stats: NDArray[np.int64]


class RerouteMemo(NamedTuple):
    """The re-route memo (``window_reroute.new_memo``; see :mod:`planner.colony.window_reroute`).

    Attributes
    ----------
    key : numpy.ndarray of int64, shape (entries,)
        ``start node * n + end node`` of each entry's search, -1 where empty.
    cost : numpy.ndarray of float64, shape (entries,)
        The segment's cost after the search.
    iteration : numpy.ndarray of int64, shape (entries,)
        Iteration (1-based) of the search.
    region : numpy.ndarray of int64, shape (entries, 4)
        Cell box ``(c0, c1, r0, r1)`` of the nodes the search expanded.
    block_walked : numpy.ndarray of int32, shape (blocks,)
        Iteration (1-based) in which a cell of each square block was first walked, 0 for
        none (kept by the walk).
    blocks_per_row : int
        Blocks per row of ``block_walked``.
    """

    key: NDArray[np.int64]
    cost: NDArray[np.float64]
    iteration: NDArray[np.int64]
    region: NDArray[np.int64]
    block_walked: NDArray[np.int32]
    blocks_per_row: int


class Workspace(NamedTuple):
    """Buffers of a colony run, reused by every iteration (its results are in the state).

    Attributes
    ----------
    visited : numpy.ndarray of uint8, shape (n,)
        Tabu marks, the stamp ``1 + ints[I_VSTAMP] % 255`` of the ant walking (cleared
        whenever the stamp wraps to 1; one byte per node keeps it in cache).
    on_path : numpy.ndarray of int32, shape (n,)
        Path-membership stamps of the local search (``ints[I_STAMP]``).
    path, path_dir : numpy.ndarray of int64, shape (cap,)
        The walking ant's nodes and the direction of the edge into each.
    path_length : numpy.ndarray of float64, shape (cap,)
        Length walked up to each node of ``path``, m (kept with a length limit only).
    best_path, best_dir : numpy.ndarray of int64, shape (cap,)
        The iteration-best path's nodes and directions.
    refined_path, refined_dir : numpy.ndarray of int64, shape (cap,)
        The last path refined by the window re-routing (reused when the next iteration-best
        has the same cost and node count).
    deposit : numpy.ndarray of float64, shape (n * 8,)
        Summed deposits of the iteration per edge ``node * 8 + k`` (``deposit_all``; else
        one entry).
    deposit_stamp : numpy.ndarray of int64, shape like ``deposit``
        Iteration (1-based) whose deposits an entry of ``deposit`` holds.
    touched : numpy.ndarray of int64
        Edges deposited on in the iteration.
    reroute : RerouteScratch
        The window re-routing's scratch (its statistics are read after the run).
    memo : RerouteMemo
        The window re-routing's memo; the walk stamps its first-walk record.
    """

    visited: NDArray[np.uint8]
    on_path: NDArray[np.int32]
    path: NDArray[np.int64]
    path_dir: NDArray[np.int64]
    path_length: NDArray[np.float64]
    best_path: NDArray[np.int64]
    best_dir: NDArray[np.int64]
    refined_path: NDArray[np.int64]
    refined_dir: NDArray[np.int64]
    deposit: NDArray[np.float64]
    deposit_stamp: NDArray[np.int64]
    touched: NDArray[np.int64]
    reroute: RerouteScratch
    memo: RerouteMemo
