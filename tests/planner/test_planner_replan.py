"""``planner.replan``: graph updates equal a rebuild, re-rooting, warm starts and the
stall stop."""

from __future__ import annotations

import pickle
from dataclasses import replace

import numpy as np
import pytest

from antpath.planner import PlannerConfig, Problem, build_graph, load_map, plan
from antpath.planner.replan import (
    add_threats,
    block_cells,
    cells_under,
    escape_node,
    link_leaves,
    map_pheromone,
    remove_threats,
    snap_start,
    with_start,
)
from antpath.planner.result import Pheromone
from antpath.scenarios.config.loader import DATA_DIR

TABLE1 = np.array(
    [[2, 25], [11, 29], [12, 20], [13, 30], [16, 32], [16, 39],
     [20, 38], [21, 27], [22, 32], [24, 19], [28, 37], [37, 34]], dtype=float,
)  # fmt: skip
FIELDS = ("eps", "usable", "nbr", "length", "threat", "cost")


def table1(weight: float = 0.99) -> Problem:
    return Problem.from_bounds(
        (0, 0, 40, 40), 2.0, threats=TABLE1, start=(0, 0), goal=(40, 40), weight=weight,
        safety_radius=1.0,
    )  # fmt: skip


def random64() -> Problem:
    blocked = load_map(DATA_DIR / "maps" / "random-64-64-20.map")
    return Problem(
        xmin=0.0, ymin=0.0, grid=1.25, blocked=blocked, threats=TABLE1 * 1.5, start=(6.25, 6.25),
        goal=(73.75, 73.75), weight=0.9, safety_radius=1.0,
    )  # fmt: skip


def assert_same_graph(a, b) -> None:
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)
    np.testing.assert_array_equal(a.problem.threats, b.problem.threats)
    np.testing.assert_array_equal(a.problem.blocked, b.problem.blocked)


@pytest.mark.parametrize("make", [table1, random64])
@pytest.mark.parametrize("point", [(24.3, 30.1), (10.0, 10.0), (31.0, 7.7)])
def test_add_threat_equals_rebuild_bit_for_bit(make, point) -> None:
    p = make()
    g = build_graph(p, 4.0)
    updated = add_threats(g, [point])
    rebuilt = build_graph(replace(p, threats=np.vstack([p.threats, point])), 4.0)
    assert_same_graph(updated, rebuilt)
    # the new threat removed something: its node neighbourhood is unusable
    assert updated.usable.sum() < g.usable.sum()


def test_two_threats_at_once_equal_two_updates() -> None:
    g = build_graph(table1(), 4.0)
    pts = [(24.3, 30.1), (8.2, 14.9)]
    assert_same_graph(add_threats(g, pts), add_threats(add_threats(g, pts[:1]), pts[1:]))


@pytest.mark.parametrize("rect", [(10, 10, 14, 14), (2.5, 2.5, 3.5, 6.0), (30, 2, 40, 3)])
def test_block_equals_rebuild(rect) -> None:
    p = table1()
    g = build_graph(p, 4.0)
    updated = block_cells(g, rect)
    rebuilt = build_graph(replace(p, blocked=updated.problem.blocked), 4.0)
    assert_same_graph(updated, rebuilt)


def test_cells_under_worked_example() -> None:
    g = build_graph(table1(), 4.0)  # grid 2 m: cell of node (c, r) spans 2c +- 1 m
    mask = cells_under(g, (2.5, 0.2, 5.5, 0.8))
    # x in (2.5, 5.5) overlaps the cells of columns 1 (1..3), 2 (3..5) and 3 (5..7); y in row 0
    assert sorted(zip(*np.nonzero(mask), strict=True)) == [(0, 1), (0, 2), (0, 3)]


def test_remove_undoes_add() -> None:
    g = build_graph(random64(), 4.0)
    added = add_threats(g, [(40.1, 40.3)])
    assert_same_graph(remove_threats(added, [len(TABLE1)]), g)


