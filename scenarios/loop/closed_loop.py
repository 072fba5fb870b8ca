"""Closed loop: regulated pure pursuit + wheel PI driving the simulated robot along a reference.

The robot starts on the reference's first sample facing along it. Pure pursuit
(:class:`~controller.pursuit.PurePursuit`) runs at ``controller.control_rate`` on the pose
the controller believes: the true pose, or with ``[sensing] profile = "realistic"`` a
sampled, noisy and delayed measurement carried forward to now by the
:class:`~controller.compensation.LatencyCompensator` (``sensing.compensate``), plus the
``[faults]`` pose noise. The wheel PI runs at the physics rate inside one compiled kernel per
physics step (:func:`pi_drive_step`); the seam between Python and that kernel is the
:class:`~controller.pid.WheelPI` state vector. A run ends when the robot has stopped at the
goal or at the time limit ::

    time_limit = time_limit_factor * (path_length / cruise_speed + 2 s * (stops + 1)) + 10 s

(``stops``: turns in place on the way); a run that hits the limit has ``reached_goal = False``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from antpath.controller.compensation import LatencyCompensator
from antpath.controller.config import ControllerConfig
from antpath.controller.design import MotorModel, design_pi
from antpath.controller.metrics import TrackingMetrics, cross_track, tracking_metrics
from antpath.controller.pid import PIGains, WheelPI
from antpath.controller.pursuit import Pose, PurePursuit, ReferencePath, wheel_setpoints
from antpath.planner.body.footprint import closest_pose
from antpath.planner.replan import covered_rect
from antpath.planner.smoothing.reference import Reference
from antpath.scenarios.config.drive_reach import WHEEL_SPEED_FRACTION
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop.drive_kernel import pi_drive_step
from antpath.scenarios.loop.event_record import post_clearance
from antpath.scenarios.loop.supervisor import Supervisor
from antpath.sim import Contact, RobotConfig, Simulator, WorldGeometry, world_geometry
from antpath.sim.sensing import PoseSensor

ProgressFn = Callable[[float, float], None]

STOPPED_SPEED = 1e-3  # [m/s] and [rad/s] below which the robot counts as stopped
SETTLE_TIME = 2.0  # [s] longest wait for the robot to stop after reaching the goal
PROGRESS_EVERY = 1.0  # [s] of simulated time between progress calls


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


def motor_model(robot: RobotConfig) -> MotorModel:
    """The linear wheel model of a robot (half the mass on each wheel)."""
    return MotorModel(
        stall_torque=robot.stall_torque,
        no_load_speed=robot.no_load_wheel_speed,
        lag=robot.motor_lag,
        inertia=0.5 * robot.mass * robot.wheel_radius**2,
        ts=robot.dt,
    )


def wheel_gains(robot: RobotConfig, ctrl: ControllerConfig) -> PIGains:
    """Explicit gains from ``[controller]`` or the python-control design."""
    if ctrl.wheel_kp > 0.0:
        return PIGains(kp=ctrl.wheel_kp, ki=ctrl.wheel_ki, ts=robot.dt)
    return design_pi(motor_model(robot), ctrl.wheel_phase_margin)


def scenario_geometry(scenario: Scenario) -> WorldGeometry:
    """Posts, merged occupancy boxes and walls of a scenario's map: its blocked cells at the
    map's own resolution inside the map's outer edges (whatever grid plans on it); without a
    map, the walls half a cell beyond the outer nodes."""
    m = scenario.map
    field = scenario.clearance
    posts = np.array(m.threats, dtype=float).reshape(-1, 2)
    if field.blocked is not None or scenario.occupancy is not None:
        x0, y0, x1, y1 = field.extent
        if field.blocked is not None:
            cells, res = field.blocked, field.res
        else:  # a map without a blocked cell
            cells, res = np.zeros((1, 1), dtype=bool), min(x1 - x0, y1 - y0)
        return world_geometry(
            grid=res,
            origin=(x0 + 0.5 * res, y0 + 0.5 * res),
            shape=cells.shape,
            posts=posts,
            post_radius=m.threat_radius,
            blocked=cells,
            extent=field.extent,
        )
    problem = scenario.problem()
    return world_geometry(
        grid=m.grid,
        origin=(problem.xmin, problem.ymin),
        shape=(problem.ny, problem.nx),
        posts=posts,
        post_radius=m.threat_radius,
        blocked=None,
    )


def wall_clearance_along(
    scenario: Scenario,
    t: NDArray[np.float64],
    xy: NDArray[np.float64],
    heading: NDArray[np.float64],
) -> float:
    """The body's smallest clearance to the map's blocked cells and walls along a drive, m
    (blocks that events add counted from their time on)."""
    r = scenario.robot
    field = scenario.clearance
    best = closest_pose(field, r.length, r.width, xy, heading)[1]
    problem = None
    for ev in sorted(scenario.events, key=lambda e: e.time):
        if ev.block is None:
            continue
        problem = problem or scenario.problem()
        box = covered_rect(problem, ev.block)
        if box is None:
            continue
        field = field.with_box(box)
        later = t >= ev.time
        if later.any():
            best = min(best, closest_pose(field, r.length, r.width, xy[later], heading[later])[1])
    return best


def time_limit(pp: PurePursuit, ctrl: ControllerConfig) -> float:
    """Simulated seconds after which an unfinished run stops (module docstring)."""
    return ctrl.time_limit_factor * (pp.length / ctrl.cruise_speed + 2.0 * (pp.n_stops + 1)) + 10.0


def as_reference(path: ReferencePath | ArrayLike, ctrl: ControllerConfig) -> ReferencePath:
    """A reference as given, or a polyline ``(N, 2)`` as one (sharp corners as stops)."""
    if hasattr(path, "curvature"):
        return path  # type: ignore[return-value]
    return Reference.from_polyline(np.asarray(path, dtype=float), stop_angle=ctrl.corner_angle)


def drive(
    scenario: Scenario,
    reference: ReferencePath | ArrayLike,
    rng: np.random.Generator,
    progress: ProgressFn | None = None,
    plan: ArrayLike | None = None,
    supervisor: Supervisor | None = None,
) -> DriveResult:
    """Drive the simulated robot along a reference and measure the tracking.

    Parameters
    ----------
    scenario : Scenario
        Map, ``[robot]``, ``[controller]``, ``[faults]`` and ``[sensing]``.
    reference : ReferencePath or numpy.ndarray
        What the controller follows: the smoothed reference (``planner.Reference``) or, for
        ``corners = "stop-turn"``, the plan as a polyline. An ``(N, 2)`` array is taken as a
        polyline whose corners of at least ``corner_angle`` are stops.
    rng : numpy.random.Generator
        Source of the sensing and fault noise (unused without noise).
    progress : callable, optional
        ``progress(sim_time_s, time_limit_s)``, called about once per simulated second.
    plan : numpy.ndarray, shape (N, 2), optional
        The grid plan, for ``plan_deviation_max_m`` (default: the reference itself).
    supervisor : Supervisor, optional
        Called every control tick (scenario events); a :class:`Swap` it returns replaces the
        reference (the speed carried over, the time limit extended), and the metrics are
        then taken against the joined reference.

    Returns
    -------
    DriveResult
    """
    robot, ctrl, faults = scenario.robot, scenario.controller, scenario.faults
    ref = as_reference(reference, ctrl)
    substeps = max(1, round(robot.physics_rate / ctrl.control_rate))
    dt_c = substeps * robot.dt
    pp = PurePursuit(ref, ctrl, dt=dt_c)
    path = pp.points
    h0 = float(ref.heading[0]) if len(ref.stops) and ref.stops[0] == 0 else None
    if h0 is None:
        d = path[1] - path[0]
        h0 = math.atan2(d[1], d[0])
    sim = Simulator(robot, scenario_geometry(scenario), faults, (path[0, 0], path[0, 1], h0))
    gains = wheel_gains(robot, ctrl)
    pi = WheelPI(gains)
    limit = time_limit(pp, ctrl)
    n_max = math.ceil((limit + SETTLE_TIME) / dt_c) + 1
    rec = np.zeros((16, n_max))
    b, r = 0.5 * robot.track, robot.wheel_radius
    v_wheel = WHEEL_SPEED_FRACTION * robot.top_speed
    sig_p, sig_h = faults.position_noise, faults.heading_noise
    noisy = sig_p > 0.0 or sig_h > 0.0
    sensing = scenario.sensing
    sensor = None if sensing.ideal else PoseSensor(sensing, rng)
    latency = sensing.values()[3]
    comp = LatencyCompensator(latency) if sensor is not None and sensing.compensate else None
    goal_k, next_report = -1, 0.0
    wall0, cpu0 = time.perf_counter(), time.process_time()
    k = 0
    cmd_v = cmd_w = cmd_lx = cmd_ly = cmd_s = 0.0
    full, s_off = ref, 0.0  # the joined reference and the arc offset of the followed part
    while k < n_max:
        s = sim.state()
        if progress is not None and s.t >= next_report:
            progress(s.t, limit)
            next_report += PROGRESS_EVERY
        xo, yo, ho = s.x, s.y, s.heading
        seen = True
        if sensor is not None:
            m = sensor.observe(s.t, xo, yo, ho)
            if comp is not None:
                comp.record(s.t, r * 0.5 * (s.wheel_left + s.wheel_right),
                            r * (s.wheel_right - s.wheel_left) / robot.track)  # fmt: skip
            if m is None:
                seen = False
            elif comp is not None:
                xo, yo, ho = comp.predict(Pose(m[1], m[2], m[3]), m[0], s.t)
            else:
                xo, yo, ho = m[1], m[2], m[3]
        if noisy:
            n = rng.standard_normal(3)
            xo, yo, ho = xo + sig_p * n[0], yo + sig_p * n[1], ho + sig_h * n[2]
        if seen:
            cmd_v, cmd_w, cmd_lx, cmd_ly, _, cmd_s = pp.step(Pose(xo, yo, ho))
        if supervisor is not None:  # scenario events: maybe a new reference
            swap = supervisor.tick(s.t, (xo, yo, ho), s.v, s_off + cmd_s, full, sim)
            if swap is not None:
                full, s_off = swap.full, swap.offset
                pp = PurePursuit(swap.tail, ctrl, dt=dt_c).carry_speed(pp)
                limit = max(limit, s.t + time_limit(pp, ctrl))
                n_new = math.ceil((limit + SETTLE_TIME) / dt_c) + 1
                rec = np.concatenate([rec, np.zeros((16, max(n_new - n_max, 0)))], axis=1)
                n_max = max(n_max, n_new)
        wl, wr = wheel_setpoints(cmd_v, cmd_w, b, r, v_wheel)
        pi.set_setpoints(wl, wr)
        rec[:, k] = (
            s.t,
            s.x,
            s.y,
            s.heading,
            s.v,
            s.omega,
            s.wheel_left,
            s.wheel_right,
            wl,
            wr,
            s.torque_left,
            s.torque_right,
            cmd_lx,
            cmd_ly,
            s.energy,
            s_off + cmd_s,
        )
        if pp.done and not (supervisor is not None and supervisor.holding):
            if goal_k < 0:
                goal_k = k
            stopped = abs(s.v) < STOPPED_SPEED and abs(s.omega) < STOPPED_SPEED
            if stopped or s.t - rec[0, goal_k] >= SETTLE_TIME:
                break
        elif s.t >= limit:
            break
        sim.run_kernel(substeps, pi_drive_step, pi.buffer)
        k += 1
    k = min(k, n_max - 1)
    if supervisor is not None:  # measure against the joined reference and grid plans
        pp = PurePursuit(full, ctrl, dt=dt_c)
        path, plan = pp.points, supervisor.grid_plan()
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    if progress is not None:
        progress(min(rec[0, k], limit), limit)
    rec = rec[:, : k + 1]
    reached = goal_k >= 0 and not (supervisor is not None and supervisor.stopped_short)
    end = goal_k if reached else k
    xy = rec[1:3].T
    grid_plan = path if plan is None else np.asarray(plan, dtype=float).reshape(-1, 2)
    traj = Trajectory(
        t=rec[0],
        x=rec[1],
        y=rec[2],
        heading=rec[3],
        v=rec[4],
        omega=rec[5],
        wheel_left=rec[6],
        wheel_right=rec[7],
        setpoint_left=rec[8],
        setpoint_right=rec[9],
        torque_left=rec[10],
        torque_right=rec[11],
        lookahead_x=rec[12],
        lookahead_y=rec[13],
        cross_track=cross_track(xy, path),
        energy=rec[14],
        arc_length=rec[15],
        plan_deviation=cross_track(xy, grid_plan),
    )
    s_plan, v_plan = pp.planned_speed()
    expected = np.interp(traj.arc_length, s_plan, v_plan) >= ctrl.cruise_speed * (1.0 - 1e-9)
    metrics = tracking_metrics(
        t=traj.t,
        xy=xy,
        energy=traj.energy,
        polyline=path,
        lookahead=ctrl.lookahead(ctrl.cruise_speed),
        end=end,
        reached_goal=reached,
        contacts=sim.n_contacts,
        posts=scenario.map.threats,
        post_radius=scenario.map.threat_radius,
        speed=traj.v,
        cruise_expected=expected,
        cruise=ctrl.cruise_speed,
        plan=grid_plan,
    )
    if scenario.events:  # posts appear and disappear: count each while it stands
        clear = post_clearance(scenario.map, scenario.events, traj.t, xy)
        metrics = replace(metrics, min_clearance_m=clear)
    body = wall_clearance_along(scenario, traj.t[: end + 1], xy[: end + 1], traj.heading[: end + 1])
    metrics = replace(metrics, min_wall_clearance_m=body)
    if not reached and not (supervisor is not None and supervisor.stopped_short):
        metrics = replace(metrics, speed_deviation=math.nan)  # timed out: no cruise to judge
    return DriveResult(
        trajectory=traj,
        metrics=metrics,
        waypoints=path,
        goal_index=end,
        time_limit_s=limit,
        contacts=dict(sim.contacts),
        contact_list=list(sim.contact_log),
        gains=gains,
        wall_time_s=wall,
        cpu_time_s=cpu,
        plan=grid_plan,
        cruise_expected=expected,
    )
