"""The drive layer of a recording (``sim_time``): robot pose, trail, lookahead, tracking plots.

Helpers of :mod:`scenarios.outputs.recording`, as :mod:`scenarios.outputs.recording_layers` (whose
draw order and scalar plots they share): the closed-loop trajectory sent with ``send_columns``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
from numpy.typing import NDArray

from antpath.scenarios.outputs.recording_layers import ORDER, log_scalars

#: Most points of the robot trail and most trail updates in a recording.
TRAIL_POINTS, TRAIL_UPDATES = 2000, 400


def _field(traj: Any, name: str) -> NDArray[np.float64] | None:
    """A trajectory attribute as a float array, or None when the trajectory lacks it."""
    v = getattr(traj, name, None)
    return None if v is None else np.asarray(v, dtype=np.float64)


def _pairs(traj: Any, left: str, right: str) -> NDArray[np.float64] | None:
    """Two trajectory attributes side by side, shape ``(N, 2)``, or None if one is missing."""
    lv, rv = _field(traj, left), _field(traj, right)
    return None if lv is None or rv is None else np.c_[lv, rv]


def _footprint(
    x: NDArray[Any], y: NDArray[Any], th: NDArray[Any], length: float, width: float
) -> NDArray[np.float64]:
    """Closed rectangle outlines, shape ``(N, 5, 2)``: one strip per pose."""
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]]) * [0.5 * length, 0.5 * width]
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    px = x[:, None] + c * corners[:, 0] - s * corners[:, 1]
    py = y[:, None] + s * corners[:, 0] + c * corners[:, 1]
    return np.stack([px, py], axis=-1)


def log_drive(rec: rr.RecordingStream, scenario: Any, drive: Any) -> None:
    """Timeline ``sim_time``: robot pose, trail, lookahead and the tracking plots."""
    tr = drive.trajectory
    t, x, y, th = (_field(tr, k) for k in ("t", "x", "y", "heading"))
    if t is None or x is None or y is None or th is None:
        raise ValueError("drive.trajectory needs t, x, y and heading arrays")
    n = len(t)
    col = rr.TimeColumn("sim_time", duration=t)
    robot = scenario.robot
    length = float(getattr(robot, "length", 0.0) or 0.5)
    width = float(getattr(robot, "width", 0.0) or getattr(robot, "track_width", 0.0) or 0.4)
    rec.log(
        "world/robot",
        rr.Arrows2D.from_fields(radii=0.05, colors=[0, 230, 255], draw_order=ORDER["robot"]),
        rr.LineStrips2D.from_fields(radii=0.04, colors=[0, 230, 255], draw_order=ORDER["robot"]),
        static=True,
    )
    heading = np.c_[np.cos(th), np.sin(th)] * length
    rec.send_columns(
        "world/robot",
        indexes=[col],
        columns=[
            *rr.Arrows2D.columns(origins=np.c_[x, y], vectors=heading),
            *rr.LineStrips2D.columns(strips=_footprint(x, y, th, length, width)).partition([1] * n),
        ],
    )
    keep = np.unique(np.linspace(0, n - 1, min(n, TRAIL_POINTS)).astype(np.int64))
    upd = np.unique(np.linspace(0, len(keep) - 1, min(len(keep), TRAIL_UPDATES)).astype(np.int64))
    pts = np.c_[x[keep], y[keep]]
    rec.log(
        "world/robot/trail",
        rr.LineStrips2D.from_fields(radii=0.06, colors=[0, 200, 255], draw_order=ORDER["trail"]),
        static=True,
    )
    rec.send_columns(
        "world/robot/trail",
        indexes=[rr.TimeColumn("sim_time", duration=t[keep[upd]])],
        columns=rr.LineStrips2D.columns(strips=[pts[: u + 1] for u in upd]).partition(
            [1] * len(upd)
        ),
    )
    look = _pairs(tr, "lookahead_x", "lookahead_y")
    if look is not None:
        rec.log(
            "world/robot/lookahead",
            rr.Points2D.from_fields(
                radii=0.15, colors=[255, 60, 200], draw_order=ORDER["lookahead"]
            ),
            static=True,
        )
        rec.send_columns(
            "world/robot/lookahead", indexes=[col], columns=rr.Points2D.columns(positions=look)
        )
    contacts = list(getattr(drive, "contact_list", []) or [])
    if contacts:  # every contact marked where it happened, with its time and what was hit
        rec.log(
            "world/contacts",
            rr.Points2D(
                [(c.x, c.y) for c in contacts],
                radii=0.12,
                colors=[255, 0, 0],
                labels=[
                    f"contact {i + 1} at t = {c.t:.2f} s: {c.what}" for i, c in enumerate(contacts)
                ],
                draw_order=ORDER["robot"],
            ),
            static=True,
        )
    cte = _field(tr, "cross_track")
    if cte is not None:
        log_scalars(rec, "plots/cross_track_error", col, cte, ["cross-track error (m)"])
    dev = _field(tr, "plan_deviation")
    if dev is not None:
        log_scalars(rec, "plots/plan_deviation", col, dev, ["distance from the grid plan (m)"])
    v = _field(tr, "v")
    if v is not None:
        log_scalars(rec, "plots/speed", col, v, ["v (m/s)"])
    ws = _pairs(tr, "wheel_left", "wheel_right")
    if ws is not None:
        names = ["left (rad/s)", "right (rad/s)"]
        sp = _pairs(tr, "setpoint_left", "setpoint_right")
        if sp is not None:
            ws, names = np.c_[ws, sp], [*names, "left set-point", "right set-point"]
        log_scalars(rec, "plots/wheel_speed", col, ws, names)
    tq = _pairs(tr, "torque_left", "torque_right")
    if tq is not None:
        log_scalars(rec, "plots/motor_torque", col, tq, ["left (N m)", "right (N m)"])