def test_snap_start_prefers_clear_node_ahead() -> None:
    g = build_graph(table1(), 4.0)
    # robot at (5.1, 4.9): score distance + grid (1 - cos bearing); heading +x:
    # (6, 4): 1.273 + 2 (1 - 0.707) = 1.86, (6, 6): 1.421 + 2 (1 - 0.633) = 2.15, so (6, 4);
    # heading -x: (4, 4): 1.421 + 2 (1 - 0.774) = 1.87 beats (4, 6): 1.556 + 0.586 = 2.14
    node, clear = snap_start(g, (5.1, 4.9, 0.0))
    assert clear
    np.testing.assert_allclose(g.problem.node_xy(node), [6.0, 4.0])
    node, _ = snap_start(g, (5.1, 4.9, np.pi))
    np.testing.assert_allclose(g.problem.node_xy(node), [4.0, 4.0])


def test_snap_start_skips_links_through_a_safety_zone() -> None:
    g = add_threats(build_graph(table1(), 4.0), [(7.0, 5.0)])
    node, clear = snap_start(g, (5.0, 5.0, 0.0))
    assert clear
    xy = g.problem.node_xy(node)
    assert g.usable[node]
    assert xy[0] <= 6.0  # not through the new threat's zone on the right


def test_escape_node_leads_away_from_the_zone_the_robot_is_in() -> None:
    # a post dropped 0.62 m ahead of a robot at (7.06, 7.06) heading +45 deg: no clear link
    g = add_threats(build_graph(table1(), 4.0), [(7.5, 7.5)])
    pose = (7.06, 7.06, np.pi / 4)
    assert not snap_start(g, pose)[1]
    # leading away ((b - a) . (post - a) <= 0) and usable: (8, 6) and (6, 8) score
    # 1.417 + 2 (1 + 0.06) = 3.54 (a tie, the lower row first), (6, 6) 1.499 + 4 = 5.50,
    # (8, 4) 3.20 + 2.94 = 6.14; (8, 8) is 0.71 m from the post, (10, 6) leads towards it
    node = escape_node(g, pose)
    np.testing.assert_allclose(g.problem.node_xy(node), [8.0, 6.0])
    a = np.array(pose[:2])
    for b, ok in (((8.0, 6.0), True), ((6.0, 6.0), True), ((10.0, 6.0), False)):
        assert link_leaves(g, a, np.array(b)) is ok
    q = a + np.linspace(0.0, 1.0, 50)[:, None] * (g.problem.node_xy(node) - a)
    assert np.all(np.diff(np.hypot(*(q - (7.5, 7.5)).T)) > 0.0)  # away all along


def test_escape_node_none_when_every_way_out_is_blocked() -> None:
    g = add_threats(build_graph(table1(), 4.0), [(6.6, 0.6)])
    pose = (6.0, 0.0, 0.0)
    assert escape_node(g, pose) >= 0  # backwards along y = 0
    boxed = block_cells(g, (0.5, 0.0, 4.8, 10.0))  # every cell behind the robot
    assert escape_node(boxed, pose) == -1
    assert not link_leaves(boxed, np.array(pose[:2]), np.array([4.0, 0.0]))


def test_with_start_reroots() -> None:
    g = build_graph(table1(), 4.0)
    node = g.problem.node_of((10.0, 4.0))
    h = with_start(g, node)
    assert h.start == node and h.problem.start == (10.0, 4.0)
    assert h.goal == g.goal and h.nbr is g.nbr
    res = plan(h.problem, PlannerConfig(iterations=10), np.random.default_rng(1), graph=h)
    assert res.solved and res.nodes[0] == node and h.check_path(res.nodes) is None


