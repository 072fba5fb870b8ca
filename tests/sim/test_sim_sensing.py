"""Pose sensing (rate, latency, noise) and latency compensation, by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.controller.compensation import LatencyCompensator
from antpath.controller.pursuit import Pose
from antpath.sim.errors import ConfigError
from antpath.sim.sensing import PROFILES, PoseSensor, SensingConfig


def test_profiles_and_overrides() -> None:
    assert SensingConfig().ideal
    real = SensingConfig(profile="realistic")
    assert real.values() == (50.0, 0.01, math.radians(0.5), 0.1) == PROFILES["realistic"]
    assert not real.ideal
    assert SensingConfig(profile="realistic", latency=0.0).values()[3] == 0.0
    assert not SensingConfig(latency=0.05).ideal
    with pytest.raises(ConfigError) as err:
        SensingConfig(profile="perfect")
    assert err.value.field == "sensing.profile" and "'ideal', 'realistic'" in err.value.message
    with pytest.raises(ConfigError) as err:
        SensingConfig(latency=3.0)
    assert err.value.field == "sensing.latency"


def test_ideal_sensor_passes_the_pose_through() -> None:
    s = PoseSensor(SensingConfig(), np.random.default_rng(0))
    assert s.observe(0.5, 1.0, 2.0, 0.3) == (0.5, 1.0, 2.0, 0.3)


def test_a_delayed_50_hz_sensor_by_hand() -> None:
    # the robot moves along x at 1 m/s; the controller ticks at 60 Hz
    s = PoseSensor(SensingConfig(rate=50.0, latency=0.1), np.random.default_rng(0))
    seen = {}
    for k in range(61):
        t = k / 60.0
        seen[k] = s.observe(t, t, 0.0, 0.0)
    assert seen[5] is None  # nothing arrives before the latency, 0.1 s
    # at t = 0.5 s the newest measurement is the one taken at 0.4 s (20 / 50 + 0.1 <= 0.5)
    t_meas, x, y, h = seen[30]
    assert t_meas == pytest.approx(0.4) and x == pytest.approx(0.4)  # interpolated exactly
    assert y == h == 0.0  # no noise configured
    t_meas, x, _, _ = seen[60]  # t = 1.0: taken at 0.9
    assert t_meas == pytest.approx(0.9) and x == pytest.approx(0.9)


def test_sensor_noise_follows_the_generator() -> None:
    cfg = SensingConfig(rate=100.0, position_noise=0.01, heading_noise=0.02)

    def run(seed: int) -> np.ndarray:
        s = PoseSensor(cfg, np.random.default_rng(seed))
        return np.array([s.observe(k / 100.0, 0.0, 0.0, 0.0) for k in range(4000)])

    a, b, c = run(1), run(1), run(2)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.std(a[:, 1]) == pytest.approx(0.01, rel=0.05)
    assert np.std(a[:, 3]) == pytest.approx(0.02, rel=0.05)


def test_latency_compensation_predicts_along_the_arc() -> None:
    # constant 1 m/s and 0.5 rad/s from the origin heading +x: the circle of radius 2 m
    comp = LatencyCompensator(horizon=0.2)
    v, w = 1.0, 0.5
    for k in range(121):
        comp.record(k / 60.0, v, w)

    def exact(t: float) -> Pose:
        return Pose(2.0 * math.sin(w * t), 2.0 * (1.0 - math.cos(w * t)), w * t)

    got = comp.predict(exact(1.9), 1.9, 2.0)
    assert got == pytest.approx(exact(2.0), abs=1e-12)
    # a measurement between odometry samples works too
    got = comp.predict(exact(1.905), 1.905, 2.0)
    assert got == pytest.approx(exact(2.0), abs=1e-12)
    assert comp.predict(exact(2.0), 2.0, 2.0) == exact(2.0)
