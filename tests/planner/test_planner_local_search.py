"""The local search (``planner.colony.local_search``) and the window re-routing and its memo
(``planner.colony.window_reroute``)."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.planner import PlannerConfig, Problem, build_graph
from antpath.planner.colony import local_search, window_reroute
from antpath.planner.colony.run import run_colony
from antpath.planner.graph.grid_steps import edge_bits


def _reference_local_search(p, d, m, cost, length, nbr, nx, onpath, stamp, max_length):
    """The earlier O(m^2) formulation (shift the tail at every shortcut), kept as the oracle."""
    total_len = sum(length[p[i - 1], d[i]] for i in range(1, m))
    for i in range(m):
        onpath[p[i]] = stamp
    changed = True
    while changed:
        changed = False
        i = 0
        while i + 2 < m:
            a, mid, b = p[i], p[i + 1], p[i + 2]
            cur = cost[a, d[i + 1]] + cost[mid, d[i + 2]]
            cur_len = length[a, d[i + 1]] + length[mid, d[i + 2]]
            best, move, k2 = cur * (1.0 - 1e-12), -2, -1
            kab = local_search.dir_to.py_func(a, b, nx, nbr)
            if kab >= 0 and cost[a, kab] < best:
                if max_length <= 0.0 or total_len - cur_len + length[a, kab] <= max_length:
                    best, move = cost[a, kab], -1
            for k in range(8):
                c = nbr[a, k]
                if c < 0 or c == mid or onpath[c] == stamp:
                    continue
                kcb = local_search.dir_to.py_func(c, b, nx, nbr)
                if kcb < 0:
                    continue
                alt = cost[a, k] + cost[c, kcb]
                if alt < best:
                    alt_len = length[a, k] + length[c, kcb]
                    if max_length <= 0.0 or total_len - cur_len + alt_len <= max_length:
                        best, move, k2 = alt, k, kcb
            if move == -1:
                total_len += length[a, kab] - cur_len
                p[i + 1 : m - 1] = p[i + 2 : m].copy()
                d[i + 1 : m - 1] = d[i + 2 : m].copy()
                d[i + 1] = kab
                m -= 1
                changed = True
            elif move >= 0:
                c = nbr[a, move]
                total_len += length[a, move] + length[c, k2] - cur_len
                p[i + 1], d[i + 1], d[i + 2] = c, move, k2
                onpath[c] = stamp
                changed = True
                i += 1
            else:
                i += 1
    return m


def _random_walk(graph, rng, steps):
    """A self-avoiding random walk from the start: nodes and arrival directions."""
    p, d = [graph.start], [0]
    seen = {graph.start}
    for _ in range(steps):
        ks = [k for k in range(8) if graph.nbr[p[-1], k] >= 0 and graph.nbr[p[-1], k] not in seen]
        if not ks:
            break
        k = int(rng.choice(ks))
        p.append(int(graph.nbr[p[-1], k]))
        d.append(k)
        seen.add(p[-1])
    return np.array(p, np.int64), np.array(d, np.int64)


@pytest.mark.parametrize("max_length", [0.0, 1e9, 60.0])
def test_streaming_local_search_equals_the_shifting_formulation(max_length: float) -> None:
    rng = np.random.default_rng(5)
    threats = rng.uniform(2, 38, size=(6, 2))
    p = Problem.from_bounds((0, 0, 40, 40), 1.0, threats=threats, start=(0, 0), goal=(40, 40),
                            weight=0.7)  # fmt: skip
    g = build_graph(p, 0.0)
    nbr = np.ascontiguousarray(g.nbr)
    shortened = 0
    for trial in range(40):
        path, dirs = _random_walk(g, rng, 400)
        if len(path) < 3:
            continue
        out = []
        for fn in (local_search.local_search, _reference_local_search):
            pp, dd = path.copy(), dirs.copy()
            onpath = np.zeros(g.n, np.int64)
            m = fn(pp, dd, len(pp), g.cost, g.length, nbr, p.nx, onpath, 7, max_length)
            out.append((m, pp[:m].tolist(), dd[1:m].tolist(), onpath.tolist()))
        assert out[0] == out[1], f"trial {trial}"
        shortened += out[0][0] < len(path)
    assert shortened >= 10  # the comparison is not vacuous: the searches changed paths


def _corridor_grid():
    """A 5 x 3 grid with axis moves only: middle-row edges cost 10, all others 1.

    Returns ``(nx, n, nbr, cost, length)`` in the layout of ``planner.graph.build.Graph``.
    """
    nx, n = 5, 15
    nbr = np.full((n, 8), -1, np.int32)
    cost = np.full((n, 8), np.inf)
    length = np.ones((n, 8))
    for v in range(n):
        c, r = v % nx, v // nx
        for k, (dc, dr) in ((0, (1, 0)), (2, (0, 1)), (4, (-1, 0)), (6, (0, -1))):
            if 0 <= c + dc < nx and 0 <= r + dr < 3:
                nbr[v, k] = v + dc + dr * nx
                cost[v, k] = 10.0 if r == 1 and dr == 0 else 1.0
    return nx, n, nbr, cost, length


def test_window_reroute_refuses_a_detour_longer_than_the_node_budget() -> None:
    # 5 x 3 grid, axis moves only; the path runs along the middle row, whose edges cost 10,
    # and the cheaper detour over the top row needs 6 new nodes where the budget leaves 4.
    # The re-route must be refused without writing past its scratch buffer (it once did,
    # corrupting the heap at cost.weight = 1 on Table I); py_func runs it with bounds checks.
    nx, n, nbr, cost, length = _corridor_grid()
    p = np.zeros(8, np.int64)
    d = np.zeros(8, np.int64)
    p[:5] = [5, 6, 7, 8, 9]  # middle row, moving east (direction 0)
    onpath = np.zeros(n, np.int64)
    onpath[p[:5]] = 2
    ws = (np.zeros(n, np.int64), np.zeros(1, np.int64), np.empty(n), np.empty(n, np.int64),
          np.empty(n, np.int64), np.empty(5, np.int64), np.empty(1), np.empty(1, np.int64),
          np.zeros(4, np.int64))  # fmt: skip
    g = (cost, length, nbr, nx, 0.0, edge_bits(nbr))
    seen = np.ones(n, np.uint8)
    memo = window_reroute.new_memo(nx, 3)
    m = window_reroute._reroute.py_func(p, d, 5, 0, 4, g, seen, onpath, 2, 2, 5, 0.0, ws, memo, 1)
    assert m == 5 and list(p[:5]) == [5, 6, 7, 8, 9]
    # with room for the detour it is taken: 7 nodes over the top row
    ws = (*ws[:5], np.empty(8, np.int64), *ws[6:])
    memo = window_reroute.new_memo(nx, 3)  # (the refused search above is in the old one)
    m = window_reroute._reroute.py_func(p, d, 5, 0, 4, g, seen, onpath, 2, 2, 7, 0.0, ws, memo, 1)
    assert m == 7 and list(p[:7]) == [5, 10, 11, 12, 13, 14, 9]


def test_memo_skips_repeated_window_searches_and_keeps_the_result() -> None:
    # a 96 x 96 open field with a few threats: the iteration-best paths repeat their segments
    threats = np.array([[30.0, 40.0], [60.0, 55.0], [45.0, 20.0]])
    p = Problem.from_bounds((0, 0, 95, 95), 1.0, threats=threats, start=(0, 0), goal=(95, 95),
                            weight=0.5, safety_radius=1.0)  # fmt: skip
    g = build_graph(p, 0.0)
    out = run_colony(g, PlannerConfig(iterations=60), np.random.default_rng(1))
    assert out.window_reused > 0
    assert out.window_searches > 0
    assert np.isfinite(out.edge_cost)


def test_memo_entry_is_ignored_once_a_cell_of_its_box_is_newly_walked() -> None:
    # 5 x 3 grid, axis moves only (:func:`_corridor_grid`): the middle row costs 10
    # per edge and the top row 1; with only the middle row walked there is no re-route, and
    # the memo then skips the same search; walking the top row later (a newer block stamp)
    # makes the search run again and take the detour.
    nx, n, nbr, cost, length = _corridor_grid()

    def fresh_state():
        p = np.zeros(8, np.int64)
        d = np.zeros(8, np.int64)
        p[:5] = [5, 6, 7, 8, 9]
        onpath = np.zeros(n, np.int64)
        onpath[p[:5]] = 2
        return p, d, onpath

    ws = (np.zeros(n, np.int64), np.zeros(1, np.int64), np.empty(n), np.empty(n, np.int64),
          np.empty(n, np.int64), np.empty(8, np.int64), np.empty(1), np.empty(1, np.int64),
          np.zeros(4, np.int64))  # fmt: skip
    g = (cost, length, nbr, nx, 0.0, edge_bits(nbr))
    memo = window_reroute.new_memo(nx, 3)
    bwalk = memo[4]
    seen = np.zeros(n, np.uint8)
    seen[5:10] = 1  # the middle row only
    bwalk[0] = 1  # walked in iteration 1
    reroute = window_reroute._reroute.py_func
    p, d, onpath = fresh_state()
    assert reroute(p, d, 5, 0, 4, g, seen, onpath, 2, 2, 8, 0.0, ws, memo, 1) == 5
    assert ws[8][0] == 1 and ws[8][3] == 0  # searched, nothing found
    p, d, onpath = fresh_state()
    assert reroute(p, d, 5, 0, 4, g, seen, onpath, 2, 2, 8, 0.0, ws, memo, 2) == 5
    assert ws[8][0] == 1 and ws[8][3] == 1  # skipped by the memo
    seen[10:15] = 1  # the top row is walked in iteration 3: the box's block gets stamp 3
    bwalk[0] = 3
    p, d, onpath = fresh_state()
    m = reroute(p, d, 5, 0, 4, g, seen, onpath, 2, 2, 8, 0.0, ws, memo, 3)
    assert ws[8][0] == 2 and m == 7 and list(p[:7]) == [5, 10, 11, 12, 13, 14, 9]


def test_reroute_breaks_estimate_ties_towards_the_window_end(monkeypatch) -> None:
    # An open 48 x 48 grid with uniform step costs (weight 0): the path runs 40 cells east,
    # then 20 north. Every cheapest route (20 diagonal and 20 straight steps in any order)
    # ties on the A* estimate, so without the tilt the search expands most of the
    # parallelogram between them (459 nodes, measured); with it, only the route's own 40.
    p = Problem.from_bounds((0, 0, 47, 47), 1.0, threats=np.zeros((0, 2)), start=(0, 0),
                            goal=(47, 47), weight=0.0)  # fmt: skip
    graph = build_graph(p, 0.0)
    nx, n = 48, 48 * 48
    cells = [(c, 0) for c in range(41)] + [(40, r) for r in range(1, 21)]
    m = len(cells)
    g = (graph.cost, graph.length, graph.nbr, nx, 1.0 - 1e-12, edge_bits(graph.nbr))

    def reroute() -> tuple[int, float, int]:
        path = np.zeros(2 * m, np.int64)
        dirs = np.zeros(2 * m, np.int64)
        path[:m] = [r * nx + c for c, r in cells]
        for t in range(1, m):
            dirs[t] = local_search.dir_to.py_func(path[t - 1], path[t], nx, graph.nbr)
        onpath = np.zeros(n, np.int64)
        onpath[path[:m]] = 2
        ws = (np.zeros(n, np.int64), np.zeros(1, np.int64), np.empty(n), np.empty(n, np.int64),
              np.empty(n, np.int64), np.empty(2 * m, np.int64), np.empty(1),
              np.empty(1, np.int64), np.zeros(4, np.int64))  # fmt: skip
        k = window_reroute._reroute.py_func(path, dirs, m, 0, m - 1, g, np.ones(n, np.uint8),
                                          onpath, 2, 2, 2 * m, 0.0, ws,
                                          window_reroute.new_memo(48, 48), 1)  # fmt: skip
        return k, local_search.edge_sum.py_func(path, dirs, 0, k - 1, graph.cost), ws[8][1]

    cheapest = 20 * np.sqrt(2.0) + 20.0
    nodes, cost, expanded = reroute()
    assert nodes == 41 and cost == pytest.approx(cheapest, rel=1e-12)
    assert expanded <= 41
    monkeypatch.setattr(window_reroute, "TIE_TILT", 0.0)  # the search as it was
    nodes, cost, expanded = reroute()
    assert nodes == 41 and cost == pytest.approx(cheapest, rel=1e-12)
    assert expanded > 400
