"""A door the body fits through only at a slant, and a bend it cannot turn in, as a user runs
them: the second plan with narrow turns, its note, its JSON and its exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image

from antpath.planner import PlannerConfig, Problem, SmoothingConfig, build_graph, plan
from antpath.planner.body.clearance import clearance_field
from antpath.planner.body.footprint import Footprint
from antpath.planner.problem import BYTES_PER_NODE
from antpath.scenarios.cli.main import main
from antpath.scenarios.loop import narrow_turns

RES = 0.02  # the fixtures' floors (tests/conftest.py)
GRID = 0.04  # planned at twice the resolution: the same passages, a quarter of the nodes
EXACT = '[planner]\nalgorithm = "dijkstra"\n'  # the exact solver: quicker than a colony


def _scenario(
    tmp_path: Path, blocked: np.ndarray, goal: str, *extra: str, grid: float = GRID
) -> Path:
    img = np.where(blocked, 0, 254).astype(np.uint8)[::-1]  # first row = top
    Image.fromarray(img).save(tmp_path / "floor.pgm")
    (tmp_path / "floor.yaml").write_text(
        f"image: floor.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    path = tmp_path / "floor.toml"
    path.write_text(f'name = "floor"\nseed = 1\n[map]\noccupancy = "floor.yaml"\ngrid = {grid}\n'
                    f"start = [1.5, 2.5]\ngoal = {goal}\n" + "".join(extra))  # fmt: skip
    return path


def test_a_slanted_door_is_driven_through_without_contact(
    tmp_path: Path, capsys, slanted_door
) -> None:
    path = _scenario(tmp_path, slanted_door(30.0, 0.64), "[6.5, 2.5]")
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 0, err
    assert "note: no path keeps the default rules of the robot's body" in err
    data = json.loads((out / "floor.json").read_text())
    tr, plan = data["tracking"], data["plan"]
    assert plan["extra"]["narrow_turns"] is True
    assert "wide enough, but no route" in plan["extra"]["default_rules_message"]
    assert tr["status"] == "reached" and tr["contacts"] == 0
    assert tr["min_wall_clearance_m"] >= 0.05 - 0.01  # the margin, less a tracking error


def test_a_gap_beside_a_wall_is_driven_straight_along_the_side_it_can_turn_from(
    tmp_path: Path, capsys, wall_gap
) -> None:
    # 0.64 m beside the outer wall at G = 0.25 m: the body turns in place only within 0.02 m
    # of the gap's side away from the wall (off its middle, where the search's pivot sits),
    # and only the exact distance tells those points from the bound's
    path = _scenario(tmp_path, wall_gap(0.64), "[6.5, 2.5]", EXACT, grid=0.25)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 0, err
    tr = json.loads((out / "floor.json").read_text())["tracking"]
    assert tr["status"] == "reached" and tr["contacts"] == 0
    ref = np.loadtxt(out / "floor_reference.csv", delimiter=",", skiprows=1, usecols=(1, 2))
    in_gap = ref[np.abs(ref[:, 0] - 4.0) <= 0.5]
    assert np.ptp(in_gap[:, 1]) < 0.01  # one straight along the gap
    assert 4.96 - 0.37 - 0.03 <= in_gap[0, 1] <= 4.96 - 0.37  # where the body turns


def test_a_re_plan_the_body_cannot_drive_through_a_slanted_door_is_a_safe_stop(
    tmp_path: Path, capsys, slanted_door
) -> None:
    # a box dropped before the 30-degree door leaves the body no room to line up with it:
    # the re-plan on the guide graph still zigzags through the door, and its reference does
    # not keep the body clear; driving it touched the wall (10 contacts, exit 6) before
    event = "[[events]]\ntime = 1.0\nblock = [2.9, 2.0, 3.1, 2.6]\n"
    path = _scenario(tmp_path, slanted_door(30.0, 0.64), "[6.5, 2.5]", EXACT, event)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--no-record"])
    err = capsys.readouterr().err
    assert code == 3, err
    tr = json.loads((out / "floor.json").read_text())["tracking"]
    assert tr["status"] == "blocked" and tr["contacts"] == 0
    assert "smoothed reference does not keep the robot's body clear" in tr["reason"]


def test_a_re_plan_through_a_slanted_door_is_driven_without_contact(
    tmp_path: Path, slanted_door
) -> None:
    # a box dropped beyond the door: the re-plan's stub along the robot's heading ends where
    # the body can turn in place (else it reached into the door's mouth, and the re-plan
    # could not line up with the door: a safe stop short of it)
    event = "[[events]]\ntime = 1.0\nblock = [5.6, 2.2, 5.8, 2.9]\n"
    path = _scenario(tmp_path, slanted_door(30.0, 0.64), "[6.5, 2.5]", EXACT, event)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--no-record"]) == 0
    data = json.loads((out / "floor.json").read_text())
    assert data["tracking"]["status"] == "reached" and data["tracking"]["contacts"] == 0
    assert len(data["events"]) == 1 and data["plan"]["extra"]["narrow_turns"] is True


def test_a_bend_the_body_cannot_turn_in_exits_3_saying_what_was_tried(
    tmp_path: Path, capsys, bend
) -> None:
    path = _scenario(tmp_path, bend(0.56), "[7.0, 2.5]", '[planner]\nalgorithm = "dijkstra"\n')
    assert main(["plan", str(path)]) == 3
    err = capsys.readouterr().err
    line = [x for x in err.splitlines() if x.startswith("no path: ")]
    assert len(line) == 1 and "the robot does not fit through" in line[0]
    # the second plan was tried, and the reason says so (no route left once the bend's
    # stretch is closed, or no straight through the passages of each try)
    assert "that may turn inside narrow passages" in line[0]


def test_no_second_plan_when_two_graphs_would_not_fit_in_memory(monkeypatch, slanted_door) -> None:
    blocked = slanted_door(25.0, 0.64)
    fp = Footprint(0.5, 0.4, 0.05)
    field = clearance_field(blocked, RES, (0.0, 0.0))
    p = Problem(0.01, 0.01, RES, blocked, np.zeros((0, 2)), (1.5, 2.5), (6.5, 2.5),
                footprint=fp, clearance=field)  # fmt: skip
    exact = PlannerConfig(algorithm="dijkstra")
    g = build_graph(p, exact.r_critical)
    first = plan(p, exact, np.random.default_rng(0), graph=g)
    assert narrow_turns.wanted(g, first)
    monkeypatch.setattr(narrow_turns, "MAX_MEMORY_BYTES", 2 * p.n * BYTES_PER_NODE - 1)
    same, res = narrow_turns.plan_with_narrow_turns(g, first, lambda _: first, SmoothingConfig())
    assert same is g and not res.solved
    assert res.message.startswith(first.message) and "was not tried" in res.message