def test_map_pheromone_drops_unusable_edges_and_clips() -> None:
    g = build_graph(table1(), 4.0)
    res = plan(g.problem, PlannerConfig(iterations=20), np.random.default_rng(2), graph=g)
    ph = res.final_pheromone
    assert ph is not None and ph.tau.shape == g.nbr.shape
    assert np.all(ph.tau[g.nbr < 0] == 0.0)
    assert np.all((ph.tau[g.nbr >= 0] >= ph.tau_min) & (ph.tau[g.nbr >= 0] <= ph.tau_max))
    g2 = add_threats(g, [(20.0, 20.3)])
    big = Pheromone(np.where(g.nbr >= 0, 10 * ph.tau_max, 0.0), ph.tau_min, ph.tau_max)
    m = map_pheromone(big, g2)
    lost = (g.nbr >= 0) & (g2.nbr < 0)
    assert lost.any() and np.all(m.tau[lost] == 0.0)
    assert np.all(m.tau[g2.nbr >= 0] == ph.tau_max)  # clipped to the bounds
    with pytest.raises(ValueError, match="cannot map"):
        map_pheromone(Pheromone(np.zeros((3, 8)), 0.0, 1.0), g2)


def test_final_pheromone_is_built_at_first_read_from_that_run_only() -> None:
    # the table is built lazily from the run's own state: a later run on the same graph
    # (which the lazy table must not see) leaves it as it was, and it is built once
    g = build_graph(table1(), 4.0)
    first = plan(g.problem, PlannerConfig(iterations=20), np.random.default_rng(2), graph=g)
    second = plan(g.problem, PlannerConfig(iterations=20), np.random.default_rng(9), graph=g)
    blob = pickle.dumps(second)  # a result pickles with its table not built yet
    ph1, ph2 = first.final_pheromone, second.final_pheromone
    assert ph1 is not None and ph2 is not None and callable(ph1.source)
    assert "tau" not in vars(ph1)  # not built yet
    t1 = ph1.tau
    assert t1 is ph1.tau  # built once
    assert not np.array_equal(t1, ph2.tau)  # each run's own state
    eager = Pheromone(t1.copy(), ph1.tau_min, ph1.tau_max)
    assert eager.tau is eager.source
    assert np.array_equal(pickle.loads(blob).final_pheromone.tau, ph2.tau)


