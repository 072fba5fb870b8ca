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
from numpy.typing import NDArray

from antpath.scenarios.bags.messages import NS
from antpath.scenarios.bags.occupancy import GridMap, read_grid
from antpath.scenarios.bags.opening import (
    connections,
    custom_data,
    decode,
    messages,
    open_bag,
    raw_messages,
)
from antpath.scenarios.bags.packed import PackedStream
from antpath.scenarios.errors import ScenarioError, safe_text

#: Message types a pose topic may have.
POSE_TYPES = (
    "nav_msgs/msg/Odometry",
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/PoseWithCovarianceStamped",
)
PATH_TYPE = "nav_msgs/msg/Path"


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


def _pose_fields(
    raw: list[tuple[int, str, Any]], src: str, topic: str
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], set[str]]:
    """Stamps (ns), positions (m), twist speeds (m/s, NaN without) and frames of the poses.

    One layout throughout (the usual case) is parsed at once (:mod:`scenarios.bags.packed`);
    otherwise each message is decoded.
    """
    (first,) = decode(raw[:1], src, topic)
    m0, types = first[1], {msgtype for _, msgtype, _ in raw}
    if len(types) == 1:
        child = getattr(m0, "child_frame_id", "")
        fields = PackedStream(raw[0][1], m0.header.frame_id, child).parse([r for *_, r in raw])
        if fields is not None:
            xy = np.column_stack((fields["x"], fields["y"]))
            v = fields.get("v", np.full(len(raw), np.nan))
            return fields["ns"], xy, v, {m0.header.frame_id}
    msgs = decode(raw, src, topic)
    n = len(msgs)
    ns, xy, v = np.empty(n, np.int64), np.empty((n, 2)), np.full(n, np.nan)
    for k, (_, m) in enumerate(msgs):
        st = m.header.stamp
        ns[k] = st.sec * NS + st.nanosec
        p = m.pose.pose.position if hasattr(m.pose, "pose") else m.pose.position
        xy[k] = p.x, p.y
        if hasattr(m, "twist"):
            v[k] = m.twist.twist.linear.x
    return ns, xy, v, {m.header.frame_id for _, m in msgs}


def _poses(
    raw: list[tuple[int, str, Any]], src: str, topic: str
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], set[str]]:
    """:func:`_pose_fields`, checked: stamps strictly increasing, positions finite."""
    ns, xy, v, frames = _pose_fields(raw, src, topic)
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
    return ns, xy, v, frames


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
        pose_raw = raw_messages(
            reader, connections(reader, src, pose_topic, POSE_TYPES), src, pose_topic
        )
        path_msgs = messages(
            reader, connections(reader, src, plan_topic, (PATH_TYPE,)), src, plan_topic
        )
        grid = None
        if map_topic is not None and (
            map_required or any(c.topic == map_topic for c in reader.connections)
        ):
            grid = read_grid(reader, src, map_topic)
        custom = custom_data(reader)
    finally:
        reader.close()
    ns, xy, v, frames = _poses(pose_raw, src, pose_topic)
    frames |= {m.header.frame_id for _, m in path_msgs}
    if len(frames - {""}) > 1:
        raise ScenarioError(src, pose_topic, f"poses and paths on {plan_topic} are in different "
                            f"frames ({', '.join(sorted(frames - {''}))}); give a pose topic in "
                            "the paths' frame (e.g. /amcl_pose), as no tf is applied")  # fmt: skip
    paths = []
    for k, (stamp, m) in enumerate(path_msgs):
        if not m.poses:
            raise ScenarioError(src, plan_topic, f"path {k} (at {stamp / NS:.3f} s) has no poses")
        paths.append(np.array([(p.pose.position.x, p.pose.position.y) for p in m.poses]))
    log = np.array([t for t, _, _ in pose_raw], dtype=np.int64)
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
