"""ROS 2 messages of a run, built with ``rosbags``' type store (no ROS installation).

The messages are the standard ones RViz and Foxglove show: ``nav_msgs/OccupancyGrid``,
``nav_msgs/Path``, ``nav_msgs/Odometry``, ``tf2_msgs/TFMessage`` and
``visualization_msgs/MarkerArray`` (ROS 2 Humble definitions). Time is the simulated clock:
a stamp is ``round(t * 1e9)`` nanoseconds from 0.

The per-sample streams (odometry and tf, 60 a second) are serialised and parsed in one go by
:mod:`scenarios.bags.packed`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Frame of the map, the paths and the driven pose.
MAP_FRAME = "map"
#: Frame of the robot (the child frame of the odometry and of the tf transform).
ROBOT_FRAME = "base_link"
#: Nanoseconds per second.
NS = 1_000_000_000


@cache
def typestore() -> Any:
    """The ``rosbags`` type store of ROS 2 Humble (built once)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def stamps_ns(t: ArrayLike) -> NDArray[np.int64]:
    """Simulated times (s) as stamps in integer nanoseconds."""
    return np.round(np.asarray(t, dtype=float) * NS).astype(np.int64)


def _types() -> Any:
    return typestore().types


def header(ns: int, frame: str = MAP_FRAME) -> Any:
    """``std_msgs/Header`` at ``ns`` nanoseconds in ``frame``."""
    ty = _types()
    stamp = ty["builtin_interfaces/msg/Time"](sec=int(ns // NS), nanosec=int(ns % NS))
    return ty["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)


def pose(x: float, y: float, heading: float) -> Any:
    """``geometry_msgs/Pose`` at ``(x, y)`` (m) facing ``heading`` (rad, about z)."""
    ty = _types()
    q = ty["geometry_msgs/msg/Quaternion"](
        x=0.0, y=0.0, z=math.sin(0.5 * heading), w=math.cos(0.5 * heading)
    )
    return ty["geometry_msgs/msg/Pose"](
        position=ty["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0), orientation=q
    )


def path_message(ns: int, xy: ArrayLike) -> Any:
    """``nav_msgs/Path`` through the vertices ``xy`` (m, shape (N, 2)), each facing the next."""
    ty = _types()
    p = np.asarray(xy, dtype=float).reshape(-1, 2)
    d = np.diff(p, axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0]) if len(d) else np.zeros(0)
    heading = np.append(heading, heading[-1] if len(heading) else 0.0)[: len(p)]
    h = header(ns)
    poses = [
        ty["geometry_msgs/msg/PoseStamped"](header=h, pose=pose(x, y, a))
        for (x, y), a in zip(p.tolist(), heading.tolist(), strict=True)
    ]
    return ty["nav_msgs/msg/Path"](header=h, poses=poses)


def occupancy_message(
    ns: int, cells: NDArray[np.int8], resolution: float, corner: tuple[float, float]
) -> Any:
    """``nav_msgs/OccupancyGrid`` of ``cells`` (row 0 at the bottom; 0, 100 or -1).

    Parameters
    ----------
    ns : int
        Stamp, ns.
    cells : numpy.ndarray of int8, shape (H, W)
        0 free, 100 occupied, -1 unknown; row 0 is the bottom row (as map_server publishes).
    resolution : float
        Cell size, m.
    corner : tuple of float
        The lower-left corner of cell (0, 0), m (``info.origin``).
    """
    ty = _types()
    h, w = cells.shape
    info = ty["nav_msgs/msg/MapMetaData"](
        map_load_time=header(ns).stamp,
        resolution=float(resolution),
        width=int(w),
        height=int(h),
        origin=pose(corner[0], corner[1], 0.0),
    )
    data = np.ascontiguousarray(cells, dtype=np.int8).reshape(-1)
    return ty["nav_msgs/msg/OccupancyGrid"](header=header(ns), info=info, data=data)


def marker(
    ns: int,
    space: str,
    ident: int,
    kind: str,
    xy: tuple[float, float],
    size: tuple[float, float],
    rgba: tuple[float, float, float, float],
    delete: bool = False,
) -> Any:
    """``visualization_msgs/Marker``: a ``"cylinder"`` or ``"cube"`` standing on the floor.

    ``space`` is the marker namespace, ``size`` its x and y extent (m); ``delete`` removes the
    marker ``(space, ident)`` instead.
    """
    ty = _types()
    m = ty["visualization_msgs/msg/Marker"]
    shape = m.CYLINDER if kind == "cylinder" else m.CUBE
    p = pose(xy[0] + 0.0, xy[1] + 0.0, 0.0)
    p.position.z = 0.25
    return m(
        header=header(ns),
        ns=space,
        id=int(ident),
        type=shape,
        action=m.DELETE if delete else m.ADD,
        pose=p,
        scale=ty["geometry_msgs/msg/Vector3"](x=float(size[0]), y=float(size[1]), z=0.5),
        color=ty["std_msgs/msg/ColorRGBA"](r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]),
        lifetime=ty["builtin_interfaces/msg/Duration"](sec=0, nanosec=0),
        frame_locked=False,
        points=[],
        colors=[],
        texture_resource="",
        texture=ty["sensor_msgs/msg/CompressedImage"](
            header=header(0), format="", data=np.zeros(0, np.uint8)
        ),
        uv_coordinates=[],
        text="",
        mesh_resource="",
        mesh_file=ty["visualization_msgs/msg/MeshFile"](filename="", data=np.zeros(0, np.uint8)),
        mesh_use_embedded_materials=False,
    )


def marker_array(markers: Sequence[Any]) -> Any:
    """``visualization_msgs/MarkerArray`` of ``markers``."""
    return _types()["visualization_msgs/msg/MarkerArray"](markers=list(markers))


def odometry(ns: int, x: float, y: float, heading: float, v: float, omega: float) -> Any:
    """``nav_msgs/Odometry`` in the map frame: pose and forward / yaw rate (m/s, rad/s)."""
    ty = _types()
    vec, cov = ty["geometry_msgs/msg/Vector3"], np.zeros(36)
    twist = ty["geometry_msgs/msg/Twist"](
        linear=vec(x=float(v), y=0.0, z=0.0), angular=vec(x=0.0, y=0.0, z=float(omega))
    )
    return ty["nav_msgs/msg/Odometry"](
        header=header(ns),
        child_frame_id=ROBOT_FRAME,
        pose=ty["geometry_msgs/msg/PoseWithCovariance"](pose=pose(x, y, heading), covariance=cov),
        twist=ty["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=cov.copy()),
    )


def transform(ns: int, x: float, y: float, heading: float) -> Any:
    """``tf2_msgs/TFMessage`` with the one transform map -> base_link."""
    ty = _types()
    q = pose(x, y, heading).orientation
    tr = ty["geometry_msgs/msg/Transform"](
        translation=ty["geometry_msgs/msg/Vector3"](x=float(x), y=float(y), z=0.0), rotation=q
    )
    stamped = ty["geometry_msgs/msg/TransformStamped"](
        header=header(ns), child_frame_id=ROBOT_FRAME, transform=tr
    )
    return ty["tf2_msgs/msg/TFMessage"](transforms=[stamped])
