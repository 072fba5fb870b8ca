"""``antpath run --bag``: a ROS 2 bag of the run, and the round trip through ``antpath track``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hostile import no_temp_files, scenario_file
from rosbags.rosbag2 import Reader

from antpath.scenarios.bags import messages as bm
from antpath.scenarios.bags.track import TRACK_KEYS
from antpath.scenarios.cli.main import main


def _run(tmp_path: Path, *extra: str) -> tuple[Path, dict]:
    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--no-record", *extra]) == 0
    return out, json.loads((out / "t.json").read_text())


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_round_trip_gives_the_run_figures(tmp_path: Path, storage: str) -> None:
    out, run = _run(tmp_path, "--bag", "--bag-storage", storage)
    bag = out / "t_bag"
    assert (bag / "metadata.yaml").is_file()
    assert list(bag.glob("*.mcap" if storage == "mcap" else "*.db3"))
    got = tmp_path / "track.json"
    assert main(["track", str(bag), "--plan-topic", "/reference", "--json", str(got)]) == 0
    track = json.loads(got.read_text())["tracking"]
    ran = run["tracking"]
    assert set(track) == set(TRACK_KEYS)
    for key in TRACK_KEYS:
        if key in ("time_to_goal_s", "time_overhead"):  # stamps are whole nanoseconds
            assert track[key] == pytest.approx(ran[key], rel=1e-9, abs=1e-9), key
        else:
            assert track[key] == ran[key], key
    assert ran["rms_m"] > 0.0 and ran["reached_goal"]


def test_the_bag_holds_the_standard_topics(tmp_path: Path) -> None:
    _run(tmp_path, "--bag", str(tmp_path / "mybag"))
    ts = bm.typestore()
    with Reader(tmp_path / "mybag") as r:
        types = {k: v.msgtype for k, v in r.topics.items()}
        msgs = {}
        for conn, stamp, raw in r.messages():
            msgs.setdefault(conn.topic, []).append((stamp, ts.deserialize_cdr(raw, conn.msgtype)))
    assert types == {
        "/map": "nav_msgs/msg/OccupancyGrid",
        "/plan": "nav_msgs/msg/Path",
        "/reference": "nav_msgs/msg/Path",
        "/odom": "nav_msgs/msg/Odometry",
        "/tf": "tf2_msgs/msg/TFMessage",
        "/threats": "visualization_msgs/msg/MarkerArray",
    }
    grid = msgs["/map"][0][1]
    assert (grid.info.width, grid.info.height, grid.info.resolution) == (11, 11, 2.0)
    assert (grid.info.origin.position.x, grid.info.origin.position.y) == (-1.0, -1.0)
    assert set(np.unique(grid.data)) <= {0, 100}
    plan = [(p.pose.position.x, p.pose.position.y) for p in msgs["/plan"][0][1].poses]
    assert plan[0] == (0.0, 0.0) and plan[-1] == (20.0, 20.0)
    odom, tf = msgs["/odom"], msgs["/tf"]
    assert len(odom) == len(tf) > 100
    stamps = [s for s, _ in odom]
    assert stamps == sorted(set(stamps)) and stamps[0] == 0
    last = odom[-1][1]
    assert (last.header.frame_id, last.child_frame_id) == ("map", "base_link")
    t = tf[-1][1].transforms[0]
    assert (t.header.frame_id, t.child_frame_id) == ("map", "base_link")
    assert t.transform.translation.x == last.pose.pose.position.x
    posts = msgs["/threats"][0][1].markers
    assert [(m.pose.position.x, m.pose.position.y) for m in posts] == [(9.0, 9.0), (15.0, 5.0)]
    assert math.isclose(posts[0].scale.x, 0.6)


def test_a_second_run_replaces_the_bag_and_a_foreign_folder_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, _ = _run(tmp_path, "--bag")
    first = sorted(p.name for p in (out / "t_bag").iterdir())
    _run(tmp_path, "--bag")
    assert sorted(p.name for p in (out / "t_bag").iterdir()) == first
    assert no_temp_files(out) and not list(out.glob(".*"))
    mine = tmp_path / "photos"
    mine.mkdir()
    (mine / "a.jpg").write_text("keep me")
    capsys.readouterr()
    code = main(
        ["run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "o2"), "--bag", str(mine)]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--bag" in err[0] and "metadata.yaml" in err[0]
    assert (mine / "a.jpg").read_text() == "keep me" and not (tmp_path / "o2").exists()


def test_a_failed_bag_write_leaves_no_output(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import antpath.scenarios.bags.write as bag_write

    def full(path, run, storage="mcap"):
        Path(path).mkdir()
        (Path(path) / "half.mcap").write_bytes(b"x")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(bag_write, "write_bag", full)
    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--bag"]) == 1
    assert "t_bag" in capsys.readouterr().err
    assert not out.exists()
