"""Latency compensation: the pose measured ``latency`` ago, predicted forward to now.

A pose measurement that arrives late describes where the robot *was*. The compensator keeps
the robot's body speeds from the wheel encoders (no delay) over the last moments and
integrates them, as a unicycle, from the measurement's time stamp to now (dead reckoning over
the latency only, so odometry drift does not accumulate). Nav2's Regulated Pure Pursuit
projects its pose forward the same way to hide the latency of its transform chain.
"""

from __future__ import annotations

import math
from collections import deque

from antpath.controller.pursuit import Pose


class LatencyCompensator:
    """Forward prediction of a delayed pose with encoder odometry.

    Parameters
    ----------
    horizon : float
        Longest delay to cover, s (older odometry is dropped).
    """

    def __init__(self, horizon: float) -> None:
        self.horizon = float(horizon)
        self._t: deque[float] = deque()
        self._v: deque[float] = deque()
        self._w: deque[float] = deque()

    def record(self, t: float, v: float, omega: float) -> None:
        """Odometry at time ``t`` (s): forward speed ``v`` (m/s), yaw rate ``omega`` (rad/s)."""
        self._t.append(t)
        self._v.append(v)
        self._w.append(omega)
        while len(self._t) > 2 and self._t[1] < t - self.horizon - 0.02:
            self._t.popleft()
            self._v.popleft()
            self._w.popleft()

    def predict(self, pose: Pose, t_meas: float, now: float) -> Pose:
        """``pose`` measured at ``t_meas`` carried forward to ``now`` (s) along the odometry.

        Between odometry samples the speeds are interpolated linearly; each piece is
        integrated as an arc of its mean speed and yaw rate.
        """
        x, y, h = pose
        ts, vs, ws = self._t, self._v, self._w
        if now <= t_meas or len(ts) < 2:
            return Pose(x, y, h)
        first = len(ts) - 2
        while first > 0 and ts[first] > t_meas:
            first -= 1
        for i in range(first, len(ts) - 1):
            a, b = max(ts[i], t_meas), min(ts[i + 1], now)
            if b <= a:
                continue
            span = ts[i + 1] - ts[i]
            fa, fb = (a - ts[i]) / span, (b - ts[i]) / span
            v = vs[i] + 0.5 * (fa + fb) * (vs[i + 1] - vs[i])
            w = ws[i] + 0.5 * (fa + fb) * (ws[i + 1] - ws[i])
            dt = b - a
            dh = w * dt
            if abs(dh) < 1e-9:
                x += v * dt * math.cos(h + 0.5 * dh)
                y += v * dt * math.sin(h + 0.5 * dh)
            else:
                r = v / w
                x += r * (math.sin(h + dh) - math.sin(h))
                y -= r * (math.cos(h + dh) - math.cos(h))
            h += dh
        return Pose(x, y, h)
