"""Static edge weights of the colonies, compiled: ``heuristic^beta x guidance^gamma``.

Built once per graph and setting by :func:`planner.colony.weights.edge_weights` (see there for the
terms); the ants read them in :mod:`planner.colony.kernel`.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit


@njit(cache=True)
def log_edge_weights(
    nbr, cost, length, log_eta, log_inv_d, d_goal, b_node, b_edge, g_inv, g_prog
):  # pragma: no cover
    """Log of the static edge weight, shifted so that the largest valid entry is 0.

    ``log w = b_node log(1/eps_j) + b_edge log(1/c_e) + g_inv log(1/d_jD) + g_prog cos theta``
    with ``cos theta = (d_iD - d_jD) / |ij|`` (``d_goal``: straight-line distance or the
    obstacle-aware field of :mod:`planner.colony.guidance`; 0 where it is not finite); ``-inf``
    where there is no edge.
    """
    n = nbr.shape[0]
    out = np.full((n, 8), -np.inf)
    top = -np.inf
    for v in range(n):
        for k in range(8):
            if nbr[v, k] < 0:
                continue
            w, prog = _log_terms(v, k, nbr, cost, length, log_eta, log_inv_d, d_goal, b_node,
                                 b_edge, g_inv)  # fmt: skip
            if g_prog != 0.0:
                w += g_prog * prog
            out[v, k] = w
            if w > top:
                top = w
    if top > -np.inf:
        for v in range(n):
            for k in range(8):
                out[v, k] -= top
    return out


@njit(cache=True)
def edge_weights32(
    nbr, cost, length, log_eta, log_inv_d, d_goal, b_node, b_edge, g_inv, g_prog, g_prog2
):  # pragma: no cover
    """``exp`` of :func:`log_edge_weights` as float32, for two progress exponents at once.

    Returns ``(w, w2)``: the tables with ``g_prog`` and with ``g_prog2`` (the explorer ants'),
    each normalised to a largest entry of 1, valid edges floored at 1e-30 (none underflows to
    "excluded"), 0 where there is no edge. The first pass keeps each edge's log terms in
    float64 scratch (the second pass reads them back instead of taking the logs again: the
    same values, so the same tables). Used by ``aco-gf``; ``paper`` and ``ant-system`` keep
    the numpy path they were measured with.
    """
    n = nbr.shape[0]
    top = -np.inf
    top2 = -np.inf
    bases = np.empty((n, 8))
    progs = np.empty((n, 8))
    for v in range(n):
        for k in range(8):
            if nbr[v, k] >= 0:
                base, prog = _log_terms(v, k, nbr, cost, length, log_eta, log_inv_d, d_goal,
                                        b_node, b_edge, g_inv)  # fmt: skip
                bases[v, k] = base
                progs[v, k] = prog
                top = max(top, base + g_prog * prog)
                top2 = max(top2, base + g_prog2 * prog)
    out = np.zeros((n, 8), dtype=np.float32)
    out2 = np.zeros((n, 8), dtype=np.float32)
    lo = np.float32(1e-30)
    for v in range(n):
        for k in range(8):
            if nbr[v, k] >= 0:
                base = bases[v, k]
                prog = progs[v, k]
                out[v, k] = max(np.float32(np.exp(base + g_prog * prog - top)), lo)
                out2[v, k] = max(np.float32(np.exp(base + g_prog2 * prog - top2)), lo)
    return out, out2


@njit(cache=True, inline="always")
def _log_terms(
    v, k, nbr, cost, length, log_eta, log_inv_d, d_goal, b_node, b_edge, g_inv
):  # pragma: no cover
    """Log weight of edge ``(v, k)`` without the progress term, and ``cos theta`` (0 where the
    distance is not finite): the terms of :func:`log_edge_weights`."""
    j = nbr[v, k]
    w = 0.0
    if b_node != 0.0:
        w += b_node * log_eta[j]
    if b_edge != 0.0:
        w -= b_edge * np.log(max(cost[v, k], 1e-300))
    if g_inv != 0.0:
        w += g_inv * log_inv_d[j]
    dv = d_goal[v] - d_goal[j]
    prog = dv / length[v, k] if np.isfinite(dv) else 0.0
    return w, prog
