"""Recordings: written atomically, read back with rerun's own reader (never a viewer)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from antpath import planner
from antpath.planner import History, PheromoneSnapshots, PlanResult, build_graph, load_map
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop import closed_loop, runner
from antpath.scenarios.outputs import recording
from antpath.scenarios.outputs.recording import ENTITIES, read_recording_summary, write_recording
from antpath.scenarios.outputs.recording_events import EVENT_ENTITIES
from antpath.scenarios.outputs.recording_layers import quantise_pheromone, threat_field_image

SIM_ENTITIES = {e for e in ENTITIES if "robot" in e or (e.startswith("plots/") and "aco" not in e)}


class _Metrics:
    def __init__(self, e: np.ndarray) -> None:
        self.e = e

    def to_dict(self) -> dict[str, float]:
        return {"rms_m": float(np.sqrt(np.mean(self.e**2))), "max_m": float(np.abs(self.e).max())}


def synthetic_drive(waypoints: np.ndarray, n: int = 4000, rate: float = 240.0):
    """A drive-like object: the robot slides along the plan with a known cross-track error."""
    t = np.arange(n) / rate
    s = np.linspace(0.0, len(waypoints) - 1, n)
    k = np.arange(len(waypoints))
    x, y = np.interp(s, k, waypoints[:, 0]), np.interp(s, k, waypoints[:, 1])
    e = 0.05 * np.sin(2 * np.pi * 0.3 * t)
    traj = SimpleNamespace(
        t=t,
        x=x,
        y=y,
        heading=np.arctan2(np.gradient(y), np.gradient(x)),
        v=np.full(n, 1.0),
        omega=np.zeros(n),
        cross_track=e,
        wheel_left=np.ones(n),
        wheel_right=np.ones(n),
        setpoint_left=np.ones(n),
        setpoint_right=np.ones(n),
        torque_left=np.zeros(n),
        torque_right=np.zeros(n),
        lookahead_x=x,
        lookahead_y=y,
    )
    return SimpleNamespace(trajectory=traj, metrics=_Metrics(e), goal_index=n - 1)


@pytest.fixture(scope="module")
def table1():
    sc = load_scenario("paper_table1")
    sc = replace(sc, planner=replace(sc.planner, iterations=20))
    graph = build_graph(sc.problem(), sc.planner.r_critical)
    plan = planner.plan(
        graph.problem, sc.planner, np.random.default_rng(0), graph=graph, snapshot_every=2
    )
    assert plan.solved
    return sc, graph, plan


@pytest.fixture(scope="module")
def table1_rrd(table1, tmp_path_factory):
    sc, graph, plan = table1
    smoothed = runner.smooth_plan(sc, graph, plan)
    ref = runner.reference_for(sc, plan, smoothed)
    drive = closed_loop.drive(sc, ref, np.random.default_rng(1), plan=plan.waypoints)
    path = write_recording(
        tmp_path_factory.mktemp("rec") / "paper_table1.rrd",
        sc,
        graph,
        plan,
        drive,
        smoothed=smoothed,
    )
    return path, drive, plan


def test_entities_and_timelines(table1_rrd):
    path, _, plan = table1_rrd
    s = read_recording_summary(path)
    assert s["application_id"] == "antpath"
    assert s["timelines"] == ["iteration", "sim_time"]
    assert s["blueprints"] == 1
    # the events layer appears only in runs with [[events]] (tests/scenarios/test_online.py),
    # the contacts only in runs with one (tests/scenarios/test_footprint_runs.py)
    absent = {"world/occupancy", "world/contacts"} | set(EVENT_ENTITIES)
    assert set(s["entities"]) == set(ENTITIES) - absent
    for static in (
        "world",
        "world/threats",
        "world/safety",
        "world/threat_field",
        "world/start",
        "world/goal",
        "world/plan",
        "world/reference",
    ):
        assert static in s["static"]
        assert static not in s["rows"]  # static only
    assert s["rows"]["world/aco/pheromone"] == len(plan.pheromone.iterations)
    assert s["rows"]["plots/aco/arrival_rate"] == len(plan.history.arrival_rate)


def test_a_drive_recording_opens_on_sim_time_with_the_tracking_plots(table1_rrd):
    s = read_recording_summary(table1_rrd[0])
    assert s["timeline"] == "sim_time"
    assert s["active_tabs"] == [recording.TRACKING_TAB]
    views = {
        "Cross-track error to the reference (m)",
        "Distance from the grid plan (m)",
        "Speed (m/s)",
        "Map (m)",
        recording.COLONY_TAB,
    }
    assert views <= set(s["views"])


def _luminance(rgb) -> float:
    """WCAG relative luminance of an sRGB colour given as 0-255 integers."""
    c = np.asarray(rgb[:3], dtype=float) / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return float(lin @ [0.2126, 0.7152, 0.0722])


def test_blocked_cells_stand_out_on_the_dark_viewer():
    from antpath.scenarios.outputs.recording_layers import BLOCKED_RGBA

    viewer_background = (13, 13, 13)  # the commonest pixel of docs/img/recording_*.png
    ratio = (_luminance(BLOCKED_RGBA) + 0.05) / (_luminance(viewer_background) + 0.05)
    assert ratio >= 7.0  # WCAG AAA for text
    assert BLOCKED_RGBA[3] == 255
    old = (60, 60, 70)  # the check can fail: the earlier colour gives 1.8
    assert (_luminance(old) + 0.05) / (_luminance(viewer_background) + 0.05) < 2.0


def test_logged_cross_track_error_gives_the_metrics_rms(table1_rrd):
    path, drive, _ = table1_rrd
    t, e = read_recording_summary(path)["cross_track_error"]
    assert len(t) > 100
    np.testing.assert_allclose(t, drive.trajectory.t, atol=1e-9)
    # the metrics count the samples up to the goal (the robot then stops)
    rms = float(np.sqrt(np.mean(e[: drive.goal_index + 1] ** 2)))
    assert rms == pytest.approx(drive.metrics.to_dict()["rms_m"], rel=1e-9)


def test_logged_best_cost_is_the_history(table1_rrd):
    path, _, plan = table1_rrd
    it, cost = read_recording_summary(path)["best_cost"]
    ok = np.isfinite(plan.history.best_cost)
    np.testing.assert_array_equal(it, np.arange(1, len(ok) + 1)[ok])
    np.testing.assert_allclose(cost, plan.history.best_cost[ok])


def test_table1_recording_is_small(table1_rrd):
    assert table1_rrd[0].stat().st_size < 10 * 1024**2


def test_without_a_drive_there_is_no_sim_time(table1, tmp_path):
    sc, graph, plan = table1
    s = read_recording_summary(write_recording(tmp_path / "plan.rrd", sc, graph, plan))
    assert s["timelines"] == ["iteration"]
    assert s["timeline"] == "iteration" and s["active_tabs"] == []
    assert not SIM_ENTITIES & set(s["entities"])
    assert len(s["cross_track_error"][0]) == 0


def test_a_failure_mid_write_leaves_no_file(table1, tmp_path, monkeypatch):
    sc, graph, plan = table1

    def boom(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(recording, "log_drive", boom)
    target = tmp_path / "out.rrd"
    with pytest.raises(RuntimeError, match="disk on fire"):
        write_recording(target, sc, graph, plan, synthetic_drive(plan.waypoints))
    assert list(tmp_path.iterdir()) == []
    # an older recording survives a failed rewrite untouched
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        write_recording(target, sc, graph, plan, synthetic_drive(plan.waypoints))
    assert target.read_bytes() == b"old"
    assert list(tmp_path.iterdir()) == [target]


def test_bad_data_raises_instead_of_warning(table1, tmp_path):
    sc, graph, plan = table1
    drive = synthetic_drive(plan.waypoints)
    drive.trajectory.lookahead_x = np.zeros(3)  # wrong length
    with pytest.raises(Exception):  # noqa: B017 - rerun's own error type
        write_recording(tmp_path / "bad.rrd", sc, graph, plan, drive)
    assert list(tmp_path.iterdir()) == []


def test_occupancy_map_256_stays_under_budget(tmp_path):
    mp = Path(load_scenario("paper_table1").source).parent / "maps" / "Berlin_1_256.map"
    blocked = load_map(mp)
    free = np.argwhere(~blocked)
    (r0, c0), (r1, c1) = free[0], free[-1]
    toml = tmp_path / "berlin.toml"
    toml.write_text(
        f'name = "berlin"\nseed = 3\n[map]\ngrid = 1.0\noccupancy = "{mp.as_posix()}"\n'
        f"start = [{c0}, {r0}]\ngoal = [{c1}, {r1}]\n[planner]\nr_critical = 0.0\n"
    )
    sc = load_scenario(toml)
    graph = build_graph(sc.problem(), 0.0)
    ny, nx = blocked.shape
    rng = np.random.default_rng(0)
    k, iters = 100, 200
    wp = np.array([sc.map.start, sc.map.goal], dtype=float)
    hist = History(np.linspace(500, 400, iters), np.linspace(600, 400, iters), np.ones(iters))
    plan = PlanResult(
        "aco-gf",
        "solved",
        np.array([graph.start, graph.goal]),
        wp,
        400.0,
        300.0,
        1.0,
        390.0,
        0.02,
        1.0,
        150,
        hist,
        1.0,
        pheromone=PheromoneSnapshots(
            np.arange(1, k + 1) * 2, rng.random((k, ny, nx)).astype(np.float32)
        ),
    )
    path = write_recording(tmp_path / "berlin.rrd", sc, graph, plan, synthetic_drive(wp, n=60_000))
    assert path.stat().st_size < 50 * 1024**2
    s = read_recording_summary(path)
    assert "world/occupancy" in s["entities"]
    assert s["timeline"] == "sim_time"
    assert "world/threat_field" not in s["entities"]  # no threats on this map


def test_threat_field_image_range():
    eps = np.array([np.inf, 1.0, 1e-2, 1e-9, 0.0])
    usable = np.array([False, False, True, True, True])
    img, (lo, hi) = threat_field_image(eps, usable, (1, 5))
    assert hi == pytest.approx(-2.0)  # the largest field on a usable node
    assert lo == pytest.approx(-8.0)  # at most FIELD_DECADES below
    np.testing.assert_allclose(img[0], [-2.0, -2.0, -2.0, -8.0, -8.0])


def test_pheromone_quantised_per_snapshot_and_downsampled_to_budget():
    v = np.zeros((4, 10, 10), np.float32)
    v[:, 3, 4] = [2.0, 1.0, 0.5, 0.25]  # evaporating peak: level 255 in every snapshot
    v[:, 0, 0] = 1e-6  # tiny but present: level 1, not 0
    levels, f, tau_max = quantise_pheromone(v, max_bytes=10_000)
    assert (f, levels.dtype) == (1, np.uint8)
    np.testing.assert_allclose(tau_max, [2.0, 1.0, 0.5, 0.25])
    assert (levels[:, 3, 4] == 255).all() and (levels[:, 0, 0] == 1).all()
    assert levels[0, 5, 5] == 0
    levels, f, _ = quantise_pheromone(v, max_bytes=4 * 25)
    assert f == 2 and levels.shape == (4, 5, 5) and (levels[:, 1, 2] == 255).all()
