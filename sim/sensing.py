"""Pose sensing: the ``[sensing]`` table and a sensor that samples, blurs and delays the pose.

Profiles (``sensing.profile``):

=============  ========  ==============  ==============  =========
profile        rate      position noise  heading noise   latency
=============  ========  ==============  ==============  =========
``ideal``      each      0               0               0
               control
               tick
``realistic``  50 Hz     0.01 m          0.5 deg         0.1 s
=============  ========  ==============  ==============  =========

Each of ``rate``, ``position_noise``, ``heading_noise`` and ``latency`` may be given to
override the profile's value. A measurement taken at ``t_k = k / rate`` is the true pose at
``t_k`` (interpolated between the control ticks that bracket it, a sub-millimetre error at
these rates) plus Gaussian noise, and reaches the controller at ``t_k + latency``. The noise
comes from the simulation generator the runner hands to the closed loop.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from antpath.errors import check_range
from antpath.sim.errors import ConfigError

#: Profile -> (rate Hz (0: every control tick), position noise m, heading noise rad, latency s).
PROFILES: dict[str, tuple[float, float, float, float]] = {
    "ideal": (0.0, 0.0, 0.0, 0.0),
    "realistic": (50.0, 0.01, math.radians(0.5), 0.1),
}


class SensingValues(NamedTuple):
    """A :class:`SensingConfig`'s values with its profile filled in (:data:`PROFILES`)."""

    rate: float  # [Hz] measurements per second (0: every control tick)
    position_noise: float  # [m] standard deviation of the measured x and y
    heading_noise: float  # [rad] standard deviation of the measured heading
    latency: float  # [s] from taking a measurement to the controller receiving it


class Measurement(NamedTuple):
    """A pose measurement as the controller receives it (:meth:`PoseSensor.observe`)."""

    t: float  # [s] when it was taken
    x: float  # [m]
    y: float  # [m]
    heading: float  # [rad]


@dataclass(frozen=True)
class SensingConfig:
    """How the controller sees the robot's pose, the ``[sensing]`` table.

    Parameters
    ----------
    profile : str
        ``"ideal"`` (the true pose at every control tick) or ``"realistic"`` (50 Hz, 1 cm and
        0.5 degree noise, 0.1 s latency); the keys below override its values.
    rate : float or None
        Pose measurements per second, Hz, [1, 1000]; 0 means every control tick.
    position_noise : float or None
        Standard deviation of the measured x and y, m, [0, 1].
    heading_noise : float or None
        Standard deviation of the measured heading, rad, [0, 0.5].
    latency : float or None
        Delay from taking a measurement to the controller receiving it, s, [0, 2].
    compensate : bool
        Predict the delayed pose forward to now with the wheel odometry (latency
        compensation); false feeds the delayed pose as it is.
    """

    profile: str = "ideal"
    rate: float | None = None
    position_noise: float | None = None
    heading_noise: float | None = None
    latency: float | None = None
    compensate: bool = True

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ConfigError(
                "sensing.profile",
                f"must be one of {', '.join(map(repr, PROFILES))}, got {self.profile!r}",
            )
        if self.rate is not None and self.rate != 0.0:
            check_range("sensing.rate", self.rate, 1.0, 1000.0)
        check_range("sensing.position_noise", self.position_noise, 0.0, 1.0)
        check_range("sensing.heading_noise", self.heading_noise, 0.0, 0.5)
        check_range("sensing.latency", self.latency, 0.0, 2.0)

    def values(self) -> SensingValues:
        """``(rate, position_noise, heading_noise, latency)`` with the profile filled in."""
        base = PROFILES[self.profile]
        given = (self.rate, self.position_noise, self.heading_noise, self.latency)
        return SensingValues(
            *(b if g is None else float(g) for g, b in zip(given, base, strict=True))
        )

    @property
    def ideal(self) -> bool:
        """True when the controller sees the true pose at every tick."""
        rate, sp, sh, lat = self.values()
        return rate == 0.0 and sp == 0.0 and sh == 0.0 and lat == 0.0


class PoseSensor:
    """A pose sensor per :class:`SensingConfig`, fed the true pose at every control tick.

    Parameters
    ----------
    config : SensingConfig
    rng : numpy.random.Generator
        Source of the measurement noise.
    """

    def __init__(self, config: SensingConfig, rng: np.random.Generator) -> None:
        self.rate, self.sig_p, self.sig_h, self.latency = config.values()
        self.rng = rng
        self._k = 0  # next measurement number
        self._prev: tuple[float, float, float, float] | None = None
        self._pending: deque[tuple[float, Measurement]] = deque()  # (arrival s, measurement)
        self.latest: Measurement | None = None

    def _take(self, tk: float, pose: tuple[float, float, float]) -> None:
        x, y, h = pose
        if self.sig_p > 0.0 or self.sig_h > 0.0:
            n = self.rng.standard_normal(3)
            x, y, h = x + self.sig_p * n[0], y + self.sig_p * n[1], h + self.sig_h * n[2]
        self._pending.append((tk + self.latency, Measurement(tk, x, y, h)))

    def observe(self, t: float, x: float, y: float, h: float) -> Measurement | None:
        """Feed the true pose at time ``t``; the latest measurement received by ``t``.

        Returns
        -------
        Measurement or None
            ``(t, x, y, heading)`` of the measurement, or None before the first one arrives.
        """
        if self.rate == 0.0:
            self._take(t, (x, y, h))
        else:
            while self._k / self.rate <= t + 1e-12:
                tk = self._k / self.rate
                prev = self._prev
                if prev is None or prev[0] >= tk or t <= prev[0]:
                    pose = (x, y, h)
                else:
                    f = (tk - prev[0]) / (t - prev[0])
                    pose = (prev[1] + f * (x - prev[1]), prev[2] + f * (y - prev[2]),
                            prev[3] + f * (h - prev[3]))  # fmt: skip
                self._take(tk, pose)
                self._k += 1
        self._prev = (t, x, y, h)
        while self._pending and self._pending[0][0] <= t + 1e-12:
            self.latest = self._pending.popleft()[1]
        return self.latest
