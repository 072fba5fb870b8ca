"""The simulated robot in its pymunk world: fixed step, contacts counted, plain states out.

Each :meth:`Simulator.step` reads the chassis state, computes the wheel forces with the
compiled kernel of :mod:`sim.drive`, sets them on the body and advances the space by one
fixed step. The per-step crossings into pymunk go through the Chipmunk C functions that
pymunk itself wraps (``pymunk._chipmunk.lib``), which are about 3x cheaper than the property
accessors; the public accessors are used when that module is missing, with identical results.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pymunk
from numpy.typing import NDArray

from antpath.sim.config import FaultConfig, RobotConfig
from antpath.sim.drive import (
    S_ENERGY,
    S_SLIP,
    S_SPIN,
    S_TORQUE,
    drive_buffer,
    duty_step,
    encoder,
)
from antpath.sim.world import BOX, POST, ROBOT, WALL, WorldGeometry, add_static

try:  # the C functions behind pymunk's Body and Space (same library, fewer layers)
    from pymunk._chipmunk import lib as _cp
except ImportError:  # pragma: no cover - depends on the pymunk build
    _cp = None

COLLISION_SLOP = 0.002  # [m] allowed overlap before pymunk pushes shapes apart


@dataclass(frozen=True)
class RobotState:
    """A snapshot of the robot (SI units, world frame).

    Attributes
    ----------
    t : float
        Simulated time, s.
    x, y : float
        Centre position, m.
    heading : float
        Heading, rad (unwrapped).
    v : float
        Forward speed of the centre, m/s.
    omega : float
        Yaw rate, rad/s.
    wheel_left, wheel_right : float
        Wheel spin speeds, rad/s (what an encoder measures).
    torque_left, torque_right : float
        Motor torques, N m.
    energy : float
        Electrical energy drawn by both motors since the start, J.
    """

    t: float
    x: float
    y: float
    heading: float
    v: float
    omega: float
    wheel_left: float
    wheel_right: float
    torque_left: float
    torque_right: float
    energy: float


@dataclass(frozen=True)
class Contact:
    """A contact begun between the chassis and an obstacle.

    Attributes
    ----------
    t : float
        Simulated time, s.
    x, y : float
        Where the chassis touched (the contact point on the obstacle), m.
    robot_x, robot_y : float
        The robot's centre then, m.
    what : str
        ``"post"`` (a threat post), ``"box"`` (a blocked map cell) or ``"wall"`` (the map's
        outer edge).
    """

    t: float
    x: float
    y: float
    robot_x: float
    robot_y: float
    what: str

    def to_dict(self) -> dict[str, float | str]:
        """The contact under the keys of the run JSON's ``tracking.contact_list``."""
        return {"t_s": self.t, "x_m": self.x, "y_m": self.y, "robot_x_m": self.robot_x,
                "robot_y_m": self.robot_y, "what": self.what}  # fmt: skip


