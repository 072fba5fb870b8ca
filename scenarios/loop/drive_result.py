"""What a closed-loop drive produced, and the tracking figures measured from its trajectory."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from antpath.controller.metrics import TrackingMetrics, tracking_metrics
from antpath.controller.pid import PIGains
from antpath.controller.pursuit import PurePursuit
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop.event_record import post_clearance
from antpath.scenarios.loop.record import Trajectory
from antpath.scenarios.loop.world import wall_clearance_along
from antpath.sim import Contact


@dataclass(frozen=True, eq=False)
class DriveResult:
    """A closed-loop run.

    Attributes
    ----------
    trajectory : Trajectory
    metrics : TrackingMetrics
    waypoints : numpy.ndarray, shape (N, 2)
        The path that was followed (the smoothed reference's samples, or the plan with
        stop-turn), m.
    goal_index : int
        Sample at which the goal was reached (the last sample when it was not).
    time_limit_s : float
    contacts : dict
        Contacts begun per obstacle kind (``post``, ``box``, ``wall``).
    contact_list : list of Contact
        Every contact begun, in order (time, where, what).
    gains : PIGains
        Wheel-PI gains used.
    wall_time_s, cpu_time_s : float
        Host wall-clock and process CPU time of the loop (not part of the deterministic
        result; on a shared machine the CPU time is the steadier figure).
    plan : numpy.ndarray, shape (K, 2) or None
        The grid plan the reference came from.
    cruise_expected : numpy.ndarray of bool, shape (T,) or None
        Samples at which the planned speed is cruise (those of ``speed_deviation``).
    """

    trajectory: Trajectory
    metrics: TrackingMetrics
    waypoints: NDArray[np.float64]
    goal_index: int
    time_limit_s: float
    contacts: dict[str, int] = field(default_factory=dict)
    contact_list: list[Contact] = field(default_factory=list)
    gains: PIGains | None = None
    wall_time_s: float = 0.0
    cpu_time_s: float = 0.0
    plan: NDArray[np.float64] | None = None
    cruise_expected: NDArray[np.bool_] | None = None

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        t = self.trajectory.t
        return float(t[-1] - t[0]) / self.wall_time_s if self.wall_time_s > 0 else math.inf

    @property
    def cpu_real_time_factor(self) -> float:
        """Simulated seconds per second of process CPU time."""
        t = self.trajectory.t
        return float(t[-1] - t[0]) / self.cpu_time_s if self.cpu_time_s > 0 else math.inf


def drive_metrics(
    scenario: Scenario,
    traj: Trajectory,
    pursuit: PurePursuit,
    plan: NDArray[np.float64],
    end: int,
    reached: bool,
    contacts: int,
    judged: bool,
) -> tuple[TrackingMetrics, NDArray[np.bool_]]:
    """The tracking figures of a drive, and the samples at which cruise speed was planned.

    Parameters
    ----------
    scenario : Scenario
        Its map (posts, events, walls) and ``[controller]`` (cruise speed, lookahead).
    traj : Trajectory
        What the robot drove.
    pursuit : PurePursuit
        A pursuit of the reference the metrics are taken against (its points and its planned
        speed).
    plan : numpy.ndarray, shape (K, 2)
        The grid plan, m (for ``plan_deviation_max_m``).
    end : int
        The sample at which the goal was reached (the last one when it was not).
    reached : bool
        Whether the goal was reached.
    contacts : int
        Contacts begun.
    judged : bool
        Whether the run ended where it was meant to (the goal, or a safe stop); a run that
        timed out gets no ``speed_deviation`` (nan).

    Returns
    -------
    metrics : TrackingMetrics
    cruise_expected : numpy.ndarray of bool, shape (T,)
    """
    ctrl = scenario.controller
    path, xy = pursuit.points, traj.xy
    s_plan, v_plan = pursuit.planned_speed()
    expected = np.interp(traj.arc_length, s_plan, v_plan) >= ctrl.cruise_speed * (1.0 - 1e-9)
    metrics = tracking_metrics(
        t=traj.t,
        xy=xy,
        energy=traj.energy,
        polyline=path,
        lookahead=ctrl.lookahead(ctrl.cruise_speed),
        end=end,
        reached_goal=reached,
        contacts=contacts,
        posts=scenario.map.threats,
        post_radius=scenario.map.threat_radius,
        speed=traj.v,
        cruise_expected=expected,
        cruise=ctrl.cruise_speed,
        plan=plan,
    )
    if scenario.events:  # posts appear and disappear: count each while it stands
        clear = post_clearance(scenario.map, scenario.events, traj.t, xy)
        metrics = replace(metrics, min_clearance_m=clear)
    body = wall_clearance_along(scenario, traj.t[: end + 1], xy[: end + 1], traj.heading[: end + 1])
    metrics = replace(metrics, min_wall_clearance_m=body)
    if not judged:
        metrics = replace(metrics, speed_deviation=math.nan)  # timed out: no cruise to judge
    return metrics, expected
