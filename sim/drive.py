"""Wheel forces of the differential drive: DC motors, tyre grip, slip, rolling resistance.

One compiled kernel per physics step turns the chassis velocity and the two motor duties
into the force and moment the wheels exert on the chassis (their resultant about the centre,
which is the same rigid-body action as the two forces at the wheel points).

Model, per wheel at lateral offset ``+-b`` (left ``+b``) with normal load ``N = m g / 2``:

* ground speed ``v_g = u -+ omega b`` (``u`` forward speed of the centre);
* motor torque ``T`` follows ``stall * (duty - w_spin / w0)`` through a first-order lag and is
  clamped to the torque limit; electrical power is ``duty * T * w0`` (ideal DC motor,
  ``k_t = k_e``), energy counts only power drawn (no regeneration);
* lateral grip: the force that cancels the sideways velocity in one step, shared by the two
  wheels and clamped to ``mu N`` each; traction gets the rest of the friction circle (no
  sideways sliding while grip lasts);
* traction: while the wheel rolls (locked to the ground) it transmits ``T / r``; beyond the
  friction limit it slips, transmits ``+-mu N`` and its spin integrates on its own inertia until
  rim and ground speed meet again;
* rolling resistance ``c_rr N tanh(v_g / 0.01 m/s)`` against the ground speed.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.sim.config import FaultConfig, RobotConfig

G = 9.81  # [m/s^2]
V_SMOOTH = 0.01  # [m/s] speed scale that smooths rolling resistance through zero

# Layout of the drive buffer: parameters, wheel state (left, right pairs), push, time.
P_MASS, P_R, P_B, P_MU_N, P_CRR_N, P_STALL, P_W0, P_TLIM, P_ALPHA, P_JW, P_DT = range(11)
S_TORQUE, S_SPIN, S_SLIP, S_ENERGY = 11, 13, 15, 17  # torque [N m], spin [rad/s], slip flag, [J]
B_PUSH_T0, B_PUSH_T1, B_PUSH_FX, B_PUSH_FY, B_TIME = 18, 19, 20, 21, 22
N_BUF = 23


def drive_buffer(robot: RobotConfig, faults: FaultConfig) -> NDArray[np.float64]:
    """The drive buffer of :func:`wheel_forces` for a robot with its faults applied.

    Holds the parameters, the wheel state (zero), the push window and the time (zero).
    """
    p = np.zeros(N_BUF)
    n_wheel = 0.5 * robot.mass * G
    p[P_MASS] = robot.mass
    p[P_R] = robot.wheel_radius
    p[P_B] = 0.5 * robot.track
    p[P_MU_N] = robot.mu * faults.grip_scale * n_wheel
    p[P_CRR_N] = robot.rolling_resistance * n_wheel
    p[P_STALL] = robot.stall_torque * faults.torque_scale
    p[P_W0] = robot.no_load_wheel_speed
    p[P_TLIM] = robot.torque_limit * faults.torque_scale
    p[P_ALPHA] = 1.0 - math.exp(-robot.dt / robot.motor_lag)
    p[P_JW] = robot.wheel_inertia
    p[P_DT] = robot.dt
    if faults.push_active:
        p[B_PUSH_T0] = faults.push_time
        p[B_PUSH_T1] = faults.push_time + faults.push_duration
        p[B_PUSH_FX], p[B_PUSH_FY] = faults.push_force
    else:
        p[B_PUSH_T0] = p[B_PUSH_T1] = -1.0
    return p


@njit(cache=True)
def _wheel(i: int, v_g: float, duty: float, f_lat: float, p: NDArray[np.float64]) -> float:
    """Advance wheel ``i`` one step; returns its traction force on the chassis (N)."""
    r = p[P_R]
    if p[S_SLIP + i] == 0.0:
        p[S_SPIN + i] = v_g / r
    spin = p[S_SPIN + i]
    t_star = p[P_STALL] * (duty - spin / p[P_W0])
    t = p[S_TORQUE + i] + p[P_ALPHA] * (t_star - p[S_TORQUE + i])
    t = min(max(t, -p[P_TLIM]), p[P_TLIM])
    p[S_TORQUE + i] = t
    p[S_ENERGY] += max(duty * t * p[P_W0], 0.0) * p[P_DT]
    mu_n = p[P_MU_N]
    avail = math.sqrt(max(mu_n * mu_n - f_lat * f_lat, 0.0))
    f_req = t / r
    if p[S_SLIP + i] == 0.0:
        if abs(f_req) <= avail:
            return f_req
        p[S_SLIP + i] = 1.0
    slip = spin * r - v_g
    sign = math.copysign(1.0, slip if slip != 0.0 else f_req)
    f = sign * avail
    spin_new = spin + (t - f * r) / p[P_JW] * p[P_DT]
    # ground speed after this step, roughly: the wheel pushes half the chassis mass
    v_next = v_g + f / (0.5 * p[P_MASS]) * p[P_DT]
    slip_new = spin_new * r - v_next
    if slip_new * sign <= 0.0:
        p[S_SLIP + i] = 0.0
        spin_new = v_next / r
    p[S_SPIN + i] = spin_new
    return f


@njit(cache=True)
def wheel_forces(
    heading: float,
    vx: float,
    vy: float,
    omega: float,
    duty_l: float,
    duty_r: float,
    p: NDArray[np.float64],
) -> tuple[float, float, float]:
    """Force (world frame, N) and moment (N m) of both wheels plus the push, for one step.

    Parameters
    ----------
    heading : float
        Chassis heading in rad.
    vx, vy : float
        Velocity of the centre in m/s (world frame).
    omega : float
        Yaw rate in rad/s.
    duty_l, duty_r : float
        Motor duties in [-1, 1] (clamped here).
    p : numpy.ndarray
        Drive buffer from :func:`drive_buffer`; its wheel state and time are advanced.

    Returns
    -------
    fx, fy, torque : float
    """
    c, sn = math.cos(heading), math.sin(heading)
    u = c * vx + sn * vy
    # Chipmunk moves the body with this step's new velocity only in the next step, while
    # the heading turns by omega dt per step: the grip cancels the sideways velocity along
    # the heading at the middle of that next move, so a steady turn stays on its circle.
    hg = heading + 1.5 * omega * p[P_DT]
    cg, sg = math.cos(hg), math.sin(hg)
    lat = -sg * vx + cg * vy
    b = p[P_B]
    t = p[B_TIME]
    p[B_TIME] = t + p[P_DT]
    push_x = push_y = 0.0
    if p[B_PUSH_T0] <= t < p[B_PUSH_T1]:
        push_x, push_y = p[B_PUSH_FX], p[B_PUSH_FY]
    push_lat = -sg * push_x + cg * push_y
    need = -p[P_MASS] * lat / p[P_DT] - push_lat
    f_lat = min(max(0.5 * need, -p[P_MU_N]), p[P_MU_N])
    dl = min(max(duty_l, -1.0), 1.0)
    dr = min(max(duty_r, -1.0), 1.0)
    vgl = u - omega * b
    vgr = u + omega * b
    fl = _wheel(0, vgl, dl, f_lat, p) - p[P_CRR_N] * math.tanh(vgl / V_SMOOTH)
    fr = _wheel(1, vgr, dr, f_lat, p) - p[P_CRR_N] * math.tanh(vgr / V_SMOOTH)
    f_long = fl + fr
    f_side = 2.0 * f_lat
    fx = c * f_long - sg * f_side + push_x
    fy = sn * f_long + cg * f_side + push_y
    return fx, fy, b * (fr - fl)


@njit(cache=True)
def encoder(
    heading: float, vx: float, vy: float, omega: float, p: NDArray[np.float64]
) -> tuple[float, float]:
    """Wheel spin speeds now (rad/s): ground speed / radius, or the own spin while slipping."""
    u = math.cos(heading) * vx + math.sin(heading) * vy
    b, r = p[P_B], p[P_R]
    wl = p[S_SPIN] if p[S_SLIP] != 0.0 else (u - omega * b) / r
    wr = p[S_SPIN + 1] if p[S_SLIP + 1] != 0.0 else (u + omega * b) / r
    return wl, wr


@njit(cache=True)
def duty_step(
    heading: float,
    vx: float,
    vy: float,
    omega: float,
    p: NDArray[np.float64],
    cbuf: NDArray[np.float64],
) -> tuple[float, float, float]:
    """Step kernel for :meth:`sim.Simulator.run_kernel` with fixed duties ``cbuf[0:2]``.

    A closed-loop kernel has the same signature: it reads the wheel speeds with
    :func:`encoder`, runs its wheel controller on ``cbuf`` and ends in :func:`wheel_forces`.
    """
    return wheel_forces(heading, vx, vy, omega, cbuf[0], cbuf[1], p)
