"""``map.occupancy`` naming a ROS 2 bag: plan on the map a robot recorded."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import Writer

from antpath.scenarios.bags import messages as bm
from antpath.scenarios.bags.write import map_cells
from antpath.scenarios.cli.main import main
from antpath.scenarios.config.catalog import DATA_DIR
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.errors import ScenarioError

WAREHOUSE = DATA_DIR / "warehouse_threats.toml"


def _map_bag(path: Path, cells: np.ndarray, res: float, corner, topic: str = "/map") -> Path:
    ts = bm.typestore()
    with Writer(path, version=9) as w:
        c = w.add_connection(topic, "nav_msgs/msg/OccupancyGrid", typestore=ts)
        msg = bm.occupancy_message(0, cells, res, corner)
        w.write(c, 0, ts.serialize_cdr(msg, "nav_msgs/msg/OccupancyGrid"))
    return path


def _scenario(tmp: Path, occupancy: str, extra: str = "") -> Path:
    text = WAREHOUSE.read_text().replace('occupancy = "maps/warehouse.yaml"',
                                         f'occupancy = "{occupancy}"{extra}')  # fmt: skip
    (tmp / "w.toml").write_text(text)
    return tmp / "w.toml"


def test_a_bag_map_gives_the_nodes_of_the_map_server_map(tmp_path: Path) -> None:
    yaml = load_scenario(WAREHOUSE)
    cells, res, corner = map_cells(yaml)  # the map as antpath run --bag publishes it
    assert set(np.unique(cells)) == {-1, 0, 100}
    _map_bag(tmp_path / "robot_bag", cells, res, corner, topic="/slam/map")
    bag = load_scenario(_scenario(tmp_path, "robot_bag", '\ntopic = "/slam/map"'))
    assert bag.occupancy.resolution == yaml.occupancy.resolution
    assert bag.occupancy.origin == pytest.approx(yaml.occupancy.origin, abs=1e-12)
    assert np.array_equal(bag.occupancy.blocked, yaml.occupancy.blocked)
    assert np.array_equal(bag.occupancy.unknown, yaml.occupancy.unknown)
    assert np.array_equal(bag.blocked, yaml.blocked) and bag.blocked.any()


def test_grey_values_are_read_with_map_servers_thresholds(tmp_path: Path) -> None:
    cells = np.array([[0, 19, 20, 65], [66, 100, -1, 0]], dtype=np.int8)
    _map_bag(tmp_path / "b", cells, 0.5, (0.0, 0.0))
    text = ('name = "g"\n[map]\noccupancy = "b"\ngrid = 0.5\nstart = [0.25, 0.25]\n'
            'goal = [1.75, 0.25]\nunknown = "free"\n')  # fmt: skip
    (tmp_path / "g.toml").write_text(text)
    occ = load_scenario(tmp_path / "g.toml").occupancy
    assert occ.blocked.tolist() == [[False, False, False, False], [True, True, False, False]]
    assert occ.unknown.tolist() == [[False, False, True, True], [False, False, True, False]]


@pytest.mark.parametrize(
    ("occupancy", "extra", "needle"),
    [
        ("robot_bag", '\ntopic = "/nope"', "/nope: no such topic in the bag"),
        ("maps/warehouse.yaml", '\ntopic = "/map"', "map.topic: only with a ROS 2 bag"),
    ],
)
def test_a_bad_bag_map_names_the_key(tmp_path: Path, occupancy: str, extra: str, needle: str):
    yaml = load_scenario(WAREHOUSE)
    _map_bag(tmp_path / "robot_bag", *map_cells(yaml))
    (tmp_path / "maps").mkdir()
    for f in ("warehouse.yaml", "warehouse.pgm"):
        (tmp_path / "maps" / f).write_bytes((WAREHOUSE.parent / "maps" / f).read_bytes())
    with pytest.raises(ScenarioError) as info:
        load_scenario(_scenario(tmp_path, occupancy, extra))
    assert needle in str(info.value)


def test_the_bag_map_cannot_be_overwritten_by_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    yaml = load_scenario(WAREHOUSE)
    bag = _map_bag(tmp_path / "robot_bag", *map_cells(yaml))
    code = main(["run", str(_scenario(tmp_path, "robot_bag")), "--out", str(tmp_path),
                 "--bag", str(bag)])  # fmt: skip
    assert code == 2 and "holds this run's occupancy map" in capsys.readouterr().err
