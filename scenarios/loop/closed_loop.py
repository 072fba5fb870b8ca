"""Closed loop: regulated pure pursuit + wheel PI driving the simulated robot along a reference.

:class:`ClosedLoop` is the one place that builds the controller, the simulated robot, its wheel
PI, the pose sensor and the latency compensator of a run from the scenario's tables, and steps
them; :func:`drive` ticks it to the end of the run, records each tick
(:class:`~scenarios.loop.record.DriveRecord`) and measures the tracking
(:mod:`scenarios.loop.drive_result`).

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
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from antpath.controller.compensation import LatencyCompensator
from antpath.controller.config import ControllerConfig
from antpath.controller.design import MotorModel, design_pi
from antpath.controller.pid import PIGains, WheelPI
from antpath.controller.pursuit import Command, Pose, PurePursuit, ReferencePath, wheel_setpoints
from antpath.planner.smoothing.reference import Reference
from antpath.scenarios.config.drive_reach import WHEEL_SPEED_FRACTION
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.loop.drive_kernel import pi_drive_step
from antpath.scenarios.loop.drive_result import DriveResult, drive_metrics
from antpath.scenarios.loop.record import DriveRecord
from antpath.scenarios.loop.supervisor import Supervisor
from antpath.scenarios.loop.world import scenario_geometry
from antpath.sim import FaultConfig, RobotConfig, RobotState, Simulator, WorldGeometry
from antpath.sim.sensing import PoseSensor

ProgressFn = Callable[[float, float], None]

STOPPED_SPEED = 1e-3  # [m/s] and [rad/s] below which the robot counts as stopped
SETTLE_TIME = 2.0  # [s] longest wait for the robot to stop after reaching the goal
PROGRESS_EVERY = 1.0  # [s] of simulated time between progress calls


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


def time_limit(pp: PurePursuit, ctrl: ControllerConfig) -> float:
    """Simulated seconds after which an unfinished run stops (module docstring)."""
    return ctrl.time_limit_factor * (pp.length / ctrl.cruise_speed + 2.0 * (pp.n_stops + 1)) + 10.0


def as_reference(path: ReferencePath | ArrayLike, ctrl: ControllerConfig) -> ReferencePath:
    """A reference as given, or a polyline ``(N, 2)`` as one (sharp corners as stops)."""
    if hasattr(path, "curvature"):
        return path  # type: ignore[return-value]
    return Reference.from_polyline(np.asarray(path, dtype=float), stop_angle=ctrl.corner_angle)


class WheelDrive:
    """The simulated robot driven through its wheel PI: set-points in, physics steps out.

    Each physics step runs the PI and the drive in one compiled kernel
    (:func:`~scenarios.loop.drive_kernel.pi_drive_step`).

    Parameters
    ----------
    robot : RobotConfig
    geometry : WorldGeometry
        Posts, boxes and walls of the world.
    faults : FaultConfig
    pose : tuple of float
        Start pose ``(x, y, heading)``, m and rad.
    gains : PIGains
        The wheel PI's gains.

    Attributes
    ----------
    sim : Simulator
    gains : PIGains
    pi : WheelPI
        The wheel PI, whose state vector the kernel updates.
    """

    def __init__(self, robot: RobotConfig, geometry: WorldGeometry, faults: FaultConfig,
                 pose: tuple[float, float, float], gains: PIGains) -> None:  # fmt: skip
        self.sim = Simulator(robot, geometry, faults, pose)
        self.gains = gains
        self.pi = WheelPI(gains)
        #: ``set_setpoints(left, right)``: the wheel-speed set-points, rad/s
        self.set_setpoints = self.pi.set_setpoints

    def run(self, steps: int) -> None:
        """Advance ``steps`` physics steps."""
        self.sim.run_kernel(steps, pi_drive_step, self.pi.buffer)


def start_pose(ref: ReferencePath, path: np.ndarray) -> tuple[float, float, float]:
    """On the reference's first sample, facing along it (its first heading when it starts
    with a turn in place)."""
    h0 = float(ref.heading[0]) if len(ref.stops) and ref.stops[0] == 0 else None
    if h0 is None:
        d = path[1] - path[0]
        h0 = math.atan2(d[1], d[0])
    return (path[0, 0], path[0, 1], h0)


class ClosedLoop:
    """The controller, the simulated robot and the pose sensing of one run, built from its
    scenario, stepped one control tick at a time (module docstring).

    Parameters
    ----------
    scenario : Scenario
        Map, ``[robot]``, ``[controller]``, ``[faults]`` and ``[sensing]``.
    reference : ReferencePath or numpy.ndarray
        What the controller follows (:func:`as_reference`); the robot starts on its first
        sample (:func:`start_pose`).
    rng : numpy.random.Generator
        Source of the sensing and fault noise (unused without noise).

    Attributes
    ----------
    pursuit : PurePursuit
        The controller, run every ``dt`` seconds.
    wheels : WheelDrive
        The robot and its wheel PI, run ``substeps`` physics steps per control tick.
    sim : Simulator
        The robot's world (``wheels.sim``).
    sensor : PoseSensor or None
        None with ideal sensing.
    compensator : LatencyCompensator or None
    command : Command
        The pursuit's last command (held while no measurement has arrived).
    """

    def __init__(
        self, scenario: Scenario, reference: ReferencePath | ArrayLike, rng: np.random.Generator
    ) -> None:
        robot, ctrl, faults, sensing = (scenario.robot, scenario.controller, scenario.faults,
                                        scenario.sensing)  # fmt: skip
        self.controller = ctrl
        self.reference = as_reference(reference, ctrl)
        self.substeps = max(1, round(robot.physics_rate / ctrl.control_rate))
        self.dt = self.substeps * robot.dt  # [s] control period
        self.pursuit = PurePursuit(self.reference, ctrl, dt=self.dt)
        pose = start_pose(self.reference, self.pursuit.points)
        self.wheels = WheelDrive(robot, scenario_geometry(scenario), faults, pose,
                                 wheel_gains(robot, ctrl))  # fmt: skip
        self.sim = self.wheels.sim
        self.sensor = None if sensing.ideal else PoseSensor(sensing, rng)
        comp = self.sensor is not None and sensing.compensate
        self.compensator = LatencyCompensator(sensing.values().latency) if comp else None
        self.command = Command(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        self._rng = rng
        self._noise = (faults.position_noise, faults.heading_noise)  # [m], [rad] std
        self._radius, self._track = robot.wheel_radius, robot.track  # [m]
        self._v_wheel = WHEEL_SPEED_FRACTION * robot.top_speed  # [m/s] rim speed allowed

    def pursuit_of(self, reference: ReferencePath) -> PurePursuit:
        """A new pursuit of ``reference`` at this loop's control rate."""
        return PurePursuit(reference, self.controller, dt=self.dt)

    def follow(self, reference: ReferencePath) -> None:
        """Follow ``reference`` from now on, keeping the commanded speed."""
        self.pursuit = self.pursuit_of(reference).carry_speed(self.pursuit)

    def control(self, s: RobotState) -> Pose:
        """One control tick of the pursuit on state ``s``: the pose the controller believes
        (measured and compensated, with the ``[faults]`` pose noise) and, when a measurement
        has arrived, a new :attr:`command`."""
        xo, yo, ho = s.x, s.y, s.heading
        seen = True
        if self.sensor is not None:
            m = self.sensor.observe(s.t, xo, yo, ho)
            comp, r = self.compensator, self._radius
            if comp is not None:
                comp.record(s.t, r * 0.5 * (s.wheel_left + s.wheel_right),
                            r * (s.wheel_right - s.wheel_left) / self._track)  # fmt: skip
            if m is None:
                seen = False
            elif comp is not None:
                xo, yo, ho = comp.predict(Pose(m.x, m.y, m.heading), m.t, s.t)
            else:
                xo, yo, ho = m.x, m.y, m.heading
        sig_p, sig_h = self._noise
        if sig_p > 0.0 or sig_h > 0.0:
            n = self._rng.standard_normal(3)
            xo, yo, ho = xo + sig_p * n[0], yo + sig_p * n[1], ho + sig_h * n[2]
        pose = Pose(xo, yo, ho)
        if seen:
            self.command = self.pursuit.step(pose)
        return pose

    def actuate(self) -> tuple[float, float]:
        """Pass :attr:`command` to the wheel PI; its wheel-speed set-points, rad/s."""
        c = self.command
        wl, wr = wheel_setpoints(c.v, c.omega, 0.5 * self._track, self._radius, self._v_wheel)
        self.wheels.set_setpoints(wl, wr)
        return wl, wr


