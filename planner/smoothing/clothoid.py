"""Symmetric clothoid-arc-clothoid curves: curvature-continuous rounding of a corner.

A corner that turns by ``theta`` is replaced by a clothoid (Euler spiral) whose curvature
ramps linearly from 0 to ``kappa``, a circular arc of curvature ``kappa``, and the mirror
clothoid back to 0, symmetric about the corner's bisector; heading, curvature and position
are continuous where the curve meets the straight lines. The two clothoids together turn by
``ramp = min(theta, RAMP_TURN)`` (each over a length ``ramp / kappa``); for ``theta <=
RAMP_TURN`` there is no arc (a clothoid pair). The shape scales with ``1 / kappa``; its
*tangent length* (corner vertex to where the curve leaves the incoming line) is
``T = (X + Y tan(theta / 2)) / kappa`` with ``(X, Y)`` the midpoint of the unit curve.
Positions are integrated numerically (composite Simpson, far below a micrometre per metre).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

#: Simpson sub-intervals per output sample.
_SUB = 8
#: Heading change (rad) taken by the two clothoids together; the rest is the arc.
RAMP_TURN = 0.5


def _ramp(theta: float) -> float:
    return min(theta, RAMP_TURN)


def _unit_heading(u: NDArray[np.float64], theta: float) -> NDArray[np.float64]:
    """Heading along the unit curve (``kappa = 1``, clothoid length ``lc``, ``theta + lc`` long)."""
    lc = _ramp(theta)
    total = theta + lc
    first = u * u / (2.0 * lc)
    middle = 0.5 * lc + (u - lc)
    last = theta - (total - u) ** 2 / (2.0 * lc)
    return np.where(u <= lc, first, np.where(u <= theta, middle, last))


def _unit_curvature(u: NDArray[np.float64], theta: float) -> NDArray[np.float64]:
    lc = _ramp(theta)
    return np.clip(np.minimum(u, theta + lc - u) / lc, 0.0, 1.0)


def _unit_xy(u_end: float, theta: float, n: int) -> tuple[NDArray[np.float64], ...]:
    """Positions at ``n + 1`` equal steps of arc length over ``[0, u_end]`` (unit pair)."""
    m = n * _SUB
    u = np.linspace(0.0, u_end, m + 1)
    h = _unit_heading(u, theta)
    c, s = np.cos(h), np.sin(h)
    du = u_end / m
    # cumulative Simpson over pairs of sub-intervals: integrate every 2 fine steps
    w = du / 6.0
    mid = 0.5 * (u[:-1] + u[1:])
    hm = _unit_heading(mid, theta)
    cx = np.concatenate(([0.0], np.cumsum(w * (c[:-1] + 4.0 * np.cos(hm) + c[1:]))))
    cy = np.concatenate(([0.0], np.cumsum(w * (s[:-1] + 4.0 * np.sin(hm) + s[1:]))))
    return cx[::_SUB], cy[::_SUB], u[::_SUB], h[::_SUB]


def unit_length(theta: float) -> float:
    """Arc length of the curve turning by ``theta`` at ``kappa = 1``, m."""
    return theta + _ramp(theta)


def unit_tangent_length(theta: float) -> float:
    """Tangent length of the curve turning by ``theta`` (0 < theta < pi) at ``kappa = 1``, m."""
    x, y, _, _ = _unit_xy(0.5 * unit_length(theta), theta, 64)
    return float(x[-1] + y[-1] * math.tan(0.5 * theta))


def clothoid_pair(
    theta: float, kappa: float, spacing: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """A left-turning curve in its own frame: starts at the origin heading along +x.

    Parameters
    ----------
    theta : float
        Heading change, rad, in (0, pi).
    kappa : float
        Peak curvature, 1/m (> 0).
    spacing : float
        Largest arc-length step between samples, m.

    Returns
    -------
    x, y, heading, curvature : numpy.ndarray
        Samples from the start (on the incoming line) to the end (on the outgoing line),
        both included; arc length is ``unit_length(theta) / kappa``.
    """
    total = unit_length(theta) / kappa
    n = max(2, math.ceil(total / spacing))
    n += n % 2  # an even count puts a sample on the middle
    x, y, u, h = _unit_xy(unit_length(theta), theta, n)
    return x / kappa, y / kappa, h, _unit_curvature(u, theta) * kappa
