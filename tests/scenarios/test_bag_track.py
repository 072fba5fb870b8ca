"""``antpath track``: known tracking errors of bags made here, by any pose type."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from bags import RATE, straight_track, write_bag

from antpath.scenarios.bags.read import read_recorded
from antpath.scenarios.bags.track import TrackSettings, measure
from antpath.scenarios.cli.main import main

LINE = np.array([[0.0, 0.0], [10.0, 0.0]])
POSE_TYPES = ["nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
              "geometry_msgs/msg/PoseWithCovarianceStamped"]  # fmt: skip


@pytest.mark.parametrize("pose_type", POSE_TYPES)
def test_a_known_lateral_offset_is_measured(tmp_path: Path, pose_type: str) -> None:
    # 0.05 m left of a straight 10 m path for 9 s at 1 m/s, then 0.3 m short of its end
    poses = straight_track(541, 0.05)
    bag = write_bag(tmp_path / "b", poses, [(0, LINE)], pose_type=pose_type)
    out = tmp_path / "f.json"
    assert main(["track", str(bag), "--json", str(out), "--cruise", "1"]) == 0
    m = json.loads(out.read_text())["tracking"]
    assert m["rms_m"] == pytest.approx(0.05, abs=1e-12)
    assert m["max_m"] == pytest.approx(0.05, abs=1e-12)
    assert m["steady_state_m"] == pytest.approx(0.05, abs=1e-12)
    assert m["final_error_m"] == pytest.approx(math.hypot(1.0, 0.05), abs=1e-12)
    assert m["distance_m"] == pytest.approx(9.0, abs=1e-9)
    assert m["reached_goal"] is False and m["time_to_goal_s"] is None
    assert m["speed_deviation"] == pytest.approx(0.0, abs=1e-6)  # stamps: whole nanoseconds


def test_the_goal_is_reached_within_the_tolerance(tmp_path: Path) -> None:
    poses = straight_track(601, -0.1)  # ends at (10, -0.1): 0.1 m from the path's end
    bag = write_bag(tmp_path / "b", poses, [(0, LINE)])
    rec = read_recorded(bag)
    m = measure(rec).metrics
    # first pose within 0.25 m of (10, 0): x >= 10 - sqrt(0.25^2 - 0.1^2)
    x_hit = 10.0 - math.sqrt(0.25**2 - 0.1**2)
    k = math.ceil(x_hit * RATE - 1e-9)
    assert m.reached_goal and m.time_to_goal_s == pytest.approx(k / RATE, abs=1e-9)
    assert measure(rec, TrackSettings(goal_tolerance=0.05)).metrics.reached_goal is False


def test_each_pose_follows_the_last_path_before_it(tmp_path: Path) -> None:
    # 0.02 m off the first path for 3 s; from 3 s a re-plan 0.5 m to the left, driven 0.03 off
    n, split = 481, 180
    poses = [(ns, x, 0.02 if k < split else 0.53, h)
             for k, (ns, x, _, h) in enumerate(straight_track(n, 0.0))]  # fmt: skip
    second = LINE + np.array([0.0, 0.5])
    bag = write_bag(tmp_path / "b", poses, [(0, LINE), (poses[split][0], second)])
    rec = read_recorded(bag)
    assert list(np.bincount(rec.path_index)) == [split, n - split]
    m = measure(rec, TrackSettings(lookahead=0.5)).metrics
    e = np.r_[np.full(split, 0.02), np.full(n - split, 0.03)]
    assert m.rms_m == pytest.approx(math.sqrt(np.mean(e**2)), rel=1e-12)
    assert m.max_m == pytest.approx(0.03, abs=1e-12)
    assert m.final_error_m == pytest.approx(math.hypot(2.0, 0.03), abs=1e-12)  # the 2nd's end


def test_csv_and_picture(tmp_path: Path) -> None:
    grid = (np.zeros((4, 24), np.int8), 0.5, (-1.0, -1.0))
    bag = write_bag(tmp_path / "b", straight_track(121, 0.05), [(0, LINE)], grid=grid)
    table, png = tmp_path / "t.csv", tmp_path / "t.png"
    assert main(["track", str(bag), "--csv", str(table), "--plot", str(png)]) == 0
    rows = list(csv.reader(table.read_text().splitlines()))
    assert rows[0] == ["t_s", "x_m", "y_m", "v_m_s", "cross_track_m", "path"]
    assert len(rows) == 122 and float(rows[-1][4]) == pytest.approx(0.05)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
