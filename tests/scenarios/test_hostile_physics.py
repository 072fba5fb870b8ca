"""Hostile numbers: near-zero physics, robots that cannot reach their cruise speed, map
resolutions beyond any coordinate. Each is one line naming the key and what is allowed,
exit 2, before any work (see hostile.py). A post that hits the robot is a failure, exit 6.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hostile import antpath, assert_clean, map_scenario, scenario_file
from test_bad_input import BASE, MAP_TEXT


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("robot.mass", "5e-324"),
        ("robot.mass", "1e-300"),
        ("robot.inertia", "5e-324"),
        ("robot.wheel_radius", "5e-324"),
        ("robot.wheel_radius", "1e-300"),
        ("robot.top_speed", "5e-324"),
    ],
)
def test_near_zero_physics_is_refused_with_its_range(tmp_path: Path, key: str, value: str) -> None:
    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "run", path.name, "--set", f"{key}={value}", "--out", "out")
    assert_clean(proc, 2, key, "must be ")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("args", "key", "needle"),
    [
        (("--set", "robot.top_speed=0.5"), "controller.cruise_speed", "set-points stop at"),
        (("--set", "controller.cruise_speed=1.4"), "controller.cruise_speed", "1.35 m/s"),
    ],
    ids=["slow-motors", "fast-cruise"],
)
def test_a_robot_that_cannot_reach_the_cruise_speed_is_refused_before_any_work(
    tmp_path: Path, args, key: str, needle: str
) -> None:
    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "run", path.name, *args, "--out", "out")
    assert_clean(proc, 2, key, needle)
    assert not (tmp_path / "out").exists() and "planning" not in proc.stdout


@pytest.mark.parametrize("kind", ["map", "pgm", "yaml"])
def test_a_huge_map_resolution_is_one_line(tmp_path: Path, kind: str) -> None:
    from PIL import Image

    Image.new("L", (5, 4), 255).save(tmp_path / "img.pgm")
    (tmp_path / "m.map").write_text(MAP_TEXT)
    (tmp_path / "m.yaml").write_text(
        "image: img.pgm\nresolution: 1e300\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    occupancy = {"map": "m.map", "pgm": "img.pgm", "yaml": "m.yaml"}[kind]
    path = map_scenario(tmp_path, occupancy)
    args = () if kind == "yaml" else ("--set", "map.resolution=1e300")
    proc = antpath(tmp_path, "plan", path.name, *args)
    key = "map.occupancy" if kind == "yaml" else "map.resolution"
    assert_clean(proc, 2, key, "beyond the +-1e+09 m")


@pytest.mark.parametrize(
    "event",
    [
        "time = 2.5\nadd_threat = [0, 2]\n",  # on the robot as it passes (0, 2)
        "time = 0.5\nadd_threat = [0, 4]\ndetect_range = 0.01\n",  # on its path, seen at 1 cm
    ],
    ids=["dropped-on-the-robot", "missed-at-1-cm"],
)
def test_a_post_that_hits_the_robot_is_a_failure(tmp_path: Path, event: str) -> None:
    # both ended with exit 0 and nothing on stderr (issue 25, Contacts)
    path = scenario_file(tmp_path, BASE + "\n[[events]]\n" + event)
    proc = antpath(tmp_path, "run", path.name, "--no-record", "--out", "out")
    assert_clean(proc, 6, "contact: the robot touched a threat post at t = ")
    tracking = json.loads((tmp_path / "out" / "t.json").read_text())["tracking"]
    assert tracking["status"] == "contact" and tracking["contacts"] >= 1
    assert tracking["contact_list"][0]["what"] == "post"
