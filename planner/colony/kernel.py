"""Compiled inner loop shared by the three colonies (``paper``, ``ant-system``, ``aco-gf``).

One kernel runs a range of iterations of any of the colonies; the algorithms differ only in
the static edge weights (``ColonyGraph.weight``: heuristic x guidance, built in
:mod:`planner.colony.prepare`) and in the switches of ``ColonyRules``
(:mod:`planner.colony.kernel_args` describes the argument groups).

Pheromone is kept per directed edge ``(node, direction)`` in a *scaled* form: the true value
is ``clip(stored * scale, tau_min, tau_max)``.  Evaporation of every edge is then one
multiplication of ``scale`` per iteration, and only the deposited edges are touched, so an
iteration costs O(ant steps), not O(edges).  Because clipping a monotone decay step by step
equals clipping the total decay (``max(lo, r * max(lo, x)) = max(lo, r * x)`` for r < 1), the
scaled form is exact for the recurrence ``tau <- clip(rho * tau + c * dtau)``.

Random numbers come from a counter-based splitmix64 stream per (iteration, ant), derived from
one 64-bit seed: results do not depend on how the iterations are split into chunks.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit
from antpath.planner.colony.kernel_args import (
    COST_FLOOR,
    F_BASE,
    F_BEST,
    F_LAST_IN,
    F_SCALE,
    F_TMAX,
    F_TMIN,
    I_ARRIVALS,
    I_BEST_IT,
    I_BEST_N,
    I_IMPLEN,
    I_INIT,
    I_LAST_N,
    I_NIMP,
    I_REF_N,
    I_STAMP,
    WARM,
)
from antpath.planner.colony.local_search import edge_sum as _edge_sum
from antpath.planner.colony.local_search import local_search as _local_search
from antpath.planner.colony.walk import walk_ants as _walk_ants
from antpath.planner.colony.window_reroute import window_search as _window_search


@njit(cache=True)
def run_iterations(graph, rules, state, work, it0, it1):  # pragma: no cover - compiled
    """Run iterations ``it0 .. it1-1`` of a colony, updating ``state`` in place.

    Parameters
    ----------
    graph : planner.colony.kernel_args.ColonyGraph
        The graph and the run's static edge weights.
    rules : planner.colony.kernel_args.ColonyRules
        The colony's switches and constants.
    state : planner.colony.kernel_args.ColonyState
        Pheromone (see the module notes), best path, histories, walked nodes and the
        improvement log: updated in place.
    work : planner.colony.kernel_args.Workspace
        Buffers (the walk's, the local search's, the deposits', the window re-routing's
        scratch and memo).
    it0, it1 : int
        The iterations to run (0-based, ``it1`` excluded).

    Returns
    -------
    int
        The iteration after the last one run: ``it1``, or earlier when
        ``state.improvement_nodes`` has less than ``cap + 1`` free entries (grow it and call
        again from there).
    """
    nbr, emask, cost, length = graph.neighbours, graph.edge_bits, graph.edge_cost, graph.edge_length
    nx, lb_step = graph.nx, graph.step_cost_bound
    ants, rho, q, dep_coef = rules.ants, rules.rho, rules.q, rules.dep_coef
    deposit_all, local_search, mmas = rules.deposit_all, rules.local_search, rules.mmas
    tau_ratio, max_nodes, max_length, window = (
        rules.tau_ratio, rules.max_nodes, rules.max_length, rules.window
    )  # fmt: skip
    tau, dep, fstate, istate = state.pheromone, state.deposited, state.floats, state.ints
    best_path, imp_log, imp_nodes = state.best_path, state.improvement_log, state.improvement_nodes
    seen = state.walked
    onpath, ipath, idir = work.on_path, work.best_path, work.best_dir
    rpath, rdir, dtau, touched = work.refined_path, work.refined_dir, work.deposit, work.touched
    n = nbr.shape[0]
    cap = max_nodes if max_nodes > 0 else n
    for it in range(it0, it1):
        if imp_nodes.shape[0] - istate[I_IMPLEN] < cap + 1:
            return it  # the improvement log is full: the caller grows it and resumes here
        scale = fstate[F_SCALE]
        tmin = fstate[F_TMIN]
        tmax = fstate[F_TMAX]
        ib_cost, ib_n, arrived, nt = _walk_ants(graph, rules, state, work, it)
        if ib_n > 0 and local_search:
            istate[I_STAMP] += 1
            ib_n = _local_search(
                ipath, idir, ib_n, cost, length, nbr, nx, onpath, istate[I_STAMP], max_length
            )
            if window > 0:
                c_in = _edge_sum(ipath, idir, 0, ib_n - 1, cost)
                if c_in == fstate[F_LAST_IN] and ib_n == istate[I_LAST_N]:
                    # the same cost as the last path refined: reuse its refinement
                    ib_n = istate[I_REF_N]
                    ipath[:ib_n] = rpath[:ib_n]
                    idir[:ib_n] = rdir[:ib_n]
                else:
                    fstate[F_LAST_IN] = c_in
                    istate[I_LAST_N] = ib_n
                    g = (cost, length, nbr, nx, lb_step, emask)
                    ib_n = _window_search(
                        ipath, idir, ib_n, g, seen, onpath, istate[I_STAMP], window, cap,
                        max_length, work.reroute, work.memo, it + 1,
                    )  # fmt: skip
                    istate[I_REF_N] = ib_n
                    rpath[:ib_n] = ipath[:ib_n]
                    rdir[:ib_n] = idir[:ib_n]
            ib_cost = _edge_sum(ipath, idir, 0, ib_n - 1, cost)
        if ib_n > 0 and ib_cost < fstate[F_BEST]:
            fstate[F_BEST] = ib_cost
            istate[I_BEST_N] = ib_n
            istate[I_BEST_IT] = it + 1
            for i in range(ib_n):
                best_path[i] = ipath[i]
            at = istate[I_IMPLEN]
            imp_nodes[at : at + ib_n] = ipath[:ib_n]
            imp_log[istate[I_NIMP], 0] = it + 1
            imp_log[istate[I_NIMP], 1] = at
            imp_log[istate[I_NIMP], 2] = ib_n
            istate[I_NIMP] += 1
            istate[I_IMPLEN] = at + ib_n
            if mmas:
                tmax = q / max(ib_cost, COST_FLOOR)
                tmin = tau_ratio * tmax
                if istate[I_INIT] == 0:  # MMAS starts every edge at tau_max
                    istate[I_INIT] = 1
                    fstate[F_BASE] = tmax / scale
                    dep[:] = 0
                elif istate[I_INIT] == WARM:  # a warm start: rescale to the new bounds
                    istate[I_INIT] = 1
                    _rescale(tau, dep, fstate, tmax / fstate[F_TMAX])
        # pheromone update: tau <- clip(rho * tau + dep_coef * dtau)
        new_scale = scale * rho
        if deposit_all:
            for t in range(nt):
                e = touched[t]
                v = e // 8
                k = e % 8
                _own_row(tau, dep, v, fstate[F_BASE])
                old = min(tmax, max(tmin, tau[v, k] * scale))
                tau[v, k] = min(tmax, max(tmin, rho * old + dep_coef * dtau[e])) / new_scale
        elif ib_n > 0:
            q_dep = q / max(ib_cost, COST_FLOOR)
            for i in range(1, ib_n):
                v = ipath[i - 1]
                k = idir[i]
                _own_row(tau, dep, v, fstate[F_BASE])
                old = min(tmax, max(tmin, tau[v, k] * scale))
                tau[v, k] = min(tmax, max(tmin, rho * old + dep_coef * q_dep)) / new_scale
        if new_scale < 1e-150:
            _rescale(tau, dep, fstate, new_scale)
            new_scale = 1.0
        fstate[F_SCALE] = new_scale
        fstate[F_TMIN] = tmin
        fstate[F_TMAX] = tmax
        istate[I_ARRIVALS] += arrived
        state.best_cost[it] = fstate[F_BEST]
        state.iteration_cost[it] = ib_cost
        state.arrival_rate[it] = arrived / ants
    return it1


@njit(cache=True, inline="always")
def _own_row(tau, dep, v, base):  # pragma: no cover - compiled
    """Give node ``v`` its own pheromone row: the common value ``base`` on every edge
    (rows of nodes with ``dep`` 0 are not kept up to date, and not read)."""
    if dep[v] == 0:
        tau[v, :] = base
        dep[v] = 1


@njit(cache=True)
def _rescale(tau, dep, fstate, f):  # pragma: no cover - compiled
    """Multiply the stored pheromone by ``f``: the kept rows and the common value."""
    for v in range(tau.shape[0]):
        if dep[v] != 0:
            for k in range(8):
                tau[v, k] *= f
    fstate[F_BASE] *= f


@njit(cache=True)
def true_pheromone(tau, dep, nbr, base, scale, lo, hi):  # pragma: no cover - compiled
    """The true pheromone ``clip(stored x scale, lo, hi)`` of every edge, 0 off the graph;
    ``base`` is the stored value of the nodes with ``dep`` 0 (shape (n, 8), float64)."""
    n = tau.shape[0]
    out = np.zeros((n, 8))
    for v in range(n):
        own = dep[v] != 0
        for k in range(8):
            if nbr[v, k] >= 0:
                x = tau[v, k] if own else base
                out[v, k] = min(hi, max(lo, x * scale))
    return out
