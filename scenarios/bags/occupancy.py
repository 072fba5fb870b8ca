"""Maps in ROS 2 bags: the last ``nav_msgs/OccupancyGrid`` of a topic, as arrays or as a
map_server map for ``map.occupancy`` (plan on the map a robot built)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.planner.maps.occupancy import OccupancyMap
from antpath.scenarios.bags.opening import connections, messages, open_bag
from antpath.scenarios.errors import ScenarioError, safe_text

MAP_TYPE = "nav_msgs/msg/OccupancyGrid"


@dataclass(frozen=True, eq=False)
class GridMap:
    """An ``OccupancyGrid`` as arrays.

    Attributes
    ----------
    cells : numpy.ndarray of int8, shape (H, W)
        0 free, 100 occupied, -1 unknown (other values as published); row 0 at the bottom.
    resolution : float
        Cell size, m.
    corner : tuple of float
        Lower-left corner of cell (0, 0), m.
    """

    cells: NDArray[np.int8]
    resolution: float
    corner: tuple[float, float]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the map, m."""
        h, w = self.cells.shape
        x0, y0 = self.corner
        return (x0, y0, x0 + w * self.resolution, y0 + h * self.resolution)


def read_grid(reader: Any, src: str, topic: str, max_cells: int | None = None) -> GridMap:
    """The last ``OccupancyGrid`` on ``topic`` (refused when rotated, empty or larger than
    ``max_cells``)."""
    _, msg = messages(reader, connections(reader, src, topic, (MAP_TYPE,)), src, topic)[-1]
    info = msg.info
    q = info.origin.orientation
    if abs(q.z) > 1e-9 or abs(q.x) > 1e-9 or abs(q.y) > 1e-9:
        raise ScenarioError(src, topic, "the map's origin is rotated; only yaw 0 is supported")
    # resolution is a float32: read it as the shortest decimal that float32 holds (0.05, not
    # 0.0500000007), as the map's author wrote it
    res = float(np.format_float_positional(np.float32(info.resolution), unique=True))
    h, w = int(info.height), int(info.width)
    if h * w == 0 or not np.isfinite(res) or res <= 0.0 or len(msg.data) != h * w:
        raise ScenarioError(
            src,
            topic,
            f"a {w} x {h} map of resolution {res:g} m with "
            f"{len(msg.data)} cells: needs width x height cells, resolution > 0",
        )
    if max_cells is not None and h * w > max_cells:
        raise ScenarioError(src, topic, f"a {w} x {h} map has more than {max_cells:,} cells")
    cells = np.asarray(msg.data, dtype=np.int8).reshape(h, w)
    return GridMap(cells, res, (float(info.origin.position.x), float(info.origin.position.y)))


#: map_server's usual thresholds on an ``OccupancyGrid`` value / 100: above occupied, below free.
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196


def is_bag(path: Path) -> bool:
    """True for a ROS 2 bag: a folder with ``metadata.yaml``, or an ``.mcap`` / ``.db3`` file."""
    return (path / "metadata.yaml").is_file() or path.suffix.lower() in (".mcap", ".db3")


def occupancy_from_bag(path: Path, topic: str, scenario: str, max_cells: int) -> OccupancyMap:
    """The last ``OccupancyGrid`` on ``topic`` of a bag, as a map_server map (``kind "ros"``).

    A value ``v`` in 0..100 is the occupancy probability ``v / 100``: above
    :data:`OCCUPIED_THRESH` occupied, below :data:`FREE_THRESH` free, otherwise (and -1)
    unknown. ``scenario`` names the scenario file in messages (key ``map.occupancy``).
    """
    src = safe_text(str(path))
    try:
        reader = open_bag(path)
        try:
            grid = read_grid(reader, src, topic, max_cells)
        finally:
            reader.close()
    except ScenarioError as exc:
        raise ScenarioError(scenario, "map.occupancy", str(exc)) from None
    p = grid.cells.astype(np.float64) / 100.0
    known = grid.cells >= 0
    res = grid.resolution
    return OccupancyMap(
        blocked=known & (p > OCCUPIED_THRESH),
        unknown=~known | ((p >= FREE_THRESH) & (p <= OCCUPIED_THRESH)),
        kind="ros",
        resolution=res,
        origin=(grid.corner[0] + 0.5 * res, grid.corner[1] + 0.5 * res),
        source=src,
    )
