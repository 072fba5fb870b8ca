"""Read a recorded run from a ROS 2 bag (sqlite3 or MCAP) with ``rosbags``: poses, paths, map.

:func:`read_recorded` takes the poses of one topic (``nav_msgs/Odometry``,
``geometry_msgs/PoseStamped`` or ``PoseWithCovarianceStamped``), the paths of one
``nav_msgs/Path`` topic, each pose measured against the last path recorded at or before it
(bag time), and optionally the map of one ``nav_msgs/OccupancyGrid`` topic. Anything that
cannot be measured is refused with one :class:`~scenarios.errors.ScenarioError` naming the bag,
the topic and what is allowed: a missing topic, a wrong message type, pose stamps that are not
strictly increasing, an empty path, a pose outside the map, a bag with no messages.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from antpath.scenarios.bag_messages import NS, typestore
from antpath.scenarios.errors import ScenarioError, safe_text
from numpy.typing import NDArray

#: Message types a pose topic may have.
POSE_TYPES = (
    "nav_msgs/msg/Odometry",
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/PoseWithCovarianceStamped",
)
PATH_TYPE = "nav_msgs/msg/Path"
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


@dataclass(frozen=True, eq=False)
class RecordedRun:
    """Poses and the paths they followed, read from a bag.

    Attributes
    ----------
    ns : numpy.ndarray of int64, shape (T,)
        Pose stamps, ns (strictly increasing).
    t : numpy.ndarray, shape (T,)
        Pose stamps, s.
    xy : numpy.ndarray, shape (T, 2)
        Positions, m.
    v : numpy.ndarray, shape (T,)
        Forward speed, m/s (an odometry's twist; else from successive positions).
    paths : list of numpy.ndarray, each (N, 2)
        The paths recorded (m), in bag order.
    path_index : numpy.ndarray of int, shape (T,)
        The path each pose is measured against.
    grid : GridMap or None
        The last map recorded on the map topic.
    custom : dict of str to str
        The bag's ``custom_data`` (``antpath run --bag`` keeps its settings there).
    skipped : int
        Poses recorded before the first path (not measured).
    """

    ns: NDArray[np.int64]
    t: NDArray[np.float64]
    xy: NDArray[np.float64]
    v: NDArray[np.float64]
    paths: list[NDArray[np.float64]]
    path_index: NDArray[np.int64]
    grid: GridMap | None = None
    custom: dict[str, str] = field(default_factory=dict)
    skipped: int = 0


def open_bag(path: Path) -> Any:
    """An open ``rosbags`` reader of the bag folder (or ``.mcap`` / ``.db3`` file) ``path``."""
    from rosbags.rosbag2 import Reader, ReaderError

    src = safe_text(str(path))
    if not path.exists():
        raise ScenarioError(src, "", "no such bag (give a bag folder, .mcap or .db3 file)")
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, OSError, ValueError, KeyError, TypeError) as exc:
        raise ScenarioError(src, "", f"not a readable ROS 2 bag: {safe_text(str(exc))}") from None
    if reader.message_count == 0:
        reader.close()
        raise ScenarioError(src, "", "the bag holds no messages")
    return reader


def _connections(reader: Any, src: str, topic: str, allowed: tuple[str, ...]) -> list[Any]:
    conns = [c for c in reader.connections if c.topic == topic]
    if not conns:
        have = ", ".join(sorted({c.topic for c in reader.connections}))
        raise ScenarioError(src, topic, f"no such topic in the bag (topics: {have})")
    bad = sorted({c.msgtype for c in conns} - set(allowed))
    if bad:
        raise ScenarioError(src, topic, f"has type {bad[0]}; allowed: {', '.join(allowed)}")
    return conns


def _messages(reader: Any, conns: list[Any], src: str, topic: str) -> list[tuple[int, Any]]:
    """``(bag time ns, message)`` of ``conns``; an undecodable message is bad input."""
    de = typestore().deserialize_cdr
    out = []
    try:
        for conn, stamp, raw in reader.messages(connections=conns):
            out.append((int(stamp), de(raw, conn.msgtype)))
    except Exception as exc:  # a corrupt message: rosbags raises its own and struct errors
        raise ScenarioError(
            src, topic, f"a message cannot be decoded: {safe_text(str(exc))}"
        ) from None
    if not out:
        raise ScenarioError(src, topic, "the topic has no messages")
    return out


def read_grid(reader: Any, src: str, topic: str) -> GridMap:
    """The last ``OccupancyGrid`` on ``topic`` (refused when rotated or empty)."""
    _, msg = _messages(reader, _connections(reader, src, topic, (MAP_TYPE,)), src, topic)[-1]
    info = msg.info
    q = info.origin.orientation
    if abs(q.z) > 1e-9 or abs(q.x) > 1e-9 or abs(q.y) > 1e-9:
        raise ScenarioError(src, topic, "the map's origin is rotated; only yaw 0 is supported")
    h, w, res = int(info.height), int(info.width), float(info.resolution)
    if h * w == 0 or not np.isfinite(res) or res <= 0.0 or len(msg.data) != h * w:
        raise ScenarioError(
            src,
            topic,
            f"a {w} x {h} map of resolution {res:g} m with "
            f"{len(msg.data)} cells: needs width x height cells, resolution > 0",
        )
    cells = np.asarray(msg.data, dtype=np.int8).reshape(h, w)
    return GridMap(cells, res, (float(info.origin.position.x), float(info.origin.position.y)))


def _poses(msgs: list[tuple[int, Any]], src: str, topic: str) -> tuple[NDArray, NDArray, NDArray]:
    n = len(msgs)
    ns, xy, v = np.empty(n, np.int64), np.empty((n, 2)), np.full(n, np.nan)
    for k, (_, m) in enumerate(msgs):
        st = m.header.stamp
        ns[k] = st.sec * NS + st.nanosec
        p = m.pose.pose.position if hasattr(m.pose, "pose") else m.pose.position
        xy[k] = p.x, p.y
        if hasattr(m, "twist"):
            v[k] = m.twist.twist.linear.x
    step = np.diff(ns)
    if np.any(step <= 0):
        k = int(np.flatnonzero(step <= 0)[0]) + 1
        what = "repeats" if step[k - 1] == 0 else "goes back from"
        raise ScenarioError(
            src,
            topic,
            f"pose {k}'s stamp {ns[k] / NS:.9f} s {what} "
            f"{ns[k - 1] / NS:.9f} s; stamps must increase strictly",
        )
    if not np.all(np.isfinite(xy)):
        raise ScenarioError(src, topic, "a pose is not finite")
    if np.isnan(v).any():  # no twist: speed from successive positions
        v = np.concatenate(([0.0], np.hypot(*np.diff(xy, axis=0).T) / (step / NS)))
    return ns, xy, v


def read_recorded(
    path: Path,
    pose_topic: str = "/odom",
    plan_topic: str = "/plan",
    map_topic: str | None = "/map",
    map_required: bool = False,
) -> RecordedRun:
    """Read the poses, paths and map of a recorded run (module docstring).

    Parameters
    ----------
    path : pathlib.Path
        Bag folder, or its ``.mcap`` / ``.db3`` file.
    pose_topic, plan_topic : str
        Topics of the poses and the paths.
    map_topic : str or None
        Topic of the map; without it (or when absent and not ``map_required``) poses are not
        checked against a map.
    map_required : bool
        Refuse a bag without ``map_topic`` (the user named it).

    Raises
    ------
    ScenarioError
        Naming the bag, the topic and what is allowed.
    """
    path = Path(path)
    src = safe_text(str(path))
    reader = open_bag(path)
    try:
        pose_msgs = _messages(
            reader, _connections(reader, src, pose_topic, POSE_TYPES), src, pose_topic
        )
        path_msgs = _messages(
            reader, _connections(reader, src, plan_topic, (PATH_TYPE,)), src, plan_topic
        )
        grid = None
        if map_topic is not None and (
            map_required or any(c.topic == map_topic for c in reader.connections)
        ):
            grid = read_grid(reader, src, map_topic)
        custom = _custom(reader)
    finally:
        reader.close()
    ns, xy, v = _poses(pose_msgs, src, pose_topic)
    frames = {m.header.frame_id for _, m in pose_msgs} | {m.header.frame_id for _, m in path_msgs}
    if len(frames - {""}) > 1:
        raise ScenarioError(src, pose_topic, f"poses and paths on {plan_topic} are in different "
                            f"frames ({', '.join(sorted(frames - {''}))}); give a pose topic in "
                            "the paths' frame (e.g. /amcl_pose), as no tf is applied")  # fmt: skip
    paths = []
    for k, (stamp, m) in enumerate(path_msgs):
        if not m.poses:
            raise ScenarioError(src, plan_topic, f"path {k} (at {stamp / NS:.3f} s) has no poses")
        paths.append(np.array([(p.pose.position.x, p.pose.position.y) for p in m.poses]))
    log = np.array([s for s, _ in pose_msgs], dtype=np.int64)
    index = np.searchsorted(np.array([s for s, _ in path_msgs]), log, side="right") - 1
    keep = index >= 0
    if not keep.any():
        raise ScenarioError(
            src,
            plan_topic,
            f"every pose on {pose_topic} comes before the first "
            "path; a pose is measured against the last path before it",
        )
    if grid is not None:
        x0, y0, x1, y1 = grid.extent
        out = np.flatnonzero(
            ~((xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1))
        )
        if len(out):
            k = int(out[0])
            raise ScenarioError(
                src,
                pose_topic,
                f"pose {k} ({xy[k, 0]:.3f}, {xy[k, 1]:.3f}) m at "
                f"{ns[k] / NS:.3f} s is outside the map on {map_topic} "
                f"(x {x0:g}..{x1:g}, y {y0:g}..{y1:g} m)",
            )
    skipped = int(np.count_nonzero(~keep))
    return RecordedRun(
        ns[keep], ns[keep] / NS, xy[keep], v[keep], paths, index[keep], grid, custom, skipped
    )


def _custom(reader: Any) -> dict[str, str]:
    """The bag's ``custom_data`` (rosbags keeps it on the directory reader's metadata)."""
    meta = getattr(getattr(reader, "storage", None), "metadata", None)
    return dict(getattr(meta, "custom", None) or {}) if meta is not None else {}