class _Driven(NamedTuple):
    """How a drive's ticks ended (:func:`_run`)."""

    last: int  # the last tick recorded
    goal: int  # the tick at which the goal was reached, or -1
    limit: float  # [s] the time limit, extended by swaps
    full: ReferencePath  # the joined reference


def _ticks(limit: float, dt: float) -> int:
    """Control ticks to record within ``limit`` seconds and the settling after it."""
    return math.ceil((limit + SETTLE_TIME) / dt) + 1


def _run(
    loop: ClosedLoop,
    record: DriveRecord,
    supervisor: Supervisor | None,
    progress: ProgressFn | None,
) -> _Driven:
    """Tick ``loop`` until the robot has stopped at the goal or the time is up, recording each
    tick into ``record`` (grown when a swap extends the time limit)."""
    ctrl = loop.controller
    limit = time_limit(loop.pursuit, ctrl)
    full, s_off = loop.reference, 0.0  # the joined reference and the arc offset of the tail
    goal_k, t_goal, next_report, k = -1, 0.0, 0.0, 0
    n, state, advance = len(record), loop.sim.state, loop.wheels.run  # (hoisted: the hot loop)
    while k < n:
        s = state()
        if progress is not None and s.t >= next_report:
            progress(s.t, limit)
            next_report += PROGRESS_EVERY
        pose = loop.control(s)
        if supervisor is not None:  # scenario events: maybe a new reference
            swap = supervisor.tick(s.t, pose, s.v, s_off + loop.command.s, full, loop.sim)
            if swap is not None:
                full, s_off = swap.full, swap.offset
                loop.follow(swap.tail)
                limit = max(limit, s.t + time_limit(loop.pursuit, ctrl))
                record.grow(_ticks(limit, loop.dt))
                n = len(record)
        cmd = loop.command
        record.put(k, s, loop.actuate(), cmd, s_off + cmd.s)
        if loop.pursuit.done and not (supervisor is not None and supervisor.holding):
            if goal_k < 0:
                goal_k, t_goal = k, s.t
            stopped = abs(s.v) < STOPPED_SPEED and abs(s.omega) < STOPPED_SPEED
            if stopped or s.t - t_goal >= SETTLE_TIME:
                break
        elif s.t >= limit:
            break
        advance(loop.substeps)  # the physics steps of one control period
        k += 1
    return _Driven(min(k, n - 1), goal_k, limit, full)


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
    loop = ClosedLoop(scenario, reference, rng)
    record = DriveRecord(_ticks(time_limit(loop.pursuit, loop.controller), loop.dt))
    wall0, cpu0 = time.perf_counter(), time.process_time()
    end = _run(loop, record, supervisor, progress)
    pp = loop.pursuit
    if supervisor is not None:  # measure against the joined reference and grid plans
        pp, plan = loop.pursuit_of(end.full), supervisor.grid_plan()
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    if progress is not None:
        progress(min(record.rows["t"][end.last], end.limit), end.limit)
    short = supervisor is not None and supervisor.stopped_short
    reached = end.goal >= 0 and not short
    goal_index = end.goal if reached else end.last
    path = pp.points
    grid_plan = path if plan is None else np.asarray(plan, dtype=float).reshape(-1, 2)
    traj = record.trajectory(end.last + 1, path, grid_plan)
    metrics, expected = drive_metrics(scenario, traj, pp, grid_plan, goal_index, reached,
                                      loop.sim.n_contacts, reached or short)  # fmt: skip
    return DriveResult(
        trajectory=traj,
        metrics=metrics,
        waypoints=path,
        goal_index=goal_index,
        time_limit_s=end.limit,
        contacts=dict(loop.sim.contacts),
        contact_list=list(loop.sim.contact_log),
        gains=loop.wheels.gains,
        wall_time_s=wall,
        cpu_time_s=cpu,
        plan=grid_plan,
        cruise_expected=expected,
    )
