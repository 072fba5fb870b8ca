"""Bad bags for ``antpath track``: one line naming the bag, the topic and what is allowed;
exit 2; nothing written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from bags import straight_track, write_bag

from antpath.scenarios.cli.main import main

LINE = np.array([[0.0, 0.0], [10.0, 0.0]])


def _bad_stamps(poses, i: int, ns: int):
    p = list(poses)
    p[i] = (ns, *p[i][1:])
    return p


def _case(tmp: Path, case: str) -> tuple[Path, list[str]]:
    poses, b = straight_track(60, 0.0), tmp / "b"
    if case == "no-pose-topic":
        return write_bag(b, None, [(0, LINE)]), []
    if case == "no-plan-topic":
        return write_bag(b, poses), []
    if case == "pose-wrong-type":
        return write_bag(b, poses, [(0, LINE)]), ["--pose-topic", "/plan"]
    if case == "plan-wrong-type":
        return write_bag(b, poses, [(0, LINE)], plan_type="geometry_msgs/msg/PoseStamped"), []
    logged = [p[0] for p in poses]  # recorded in order; the stamps in the messages are bad
    if case == "unsorted-stamps":
        return write_bag(b, _bad_stamps(poses, 30, poses[10][0]), [(0, LINE)],
                         log_times=logged), []  # fmt: skip
    if case == "duplicate-stamps":
        return write_bag(b, _bad_stamps(poses, 31, poses[30][0]), [(0, LINE)],
                         log_times=logged), []  # fmt: skip
    if case == "pose-outside-map":
        grid = (np.zeros((2, 2), np.int8), 0.5, (-0.5, -0.5))  # x, y in -0.5 .. 0.5 m
        return write_bag(b, poses, [(0, LINE)], grid=grid), []
    if case == "empty-bag":
        return write_bag(b, None), []
    if case == "empty-path":
        return write_bag(b, poses, [(0, np.zeros((0, 2)))]), []
    if case == "map-topic-missing":
        return write_bag(b, poses, [(0, LINE)]), ["--map-topic", "/map"]
    if case == "other-frame":
        return write_bag(b, poses, [(0, LINE)], pose_frame="odom"), []
    if case == "not-a-bag":
        b.mkdir()
        (b / "notes.txt").write_text("hello")
        return b, []
    if case == "no-such-bag":
        return b, []
    raise AssertionError(case)


CASES = {
    "no-pose-topic": "/odom: no such topic",
    "no-plan-topic": "/plan: no such topic",
    "pose-wrong-type": "/plan: has type nav_msgs/msg/Path; allowed: nav_msgs/msg/Odometry",
    "plan-wrong-type": "/plan: has type geometry_msgs/msg/PoseStamped; allowed: nav_msgs/msg/Path",
    "unsorted-stamps": "/odom: pose 30's stamp 0.166666667 s goes back from 0.483333333 s",
    "duplicate-stamps": "/odom: pose 31's stamp 0.500000000 s repeats",
    "pose-outside-map": "/odom: pose 31 (0.517, 0.000) m at 0.517 s is outside the map on /map",
    "empty-bag": "the bag holds no messages",
    "empty-path": "/plan: path 0 (at 0.000 s) has no poses",
    "map-topic-missing": "/map: no such topic",
    "other-frame": "/odom: poses and paths on /plan are in different frames (map, odom)",
    "not-a-bag": "not a readable ROS 2 bag",
    "no-such-bag": "no such bag",
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_bag_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    bag, extra = _case(tmp_path, case)
    outs = [tmp_path / "o" / "t.json", tmp_path / "o" / "t.csv", tmp_path / "o" / "t.png"]
    code = main(["track", str(bag), *extra, "--json", str(outs[0]), "--csv", str(outs[1]),
                 "--plot", str(outs[2])])  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, err
    assert len(err) == 1 and err[0].startswith(f"antpath: error: {bag}"), err
    assert CASES[case] in err[0]
    assert not (tmp_path / "o").exists()


def test_bad_options_are_refused_before_reading(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = write_bag(tmp_path / "b", straight_track(60, 0.0), [(0, LINE)])
    assert main(["track", str(bag), "--lookahead", "-1"]) == 2
    assert "--lookahead: must be a number > 0" in capsys.readouterr().err
    assert main(["track", str(bag), "--plot", str(tmp_path / "x.jpg")]) == 2
    assert "give a .png file name" in capsys.readouterr().err
