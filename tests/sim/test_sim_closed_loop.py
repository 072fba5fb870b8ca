"""The closed loop on the simulated robot: goal reached, determinism, faults, the wheel step."""

from __future__ import annotations

import hashlib
import subprocess
import sys

import numpy as np
import pytest

from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.closed_loop import drive
from antpath.scenarios.loop.tuning import format_tune, tune_report

GRID_PATH = np.array([[0, 0], [4, 0], [4, 4], [8, 8], [8, 12], [12, 12]], dtype=float)


def digest(result) -> str:
    h = hashlib.sha256()
    for name, arr in result.trajectory.arrays().items():
        h.update(name.encode())
        h.update(np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def test_reaches_the_goal_of_a_grid_path_without_contact() -> None:
    sc = load_scenario("paper_table1")
    res = drive(sc, GRID_PATH, np.random.default_rng(0))
    m = res.metrics
    assert m.reached_goal and m.contacts == 0
    assert m.final_error_m <= 0.010
    assert m.max_m <= 0.150 and m.rms_m <= 0.030 and m.steady_state_m <= 0.002
    t = res.trajectory
    assert len(t.t) == len(t.x) == len(t.cross_track) and t.t[0] == 0.0
    assert np.all(np.diff(t.t) > 0)
    assert abs(t.v[-1]) < 1e-3  # stopped


def test_progress_is_reported_with_the_time_limit() -> None:
    calls = []
    sc = load_scenario("paper_table1")
    res = drive(
        sc, GRID_PATH[:3], np.random.default_rng(0), progress=lambda t, T: calls.append((t, T))
    )
    assert len(calls) >= 3 and all(T == res.time_limit_s for _, T in calls)
    assert calls[-1][0] <= res.time_limit_s


def test_same_seed_same_trajectory_and_noise_depends_on_the_seed() -> None:
    sc = load_scenario("paper_table1", overrides=["faults.position_noise=0.005"])
    a = drive(sc, GRID_PATH[:3], np.random.default_rng(7))
    b = drive(sc, GRID_PATH[:3], np.random.default_rng(7))
    c = drive(sc, GRID_PATH[:3], np.random.default_rng(8))
    assert digest(a) == digest(b) != digest(c)


def test_a_robot_that_cannot_move_hits_the_time_limit() -> None:
    sc = load_scenario("paper_table1", overrides=["faults.torque_scale=0.01"])
    res = drive(sc, GRID_PATH[:2], np.random.default_rng(0))
    assert not res.metrics.reached_goal
    assert res.trajectory.t[-1] >= res.time_limit_s - 0.1
    assert np.isnan(res.metrics.time_to_goal_s)


def test_wheel_step_on_the_pymunk_robot_matches_the_design() -> None:
    r = tune_report(load_scenario("paper_table1"))
    assert r["phase_margin_deg"] >= 45.0 and r["predicted"]["overshoot_pct"] <= 5.0
    for k in ("rise_time_s", "settling_time_s"):
        assert r["measured"][k] == pytest.approx(r["predicted"][k], rel=0.10)
    assert abs(r["measured"]["overshoot_pct"] - r["predicted"]["overshoot_pct"]) < 2.0
    assert "phase margin" in format_tune(r)
    # Turning in place the wheels carry the yaw inertia, I / (2 (track/2)^2) = 4.27 kg each,
    # not the 5 kg of the design's straight-line model, so the loop rises faster than predicted.
    robot = load_scenario("paper_table1").robot
    inertia = robot.mass * (robot.length**2 + robot.width**2) / 12.0
    lighter = inertia / (2.0 * (robot.track / 2.0) ** 2) < robot.mass / 2.0
    assert lighter and r["measured_turn"]["rise_time_s"] < r["predicted"]["rise_time_s"]


@pytest.mark.slow
def test_trajectory_is_identical_across_processes() -> None:
    code = (
        "import hashlib, numpy as np\n"
        "from antpath.scenarios.loop.closed_loop import drive\n"
        "from antpath.scenarios.config.loader import load_scenario\n"
        "sc = load_scenario('paper_table1', overrides=['faults.heading_noise=0.01'])\n"
        "p = np.array([[0, 0], [4, 0], [4, 4], [8, 8]], float)\n"
        "r = drive(sc, p, np.random.default_rng(3))\n"
        "h = hashlib.sha256()\n"
        "[h.update(a.tobytes()) for a in r.trajectory.arrays().values()]\n"
        "print(h.hexdigest())\n"
    )
    out = {
        subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.strip()
        for _ in range(2)
    }
    assert len(out) == 1


def test_constant_speed_on_the_smoothed_table1_plan() -> None:
    # issue 9: smoothed corners at cruise; targets of the issue, ideal sensing
    from antpath.scenarios.loop.runner import run_scenario

    sc = load_scenario("paper_table1", overrides=["cost.weight=0.99"])
    run = run_scenario(sc, snapshots=False)
    m, c = run.drive.metrics, sc.controller
    assert run.smoothed.corners >= 1 and run.smoothed.cost <= run.plan.cost
    assert m.reached_goal and m.contacts == 0
    assert m.speed_deviation <= 0.05
    assert m.rms_m <= 0.005 and m.max_m <= 0.030
    ramps = c.cruise_speed / (2 * c.accel) + c.cruise_speed / (2 * c.decel)
    assert m.time_to_goal_s <= 1.05 * m.distance_m / c.cruise_speed + ramps
    # against the grid plan the robot is off by the shortcut and the rounding, not by mm
    assert m.plan_deviation_max_m > 10 * m.max_m


def test_latency_compensation_beats_the_raw_delayed_pose() -> None:
    from antpath.scenarios.loop.runner import run_scenario

    sets = ["cost.weight=0.99", "sensing.profile='realistic'"]
    on = run_scenario(load_scenario("paper_table1", sets), snapshots=False).drive.metrics
    off = run_scenario(
        load_scenario("paper_table1", [*sets, "sensing.compensate=false"]), snapshots=False
    ).drive.metrics
    assert on.reached_goal and off.reached_goal and on.contacts == off.contacts == 0
    assert on.rms_m < off.rms_m and on.max_m < off.max_m
    assert on.rms_m <= 0.020 and on.max_m <= 0.060 and on.final_error_m <= 0.030


def test_stop_turn_keeps_the_grid_plan() -> None:
    sc = load_scenario("paper_table1", overrides=["controller.corners='stop-turn'"])
    res = drive(sc, GRID_PATH, np.random.default_rng(0))
    np.testing.assert_array_equal(res.waypoints, GRID_PATH)
    assert res.metrics.reached_goal and res.metrics.max_m <= 0.005
    assert res.metrics.speed_deviation <= 0.05  # where it is planned to cruise, it does


@pytest.mark.slow
def test_bundled_scenario_plan_is_tracked_without_contact() -> None:
    from antpath.scenarios.loop.runner import run_scenario

    sc = load_scenario("random64_threats")
    m = run_scenario(sc, snapshots=False).drive.metrics
    assert m.reached_goal and m.contacts == 0
    assert m.rms_m <= 0.005 and m.max_m <= 0.030 and m.speed_deviation <= 0.05


@pytest.mark.slow
def test_closed_loop_runs_at_least_300x_real_time_per_cpu_second() -> None:
    from antpath.scenarios.loop.runner import plan_scenario, reference_for, smooth_plan

    sc = load_scenario("paper_table1", overrides=["cost.weight=0.99"])
    graph, plan = plan_scenario(sc)
    ref = reference_for(sc, plan, smooth_plan(sc, graph, plan))
    drive(sc, GRID_PATH[:3], np.random.default_rng(0))  # load the compiled kernels
    res = drive(sc, ref, np.random.default_rng(0))
    assert res.cpu_real_time_factor >= 300.0
