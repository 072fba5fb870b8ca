"""The colonies' static edge weights, ``heuristic^beta x guidance^gamma`` (Eq. 6's last terms).

Built once per graph and setting (cached on the graph, :func:`planner.colony.guidance.per_graph`);
the compiled kernels are in :mod:`planner.colony.weight_kernels`, the walk that reads the tables in
:mod:`planner.colony.walk`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath.planner.colony import weight_kernels as wk
from antpath.planner.colony.guidance import goal_distance, per_graph
from antpath.planner.config import PlannerConfig
from antpath.planner.graph.build import Graph

__all__ = ["edge_weights", "weight_tables"]


def _log_inverse(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """log(1 / x) for x > 0; entries with x = 0 get the largest finite value (uniform limit)."""
    pos = x > 0.0
    out = np.zeros(x.shape)
    out[pos] = -np.log(x[pos])
    out[~pos] = out[pos].max() if pos.any() else 0.0
    return out


def edge_weights(
    graph: Graph, config: PlannerConfig, gamma: float | None = None
) -> NDArray[np.float32]:
    """Static weight ``heuristic^beta x guidance^gamma`` of every edge, shape (n, 8).

    Weights are normalised (largest = 1; Eq. 6 is invariant to a common factor) and stored as
    float32 (half the memory traffic of the walk); valid edges are floored at 1e-30 so that
    none underflows to "excluded"; 0 where there is no edge. ``gamma`` replaces
    ``config.gf_gamma`` (``aco-gf`` only; the explorer ants' weights).
    """
    return _weight_tables(graph, config, gamma, gamma)[0]


def _weight_tables(
    graph: Graph, config: PlannerConfig, gamma: float | None, gamma2: float | None
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """The weight tables of :func:`edge_weights` with ``gamma`` and with ``gamma2``."""
    p = graph.problem
    xy = p.node_xy(np.arange(graph.n))
    gxy = p.node_xy(graph.goal)
    d_goal = np.hypot(xy[:, 0] - gxy[0], xy[:, 1] - gxy[1])  # [m]
    d_prog = d_goal
    b_node = b_edge = g_inv = g_prog = g_prog2 = g = g2 = 0.0
    if config.algorithm == "paper":
        b_node, g_inv = config.beta, config.gamma
    elif config.algorithm == "ant-system":
        b_node = config.beta
    else:
        if config.gf_heuristic == "edge":
            b_edge = config.gf_beta
        else:
            b_node = config.gf_beta
        g = config.gf_gamma if gamma is None else gamma
        g2 = config.gf_gamma if gamma2 is None else gamma2
        if config.gf_guidance in ("progress", "field"):
            g_prog, g_prog2 = g, g2
            if config.gf_guidance == "field":
                d_prog = goal_distance(graph)
        elif config.gf_guidance == "inverse":
            g_inv = g
    unused = np.zeros(0)  # the node terms are read only when their exponent is not 0
    args = (
        np.ascontiguousarray(graph.nbr), np.ascontiguousarray(graph.cost),
        np.ascontiguousarray(graph.length), _log_inverse(graph.eps) if b_node else unused,
        _log_inverse(d_goal) if g_inv else unused, d_prog, b_node, b_edge, g_inv,
    )  # fmt: skip
    if config.algorithm == "aco-gf" and g_inv == 0.0:
        return wk.edge_weights32(*args, g_prog, g_prog2)

    def table(gi: float, gp: float) -> NDArray[np.float32]:
        out = np.exp(wk.log_edge_weights(*args[:-1], gi, gp)).astype(np.float32)
        np.maximum(out, np.float32(1e-30), out=out, where=graph.nbr >= 0)
        return out

    first = table(g_inv, g_prog)
    if config.algorithm != "aco-gf" or g2 == g:
        return first, first
    return first, table(g2, 0.0)  # the inverse guidance: explorers' exponent on 1 / d_jD


def weight_tables(
    graph: Graph, config: PlannerConfig, n_explore: int
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """The ants' and the explorer ants' weight tables, computed once per graph and setting.

    ``n_explore`` is the explorer ants' count per iteration (``planner.colony.run.explorers``):
    with none, both tables are the ants'.
    """
    c = config
    g2 = c.gf_explore_gamma if n_explore > 0 else c.gf_gamma
    key = ("hw", c.algorithm, c.beta, c.gamma, c.gf_heuristic, c.gf_beta, c.gf_guidance,
           c.gf_gamma, g2)  # fmt: skip
    return per_graph(graph, key, lambda: _weight_tables(graph, config, None, g2))
