"""The obstacle-aware guidance field of ``aco-gf`` and the corridor lock-in it removes."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from antpath.planner import PlannerConfig, Problem, build_graph, load_map, plan, solve_exact
from antpath.planner.colony.guidance import goal_distance

MAPS = Path(__file__).resolve().parents[2] / "scenarios/data/maps"
R2 = math.sqrt(2.0)


def _problem(blocked: np.ndarray, start: tuple, goal: tuple, **kw: object) -> Problem:
    kw = {"threats": np.zeros((0, 2)), "weight": 0.0, **kw}
    return Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, start=start, goal=goal, **kw)


def test_field_on_an_open_grid_is_the_straight_line_distance() -> None:
    # with the goal in sight the field is bit for bit the distance the "progress" guidance uses,
    # so on an open map (Table I) the two guidances give the same weights and the same plans
    p = Problem.from_bounds((0, 0, 20, 20), 1.0, threats=np.array([[10.0, 10.5]]),
                            start=(0, 0), goal=(20, 20), weight=0.5)  # fmt: skip
    g = build_graph(p, 0.0)
    xy = p.node_xy(np.arange(g.n))
    gxy = p.node_xy(g.goal)
    np.testing.assert_array_equal(goal_distance(g), np.hypot(*(xy - gxy).T))
    for algo_keys in ({}, {"gf_guidance": "progress"}):
        cfg = PlannerConfig(ants=6, iterations=10, r_critical=0.0, **algo_keys)
        res = plan(p, cfg, np.random.default_rng(1), graph=g)
        if not algo_keys:
            first = res.nodes
    np.testing.assert_array_equal(first, res.nodes)


def test_field_goes_round_walls_and_never_cuts_a_corner() -> None:
    # 4 x 3 grid, d[row from the bottom, column]; column 1 blocked in rows 0 and 1; goal (0, 0)
    blocked = np.zeros((3, 4), bool)
    blocked[0:2, 1] = True
    d = goal_distance(build_graph(_problem(blocked, (3, 0), (0, 0)), 0.0)).reshape(3, 4)
    assert d[0, 1] == np.inf and d[1, 1] == np.inf  # blocked cells
    assert d[2, 0] == pytest.approx(2.0)  # in sight of the goal
    assert d[2, 1] == pytest.approx(3.0)  # the segment from the goal crosses (1, 1): via (0, 2)
    assert d[2, 2] == pytest.approx(4.0)  # in sight of (0, 2)
    assert d[1, 2] == pytest.approx(5.0)  # the diagonal from (1, 2) would cut the corner (1, 1)
    assert d[1, 3] == pytest.approx(4.0 + R2)  # (0, 2) -> (3, 1) touches (1, 1): via (2, 2)
    assert d[0, 3] == pytest.approx(4.0 + math.sqrt(5.0))  # (2, 2) -> (3, 0) in sight
    assert d[0, 2] == pytest.approx(6.0)


def test_field_is_infinite_where_no_free_route_reaches_the_goal() -> None:
    blocked = np.zeros((3, 5), bool)
    blocked[:, 2] = True  # a full wall: the right side is cut off
    g = build_graph(_problem(blocked, (1, 1), (0, 0)), 0.0)
    d = goal_distance(g).reshape(3, 5)
    assert np.isinf(d[:, 3:]).all() and np.isfinite(d[:, :2]).all()


def test_field_ignores_threats_and_bounds_every_path_length() -> None:
    # with threats the field is the geometric (any-angle) distance over free cells, not the
    # cost-to-go: the same with and without threats, and at most the plain grid optimum
    blocked = load_map(MAPS / "lak103d.map")
    free = np.flatnonzero(~blocked.reshape(-1))
    nx = blocked.shape[1]
    xy = [(float(v % nx), float(v // nx)) for v in free[[10, -10]]]
    plain = build_graph(_problem(blocked, xy[0], xy[1]), 0.0)
    threats = np.array([[24.0, 24.0], [30.0, 20.0]])
    threats = threats[~blocked[threats[:, 1].astype(int), threats[:, 0].astype(int)]]
    risky = build_graph(
        _problem(blocked, xy[0], xy[1], threats=threats, weight=0.99, safety_radius=1.0), 4.0
    )
    d = goal_distance(plain)
    np.testing.assert_array_equal(d, goal_distance(risky))
    shortest = solve_exact(plain).cost  # weight 0: the length of the shortest grid path
    assert 0.9 * shortest < d[plain.start] <= shortest * (1 + 1e-12)
    assert solve_exact(risky).length >= d[plain.start]


def _movingai(name: str, s: tuple[int, int], g: tuple[int, int], **kw: object):
    """A query in Moving AI cells (column, row from the top), grid 1 m, no threats, weight 0."""
    blocked = load_map(MAPS / name)
    h = blocked.shape[0]
    p = _problem(blocked, (float(s[0]), float(h - 1 - s[1])), (float(g[0]), float(h - 1 - g[1])),
                 **kw)  # fmt: skip
    return p, build_graph(p, 4.0)


def test_the_issue_den520d_query_no_longer_locks_into_the_wrong_corridor() -> None:
    # issue 11: (145, 30) -> (16, 146) ended 47-53 % above the optimum with the straight-line
    # guidance, whatever the budget; the obstacle-aware field guides round the walls
    p, g = _movingai("den520d.map", (145, 30), (16, 146))
    cfg = PlannerConfig(ants=12, iterations=40)
    # the defaults the issue measured: straight-line guidance, gamma 6, explorer gamma 2, and
    # no last re-routing pass (which alone repairs this query now; see test_planner_polish.py)
    old = dataclasses.replace(cfg, gf_guidance="progress", gf_gamma=6.0, gf_explore_gamma=2.0,
                              gf_final_window=0)  # fmt: skip
    before = plan(p, old, np.random.default_rng(0), graph=g)
    assert before.gap > 0.2  # the failure the issue reported, reproduced at this seed
    after = plan(p, cfg, np.random.default_rng(0), graph=g)
    assert after.solved and after.gap < 0.01


def test_with_threats_the_colony_improves_on_the_field_route() -> None:
    # w = 0.99 with threats next to the field's route: following the field alone (the bare
    # colony with almost greedy ants, no local search) is not optimal; the default colony is
    p, g = _movingai("den520d.map", (145, 30), (16, 146))
    opt = solve_exact(g)
    mid = g.path_xy(opt.nodes[len(opt.nodes) // 2 : len(opt.nodes) // 2 + 1])[0]
    threats = mid + np.array([[0.0, 1.5], [40.0, 30.0]])
    threats = threats[~p.blocked[threats[:, 1].astype(int), threats[:, 0].astype(int)]]
    p2 = dataclasses.replace(p, threats=threats, weight=0.99, safety_radius=1.0)
    g2 = build_graph(p2, 4.0)
    greedy = PlannerConfig(ants=1, iterations=1, gf_gamma=50.0, gf_local_search=False,
                           gf_explore_fraction=0.0)  # fmt: skip
    field_only = plan(p2, greedy, np.random.default_rng(0), graph=g2)
    colony = plan(p2, PlannerConfig(ants=12, iterations=60), np.random.default_rng(0), graph=g2)
    assert field_only.solved and colony.solved
    assert field_only.gap > 0.01
    assert colony.gap < field_only.gap / 2


def test_cached_per_graph_tables_do_not_change_the_plan() -> None:
    blocked = load_map(MAPS / "lak103d.map")
    free = np.flatnonzero(~blocked.reshape(-1))
    nx = blocked.shape[1]
    a, b = ((float(v % nx), float(v // nx)) for v in free[[10, -10]])
    p = _problem(blocked, a, b, threats=np.array([[20.0, 20.5]]), weight=0.9, safety_radius=1.0)
    g = build_graph(p, 4.0)
    cfg = PlannerConfig(ants=8, iterations=20)
    first = plan(p, cfg, np.random.default_rng(3), graph=g)
    again = plan(p, cfg, np.random.default_rng(3), graph=g)  # tables from the cache
    fresh = dataclasses.replace(g)  # a new graph object: tables rebuilt
    third = plan(p, cfg, np.random.default_rng(3), graph=fresh)
    np.testing.assert_array_equal(first.nodes, again.nodes)
    np.testing.assert_array_equal(first.nodes, third.nodes)


def test_field_guided_paths_obey_the_graph_and_are_deterministic() -> None:
    # on a maze with threats: connected, on free cells, clear of every threat by the safety
    # radius, and the same for the same seed whether the iterations run in one call or chunked
    from antpath.planner.cost import point_segment_distance

    p, g = _movingai("den520d.map", (145, 30), (16, 146))
    opt = solve_exact(g)
    mid = g.path_xy(opt.nodes[len(opt.nodes) // 3 : len(opt.nodes) // 3 + 1])[0]
    threats = mid + np.array([[0.0, 2.0], [-2.5, 0.0]])
    threats = threats[~p.blocked[threats[:, 1].astype(int), threats[:, 0].astype(int)]]
    p2 = dataclasses.replace(p, threats=threats, weight=0.9, safety_radius=1.5)
    g2 = build_graph(p2, 4.0)
    cfg = PlannerConfig(ants=8, iterations=30)
    res = plan(p2, cfg, np.random.default_rng(5), graph=g2)
    assert res.solved and g2.check_path(res.nodes) is None
    cols, rows = res.nodes % p2.nx, res.nodes // p2.nx
    assert not p2.blocked[rows, cols].any()
    w = res.waypoints
    for t in threats:
        assert point_segment_distance(t, w[:-1], w[1:]).min() >= p2.safety_radius - 1e-9
    again = plan(p2, cfg, np.random.default_rng(5), graph=g2, progress=lambda done, total: None)
    np.testing.assert_array_equal(res.nodes, again.nodes)
    assert again.cost == res.cost
