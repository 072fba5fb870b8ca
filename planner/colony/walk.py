"""The ants' walks of one colony iteration (Eq. 6), compiled.

Each ant starts at the start node with its own counter-based random stream (splitmix64 from
the run's seed, the iteration and the ant), steps to a neighbour chosen with probability
proportional to ``pheromone^alpha x weight`` among the usable, non-tabu ones, and stops at
the goal, in a dead end (or backs out of it with ``backtrack``) or at the step cap.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit
from antpath.planner.colony.hints import prefetch as _prefetch
from antpath.planner.colony.kernel_args import (
    COST_FLOOR,
    F_BASE,
    F_SCALE,
    F_TMAX,
    F_TMIN,
    I_STAMP,
    I_STEPS,
    I_VSTAMP,
)
from antpath.planner.colony.local_search import dir_to as _dir_to
from antpath.planner.colony.window_reroute import MEMO_SHIFT
from antpath.planner.graph.grid_steps import DC as _DC
from antpath.planner.graph.grid_steps import DR as _DR

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_U53 = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def _mix(z):  # pragma: no cover - compiled
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True)
def walk_ants(graph, rules, state, work, it):  # pragma: no cover - compiled
    """Walk the ants of iteration ``it``; returns ``(ib_cost, ib_n, arrived, nt)``.

    Parameters
    ----------
    graph, rules, state, work
        As for ``colony.kernel.run_iterations`` (:mod:`planner.colony.kernel_args`); the walk
        reads the pheromone's scale and bounds in ``state.floats``, counts its steps and
        stamps in ``state.ints``, marks the nodes walked in ``state.walked`` and the blocks
        first walked in ``work.memo``.
    it : int
        The iteration (0-based; the ants' random streams derive from it).

    Returns
    -------
    tuple
        The iteration-best path's cost and node count (the cheapest; the first of equal
        ones), left in ``work.best_path`` / ``work.best_dir``; the ants that reached the
        goal; with ``rules.deposit_all`` the count of edges listed in ``work.touched``,
        whose deposits are summed into ``work.deposit``.
    """
    nbr, emask, cost, length = graph.neighbours, graph.edge_bits, graph.edge_cost, graph.edge_length
    hw, hw_explore, nx, grid = graph.weight, graph.explore_weight, graph.nx, graph.grid
    start, goal = graph.start, graph.goal
    ants, seed, alpha, n_explore = rules.ants, rules.seed, rules.alpha, rules.explorers
    goal_greedy, backtrack, lookahead = rules.goal_greedy, rules.backtrack, rules.lookahead
    max_nodes, max_length = rules.max_nodes, rules.max_length
    deposit_all, q = rules.deposit_all, rules.q
    tau, dep, istate, seen = state.pheromone, state.deposited, state.ints, state.walked
    visited, path, pdir, cumlen = work.visited, work.path, work.path_dir, work.path_length
    ipath, idir = work.best_path, work.best_dir
    dtau, dstamp, touched = work.deposit, work.deposit_stamp, work.touched
    fstate = state.floats
    scale = fstate[F_SCALE]
    tmin = fstate[F_TMIN]
    tmax = fstate[F_TMAX]
    tcom = min(tmax, max(tmin, fstate[F_BASE] * scale))  # a never-deposited edge's
    if alpha != 1.0:
        tcom = tcom**alpha
    cap = max_nodes if max_nodes > 0 else nbr.shape[0]
    step_cap = 4 * cap + 16
    gc = goal % nx
    gr = goal // nx
    cum = np.empty(8)
    # neighbour offsets: with the usable-edge bit mask ``emask`` (one byte per node) the walk
    # reads no row of nbr
    off = np.empty(8, dtype=np.int64)
    for k in range(8):
        off[k] = _DC[k] + _DR[k] * nx
    bwalk = work.memo.block_walked
    nbx = work.memo.blocks_per_row
    simple = max_length <= 0.0 and alpha == 1.0
    hop_cap = lookahead and max_nodes > 0
    ib_cost = np.inf
    ib_n = 0
    arrived = 0
    nt = 0
    for a in range(ants):
        st = _mix(np.uint64(seed) ^ _mix(np.uint64(it * ants + a + 1) * _GOLDEN))
        hwa = hw_explore if a < n_explore else hw
        istate[I_STAMP] += 1
        stamp = istate[I_VSTAMP] % 255 + 1  # tabu stamps 1..255: clear on each wrap
        if stamp == 1:
            visited[:] = 0
        istate[I_VSTAMP] = stamp
        path[0] = start
        if seen[start] == 0:
            seen[start] = 1
            bwalk[(start // nx >> MEMO_SHIFT) * nbx + (start % nx >> MEMO_SHIFT)] = it + 1
        cumlen[0] = 0.0
        visited[start] = stamp
        m = 1
        v = start
        vc = start % nx
        vr = start // nx
        steps = 0
        ok = False
        while steps < step_cap:
            if v == goal:
                ok = True
                break
            steps += 1
            chosen = -1
            if m < cap:
                em = emask[v]
                if goal_greedy and abs(vc - gc) <= 1 and abs(vr - gr) <= 1:
                    k = _dir_to(v, goal, nx, nbr)
                    if k >= 0:
                        chosen = k
                        if max_length > 0.0 and cumlen[m - 1] + length[v, k] > max_length:
                            chosen = -1
                if chosen < 0:
                    total = 0.0
                    ncand = 0
                    dv = dep[v] != 0
                    # Eq. 6's numerators. With alpha 1, no length cap, and the node cap (if
                    # any) out of reach of every candidate (each is at most one cell nearer
                    # the goal's Chebyshev distance) the same products are taken in two
                    # short loops (measured faster)
                    fast = simple and (
                        not hop_cap or m + 2 + max(abs(vc - gc), abs(vr - gr)) <= max_nodes
                    )
                    if fast and dv:
                        for k in range(8):
                            w = 0.0
                            if (em >> k) & 1 and visited[v + off[k]] != stamp:
                                ncand += 1
                                w = min(tmax, max(tmin, tau[v, k] * scale)) * hwa[v, k]
                            total += w
                            cum[k] = total
                    elif fast:
                        for k in range(8):
                            w = 0.0
                            if (em >> k) & 1 and visited[v + off[k]] != stamp:
                                ncand += 1
                                w = tcom * hwa[v, k]
                            total += w
                            cum[k] = total
                    else:
                        for k in range(8):
                            w = 0.0
                            j = v + off[k]
                            if (em >> k) & 1 and visited[j] != stamp:
                                feasible = True
                                if hop_cap:
                                    dc = abs(vc + _DC[k] - gc)
                                    dr = abs(vr + _DR[k] - gr)
                                    if m + 1 + max(dc, dr) > max_nodes:
                                        feasible = False
                                if max_length > 0.0:
                                    rest = 0.0
                                    if lookahead:
                                        dc = abs(vc + _DC[k] - gc)
                                        dr = abs(vr + _DR[k] - gr)
                                        rest = np.sqrt(dc * dc + dr * dr) * grid
                                    if cumlen[m - 1] + length[v, k] + rest > max_length:
                                        feasible = False
                                if feasible:
                                    ncand += 1
                                    t = tcom
                                    if dv:
                                        t = tau[v, k] * scale
                                        t = min(tmax, max(tmin, t))
                                        if alpha != 1.0:
                                            t = t**alpha
                                    w = t * hwa[v, k]
                            total += w
                            cum[k] = total
                    if ncand > 0:
                        st += _GOLDEN
                        u = float(_mix(st) >> np.uint64(11)) * _U53
                        if total > 0.0:
                            x = u * total
                            for k in range(8):
                                if cum[k] > x:
                                    chosen = k
                                    break
                            if chosen < 0:  # rounding at the top end
                                for k in range(7, -1, -1):
                                    if k == 0 or cum[k] > cum[k - 1]:
                                        chosen = k
                                        break
                        else:  # every weight underflowed: uniform among candidates
                            pick = min(int(u * ncand), ncand - 1)
                            for k in range(8):
                                j = v + off[k]
                                if (em >> k) & 1 and visited[j] != stamp:
                                    if pick == 0:
                                        chosen = k
                                        break
                                    pick -= 1
            if chosen < 0:
                if backtrack and m > 1:
                    m -= 1
                    k = pdir[m]
                    vc -= _DC[k]
                    vr -= _DR[k]
                    v = path[m - 1]
                    continue
                break
            j = v + off[chosen]
            path[m] = j
            pdir[m] = chosen
            if max_length > 0.0:
                cumlen[m] = cumlen[m - 1] + length[v, chosen]
            m += 1
            visited[j] = stamp
            # the weight rows of the next step's candidates, fetched while this step
            # ends and the next one starts (a hint: values and plans do not change)
            _prefetch(hwa, j - nx - 1, 0)
            _prefetch(hwa, j - nx + 1, 0)
            _prefetch(hwa, j - 1, 0)
            _prefetch(hwa, j + 1, 0)
            _prefetch(hwa, j + nx - 1, 0)
            _prefetch(hwa, j + nx + 1, 0)
            v = j
            vc += _DC[chosen]
            vr += _DR[chosen]
            if seen[j] == 0:
                seen[j] = 1
                bwalk[(vr >> MEMO_SHIFT) * nbx + (vc >> MEMO_SHIFT)] = it + 1
        istate[I_STEPS] += steps
        if not ok:
            continue
        arrived += 1
        c = 0.0
        for i in range(1, m):
            c += cost[path[i - 1], pdir[i]]
        if deposit_all:
            q_dep = q / max(c, COST_FLOOR)
            for i in range(1, m):
                e = path[i - 1] * 8 + pdir[i]
                if dstamp[e] != it + 1:
                    dstamp[e] = it + 1
                    dtau[e] = 0.0
                    touched[nt] = e
                    nt += 1
                dtau[e] += q_dep
        if c < ib_cost:
            ib_cost = c
            ib_n = m
            for i in range(m):
                ipath[i] = path[i]
                idir[i] = pdir[i]
    return ib_cost, ib_n, arrived, nt
