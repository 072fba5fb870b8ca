"""Discrete PI wheel-speed controller with anti-windup and output limits, one per wheel.

Per step, for each wheel with set-point ``r`` and measured speed ``y`` (rad/s)::

    e = r - y
    u = kp * e + i                      (duty, clamped to [u_min, u_max])
    i <- i + ki * Ts * e                only when u is not saturated in the direction of e

(backward-Euler integral, conditional integration as anti-windup; the integrator itself is
also clamped to the output range). ``C(z) = kp + ki Ts / (z - 1)``, the form used in
:mod:`controller.design`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.controller.errors import ConfigError

# Layout of the PI buffer.
C_KP, C_KI, C_TS, C_UMIN, C_UMAX, C_SP_L, C_SP_R, C_I_L, C_I_R = range(9)
N_CBUF = 9


@dataclass(frozen=True)
class PIGains:
    """Gains of the wheel PI.

    Parameters
    ----------
    kp : float
        Proportional gain, duty per rad/s, >= 0.
    ki : float
        Integral gain, duty per rad, >= 0.
    ts : float
        Sample time in seconds, > 0.
    u_min, u_max : float
        Output (duty) limits, ``u_min < u_max``.
    """

    kp: float
    ki: float
    ts: float
    u_min: float = -1.0
    u_max: float = 1.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.kp) and self.kp >= 0.0):
            raise ConfigError("controller.wheel_kp", f"must be >= 0, got {self.kp!r}")
        if not (np.isfinite(self.ki) and self.ki >= 0.0):
            raise ConfigError("controller.wheel_ki", f"must be >= 0, got {self.ki!r}")
        if not (np.isfinite(self.ts) and self.ts > 0.0):
            raise ConfigError("robot.physics_rate", f"sample time must be > 0, got {self.ts!r}")
        if not self.u_min < self.u_max:
            raise ConfigError("controller", f"need u_min < u_max, got {self.u_min}, {self.u_max}")

    def buffer(self) -> NDArray[np.float64]:
        """A fresh PI buffer (zero set-points and integrators) for :func:`pi_step`."""
        c = np.zeros(N_CBUF)
        c[C_KP], c[C_KI], c[C_TS] = self.kp, self.ki, self.ts
        c[C_UMIN], c[C_UMAX] = self.u_min, self.u_max
        return c


@njit(cache=True)
def _one(c: NDArray[np.float64], k: int, sp: float, y: float) -> float:
    e = sp - y
    u = c[C_KP] * e + c[C_I_L + k]
    lo, hi = c[C_UMIN], c[C_UMAX]
    if (u < hi or e < 0.0) and (u > lo or e > 0.0):
        c[C_I_L + k] = min(max(c[C_I_L + k] + c[C_KI] * c[C_TS] * e, lo), hi)
    return min(max(u, lo), hi)


@njit(cache=True)
def pi_step(c: NDArray[np.float64], w_left: float, w_right: float) -> tuple[float, float]:
    """One PI step for both wheels.

    Parameters
    ----------
    c : numpy.ndarray
        PI buffer from :meth:`PIGains.buffer` with the set-points (rad/s) in place; the
        integrators are updated.
    w_left, w_right : float
        Measured wheel speeds, rad/s.

    Returns
    -------
    duty_left, duty_right : float
    """
    return _one(c, 0, c[C_SP_L], w_left), _one(c, 1, c[C_SP_R], w_right)


def set_setpoints(c: NDArray[np.float64], w_left: float, w_right: float) -> None:
    """Write wheel-speed set-points (rad/s) into a PI buffer."""
    c[C_SP_L] = w_left
    c[C_SP_R] = w_right


class WheelPI:
    """Both wheels' PI as an object: gains, set-points and integrators in one state vector.

    The state vector :attr:`buffer` is the documented seam to compiled code: a fused physics
    kernel (``scenarios.loop.drive_kernel.pi_drive_step``) passes it to :func:`pi_step` on every
    physics step, while Python code sets the targets with :meth:`set_setpoints`.

    Parameters
    ----------
    gains : PIGains
    """

    def __init__(self, gains: PIGains) -> None:
        self.gains = gains
        self.buffer = gains.buffer()

    def set_setpoints(self, w_left: float, w_right: float) -> None:
        """Target wheel speeds, rad/s."""
        self.buffer[C_SP_L] = w_left
        self.buffer[C_SP_R] = w_right

    @property
    def setpoints(self) -> tuple[float, float]:
        """Current target wheel speeds ``(left, right)``, rad/s."""
        return float(self.buffer[C_SP_L]), float(self.buffer[C_SP_R])
