"""Scenario events and online re-planning: validation, end-to-end runs, the safe stop."""

from __future__ import annotations

import json
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from antpath.planner import Reference
from antpath.scenarios.cli.main import main
from antpath.scenarios.config.events import EventConfig, detection_distance
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loop.online import tail
from antpath.scenarios.loop.runner import run_scenario
from antpath.scenarios.outputs.recording import read_recording_summary
from antpath.scenarios.outputs.recording_events import EVENT_ENTITIES

BASE = textwrap.dedent(
    """
    name = "t"
    [map]
    bounds = [0, 0, 20, 20]
    grid = 2.0
    threats = [[9, 9], [15, 5]]
    start = [0, 0]
    goal = [20, 20]
    """
)
EVENT_KEYS = ["time_s", "kind", "detected_s", "compute_s", "iterations", "cost", "optimal_cost",
              "gap", "cold_gap", "extra_distance_m", "min_clearance_m", "escape"]  # fmt: skip


def _write(tmp_path: Path, extra: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(BASE + textwrap.dedent(extra), encoding="utf-8")
    return p


@pytest.mark.parametrize(
    ("extra", "key", "words"),
    [
        ("[[events]]\nadd_threat = [3, 3]\n", "events[0].time", "missing"),
        ("[[events]]\ntime = 1\n", "events[0]", "exactly one"),
        ("[[events]]\ntime = 1\nadd_threat = [3, 3]\nremove_threat = 0\n", "events[0]",
         "exactly one"),
        ("[[events]]\ntime = -1\nadd_threat = [3, 3]\n", "events[0].time", ">= 0"),
        ('[[events]]\ntime = "soon"\nadd_threat = [3, 3]\n', "events[0].time", "a number"),
        ("[[events]]\ntime = 1\nadd_threat = [3]\n", "events[0].add_threat", "2 numbers"),
        ("[[events]]\ntime = 1\nadd_threat = [30, 3]\n", "events[0].add_threat", "outside"),
        ("[[events]]\ntime = 1\nadd_treat = [3, 3]\n", "events[0].add_treat", "add_threat"),
        ("[[events]]\ntime = 1\nremove_threat = 2\n", "events[0].remove_threat", "0 to 1"),
        ("[[events]]\ntime = 1\nremove_threat = -1\n", "events[0].remove_threat", ">= 0"),
        ("[[events]]\ntime = 1\nremove_threat = 1.5\n", "events[0].remove_threat", "integer"),
        ("[[events]]\ntime = 1\nremove_threat = 0\n[[events]]\ntime = 2\nremove_threat = 0\n",
         "events[1].remove_threat", "already removed"),
        ("[[events]]\ntime = 1\nadd_threat = [3, 3]\ndetect_range = 0\n",
         "events[0].detect_range", "> 0"),
        ("[[events]]\ntime = 1\nremove_threat = 0\ndetect_range = 2\n",
         "events[0].detect_range", "not to remove_threat"),
        ("[[events]]\ntime = 1\nblock = [5, 5, 4, 6]\n", "events[0].block", "xmin < xmax"),
        ("[[events]]\ntime = 1\nblock = [50, 50, 60, 60]\n", "events[0].block", "overlap"),
        ("[[events]]\ntime = 1\nadd_threat = [3, 3]\n[[events]]\ntime = 2\nblock = 3\n",
         "events[1].block", "4 numbers"),
        ("[events]\ntime = 1\n", "events", "array of tables"),
        # at time 0 the robot is on the start node: a post or box there is a bad start
        ("[[events]]\ntime = 0\nadd_threat = [0, 0]\n", "events[0].add_threat", "start node"),
        ("[[events]]\ntime = 0\nadd_threat = [0.5, 0.5]\ndetect_range = 3\n",
         "events[0].add_threat", "closer than 1 m"),
        ("[[events]]\ntime = 0\nblock = [-1, -1, 1.5, 1.5]\n", "events[0].block",
         "covers the start node"),
        ("[replan]\nlatency = -0.1\n", "replan.latency", "[0, 60]"),
        ('[replan]\nwarm_start = "yes"\n', "replan.warm_start", "true or false"),
        ("[replan]\nstall_iterations = -3\n", "replan.stall_iterations", ">= 0"),
        ("[replan]\nlatancy = 0.1\n", "replan.latancy", "latency"),
    ],
)  # fmt: skip
def test_bad_events_name_file_and_key(tmp_path: Path, extra: str, key: str, words: str) -> None:
    path = _write(tmp_path, extra)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.key == key, str(err.value)
    assert words in err.value.message
    assert str(path) in str(err.value)


def test_bad_event_on_the_command_line_exits_2(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, "[[events]]\ntime = 1\nremove_threat = 7\n")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "events[0].remove_threat" in err[0] and "Traceback" not in err[0]
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_events_near_the_start_are_allowed_later_or_clear_of_it(tmp_path: Path) -> None:
    ok = [
        "[[events]]\ntime = 0.5\nadd_threat = [0, 0]\n",  # the robot has moved on by then
        "[[events]]\ntime = 0\nadd_threat = [1.5, 0]\n",  # 1.5 m away: outside 1 m
        "[[events]]\ntime = 0\nblock = [1, 1, 3, 3]\n",  # the start cell is [-1, 1] x [-1, 1]
    ]
    for extra in ok:
        assert len(load_scenario(_write(tmp_path, extra)).events) == 1


def test_good_events_bind() -> None:
    sc = load_scenario("random64_threat_sequence")
    kinds = [ev.kind for ev in sc.events]
    assert kinds == ["add_threat", "add_threat", "remove_threat", "add_threat"]
    assert sc.replan.warm_start is True and sc.replan.latency == 0.2
    assert load_scenario("paper_table1").events == ()


def test_detection_distance_worked_values() -> None:
    assert detection_distance(EventConfig(time=0.0, add_threat=(3.0, 4.0)), 0.0, 0.0) == 5.0
    box = EventConfig(time=0.0, block=(2.0, 2.0, 4.0, 3.0))
    assert detection_distance(box, 3.0, 2.5) == 0.0  # inside
    assert detection_distance(box, 7.0, 7.0) == 5.0  # (3, 4) from the corner (4, 3)


def test_tail_keeps_the_end_and_offsets_arc_length() -> None:
    ref = Reference.from_polyline([[0, 0], [1, 0], [2, 0], [2, 1]], stop_angle=1.0)
    part, off = tail(ref, 1.5)
    assert off == 1.0
    np.testing.assert_allclose(part.points, [[1, 0], [2, 0], [2, 1]])
    np.testing.assert_allclose(part.s, [0.0, 1.0, 2.0])
    assert list(part.stops) == [1]  # the corner at (2, 0) is still a stop


@pytest.fixture(scope="module")
def table1_event_run():
    return run_scenario(load_scenario("paper_table1_new_threat"), snapshots=False)


def test_new_threat_run_reaches_goal_without_contact(table1_event_run) -> None:
    run = table1_event_run
    d = run.to_dict()
    assert d["tracking"]["status"] == "reached" and d["tracking"]["reached_goal"]
    assert d["tracking"]["contacts"] == 0
    (ev,) = d["events"]
    assert list(ev) == EVENT_KEYS
    assert ev["escape"] is None and not run.replanner.notes  # the link to the plan was clear
    sc = run.scenario
    # the robot kept the safety radius of the new threat (clearance to the post surface)
    assert ev["min_clearance_m"] >= sc.map.safety_radius - sc.map.threat_radius - 0.05
    assert ev["detected_s"] == pytest.approx(10.0, abs=1 / sc.controller.control_rate)
    assert ev["gap"] is not None and ev["gap"] <= 0.01
    assert ev["iterations"] >= 1 and ev["compute_s"] > 0.0
    # the latency is charged: the new reference took over replan.latency after detection
    rec = run.replanner.records[0]
    assert rec.swap_s - rec.detected_s == pytest.approx(sc.replan.latency, abs=0.02)


def test_run_clearance_counts_the_posts_that_events_add(table1_event_run) -> None:
    # tracking.min_clearance_m measured only map.threats: 2.19 m here while the robot passed
    # the dropped post at 1.32 m (events[0].min_clearance_m)
    d = table1_event_run.to_dict()
    (ev,) = d["events"]
    assert d["tracking"]["min_clearance_m"] == pytest.approx(ev["min_clearance_m"], abs=1e-12)


def test_joined_reference_has_no_jump(table1_event_run) -> None:
    run = table1_event_run
    _, pts = run.replanner.swaps[0]
    steps = np.hypot(*np.diff(pts, axis=0).T)
    assert steps.max() < 0.5  # a dense, connected reference (no teleport at the join)
    d = np.diff(pts, axis=0)
    h = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    assert np.abs(np.diff(h)).max() < 0.2  # no kink: the join is rounded, not a corner
    # the driven path is continuous and never closer than the safety radius minus tracking
    traj = run.drive.trajectory
    assert np.hypot(np.diff(traj.x), np.diff(traj.y)).max() < 0.1


def test_event_run_is_deterministic(table1_event_run) -> None:
    again = run_scenario(load_scenario("paper_table1_new_threat"), snapshots=False)
    a, b = table1_event_run.drive.trajectory, again.drive.trajectory
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.y, b.y)
    ea, eb = table1_event_run.to_dict()["events"], again.to_dict()["events"]
    for x, y in zip(ea, eb, strict=True):
        x.pop("compute_s"), y.pop("compute_s")  # wall clock: the only varying figure
        assert x == y


