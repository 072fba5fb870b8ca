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
    "contacts",
    "reached_goal",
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
