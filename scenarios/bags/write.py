"""A run as a ROS 2 bag (``antpath run --bag``), written with ``rosbags``.

Topics, all stamped on the simulated clock (nanoseconds from 0):

============== ================================ =============================================
topic          type                             what
============== ================================ =============================================
``/map``       ``nav_msgs/OccupancyGrid``       the map: a map_server map's own cells, else
                                                the planner's node lattice (0 / 100 / -1)
``/plan``      ``nav_msgs/Path``                the grid plan (joined, after re-plans)
``/reference`` ``nav_msgs/Path``                the path the controller followed (the
                                                smoothed reference, or the plan with stops)
``/odom``      ``nav_msgs/Odometry``            the driven pose and speeds, control rate
``/tf``        ``tf2_msgs/TFMessage``           map -> base_link, with each pose
``/threats``   ``visualization_msgs/MarkerArray`` the threat posts at the start
``/events``    ``visualization_msgs/MarkerArray`` each ``[[events]]`` change at its time
============== ================================ =============================================

The bag's ``custom_data`` (``metadata.yaml``) keeps what a pose track alone cannot tell, so
that ``antpath track`` reproduces the run's figures: :data:`LOOKAHEAD_KEY`,
:data:`CRUISE_KEY`, :data:`GOAL_KEY` (the stamp at which the goal was reached, empty when it
was not) and :data:`CRUISE_SAMPLES_KEY` (the stamp intervals where the planned speed is cruise).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.scenarios.bags import messages as bm
from antpath.scenarios.bags.packed import PackedStream

#: Storage formats of ``--bag-storage`` (rosbags' plugin names).
STORAGES = ("mcap", "sqlite3")
#: ``custom_data`` keys (module docstring).
LOOKAHEAD_KEY = "antpath/lookahead_m"
CRUISE_KEY = "antpath/cruise_speed_m_s"
GOAL_KEY = "antpath/goal_reached_ns"
CRUISE_SAMPLES_KEY = "antpath/cruise_expected_ns"
#: Colours (r, g, b, a) of threat posts, added threats and blocks.
_POST, _ADDED, _BLOCK = (0.85, 0.1, 0.1, 0.9), (0.55, 0.1, 0.7, 0.9), (0.55, 0.1, 0.7, 0.5)


def map_cells(scenario: Any) -> tuple[NDArray[np.int8], float, tuple[float, float]]:
    """``(cells, resolution, lower-left corner)`` of the scenario's ``/map``.

    A map_server map (``kind == "ros"``) is published as its file gives it; any other map is
    the planner's node lattice (``G x G`` cells centred on the nodes).
    """
    occ = scenario.occupancy
    if occ is not None and occ.kind == "ros":
        res = float(occ.resolution)
        cells = np.where(occ.blocked, 100, np.where(occ.unknown, -1, 0)).astype(np.int8)
        return cells, res, (occ.origin[0] - 0.5 * res, occ.origin[1] - 0.5 * res)
    problem = scenario.problem()
    g = float(problem.grid)
    blocked = (
        problem.blocked
        if problem.blocked is not None
        else np.zeros((problem.ny, problem.nx), dtype=bool)
    )
    cells = np.where(np.asarray(blocked, dtype=bool), 100, 0).astype(np.int8)
    return cells, g, (problem.xmin - 0.5 * g, problem.ymin - 0.5 * g)


def _intervals(ns: NDArray[np.int64], mask: NDArray[np.bool_]) -> list[list[int]]:
    """``[[first, last], ...]`` stamps of the runs of True in ``mask``."""
    m = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    edges = np.flatnonzero(np.diff(m.astype(np.int8)))
    return [[int(ns[a]), int(ns[b - 1])] for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _event_markers(scenario: Any) -> list[tuple[int, Any]]:
    """``(stamp, MarkerArray)`` of every scenario event, in time order."""
    m = scenario.map
    out = []
    for i, ev in enumerate(scenario.events):
        ns = int(bm.stamps_ns(ev.time))
        d = 2.0 * m.threat_radius
        if ev.add_threat is not None:
            mk = bm.marker(
                ns, "threats", len(m.threats) + i, "cylinder", ev.add_threat, (d, d), _ADDED
            )
        elif ev.remove_threat is not None:
            mk = bm.marker(
                ns, "threats", ev.remove_threat, "cylinder", (0.0, 0.0), (d, d), _POST, delete=True
            )
        else:
            x0, y0, x1, y1 = ev.block
            mk = bm.marker(
                ns,
                "blocks",
                i,
                "cube",
                (0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                (x1 - x0, y1 - y0),
                _BLOCK,
            )
        out.append((ns, bm.marker_array([mk])))
    return sorted(out, key=lambda e: e[0])


def write_bag(path: Path, run: Any, storage: str = "mcap") -> Path:
    """Write a driven run as a ROS 2 bag folder ``path`` (which must not exist yet).

    Parameters
    ----------
    path : pathlib.Path
        The bag folder to create.
    run : RunResult
        A run with a drive.
    storage : str
        ``"mcap"`` (default) or ``"sqlite3"``.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer

    ts, sc, drive = bm.typestore(), run.scenario, run.drive
    tr = drive.trajectory
    ns = bm.stamps_ns(tr.t)
    ctrl = sc.controller
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=9, storage_plugin=plugin) as w:
        w.set_custom_data(LOOKAHEAD_KEY, repr(float(ctrl.lookahead(ctrl.cruise_speed))))
        w.set_custom_data(CRUISE_KEY, repr(float(ctrl.cruise_speed)))
        reached = drive.metrics.reached_goal
        w.set_custom_data(GOAL_KEY, str(int(ns[drive.goal_index])) if reached else "")
        if drive.cruise_expected is not None:
            w.set_custom_data(CRUISE_SAMPLES_KEY, json.dumps(_intervals(ns, drive.cruise_expected)))

        def once(topic: str, msgtype: str, stamp: int, msg: Any) -> Any:
            conn = w.add_connection(topic, msgtype, typestore=ts)
            w.write(conn, stamp, ts.serialize_cdr(msg, msgtype))
            return conn

        cells, res, corner = map_cells(sc)
        once("/map", "nav_msgs/msg/OccupancyGrid", 0, bm.occupancy_message(0, cells, res, corner))
        plan = drive.plan if drive.plan is not None else run.plan.waypoints
        once("/plan", "nav_msgs/msg/Path", 0, bm.path_message(0, plan))
        once("/reference", "nav_msgs/msg/Path", 0, bm.path_message(0, drive.waypoints))
        d = 2.0 * sc.map.threat_radius
        posts = [
            bm.marker(0, "threats", i, "cylinder", tuple(p), (d, d), _POST)
            for i, p in enumerate(sc.map.threats)
        ]
        once("/threats", "visualization_msgs/msg/MarkerArray", 0, bm.marker_array(posts))
        events = _event_markers(sc)
        if events:
            conn = w.add_connection("/events", "visualization_msgs/msg/MarkerArray", typestore=ts)
            for stamp, msg in events:
                w.write(conn, stamp, ts.serialize_cdr(msg, "visualization_msgs/msg/MarkerArray"))
        streams = [
            ("/odom", PackedStream("nav_msgs/msg/Odometry"), (tr.v, tr.omega)),
            ("/tf", PackedStream("tf2_msgs/msg/TFMessage"), ()),
        ]
        conns, rows = [], []
        for topic, stream, extra in streams:
            conns.append(w.add_connection(topic, stream.msgtype, typestore=ts))
            rows.append(stream.rows(ns, tr.x, tr.y, tr.heading, *extra))
        odom, tf = rows
        for k, stamp in enumerate(ns.tolist()):
            w.write(conns[0], stamp, odom[k].data)
            w.write(conns[1], stamp, tf[k].data)
    return Path(path)