def test_warm_start_keeps_the_remaining_plan_when_nothing_changed() -> None:
    # the warm pheromone already marks the optimal remainder: the first iteration finds it
    p = table1()
    g = build_graph(p, 4.0)
    cfg = PlannerConfig(max_nodes=30)
    first = plan(p, cfg, np.random.default_rng(5), graph=g)
    node = int(first.nodes[len(first.nodes) // 2])
    h = with_start(g, node)
    warm = plan(h.problem, cfg, np.random.default_rng(6), graph=h,
                warm=map_pheromone(first.final_pheromone, h))  # fmt: skip
    assert warm.solved and abs(warm.gap) < 1e-9
    assert warm.best_iteration <= 2


def test_stall_stops_early_and_is_deterministic() -> None:
    p = table1()
    g = build_graph(p, 4.0)
    cfg = PlannerConfig(iterations=145, max_nodes=30)
    a = plan(p, cfg, np.random.default_rng(7), graph=g, stall=20)
    b = plan(p, cfg, np.random.default_rng(7), graph=g, stall=20)
    full = plan(p, cfg, np.random.default_rng(7), graph=g)
    n = len(a.history.best_cost)
    assert 20 < n < 145 and len(full.history.best_cost) == 145
    np.testing.assert_array_equal(a.nodes, b.nodes)
    # the stopped run is the full run's prefix (chunking does not change the random streams)
    np.testing.assert_array_equal(a.history.best_cost, full.history.best_cost[:n])
    h = a.history.best_cost
    assert h[-1] >= h[-21] * (1 - 1e-4)


#: Half the diagonal of the default robot (0.5 m x 0.4 m): the disc it sweeps, m.
FOOTPRINT = 0.5 * np.hypot(0.5, 0.4)


def _clip_case() -> tuple:
    # driving +x along y = 4, stopped at (5.9, 4) by a post dropped at (6.3, 4.5) as the cell
    # of node (6, 2) is blocked (tests/scenarios/test_escape.py drives it): the straight to
    # node (8, 2) passes 0.034 m from that cell's corner (7, 3), its centre outside the cell
    p = Problem.from_bounds((0, 0, 20, 10), 2.0, threats=[(15.0, 9.0)], start=(0, 4),
                            goal=(20, 4), safety_radius=1.0)  # fmt: skip
    g = block_cells(add_threats(build_graph(p, 4.0), [(6.3, 4.5)]), (5.2, 1.2, 6.8, 2.8))
    return g, (5.9, 4.0, 0.0)


def test_an_escape_straight_is_checked_for_the_robot_s_footprint_against_a_block() -> None:
    g, pose = _clip_case()
    a = np.array(pose[:2])
    b = np.array([8.0, 2.0])
    u = (b - a) / np.hypot(*(b - a))
    corner = np.array([7.0, 3.0]) - a
    assert abs(corner[0] * u[1] - corner[1] * u[0]) < 0.04  # the robot's side hits the corner
    assert link_leaves(g, a, b)  # the centre line alone: accepted (the old check)
    np.testing.assert_allclose(g.problem.node_xy(escape_node(g, pose)), [8.0, 2.0])
    assert not link_leaves(g, a, b, FOOTPRINT)
    node = escape_node(g, pose, footprint=FOOTPRINT)
    np.testing.assert_allclose(g.problem.node_xy(node), [4.0, 4.0])  # straight back
    assert link_leaves(g, a, np.array([4.0, 4.0]), FOOTPRINT)


def test_an_escape_straight_keeps_the_footprint_out_of_another_safety_zone() -> None:
    # no block; a second threat 1.15 m from the straight to (8, 2): its centre line outside
    # the threat's safety zone (1 m), the robot's side 0.17 m inside; 1.85 m from both ends
    g, pose = _clip_case()
    a, b = np.array(pose[:2]), np.array([8.0, 2.0])
    n = np.array([(b - a)[1], -(b - a)[0]]) / np.hypot(*(b - a))  # towards (6, 2)
    t = 0.5 * (a + b) + 1.15 * n
    assert np.hypot(*(t - a)) > 1.8 and np.hypot(*(t - b)) > 1.8
    p = replace(g.problem, blocked=np.zeros_like(g.problem.blocked))
    g2 = add_threats(add_threats(build_graph(p, 4.0), [(6.3, 4.5)]), [t])
    assert g2.usable[g2.problem.node_of((8.0, 2.0))]
    assert link_leaves(g2, a, b) and not link_leaves(g2, a, b, FOOTPRINT)
    assert link_leaves(g2, a, np.array([4.0, 4.0]), FOOTPRINT)


def test_an_escape_straight_may_keep_as_close_to_a_wall_as_its_ends_are() -> None:
    # a 0.5 m grid, finer than the robot: a node beside a blocked row is 0.25 m from it, less
    # than the footprint (0.32 m); a straight along the row at that distance is a way out
    # (the footprint is asked only as far as the ends allow). A straight past a blocked cell
    # standing out of the row, 0.75 m from it at both ends, its centre 0.25 m from that cell
    # at its middle, is not (the centre line alone: accepted)
    blocked = np.zeros((9, 21), bool)
    blocked[0, :] = True  # the row y = 0 (its cells' edge at y = 0.25)
    blocked[1, 8] = True  # the cell of (4, 0.5): [3.75, 4.25] x [0.25, 0.75]
    p = Problem(0.0, 0.0, 0.5, blocked, np.empty((0, 2)), (1.0, 2.0), (9.0, 2.0))
    g = build_graph(p, 0.0)
    assert link_leaves(g, np.array([1.0, 0.5]), np.array([3.0, 0.5]), FOOTPRINT)
    a, b = np.array([3.0, 1.0]), np.array([5.0, 1.0])
    assert link_leaves(g, a, b) and not link_leaves(g, a, b, FOOTPRINT)
    a, b = np.array([3.0, 1.5]), np.array([5.0, 1.5])  # 0.75 m from that cell
    assert link_leaves(g, a, b, FOOTPRINT)
