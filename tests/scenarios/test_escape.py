"""A post dropped next to the moving robot: brake at once, leave the safety zone, re-plan.

The robot of ``paper_table1_new_threat`` is at (6.70, 6.70) m, driving the diagonal at
1 m/s, when the post of the event appears; here it appears at (7.5, 7.5), 1.13 m ahead:
inside the critical radius ``R`` (eps = 1/d**4 > 1/4 below d = 1.41 m) and, 0.2 s later, inside
the safety radius (1 m). There used to be no clear link from the robot to any node; the re-plan
started from the nearest node behind the robot, pure pursuit saw its lookahead point straight
behind (curvature 0) and drove on into the post: 1 contact, pinned there, exit 5.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import DATA_DIR, load_scenario

NEAR = (7.5, 7.5)


def _near_scenario(tmp_path: Path, post: tuple[float, float] = NEAR) -> Path:
    text = (DATA_DIR / "paper_table1_new_threat.toml").read_text(encoding="utf-8")
    assert "add_threat = [20.4, 19.7]" in text
    p = tmp_path / "near.toml"
    p.write_text(text.replace("add_threat = [20.4, 19.7]", f"add_threat = {list(post)}"))
    return p


def test_a_post_dropped_next_to_the_robot_is_escaped(tmp_path: Path, capsys) -> None:
    path = _near_scenario(tmp_path)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 0, err
    notes = [line for line in err.splitlines() if line.startswith("note: ")]
    assert len(notes) == 1 and "escape: braked at once" in notes[0], err
    assert "Traceback" not in err and "link from the robot" not in err
    doc = json.loads((out / "paper_table1_new_threat.json").read_text())
    tr = doc["tracking"]
    assert tr["status"] == "reached" and tr["reached_goal"] and tr["contacts"] == 0
    (ev,) = doc["events"]
    assert ev["escape"] == notes[0].split(": ", 2)[2]
    assert "to node (8, 6)" in ev["escape"]  # see test_planner_replan: the way out
    sc = load_scenario(path)
    # the robot's front (half its length ahead of the centre) never reached the post
    assert ev["min_clearance_m"] > 0.5 * sc.robot.length
    t, x, y = np.loadtxt(out / "paper_table1_new_threat_trajectory.csv", delimiter=",",
                         skiprows=1, usecols=(0, 1, 2), unpack=True)  # fmt: skip
    k = int(np.searchsorted(t, sc.events[0].time))
    d = np.hypot(x - NEAR[0], y - NEAR[1])
    assert d[k] < math.sqrt(2.0)  # detected inside the critical radius
    assert d[-1] > 20.0  # ended at the goal, far from the post
    # braked onto a stop, then left the safety zone (the distance to the post growing) and
    # kept out of it (within the tracking tolerance of test_online)
    i = int(np.argmin(d))
    assert abs(d[i] - sc.map.threat_radius - ev["min_clearance_m"]) < 1e-9
    j = i + int(np.argmax(d[i:] >= sc.map.safety_radius))
    assert j > i and np.all(np.diff(d[i : j + 1]) >= -1e-9)
    assert np.min(d[j:]) >= sc.map.safety_radius - 0.05


def test_a_robot_too_close_to_stop_is_not_left_pinned(tmp_path: Path, capsys) -> None:
    # the post at (7.1, 7.3) is 0.72 m from the robot's centre (0.42 m from its surface) at
    # 1 m/s: braking at 1 m/s**2 needs 0.5 m, so the robot touches it; it used to stay
    # pressed against the post short of a stop point it could not reach (exit 5)
    post = (7.1, 7.3)
    path = _near_scenario(tmp_path, post)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    # the post touched the robot: a contact is a failure (exit 6) even though it escaped
    assert code == 6, err
    assert "contact: the robot touched a threat post" in err and "goal was reached" in err
    notes = [line for line in err.splitlines() if line.startswith("note: ")]
    assert len(notes) == 2 and "escaping from where it stands" in notes[1], err
    doc = json.loads((out / "paper_table1_new_threat.json").read_text())
    tr = doc["tracking"]
    assert tr["status"] == "contact" and tr["reached_goal"] and tr["contacts"] >= 1
    assert tr["contact_list"][0]["what"] == "post"
    assert tr["contact_list"][0]["t_s"] >= load_scenario(path).events[0].time
    t, x, y = np.loadtxt(out / "paper_table1_new_threat_trajectory.csv", delimiter=",",
                         skiprows=1, usecols=(0, 1, 2), unpack=True)  # fmt: skip
    d = np.hypot(x - post[0], y - post[1])
    sc = load_scenario(path)
    # out of the safety radius within 6 s of the drop, never back in it, ended at the goal
    i = int(np.argmin(d))
    j = i + int(np.argmax(d[i:] >= sc.map.safety_radius))
    assert j > i and t[j] < sc.events[0].time + 6.0, t[j]
    assert np.min(d[j:]) >= sc.map.safety_radius - 0.05 and d[-1] > 20.0


def test_no_way_out_ends_blocked_exit_3_one_line(tmp_path: Path, capsys) -> None:
    # driving +x along y = 0; at t = 6 s a post appears ahead-left (0.6, 0.6) m from where
    # the robot can stop, and every cell behind it is blocked: each node away from the post is
    # blocked, each other one lies towards it
    path = tmp_path / "boxed.toml"
    path.write_text(
        'name = "boxed"\n[map]\nbounds = [0, 0, 20, 10]\ngrid = 2.0\nthreats = [[15, 8]]\n'
        "start = [0, 0]\ngoal = [20, 0]\n"
        "[[events]]\ntime = 6.0\nadd_threat = [6.6, 0.6]\n"
        "[[events]]\ntime = 6.0\nblock = [0.5, 0.0, 4.8, 10.0]\n"
    )
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 3 and "Traceback" not in err
    blocked = [line for line in err.splitlines() if line.startswith("blocked: ")]
    assert len(blocked) == 1 and "no way out for the robot stopping at" in blocked[0], err
    doc = json.loads((out / "boxed.json").read_text())
    assert doc["tracking"]["status"] == "blocked" and doc["tracking"]["contacts"] == 0
    assert doc["tracking"]["reason"] == blocked[0].removeprefix("blocked: ")
    assert all(ev["escape"] is None for ev in doc["events"])


def test_the_escape_straight_keeps_the_robot_s_side_off_a_block(tmp_path: Path, capsys) -> None:
    # driving +x along y = 4; at t = 6 s a post appears ahead-left and the cell of node (6, 2)
    # is blocked. From the stop (5.90, 4.00) the best-scored way out, node (8, 2), lies along
    # a straight whose centre line passes 0.034 m outside that cell's corner (7, 3): checked
    # on its centre line only, it was taken, the robot's side struck the corner and stayed
    # pressed there (1 contact, exit 5). For the robot's footprint it is refused: straight
    # back to (4, 4)
    path = tmp_path / "clip.toml"
    path.write_text(
        'name = "clip"\n[map]\nbounds = [0, 0, 20, 10]\ngrid = 2.0\nthreats = [[15, 9]]\n'
        "start = [0, 4]\ngoal = [20, 4]\n"
        "[[events]]\ntime = 6.0\nadd_threat = [6.3, 4.5]\n"
        "[[events]]\ntime = 6.0\nblock = [5.2, 1.2, 6.8, 2.8]\n"
    )
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 0, err
    notes = [line for line in err.splitlines() if line.startswith("note: ")]
    assert len(notes) == 1 and "stop at (5.90, 4.00) m" in notes[0], err
    assert "to node (4, 4)" in notes[0]
    doc = json.loads((out / "clip.json").read_text())
    tr = doc["tracking"]
    assert tr["status"] == "reached" and tr["contacts"] == 0
    sc = load_scenario(path)
    x, y = np.loadtxt(out / "clip_trajectory.csv", delimiter=",", skiprows=1, usecols=(1, 2),
                      unpack=True)  # fmt: skip
    gap = np.hypot(np.maximum(np.abs(x - 6.0) - 1.0, 0.0), np.maximum(np.abs(y - 2.0) - 1.0, 0.0))
    assert np.min(gap) > 0.5 * math.hypot(sc.robot.length, sc.robot.width)  # off the block


def _run_noisy(tmp_path: Path, capsys, post: tuple[float, float], setting: str, seed: int):
    path = _near_scenario(tmp_path, post)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record", "--set", setting,
                 "--seed", str(seed)])  # fmt: skip
    err = capsys.readouterr().err
    notes = [line for line in err.splitlines() if line.startswith("note: ")]
    doc = json.loads((out / "paper_table1_new_threat.json").read_text())
    return code, err, notes, doc["tracking"]


@pytest.mark.parametrize("seed", [1, 4])
def test_a_post_dropped_next_to_the_robot_is_escaped_with_realistic_sensing(
    tmp_path: Path, capsys, seed: int
) -> None:
    # 50 Hz, 1 cm / 0.5 deg noise, 0.1 s latency (compensated). Seed 1: the robot is 1.22 m
    # from the post at the drop, the join point 1.02 m, just outside the safety zone: the
    # re-plan turned back there without a stub, the robot reached it at 1 m/s, ran on into
    # the post and stayed pinned (1 contact, exit 5; no escape, so no stall check). Now its
    # braking run past the join is checked too: it brakes at once and escapes. Seed 4: the
    # robot turning in place 9 mm from the escape's start was read 15-30 mm from it and
    # taken for stalled ("came to rest ... escaping from where it stands")
    code, err, notes, tr = _run_noisy(tmp_path, capsys, NEAR, 'sensing.profile="realistic"', seed)
    assert code == 0, err
    assert len(notes) == 1 and "escape: braked at once" in notes[0], err
    assert tr["status"] == "reached" and tr["contacts"] == 0


def test_a_pinned_robot_is_still_unpinned_under_pose_noise(tmp_path: Path, capsys) -> None:
    # a guard (passes on the code before the noise-aware stall distance as well): 1 cm pose
    # noise on every tick, the post at (7.1, 7.3); the robot, too close to stop, is pressed
    # against the post short of the stop point and the stall check still finds it
    code, err, notes, tr = _run_noisy(tmp_path, capsys, (7.1, 7.3), "faults.position_noise=0.01", 3)
    assert code == 6, err  # pressed against the post: a contact, though it then escaped
    assert len(notes) == 2 and "escaping from where it stands" in notes[1], err
    assert tr["status"] == "contact" and tr["reached_goal"] and tr["contacts"] >= 1


def test_a_far_threat_on_a_fine_grid_near_a_wall_is_no_emergency(tmp_path: Path, capsys) -> None:
    # 0.5 m cells: open rooms at both ends joined by a 1 m corridor whose plan runs 0.25 m
    # from a blocked row (narrow nodes: the body fits only driving straight). A threat added
    # 3 m off the path leaves the plan as it was; the braking run past the join must be
    # checked as the grid plan keeps it (the body driving straight), not for a disc of the
    # body's half-diagonal, which failed there and made the robot brake at once and 'escape'
    # rows from the top: wall; 5 rows of two rooms with a block between them (x 6-14 m);
    # 2 rows open end to end (the corridor, y 0.5 and 1 m); wall (y 0)
    rooms = "." * 12 + "@" * 17 + "." * 12
    rows = ["@" * 41] + [rooms] * 5 + ["." * 41] * 2 + ["@" * 41]
    (tmp_path / "corr.map").write_text(
        "type octile\nheight 9\nwidth 41\nmap\n" + "\n".join(rows) + "\n"
    )
    path = tmp_path / "fine.toml"
    path.write_text(
        'name = "fine"\n[map]\noccupancy = "corr.map"\norigin = [0, 0]\ngrid = 0.5\n'
        "threats = [[10.0, 3.5]]\nsafety_radius = 1.0\nstart = [1.0, 1.0]\ngoal = [19.0, 1.0]\n"
        "[planner]\nr_critical = 0.0\n[[events]]\ntime = 6.0\nadd_threat = [10.0, 3.0]\n"
    )
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 0, err
    assert not [line for line in err.splitlines() if line.startswith("note: ")], err
    doc = json.loads((out / "fine.json").read_text())
    assert doc["events"][0]["escape"] is None and doc["tracking"]["contacts"] == 0
    t, x, y = np.loadtxt(out / "fine_trajectory.csv", delimiter=",", skiprows=1,
                         usecols=(0, 1, 2), unpack=True)  # fmt: skip
    inside = (x > 7.0) & (x < 13.0)  # the robot drove the corridor on the plan, 0.25 m in
    assert inside.any() and np.all(np.abs(y[inside] - 1.0) < 0.01), y[inside]
    assert np.any(inside & (t > 6.0))  # ... during and after the event


def test_the_stall_distance_grows_with_noise_but_stays_below_the_leave_distance() -> None:
    from antpath.scenarios.loop import safe_stop as ss

    assert ss.stall_distance(0.0) == ss.STALL_DISTANCE
    assert ss.stall_distance(0.01) == pytest.approx(ss.STALL_DISTANCE + 0.03)
    # sensing noise may be up to 1 m: 3 sigma above LEFT_DISTANCE would turn the watch off
    # (a pinned robot short of its start never counted as stalled)
    for sigma in (0.2, 1.0):
        assert ss.stall_distance(sigma) == 0.5 * ss.LEFT_DISTANCE < ss.LEFT_DISTANCE
