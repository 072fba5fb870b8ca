"""Bags made in the tests with the library's own writer (``rosbags``) and message builders."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer

from antpath.scenarios.bags import messages as bm

RATE = 60.0  # [Hz] of the pose tracks made here


def pose_message(
    msgtype: str, ns: int, x: float, y: float, heading: float, v: float = 0.0, frame: str = "map"
):
    """A pose of any supported type at ``ns``."""
    ty = bm.typestore().types
    if msgtype == "nav_msgs/msg/Odometry":
        msg = bm.odometry(ns, x, y, heading, v, 0.0)
        msg.header.frame_id = frame
        return msg
    if msgtype == "geometry_msgs/msg/PoseStamped":
        return ty[msgtype](header=bm.header(ns, frame), pose=bm.pose(x, y, heading))
    cov = ty["geometry_msgs/msg/PoseWithCovariance"](
        pose=bm.pose(x, y, heading), covariance=np.zeros(36)
    )
    return ty[msgtype](header=bm.header(ns, frame), pose=cov)


def write_bag(
    path: Path,
    poses: list[tuple[int, float, float, float]] | None = None,
    paths: list[tuple[int, np.ndarray]] = (),
    pose_type: str = "nav_msgs/msg/Odometry",
    grid: tuple[np.ndarray, float, tuple[float, float]] | None = None,
    pose_topic: str = "/odom",
    plan_topic: str = "/plan",
    plan_type: str = "nav_msgs/msg/Path",
    storage: str = "mcap",
    log_times: list[int] | None = None,
    pose_frame: str = "map",
) -> Path:
    """A bag with ``poses`` ``(ns, x, y, heading)``, ``paths`` ``(ns, xy)`` and a map.

    ``log_times`` are the poses' bag times (default: their stamps).
    """
    ts = bm.typestore()
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=9, storage_plugin=plugin) as w:
        if grid is not None:
            c = w.add_connection("/map", "nav_msgs/msg/OccupancyGrid", typestore=ts)
            w.write(
                c, 0, ts.serialize_cdr(bm.occupancy_message(0, *grid), "nav_msgs/msg/OccupancyGrid")
            )
        if paths:
            c = w.add_connection(plan_topic, plan_type, typestore=ts)
            for ns, xy in paths:
                msg = (
                    bm.path_message(ns, xy)
                    if plan_type.endswith("Path")
                    else pose_message(plan_type, ns, *xy[0], 0.0)
                )
                w.write(c, ns, ts.serialize_cdr(msg, plan_type))
        if poses is not None:
            c = w.add_connection(pose_topic, pose_type, typestore=ts)
            for k, (ns, x, y, h) in enumerate(poses):
                log = ns if log_times is None else log_times[k]
                w.write(
                    c,
                    log,
                    ts.serialize_cdr(
                        pose_message(pose_type, ns, x, y, h, 1.0, pose_frame), pose_type
                    ),
                )
    return path


def straight_track(
    n: int, offset: float, speed: float = 1.0
) -> list[tuple[int, float, float, float]]:
    """``n`` poses at :data:`RATE` along +x at ``speed`` (m/s), ``offset`` m to the left."""
    t = np.arange(n) / RATE
    ns = bm.stamps_ns(t)
    return [(int(s), speed * float(tt), offset, 0.0) for s, tt in zip(ns, t, strict=True)]
