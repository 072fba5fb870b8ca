"""The robot's body in the plan: radii, the disc cover, node and edge rules, the reasons."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.planner import ConfigError, PlannerConfig, Problem, build_graph, plan
from antpath.planner.body.clearance import clearance_field
from antpath.planner.body.footprint import Footprint, closest_pose, node_rules

FP = Footprint(0.5, 0.4, 0.05)


def test_radii_worked_by_hand() -> None:
    assert FP.inscribed == pytest.approx(0.25)
    assert FP.turning == pytest.approx(0.5 * math.hypot(0.5, 0.4) + 0.05)
    with pytest.raises(ConfigError, match=r"robot\.clearance"):
        Footprint(0.5, 0.4, -0.01)


def test_the_cover_covers_the_rectangle_and_sticks_out_little() -> None:
    centres, r = FP.cover()
    rng = np.random.default_rng(0)
    pts = rng.uniform((-0.25, -0.2), (0.25, 0.2), (5000, 2))
    d = np.min(np.hypot(*(pts[:, None, :] - centres[None, :, :]).transpose(2, 0, 1)), axis=1)
    assert np.all(d <= r + 1e-12)  # every point of the body is inside a disc
    side = np.max(np.abs(centres[:, 1])) + r - 0.2
    assert 0.0 < side <= 0.01 * 0.5 + 1e-12  # sideways excess within COVER_TOL x max(L, W)


def _wall_field() -> object:
    b = np.zeros((100, 100), dtype=bool)
    b[:, 60:] = True  # a wall from x = 3.0 m on (0.05 m cells)
    return clearance_field(b, 0.05, (0.0, 0.0))


def test_body_clear_and_clearance_beside_a_wall() -> None:
    field = _wall_field()
    side = np.array([np.pi / 2])  # heading along the wall: the side faces it
    # side at x + 0.2: 0.05 m margin needs the centre at x <= 2.75
    assert FP.body_clear(field, np.array([[2.74, 2.5]]), side)[0]
    assert not FP.body_clear(field, np.array([[2.77, 2.5]]), side)[0]
    head_on = np.array([0.0])  # the front (x + 0.25) faces it; the cover's end discs stick
    # out 0.046 m beyond it (the check is conservative there, never the other way)
    assert FP.body_clear(field, np.array([[2.65, 2.5]]), head_on)[0]
    assert not FP.body_clear(field, np.array([[2.69, 2.5]]), head_on)[0]
    assert not FP.body_clear(field, np.array([[2.72, 2.5]]), head_on)[0]
    xy = np.array([[2.0, 2.5], [2.5, 2.5], [2.8, 2.5]])
    i, d = closest_pose(field, 0.5, 0.4, xy, np.zeros(3))
    assert i == 2 and d == 0.0  # the front overlaps the wall
    assert closest_pose(field, 0.5, 0.4, xy[:2], np.zeros(2))[1] == pytest.approx(0.25, abs=3e-3)


def test_narrow_nodes_keep_one_axis_along_the_passage() -> None:
    # a corridor 0.6 m wide along x (cells 0.05 m): the body fits only driving along it
    b = np.ones((40, 80), dtype=bool)
    b[14:26, :] = False  # y from 0.7 to 1.3 m
    field = clearance_field(b, 0.05, (0.0, 0.0))
    xy = np.array([[2.025, 1.025], [2.025, 0.775]])
    rules = node_rules(field, FP, xy, 0.05)
    assert rules.usable.tolist() == [True, False]  # 0.275 m >= 0.25; 0.025 m too close
    assert not rules.wide[0] and rules.axis[0] == 0  # narrow, E-W only


def _door_problem(door: float, grid: float = 0.05) -> Problem:
    """Two rooms (4 x 5 m each, 0.05 m cells) and a wall at x = 3.9-4.1 m with one door."""
    b = np.zeros((100, 160), dtype=bool)
    b[:, 78:82] = True
    half = round(door / 0.05 / 2)
    b[50 - half : 50 + half, 78:82] = False
    b[[0, -1], :] = True
    b[:, [0, -1]] = True
    field = clearance_field(b, 0.05, (0.0, 0.0))
    k = round(grid / 0.05)
    nodes = b.reshape(100 // k, k, 160 // k, k).any(axis=(1, 3))
    return Problem(xmin=grid / 2, ymin=grid / 2, grid=grid, blocked=nodes,
                   threats=np.zeros((0, 2)), start=(1.525, 2.525), goal=(6.475, 2.525),
                   footprint=FP, clearance=field)  # fmt: skip


@pytest.mark.slow
def test_a_door_narrower_than_the_robot_is_no_path_with_the_reason() -> None:
    cfg = PlannerConfig(algorithm="dijkstra")
    res = plan(_door_problem(0.3), cfg, np.random.default_rng(0))
    assert res.status == "no_path"
    assert "the robot does not fit through" in res.message
    assert "0.50 m wide" in res.message and "widest passage" in res.message
    ok = plan(_door_problem(0.6), cfg, np.random.default_rng(0))
    assert ok.solved
    # through the door the path runs straight along x (narrow nodes: one axis)
    w = ok.waypoints
    inside = (w[:, 0] > 3.7) & (w[:, 0] < 4.3)
    assert inside.any() and np.ptp(w[inside, 1]) == 0.0


def test_a_start_where_the_body_cannot_turn_is_refused_with_the_nearest_fit() -> None:
    p = _door_problem(1.0)
    bad = Problem(xmin=p.xmin, ymin=p.ymin, grid=p.grid, blocked=p.blocked,
                  threats=np.zeros((0, 2)), start=(3.725, 2.025), goal=p.goal,
                  footprint=FP, clearance=p.clearance)  # fmt: skip
    with pytest.raises(ConfigError, match=r"needs 0\.37 m to turn in place") as err:
        build_graph(bad)
    assert err.value.field == "map.start" and "nearest point where the robot fits" in str(err.value)


def test_a_point_robot_problem_plans_as_before() -> None:
    p = _door_problem(0.3)
    point = Problem(xmin=p.xmin, ymin=p.ymin, grid=p.grid, blocked=p.blocked,
                    threats=np.zeros((0, 2)), start=p.start, goal=p.goal)  # fmt: skip
    g = build_graph(point)
    assert g.body is None
    assert plan(point, PlannerConfig(algorithm="dijkstra"), np.random.default_rng(0)).solved


def test_an_end_where_the_body_turns_snaps_to_a_node_where_it_turns_too() -> None:
    # a wall over x = 3.9-4.1 m (0.05 m cells), nodes 0.25 m apart at x = 0.125 + 0.25 k
    b = np.zeros((100, 160), dtype=bool)
    b[:, 78:82] = True
    field = clearance_field(b, 0.05, (0.0, 0.0))
    nodes = np.zeros((20, 32), dtype=bool)

    def end(x: float) -> tuple[float, float]:
        p = Problem(0.125, 0.125, 0.25, nodes, np.zeros((0, 2)), (1.125, 2.625), (x, 2.625),
                    footprint=FP, clearance=field)  # fmt: skip
        return tuple(p.node_xy(p.end_node(p.goal)))

    # 4.48 m is 0.38 m from the wall (the body turns there); its nearest node, 4.375 m, is
    # 0.275 m from it (it does not): the goal goes to 4.625 m, 0.145 m away, within G
    assert FP.turning < 4.48 - 4.1 and 4.375 - 4.1 < FP.turning
    assert end(4.48) == pytest.approx((4.625, 2.625))
    # where the body cannot turn at the point itself, the nearest node stays (and is refused)
    assert end(4.43) == pytest.approx((4.375, 2.625))
    # a node where it turns already is kept, and a point-robot problem snaps as before
    assert end(4.7) == pytest.approx((4.625, 2.625))
    p = Problem(0.125, 0.125, 0.25, nodes, np.zeros((0, 2)), (1.125, 2.625), (4.48, 2.625))
    assert tuple(p.node_xy(p.end_node(p.goal))) == pytest.approx((4.375, 2.625))


def test_an_end_where_the_body_cannot_turn_is_refused_whatever_node_it_snaps_to() -> None:
    # a wall over x = 3.9-4.1 m (0.05 m cells); a goal at x = 4.43 m is 0.33 m from it, short
    # of the 0.37 m the body needs to turn; at G = 0.25 m its nearest node (4.375 m) is
    # nearer the wall, at G = 0.1 m the node 4.45 m is too, but on a grid whose nearest node
    # has room (x = 4.5 m at G = 0.5 m) the goal was accepted: the point itself decides
    b = np.zeros((100, 160), dtype=bool)
    b[:, 78:82] = True
    field = clearance_field(b, 0.05, (0.0, 0.0))
    assert 4.43 - 4.1 < FP.turning < 4.5 - 4.1
    for grid, x0 in ((0.25, 0.125), (0.5, 0.0)):
        n = round(8.0 / grid)
        p = Problem(x0, x0, grid, np.zeros((n // 2, n), dtype=bool), np.zeros((0, 2)),
                    (1.0, 2.0), (4.43, 2.0), footprint=FP, clearance=field)  # fmt: skip
        with pytest.raises(ConfigError) as err:
            build_graph(p)
        assert err.value.field == "map.goal"
        assert "the goal (4.43, 2) is 0.33 m from the nearest wall" in str(err.value)
        assert "needs 0.37 m to turn in place" in str(err.value)
    # a goal with room passes on the same grids
    for grid, x0 in ((0.25, 0.125), (0.5, 0.0)):
        n = round(8.0 / grid)
        p = Problem(x0, x0, grid, np.zeros((n // 2, n), dtype=bool), np.zeros((0, 2)),
                    (1.0, 2.0), (4.6, 2.0), footprint=FP, clearance=field)  # fmt: skip
        assert build_graph(p).goal >= 0
