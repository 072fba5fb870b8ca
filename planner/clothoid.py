"""Symmetric clothoid pairs: curvature-continuous corner rounding between two straight lines.

A corner that turns by ``theta`` is replaced by two clothoids (Euler spirals) meeting on the
corner's bisector: the curvature ramps linearly from 0 to ``kappa`` over a length
``L = theta / kappa`` and back to 0 over another ``L``, so heading, curvature and position are
continuous where the curve meets the straight lines. The shape scales with ``1 / kappa``; its
*tangent length* (corner vertex to where the curve leaves the incoming line) is
``T = (X + Y tan(theta / 2)) / kappa`` with ``(X, Y)`` the end of the first unit clothoid.
Positions are integrated numerically (composite Simpson, far below a micrometre per metre).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

#: Simpson sub-intervals per output sample.
_SUB = 8


def _unit_heading(u: NDArray[np.float64], theta: float) -> NDArray[np.float64]:
    """Heading along the unit-curvature pair (``kappa = 1``, half length ``L = theta``)."""
    L = theta
    first = u * u / (2.0 * L)
    w = u - L
    second = 0.5 * theta + (2.0 * L * w - (u * u - L * L) / 2.0) / L
    return np.where(u <= L, first, second)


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


def unit_tangent_length(theta: float) -> float:
    """Tangent length of the pair turning by ``theta`` (0 < theta < pi) at ``kappa = 1``, m."""
    x, y, _, _ = _unit_xy(theta, theta, 64)
    return float(x[-1] + y[-1] * math.tan(0.5 * theta))


def clothoid_pair(
    theta: float, kappa: float, spacing: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """A left-turning pair in its own frame: starts at the origin heading along +x.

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
        both included; arc length is ``2 theta / kappa``.
    """
    total = 2.0 * theta / kappa
    n = max(2, math.ceil(total / spacing))
    n += n % 2  # an even count puts a sample on the peak
    x, y, u, h = _unit_xy(2.0 * theta, theta, n)
    curv = np.where(u <= theta, u / theta, (2.0 * theta - u) / theta)
    return x / kappa, y / kappa, h, curv * kappa
