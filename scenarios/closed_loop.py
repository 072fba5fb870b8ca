"""Closed loop: regulated pure pursuit + wheel PI driving the simulated robot along a plan.

The robot starts on ``waypoints[0]`` facing ``waypoints[1]``. Pure pursuit runs at
``controller.control_rate`` on the pose (plus the configured sensor noise), the wheel PI at
the physics rate inside :meth:`sim.Simulator.run_kernel`. A run ends when the robot has stopped
at the goal or at the time limit ::

    time_limit = time_limit_factor * (path_length / cruise_speed + 2 s * stops) + 10 s

(``stops``: sharp corners taken stop-and-turn, plus the goal); a run that hits the limit has
``reached_goal = False``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from antpath.controller.config import ControllerConfig
from antpath.controller.design import MotorModel, design_pi
from antpath.controller.metrics import TrackingMetrics, cross_track, tracking_metrics
from antpath.controller.pid import C_SP_L, C_SP_R, PIGains, pi_step
from antpath.controller.pursuit import (
    DONE,
    K_DT,
    O_LX,
    O_LY,
    O_S,
    O_V,
    O_W,
    T_PHASE,
    T_SEG,
    T_STOP,
    TRACK,
    TrackPath,
    pursue,
    pursuit_params,
    tracker_state,
    wheel_setpoints,
)
from antpath.scenarios.loader import Scenario
from antpath.sim import RobotConfig, Simulator, WorldGeometry, world_geometry
from antpath.sim.drive import encoder, wheel_forces
from numpy.typing import NDArray

from antpath._numba import njit

ProgressFn = Callable[[float, float], None]

STOPPED_SPEED = 1e-3  # [m/s] and [rad/s] below which the robot counts as stopped
SETTLE_TIME = 2.0  # [s] longest wait for the robot to stop after reaching the goal
WHEEL_SPEED_FRACTION = 0.9  # [-] of top speed usable by the set-points (PI headroom)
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
    cross_track : distance to the planned polyline, m
    energy : cumulative electrical energy drawn, J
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
        The polyline that was tracked, m.
    goal_index : int
        Sample at which the goal was reached (the last sample when it was not).
    time_limit_s : float
    contacts : dict
        Contacts begun per obstacle kind (``post``, ``box``, ``wall``).
    gains : PIGains
        Wheel-PI gains used.
    wall_time_s, cpu_time_s : float
        Host wall-clock and process CPU time of the loop (not part of the deterministic
        result; on a shared machine the CPU time is the steadier figure).
    """

    trajectory: Trajectory
    metrics: TrackingMetrics
    waypoints: NDArray[np.float64]
    goal_index: int
    time_limit_s: float
    contacts: dict[str, int] = field(default_factory=dict)
    gains: PIGains | None = None
    wall_time_s: float = 0.0
    cpu_time_s: float = 0.0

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


@njit(cache=True)
def pi_drive_step(
    heading: float,
    vx: float,
    vy: float,
    omega: float,
    p: NDArray[np.float64],
    cbuf: NDArray[np.float64],
) -> tuple[float, float, float]:
    """One physics step of wheel PI + drive (cacheable, for :meth:`Simulator.run_kernel`)."""
    wl, wr = encoder(heading, vx, vy, omega, p)
    dl, dr = pi_step(cbuf, wl, wr)
    return wheel_forces(heading, vx, vy, omega, dl, dr, p)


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
    """Posts, merged occupancy boxes and walls of a scenario's map."""
    m = scenario.map
    problem = scenario.problem()
    return world_geometry(
        grid=m.grid,
        origin=(problem.xmin, problem.ymin),
        shape=(problem.ny, problem.nx),
        posts=np.array(m.threats, dtype=float).reshape(-1, 2),
        post_radius=m.threat_radius,
        blocked=scenario.blocked,
    )


def time_limit(path: TrackPath, ctrl: ControllerConfig) -> float:
    """Simulated seconds after which an unfinished run stops (module docstring)."""
    return (
        ctrl.time_limit_factor * (path.cum[-1] / ctrl.cruise_speed + 2.0 * len(path.stops)) + 10.0
    )


class Supervisor(Protocol):
    """Changes the world and the reference while the robot drives (``scenarios.online``)."""

    def tick(self, t: float, pose: tuple[float, float, float], v: float, s_ref: float,
             path: TrackPath, sim: Simulator) -> NDArray[np.float64] | None:  # fmt: skip
        """Called once per control tick; returns a new reference polyline to swap in, or None."""

    def executed(self, path: TrackPath) -> NDArray[np.float64]:
        """The reference actually followed (joined pieces; ``path`` is the last one)."""

    @property
    def stopped_short(self) -> bool:
        """True when the last reference is a safe stop, not the goal."""


