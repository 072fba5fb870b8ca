"""Compiled inner loop shared by the three colonies (``paper``, ``ant-system``, ``aco-gf``).

One kernel runs a range of iterations of any of the colonies; the algorithms differ only in
the static edge weights ``hw`` (heuristic x guidance, built in :mod:`planner.colony.run`) and in
the integer/float switches documented in :func:`run_iterations`.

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
from antpath.planner.colony.local_search import edge_sum as _edge_sum
from antpath.planner.colony.local_search import local_search as _local_search
from antpath.planner.colony.walk import walk_ants as _walk_ants
from antpath.planner.colony.window_reroute import window_search as _window_search

#: Indices into the float state vector ``fstate``.
F_SCALE, F_TMIN, F_TMAX, F_BEST, F_LAST_IN, F_BASE = 0, 1, 2, 3, 4, 5
#: ``istate[I_INIT]`` of a warm start (pheromone given): the first improvement rescales the
#: given pheromone by ``new tau_max / given tau_max`` instead of resetting it to ``tau_max``.
WARM = 2
#: Indices into the integer state vector ``istate``.
I_BEST_N, I_BEST_IT, I_STEPS, I_ARRIVALS, I_STAMP, I_INIT = 0, 1, 2, 3, 4, 5
I_LAST_N, I_REF_N, I_NIMP, I_IMPLEN, I_VSTAMP = 6, 7, 8, 9, 10


#: Smallest path cost a deposit divides by: with ``cost.weight = 1`` and no threats every
#: path costs 0, and ``Q / L`` would divide by zero (the deposit is then just very large).
COST_FLOOR = 1e-12


@njit(cache=True)
def run_iterations(  # pragma: no cover - compiled
    nbr,
    emask,
    cost,
    length,
    hw,
    nx,
    grid,
    start,
    goal,
    ants,
    it0,
    it1,
    seed,
    alpha,
    rho,
    q,
    dep_coef,
    deposit_all,
    backtrack,
    lookahead,
    goal_greedy,
    local_search,
    mmas,
    tau_ratio,
    max_nodes,
    max_length,
    tau,
    dep,
    fstate,
    istate,
    best_path,
    hist_best,
    hist_iter,
    hist_arr,
    visited,
    onpath,
    path,
    pdir,
    cumlen,
    ipath,
    idir,
    dtau,
    dstamp,
    touched,
    window,
    seen,
    lb_step,
    ws,
    rpath,
    rdir,
    imp_log,
    imp_nodes,
    hw_explore,
    n_explore,
    memo,
):
    """Run iterations ``it0 .. it1-1`` of a colony, updating the state arrays in place.

    Parameters (all arrays are modified in place where they are state)
    ----------
    nbr, cost, length : (n, 8) arrays of the graph (``planner.graph.build.Graph``).
    emask : (n,) uint8, bit k set when edge k of the node is usable.
    hw : (n, 8) float32, static weight of each edge (heuristic^beta x guidance^gamma).
    tau : (n, 8) stored pheromone (see the module notes).  dep : (n,) uint8, 0 where every
        edge of the node holds the common value ``fstate[F_BASE]`` (never deposited on since
        the last reset): the walk then reads that value, and the node's row of ``tau`` is
        neither kept up to date nor read (it gets its own row at its first deposit).
    alpha : pheromone exponent.  rho : kept fraction per iteration.  q : deposit intensity.
    dep_coef : factor of the deposit in the update (``1 - rho`` for Eq. 7, 1 for the AS).
    deposit_all : every arriving ant deposits (AS) instead of the iteration-best only.
    backtrack : an ant in a dead end steps back (its dead node stays tabu) instead of dying.
    lookahead : refuse steps after which the goal is out of reach of ``max_nodes`` (grid
        Chebyshev hop bound) or ``max_length`` (straight-line bound).
    goal_greedy : an ant next to the goal steps onto it (the limit of ``1 / d_jD``).
    local_search : improve the iteration-best path (shortcuts and one-node re-routes).
    mmas : ``tau_max = q / best cost``, ``tau_min = tau_ratio * tau_max`` (else fixed
        ``fstate`` bounds).
    max_nodes : most nodes of a path (0 = number of graph nodes).  max_length : metres, 0 =
        none.
    window : path nodes per window of ``window_reroute.window_search`` run after the local
        search (0 = none).  seen : (n,) uint8, set for every node an ant has walked (the
        window search uses only those).  lb_step : lower bound of the cost of one
        straight grid step (``(1 - weight) grid`` shrunk by 1e-12).  ws : its scratch
        ``(lab, lcount, dist, par, pdk, seg, hk, hv, stats)``.
        rpath, rdir : the last refined path (reused when the next iteration-best has the same
        cost and node count).
    imp_log : (iterations, 3) int64, one row ``(iteration, offset, node count)`` per
        improvement of the best path, whose nodes are ``imp_nodes[offset : offset + count]``.
    hw_explore : (n, 8) float32, the static weights of the explorer ants (weaker guidance).
    n_explore : the first ``n_explore`` ants of each iteration walk with ``hw_explore``
        instead of ``hw`` (0 = none).
    memo : the window re-route memo (``window_reroute.new_memo``); the walk stamps its
        first-walk record.
    visited : (n,) uint8 tabu marks, the stamp ``1 + istate[I_VSTAMP] % 255`` of the ant
        walking (cleared whenever the stamp wraps to 1; one byte per node keeps it in cache).
        onpath : (n,) int32 stamps of the local search (``istate[I_STAMP]``).

    Returns the iteration after the last one run: ``it1``, or earlier when ``imp_nodes`` has
    less than ``cap + 1`` free entries (grow it and call again from there).
    """
    n = nbr.shape[0]
    cap = max_nodes if max_nodes > 0 else n
    for it in range(it0, it1):
        if imp_nodes.shape[0] - istate[I_IMPLEN] < cap + 1:
            return it  # the improvement log is full: the caller grows it and resumes here
        scale = fstate[F_SCALE]
        tmin = fstate[F_TMIN]
        tmax = fstate[F_TMAX]
        tcom = min(tmax, max(tmin, fstate[F_BASE] * scale))  # a never-deposited edge's
        if alpha != 1.0:
            tcom = tcom**alpha
        ib_cost, ib_n, arrived, nt = _walk_ants(
            it, ants, seed, start, goal, nx, grid, nbr, emask, cost, length, hw, hw_explore,
            n_explore, tau, dep, tcom, scale, tmin, tmax, alpha, goal_greedy, backtrack,
            lookahead, max_nodes, max_length, cap, istate, I_STAMP, I_VSTAMP, I_STEPS, seen,
            memo, visited, path, pdir, cumlen, ipath, idir, deposit_all, q, COST_FLOOR, dtau,
            dstamp, touched,
        )  # fmt: skip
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
                        max_length, ws, memo, it + 1,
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
        hist_best[it] = fstate[F_BEST]
        hist_iter[it] = ib_cost
        hist_arr[it] = arrived / ants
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
