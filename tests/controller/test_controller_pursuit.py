"""Pure-pursuit geometry and the regulated tracker on hand-made paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from antpath.controller.config import ControllerConfig
from antpath.controller.errors import ConfigError
from antpath.controller.pursuit import (
    DONE,
    O_LX,
    O_LY,
    O_V,
    O_W,
    ROTATE,
    T_PHASE,
    TrackPath,
    curvature,
    pursue,
    pursuit_params,
    tracker_state,
    turn_angles,
    wheel_setpoints,
)
from hypothesis import given, settings
from hypothesis import strategies as st

finite = st.floats(-50, 50, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(finite, finite, st.floats(-math.pi, math.pi), st.floats(0.1, 5.0), st.floats(-3.0, 3.0))
def test_curvature_is_two_sin_alpha_over_distance(
    x: float, y: float, heading: float, dist: float, alpha: float
) -> None:
    tx, ty = x + dist * math.cos(heading + alpha), y + dist * math.sin(heading + alpha)
    assert curvature(x, y, heading, tx, ty) == pytest.approx(
        2.0 * math.sin(alpha) / dist, rel=1e-9, abs=1e-9
    )


def test_turn_angles_of_a_grid_path() -> None:
    p = np.array([[0, 0], [2, 0], [2, 2], [4, 4], [4, 6]], float)
    np.testing.assert_allclose(turn_angles(p), [0, math.pi / 2, -math.pi / 4, math.pi / 4, 0])


def test_sharp_corners_are_stops_and_collinear_vertices_are_not() -> None:
    cfg = ControllerConfig()
    p = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [3, 2]], float)
    path = TrackPath.from_waypoints(p, cfg)
    assert path.stops.tolist() == [2, 3, 4]
    assert np.isinf(path.vlim).all()


def tick(
    path: TrackPath, state: np.ndarray, pose: tuple[float, float, float], cfg: ControllerConfig
):
    out = np.zeros(6)
    pursue(
        path.points,
        path.cum,
        path.heading,
        path.vlim,
        path.stops,
        state,
        *pose,
        pursuit_params(cfg),
        out,
    )
    return out


def test_straight_path_on_line_drives_straight_and_accelerates_gently() -> None:
    cfg = ControllerConfig()
    path = TrackPath.from_waypoints(np.array([[0.0, 0.0], [10.0, 0.0]]), cfg)
    s = tracker_state()
    out = tick(path, s, (1.0, 0.0, 0.0), cfg)
    assert out[O_W] == pytest.approx(0.0, abs=1e-12)
    assert out[O_V] == pytest.approx(cfg.accel / cfg.control_rate)
    assert out[O_LX] == pytest.approx(1.0 + cfg.lookahead_min) and out[O_LY] == 0.0


def test_offset_robot_steers_back_with_pure_pursuit_curvature() -> None:
    cfg = ControllerConfig()
    path = TrackPath.from_waypoints(np.array([[0.0, 0.0], [10.0, 0.0]]), cfg)
    s = tracker_state()
    s[3] = 1.0  # moving at 1 m/s: lookahead 0.5 m
    out = tick(path, s, (2.0, 0.1, 0.0), cfg)
    L = cfg.lookahead(1.0)
    tx, ty = out[O_LX], out[O_LY]
    assert (tx, ty) == pytest.approx((2.0 + L, 0.0))
    d2 = L**2 + 0.1**2
    assert out[O_W] / out[O_V] == pytest.approx(2.0 * -0.1 / d2)


def test_stop_corner_turns_in_place_then_goal_stops() -> None:
    cfg = ControllerConfig()
    path = TrackPath.from_waypoints(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]), cfg)
    s = tracker_state()
    out = tick(path, s, (2.0 - 0.001, 0.0, 0.0), cfg)
    assert s[T_PHASE] == ROTATE and out[O_V] == 0.0 and out[O_W] > 0.0
    tick(path, s, (2.0, 0.0, math.pi / 2), cfg)
    assert s[T_PHASE] != ROTATE
    tick(path, s, (2.0, 2.0 - 0.001, math.pi / 2), cfg)
    assert s[T_PHASE] == DONE


def test_wheel_setpoints_keep_curvature_when_saturated() -> None:
    wl, wr = wheel_setpoints(2.0, 4.0, 0.2, 0.1, 1.0)
    vl, vr = wl * 0.1, wr * 0.1
    assert max(abs(vl), abs(vr)) == pytest.approx(1.0)
    omega, v = (vr - vl) / 0.4, (vr + vl) / 2
    assert omega / v == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"cruise_speed": 0.0}, "controller.cruise_speed"),
        ({"lookahead_min": 1.0, "lookahead_max": 0.5}, "controller.lookahead_max"),
        ({"corner_angle": 4.0}, "controller.corner_angle"),
        ({"wheel_kp": 0.1}, "controller.wheel_kp"),
        ({"control_rate": math.inf}, "controller.control_rate"),
    ],
)
def test_controller_config_rejects_out_of_range(kwargs: dict, field: str) -> None:
    with pytest.raises(ConfigError) as err:
        ControllerConfig(**kwargs)
    assert err.value.field == field
