"""Robot and fault parameters: the ``[robot]`` and ``[faults]`` tables of a scenario."""

from __future__ import annotations

from dataclasses import dataclass

from antpath.errors import check_range


@dataclass(frozen=True)
class RobotConfig:
    """Differential-drive robot parameters (SI units), the ``[robot]`` table.

    The chassis is a box ``length x width`` whose centre of mass sits on the wheel axle.
    Each drive wheel is a DC motor: at duty ``u`` in [-1, 1] and wheel speed ``w`` the motor
    settles to the torque ``stall_torque * (u - w / w0)`` (``w0 = top_speed / wheel_radius``)
    through a first-order lag ``motor_lag`` and is clamped to ``torque_limit`` (the drive's
    current limit). Tyres hold the robot sideways and in traction up to ``mu * N`` per wheel
    (``N`` = half the weight); beyond that the wheel slips and spins on its own inertia.

    Parameters
    ----------
    mass : float
        Chassis mass in kg, [0.1, 1000].
    inertia : float
        Yaw moment of inertia about the centre in kg m^2, 0 or [1e-4, 1000]; 0 means the box
        value ``mass * (length^2 + width^2) / 12``.
    length, width : float
        Chassis footprint in metres (along and across the heading), [0.05, 5].
    track : float
        Distance between the two wheel contact points in metres, [0.05, 5].
    wheel_radius : float
        Drive-wheel radius in metres, [0.01, 1].
    wheel_inertia : float
        Spin inertia of one wheel and its gearing in kg m^2 (matters only while slipping),
        [1e-6, 10].
    top_speed : float
        No-load rim speed at full duty in m/s, [0.05, 20].
    stall_torque : float
        Motor torque at full duty and zero speed, N m, [0.001, 1000].
    torque_limit : float
        Largest torque the drive delivers (current limit), N m, [0.001, stall_torque].
    motor_lag : float
        Time constant of the torque lag in seconds, [1e-4, 1].
    mu : float
        Tyre friction coefficient, [0.01, 3].
    rolling_resistance : float
        Rolling-resistance coefficient (force / normal load), [0, 0.5].
    physics_rate : float
        Physics steps per second (Hz), [60, 2000].
    clearance : float
        Clearance the plan keeps between the body and every wall or blocked cell, in metres,
        [0, 1]: room for the tracking error (the body's margin, :mod:`planner.body.footprint`).
    """

    mass: float = 10.0  # [kg]
    inertia: float = 0.0  # [kg m^2] 0 -> box formula
    length: float = 0.5  # [m]
    width: float = 0.4  # [m]
    track: float = 0.4  # [m]
    wheel_radius: float = 0.08  # [m]
    wheel_inertia: float = 0.002  # [kg m^2]
    top_speed: float = 1.5  # [m/s] no-load rim speed at full duty
    stall_torque: float = 4.0  # [N m]
    torque_limit: float = 2.5  # [N m]
    motor_lag: float = 0.01  # [s]
    mu: float = 0.9  # [-]
    rolling_resistance: float = 0.015  # [-]
    physics_rate: float = 240.0  # [Hz]
    clearance: float = 0.05  # [m] kept between the body and walls by the plan

    def __post_init__(self) -> None:
        # plausible ranges of a mobile robot: near-zero values made pymunk, numpy or the
        # motor design fail deep inside a run (5e-324 kg, a 1e-300 m wheel)
        check_range("robot.mass", self.mass, 0.1, 1000.0)
        if self.inertia != 0.0:
            check_range("robot.inertia", self.inertia, 1e-4, 1000.0, zero_ok=True)
        check_range("robot.length", self.length, 0.05, 5.0)
        check_range("robot.width", self.width, 0.05, 5.0)
        check_range("robot.track", self.track, 0.05, 5.0)
        check_range("robot.wheel_radius", self.wheel_radius, 0.01, 1.0)
        check_range("robot.wheel_inertia", self.wheel_inertia, 1e-6, 10.0)
        check_range("robot.top_speed", self.top_speed, 0.05, 20.0)
        check_range("robot.stall_torque", self.stall_torque, 1e-3, 1000.0)
        check_range("robot.torque_limit", self.torque_limit, 1e-3, self.stall_torque)
        check_range("robot.motor_lag", self.motor_lag, 1e-4, 1.0)
        check_range("robot.mu", self.mu, 0.01, 3.0)
        check_range("robot.rolling_resistance", self.rolling_resistance, 0.0, 0.5)
        check_range("robot.physics_rate", self.physics_rate, 60.0, 2000.0)
        check_range("robot.clearance", self.clearance, 0.0, 1.0)

    @property
    def moment(self) -> float:
        """Yaw inertia actually used, kg m^2."""
        if self.inertia > 0.0:
            return self.inertia
        return self.mass * (self.length**2 + self.width**2) / 12.0

    @property
    def dt(self) -> float:
        """Physics step in seconds."""
        return 1.0 / self.physics_rate

    @property
    def no_load_wheel_speed(self) -> float:
        """Wheel speed at full duty and no load, rad/s."""
        return self.top_speed / self.wheel_radius


@dataclass(frozen=True)
class FaultConfig:
    """Faults injected into the simulated world, the ``[faults]`` table (all off by default).

    Parameters
    ----------
    position_noise : float
        Standard deviation of the Gaussian noise on the x and y the controller sees, metres,
        [0, 1].
    heading_noise : float
        Standard deviation of the noise on the heading the controller sees, rad, [0, 0.5].
    grip_scale : float
        Multiplies the tyre friction ``robot.mu`` (wheel slip below 1), (0, 1].
    torque_scale : float
        Multiplies the motors' stall torque and torque limit (a weak, saturating motor),
        (0, 1].
    push_time : float
        Start of a push on the chassis in seconds; negative disables it.
    push_force : tuple of float
        Push force in newtons, world frame, each component in [-1000, 1000].
    push_duration : float
        Duration of the push in seconds, [0, 10] (impulse = force * duration).
    """

    position_noise: float = 0.0  # [m]
    heading_noise: float = 0.0  # [rad]
    grip_scale: float = 1.0  # [-]
    torque_scale: float = 1.0  # [-]
    push_time: float = -1.0  # [s]
    push_force: tuple[float, float] = (0.0, 0.0)  # [N]
    push_duration: float = 0.0  # [s]

    def __post_init__(self) -> None:
        check_range("faults.position_noise", self.position_noise, 0.0, 1.0)
        check_range("faults.heading_noise", self.heading_noise, 0.0, 0.5)
        check_range("faults.grip_scale", self.grip_scale, 0.0, 1.0, lo_open=True)
        check_range("faults.torque_scale", self.torque_scale, 0.0, 1.0, lo_open=True)
        check_range("faults.push_time", self.push_time, -1.0, 1e6)
        for v in self.push_force:
            check_range("faults.push_force", v, -1000.0, 1000.0)
        check_range("faults.push_duration", self.push_duration, 0.0, 10.0)

    @property
    def push_active(self) -> bool:
        """True when a push is configured."""
        return self.push_time >= 0.0 and self.push_duration > 0.0 and any(self.push_force)
