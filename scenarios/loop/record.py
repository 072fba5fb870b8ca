"""What the closed loop records: one row per control tick in named columns, and the trajectory.

:class:`DriveRecord` holds the rows while the robot drives (a numpy structured array whose
columns are :data:`RECORD_COLUMNS`); :meth:`DriveRecord.trajectory` turns the rows driven into
a :class:`Trajectory`, one array per column plus the distances to the reference and the plan.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from antpath.controller.metrics import cross_track

if TYPE_CHECKING:
    from antpath.controller.pursuit import Command
    from antpath.sim import RobotState


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Robot trajectory sampled at the control rate (SI units, world frame).

    Attributes
    ----------
    t : s; x, y : m; heading : rad; v : m/s; omega : rad/s
    wheel_left, wheel_right : measured wheel speeds, rad/s
    setpoint_left, setpoint_right : wheel-speed set-points, rad/s
    torque_left, torque_right : motor torques, N m
    lookahead_x, lookahead_y : pure-pursuit carrot, m
    cross_track : distance to the followed reference, m
    energy : cumulative electrical energy drawn, J
    arc_length : arc length of the robot's projection on the reference, m
    plan_deviation : distance to the grid plan, m
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    heading: NDArray[np.float64]
    v: NDArray[np.float64]
    omega: NDArray[np.float64]
    wheel_left: NDArray[np.float64]
    wheel_right: NDArray[np.float64]
    setpoint_left: NDArray[np.float64]
    setpoint_right: NDArray[np.float64]
    torque_left: NDArray[np.float64]
    torque_right: NDArray[np.float64]
    lookahead_x: NDArray[np.float64]
    lookahead_y: NDArray[np.float64]
    cross_track: NDArray[np.float64]
    energy: NDArray[np.float64]
    arc_length: NDArray[np.float64]
    plan_deviation: NDArray[np.float64]

    def arrays(self) -> dict[str, NDArray[np.float64]]:
        """The arrays by name."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    @property
    def xy(self) -> NDArray[np.float64]:
        """The positions, shape ``(T, 2)``, m."""
        return np.stack((self.x, self.y)).T


#: The columns recorded at each control tick (the :class:`Trajectory` attributes of the same
#: names): the robot's state, the wheel set-points, the carrot and the arc length.
RECORD_COLUMNS = (
    "t", "x", "y", "heading", "v", "omega", "wheel_left", "wheel_right",
    "setpoint_left", "setpoint_right", "torque_left", "torque_right",
    "lookahead_x", "lookahead_y", "energy", "arc_length",
)  # fmt: skip
RECORD_DTYPE = np.dtype([(name, np.float64) for name in RECORD_COLUMNS])


class DriveRecord:
    """The rows a drive records, one per control tick, in the columns of :data:`RECORD_COLUMNS`.

    Parameters
    ----------
    n : int
        Rows to make room for (the most control ticks the drive can take).

    Attributes
    ----------
    rows : numpy.ndarray, shape (n,), dtype :data:`RECORD_DTYPE`
        The rows; ``rows["t"]`` is the time column, and so on (zero where not yet driven).
    """

    def __init__(self, n: int) -> None:
        self.rows = np.zeros(n, dtype=RECORD_DTYPE)

    def __len__(self) -> int:
        return len(self.rows)

    def grow(self, n: int) -> None:
        """Make room for ``n`` rows in all (nothing when there is room already)."""
        more = n - len(self.rows)
        if more > 0:
            self.rows = np.concatenate([self.rows, np.zeros(more, dtype=RECORD_DTYPE)])

    def put(
        self,
        k: int,
        s: RobotState,
        setpoints: tuple[float, float],
        command: Command,
        arc_length: float,
    ) -> None:
        """Record control tick ``k``: state ``s``, the wheel set-points (rad/s), the command's
        carrot (m) and the arc length on the joined reference (m)."""
        self.rows[k] = (s.t, s.x, s.y, s.heading, s.v, s.omega, s.wheel_left, s.wheel_right,
                        setpoints[0], setpoints[1], s.torque_left, s.torque_right,
                        command.carrot_x, command.carrot_y, s.energy, arc_length)  # fmt: skip

    def trajectory(
        self, n: int, path: NDArray[np.float64], plan: NDArray[np.float64]
    ) -> Trajectory:
        """The first ``n`` rows as a :class:`Trajectory`, with the cross-track distance to
        ``path`` (the reference followed) and the deviation from ``plan`` (the grid plan),
        both ``(K, 2)`` in metres."""
        rows = self.rows[:n]
        columns = {name: np.ascontiguousarray(rows[name]) for name in RECORD_COLUMNS}
        xy = np.stack((columns["x"], columns["y"])).T
        return Trajectory(
            **columns, cross_track=cross_track(xy, path), plan_deviation=cross_track(xy, plan)
        )
