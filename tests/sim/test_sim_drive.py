"""Wheel-force geometry, tyre grip, slip and the merged world geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from antpath.sim import (
    ConfigError,
    FaultConfig,
    RobotConfig,
    Simulator,
    merge_cells,
    world_geometry,
)
from antpath.sim.drive import drive_buffer, wheel_forces


def open_world() -> object:
    return world_geometry(1.0, (0.0, 0.0), (41, 41), np.zeros((0, 2)), 0.0, None)


def test_equal_wheel_forces_push_straight_ahead_without_moment() -> None:
    buf = drive_buffer(RobotConfig(), FaultConfig())
    h = 0.7
    fx, fy, tq = wheel_forces(h, 0.0, 0.0, 0.0, 0.5, 0.5, buf)
    assert fx > 0.0
    assert math.isclose(math.atan2(fy, fx), h, abs_tol=1e-12)
    assert tq == pytest.approx(0.0, abs=1e-12)


def test_opposite_wheel_forces_give_a_pure_moment() -> None:
    buf = drive_buffer(RobotConfig(), FaultConfig())
    fx, fy, tq = wheel_forces(0.3, 0.0, 0.0, 0.0, -0.5, 0.5, buf)
    assert math.hypot(fx, fy) == pytest.approx(0.0, abs=1e-12)
    assert tq > 0.0  # right wheel forward, left backward: counter-clockwise


def test_pure_forward_drive_goes_straight() -> None:
    sim = Simulator(RobotConfig(), open_world(), FaultConfig(), (5.0, 20.0, 0.0))
    for _ in range(480):
        sim.step(0.5, 0.5)
    s = sim.state()
    assert s.x > 6.0
    assert abs(s.y - 20.0) < 1e-9 and abs(s.heading) < 1e-9


def test_opposite_duties_turn_in_place() -> None:
    sim = Simulator(RobotConfig(), open_world(), FaultConfig(), (20.0, 20.0, 0.0))
    for _ in range(480):
        sim.step(-0.3, 0.3)
    s = sim.state()
    assert math.hypot(s.x - 20.0, s.y - 20.0) < 1e-9
    assert s.heading > 1.0 and s.omega > 0.0


def test_no_sideways_drift_in_a_steady_turn() -> None:
    robot = RobotConfig()
    sim = Simulator(robot, open_world(), FaultConfig(), (20.0, 15.0, 0.0))
    centres, lateral = [], []
    for i in range(2400):
        sim.step(0.3, 0.45)
        if i >= 1200:  # steady turn
            s = sim.state()
            r = s.v / s.omega
            centres.append((s.x - r * math.sin(s.heading), s.y + r * math.cos(s.heading)))
            v = sim.body.velocity
            lateral.append(-math.sin(s.heading) * v.x + math.cos(s.heading) * v.y)
            step_turn = abs(s.v * s.omega) * robot.dt  # frame rotation within one step
    c = np.array(centres)
    assert np.ptp(c[:, 0]) < 1e-5 and np.ptp(c[:, 1]) < 1e-5  # the circle does not wander [m]
    assert max(abs(x) for x in lateral) <= 1.01 * step_turn
    # the turn radius is the kinematic one from the wheel speeds
    vl, vr = s.wheel_left * robot.wheel_radius, s.wheel_right * robot.wheel_radius
    expected = 0.5 * robot.track * (vr + vl) / (vr - vl)
    assert s.v / s.omega == pytest.approx(expected, rel=1e-3)


def test_low_grip_makes_the_wheels_slip() -> None:
    world = open_world()
    slippery = Simulator(RobotConfig(), world, FaultConfig(grip_scale=0.05), (5.0, 20.0, 0.0))
    grippy = Simulator(RobotConfig(), world, FaultConfig(), (5.0, 20.0, 0.0))
    slipped = False
    for _ in range(120):
        slippery.step(1.0, 1.0)
        grippy.step(1.0, 1.0)
        slipped |= bool(slippery.slipping.any())
    assert slipped and not grippy.slipping.any()
    s = slippery.state()
    assert s.wheel_left * 0.08 > s.v + 0.05  # the rim outruns the ground
    assert grippy.state().v > s.v


def test_contacts_are_counted() -> None:
    geom = world_geometry(1.0, (0.0, 0.0), (11, 11), np.array([[6.0, 5.0]]), 0.3, None)
    sim = Simulator(RobotConfig(), geom, FaultConfig(), (3.0, 5.0, 0.0))
    for _ in range(2400):
        sim.step(0.4, 0.4)
    assert sim.contacts["post"] >= 1
    assert sim.state().x < 6.0 - 0.3 - 0.2


def test_fast_path_matches_the_public_accessors() -> None:
    runs = []
    for fast in (True, False):
        sim = Simulator(RobotConfig(), open_world(), FaultConfig(), (5.0, 5.0, 0.2), fast=fast)
        for i in range(600):
            sim.step(0.5 + 0.3 * math.sin(i / 50), 0.4)
        runs.append(sim.state())
    assert runs[0] == runs[1]


@settings(max_examples=60, deadline=None)
@given(arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12))))
def test_merged_rectangles_cover_exactly_the_blocked_cells(mask: np.ndarray) -> None:
    rects = merge_cells(mask)
    cover = np.zeros(mask.shape, dtype=int)
    for c0, r0, c1, r1 in rects:
        cover[r0 : r1 + 1, c0 : c1 + 1] += 1
    assert np.array_equal(cover, mask.astype(int))
    assert len(rects) <= int(mask.sum())


def test_merging_keeps_large_maps_small() -> None:
    rng = np.random.default_rng(0)
    mask = np.zeros((256, 256), dtype=bool)
    mask[:, :40] = True
    mask[100:180, 90:200] = True
    mask |= rng.random(mask.shape) < 0.01
    assert len(merge_cells(mask)) < 0.1 * mask.sum()


def test_box_geometry_is_the_cell_square() -> None:
    mask = np.zeros((3, 4), dtype=bool)
    mask[1, 1:3] = True
    g = world_geometry(2.0, (10.0, 20.0), mask.shape, np.zeros((0, 2)), 0.0, mask)
    np.testing.assert_allclose(g.boxes, [[11.0, 21.0, 15.0, 23.0]])
    assert g.extent == (9.0, 19.0, 17.0, 25.0)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mass": -1.0}, "robot.mass"),
        ({"torque_limit": 9.0}, "robot.torque_limit"),
        ({"wheel_radius": 0.0}, "robot.wheel_radius"),
        ({"physics_rate": 10.0}, "robot.physics_rate"),
        ({"mu": math.nan}, "robot.mu"),
    ],
)
def test_robot_config_rejects_out_of_range(kwargs: dict, field: str) -> None:
    with pytest.raises(ConfigError) as err:
        RobotConfig(**kwargs)
    assert err.value.field == field


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"position_noise": -0.1}, "faults.position_noise"),
        ({"grip_scale": 0.0}, "faults.grip_scale"),
        ({"torque_scale": 1.5}, "faults.torque_scale"),
        ({"push_force": (0.0, 5000.0)}, "faults.push_force"),
    ],
)
def test_fault_config_rejects_out_of_range(kwargs: dict, field: str) -> None:
    with pytest.raises(ConfigError) as err:
        FaultConfig(**kwargs)
    assert err.value.field == field
