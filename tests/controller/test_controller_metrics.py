"""Metric definitions on hand-made trajectories."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.controller.metrics import (
    corner_points,
    cross_track,
    min_clearance,
    steady_state_mask,
    tracking_metrics,
)

KEYS = {
    "rms_m",
    "max_m",
    "steady_state_m",
    "final_error_m",
    "time_to_goal_s",
    "distance_m",
    "energy_j",
    "min_clearance_m",
    "min_wall_clearance_m",
    "contacts",
    "reached_goal",
    "speed_deviation",
    "plan_deviation_max_m",
    "corner_overshoot_m",
    "time_overhead",
}


def test_known_offset_gives_that_rms_and_max() -> None:
    line = np.array([[0.0, 0.0], [10.0, 0.0]])
    x = np.linspace(0.0, 10.0, 101)
    xy = np.column_stack((x, np.full_like(x, 0.05)))
    m = tracking_metrics(np.arange(101) * 0.1, xy, np.linspace(0, 5, 101), line, 0.5, 100, True, 0)
    assert m.rms_m == pytest.approx(0.05)
    assert m.max_m == pytest.approx(0.05)
    assert m.steady_state_m == pytest.approx(0.05)  # a straight line has no corners
    assert m.final_error_m == pytest.approx(0.05)
    assert m.time_to_goal_s == pytest.approx(10.0)
    assert m.distance_m == pytest.approx(10.0)
    assert m.energy_j == pytest.approx(5.0)
    assert set(m.to_dict()) == KEYS


def test_half_offset_rms_is_root_mean_square() -> None:
    line = np.array([[0.0, 0.0], [10.0, 0.0]])
    xy = np.array([[1.0, 0.0], [2.0, 0.3], [3.0, -0.4], [4.0, 0.0]])
    e = cross_track(xy, line)
    np.testing.assert_allclose(e, [0.0, 0.3, 0.4, 0.0])
    m = tracking_metrics(np.arange(4.0), xy, np.zeros(4), line, 0.5, 3, True, 0)
    assert m.rms_m == pytest.approx(math.sqrt((0.09 + 0.16) / 4))


def test_cross_track_uses_the_nearest_point_of_any_segment() -> None:
    corner = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    np.testing.assert_allclose(
        cross_track([[2.5, 1.0], [2.3, -0.4], [1.0, 1.0]], corner), [0.5, 0.5, 1.0]
    )


def test_steady_state_excludes_one_lookahead_around_corners() -> None:
    corner = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    assert corner_points(corner).tolist() == [[2.0, 0.0]]
    assert corner_points([[0, 0], [1, 1], [2, 2]]).shape == (0, 2)
    xy = np.array([[0.5, 0.01], [1.7, 0.01], [2.01, 0.5], [2.01, 1.5]])
    np.testing.assert_array_equal(steady_state_mask(xy, corner, 0.6), [True, False, False, True])
    m = tracking_metrics(np.arange(4.0), xy, np.zeros(4), corner, 0.6, 3, True, 0)
    assert m.steady_state_m == pytest.approx(0.01)


def test_unreached_goal_has_no_time_and_counts_all_samples() -> None:
    line = np.array([[0.0, 0.0], [10.0, 0.0]])
    xy = np.array([[0.0, 0.0], [1.0, 0.2]])
    m = tracking_metrics([0.0, 1.0], xy, [0.0, 1.0], line, 0.5, 1, False, 2)
    assert math.isnan(m.time_to_goal_s) and not m.reached_goal and m.contacts == 2
    assert m.max_m == pytest.approx(0.2)
    assert m.final_error_m == pytest.approx(math.hypot(9.0, 0.2))


def test_min_clearance_to_post_surface() -> None:
    assert min_clearance([[0.0, 0.0], [1.0, 0.0]], [[3.0, 0.0], [1.0, 5.0]], 0.3) == pytest.approx(
        1.7
    )
    assert min_clearance([[0.0, 0.0]], np.zeros((0, 2)), 0.3) == math.inf


def test_speed_deviation_plan_deviation_and_overshoot_by_hand() -> None:
    # a corner (0,0)-(2,0)-(2,2) turning left; the robot swings 0.1 m wide (outside, +x)
    corner = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [2.05, 0.05], [2.1, 0.6], [2.0, 1.5], [2.0, 2.0]])
    t = np.arange(6.0)
    v = np.array([0.0, 1.0, 1.04, 0.97, 1.0, 0.0])
    expected = np.array([False, True, True, True, True, False])
    plan = np.array([[0.0, 0.0], [2.0, 2.0]])  # a straight plan: deviation of the corner path
    m = tracking_metrics(t, xy, np.zeros(6), corner, 0.7, 5, True, 0, speed=v,
                         cruise_expected=expected, cruise=1.0, plan=plan)  # fmt: skip
    assert m.speed_deviation == pytest.approx(0.04)
    # (2.1, 0.6) is 0.1 m outside the second segment, within 0.7 m of the corner vertex
    assert m.corner_overshoot_m == pytest.approx(0.1)
    # farthest from the diagonal: (2.05, 0.05) at |2.05 - 0.05| / sqrt(2)
    assert m.plan_deviation_max_m == pytest.approx(2.0 / math.sqrt(2.0))
    assert m.time_overhead == pytest.approx(5.0 / 4.0 - 1.0)


def test_speed_deviation_counts_only_after_the_robot_reached_cruise() -> None:
    line = np.array([[0.0, 0.0], [10.0, 0.0]])
    xy = np.column_stack((np.linspace(0, 10, 5), np.zeros(5)))
    v = np.array([0.5, 0.98, 0.995, 1.01, 0.0])
    m = tracking_metrics(np.arange(5.0), xy, np.zeros(5), line, 0.5, 4, True, 0, speed=v,
                         cruise_expected=np.ones(5, bool), cruise=1.0)  # fmt: skip
    # from the first sample at >= 99 % of cruise (index 2) to the end, the last sample (0 m/s)
    # included because it is marked as expected to be at cruise
    assert m.speed_deviation == pytest.approx(1.0)
    expected = np.array([True, True, True, True, False])
    m = tracking_metrics(np.arange(5.0), xy, np.zeros(5), line, 0.5, 4, True, 0, speed=v,
                         cruise_expected=expected, cruise=1.0)  # fmt: skip
    assert m.speed_deviation == pytest.approx(0.01)


def test_cross_track_on_a_long_dense_path_matches_brute_force() -> None:
    rng = np.random.default_rng(0)
    s = np.linspace(0, 40, 800)
    path = np.column_stack((s, np.sin(s / 3.0)))
    xy = path[rng.integers(0, 800, 300)] + rng.normal(0, 0.05, (300, 2))
    a, d = path[:-1], np.diff(path, axis=0)
    q = xy[:, None, :] - a[None]
    tt = np.clip(np.einsum("tij,ij->ti", q, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    brute = np.min(np.hypot(*(q - tt[..., None] * d).transpose(2, 0, 1)), axis=1)
    np.testing.assert_allclose(cross_track(xy, path), brute, atol=1e-12)
