"""The path cost of the paper (Eq. 1, 4 and 5) as pure functions over arrays.

Eq. 1 weighs threat exposure against battery use (path length) with a coefficient ``k``
(``cost.weight`` in a scenario; the paper calls it beta, a name it also gives the heuristic
exponent of Eq. 6)::

    cost = integral over the path of  k * threat(s) + (1 - k) * 1  ds
         = k * sum_segments T(segment) + (1 - k) * length

with the threat density of Eq. 4-5, ``threat(p) = sum_i 1 / |p - t_i|^4``.  The threat term
of a straight segment is integrated exactly: with ``a`` the distance from the threat to the
segment's line and ``s`` measured along the line from the foot point,

    integral ds / (s^2 + a^2)^2 = s / (2 a^2 (s^2 + a^2)) + atan(s / a) / (2 a^3).

Units: coordinates in metres, length in metres, threat integral in m^-3, node threat
(Eq. 5) in m^-4.  The cost mixes both, as the paper does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Below this perpendicular distance, relative to the distance along the line, a threat is
#: treated as lying on the segment's line and the 1/s^4 limit of the integral is used.
ON_LINE = 1e-7
#: Elements of each temporary array of :func:`segment_threat` (threats x segments per block).
THREAT_BLOCK = 1 << 16


def node_threat(points: ArrayLike, threats: ArrayLike) -> NDArray[np.float64]:
    """Threat cost of points, Eq. 5: ``eps_j = sum_i 1 / d_ji^4``.

    Parameters
    ----------
    points : array_like, shape (..., 2)
        Positions in metres.
    threats : array_like, shape (B, 2)
        Threat positions in metres.

    Returns
    -------
    numpy.ndarray, shape (...)
        Threat cost in m^-4; ``inf`` at a threat itself, 0 when there are no threats.
    """
    p = np.asarray(points, dtype=np.float64)
    t = np.asarray(threats, dtype=np.float64).reshape(-1, 2)
    out = np.zeros(p.shape[:-1], dtype=np.float64)
    with np.errstate(divide="ignore", over="ignore"):
        for tx, ty in t:
            d2 = (p[..., 0] - tx) ** 2 + (p[..., 1] - ty) ** 2
            out += 1.0 / (d2 * d2)
    return out


def segment_threat(p0: ArrayLike, p1: ArrayLike, threats: ArrayLike) -> NDArray[np.float64]:
    """Exact integral of the threat density (Eq. 5) along straight segments.

    Parameters
    ----------
    p0, p1 : array_like, shape (..., 2)
        Segment end points in metres (broadcast against each other).
    threats : array_like, shape (B, 2)
        Threat positions in metres.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``sum_i integral_{p0}^{p1} ds / |p(s) - t_i|^4`` in m^-3; ``inf`` when a threat lies on
        the segment, 0 for a zero-length segment.
    """
    a0 = np.asarray(p0, dtype=np.float64)
    a1 = np.asarray(p1, dtype=np.float64)
    a0, a1 = np.broadcast_arrays(a0, a1)
    d = a1 - a0
    length = np.hypot(d[..., 0], d[..., 1])
    safe_len = np.where(length > 0.0, length, 1.0)
    ux = d[..., 0] / safe_len
    uy = d[..., 1] / safe_len
    out = np.zeros(length.shape, dtype=np.float64)
    t = np.asarray(threats, dtype=np.float64).reshape(-1, 2)
    # threats in blocks, one row of each array a threat: the arithmetic of each element is that
    # of one threat at a time, and the rows are added in threat order (add.accumulate), so the
    # sum is the same bit for bit; a Python loop over 20,000 threats took 0.2-0.5 s a call
    block = max(1, THREAT_BLOCK // max(out.size, 1))
    shape = (-1,) + (1,) * out.ndim
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for i in range(0, len(t), block):
            tx, ty = t[i : i + block, 0].reshape(shape), t[i : i + block, 1].reshape(shape)
            rx = a0[..., 0] - tx
            ry = a0[..., 1] - ty
            s0 = rx * ux + ry * uy  # along-line coordinate of p0 from the foot point [m]
            s1 = s0 + length
            a = np.abs(rx * uy - ry * ux)  # perpendicular distance [m]
            a2 = a * a
            # atan(s1/a) - atan(s0/a) without cancellation
            datan = np.arctan2((s1 - s0) * a, a2 + s0 * s1)
            datan = np.where(a2 + s0 * s1 < 0.0, np.arctan(s1 / a) - np.arctan(s0 / a), datan)
            closed = (s1 / (s1 * s1 + a2) - s0 / (s0 * s0 + a2)) / (2.0 * a2) + datan / (
                2.0 * a2 * a
            )
            scale = np.maximum(np.abs(s0), np.abs(s1))
            on_line = a <= ON_LINE * np.maximum(scale, 1e-300)
            crosses = on_line & (s0 <= 0.0) & (s1 >= 0.0)
            limit = np.sign(s1) / (3.0 * np.abs(s0) ** 3) - np.sign(s1) / (3.0 * np.abs(s1) ** 3)
            val = np.where(on_line, np.where(crosses, np.inf, np.abs(limit)), closed)
            rows = np.concatenate((out[None], np.where(length > 0.0, val, 0.0)))
            out = np.asarray(np.add.accumulate(rows, axis=0)[-1])
    return out


def edge_cost(length: ArrayLike, threat: ArrayLike, weight: float) -> NDArray[np.float64]:
    """Weighted cost of Eq. 1 for segments of known length and threat integral.

    Parameters
    ----------
    length : array_like
        Segment lengths in metres.
    threat : array_like
        Threat integrals in m^-3 (from :func:`segment_threat`).
    weight : float
        The coefficient ``k`` in [0, 1] (``cost.weight``).

    Returns
    -------
    numpy.ndarray
        ``k * threat + (1 - k) * length``.
    """
    threat = np.asarray(threat, dtype=np.float64)
    length = np.asarray(length, dtype=np.float64)
    # k = 0 ignores threats entirely (0 * inf would be NaN), k = 1 ignores length
    threat_term = weight * threat if weight > 0.0 else np.zeros_like(threat)
    length_term = (1.0 - weight) * length if weight < 1.0 else np.zeros_like(length)
    return threat_term + length_term


def edge_cost_table(
    length: NDArray[np.float64],
    threat: NDArray[np.float64] | None,
    weight: float,
    usable: NDArray[np.bool_],
    rows: int = 1 << 15,
) -> NDArray[np.float64]:
    """:func:`edge_cost` of a graph's edge tables, ``inf`` where ``usable`` is False.

    The same values as ``np.where(usable, edge_cost(length, threat, weight), np.inf)``, bit
    for bit, computed ``rows`` rows at a time into the one output array (no table-sized
    temporaries: three of them were 0.3 GB for 1.6 M nodes).

    Parameters
    ----------
    length, threat : numpy.ndarray, shape (n, 8)
        Edge lengths (m) and threat integrals (m^-3); ``threat`` None: 0 on every usable
        edge (a map without threats).
    weight : float
        The coefficient ``k`` of Eq. 1.
    usable : numpy.ndarray of bool, shape (n, 8)
        The usable edges.
    rows : int
        Rows per pass.

    Returns
    -------
    numpy.ndarray of float64, shape (n, 8)
    """
    out = np.empty(length.shape, dtype=np.float64)
    for i in range(0, len(out), rows):
        sl = slice(i, i + rows)
        t = np.zeros(length[sl].shape) if threat is None else threat[sl]
        out[sl] = np.where(usable[sl], edge_cost(length[sl], t, weight), np.inf)
    return out


def path_cost(
    waypoints: ArrayLike, threats: ArrayLike, weight: float
) -> tuple[float, float, float]:
    """Price a polyline with Eq. 1.

    Parameters
    ----------
    waypoints : array_like, shape (N, 2)
        Path vertices in metres, in driving order.
    threats : array_like, shape (B, 2)
        Threat positions in metres.
    weight : float
        The coefficient ``k`` in [0, 1].

    Returns
    -------
    cost : float
        ``k * threat_cost + (1 - k) * length``.
    length : float
        Path length in metres.
    threat_cost : float
        Sum of the exact threat integrals of the segments, m^-3.
    """
    w = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    if len(w) < 2:
        return 0.0, 0.0, 0.0
    seg_len = np.hypot(*(w[1:] - w[:-1]).T)
    seg_threat = segment_threat(w[:-1], w[1:], threats)
    length = float(seg_len.sum())
    threat = float(seg_threat.sum())
    return float(edge_cost(length, threat, weight)), length, threat


def point_segment_distance(points: ArrayLike, p0: ArrayLike, p1: ArrayLike) -> NDArray[np.float64]:
    """Distance from points to segments (broadcast), in metres."""
    p = np.asarray(points, dtype=np.float64)
    a = np.asarray(p0, dtype=np.float64)
    b = np.asarray(p1, dtype=np.float64)
    d = b - a
    dd = d[..., 0] ** 2 + d[..., 1] ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        t = ((p[..., 0] - a[..., 0]) * d[..., 0] + (p[..., 1] - a[..., 1]) * d[..., 1]) / dd
    t = np.clip(np.nan_to_num(t, nan=0.0), 0.0, 1.0)
    cx = a[..., 0] + t * d[..., 0] - p[..., 0]
    cy = a[..., 1] + t * d[..., 1] - p[..., 1]
    return np.hypot(cx, cy)