def test_late_detection_waits_for_the_range() -> None:
    run = run_scenario(load_scenario("paper_table1_late_threat"), snapshots=False)
    (rec,) = run.replanner.records
    ev = rec.event
    assert rec.detected_s > ev.time + 5.0
    traj = run.drive.trajectory
    k = int(np.searchsorted(traj.t, rec.detected_s))
    dist = math.hypot(traj.x[k] - ev.add_threat[0], traj.y[k] - ev.add_threat[1])
    assert dist <= ev.detect_range + 1e-9
    assert dist > ev.detect_range - 0.1  # detected on the first tick within range
    assert run.status == "reached" and run.drive.metrics.contacts == 0


def test_blocked_corridor_stops_safely_exit_3_outputs_written(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    code = main(["run", "corridor_blocked", "--out", str(out)])
    assert code == 3
    err = capsys.readouterr().err
    assert "blocked:" in err and "no path remains" in err and "Traceback" not in err
    data = json.loads((out / "corridor_blocked.json").read_text())
    assert data["tracking"]["status"] == "blocked"
    assert "exclusion zone" in data["tracking"]["reason"]
    assert data["tracking"]["reached_goal"] is False and data["tracking"]["contacts"] == 0
    (ev,) = data["events"]
    assert ev["kind"] == "block" and ev["cost"] is None
    sc = load_scenario("corridor_blocked")
    assert ev["min_clearance_m"] >= sc.map.safety_radius  # stopped outside the zone
    rec = read_recording_summary(out / "corridor_blocked.rrd")
    assert set(EVENT_ENTITIES) <= set(rec["entities"])


def test_a_robot_that_does_not_reach_the_goal_exits_5_with_outputs(tmp_path: Path, capsys) -> None:
    # a timed-out run (here a motor at 2 % torque) used to exit 0 like a finished one
    p = _write(tmp_path, "[controller]\ntime_limit_factor = 1.0\n"
                         "[faults]\ntorque_scale = 0.02\n")  # fmt: skip
    out = tmp_path / "out"
    rc = main(["run", str(p), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    doc = json.loads((out / "t.json").read_text())
    assert doc["tracking"]["status"] == "timeout"
    assert rc == 5
    assert "goal not reached in the time allowed" in err
    assert doc["tracking"]["reached_goal"] is False
