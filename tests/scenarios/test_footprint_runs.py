"""The robot's body on a real-looking floor: exit codes, reasons, contacts, the world."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.closed_loop import scenario_geometry

RES = 0.05


def _floor(tmp_path: Path, door: float, **keys: str) -> Path:
    """A 8 x 5 m floor (ROS map, 0.05 m pixels): walls round it, a wall at x = 3.9-4.1 m with
    one door of ``door`` m; start left, goal right of it."""
    img = np.full((100, 160), 254, np.uint8)
    img[:, 78:82] = 0
    half = round(door / RES / 2)
    img[50 - half : 50 + half, 78:82] = 254
    img[[0, -1], :] = 0
    img[:, [0, -1]] = 0
    Image.fromarray(img).save(tmp_path / "floor.pgm")
    (tmp_path / "floor.yaml").write_text(
        f"image: floor.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    table = {"grid": "0.05", "start": "[1.525, 2.525]", "goal": "[6.475, 2.525]", **keys}
    lines = "\n".join(f"{k} = {v}" for k, v in table.items() if not k.startswith("robot_"))
    robot = "\n".join(f"{k[6:]} = {v}" for k, v in table.items() if k.startswith("robot_"))
    path = tmp_path / "floor.toml"
    path.write_text(f'name = "floor"\nseed = 1\n[map]\noccupancy = "floor.yaml"\n{lines}\n'
                    f"[robot]\n{robot}\n")  # fmt: skip
    return path


def test_a_door_the_robot_fits_through_is_driven_without_contact(tmp_path: Path, capsys) -> None:
    path = _floor(tmp_path, 0.6)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--no-record"]) == 0
    tr = json.loads((out / "floor.json").read_text())["tracking"]
    assert tr["status"] == "reached" and tr["contacts"] == 0 and tr["contact_list"] == []
    # the body kept its margin from the door's jambs (0.6 m door, 0.4 m robot: 0.1 m a side)
    assert 0.05 - 0.01 <= tr["min_wall_clearance_m"] <= 0.1 + 1e-9


def test_a_door_narrower_than_the_robot_exits_3_saying_so(tmp_path: Path, capsys) -> None:
    path = _floor(tmp_path, 0.3)
    code = main(["run", str(path), "--out", str(tmp_path / "out"), "--no-record"])
    err = capsys.readouterr().err
    assert code == 3
    assert "the robot does not fit through" in err and "0.50 m wide" in err
    assert not (tmp_path / "out").exists()


def test_a_start_in_a_wall_exits_2_naming_the_key_and_the_nearest_fit(
    tmp_path: Path, capsys
) -> None:
    path = _floor(tmp_path, 1.0, start="[3.725, 2.025]")
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "map.start" in err and "floor.toml" in err
    assert "needs 0.37 m to turn in place" in err and "nearest point where the robot fits" in err


def test_a_contact_is_a_failure_exit_6_with_the_first_contact_named(tmp_path: Path, capsys) -> None:
    path = _floor(tmp_path, 1.0)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--set",
                 "faults.push_time=2.0", "--set", "faults.push_force=[0, 400]", "--set",
                 "faults.push_duration=0.5"])  # fmt: skip
    printed, err = capsys.readouterr()
    assert code == 6, err
    line = [x for x in err.splitlines() if x.startswith("contact: ")]
    assert len(line) == 1 and "touched a blocked map cell at t = " in line[0]
    tr = json.loads((out / "floor.json").read_text())["tracking"]
    assert tr["status"] == "contact" and tr["contacts"] == len(tr["contact_list"]) >= 1
    first = tr["contact_list"][0]
    assert first["what"] == "box" and first["t_s"] >= 2.0 and first["y_m"] > 4.5
    assert tr["reason"].startswith("the robot touched a blocked map cell")
    assert tr["min_wall_clearance_m"] == 0.0
    from antpath.scenarios.outputs.recording_read import read_recording_summary

    assert "world/contacts" in read_recording_summary(out / "floor.rrd")["entities"]
    if tr["final_error_m"] >= 1.0:  # stopped metres short: the table says metres, not mm
        row = [x for x in printed.splitlines() if x.startswith("final position error")]
        assert row and row[0].split()[-1] == "m", row


@pytest.mark.parametrize("grid", [0.1, 0.25])
def test_the_simulated_world_is_the_map_whatever_the_grid(tmp_path: Path, grid: float) -> None:
    path = _floor(tmp_path, 1.0)
    fine = scenario_geometry(load_scenario(path))
    coarse = scenario_geometry(load_scenario(path, [f"map.grid={grid}", "map.start=[1.5, 2.5]",
                                                    "map.goal=[6.5, 2.5]"]))  # fmt: skip
    np.testing.assert_array_equal(fine.boxes, coarse.boxes)
    assert fine.extent == coarse.extent == (0.0, 0.0, 8.0, 5.0)
    # the boxes cover exactly the occupied pixels
    area = np.sum((fine.boxes[:, 2] - fine.boxes[:, 0]) * (fine.boxes[:, 3] - fine.boxes[:, 1]))
    img = np.asarray(Image.open(tmp_path / "floor.pgm"))
    assert area == pytest.approx(np.count_nonzero(img == 0) * RES**2)