class Simulator:
    """A differential-drive robot in a static world.

    Parameters
    ----------
    robot : RobotConfig
        Robot parameters (the physics step is ``robot.dt``).
    geometry : WorldGeometry
        Posts, boxes and walls.
    faults : FaultConfig
        Grip and torque scales and the timed push are applied here; pose noise belongs to
        the observer (the closed loop).
    pose : tuple of float
        Start ``(x, y, heading)`` in metres and radians.
    fast : bool
        Use the C functions directly (default); False uses pymunk's public accessors.
    """

    def __init__(
        self,
        robot: RobotConfig,
        geometry: WorldGeometry,
        faults: FaultConfig,
        pose: tuple[float, float, float],
        fast: bool = True,
    ) -> None:
        self.robot = robot
        self.faults = faults
        self.dt = robot.dt
        self.steps = 0
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.collision_slop = COLLISION_SLOP
        self.space.iterations = 10
        self.n_static = add_static(self.space, geometry)
        self.body = pymunk.Body(robot.mass, robot.moment)
        self.body.position = (pose[0], pose[1])
        self.body.angle = pose[2]
        chassis = pymunk.Poly.create_box(self.body, (robot.length, robot.width))
        chassis.collision_type = ROBOT
        chassis.friction = 0.5
        self.space.add(self.body, chassis)
        self.contacts = {"post": 0, "box": 0, "wall": 0}
        self.contact_log: list[Contact] = []
        for kind, ctype in (("post", POST), ("box", BOX), ("wall", WALL)):
            self.space.on_collision(ROBOT, ctype, begin=self._count, data=kind)
        self.buf = drive_buffer(robot, faults)
        self.space.step(0.0)  # flush pymunk's deferred checks once
        self._fast = fast and _cp is not None
        self._b = self.body._body if self._fast else None
        self._s = self.space._space if self._fast else None

    def _count(self, arbiter: pymunk.Arbiter, space: pymunk.Space, kind: str) -> None:
        self.contacts[kind] += 1
        pts = arbiter.contact_point_set.points
        if pts:
            at = pts[0].point_b
            x, y = float(at.x), float(at.y)
        else:  # pragma: no cover - a begin always has a point in pymunk 7
            x, y = float(self.body.position.x), float(self.body.position.y)
        p = self.body.position
        self.contact_log.append(Contact(self.t, x, y, float(p.x), float(p.y), kind))

    @property
    def t(self) -> float:
        """Simulated time, s."""
        return self.steps * self.dt

    @property
    def n_contacts(self) -> int:
        """Contacts begun with posts, boxes and walls so far."""
        return sum(self.contacts.values())

    def step(self, duty_left: float, duty_right: float) -> tuple[float, float]:
        """Advance one physics step with the given motor duties in [-1, 1].

        Returns
        -------
        wheel_left, wheel_right : float
            Wheel spin speeds after the step's motor update, rad/s.
        """
        self._advance(1, duty_step, np.array([duty_left, duty_right], dtype=float))
        return self.buf[S_SPIN], self.buf[S_SPIN + 1]

    def run_kernel(
        self,
        n: int,
        kernel: Callable[..., tuple[float, float, float]],
        cbuf: NDArray[np.float64],
    ) -> tuple[float, float]:
        """Advance ``n`` physics steps with a compiled step kernel.

        ``kernel(heading, vx, vy, omega, buf, cbuf) -> (fx, fy, torque)``, compiled with
        numba, must end in :func:`sim.drive.wheel_forces` on ``buf`` (the drive buffer); a
        wheel controller reads :func:`sim.drive.encoder` and keeps its gains, set-points and
        state in ``cbuf`` (see :func:`sim.drive.duty_step`). One call per physics step.

        Returns
        -------
        wheel_left, wheel_right : float
            Wheel spin speeds after the last step, rad/s.
        """
        self._advance(n, kernel, cbuf)
        return self.buf[S_SPIN], self.buf[S_SPIN + 1]

    def _advance(
        self, n: int, kernel: Callable[..., tuple[float, float, float]], cbuf: NDArray[np.float64]
    ) -> None:
        """``n`` steps of ``kernel(heading, vx, vy, omega, buf, cbuf) -> (fx, fy, torque)``."""
        buf = self.buf
        if self._fast:
            b, sp, dt = self._b, self._s, self.dt
            get_v, get_a, get_w = (
                _cp.cpBodyGetVelocity,
                _cp.cpBodyGetAngle,
                _cp.cpBodyGetAngularVelocity,
            )
            set_f, set_t, step = _cp.cpBodySetForce, _cp.cpBodySetTorque, _cp.cpSpaceStep
            for _ in range(n):
                v = get_v(b)
                fx, fy, tq = kernel(get_a(b), v.x, v.y, get_w(b), buf, cbuf)
                set_f(b, (fx, fy))
                set_t(b, tq)
                step(sp, dt)
        else:
            body = self.body
            for _ in range(n):
                v = body.velocity
                fx, fy, tq = kernel(body.angle, v.x, v.y, body.angular_velocity, buf, cbuf)
                body.force = (fx, fy)
                body.torque = tq
                self.space.step(self.dt)
        self.steps += n

    def wheel_speeds(self) -> tuple[float, float]:
        """Encoder reading now, ``(left, right)`` in rad/s."""
        b = self.body
        v = b.velocity
        return encoder(b.angle, v.x, v.y, b.angular_velocity, self.buf)

    def pose(self) -> tuple[float, float, float]:
        """``(x, y, heading)`` in metres and radians."""
        p = self.body.position
        return p.x, p.y, self.body.angle

    def state(self) -> RobotState:
        """The current state as a plain value."""
        b = self.body
        p, v, a = b.position, b.velocity, b.angle
        w = self.buf
        return RobotState(
            t=self.t,
            x=p.x,
            y=p.y,
            heading=a,
            v=math.cos(a) * v.x + math.sin(a) * v.y,
            omega=b.angular_velocity,
            wheel_left=float(w[S_SPIN]),
            wheel_right=float(w[S_SPIN + 1]),
            torque_left=float(w[S_TORQUE]),
            torque_right=float(w[S_TORQUE + 1]),
            energy=float(w[S_ENERGY]),
        )

    @property
    def slipping(self) -> NDArray[np.bool_]:
        """Which wheels slip now, ``(left, right)``."""
        return self.buf[S_SLIP : S_SLIP + 2] != 0.0

    # -- a changing world (scenario events) --------------------------------------------------

    def add_post(self, x: float, y: float, radius: float) -> None:
        """Add a threat post of ``radius`` (m) centred on ``(x, y)`` (m) to the world now."""
        s = pymunk.Circle(self.space.static_body, float(radius), (float(x), float(y)))
        s.collision_type, s.friction, s.elasticity = POST, 0.5, 0.0
        self.space.add(s)

    def add_box(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Add a blocked rectangle ``[x0, x1] x [y0, y1]`` (m) to the world now."""
        s = pymunk.Poly(self.space.static_body, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
        s.collision_type, s.friction, s.elasticity = BOX, 0.5, 0.0
        self.space.add(s)

    def remove_post(self, x: float, y: float) -> bool:
        """Remove the post centred on ``(x, y)`` (m); False when there is none."""
        for s in self.space.shapes:
            if s.collision_type == POST and isinstance(s, pymunk.Circle):
                if math.hypot(s.offset.x - x, s.offset.y - y) < 1e-9:
                    self.space.remove(s)
                    return True
        return False
