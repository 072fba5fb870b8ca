"""Hostile inputs: devices, FIFOs, huge files and headers, work beyond the budget, bad names.

Every case ends with exit 2 and one line, within seconds and bounded memory (see hostile.py).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hostile import (
    antpath,
    assert_clean,
    char_device,
    map_scenario,
    scenario_file,
)
from test_bad_input import BASE

from antpath.inputs import InputError, read_input
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.runner import run_scenario

# ---- bounded reads ---------------------------------------------------------------------


def _make_map(tmp: Path, kind: str) -> str:
    target = tmp / "m.map"
    if kind == "char-device":
        char_device(target)
    elif kind == "fifo":
        os.mkfifo(target)
    elif kind == "folder":
        target.mkdir()
    elif kind == "link-loop":
        os.symlink(tmp / "m2.map", target)
        os.symlink(target, tmp / "m2.map")
    elif kind == "oversized":
        with open(target, "wb") as fh:
            fh.truncate(200 * 1024**2)  # sparse: costs no disk
    elif kind == "huge-header":
        target.write_text("type octile\nheight 1\nwidth 10000000000000\nmap\n.....\n")
    elif kind == "header-beyond-rows":
        target.write_text("type octile\nheight 1000\nwidth 1000\nmap\n.....\n")
    elif kind == "too-many-cells":
        target.write_text("type octile\nheight 3000\nwidth 3000\nmap\n.....\n")
    return target.name


@pytest.mark.parametrize(
    ("kind", "needle"),
    [
        ("char-device", "character device"),
        ("fifo", "FIFO"),
        ("folder", "folder"),
        ("link-loop", "loop of symbolic links"),
        ("oversized", "more than the limit"),
        ("huge-header", "10,000,000,000,000 cells"),
        ("header-beyond-rows", "found 1 row"),
        ("too-many-cells", "crop or downsample"),
    ],
)
def test_hostile_map_files_are_refused(tmp_path: Path, kind: str, needle: str) -> None:
    path = map_scenario(tmp_path, _make_map(tmp_path, kind))
    proc = antpath(tmp_path, "plan", path.name)
    assert_clean(proc, 2, "map.occupancy", needle)
    assert "grid spacing" not in proc.stderr


@pytest.mark.parametrize(
    ("kind", "needle"),
    [
        # the YAML's image path was resolve()d first: a link loop raised RuntimeError
        # (a traceback, exit 1), and a .pgm link to a device was called "not a .pgm file"
        ("link-loop", "loop of symbolic links"),
        ("link-to-device", "character device"),
    ],
)
def test_hostile_images_named_by_a_map_yaml_are_refused(
    tmp_path: Path, kind: str, needle: str
) -> None:
    image = tmp_path / "img.pgm"
    if kind == "link-loop":
        os.symlink(tmp_path / "img2.pgm", image)
        os.symlink(image, tmp_path / "img2.pgm")
    else:
        os.symlink(char_device(tmp_path / "dev"), image)
    (tmp_path / "m.yaml").write_text(
        "image: img.pgm\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    proc = antpath(tmp_path, "plan", map_scenario(tmp_path, "m.yaml").name)
    assert_clean(proc, 2, "map.occupancy", "img.pgm", needle)


def test_override_with_a_device_map_on_a_bundledscenario_file(tmp_path: Path) -> None:
    dev = char_device(tmp_path / "zero")
    proc = antpath(tmp_path, "plan", "berlin_threats", "--set", f"map.occupancy={dev}")
    assert_clean(proc, 2, "map.occupancy", "character device")


@pytest.mark.parametrize("kind", ["fifo", "oversized", "folder"])
def test_hostile_scenario_files_are_refused(tmp_path: Path, kind: str) -> None:
    target = tmp_path / "s.toml"
    if kind == "fifo":
        os.mkfifo(target)
    elif kind == "folder":
        target.mkdir()
    else:
        with open(target, "wb") as fh:
            fh.truncate(50 * 1024**2)
    assert_clean(antpath(tmp_path, "plan", "./s.toml"), 2, "s.toml")


def test_read_input_reads_at_most_the_limit(tmp_path: Path) -> None:
    f = tmp_path / "f"
    f.write_bytes(b"x" * 10)
    assert read_input(f, 10) == b"x" * 10
    with pytest.raises(InputError, match="more than the limit"):
        read_input(f, 9)
    os.mkfifo(tmp_path / "p")
    with pytest.raises(InputError, match="FIFO"):
        read_input(tmp_path / "p", 10)  # returns at once: no open() on the FIFO
    with pytest.raises(InputError, match="not found"):
        read_input(tmp_path / "missing", 10)


# ---- the budget, integers and bounds ---------------------------------------------------


@pytest.mark.parametrize(
    ("args", "key", "needle"),
    [
        (("--set", "planner.ants=1000000000"), "planner.ants", "ant steps"),
        (("--set", "planner.iterations=100000000"), "planner.iterations", "GiB"),
        (("--set", "planner.ants=9223372036854775808"), "planner.ants", "64 bits"),
        (("--set", "planner.max_nodes=1000000000000"), "planner.max_nodes", "GiB"),
        (("--set", "map.threats=[[5, 5]]", "--set", "map.grid=0.001"), "map.grid", "GiB"),
        (("--set", "map.bounds=[0, 0, 1e307, 1e307]"), "map.bounds", "1e+09"),
        (("--set", "seed=18446744073709551616"), "seed", "64 bits"),
    ],
    ids=[
        "ants-1e9",
        "iterations-1e8",
        "ants-2e63",
        "max-nodes",
        "fine-grid",
        "bounds-1e307",
        "seed",
    ],
)
def test_work_beyond_the_budget_is_refused(tmp_path: Path, args, key: str, needle: str) -> None:
    path = scenario_file(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, *args), 2, key, needle)


def test_a_drive_beyond_the_budget_is_refused_before_any_output(tmp_path: Path) -> None:
    # 11 x 11 nodes, but a 1.4e6 m drive: 32 GiB of trajectory before the check
    path = scenario_file(tmp_path)
    args = ("--set", "map.bounds=[0,0,1e6,1e6]", "--set", "map.grid=1e5")
    args += ("--set", "map.goal=[1e6,1e6]", "--set", "map.threats=[]")
    proc = antpath(tmp_path, "run", path.name, *args, "--out", "out")
    assert_clean(proc, 2, "map.goal", "GiB", "simulated")
    assert not (tmp_path / "out").exists()


def test_too_many_threats_are_refused(tmp_path: Path) -> None:
    threats = ", ".join("[3.5, 4.5]" for _ in range(25_000))
    path = scenario_file(
        tmp_path, BASE.replace("threats = [[9, 9], [15, 5]]", f"threats = [{threats}]")
    )
    assert_clean(antpath(tmp_path, "plan", path.name), 2, "map.threats", "20,000")


def test_budget_counts_snapshots_and_advises_no_record() -> None:
    from antpath.scenarios.config.budget import estimate

    s = load_scenario("berlin_threats")
    with_snaps = estimate(s, snapshots=True).memory["snapshots"]
    n = s.blocked.size
    assert with_snaps == pytest.approx(min(100, s.planner.iterations) * n * 4)
    assert "snapshots" not in estimate(s, snapshots=False).memory


def test_bundled_scenarios_are_within_budget() -> None:
    from antpath.scenarios.config.budget import check_budget
    from antpath.scenarios.config.loader import bundled

    for path in bundled():
        check_budget(load_scenario(path), snapshots=True, simulate=True)


# ---- names, text and validation before output ------------------------------------------


@pytest.mark.parametrize(
    ("name", "needle"),
    [
        ("a\\u0000b", "\\x00"),
        ("x" * 237, "1 to 100 characters"),
        ("x" * 300, "1 to 100 characters"),
        ("a\\nb\\u001b[31mRED", "\\x1b"),
    ],
    ids=["nul", "237-chars", "300-chars", "newline-and-escape"],
)
def test_bad_names_fail_before_any_work(tmp_path: Path, name: str, needle: str) -> None:
    path = scenario_file(tmp_path, BASE.replace('name = "t"', f'name = "{name}"'))
    proc = antpath(tmp_path, "run", path.name, "--out", "out")
    assert_clean(proc, 2, "name", needle)
    assert "\x1b" not in proc.stderr and proc.stdout == ""
    assert not (tmp_path / "out").exists()


def test_exit_2_after_loading_leaves_no_folder(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "run", path.name, "--set", "map.start=[8, 8]", "--out", "a/b")
    assert_clean(proc, 2, "map.start")
    assert not (tmp_path / "a").exists()


@pytest.mark.parametrize(
    ("text", "code", "needle"),
    [
        ("\ufeff" + BASE, 0, ""),
        ("x = " + "[" * 3000 + "]" * 3000 + "\n" + BASE, 2, "nested"),
    ],
    ids=["bom", "deeply-nested"],
)
def test_toml_oddities(tmp_path: Path, text: str, code: int, needle: str) -> None:
    path = scenario_file(tmp_path, text)
    assert_clean(antpath(tmp_path, "plan", path.name), code, needle)


def test_threat_on_the_start_with_zero_safety_radius_names_the_threat(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    args = ["--set", "map.threats=[[5, 5], [0, 0]]", "--set", "map.safety_radius=0"]
    args += ["--set", "map.threat_radius=0", "--set", "planner.r_critical=0"]
    proc = antpath(tmp_path, "plan", path.name, *args)
    assert_clean(proc, 2, "map.threats[1]", "map.threats[1] at")


def test_a_path_never_falls_back_to_a_bundledscenario_file(tmp_path: Path) -> None:
    assert_clean(antpath(tmp_path, "plan", "/nonexistent/dir/paper_table1"), 2, "no such file")


def test_tune_with_an_extreme_robot_is_a_clean_error(tmp_path: Path) -> None:
    args = ["--set", "robot.mass=1000", "--set", "robot.motor_lag=1"]
    assert_clean(antpath(tmp_path, "tune", "paper_table1", *args), 2, "robot")


def test_no_record_keeps_no_pheromone_snapshots() -> None:

    s = load_scenario("paper_table1", ["planner.iterations=4"])
    assert run_scenario(s, simulate=False, snapshots=False).plan.pheromone is None
    assert run_scenario(s, simulate=False, snapshots=True).plan.pheromone is not None


def test_budget_estimate_worked_by_hand(tmp_path: Path) -> None:
    from antpath.planner.problem import BYTES_PER_NODE
    from antpath.scenarios.config.budget import BYTES_PER_SAMPLE, estimate

    s = load_scenario(scenario_file(tmp_path))  # 20 m square at G = 2: 11 x 11 nodes, 2 threats
    est = estimate(s, simulate=True)
    assert (est.nx, est.ny, est.threats) == (11, 11, 2)
    assert est.memory["grid"] == 121 * BYTES_PER_NODE
    # smoothing a 20 sqrt(2) m line: checked every min(G / 4, 5 cm) and sampled every 5 cm
    points = 2 * 20 * 2**0.5 / 0.05
    assert est.smooth_points == pytest.approx(points)
    assert est.threat_pairs == pytest.approx((5 * 121 + points) * 2)
    assert est.ant_steps == 4 * 5 * 44  # ants x iterations x min(122, 2 (11 + 11)) steps
    drive_s = 3.0 * (20 * 2**0.5 / 1.0 + 2.0) + 10.0  # factor (straight line / cruise + 2 s) + 10
    assert est.drive_s == pytest.approx(drive_s)
    assert est.physics_steps == pytest.approx((drive_s + 2.0) * 240.0)
    assert est.memory["drive record"] == pytest.approx((drive_s + 2.0) * 60.0 * BYTES_PER_SAMPLE)


def test_the_api_checks_the_budget_and_the_drive_from_the_planned_length(tmp_path: Path) -> None:
    import antpath
    from antpath.scenarios.config.budget import check_budget
    from antpath.scenarios.errors import ScenarioError

    s = antpath.load_scenario(scenario_file(tmp_path), ["planner.ants=1000000000"])
    with pytest.raises(ScenarioError, match="ant steps"):
        antpath.plan(s)
    with pytest.raises(ScenarioError, match="ant steps"):
        antpath.run(s)
    s = antpath.load_scenario(scenario_file(tmp_path))
    check_budget(s, simulate=True)  # the straight line fits; a 1e7 m planned path does not
    with pytest.raises(ScenarioError, match=r"map\.goal.*simulated"):
        check_budget(s, simulate=True, path_length=1e7)