def drive(
    scenario: Scenario,
    waypoints: NDArray[np.float64],
    rng: np.random.Generator,
    progress: ProgressFn | None = None,
    supervisor: Supervisor | None = None,
) -> DriveResult:
    """Drive the simulated robot along ``waypoints`` and measure the tracking.

    Parameters
    ----------
    scenario : Scenario
        Map, ``[robot]``, ``[controller]`` and ``[faults]``.
    waypoints : numpy.ndarray, shape (N, 2)
        The planned polyline in metres (N >= 2 distinct points).
    rng : numpy.random.Generator
        Source of the pose noise (unused without noise).
    progress : callable, optional
        ``progress(sim_time_s, time_limit_s)``, called about once per simulated second.
    supervisor : Supervisor, optional
        Called every control tick; a polyline it returns replaces the reference (the time
        limit is extended for it). Metrics are then taken against the joined reference.

    Returns
    -------
    DriveResult
    """
    robot, ctrl, faults = scenario.robot, scenario.controller, scenario.faults
    path = TrackPath.from_waypoints(waypoints, ctrl)
    x0, y0 = path.points[0]
    sim = Simulator(robot, scenario_geometry(scenario), faults, (x0, y0, path.heading[0]))
    gains = wheel_gains(robot, ctrl)
    cbuf = gains.buffer()
    substeps = max(1, round(robot.physics_rate / ctrl.control_rate))
    dt_c = substeps * robot.dt
    limit = time_limit(path, ctrl)
    n_max = math.ceil((limit + SETTLE_TIME) / dt_c) + 1
    rec = np.zeros((15, n_max))
    prm = pursuit_params(ctrl)
    prm[K_DT] = dt_c
    st, out = tracker_state(), np.zeros(6)
    pts, cum, hdg, vlim, stops = path.points, path.cum, path.heading, path.vlim, path.stops
    b, r = 0.5 * robot.track, robot.wheel_radius
    v_wheel = WHEEL_SPEED_FRACTION * robot.top_speed
    sig_p, sig_h = faults.position_noise, faults.heading_noise
    noisy = sig_p > 0.0 or sig_h > 0.0
    goal_k, next_report = -1, 0.0
    wall0, cpu0 = time.perf_counter(), time.process_time()
    k = 0
    while True:
        if k >= n_max:
            break
        s = sim.state()
        if progress is not None and s.t >= next_report:
            progress(s.t, limit)
            next_report += PROGRESS_EVERY
        xo, yo, ho = s.x, s.y, s.heading
        if noisy:
            n = rng.standard_normal(3)
            xo, yo, ho = xo + sig_p * n[0], yo + sig_p * n[1], ho + sig_h * n[2]
        pursue(pts, cum, hdg, vlim, stops, st, xo, yo, ho, prm, out)
        if supervisor is not None:  # scenario events: maybe a new reference
            new = supervisor.tick(s.t, (xo, yo, ho), s.v, out[O_S], path, sim)
            if new is not None:
                path = TrackPath.from_waypoints(new, ctrl)
                pts, cum, hdg, vlim, stops = (
                    path.points,
                    path.cum,
                    path.heading,
                    path.vlim,
                    path.stops,
                )
                st[T_SEG] = st[T_STOP] = 0.0
                st[T_PHASE] = TRACK
                limit = max(limit, s.t + time_limit(path, ctrl))
                n_new = math.ceil((limit + SETTLE_TIME) / dt_c) + 1
                rec = np.concatenate([rec, np.zeros((15, max(n_new - n_max, 0)))], axis=1)
                n_max = max(n_max, n_new)
        wl, wr = wheel_setpoints(out[O_V], out[O_W], b, r, v_wheel)
        cbuf[C_SP_L], cbuf[C_SP_R] = wl, wr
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
            out[O_LX],
            out[O_LY],
            s.energy,
        )
        if st[T_PHASE] == DONE:
            if goal_k < 0:
                goal_k = k
            stopped = abs(s.v) < STOPPED_SPEED and abs(s.omega) < STOPPED_SPEED
            if stopped or s.t - rec[0, goal_k] >= SETTLE_TIME:
                break
        elif s.t >= limit:
            break
        sim.run_kernel(substeps, pi_drive_step, cbuf)
        k += 1
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    if progress is not None:
        progress(min(rec[0, k], limit), limit)
    k = min(k, n_max - 1)
    rec = rec[:, : k + 1]
    reached = goal_k >= 0 and not (supervisor is not None and supervisor.stopped_short)
    polyline = path.points if supervisor is None else supervisor.executed(path)
    end = goal_k if reached else k
    xy = rec[1:3].T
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
        cross_track=cross_track(xy, polyline),
        energy=rec[14],
    )
    metrics = tracking_metrics(
        t=traj.t,
        xy=xy,
        energy=traj.energy,
        polyline=polyline,
        lookahead=ctrl.lookahead(ctrl.cruise_speed),
        end=end,
        reached_goal=reached,
        contacts=sim.n_contacts,
        posts=scenario.map.threats,
        post_radius=scenario.map.threat_radius,
    )
    return DriveResult(
        trajectory=traj,
        metrics=metrics,
        waypoints=polyline,
        goal_index=end,
        time_limit_s=limit,
        contacts=dict(sim.contacts),
        gains=gains,
        wall_time_s=wall,
        cpu_time_s=cpu,
    )
