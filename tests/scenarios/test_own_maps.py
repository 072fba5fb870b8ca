"""Scenarios on your own maps: ROS YAML, plain images with map.resolution, the bundled floor."""

from __future__ import annotations

import importlib.util
import textwrap
from pathlib import Path

import numpy as np
import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import DATA_DIR, load_scenario
from antpath.scenarios.errors import ScenarioError

# 8 x 4 pixels at 0.25 m (2 m x 1 m), first row = top; one black pixel, one grey (unknown)
ROWS = [
    [254] * 8,
    [254, 254, 254, 0, 254, 254, 254, 254],
    [254] * 6 + [205, 254],
    [254] * 8,
]


def _pgm(path: Path) -> Path:
    path.write_bytes(b"P5\n8 4\n255\n" + bytes(v for r in ROWS for v in r))
    return path


def _scenario(tmp_path: Path, map_keys: str, start="[0.25, 0.25]", goal="[1.75, 0.25]") -> Path:
    text = textwrap.dedent(
        f"""
        name = "own"
        [map]
        grid = 0.5
        start = {start}
        goal = {goal}
        {map_keys}
        [planner]
        algorithm = "dijkstra"
        """
    )
    path = tmp_path / "own.toml"
    path.write_text(text)
    return path


def _yaml(tmp_path: Path) -> None:
    _pgm(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text(
        "image: m.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )


def test_ros_yaml_sampled_onto_a_coarser_grid(tmp_path: Path) -> None:
    _yaml(tmp_path)
    s = load_scenario(_scenario(tmp_path, 'occupancy = "m.yaml"'))
    # G = 0.5 m = 2 x 2 pixels per node: 4 x 2 nodes; the black pixel (image row 1, col 3)
    # lies in node (c 1, r 1), the grey one (row 2, col 6) in node (c 3, r 0)
    assert s.blocked.tolist() == [[False, False, False, True], [False, True, False, False]]
    assert s.node_origin == (0.25, 0.25) and s.map_extent == (0.0, 0.0, 2.0, 1.0)
    p = s.problem()
    assert p.bounds == (0.25, 0.25, 1.75, 0.75)
    s2 = load_scenario(_scenario(tmp_path, 'occupancy = "m.yaml"\nunknown = "free"'))
    assert s2.blocked.tolist() == [[False, False, False, False], [False, True, False, False]]


def test_plain_image_needs_map_resolution_and_honours_origin(tmp_path: Path) -> None:
    _pgm(tmp_path / "m.pgm")
    with pytest.raises(ScenarioError, match=r"map\.resolution: required with an image map"):
        load_scenario(_scenario(tmp_path, 'occupancy = "m.pgm"'))
    keys = 'occupancy = "m.pgm"\nresolution = 0.25\norigin = [10.125, 20.125]'
    s = load_scenario(_scenario(tmp_path, keys, start="[10.25, 20.25]", goal="[11.75, 20.25]"))
    # origin = centre of the lower-left pixel; its corner is (10, 20)
    assert s.map_extent == (10.0, 20.0, 12.0, 21.0)
    assert s.node_origin == (10.25, 20.25)
    assert s.blocked.tolist() == [[False, False, False, True], [False, True, False, False]]


@pytest.mark.parametrize(
    ("keys", "key", "match"),
    [
        ('occupancy = "m.yaml"\nresolution = 0.1', "map.resolution", "gives the resolution"),
        ('occupancy = "m.yaml"\norigin = [1, 1]', "map.origin", "gives the origin"),
        ('occupancy = "m.yaml"\nunknown = "maybe"', "map.unknown", "must be one of"),
        ('bounds = [0, 0, 2, 1]\nresolution = 0.1', "map.resolution", "only with map.occupancy"),
        ('occupancy = "m.gif"', "map.occupancy", "unsupported map format"),
        ('occupancy = "m.pgm"\nresolution = -1.0', "map.resolution", "must be > 0"),
        ('occupancy = "m.pgm"\nresolution = 0.01', "map.grid", "larger than the map"),
    ],
    ids=["yaml-resolution", "yaml-origin", "unknown-value", "resolution-no-map", "suffix",
         "resolution-negative", "grid-too-large"],
)  # fmt: skip
def test_bad_map_keys_name_the_key(tmp_path: Path, keys: str, key: str, match: str) -> None:
    _yaml(tmp_path)
    with pytest.raises(ScenarioError) as exc:
        load_scenario(_scenario(tmp_path, keys))
    assert exc.value.key == key and match in exc.value.message


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("negate: 0\n", "negate: 0\nmode: fancy\n", "m.yaml: mode: must be one of"),
        ("[0.0, 0.0, 0.0]", "[0.0, north, 0.0]", "m.yaml: origin[1]: must be a finite number"),
        ("negate: 0", "negate: 2", "m.yaml: negate: must be 0 or 1 (or false/true), got 2"),
    ],
    ids=["mode", "origin-element", "negate"],
)
def test_cli_bad_yaml_exits_2_with_one_line(tmp_path: Path, capsys, old, new, message) -> None:
    _yaml(tmp_path)
    (tmp_path / "m.yaml").write_text((tmp_path / "m.yaml").read_text().replace(old, new))
    out = tmp_path / "out"
    code = main(["run", str(_scenario(tmp_path, 'occupancy = "m.yaml"')), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "own.toml: map.occupancy:" in err and message in err
    assert not out.exists() or not any(out.iterdir())


def test_scenario_file_that_is_a_fifo_is_refused(tmp_path: Path) -> None:
    import os

    fifo = tmp_path / "s.toml"
    os.mkfifo(fifo)
    with pytest.raises(ScenarioError, match="is a FIFO"):
        load_scenario(fifo)


def test_bundled_warehouse_is_regenerated_byte_for_byte(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location("mk", DATA_DIR / "maps" / "make_warehouse.py")
    mk = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mk)
    pgm, yaml = mk.write(tmp_path)
    for made in (pgm, yaml):
        assert made.read_bytes() == (DATA_DIR / "maps" / made.name).read_bytes()


def test_bundled_warehouse_nodes() -> None:
    s = load_scenario("warehouse_threats")
    assert s.occupancy.kind == "ros" and s.occupancy.shape == (300, 480)
    assert s.blocked.shape == (30, 48) and s.node_origin == (0.5, 0.5)

    def node(x: float, y: float) -> bool:
        return bool(s.blocked[int(y), int(x)])  # node (c, r) covers [c, c + 1) x [r, r + 1)

    assert node(20.5, 6.5) and node(20.5, 7.5)  # rack at y in [6, 7.2]: both rows touched
    assert not node(20.5, 8.5) and not node(29.5, 6.5)  # aisle, cross-aisle
    assert node(0.5, 15.5)  # the outer wall (x in [0.5, 0.8]) blocks the edge column
    assert node(5.5, 4.5)  # the unscanned storage room: unknown, blocked by default
    free = load_scenario("warehouse_threats", ["map.unknown='free'"])
    assert not free.blocked[4, 5] and free.blocked[15, 0]
    # the sampling is conservative: every occupied pixel lies in a blocked node
    rr, cc = np.nonzero(s.occupancy.blocked)
    assert s.blocked[rr // 10, cc // 10].all()


def test_moving_ai_map_with_its_own_resolution(tmp_path: Path) -> None:
    # 4 x 2 cells of 0.25 m on a 0.5 m grid: 2 x 1 nodes, the '@' cell blocks node (c 1)
    (tmp_path / "m.map").write_text("type octile\nheight 2\nwidth 4\nmap\n....\n..@.\n")
    keys = 'occupancy = "m.map"\nresolution = 0.25\norigin = [0.125, 0.125]'
    s = load_scenario(_scenario(tmp_path, keys, start="[0.25, 0.25]", goal="[0.25, 0.25]"))
    assert s.blocked.tolist() == [[False, True]] and s.node_origin == (0.25, 0.25)


def test_no_output_overwrites_the_image_a_map_yaml_names(tmp_path: Path, capsys) -> None:
    _yaml(tmp_path)
    before = (tmp_path / "m.pgm").read_bytes()
    scenario = str(_scenario(tmp_path, 'occupancy = "m.yaml"'))
    code = main(["plan", scenario, "--json", str(tmp_path / "m.pgm")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "m.pgm" in err
    assert (tmp_path / "m.pgm").read_bytes() == before
