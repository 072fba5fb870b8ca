"""Passages narrower than the turning disc that do not lie along a grid axis: the second plan
with narrow turns, its straights through the passages and the check of the result."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from antpath.planner import PlannerConfig, Problem, build_graph, plan, smooth
from antpath.planner.body.clearance import clearance_field
from antpath.planner.body.footprint import Footprint, closest_pose
from antpath.planner.smoothing.drivable import turn_clear, undrivable, with_narrow_turns
from antpath.planner.smoothing.passages import through_passages

FP = Footprint(0.5, 0.4, 0.05)
RES = 0.02  # the floors of the slanted_door and bend fixtures (tests/conftest.py)
EXACT = PlannerConfig(algorithm="dijkstra")


def problem(blocked: np.ndarray, start=(1.5, 2.5), goal=(6.5, 2.5)) -> Problem:
    field = clearance_field(blocked, RES, (0.0, 0.0))
    return Problem(0.01, 0.01, RES, blocked, np.zeros((0, 2)), start, goal, footprint=FP,
                   clearance=field)  # fmt: skip


def test_a_turn_in_place_is_clear_in_the_open_and_not_in_a_corridor() -> None:
    open_floor = clearance_field(np.zeros((100, 100), dtype=bool), 0.05, (0.0, 0.0))
    assert turn_clear(open_floor, FP, np.array([2.5, 2.5]), 0.0, math.pi)
    corridor = np.ones((40, 80), dtype=bool)
    corridor[9:20, :] = False  # 0.55 m wide, centre line y = 0.725 m
    field = clearance_field(corridor, 0.05, (0.0, 0.0))
    xy = np.array([2.0, 0.725])
    assert turn_clear(field, FP, xy, 0.0, math.radians(3.0))  # a few degrees fit
    assert not turn_clear(field, FP, xy, 0.0, math.pi / 4)  # 45 degrees do not
    # the turn is checked the short way round: from 10 to -10 degrees is 20, not 340
    assert turn_clear(field, FP, xy, math.radians(2.0), math.radians(-2.0))


def test_the_turn_check_never_passes_a_pose_that_overlaps() -> None:
    corridor = np.ones((40, 80), dtype=bool)
    corridor[9:20, :] = False
    field = clearance_field(corridor, 0.05, (0.0, 0.0))
    rng = np.random.default_rng(3)
    for _ in range(40):
        xy = np.array([2.0, rng.uniform(0.6, 0.85)])
        h0, h1 = rng.uniform(-0.3, 0.3, 2)
        if turn_clear(field, FP, xy, h0, h1):
            heads = np.linspace(h0, h1, 200)
            _, d = closest_pose(field, FP.length, FP.width, np.repeat(xy[None], 200, 0), heads)
            assert d >= FP.margin - 1e-9


@pytest.mark.parametrize("angle", [25.0, 35.0])
def test_a_slanted_door_the_body_fits_through_gets_a_drivable_reference(
    angle: float, slanted_door
) -> None:
    p = problem(slanted_door(angle, 0.64))
    strict = plan(p, EXACT, np.random.default_rng(0))
    assert not strict.solved and "does not fit through" in strict.message
    g = build_graph(with_narrow_turns(p), EXACT.r_critical)
    res = plan(g.problem, EXACT, np.random.default_rng(0), graph=g)
    assert res.solved
    sm = smooth(g, res.waypoints)
    assert undrivable(g, sm) == []
    ref = sm.reference
    _, d = closest_pose(g.problem.field(), FP.length, FP.width,
                        np.column_stack((ref.x, ref.y)), ref.heading)  # fmt: skip
    assert d >= FP.margin - 1e-9
    # through the wall the reference runs slanted like the door (no axis run fits there)
    inside = np.abs(ref.x - 4.0) <= 0.3
    assert np.all(ref.heading[inside] > math.radians(5.0))


def test_a_bend_the_body_cannot_turn_in_is_refused_by_the_check(bend) -> None:
    p = problem(bend(0.56), goal=(7.0, 2.5))
    g = build_graph(with_narrow_turns(p), EXACT.r_critical)
    res = plan(g.problem, EXACT, np.random.default_rng(0), graph=g)
    assert res.solved  # a disc of the body's half-width passes the bend ...
    bad = undrivable(g, smooth(g, res.waypoints))
    assert bad and all(" at " in b or "straight" in b for b in bad)  # ... the body does not


def test_without_narrow_turns_the_plan_is_smoothed_as_before(slanted_door) -> None:
    p = problem(slanted_door(0.0, 0.64))  # along the x axis: the default rules pass it
    res = plan(p, EXACT, np.random.default_rng(0))
    assert res.solved
    g = build_graph(p, EXACT.r_critical)
    np.testing.assert_array_equal(through_passages(g, res.waypoints), res.waypoints)
    relaxed = build_graph(replace(p, footprint=replace(FP, narrow_turns=True)))
    assert relaxed.body is not None and relaxed.body.axes.max() == 0xF
