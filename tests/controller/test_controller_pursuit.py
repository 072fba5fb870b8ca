"""Pure-pursuit geometry and the regulated tracker on hand-made paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.controller.config import ControllerConfig
from antpath.controller.errors import ConfigError
from antpath.controller.pursuit import (
    Pose,
    PurePursuit,
    TrackPath,
    curvature,
    speed_profile,
    turn_angles,
    wheel_setpoints,
)
from antpath.planner.smoothing.reference import Reference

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


STOP_TURN = ControllerConfig(corners="stop-turn")


def polyline(points) -> Reference:
    return Reference.from_polyline(np.asarray(points, dtype=float))


def test_straight_path_on_line_drives_straight_and_accelerates_gently() -> None:
    for cfg in (STOP_TURN, ControllerConfig()):
        pp = PurePursuit(polyline([[0.0, 0.0], [10.0, 0.0]]), cfg)
        cmd = pp.step(Pose(1.0, 0.0, 0.0))
        assert cmd.omega == pytest.approx(0.0, abs=1e-12)
        assert cmd.v == pytest.approx(cfg.accel / cfg.control_rate)
        assert (cmd.carrot_x, cmd.carrot_y) == pytest.approx((1.0 + cfg.lookahead_min, 0.0))
        assert cmd.s == pytest.approx(1.0)


def up_to_speed(pp: PurePursuit, pose: Pose, ticks: int = 70):
    cmd = None
    for _ in range(ticks):
        cmd = pp.step(pose)
    return cmd


def test_offset_robot_steers_back_with_pure_pursuit_curvature() -> None:
    for cfg in (STOP_TURN, ControllerConfig()):
        pp = PurePursuit(polyline([[0.0, 0.0], [100.0, 0.0]]), cfg)
        cmd = up_to_speed(pp, Pose(2.0, 0.02, 0.0))  # cruise 1 m/s: lookahead 0.5 m
        L = cfg.lookahead(1.0)
        assert cmd.v == pytest.approx(1.0)
        assert (cmd.carrot_x, cmd.carrot_y) == pytest.approx((2.0 + L, 0.0))
        # on a straight reference the feedforward terms vanish: plain pure pursuit
        assert cmd.omega / cmd.v == pytest.approx(2.0 * -0.02 / (L**2 + 0.02**2))


def arc(radius: float, ds: float = 0.01, length: float = 20.0) -> Reference:
    """A left arc of ``radius`` from the origin heading +x, sampled every ``ds``."""
    s = np.arange(0.0, length + 1e-9, ds)
    h = s / radius
    x, y = radius * np.sin(h), radius * (1.0 - np.cos(h))
    chord = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    return Reference(x, y, h, np.full(len(s), 1.0 / radius), chord, [])


def test_on_an_arc_the_command_is_the_reference_curvature() -> None:
    cfg = ControllerConfig(min_turn_radius=1.0)
    ref = arc(2.0)
    pp = PurePursuit(ref, cfg)
    x, y, h, _ = ref.pose_at(5.0)
    cmd = up_to_speed(pp, Pose(x, y, h))
    assert cmd.v == pytest.approx(1.0)  # radius 2 m > min_turn_radius: no slowing
    assert cmd.omega / cmd.v == pytest.approx(0.5, rel=1e-6)  # exactly 1 / R
    assert cmd.s == pytest.approx(5.0, abs=1e-4)


def test_an_arc_tighter_than_the_turn_radius_is_driven_slower() -> None:
    cfg = ControllerConfig(min_turn_radius=1.0)
    ref = arc(0.5, length=3.0)
    pp = PurePursuit(ref, cfg)
    x, y, h, _ = ref.pose_at(0.2)
    cmd = up_to_speed(pp, Pose(x, y, h))
    assert cmd.v == pytest.approx(cfg.cruise_speed * 0.5 / 1.0)  # radius / min_turn_radius
    assert cmd.omega / cmd.v == pytest.approx(2.0, rel=1e-6)


def test_speed_profile_brakes_ahead_of_a_slow_stretch_by_hand() -> None:
    cfg = ControllerConfig(min_turn_radius=1.0, decel=1.0)
    s = np.arange(0.0, 3.01, 0.5)
    kappa = np.array([0, 0, 0, 0, 0, 4.0, 0])  # 0.25 m/s allowed at s = 2.5
    v = speed_profile(s, kappa, np.array([], dtype=np.int64), cfg)
    # sqrt(0.25^2 + 2 * 1 * d) at d = 0.5 m before: 1.0308 -> capped at cruise
    np.testing.assert_allclose(v, [1, 1, 1, 1, 1, 0.25, 1])
    kappa[5] = 16.0  # 1/16 m/s; braking at 0.5 m/s^2 over 0.5 m before it
    v = speed_profile(s, kappa, np.array([], dtype=np.int64), ControllerConfig(decel=0.5))
    assert v[4] == pytest.approx(math.sqrt(1 / 256 + 0.5))
    ramps = speed_profile(s, np.zeros(7), np.array([], dtype=np.int64), cfg, ramps=True)
    np.testing.assert_allclose(ramps, [0, 1, 1, 1, 1, 1, 0])


def test_stop_corner_turns_in_place_then_goal_stops() -> None:
    for cfg, ref in (
        (STOP_TURN, polyline([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])),
        (ControllerConfig(), Reference.from_polyline([[0, 0], [2, 0], [2, 2]], stop_angle=1.0)),
    ):
        pp = PurePursuit(ref, cfg)
        assert pp.n_stops == 1
        cmd = pp.step(Pose(2.0 - 0.001, 0.0, 0.0))
        assert cmd.v == 0.0 and cmd.omega > 0.0  # turning in place, to the left
        cmd = pp.step(Pose(2.0, 0.0, math.pi / 2))
        assert cmd.v > 0.0 and not pp.done
        pp.step(Pose(2.0, 2.0 - 0.001, math.pi / 2))
        assert pp.done
        assert pp.step(Pose(2.0, 2.0, math.pi / 2))[:2] == (0.0, 0.0)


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
